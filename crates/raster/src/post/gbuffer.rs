//! The G-buffer: per sample, what the outline pass needs to know of the visible surface.
//!
//! | per sample | stored as |
//! |---|---|
//! | the face normal `n_f = normalize((p1 − p0) × (p2 − p0))` in view space, out of the front side | its octahedral encoding `(u, v)`, rounded to 14 significant bits: red and green |
//! | the object's draw index + 1 (0: background), below 2^20 ([`MAX_ID`]) | its high and low 10 bits in the 10 low mantissa bits that red and green give up ([`pack`]) |
//! | the linear view depth `d = −z_view`, perspective-correct, and whether the camera sees the triangle's front side | `+d` (front) or `−d` (back): blue |
//! | background | the target's depth buffer at `+∞` |
//!
//! It is drawn through the same [`pipeline::draw`] as the colour, with
//! one small [`Shader`], [`GBufferPass`]: its per-triangle stage computes the packed normal
//! and id, its fragment adds the interpolated depth, and returns them as an [`Rgb`]. Same
//! geometry, same order, same strict depth test: each sample sees the same surface in the
//! G-buffer as in the colour image, and the pipeline needs no extra outputs.
//!
//! **Octahedral encoding** (no trigonometry): `n` is projected onto the octahedron
//! `|x| + |y| + |z| = 1`, `p = (n_x, n_y) / (|n_x| + |n_y| + |n_z|)`, and the lower half
//! (`n_z < 0`) is folded over the diagonals, `p ← (1 − |p_y|, 1 − |p_x|) · sign(p)`. Decoding
//! unfolds (`z = 1 − |u| − |v|`; where `z < 0`, `(x, y) ← (1 − |y|, 1 − |x|) · sign`) and
//! normalizes. Rounded to 14 bits, `u` and `v` are within `2^−14` relatively, and the normal
//! within about `10^−4` rad. A zero normal (a degenerate triangle) is stored as `(0, 0)`,
//! which decodes to `+z`.
//!
//! The depth is the one the two-draw G-buffer stored, bit for bit: `−z_view` per vertex,
//! blended with the perspective-correct weights. (The depth buffer's `z` would do too, but
//! its f32 resolution makes `d` relatively off by about `2^−24 · d / near`, which a tiny
//! near plane turns into false depth jumps.)
//!
//! The target is kept between frames, and only its depth is reset ([`GBufferTarget::reset`]
//! takes the colour target's freshly cleared one): background is told by `z = +∞`, whatever
//! colour the sample holds from a previous frame. Drawn first, the G-buffer is also the
//! colour draws' depth pre-pass ([`Framebuffer::prime_depth`]). A masked object discards
//! here exactly the fragments its colour pass discards ([`GBufferTarget::draw_object`]).

use crate::framebuffer::Framebuffer;
use crate::pipeline::{self, DrawParams, Progress};
use crate::shading::{draw_masked, face_normal, Shader};
use glam::{Mat3, Mat4, Vec2, Vec3};
use illume_lighting::Rgb;
use illume_scene::Object;

/// The octahedral encoding of a unit (or zero) vector: see the module doc.
#[inline]
pub fn oct_encode(n: Vec3) -> Vec2 {
    let l1 = n.x.abs() + n.y.abs() + n.z.abs();
    if l1 == 0.0 {
        return Vec2::ZERO;
    }
    let p = Vec2::new(n.x, n.y) / l1;
    if n.z < 0.0 {
        Vec2::new((1.0 - p.y.abs()) * sign(p.x), (1.0 - p.x.abs()) * sign(p.y))
    } else {
        p
    }
}

/// The unit vector that [`oct_encode`] encoded as `(u, v)`.
#[inline]
pub fn oct_decode(u: f32, v: f32) -> Vec3 {
    let z = 1.0 - u.abs() - v.abs();
    let (x, y) = if z < 0.0 { ((1.0 - v.abs()) * sign(u), (1.0 - u.abs()) * sign(v)) } else { (u, v) };
    Vec3::new(x, y, z).normalize()
}

