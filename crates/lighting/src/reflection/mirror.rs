//! Reflective environment mapping: the mirror.
//!
//! ```text
//! R = reflect(V, N) = V − 2(N·V)N
//! Color = Phong illumination (ambient + Σ diffuse + specular) + M_s * L(R)
//! ```
//!
//! with V = −v the normalized incident vector (from the eye to the surface), N = n the unit
//! world-space normal, and L the environment, looked up in world coordinates (where the map
//! was made). **Mixing rule** (the same for all environment-mapped models): the environment
//! is one more source of light, seen through the specular reflectance M_s, added to the
//! Phong illumination model's terms (each of which can be switched off), so a polished metal
//! gets both its mirror image and the highlights of the point lights.

use super::{PhongIllumination, WithEnvironment};
use crate::environment::CubeMap;
use crate::{Material, Rgb, Surface};
use glam::Vec3;
use illume_lane::{Lane, Vector};

/// `reflect(v, n) = v − 2(n·v)n`: the incident vector `v` mirrored about the unit normal `n`
/// (per lane: `V` is glam's `Vec3` or a lane vector).
#[inline(always)]
pub fn reflect<L: Lane, V: Vector<L>>(v: V, n: V) -> V {
    v - n * (L::splat(2.0) * n.dot(v))
}

/// The environment in the reflected direction, `M_s * L(R)`, plus a Phong illumination
/// model: the mirror ([`Mirror`], `E` an unfiltered cube map) and glossy reflection
/// ([`Glossy`](super::Glossy), `E` the pre-filtered levels).
#[derive(Clone, Copy, Debug)]
pub struct Reflected<E> {
    /// The environment `L`.
    pub env: E,
    /// The Phong illumination model it is combined with.
    pub phong: PhongIllumination,
}

/// The mirror: the environment in the reflected direction, plus the Phong illumination model.
pub type Mirror<'a> = Reflected<&'a CubeMap>;

/// An environment that answers a direction, for a surface's glossiness: `L(R)`.
pub trait Lookup: Send + Sync {
    /// The environment seen in direction `d` from a surface of glossiness `glossiness`
    /// ([`Material::glossiness`]; the mirror ignores it). One number, not the material: the
    /// lane loop extracts only what the lookup reads.
    fn lookup(&self, d: Vec3, glossiness: f32) -> Rgb;
}

impl Lookup for &CubeMap {
    #[inline]
    fn lookup(&self, d: Vec3, _glossiness: f32) -> Rgb {
        self.sample(d)
    }
}

impl<E: Lookup> WithEnvironment for Reflected<E> {
    #[inline(always)]
    fn phong(&self) -> &PhongIllumination {
        &self.phong
    }

    /// `M_s * L(R)`, `R = reflect(−v, n)` per lane; the lookups point by point.
    #[inline(always)]
    fn environment_term<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>) -> Rgb<L> {
        let r = reflect(-surface.to_eye, surface.normal);
        material.specular * Rgb::from_fn(|k| self.env.lookup(r.lane(k), material.glossiness.lane(k)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reflection::{ReflectionModel, Terms};
    use crate::{Directional, Light};

    #[test]
    fn reflect_against_hand_computed_vectors() {
        // 45° onto a floor: (1, −1, 0) leaves as (1, 1, 0).
        assert_eq!(reflect(Vec3::new(1.0, -1.0, 0.0), Vec3::Y), Vec3::new(1.0, 1.0, 0.0));
        // Head on: straight back.
        assert_eq!(reflect(Vec3::NEG_Z, Vec3::Z), Vec3::Z);
        // A tilted normal n = (0, 0.6, 0.8), v = (0, 0, −1): n·v = −0.8,
        // r = v + 1.6 n = (0, 0.96, 0.28).
        let r = reflect(Vec3::NEG_Z, Vec3::new(0.0, 0.6, 0.8));
        assert!((r - Vec3::new(0.0, 0.96, 0.28)).length() < 1e-6);
        assert!((r.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn the_mirror_adds_m_s_times_the_reflected_environment_to_phong() {
        // Faces of distinct colours: a head-on view sees +Z (behind the viewer).
        let faces: [Vec<Rgb>; 6] = std::array::from_fn(|f| vec![Rgb::splat(f as f32 + 1.0); 4]);
        let env = CubeMap::from_faces(2, faces);
        let m = Material { specular: Rgb::new(0.5, 0.25, 1.0), ..Material::default() };
        let surface = Surface { position: Vec3::ZERO, normal: Vec3::Z, to_eye: Vec3::Z };
        let lights = [Light::from(Directional::new(Vec3::NEG_Z, Rgb::WHITE))];
        let phong = PhongIllumination::default();
        let mirror = Mirror { env: &env, phong };
        let got = mirror.shade(&m, &surface, &lights, Rgb::splat(0.1));
        let expect = phong.shade(&m, &surface, &lights, Rgb::splat(0.1)) + m.specular * Rgb::splat(5.0);
        assert!((got - expect).max_channel().abs() < 1e-5, "{got:?} vs {expect:?}");
        // With the Phong terms off only the environment remains.
        let none = Terms { ambient: false, diffuse: false, specular: false };
        let chrome = Mirror { env: &env, phong: PhongIllumination { terms: none, ..phong } };
        assert_eq!(chrome.shade(&m, &surface, &lights, Rgb::splat(0.1)), m.specular * Rgb::splat(5.0));
    }
}
