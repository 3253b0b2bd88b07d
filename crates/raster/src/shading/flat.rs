//! Flat shading: one colour per triangle, from its face normal, at its centroid.
//!
//! `n_f = normalize((p1 − p0) × (p2 − p0))` in world space ([`face_normal`]: reversed for a
//! mirroring transform; here also flipped when the back is seen), the reflection model is
//! evaluated once at `(p0 + p1 + p2) / 3`, and every pixel of the triangle gets that colour.
//! Where the model is [batched](ReflectionModel::BATCHED), triangle setup evaluates it for
//! eight triangles at once ([`Shader::faces`]), with the same code as one. A textured
//! material is sampled once per triangle too, at the centroid's texture coordinates
//! `(uv0 + uv1 + uv2)/3` (in each of the mesh's sets; each texture reads its own through
//! its transform), from the texture's base level (the triangle's one colour has no
//! screen-space footprint to pick a level by), with the corners' mean vertex colour and
//! tangent (the normal map tilts the face normal), and an alpha mask keeps or discards the
//! whole triangle by the alpha there (per-pixel blending blends it with that alpha).

use super::{face_normal, At, ShadeContext, Shader, VertexInput};
use crate::simd::{Lane, Simd8, Vec3s, Vector, LANES};
use glam::{Vec3, Vec4};
use illume_lighting::{ReflectionModel, Rgb};

/// The flat shading model.
pub struct Flat<'a, R> {
    /// The scene and object as the reflection model sees them.
    pub ctx: ShadeContext<'a, R>,
}

/// A flat-shaded triangle: its one colour, whether an alpha mask keeps it, and its alpha.
#[derive(Clone, Copy, Debug)]
pub struct FlatFace {
    /// The colour of every pixel.
    pub color: Rgb,
    /// Whether it is drawn.
    pub kept: bool,
    /// The alpha at the centroid where the object blends per pixel (else 1).
    pub alpha: f32,
}

/// The centroid, the (unnormalized) normal of the side the camera sees, and the mean of
/// the corners' inputs.
struct Centroid {
    position: Vec3,
    normal: Vec3,
    input: VertexInput,
}

impl FlatFace {
    /// Its colour in every lane (what each of its fragments gets).
    #[inline(always)]
    fn color_lanes<W: Simd8>(&self) -> [W; 3] {
        [W::splat(self.color.r), W::splat(self.color.g), W::splat(self.color.b)]
    }
}

/// The faces of eight triangles of an object without maps, from each one's centroid and
/// the normal of its seen side (`pn(k)` for lane k): the model at the centroids, nothing
/// masked, alpha 1. What both [`Flat`] (given such a context) and [`FlatPlain`] batch.
#[inline(always)]
fn plain_faces<W: Simd8, R: ReflectionModel>(
    ctx: &ShadeContext<'_, R>,
    pn: impl Fn(usize) -> (Vec3, Vec3),
) -> [FlatFace; LANES] {
    let pn: [(Vec3, Vec3); LANES] = std::array::from_fn(pn);
    let colors = ctx.shade::<W>(Vec3s::from_fn(|k| pn[k].0), Vec3s::from_fn(|k| pn[k].1));
    std::array::from_fn(|k| FlatFace { color: colors.lane(k), kept: true, alpha: 1.0 })
}

/// The centroid of the triangle with corners `p` and the (unnormalized) normal of the side
/// the camera sees (`front` or not), for a transform that mirrors or not.
#[inline(always)]
fn centroid_and_normal(p: [Vec3; 3], mirroring: bool, front: bool) -> (Vec3, Vec3) {
    let out_of_front = face_normal(p, mirroring);
    ((p[0] + p[1] + p[2]) / 3.0, if front { out_of_front } else { -out_of_front })
}

impl<R> Flat<'_, R> {
    /// The centroid and the (unnormalized) normal of the side the camera sees.
    #[inline(always)]
    fn position_and_normal(&self, c: [&(Vec3, VertexInput); 3], front: bool) -> (Vec3, Vec3) {
        centroid_and_normal(c.map(|c| c.0), self.ctx.mirroring, front)
    }

    #[inline(always)]
    fn centroid(&self, c: [&(Vec3, VertexInput); 3], front: bool) -> Centroid {
        let (position, normal) = self.position_and_normal(c, front);
        let mean4 = |f: fn(&VertexInput) -> Vec4| (f(&c[0].1) + f(&c[1].1) + f(&c[2].1)) / 3.0;
        let uv = (c[0].1.uv + c[1].1.uv + c[2].1.uv) / 3.0;
        let uv1 = (c[0].1.uv1 + c[1].1.uv1 + c[2].1.uv1) / 3.0;
        let mut tangent = mean4(|v| v.tangent);
        if !front {
            tangent = -tangent;
        }
        let input = VertexInput { uv, uv1, color: mean4(|v| v.color), tangent };
        Centroid { position, normal, input }
    }

    /// The sampling point of `L::N` centroids ([`At::of_inputs`]).
    #[inline(always)]
    fn at<L: Lane>(&self, input: impl Fn(usize) -> VertexInput) -> (At<L>, L) {
        At::of_inputs(self.ctx.vertex_colors, self.ctx.tangents, input)
    }
}