/// +1 for x ≥ 0 (including +0 and −0), else −1: the fold keeps points on an axis on it.
#[inline]
fn sign(x: f32) -> f32 {
    if x >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// Ids are below this: 20 bits, 10 in each of the red and green channels.
pub const MAX_ID: u32 = 1 << 20;

/// The mantissa bits of a channel that hold id bits.
const ID_BITS: u32 = 10;
const ID_MASK: u32 = (1 << ID_BITS) - 1;

/// `x` rounded to 14 significant bits (its low 10 mantissa bits cleared, rounding half up in
/// magnitude), with `bits` (< 2^10) in the cleared bits.
#[inline]
pub fn pack(x: f32, bits: u32) -> f32 {
    debug_assert!(bits <= ID_MASK && x.abs() <= 1.0);
    f32::from_bits(((x.to_bits() + (1 << (ID_BITS - 1))) & !ID_MASK) | bits)
}

/// The value and the bits that [`pack`] packed.
#[inline]
pub fn unpack(x: f32) -> (f32, u32) {
    let b = x.to_bits();
    (f32::from_bits(b & !ID_MASK), b & ID_MASK)
}

/// A packed G-buffer sample decoded: `(n, d, id, front)`.
#[inline]
pub fn decode(c: Rgb) -> (Vec3, f32, u32, bool) {
    let (u, hi) = unpack(c.r);
    let (v, lo) = unpack(c.g);
    (oct_decode(u, v), c.b.abs(), hi << ID_BITS | lo, c.b > 0.0)
}

/// Writes the packed view-space face normal (out of the front side) and id, and `±d`.
pub struct GBufferPass {
    /// The camera's `view_from_world`.
    pub view_from_world: Mat4,
    /// Its rotation part.
    pub rotation: Mat3,
    /// Whether the object's transform mirrors (reverses the winding).
    pub mirroring: bool,
    /// The object's id, in `1..MAX_ID`.
    pub id: u32,
}

impl Shader for GBufferPass {
    /// World position and linear view depth.
    type Vertex = (Vec3, f32);
    /// Packed `(u, v)` and ±1 for the facing.
    type Face = Rgb;
    type Varying = f32;

    #[inline]
    fn vertex(&self, world_position: Vec3, _world_normal: Vec3) -> (Vec3, f32) {
        (world_position, -self.view_from_world.transform_point3(world_position).z)
    }

    #[inline]
    fn face(&self, c: [&(Vec3, f32); 3], front: bool) -> Rgb {
        let out_of_front = face_normal([c[0].0, c[1].0, c[2].0], self.mirroring);
        let uv = oct_encode((self.rotation * out_of_front).normalize_or_zero());
        Rgb::new(
            pack(uv.x, self.id >> ID_BITS),
            pack(uv.y, self.id & ID_MASK),
            if front { 1.0 } else { -1.0 },
        )
    }

    #[inline]
    fn varying(&self, v: &(Vec3, f32), _front: bool) -> f32 {
        v.1
    }

    #[inline]
    fn blend(v: &[f32; 3], w: [f32; 3]) -> f32 {
        v[0] * w[0] + v[1] * w[1] + v[2] * w[2]
    }

    #[inline]
    fn fragment(&self, face: &Rgb, c: &[f32; 3], b: [f32; 3]) -> Rgb {
        Rgb::new(face.r, face.g, face.b * Self::blend(c, b))
    }
}

/// The G-buffer's render target: the packed colour (see the module doc; [`decode`]) and
/// depth, in tiles like any [`Framebuffer`].
pub struct GBufferTarget {
    /// The target; read it with [`Framebuffer`]'s tiles.
    pub target: Framebuffer,
    view_from_world: Mat4,
}

impl GBufferTarget {
    /// An empty target of `width × height` samples.
    pub fn new(width: i32, height: i32) -> GBufferTarget {
        GBufferTarget { target: Framebuffer::new(width, height, Rgb::BLACK), view_from_world: Mat4::IDENTITY }
    }

    /// Makes the target empty (every sample background) for a frame the size of `fb`, seen
    /// with `view_from_world`, keeping the allocation when the size is the same (and then
    /// clearing only the tiles drawn into).
    pub fn reset(&mut self, fb: &Framebuffer, view_from_world: Mat4) {
        if self.target.width != fb.width || self.target.height != fb.height {
            self.target = Framebuffer::new(fb.width, fb.height, Rgb::BLACK);
        }
        self.target.clear(Rgb::BLACK);
        self.view_from_world = view_from_world;
    }

    /// Draws one object with id `id` (≥ 1) and its (mirroring) transform as `params` says.
    pub fn draw(&mut self, id: u32, params: &DrawParams, progress: &Progress) {
        let (pass, opaque) = self.pass(id, params);
        pipeline::draw(&mut self.target, &pass, &opaque, progress);
    }

    /// [`GBufferTarget::draw`] of `object`, whose alpha mask (if any) discards here the
    /// fragments it discards in the colour pass ([`draw_masked`]): no outline along a hole,
    /// and what lies behind it shows and is outlined.
    pub fn draw_object(&mut self, id: u32, object: &Object, params: &DrawParams, progress: &Progress) {
        let (pass, opaque) = self.pass(id, params);
        draw_masked(&mut self.target, &pass, object, &opaque, progress);
    }

    fn pass<'p>(&self, id: u32, params: &DrawParams<'p>) -> (GBufferPass, DrawParams<'p>) {
        assert!((1..MAX_ID).contains(&id));
        let pass = GBufferPass {
            view_from_world: self.view_from_world,
            rotation: Mat3::from_mat4(self.view_from_world),
            mirroring: params.transform.is_mirroring(),
            id,
        };
        (pass, DrawParams { opacity: 1.0, ..*params })
    }
}

