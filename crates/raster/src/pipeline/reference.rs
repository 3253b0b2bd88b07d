//! The reference pixel loop: scalar 64-bit edge functions and one [`Shader::fragment`] per
//! pixel. The fast loop ([`tile`](super::tile)) gives the same image, bit for bit.

use super::bin::Chunk;
use super::edges::Edges;
use super::order::Pass;
use super::setup::{Setup, SetupContext, Triangle};
use crate::framebuffer::{Samples, Tile};
use crate::shading::Shader;
use illume_lighting::Rgb;

/// Calls `f(x, y, l)` for every pixel centre inside the triangle `e` within the inclusive
/// rectangle `rect` = (x0, y0, x1, y1), with `l` its screen-space barycentric coordinates.
#[inline(always)]
pub(crate) fn for_each_covered(e: &Edges, rect: [i32; 4], mut f: impl FnMut(i32, i32, [f32; 3])) {
    let x0 = e.bbox[0].max(rect[0]);
    let x1 = e.bbox[2].min(rect[2]);
    let y0 = e.bbox[1].max(rect[1]);
    let y1 = e.bbox[3].min(rect[3]);
    if x0 > x1 || y0 > y1 {
        return;
    }
    let mut row = e.at(x0, y0);
    for y in y0..=y1 {
        let mut ev = row;
        for x in x0..=x1 {
            if (ev[0] | ev[1] | ev[2]) >= 0 {
                f(x, y, e.weights(ev));
            }
            ev[0] += e.step_x[0];
            ev[1] += e.step_x[1];
            ev[2] += e.step_x[2];
        }
        row[0] += e.step_y[0];
        row[1] += e.step_y[1];
        row[2] += e.step_y[2];
    }
}

/// Depth `z` and perspective-correct barycentrics from screen-space barycentrics `l`
/// (weights ∝ l_i / w_i). The SIMD loop computes the same, in the same order, per lane.
#[inline(always)]
pub(super) fn depth_and_weights<F, V>(s: &Triangle<F, V>, l: [f32; 3]) -> (f32, [f32; 3]) {
    let z = l[0] * s.z[0] + l[1] * s.z[1] + l[2] * s.z[2];
    let q = [l[0] * s.inv_w[0], l[1] * s.inv_w[1], l[2] * s.inv_w[2]];
    let inv_sum = 1.0 / (q[0] + q[1] + q[2]);
    (z, [q[0] * inv_sum, q[1] * inv_sum, q[2] * inv_sum])
}

/// The reference pixel loop: every binned triangle that touches `tile`, in submission
/// order, one pixel and one `fragment` at a time.
pub(super) fn raster_tile_scalar<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    tile: &mut Tile,
    index: usize,
    chunks: &[Chunk<S>],
    opacity: f32,
) {
    let rect = [tile.x0, tile.y0, tile.x0 + tile.width - 1, tile.y0 + tile.height - 1];
    let (tx0, ty0, tw) = (tile.x0, tile.y0, tile.width);
    let Samples { depth, color } = tile.samples_mut();
    let masks = shader.masks();
    let per_fragment = shader.blends();
    let opaque = opacity >= 1.0 && !per_fragment;
    for chunk in chunks {
        let mut triangles = chunk.triangles(index, Pass::All);
        while let Some((t, _, _)) = triangles.next(ctx, |_, _| false) {
            let mut set_up = None;
            let Some(s) = chunk.triangle(t, shader, ctx, &mut set_up) else {
                continue;
            };
            for_each_covered(&s.edges, rect, |x, y, l| {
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
                    write(color, idx, shader.fragment(&s.face, &s.vary, b), alpha);
                }
            });
        }
    }
}

/// A fragment's alpha: the draw's opacity, times the shader's alpha where it blends per
/// fragment ([`Shader::blends`]). The fast loop computes the same per lane.
#[inline(always)]
pub(super) fn fragment_alpha<S: Shader>(
    shader: &S,
    s: &Setup<S>,
    b: [f32; 3],
    opacity: f32,
    per_fragment: bool,
) -> f32 {
    if per_fragment {
        opacity * shader.alpha(&s.face, &s.vary, b)
    } else {
        opacity
    }
}

/// Writes a fragment's colour with alpha α: opaque (`α ≥ 1`) replaces, else
/// `α·C + (1 − α)·C_dst`.
#[inline(always)]
pub(super) fn write(color: &mut [Rgb], idx: usize, c: Rgb, alpha: f32) {
    color[idx] = if alpha >= 1.0 { c } else { c * alpha + color[idx] * (1.0 - alpha) };
}
