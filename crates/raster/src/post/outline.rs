//! Outlines: the edges of the image, found in the G-buffer and drawn in one colour.
//!
//! **Edges** lie between two neighbouring samples p and q (left/right or above/below) of the
//! supersampled target when at least one of their objects is outlined and
//!
//! ```text
//! silhouette  one of them is background; or they are one object, one side sees its front and
//!             the other its back; or there is a depth jump:
//!                 min(|n_p·(Q − P)|, |n_q·(P − Q)|) > 2 px · min(d_p, d_q)
//! border      they are two different objects
//! crease      one object, same side, n_p·n_q < cos θ_crease
//! ```
//!
//! with P, Q the view-space points (from the linear depth d and the sample's ray), n the face
//! normals and "px" the size of one output pixel at unit depth, `2 / (P₁₁ · height)`. The
//! depth-jump test measures how far each point lies from the other's plane, so a plane seen at
//! a grazing angle (whose depth changes fast but smoothly) has no edge, while a surface in
//! front of another does. Every kind can be switched off ([`OutlineEdges`]).
//!
//! **Width.** The line is centred on the edges and `w = width · s` samples wide (`s×s`
//! samples per pixel), so it is `width` output pixels wide whatever the supersampling, and
//! the resolve anti-aliases it. Each edge has an owner, the nearer of p and q (the occluder;
//! ties go to the sample that comes first). A sample is on the line when, with `r = (w − 1)/2`,
//!
//! ```text
//! D_own ≤ max(r, 0)   or   D_other < r
//! ```
//!
//! where `D_own` is its distance to the nearest owner sample and `D_other` to the nearest
//! non-owner sample (exact Euclidean distance transforms, [`super::distance`]). Across a
//! horizontal or vertical edge this covers exactly `w` samples for an integer `w`: `w/2` on
//! each side, or for an odd `w` the extra one on the owner's side (so a 1-pixel line at one
//! sample per pixel lies on the occluder). A line is never thinner than one sample.

use super::distance::squared_distances;
use super::gbuffer::GBuffer;
use crate::framebuffer::Framebuffer;
use glam::{Mat4, Vec3};
use illume_scene::{Outline, OutlineEdges};
use rayon::prelude::*;

/// The smallest depth jump that is a silhouette, in output pixels at the nearer depth.
pub const DEPTH_JUMP_PIXELS: f32 = 2.0;

/// Draws the outlines into `fb` (before the resolve). `outlined[id]` says whether object
/// `id` is outlined (`outlined[0]`, the background, is false); `grid` is `s`.
pub fn draw_outlines(
    fb: &mut Framebuffer,
    g: &GBuffer,
    outlined: &[bool],
    style: &Outline,
    clip_from_view: Mat4,
    grid: u32,
) {
    let mask = outline_mask(g, outlined, style, clip_from_view, grid);
    fb.fill_where(&mask, style.color);
}

/// Which samples are on a line, row-major.
pub fn outline_mask(
    g: &GBuffer,
    outlined: &[bool],
    style: &Outline,
    clip_from_view: Mat4,
    grid: u32,
) -> Vec<bool> {
    let (w, h) = (g.width as usize, g.height as usize);
    let test = EdgeTest::new(g, outlined, style, clip_from_view, grid);
    let mut own = vec![false; w * h];
    let mut other = vec![false; w * h];
    own.par_chunks_mut(w).zip(other.par_chunks_mut(w)).enumerate().for_each(|(y, (own, other))| {
        for x in 0..w {
            let i = y * w + x;
            let mut visit = |j: usize| {
                if test.is_edge(i, j) {
                    if test.owner(i, j) == i {
                        own[x] = true;
                    } else {
                        other[x] = true;
                    }
                }
            };
            if x > 0 {
                visit(i - 1);
            }
            if x + 1 < w {
                visit(i + 1);
            }
            if y > 0 {
                visit(i - w);
            }
            if y + 1 < h {
                visit(i + w);
            }
        }
    });
    let d_own = squared_distances(&own, w, h);
    let d_other = squared_distances(&other, w, h);
    let r = (style.width * grid as f32 - 1.0) * 0.5;
    let r_own2 = r.max(0.0).powi(2);
    let r_other2 = if r > 0.0 { r * r } else { -1.0 };
    d_own.par_iter().zip(d_other.par_iter()).map(|(&a, &b)| a <= r_own2 || b < r_other2).collect()
}

/// The edge test between two samples; everything per render precomputed.
struct EdgeTest<'a> {
    g: &'a GBuffer,
    outlined: &'a [bool],
    edges: OutlineEdges,
    cos_crease: f32,
    /// View-space x and y per unit depth at NDC ±1: `1/P₀₀`, `1/P₁₁`.
    half_extent: [f32; 2],
    /// The depth-jump threshold per unit depth.
    jump_per_depth: f32,
}

impl<'a> EdgeTest<'a> {
    fn new(
        g: &'a GBuffer,
        outlined: &'a [bool],
        style: &Outline,
        clip_from_view: Mat4,
        grid: u32,
    ) -> EdgeTest<'a> {
        let (p00, p11) = (clip_from_view.x_axis.x, clip_from_view.y_axis.y);
        let height_px = g.height as f32 / grid as f32;
        EdgeTest {
            g,
            outlined,
            edges: style.edges,
            cos_crease: style.crease_angle_deg.to_radians().cos(),
            half_extent: [1.0 / p00, 1.0 / p11],
            jump_per_depth: DEPTH_JUMP_PIXELS * 2.0 / (p11 * height_px),
        }
    }

    /// The view-space point seen at sample `i`.
    #[inline]
    fn position(&self, i: usize) -> Vec3 {
        let w = self.g.width as usize;
        let (x, y) = ((i % w) as f32 + 0.5, (i / w) as f32 + 0.5);
        let ndc_x = 2.0 * x / self.g.width as f32 - 1.0;
        let ndc_y = 1.0 - 2.0 * y / self.g.height as f32;
        let d = self.g.depth[i];
        Vec3::new(ndc_x * d * self.half_extent[0], ndc_y * d * self.half_extent[1], -d)
    }

    /// Whether each point lies farther than the threshold from the other's plane.
    #[inline]
    fn depth_jump(&self, i: usize, j: usize) -> bool {
        let (p, q) = (self.position(i), self.position(j));
        let (np, nq) = (self.g.normal[i], self.g.normal[j]);
        let gap = np.dot(q - p).abs().min(nq.dot(p - q).abs());
        gap > self.jump_per_depth * self.g.depth[i].min(self.g.depth[j])
    }

    #[inline]
    fn is_edge(&self, i: usize, j: usize) -> bool {
        let (a, b) = (self.g.id[i], self.g.id[j]);
        if a == 0 && b == 0 {
            return false;
        }
        if !(self.outlined[a as usize] || self.outlined[b as usize]) {
            return false;
        }
        if a == 0 || b == 0 {
            return self.edges.silhouettes;
        }
        if a != b {
            return self.edges.borders || (self.edges.silhouettes && self.depth_jump(i, j));
        }
        if self.g.front[i] != self.g.front[j] {
            return self.edges.silhouettes;
        }
        (self.edges.silhouettes && self.depth_jump(i, j))
            || (self.edges.creases && self.g.normal[i].dot(self.g.normal[j]) < self.cos_crease)
    }

    /// The nearer of the two samples (the first on a tie).
    #[inline]
    fn owner(&self, i: usize, j: usize) -> usize {
        let (di, dj) = (self.g.depth[i], self.g.depth[j]);
        if di < dj || (di == dj && i < j) {
            i
        } else {
            j
        }
    }
}