/// Bytes per sample the G-buffer and the outline pass need beyond the colour target: the
/// G-buffer target's colour and depth (16) and the edge marks (1). Each worker thread also
/// holds one band's scratch (about `4 · TILE` bytes per sample column), not counted here.
pub const BYTES_PER_SAMPLE: u64 = 17;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn octahedral_round_trip_is_within_a_few_ulps() {
        let mut state = 99u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
        };
        let mut cases: Vec<Vec3> = (0..2000).map(|_| Vec3::new(next(), next(), next())).collect();
        cases.extend([Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z]);
        cases.extend([Vec3::new(1.0, 1.0, -1.0), Vec3::new(-1.0, 0.0, -1.0), Vec3::new(0.0, 1e-30, -1.0)]);
        for n in cases.into_iter().filter_map(Vec3::try_normalize) {
            let uv = oct_encode(n);
            assert!(uv.x.abs() <= 1.0 && uv.y.abs() <= 1.0, "{n} → {uv}");
            let back = oct_decode(uv.x, uv.y);
            assert!((back - n).length() < 1e-6, "{n} → {uv} → {back}");
        }
        assert_eq!(oct_encode(Vec3::ZERO), Vec2::ZERO);
    }

    #[test]
    fn packing_keeps_the_bits_and_rounds_to_14_bits() {
        for x in [0.0f32, -0.0, 1.0, -1.0, 0.3, -0.71, 1e-20, 0.999_999_9, 0.123_456_79] {
            for bits in [0, 1, 0x155, ID_MASK] {
                let (back, b) = unpack(pack(x, bits));
                assert_eq!(b, bits);
                assert!((back - x).abs() <= x.abs() * 2f32.powi(-14), "{x} → {back}");
            }
        }
        let c = Rgb::new(pack(0.25, 0x2A5), pack(-0.5, 0x0F0), -3.5);
        let (n, d, id, front) = decode(c);
        assert_eq!((d, id, front), (3.5, 0x2A5 << 10 | 0x0F0, false));
        assert!((n - oct_decode(0.25, -0.5)).length() < 1e-7);
    }
}
