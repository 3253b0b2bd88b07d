//! Specular environment mapping: glossy reflection from the pre-filtered environment.
//!
//! ```text
//! R = reflect(V, N)
//! Color = Phong illumination + M_s * L_n(R),    n = 4^(7g),  lod = 7·(1 − g)
//! ```
//!
//! where `L_n` is the environment pre-filtered with the Phong lobe cos^n around R (see
//! [`crate::environment::prefilter`]) and g the material's glossiness: the level is chosen
//! like `textureLod(env, R, lod)`, blending the two nearest pre-filtered levels. The lights'
//! highlights keep the material's own exponent p (`shininess`); the mixing rule is the
//! mirror's (see [`super::mirror`]).

use super::mirror::{Lookup, Reflected};
use crate::environment::prefilter::{lod_for_glossiness, Prefiltered};
use crate::Rgb;
use glam::Vec3;

/// Glossy reflection: the pre-filtered environment around the reflected direction, plus the
/// Phong illumination model.
pub type Glossy<'a> = Reflected<&'a Prefiltered>;

/// The level for the material's glossiness, blended between the two nearest.
impl Lookup for &Prefiltered {
    #[inline]
    fn lookup(&self, d: Vec3, glossiness: f32) -> Rgb {
        self.sample(d, lod_for_glossiness(glossiness))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::{CubeMap, Environment};
    use crate::reflection::{reflect, Mirror, PhongIllumination, ReflectionModel, Terms};
    use crate::{Material, Surface};
    use glam::Vec3;

    #[test]
    fn full_glossiness_is_nearly_the_mirror_and_none_is_nearly_the_mean() {
        let env = Environment::new(CubeMap::from_fn(32, |d| Rgb::new(d.x + 1.0, d.y + 1.0, 1.0)));
        let none = Terms { ambient: false, diffuse: false, specular: false };
        let phong = PhongIllumination { terms: none, ..Default::default() };
        let glossy = Glossy { env: env.prefiltered(), phong };
        let mirror = Mirror { env: env.base(), phong };
        let n = Vec3::new(0.3, 0.4, 0.5).normalize();
        let surface = Surface { position: Vec3::ZERO, normal: n, to_eye: Vec3::Z };
        let sharp = Material { glossiness: 1.0, specular: Rgb::WHITE, ..Material::default() };
        let a = glossy.shade(&sharp, &surface, &[], Rgb::BLACK);
        let b = mirror.shade(&sharp, &surface, &[], Rgb::BLACK);
        assert!((a - b).max_channel().abs() < 2e-3, "{a:?} vs {b:?}");
        // g = 0: the cos^1 lobe, 1 + R·(2/3) for this linear environment.
        let dull = Material { glossiness: 0.0, ..sharp };
        let r = reflect(-surface.to_eye, n);
        let c = glossy.shade(&dull, &surface, &[], Rgb::BLACK);
        assert!((c.r - (1.0 + r.x * 2.0 / 3.0)).abs() < 0.01 && (c.g - (1.0 + r.y * 2.0 / 3.0)).abs() < 0.01);
    }
}
