//! Phong shading of the environment-mapped models, with their Phong part eight pixels at a
//! time.
//!
//! [`Mirror`](illume_lighting::Mirror), [`Glossy`](illume_lighting::Glossy) and
//! [`Refraction`](illume_lighting::Refraction) are `ambient + environment + Σ_lights direct`
//! where ambient and direct are those of the Phong illumination model they carry. So they are
//! [`PhongLanes`] whose lights are added to [`EnvironmentTerm`]: the environment term (a
//! cube-map lookup per pixel) evaluated pixel by pixel through the model's own
//! `environment`, at the unit normal and view vector that `Surface::new` would make, in the
//! lighting crate's order: `(ambient + environment) + Σ_lights direct`. The scalar
//! [`Shader::fragment`](super::Shader::fragment) runs the same code on one-pixel lanes: the
//! same colour, bit for bit.

use super::phong_lanes::Start;
use super::{PhongLanes, ShadeContext};
use crate::simd::{Lane, LANES};
use glam::Vec3;
use illume_lighting::{Material, PhongIllumination, ReflectionModel, Rgb, Surface};

/// `ambient + environment` of an environment-mapped model, pixel by pixel.
pub struct EnvironmentTerm<'a, R> {
    model: &'a R,
    material: &'a Material,
}

impl<R: ReflectionModel> Start for EnvironmentTerm<'_, R> {
    #[inline(always)]
    fn start<L: Lane>(&self, ambient: Rgb, p: [L; 3], n: [L; 3], v: [L; 3]) -> [L; 3] {
        let at = |a: [L; 3], k: usize| Vec3::new(a[0].lane(k), a[1].lane(k), a[2].lane(k));
        let c: [Rgb; LANES] = std::array::from_fn(|k| {
            if k >= L::N {
                return Rgb::BLACK;
            }
            let surface = Surface { position: at(p, k), normal: at(n, k), to_eye: at(v, k) };
            ambient + self.model.environment(self.material, &surface)
        });
        [L::from_fn(|k| c[k].r), L::from_fn(|k| c[k].g), L::from_fn(|k| c[k].b)]
    }
}

/// Phong shading of an environment-mapped model `R`.
pub type EnvLanes<'a, R> = PhongLanes<'a, EnvironmentTerm<'a, R>>;

impl<'a, R: ReflectionModel> EnvLanes<'a, R> {
    /// The shader for one draw of `ctx.model`, which must take its ambient and direct terms
    /// from `phong` (as the environment-mapped models do).
    pub fn with_environment(ctx: ShadeContext<'a, R>, phong: &'a PhongIllumination) -> EnvLanes<'a, R> {
        let phong_ctx = ShadeContext {
            model: phong,
            material: ctx.material,
            lights: ctx.lights,
            ambient: ctx.ambient,
            eye: ctx.eye,
            mirroring: ctx.mirroring,
        };
        PhongLanes::starting_from(phong_ctx, EnvironmentTerm { model: ctx.model, material: ctx.material })
    }
}
