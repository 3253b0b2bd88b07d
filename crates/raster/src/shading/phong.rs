//! Phong shading: normals interpolated, lighting per pixel.
//!
//! 1. the vertex normals;
//! 2. normals (and world positions) interpolated along the edges and scanlines,
//!    perspective-correct;
//! 3. the interpolated normal renormalized and the reflection model evaluated per pixel.
//!
//! Not to be confused with the Phong *illumination* model (a reflection model): any
//! reflection model can be Phong-shaded.

use super::{blend3, ShadeContext, Shader};
use glam::Vec3;
use illume_lighting::{ReflectionModel, Rgb};

/// The Phong shading model.
pub struct PhongShading<'a, R> {
    /// The scene and object as the reflection model sees them.
    pub ctx: ShadeContext<'a, R>,
}

/// A world-space position and (unnormalized) normal.
#[derive(Clone, Copy, Debug)]
pub struct PositionNormal {
    /// World-space position.
    pub position: Vec3,
    /// World-space normal, not normalized.
    pub normal: Vec3,
}

/// `Σ w_i v_i` of positions and normals.
#[inline]
pub(crate) fn blend_position_normal(v: &[PositionNormal; 3], w: [f32; 3]) -> PositionNormal {
    PositionNormal {
        position: blend3([v[0].position, v[1].position, v[2].position], w),
        normal: blend3([v[0].normal, v[1].normal, v[2].normal], w),
    }
}

impl<R: ReflectionModel> Shader for PhongShading<'_, R> {
    type Vertex = PositionNormal;
    type Face = ();
    type Varying = PositionNormal;

    #[inline]
    fn vertex(&self, position: Vec3, normal: Vec3) -> PositionNormal {
        PositionNormal { position, normal }
    }

    #[inline]
    fn face(&self, _c: [&PositionNormal; 3], _front: bool) {}

    #[inline]
    fn varying(&self, v: &PositionNormal, front: bool) -> PositionNormal {
        PositionNormal { position: v.position, normal: if front { v.normal } else { -v.normal } }
    }

    #[inline]
    fn blend(v: &[PositionNormal; 3], w: [f32; 3]) -> PositionNormal {
        blend_position_normal(v, w)
    }

    #[inline]
    fn fragment(&self, _face: &(), c: &[PositionNormal; 3], b: [f32; 3]) -> Rgb {
        let v = Self::blend(c, b);
        // Surface::new renormalizes (and never returns NaN for a zero normal).
        self.ctx.shade(v.position, v.normal)
    }
}
