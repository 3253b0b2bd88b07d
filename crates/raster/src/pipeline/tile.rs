//! The fast pixel loop over one tile: SIMD edge functions, a SIMD depth test before any
//! shading (and, for a masked material, [`Shader::kept_lanes`] before the depth write; for a
//! material that blends per fragment, [`Shader::alpha_lanes`]), and the pixels that pass
//! shaded one by one ([`PerPixel`]) or packed into full lanes ([`Packed`]), each written
//! with its alpha.

use super::bin::Chunk;
use super::edges::Edges;
use super::reference::{depth_and_weights, for_each_covered, fragment_alpha, write};
use super::setup::Setup;
use crate::framebuffer::{Samples, Tile};
use crate::shading::{Attributes, LaneShader, Shader};
use crate::simd::{F32x8, I32x8, LANES};
use illume_lighting::Rgb;

/// Where the fast pixel loop sends the pixels of a triangle that passed the depth test.
pub(super) trait Sink<S: Shader> {
    /// The pixels of the bits `k` of `bits`, of triangle `s` (lane k's sample: `at + k` for
    /// k < 4, `at_hi + k − 4` for the others), with perspective-correct barycentrics `b` and
    /// alpha `alpha` (1: opaque) per lane.
    #[allow(clippy::too_many_arguments)]
    fn span(
        &mut self,
        shader: &S,
        s: &Setup<S>,
        at: usize,
        at_hi: usize,
        bits: u32,
        b: [F32x8; 3],
        alpha: F32x8,
        color: &mut [Rgb],
    );
    /// One pixel `at` (the 64-bit fallback loop).
    fn one(&mut self, shader: &S, s: &Setup<S>, at: usize, b: [f32; 3], alpha: f32, color: &mut [Rgb]);
    /// Shades and writes whatever is still waiting.
    fn flush(&mut self, shader: &S, color: &mut [Rgb]);
}

/// Shades each pixel as it comes, with [`Shader::fragment`].
pub(super) struct PerPixel;

impl<S: Shader> Sink<S> for PerPixel {
    #[inline(always)]
    fn span(
        &mut self,
        shader: &S,
        s: &Setup<S>,
        at: usize,
        at_hi: usize,
        bits: u32,
        b: [F32x8; 3],
        alpha: F32x8,
        color: &mut [Rgb],
    ) {
        // The eight fragments at once (per lane what Shader::fragment gives), written one
        // by one.
        let c = shader.fragment_lanes(&s.face, &s.vary, b).map(|v| v.to_array());
        let alpha = alpha.to_array();
        let mut bits = bits;
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            write(color, lane_at(at, at_hi, k), Rgb::new(c[0][k], c[1][k], c[2][k]), alpha[k]);
        }
    }

    #[inline(always)]
    fn one(&mut self, shader: &S, s: &Setup<S>, at: usize, b: [f32; 3], alpha: f32, color: &mut [Rgb]) {
        write(color, at, shader.fragment(&s.face, &s.vary, b), alpha);
    }

    #[inline(always)]
    fn flush(&mut self, _shader: &S, _color: &mut [Rgb]) {}
}

/// For [`LaneShader`]s: the attributes are interpolated eight pixels at a time, the pixels
/// that passed are packed (from any number of triangles) into full lanes, and shaded
/// [`LANES`] at a time; colours are written (with each pixel's alpha) in the order the
/// pixels arrived.
pub(super) struct Packed<A: Attributes> {
    pub(super) attrs: A::Packed,
    pub(super) at: [usize; LANES],
    pub(super) alpha: [f32; LANES],
    pub(super) len: usize,
}

