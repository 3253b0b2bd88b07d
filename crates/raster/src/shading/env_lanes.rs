//! Phong shading of the environment-mapped models, with their Phong part eight pixels at a
//! time.
//!
//! [`Mirror`](illume_lighting::Mirror), [`Glossy`](illume_lighting::Glossy) and
//! [`Refraction`](illume_lighting::Refraction) are `ambient + environment + Σ_lights direct`
//! where ambient and direct are those of the Phong illumination model they carry. Here the
//! environment term (a cube-map lookup per pixel) is evaluated pixel by pixel through the
//! model's own `environment`, at the unit normal and view vector that `Surface::new` would
//! make, and the ambient and direct terms with [`PhongLanes`]'s kernel, in the lighting
//! crate's order: `(ambient + environment) + Σ_lights direct`. The scalar
//! [`Shader::fragment`] runs the same code on one-pixel lanes: the same colour, bit for bit.

use super::phong::PositionNormal;
use super::phong_lanes::interpolate;
use super::{LaneShader, PhongLanes, ShadeContext, Shader, ATTRIBUTES};
use crate::simd::{F32x8, Lane, LANES};
use glam::Vec3;
use illume_lighting::{Material, PhongIllumination, ReflectionModel, Rgb, Surface};

/// Phong shading of an environment-mapped model `R` whose ambient and direct terms are
/// `phong`'s.
pub struct EnvLanes<'a, R> {
    lanes: PhongLanes<'a>,
    model: &'a R,
    material: &'a Material,
    /// `M_a * S_ambient` (or black).
    ambient: Rgb,
}

impl<'a, R: ReflectionModel> EnvLanes<'a, R> {
    /// The shader for one draw of `ctx.model`, which must take its ambient and direct terms
    /// from `phong` (as the environment-mapped models do).
    pub fn new(ctx: ShadeContext<'a, R>, phong: &'a PhongIllumination) -> EnvLanes<'a, R> {
        let phong_ctx = ShadeContext {
            model: phong,
            material: ctx.material,
            lights: ctx.lights,
            ambient: ctx.ambient,
            eye: ctx.eye,
            mirroring: ctx.mirroring,
        };
        EnvLanes {
            lanes: PhongLanes::new(phong_ctx),
            model: ctx.model,
            material: ctx.material,
            ambient: ctx.model.ambient(ctx.material, ctx.ambient),
        }
    }

    #[inline(always)]
    fn shade<L: Lane>(&self, p: [L; 3], n: [L; 3]) -> [L; 3] {
        self.lanes.shade_with(p, n, |p, n, v| {
            // ambient + environment, pixel by pixel.
            let at = |a: [L; 3], k: usize| Vec3::new(a[0].lane(k), a[1].lane(k), a[2].lane(k));
            let c: [Rgb; LANES] = std::array::from_fn(|k| {
                if k >= L::N {
                    return Rgb::BLACK;
                }
                let surface = Surface { position: at(p, k), normal: at(n, k), to_eye: at(v, k) };
                self.ambient + self.model.environment(self.material, &surface)
            });
            [L::from_fn(|k| c[k].r), L::from_fn(|k| c[k].g), L::from_fn(|k| c[k].b)]
        })
    }
}

impl<R: ReflectionModel> Shader for EnvLanes<'_, R> {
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
        super::phong::blend_position_normal(v, w)
    }

    #[inline]
    fn fragment(&self, _face: &(), c: &[PositionNormal; 3], b: [f32; 3]) -> Rgb {
        let p = interpolate(|i| c[i].position.to_array(), b);
        let n = interpolate(|i| c[i].normal.to_array(), b);
        let [r, g, bl] = self.shade::<f32>(p, n);
        Rgb::new(r, g, bl)
    }
}

impl<R: ReflectionModel> LaneShader for EnvLanes<'_, R> {
    #[inline(always)]
    fn attributes(&self, _face: &(), c: &[PositionNormal; 3], b: [F32x8; 3]) -> [F32x8; ATTRIBUTES] {
        let splat = |v: Vec3| [F32x8::splat(v.x), F32x8::splat(v.y), F32x8::splat(v.z)];
        let p = interpolate(|i| splat(c[i].position), b);
        let n = interpolate(|i| splat(c[i].normal), b);
        [p[0], p[1], p[2], n[0], n[1], n[2]]
    }

    #[inline(always)]
    fn shade_lanes(&self, a: [F32x8; ATTRIBUTES]) -> [F32x8; 3] {
        self.shade::<F32x8>([a[0], a[1], a[2]], [a[3], a[4], a[5]])
    }
}
