//! Gouraud shading: lighting per vertex, colours interpolated across the triangle.
//!
//! 1. the vertex normal n_v (from the mesh, or averaged from face normals);
//! 2. the reflection model at each vertex with n_v;
//! 3. the colours interpolated along the edges and scanlines (perspective-correct).
//!
//! With two-sided lighting each vertex is also lit with −n_v, for the triangles whose back
//! the camera sees. Where the model is [batched](ReflectionModel::BATCHED), the vertex
//! stage evaluates it for eight vertices at once ([`Shader::vertices`]), with the same code
//! as one. A textured material is sampled per vertex too, at the vertex's texture
//! coordinates (each texture at its own set's, through its transform), from the texture's base level (a vertex has no screen-space footprint to
//! pick a level by); the colours, texture included, are then interpolated. Vertex colours
//! and a normal map (with the vertex's tangent) apply at the vertex too; the alpha of an
//! alpha mask or of per-pixel blending is taken at the vertices and interpolated, and
//! tested (or blended with) per pixel.

use super::{At, ShadeContext, Shader, VertexInput};
use crate::simd::{Lane, Simd8, Vec3s, Vector, LANES};
use glam::Vec3;
use illume_lighting::{ReflectionModel, Rgb};

/// The Gouraud shading model.
pub struct Gouraud<'a, R> {
    /// The scene and object as the reflection model sees them.
    pub ctx: ShadeContext<'a, R>,
    /// Also light vertices with the flipped normal (needed unless back faces are culled).
    pub two_sided: bool,
}

/// A vertex's colours for its front and back side, and its alpha for a mask or blending.
#[derive(Clone, Copy, Debug)]
pub struct VertexColors {
    pub(crate) front: Rgb,
    pub(crate) back: Rgb,
    pub(crate) alpha: f32,
}

/// What Gouraud shading interpolates: a colour, and the alpha an alpha mask tests (or
/// blending blends with) per pixel.
#[derive(Clone, Copy, Debug)]
pub struct GouraudColor {
    /// The lit colour.
    pub color: Rgb,
    /// `a_f·A_t·A_v·A_d` at the vertex (1 without a mask or blending).
    pub alpha: f32,
}

impl<R: ReflectionModel> Gouraud<'_, R> {
    /// Front and back colours and the mask's alpha of `L::N` vertices.
    #[inline(always)]
    fn colors<L: Lane>(
        &self,
        p: L::Vec3,
        n: L::Vec3,
        input: impl Fn(usize) -> VertexInput,
    ) -> (Rgb<L>, Rgb<L>, L) {
        let (at, vertex_alpha) = At::of_inputs(self.ctx.vertex_colors, self.ctx.tangents, input);
        let (front, back) = if self.two_sided {
            // The back side's frame is the front's turned over: −t, −n and −sign.
            let mut flipped: At<L> = at;
            flipped.tangent = flipped.tangent.map(|(t, sign)| (-t, -sign));
            self.ctx.shade_sides_at::<L>(p, n, &at, &flipped)
        } else {
            let front = self.ctx.shade_at::<L>(p, n, &at);
            (front, front)
        };
        let alpha = match self.ctx.maps {
            Some(m) if m.mask.is_some() || m.blend => m.alpha(&at.coords, vertex_alpha),
            _ => L::splat(1.0),
        };
        (front, back, alpha)
    }
}

impl<R: ReflectionModel> Shader for Gouraud<'_, R> {
    type Vertex = VertexColors;
    type Face = ();
    type Varying = GouraudColor;
    const VERTEX_BATCHED: bool = R::BATCHED;

    #[inline]
    fn vertex(&self, world_position: Vec3, world_normal: Vec3) -> VertexColors {
        self.vertex_uv(world_position, world_normal, &VertexInput::default())
    }

    #[inline]
    fn vertex_uv(&self, world_position: Vec3, world_normal: Vec3, input: &VertexInput) -> VertexColors {
        let (front, back, alpha) = self.colors::<f32>(world_position, world_normal, |_| *input);
        VertexColors { front, back, alpha }
    }

    #[inline(always)]
    fn vertices<W: Simd8>(&self, p: [Vec3; LANES], n: [Vec3; LANES]) -> [VertexColors; LANES] {
        self.vertices_uv::<W>(p, n, [VertexInput::default(); LANES])
    }

    #[inline(always)]
    fn vertices_uv<W: Simd8>(
        &self,
        p: [Vec3; LANES],
        n: [Vec3; LANES],
        input: [VertexInput; LANES],
    ) -> [VertexColors; LANES] {
        let (f, b, a) = self.colors::<W>(Vec3s::from_fn(|k| p[k]), Vec3s::from_fn(|k| n[k]), |k| input[k]);
        std::array::from_fn(|k| VertexColors { front: f.lane(k), back: b.lane(k), alpha: a.lane(k) })
    }

    #[inline]
    fn face(&self, _c: [&VertexColors; 3], _front: bool) {}

    #[inline]
    fn varying(&self, v: &VertexColors, front: bool) -> GouraudColor {
        GouraudColor { color: if front { v.front } else { v.back }, alpha: v.alpha }
    }

    #[inline]
    fn blend(v: &[GouraudColor; 3], w: [f32; 3]) -> GouraudColor {
        GouraudColor {
            color: blend_rgb(v.map(|v| v.color), w),
            alpha: v[0].alpha * w[0] + v[1].alpha * w[1] + v[2].alpha * w[2],
        }
    }

    #[inline]
    fn fragment(&self, _face: &(), c: &[GouraudColor; 3], b: [f32; 3]) -> Rgb {
        blend_rgb(c.map(|v| v.color), b)
    }

    #[inline(always)]
    fn fragment_lanes<W: Simd8>(&self, _face: &(), c: &[GouraudColor; 3], b: [W; 3]) -> [W; 3] {
        let c = blend_rgb(
            [Rgb::<W>::uniform(c[0].color), Rgb::<W>::uniform(c[1].color), Rgb::<W>::uniform(c[2].color)],
            b,
        );
        [c.r, c.g, c.b]
    }

    #[inline(always)]
    fn masks(&self) -> bool {
        self.ctx.masks()
    }

    #[inline(always)]
    fn kept(&self, _face: &(), c: &[GouraudColor; 3], b: [f32; 3]) -> bool {
        let alpha = c[0].alpha * b[0] + c[1].alpha * b[1] + c[2].alpha * b[2];
        self.ctx.maps.and_then(|m| m.mask).is_none_or(|m| alpha >= m.cutoff)
    }

    #[inline(always)]
    fn blends(&self) -> bool {
        self.ctx.blends()
    }

    #[inline(always)]
    fn alpha(&self, _face: &(), c: &[GouraudColor; 3], b: [f32; 3]) -> f32 {
        c[0].alpha * b[0] + c[1].alpha * b[1] + c[2].alpha * b[2]
    }
}

use super::blend_rgb;
