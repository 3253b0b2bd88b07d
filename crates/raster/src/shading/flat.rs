//! Flat shading: one colour per triangle, from its face normal, at its centroid.
//!
//! `n_f = normalize((p1 − p0) × (p2 − p0))` in world space (reversed for a mirroring
//! transform, flipped when the back is seen), the reflection model is evaluated once at
//! `(p0 + p1 + p2) / 3`, and every pixel of the triangle gets that colour.

use super::{ShadeContext, Shader};
use glam::Vec3;
use illume_lighting::{ReflectionModel, Rgb};

/// The flat shading model.
pub struct Flat<'a, R> {
    /// The scene and object as the reflection model sees them.
    pub ctx: ShadeContext<'a, R>,
}

impl<R: ReflectionModel> Shader for Flat<'_, R> {
    type Vertex = Vec3;
    type Face = Rgb;
    type Varying = ();

    #[inline]
    fn vertex(&self, world_position: Vec3, _world_normal: Vec3) -> Vec3 {
        world_position
    }

    #[inline]
    fn face(&self, p: [&Vec3; 3], front: bool) -> Rgb {
        let centroid = (*p[0] + *p[1] + *p[2]) / 3.0;
        let cross = (*p[1] - *p[0]).cross(*p[2] - *p[0]);
        // The CCW normal points out of the front side; mirroring reverses the winding.
        let out_of_front = if self.ctx.mirroring { -cross } else { cross };
        let normal = if front { out_of_front } else { -out_of_front };
        self.ctx.shade(centroid, normal)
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
