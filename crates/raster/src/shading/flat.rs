//! Flat shading: one colour per triangle, from its face normal, at its centroid.
//!
//! `n_f = normalize((p1 − p0) × (p2 − p0))` in world space ([`face_normal`]: reversed for a
//! mirroring transform; here also flipped when the back is seen), the reflection model is
//! evaluated once at `(p0 + p1 + p2) / 3`, and every pixel of the triangle gets that colour.
//! Where the model is [batched](ReflectionModel::BATCHED), triangle setup evaluates it for
//! eight triangles at once ([`Shader::faces`]), with the same code as one. A textured
//! material is sampled once per triangle too, at the centroid's texture coordinates
//! `(uv0 + uv1 + uv2)/3`, from the texture's base level (the triangle's one colour has no
//! screen-space footprint to pick a level by).

use super::{face_normal, ShadeContext, Shader};
use crate::simd::{F32x8, Lane, Vec3x8, Vector, LANES};
use glam::{Vec2, Vec3};
use illume_lighting::{ReflectionModel, Rgb};

/// The flat shading model.
pub struct Flat<'a, R> {
    /// The scene and object as the reflection model sees them.
    pub ctx: ShadeContext<'a, R>,
}

impl<R> Flat<'_, R> {
    /// The centroid, the (unnormalized) normal of the side the camera sees and the
    /// centroid's texture coordinates.
    #[inline(always)]
    fn centroid_and_normal(&self, c: [&(Vec3, Vec2); 3], front: bool) -> (Vec3, Vec3, Vec2) {
        let p = c.map(|c| c.0);
        let centroid = (p[0] + p[1] + p[2]) / 3.0;
        let out_of_front = face_normal(p, self.ctx.mirroring);
        let uv = (c[0].1 + c[1].1 + c[2].1) / 3.0;
        (centroid, if front { out_of_front } else { -out_of_front }, uv)
    }
}

impl<R: ReflectionModel> Shader for Flat<'_, R> {
    /// World position and texture coordinates.
    type Vertex = (Vec3, Vec2);
    type Face = Rgb;
    type Varying = ();
    const FACE_BATCHED: bool = R::BATCHED;

    #[inline]
    fn vertex(&self, world_position: Vec3, _world_normal: Vec3) -> (Vec3, Vec2) {
        (world_position, Vec2::ZERO)
    }

    #[inline]
    fn vertex_uv(&self, world_position: Vec3, _world_normal: Vec3, uv: Vec2) -> (Vec3, Vec2) {
        (world_position, uv)
    }

    #[inline]
    fn face(&self, c: [&(Vec3, Vec2); 3], front: bool) -> Rgb {
        let (centroid, normal, uv) = self.centroid_and_normal(c, front);
        self.ctx.shade_at::<f32>(centroid, normal, [uv.x, uv.y], 0.0)
    }

    #[inline]
    fn faces(&self, corners: [[&(Vec3, Vec2); 3]; LANES], front: [bool; LANES]) -> [Rgb; LANES] {
        let cn: [(Vec3, Vec3, Vec2); LANES] =
            std::array::from_fn(|k| self.centroid_and_normal(corners[k], front[k]));
        let uv = [F32x8::from_fn(|k| cn[k].2.x), F32x8::from_fn(|k| cn[k].2.y)];
        let colors = self.ctx.shade_at::<F32x8>(
            Vec3x8::from_fn(|k| cn[k].0),
            Vec3x8::from_fn(|k| cn[k].1),
            uv,
            F32x8::splat(0.0),
        );
        std::array::from_fn(|k| colors.lane(k))
    }

    #[inline]
    fn varying(&self, _v: &(Vec3, Vec2), _front: bool) {}

    #[inline]
    fn blend(_v: &[(); 3], _w: [f32; 3]) {}

    #[inline]
    fn fragment(&self, face: &Rgb, _c: &[(); 3], _b: [f32; 3]) -> Rgb {
        *face
    }
}
