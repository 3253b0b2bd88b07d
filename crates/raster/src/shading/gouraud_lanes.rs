//! Gouraud shading of the Phong illumination model, eight vertices at a time.
//!
//! The same shading model as [`Gouraud`](super::Gouraud) (the model evaluated once per
//! vertex with the vertex normal, and with `−n` for the back side unless back faces are
//! culled; the colours interpolated perspective-correct), specialised to
//! [`PhongIllumination`] so that the vertex stage evaluates the model over [`F32x8`] lanes
//! with [`PhongLanes`]'s kernel: the formulas of `illume_lighting::reflection::phong`, with
//! `x^p` from [`simd::pow`](crate::simd::pow). The scalar [`Shader::vertex`] runs the same
//! code on one-vertex lanes, so both give the same colours, bit for bit.

use super::gouraud::VertexColors;
use super::{blend_rgb, PhongLanes, ShadeContext, Shader};
use crate::simd::{F32x8, Lane, LANES};
use glam::Vec3;
use illume_lighting::{PhongIllumination, Rgb};

/// Gouraud shading of the Phong illumination model with a batched vertex stage.
pub struct GouraudLanes<'a> {
    lanes: PhongLanes<'a>,
    two_sided: bool,
}

impl<'a> GouraudLanes<'a> {
    /// The shader for one draw; `two_sided` also lights each vertex with the flipped normal
    /// (needed unless back faces are culled).
    pub fn new(ctx: ShadeContext<'a, PhongIllumination>, two_sided: bool) -> GouraudLanes<'a> {
        GouraudLanes { lanes: PhongLanes::new(ctx), two_sided }
    }

    /// Front and back colours of `N` vertices.
    #[inline(always)]
    fn colors<L: Lane>(&self, p: [L; 3], n: [L; 3]) -> ([L; 3], [L; 3]) {
        let front = self.lanes.shade(p, n);
        let back = if self.two_sided { self.lanes.shade(p, n.map(|v| -v)) } else { front };
        (front, back)
    }
}

impl Shader for GouraudLanes<'_> {
    type Vertex = VertexColors;
    type Face = ();
    type Varying = Rgb;
    const VERTEX_BATCHED: bool = true;

    #[inline]
    fn vertex(&self, world_position: Vec3, world_normal: Vec3) -> VertexColors {
        let (f, b) = self.colors::<f32>(world_position.to_array(), world_normal.to_array());
        VertexColors { front: Rgb::new(f[0], f[1], f[2]), back: Rgb::new(b[0], b[1], b[2]) }
    }

    #[inline]
    fn vertices(&self, p: [Vec3; LANES], n: [Vec3; LANES]) -> [VertexColors; LANES] {
        let lanes = |v: &[Vec3; LANES]| -> [F32x8; 3] {
            [F32x8::new(v.map(|v| v.x)), F32x8::new(v.map(|v| v.y)), F32x8::new(v.map(|v| v.z))]
        };
        let (f, b) = self.colors::<F32x8>(lanes(&p), lanes(&n));
        let (f, b) = (f.map(|v| v.to_array()), b.map(|v| v.to_array()));
        std::array::from_fn(|k| VertexColors {
            front: Rgb::new(f[0][k], f[1][k], f[2][k]),
            back: Rgb::new(b[0][k], b[1][k], b[2][k]),
        })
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
