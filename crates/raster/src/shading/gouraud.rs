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
//! coordinates, from the texture's base level (a vertex has no screen-space footprint to
//! pick a level by); the colours, texture included, are then interpolated.

use super::{blend_rgb, ShadeContext, Shader};
use crate::simd::{F32x8, Lane, Vec3x8, Vector, LANES};
use glam::{Vec2, Vec3};
use illume_lighting::{ReflectionModel, Rgb};

/// The Gouraud shading model.
pub struct Gouraud<'a, R> {
    /// The scene and object as the reflection model sees them.
    pub ctx: ShadeContext<'a, R>,
    /// Also light vertices with the flipped normal (needed unless back faces are culled).
    pub two_sided: bool,
}

/// A vertex's colours for its front and back side.
#[derive(Clone, Copy, Debug)]
pub struct VertexColors {
    pub(crate) front: Rgb,
    pub(crate) back: Rgb,
}

impl<R: ReflectionModel> Gouraud<'_, R> {
    /// Front and back colours of `L::N` vertices.
    #[inline(always)]
    fn colors<L: Lane>(&self, p: L::Vec3, n: L::Vec3, uv: [L; 2]) -> (Rgb<L>, Rgb<L>) {
        let base = L::splat(0.0);
        let front = self.ctx.shade_at::<L>(p, n, uv, base);
        let back = if self.two_sided { self.ctx.shade_at::<L>(p, -n, uv, base) } else { front };
        (front, back)
    }
}

impl<R: ReflectionModel> Shader for Gouraud<'_, R> {
    type Vertex = VertexColors;
    type Face = ();
    type Varying = Rgb;
    const VERTEX_BATCHED: bool = R::BATCHED;

    #[inline]
    fn vertex(&self, world_position: Vec3, world_normal: Vec3) -> VertexColors {
        self.vertex_uv(world_position, world_normal, Vec2::ZERO)
    }

    #[inline]
    fn vertex_uv(&self, world_position: Vec3, world_normal: Vec3, uv: Vec2) -> VertexColors {
        let (front, back) = self.colors::<f32>(world_position, world_normal, [uv.x, uv.y]);
        VertexColors { front, back }
    }

    #[inline]
    fn vertices(&self, p: [Vec3; LANES], n: [Vec3; LANES]) -> [VertexColors; LANES] {
        self.vertices_uv(p, n, [Vec2::ZERO; LANES])
    }

    #[inline]
    fn vertices_uv(&self, p: [Vec3; LANES], n: [Vec3; LANES], uv: [Vec2; LANES]) -> [VertexColors; LANES] {
        let uv = [F32x8::from_fn(|k| uv[k].x), F32x8::from_fn(|k| uv[k].y)];
        let (f, b) = self.colors::<F32x8>(Vec3x8::from_fn(|k| p[k]), Vec3x8::from_fn(|k| n[k]), uv);
        std::array::from_fn(|k| VertexColors { front: f.lane(k), back: b.lane(k) })
    }

    #[inline]
    fn face(&self, _c: [&VertexColors; 3], _front: bool) {}

    #[inline]
    fn varying(&self, v: &VertexColors, front: bool) -> Rgb {
        if front {
            v.front
        } else {
            v.back
        }
    }

    #[inline]
    fn blend(v: &[Rgb; 3], w: [f32; 3]) -> Rgb {
        blend_rgb(*v, w)
    }

    #[inline]
    fn fragment(&self, _face: &(), c: &[Rgb; 3], b: [f32; 3]) -> Rgb {
        blend_rgb(*c, b)
    }
}