impl<R: ReflectionModel> Shader for Flat<'_, R> {
    /// World position and the vertex's inputs.
    type Vertex = (Vec3, VertexInput);
    type Face = FlatFace;
    type Varying = ();
    const FACE_BATCHED: bool = R::BATCHED;

    #[inline]
    fn vertex(&self, world_position: Vec3, _world_normal: Vec3) -> (Vec3, VertexInput) {
        (world_position, VertexInput::default())
    }

    #[inline]
    fn vertex_uv(
        &self,
        world_position: Vec3,
        _world_normal: Vec3,
        input: &VertexInput,
    ) -> (Vec3, VertexInput) {
        (world_position, *input)
    }

    #[inline]
    fn face(&self, c: [&(Vec3, VertexInput); 3], front: bool) -> FlatFace {
        let cn = self.centroid(c, front);
        let (at, alpha) = self.at::<f32>(|_| cn.input);
        let color = self.ctx.shade_at::<f32>(cn.position, cn.normal, &at);
        let kept = !self.ctx.masks() || self.ctx.kept(&at, alpha);
        FlatFace { color, kept, alpha: if self.ctx.blends() { self.ctx.alpha(&at, alpha) } else { 1.0 } }
    }

    #[inline(always)]
    fn faces<W: Simd8>(
        &self,
        corners: [[&(Vec3, VertexInput); 3]; LANES],
        front: [bool; LANES],
    ) -> [FlatFace; LANES] {
        if self.ctx.maps.is_none() {
            // Without maps nothing reads the corners' inputs (ShadeContext::shade_at shades
            // position and normal alone, nothing masks, the alpha is 1): no means to take.
            return plain_faces::<W, R>(&self.ctx, |k| self.position_and_normal(corners[k], front[k]));
        }
        let cn: [Centroid; LANES] = std::array::from_fn(|k| self.centroid(corners[k], front[k]));
        let (at, alpha) = self.at::<W>(|k| cn[k].input);
        let colors =
            self.ctx.shade_at::<W>(Vec3s::from_fn(|k| cn[k].position), Vec3s::from_fn(|k| cn[k].normal), &at);
        let kept = if self.ctx.masks() { self.ctx.kept(&at, alpha).bitmask() } else { u32::MAX };
        let alpha = if self.ctx.blends() { self.ctx.alpha(&at, alpha) } else { W::splat(1.0) };
        std::array::from_fn(|k| FlatFace {
            color: colors.lane(k),
            kept: kept & (1 << k) != 0,
            alpha: alpha.lane(k),
        })
    }

    #[inline]
    fn varying(&self, _v: &(Vec3, VertexInput), _front: bool) {}

    #[inline]
    fn blend(_v: &[(); 3], _w: [f32; 3]) {}

    #[inline]
    fn fragment(&self, face: &FlatFace, _c: &[(); 3], _b: [f32; 3]) -> Rgb {
        face.color
    }

    #[inline(always)]
    fn fragment_lanes<W: Simd8>(&self, face: &FlatFace, _c: &[(); 3], _b: [W; 3]) -> [W; 3] {
        face.color_lanes()
    }

    #[inline(always)]
    fn masks(&self) -> bool {
        self.ctx.masks()
    }

    #[inline(always)]
    fn kept(&self, face: &FlatFace, _c: &[(); 3], _b: [f32; 3]) -> bool {
        face.kept
    }

    #[inline(always)]
    fn kept_lanes<W: Simd8>(&self, face: &FlatFace, _c: &[(); 3], _b: [W; 3]) -> u32 {
        if face.kept {
            u32::MAX
        } else {
            0
        }
    }

    #[inline(always)]
    fn blends(&self) -> bool {
        self.ctx.blends()
    }

    #[inline(always)]
    fn alpha(&self, face: &FlatFace, _c: &[(); 3], _b: [f32; 3]) -> f32 {
        face.alpha
    }

    #[inline(always)]
    fn alpha_lanes<W: Simd8>(&self, face: &FlatFace, _c: &[(); 3], _b: [W; 3]) -> W {
        W::splat(face.alpha)
    }
}

/// Flat shading of an object without maps (no textures, vertex colours, tangents or alpha):
/// [`Flat`] with vertices that carry their world position alone, not the [`VertexInput`]
/// nothing reads (48 bytes a vertex after the vertex stage, against 112: less for the
/// vertex stage to write and for setup to read back). The same colours, bit for bit: a
/// context without maps shades position and normal alone in [`Flat`] too.
pub struct FlatPlain<'a, R> {
    /// The scene and object as the reflection model sees them (its `maps` are not read).
    pub ctx: ShadeContext<'a, R>,
}

impl<R: ReflectionModel> Shader for FlatPlain<'_, R> {
    /// World position.
    type Vertex = Vec3;
    type Face = FlatFace;
    type Varying = ();
    const FACE_BATCHED: bool = R::BATCHED;

    #[inline]
    fn vertex(&self, world_position: Vec3, _world_normal: Vec3) -> Vec3 {
        world_position
    }

    #[inline]
    fn face(&self, c: [&Vec3; 3], front: bool) -> FlatFace {
        let (position, normal) = centroid_and_normal(c.map(|p| *p), self.ctx.mirroring, front);
        FlatFace { color: self.ctx.shade::<f32>(position, normal), kept: true, alpha: 1.0 }
    }

    #[inline(always)]
    fn faces<W: Simd8>(&self, corners: [[&Vec3; 3]; LANES], front: [bool; LANES]) -> [FlatFace; LANES] {
        plain_faces::<W, R>(&self.ctx, |k| {
            centroid_and_normal(corners[k].map(|p| *p), self.ctx.mirroring, front[k])
        })
    }

    #[inline]
    fn varying(&self, _v: &Vec3, _front: bool) {}

    #[inline]
    fn blend(_v: &[(); 3], _w: [f32; 3]) {}

    #[inline]
    fn fragment(&self, face: &FlatFace, _c: &[(); 3], _b: [f32; 3]) -> Rgb {
        face.color
    }

    #[inline(always)]
    fn fragment_lanes<W: Simd8>(&self, face: &FlatFace, _c: &[(); 3], _b: [W; 3]) -> [W; 3] {
        face.color_lanes()
    }
}