impl<A: Attributes> Packed<A> {
    /// An empty sink.
    pub(super) fn new() -> Packed<A> {
        Packed { attrs: A::empty(), at: [0; LANES], alpha: [1.0; LANES], len: 0 }
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn push_lane<S: LaneShader<Attributes = A>>(
        &mut self,
        shader: &S,
        a: &A::Packed,
        k: usize,
        at: usize,
        alpha: f32,
        color: &mut [Rgb],
    ) {
        A::copy_lane(&mut self.attrs, self.len, a, k);
        self.at[self.len] = at;
        self.alpha[self.len] = alpha;
        self.len += 1;
        if self.len == LANES {
            self.shade(shader, color);
        }
    }

    #[inline(always)]
    fn shade<S: LaneShader<Attributes = A>>(&mut self, shader: &S, color: &mut [Rgb]) {
        // Spare lanes repeat the last pixel.
        let n = self.len;
        A::repeat_last(&mut self.attrs, n);
        let c = shader.shade_lanes(A::load(&self.attrs)).map(|v| v.to_array());
        for (k, &at) in self.at[..n].iter().enumerate() {
            write(color, at, Rgb::new(c[0][k], c[1][k], c[2][k]), self.alpha[k]);
        }
        self.len = 0;
    }
}

impl<S: LaneShader> Sink<S> for Packed<S::Attributes> {
    #[inline(always)]
    fn span(
        &mut self,
        shader: &S,
        s: &Setup<S>,
        at: usize,
        at_hi: usize,
        bits: u32,
        b: [F32x8; 3],
        alpha: F32x8,
        color: &mut [Rgb],
    ) {
        let a = shader.attributes(&s.face, &s.vary, b).store();
        let alpha = alpha.to_array();
        let mut bits = bits;
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            self.push_lane(shader, &a, k, lane_at(at, at_hi, k), alpha[k], color);
        }
    }

    #[inline(always)]
    fn one(&mut self, shader: &S, s: &Setup<S>, at: usize, b: [f32; 3], alpha: f32, color: &mut [Rgb]) {
        let a = shader.attributes(&s.face, &s.vary, b.map(F32x8::splat)).store();
        self.push_lane(shader, &a, 0, at, alpha, color);
    }

    #[inline(always)]
    fn flush(&mut self, shader: &S, color: &mut [Rgb]) {
        if self.len > 0 {
            self.shade(shader, color);
        }
    }
}

