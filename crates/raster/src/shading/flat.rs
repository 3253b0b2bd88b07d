//! Flat shading: one colour per triangle, from its face normal, at its centroid.
//!
//! `n_f = normalize((p1 − p0) × (p2 − p0))` in world space ([`face_normal`]: reversed for a
//! mirroring transform; here also flipped when the back is seen), the reflection model is
//! evaluated once at `(p0 + p1 + p2) / 3`, and every pixel of the triangle gets that colour.
//! Where the model is [batched](ReflectionModel::BATCHED), triangle setup evaluates it for
//! eight triangles at once ([`Shader::faces`]), with the same code as one.

use super::{face_normal, ShadeContext, Shader};
use crate::simd::{F32x8, Vec3x8, Vector, LANES};
use glam::Vec3;
use illume_lighting::{ReflectionModel, Rgb};

/// The flat shading model.
pub struct Flat<'a, R> {
    /// The scene and object as the reflection model sees them.
    pub ctx: ShadeContext<'a, R>,
}

impl<R> Flat<'_, R> {
    /// The centroid and the (unnormalized) normal of the side the camera sees.
    #[inline(always)]
    fn centroid_and_normal(&self, p: [&Vec3; 3], front: bool) -> (Vec3, Vec3) {
        let centroid = (*p[0] + *p[1] + *p[2]) / 3.0;
        let out_of_front = face_normal([*p[0], *p[1], *p[2]], self.ctx.mirroring);
        (centroid, if front { out_of_front } else { -out_of_front })
    }
}

impl<R: ReflectionModel> Shader for Flat<'_, R> {
    type Vertex = Vec3;
    type Face = Rgb;
    type Varying = ();
    const FACE_BATCHED: bool = R::BATCHED;

    #[inline]
    fn vertex(&self, world_position: Vec3, _world_normal: Vec3) -> Vec3 {
        world_position
    }

    #[inline]
    fn face(&self, p: [&Vec3; 3], front: bool) -> Rgb {
        let (centroid, normal) = self.centroid_and_normal(p, front);
        self.ctx.shade::<f32>(centroid, normal)
    }

    #[inline]
    fn faces(&self, corners: [[&Vec3; 3]; LANES], front: [bool; LANES]) -> [Rgb; LANES] {
        let cn: [(Vec3, Vec3); LANES] =
            std::array::from_fn(|k| self.centroid_and_normal(corners[k], front[k]));
        let colors = self.ctx.shade::<F32x8>(Vec3x8::from_fn(|k| cn[k].0), Vec3x8::from_fn(|k| cn[k].1));
        std::array::from_fn(|k| colors.lane(k))
    }

    #[inline]
    fn varying(&self, _v: &Vec3, _front: bool) {}

    #[inline]
    fn blend(_v: &[(); 3], _w: [f32; 3]) {}

    #[inline]
    fn fragment(&self, face: &Rgb, _c: &[(); 3], _b: [f32; 3]) -> Rgb {
        *face
    }
}
