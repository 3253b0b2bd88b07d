//! Reflection models that exist only to show what the lecture warns against.
//!
//! [`UnclampedLambert`] is the diffuse term without the lecture's `max(0, ·)`:
//!
//! ```text
//! Color = M_a * S_ambient + Σ_lights M_d * S · dot(n, l)
//! ```
//!
//! Where the light is behind the surface (n·l < 0) it subtracts light, darkening the
//! ambient "colour inside shadow" towards black (and below, clamped at output), which is
//! why the lecture's diffuse term is `M * S · max(0, dot(n, l))`. Where n·l ≥ 0 it is the
//! Phong illumination model's ambient + diffuse, computed the same way, to the bit.

use illume_lighting::{Incident, Lane, Material, ReflectionModel, Rgb, Surface, Vector};

/// Ambient plus the unclamped Lambert term; no specular.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UnclampedLambert;

impl ReflectionModel for UnclampedLambert {
    #[inline]
    fn ambient<L: Lane>(&self, material: &Material<L>, s_ambient: Rgb) -> Rgb<L> {
        material.ambient * Rgb::uniform(s_ambient)
    }

    #[inline(always)]
    fn direct<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>, light: &Incident<L>) -> Rgb<L> {
        material.diffuse * light.color * surface.normal.dot(light.to_light)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use illume_lighting::{PhongIllumination, Terms};

    #[test]
    fn equals_the_clamped_model_in_front_and_subtracts_behind() {
        let m = Material::new(Rgb::new(0.6, 0.5, 0.4));
        let clamped = PhongIllumination {
            terms: Terms { ambient: true, diffuse: true, specular: false },
            ..Default::default()
        };
        let s = Surface { position: Vec3::ZERO, normal: Vec3::Y, to_eye: Vec3::Y };
        for (deg, behind) in [(30.0f32, false), (80.0, false), (120.0, true), (180.0, true)] {
            let l = Vec3::new(deg.to_radians().sin(), deg.to_radians().cos(), 0.0);
            let light = Incident { to_light: l, color: Rgb::WHITE, distance: f32::INFINITY };
            let u = UnclampedLambert.direct(&m, &s, &light);
            let c = clamped.direct(&m, &s, &light);
            if behind {
                assert_eq!(c, Rgb::BLACK);
                // M_d · cos(deg) < 0.
                assert!((u.r - 0.6 * deg.to_radians().cos()).abs() < 1e-6 && u.r < 0.0);
            } else {
                assert_eq!(u, c);
            }
        }
    }
}