/// The fast pixel loop: rows of [`LANES`] pixels with 32-bit SIMD edge functions where the
/// triangle's values fit (nearly always; else the 64-bit scalar loop), a SIMD depth test
/// before any shading, and the pixels that pass handed to `sink`.
pub(super) fn raster_tile<S: Shader, K: Sink<S>>(
    shader: &S,
    tile: &mut Tile,
    index: usize,
    chunks: &[Chunk<S>],
    opacity: f32,
    sink: &mut K,
) {
    let rect = [tile.x0, tile.y0, tile.x0 + tile.width - 1, tile.y0 + tile.height - 1];
    let (tx0, ty0, tw) = (tile.x0, tile.y0, tile.width);
    let Samples { depth, color } = tile.samples_mut();
    // Blended (transparent) draws test depth but do not write it; those that blend per
    // fragment take each fragment's alpha from the shader.
    let per_fragment = shader.blends();
    let opaque = opacity >= 1.0 && !per_fragment;
    let masks = shader.masks();
    for chunk in chunks {
        for &i in chunk.bin(index) {
            let s = &chunk.setups[i as usize];
            let e = &s.edges;
            let x0 = e.bbox[0].max(rect[0]);
            let x1 = e.bbox[2].min(rect[2]);
            let y0 = e.bbox[1].max(rect[1]);
            let y1 = e.bbox[3].min(rect[3]);
            if x0 > x1 || y0 > y1 {
                continue;
            }
            // The last lane the rows reach: x0 + 8k − 1 ≥ x1.
            let x_end = x0 + ((x1 - x0) / LANES as i32 + 1) * LANES as i32 - 1;
            if !e.small && !fits_i32(e, [x0, y0, x_end, y1]) {
                for_each_covered(e, [x0, y0, x1, y1], |x, y, l| {
                    let idx = ((y - ty0) * tw + (x - tx0)) as usize;
                    let (z, b) = depth_and_weights(s, l);
                    if z < depth[idx] && (!masks || shader.kept(&s.face, &s.vary, b)) {
                        let alpha = fragment_alpha(shader, s, b, opacity, per_fragment);
                        if opaque {
                            depth[idx] = z;
                        } else if alpha.is_nan() || alpha <= 0.0 {
                            // α = 0 leaves the sample as it was.
                            return;
                        }
                        sink.one(shader, s, idx, b, alpha, color);
                    }
                });
                continue;
            }
            let inv_area2 = F32x8::splat(e.inv_area2);
            let bias = e.bias.map(I32x8::splat);
            let sz = s.z.map(F32x8::splat);
            let siw = s.inv_w.map(F32x8::splat);
            // One group of eight pixels: lanes 0–3 at `at + k`, lanes 4–7 at `at_hi + k − 4`
            // (a row of eight: at_hi = at + 4; two rows of four: the next row's), with the
            // biased edge values `ev` and the lanes inside the triangle, `inside` (≠ 0).
            let mut group = |ev: [I32x8; 3], inside: u32, at: usize, at_hi: usize| {
                // The fill-rule bias added back: weights that sum to one (Edges::weights).
                let l: [F32x8; 3] = std::array::from_fn(|k| (ev[k] + bias[k]).round_float() * inv_area2);
                let z = l[0] * sz[0] + l[1] * sz[1] + l[2] * sz[2];
                // The eight depths, two loads of four; where one would pass the tile's end,
                // the lanes inside one by one (and zeros).
                let lo = depth.get(at..at + 4);
                let hi = depth.get(at_hi..at_hi + 4);
                let whole = lo.is_some() && hi.is_some();
                let d = match (lo, hi) {
                    (Some(lo), Some(hi)) => {
                        F32x8::new([lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]])
                    }
                    _ => F32x8::new(std::array::from_fn(|k| {
                        if inside >> k & 1 == 1 {
                            depth[lane_at(at, at_hi, k)]
                        } else {
                            0.0
                        }
                    })),
                };
                let pass = inside & z.simd_lt(d).to_bitmask();
                if pass == 0 {
                    return;
                }
                let q = [l[0] * siw[0], l[1] * siw[1], l[2] * siw[2]];
                let inv_sum = F32x8::splat(1.0) / (q[0] + q[1] + q[2]);
                let b = q.map(|q| q * inv_sum);
                // Discarded fragments (alpha masks) leave depth as it was.
                let pass = if masks { pass & shader.kept_lanes(&s.face, &s.vary, b) } else { pass };
                if pass == 0 {
                    return;
                }
                let alpha = if per_fragment {
                    F32x8::splat(opacity) * shader.alpha_lanes(&s.face, &s.vary, b)
                } else {
                    F32x8::splat(opacity)
                };
                // α = 0 leaves the sample as it was.
                let pass = if opaque { pass } else { pass & alpha.simd_gt(F32x8::splat(0.0)).to_bitmask() };
                if pass == 0 {
                    return;
                }
                if opaque && whole {
                    // Two stores of four: the passing lanes' z, the others' depth as it was
                    // read (lanes past the row's end are the next row's samples, written back
                    // unchanged; the tile is this thread's alone).
                    let new = mask_of(pass).select(z, d).to_array();
                    depth[at..at + 4].copy_from_slice(&new[..4]);
                    depth[at_hi..at_hi + 4].copy_from_slice(&new[4..]);
                } else if opaque {
                    let z = z.to_array();
                    let mut bits = pass;
                    while bits != 0 {
                        let k = bits.trailing_zeros() as usize;
                        bits &= bits - 1;
                        depth[lane_at(at, at_hi, k)] = z[k];
                    }
                }
                sink.span(shader, s, at, at_hi, pass, b, alpha, color);
            };
            let inside_of = |ev: &[I32x8; 3]| {
                let all_ge0: F32x8 = wide::bytemuck::cast((ev[0] | ev[1] | ev[2]).simd_gt(I32x8::splat(-1)));
                all_ge0.to_bitmask()
            };
            let mut row = e.at(x0, y0);
            if x1 - x0 < 4 && y1 > y0 && tw >= 4 {
                // The small-triangle path: at most four columns, taken two rows at a time, so
                // that a triangle a few pixels across fills the lanes (a 3×3 box is two groups
                // where rows of eight take three).
                let (sx, sy) = (e.step_x.map(|v| v as i32), e.step_y.map(|v| v as i32));
                let quad: [I32x8; 3] = std::array::from_fn(|k| quad_offsets(sx[k], sy[k]));
                let cols = (1u32 << (x1 - x0 + 1)) - 1;
                let mut y = y0;
                while y <= y1 {
                    let lanes = if y < y1 { cols | cols << 4 } else { cols };
                    let ev: [I32x8; 3] = std::array::from_fn(|k| I32x8::splat(row[k] as i32) + quad[k]);
                    let inside = inside_of(&ev) & lanes;
                    if inside != 0 {
                        let at = ((y - ty0) * tw + (x0 - tx0)) as usize;
                        group(ev, inside, at, at + tw as usize);
                    }
                    row[0] += 2 * e.step_y[0];
                    row[1] += 2 * e.step_y[1];
                    row[2] += 2 * e.step_y[2];
                    y += 2;
                }
                continue;
            }
            let lane_step: [I32x8; 3] = std::array::from_fn(|k| lane_multiples(e.step_x[k] as i32));
            for y in y0..=y1 {
                let row_at = (y - ty0) * tw - tx0;
                let mut ex = row;
                let mut x = x0;
                while x <= x1 {
                    let n = ((x1 - x + 1) as usize).min(LANES);
                    let ev: [I32x8; 3] = std::array::from_fn(|k| I32x8::splat(ex[k] as i32) + lane_step[k]);
                    let inside = inside_of(&ev) & ((1u32 << n) - 1);
                    ex[0] += e.step_x[0] * LANES as i64;
                    ex[1] += e.step_x[1] * LANES as i64;
                    ex[2] += e.step_x[2] * LANES as i64;
                    let at = (row_at + x) as usize;
                    x += LANES as i32;
                    if inside != 0 {
                        group(ev, inside, at, at + 4);
                    }
                }
                row[0] += e.step_y[0];
                row[1] += e.step_y[1];
                row[2] += e.step_y[2];
            }
        }
    }
    sink.flush(shader, color);
}

