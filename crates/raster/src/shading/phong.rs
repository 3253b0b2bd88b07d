//! Phong shading: normals interpolated, lighting per pixel.
//!
//! 1. the vertex normals;
//! 2. normals (and world positions) interpolated along the edges and scanlines,
//!    perspective-correct;
//! 3. the interpolated normal renormalized and the reflection model evaluated per pixel.
//!
//! Not to be confused with the Phong *illumination* model (a reflection model): any
//! reflection model can be Phong-shaded. Where the model is
//! [batched](ReflectionModel::BATCHED), the renderer draws through [`LaneShader`]: the
//! rasterizer packs the pixels that pass the depth test into full lanes and the model is
//! evaluated eight pixels at a time, with the same code as the one-pixel
//! [`Shader::fragment`].

use super::{blend3, LaneShader, ShadeContext, Shader, ATTRIBUTES};
use crate::simd::{F32x8, Lane, Vec3x8, Vector};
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

/// `Σ b_i a_i` per lane for corner vectors `a_i`, in the order `blend3` sums.
#[inline(always)]
fn interpolate<L: Lane>(a: [Vec3; 3], b: [L; 3]) -> L::Vec3 {
    let at = |i: usize| L::Vec3::uniform(a[i]);
    at(0) * b[0] + at(1) * b[1] + at(2) * b[2]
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
        // Surface::seen_from renormalizes (and never returns NaN for a zero normal).
        self.ctx.shade::<f32>(v.position, v.normal)
    }
}

impl<R: ReflectionModel> LaneShader for PhongShading<'_, R> {
    #[inline(always)]
    fn attributes(&self, _face: &(), c: &[PositionNormal; 3], b: [F32x8; 3]) -> [F32x8; ATTRIBUTES] {
        let p = interpolate(c.map(|v| v.position), b);
        let n = interpolate(c.map(|v| v.normal), b);
        [p.x, p.y, p.z, n.x, n.y, n.z]
    }

    #[inline(always)]
    fn shade_lanes(&self, a: [F32x8; ATTRIBUTES]) -> [F32x8; 3] {
        let p = Vec3x8 { x: a[0], y: a[1], z: a[2] };
        let n = Vec3x8 { x: a[3], y: a[4], z: a[5] };
        let c = self.ctx.shade::<F32x8>(p, n);
        [c.r, c.g, c.b]
    }
}
