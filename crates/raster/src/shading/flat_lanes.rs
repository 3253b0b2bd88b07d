//! Flat shading of the Phong illumination model, eight triangles at a time.
//!
//! The same shading model as [`Flat`](super::Flat) (one colour per triangle: the face
//! normal `n_f = (p1 − p0) × (p2 − p0)`, reversed for a mirroring transform and flipped when
//! the back is seen, the model evaluated at the centroid `(p0 + p1 + p2)/3`), specialised to
//! [`PhongIllumination`] so that triangle setup evaluates the model for eight triangles at
//! once with [`PhongLanes`]'s kernel. The scalar [`Shader::face`] runs the same code on
//! one-triangle lanes, so both give the same colours, bit for bit.

use super::{PhongLanes, ShadeContext, Shader};
use crate::simd::{F32x8, LANES};
use glam::Vec3;
use illume_lighting::{PhongIllumination, Rgb};

/// Flat shading of the Phong illumination model with a batched per-triangle stage.
pub struct FlatLanes<'a> {
    lanes: PhongLanes<'a>,
    mirroring: bool,
}

impl<'a> FlatLanes<'a> {
    /// The shader for one draw.
    pub fn new(ctx: ShadeContext<'a, PhongIllumination>) -> FlatLanes<'a> {
        FlatLanes { mirroring: ctx.mirroring, lanes: PhongLanes::new(ctx) }
    }

    /// The centroid and the (unnormalized) normal of the side the camera sees.
    #[inline(always)]
    fn centroid_and_normal(&self, p: [&Vec3; 3], front: bool) -> (Vec3, Vec3) {
        let centroid = (*p[0] + *p[1] + *p[2]) / 3.0;
        let cross = (*p[1] - *p[0]).cross(*p[2] - *p[0]);
        // The CCW normal points out of the front side; mirroring reverses the winding.
        let out_of_front = if self.mirroring { -cross } else { cross };
        (centroid, if front { out_of_front } else { -out_of_front })
    }
}

impl Shader for FlatLanes<'_> {
    type Vertex = Vec3;
    type Face = Rgb;
    type Varying = ();
    const FACE_BATCHED: bool = true;

    #[inline]
    fn vertex(&self, world_position: Vec3, _world_normal: Vec3) -> Vec3 {
        world_position
    }

    #[inline]
    fn face(&self, p: [&Vec3; 3], front: bool) -> Rgb {
        let (c, n) = self.centroid_and_normal(p, front);
        let [r, g, b] = self.lanes.shade::<f32>(c.to_array(), n.to_array());
        Rgb::new(r, g, b)
    }

    #[inline]
    fn faces(&self, corners: [[&Vec3; 3]; LANES], front: [bool; LANES]) -> [Rgb; LANES] {
        let cn: [(Vec3, Vec3); LANES] =
            std::array::from_fn(|k| self.centroid_and_normal(corners[k], front[k]));
        let c = [0, 1, 2].map(|i| F32x8::new(std::array::from_fn(|k| cn[k].0[i])));
        let n = [0, 1, 2].map(|i| F32x8::new(std::array::from_fn(|k| cn[k].1[i])));
        let out = self.lanes.shade::<F32x8>(c, n).map(|v| v.to_array());
        std::array::from_fn(|k| Rgb::new(out[0][k], out[1][k], out[2][k]))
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