/// The sample of lane `k` in a group whose lanes 0–3 start at `at` and 4–7 at `at_hi`.
#[inline(always)]
fn lane_at(at: usize, at_hi: usize, k: usize) -> usize {
    if k < 4 {
        at + k
    } else {
        at_hi + k - 4
    }
}

/// The edge-value offsets of two rows of four: lane k at column `k mod 4`, row `k / 4`,
/// `(k mod 4)·sx + (k / 4)·sy`, wrapping as i32 arithmetic does; from three masked splats
/// (SSE2 has no 32-bit lane multiply; the emulated one costs several shuffles).
#[inline(always)]
fn quad_offsets(sx: i32, sy: i32) -> I32x8 {
    let col_bit0 = I32x8::new([0, -1, 0, -1, 0, -1, 0, -1]);
    let col_bit1 = I32x8::new([0, 0, -1, -1, 0, 0, -1, -1]);
    let row = I32x8::new([0, 0, 0, 0, -1, -1, -1, -1]);
    (I32x8::splat(sx) & col_bit0) + (I32x8::splat(sx.wrapping_mul(2)) & col_bit1) + (I32x8::splat(sy) & row)
}

/// `[0, s, 2s, …, 7s]`, wrapping as a 32-bit multiply would: a row of eight is two rows of
/// four whose second starts 4s further.
#[inline(always)]
fn lane_multiples(s: i32) -> I32x8 {
    quad_offsets(s, s.wrapping_mul(4))
}

/// The lanes whose bit is set in `bits` (bit k: lane k), as a float mask.
#[inline(always)]
fn mask_of(bits: u32) -> F32x8 {
    let lane_bit = I32x8::new([1, 2, 4, 8, 16, 32, 64, 128]);
    wide::bytemuck::cast((I32x8::splat(bits as i32) & lane_bit).simd_eq(lane_bit))
}

/// Whether the edge values over the rectangle `r` (inclusive) fit the 32-bit lanes: an
/// edge function is linear, so its extremes are at the corners; 2^30 leaves room for the
/// lane offsets `k·∂E/∂x`, differences of two such values.
#[inline(always)]
pub(super) fn fits_i32(e: &Edges, r: [i32; 4]) -> bool {
    const LIMIT: i64 = 1 << 30;
    // The corners from the first, by the steps across the width and height.
    let (w, h) = ((r[2] - r[0]) as i64, (r[3] - r[1]) as i64);
    let first = e.at(r[0], r[1]);
    (0..3).all(|i| {
        let (a, dx, dy) = (first[i], e.step_x[i] * w, e.step_y[i] * h);
        a.abs() < LIMIT && (a + dx).abs() < LIMIT && (a + dy).abs() < LIMIT && (a + dx + dy).abs() < LIMIT
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_multiples_are_the_lane_index_times_the_step() {
        for s in [0, 1, -1, 7, -256, 123_456, i32::MAX, i32::MIN, 1 << 29] {
            let want: [i32; 8] = std::array::from_fn(|k| (k as i32).wrapping_mul(s));
            assert_eq!(lane_multiples(s).to_array(), want, "step {s}");
        }
    }

    #[test]
    fn quad_offsets_are_column_times_step_x_plus_row_times_step_y() {
        for (sx, sy) in
            [(0, 0), (1, 256), (-7, 3), (123_456, -98_765), (i32::MAX, i32::MIN), (1 << 29, -(1 << 30))]
        {
            let want: [i32; 8] = std::array::from_fn(|k| {
                ((k % 4) as i32).wrapping_mul(sx).wrapping_add(((k / 4) as i32).wrapping_mul(sy))
            });
            assert_eq!(quad_offsets(sx, sy).to_array(), want, "steps {sx}, {sy}");
        }
    }

    /// A small triangle's edge values fit the lanes over its bounding box widened by a row
    /// of lanes, wherever it is (up to the guard band) and however it is oriented, up to the
    /// span bound: so the pixel loop may skip the check for it.
    #[test]
    fn small_triangles_fit_the_lanes_without_a_check() {
        use super::super::edges::{ONE, SMALL_SPAN};
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = |n: i64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % n as u64) as i64
        };
        let size = 1 << 16;
        let mut small = 0;
        for i in 0..200_000 {
            // Corners in a box of span up to SMALL_SPAN (the extremes every eighth time).
            let span = if i % 8 == 0 { SMALL_SPAN } else { 1 + next(SMALL_SPAN) };
            let (ox, oy) = (next((size as i64 - 65) * ONE), next((size as i64 - 65) * ONE));
            let corner = |next: &mut dyn FnMut(i64) -> i64| {
                if i % 8 == 0 {
                    [ox + [0, span][next(2) as usize], oy + [0, span][next(2) as usize]]
                } else {
                    [ox + next(span + 1), oy + next(span + 1)]
                }
            };
            let p = [corner(&mut next), corner(&mut next), corner(&mut next)];
            let Some(e) = Edges::new(p, size, size) else { continue };
            assert!(e.small, "{p:?}");
            small += 1;
            let [x0, y0, x1, y1] = e.bbox;
            assert!(fits_i32(&e, [x0, y0, x1 + LANES as i32 - 1, y1]), "{p:?}");
        }
        assert!(small > 100_000, "{small} triangles tested");
        // Past the span, not small.
        let wide = Edges::new([[0, 0], [SMALL_SPAN + 1, 0], [0, ONE * 4]], size, size).unwrap();
        assert!(!wide.small);
    }

    #[test]
    fn mask_of_sets_exactly_the_lanes_of_the_bits() {
        for bits in 0..256u32 {
            let m = mask_of(bits);
            assert_eq!(m.to_bitmask(), bits);
            let picked = m.select(F32x8::splat(1.0), F32x8::splat(2.0)).to_array();
            for (k, v) in picked.iter().enumerate() {
                assert_eq!(*v, if bits >> k & 1 == 1 { 1.0 } else { 2.0 });
            }
        }
    }
}
