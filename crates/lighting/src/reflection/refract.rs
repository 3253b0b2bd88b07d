//! Refractive environment mapping: the environment seen through the surface.
//!
//! ```text
//! Snell:   η1 sin θ_I = η2 sin θ_T,        η = η1/η2 = 1/ior (from air into the material)
//! T = refract(V, N, η) = η V + (η cos θ_I − cos θ_T) N
//!     cos θ_I = −N·V,   cos θ_T = √(1 − η²(1 − cos² θ_I))
//! total internal reflection where η²(1 − cos² θ_I) > 1 (only possible for η > 1):
//!     no T; the reflected lookup L(R) is used instead
//! Schlick: F = F0 + (1 − F0)(1 − cos θ)^5,  F0 = ((1 − η)/(1 + η))²,
//!     cos θ = cos θ_I for η ≤ 1 and cos θ_T for η > 1 (the angle on the denser side)
//! E = F·L(R) + (1 − F)·L(T)                 (F = 0 when Fresnel is off: L(T) alone)
//! Color = Phong illumination + M_s * E
//! ```
//!
//! with V the normalized incident vector (eye to surface), N the unit normal on the side
//! the eye sees, and R = reflect(V, N). One interface is modelled (the lecture's single
//! refraction, looked up in the environment). **Dispersion**: with a spread δ > 0 each
//! channel has its own index, `ior_c = ior + δ·(−1, 0, +1)` for (R, G, B), so blue bends
//! most, and each channel looks up its own T. The mixing rule is the mirror's
//! ([`super::mirror`]).

use super::mirror::reflect;
use super::{PhongIllumination, WithEnvironment};
use crate::environment::CubeMap;
use crate::{Material, Rgb, Surface};
use glam::Vec3;
use illume_lane::Lane;

/// `refract(v, n, η)`: the unit incident vector `v` refracted at the unit normal `n` (on the
/// side `v` comes from, `n·v ≤ 0`) with the ratio `η = η1/η2`; `None` for total internal
/// reflection.
#[inline]
pub fn refract(v: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let cos_i = -n.dot(v);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    if k < 0.0 {
        return None;
    }
    Some(eta * v + (eta * cos_i - k.sqrt()) * n)
}

/// Schlick's approximation of the Fresnel reflectance for the ratio `eta` = η1/η2 at
/// `cos_i` = cos θ_I (see the module for which angle is used); 1 under total internal
/// reflection.
#[inline]
pub fn schlick(cos_i: f32, eta: f32) -> f32 {
    let f0 = ((1.0 - eta) / (1.0 + eta)).powi(2);
    let cos = if eta <= 1.0 {
        cos_i
    } else {
        let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
        if k < 0.0 {
            return 1.0;
        }
        k.sqrt()
    };
    let m = (1.0 - cos).clamp(0.0, 1.0);
    let m2 = m * m;
    f0 + (1.0 - f0) * m2 * m2 * m
}

/// How refraction is configured (the material gives the index of refraction).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RefractOptions {
    /// The Phong illumination model it is combined with.
    pub phong: PhongIllumination,
    /// Mix reflection and refraction with Schlick's Fresnel term (otherwise refraction only,
    /// with the reflected lookup only under total internal reflection).
    pub fresnel: bool,
    /// δ ≥ 0: per-channel indices `ior + δ·(−1, 0, +1)`; 0 is no dispersion.
    pub dispersion: f32,
}

/// Refraction: the environment through the surface (and reflected, with Fresnel), plus the
/// Phong illumination model.
#[derive(Clone, Copy, Debug)]
pub struct Refraction<'a> {
    /// The environment, unfiltered.
    pub env: &'a CubeMap,
    /// The configuration.
    pub options: RefractOptions,
}

impl Refraction<'_> {
    /// E for one ratio η: `F·L(R) + (1 − F)·L(T)`, or L(R) under total internal reflection.
    #[inline]
    fn through(&self, v: Vec3, n: Vec3, eta: f32, reflected: &mut Option<Rgb>) -> Rgb {
        let mut lr = || *reflected.get_or_insert_with(|| self.env.sample(reflect(v, n)));
        match refract(v, n, eta) {
            None => lr(),
            Some(t) => {
                let lt = self.env.sample(t);
                if self.options.fresnel {
                    let f = schlick(-n.dot(v), eta);
                    lr() * f + lt * (1.0 - f)
                } else {
                    lt
                }
            }
        }
    }

    /// The environment term at one point, for the material's specular colour M_s and index
    /// of refraction (only those: the lane loop extracts nothing else).
    #[inline]
    fn environment_at(&self, specular: Rgb, ior: f32, surface: &Surface) -> Rgb {
        let v = -surface.to_eye;
        let n = surface.normal;
        let mut reflected = None;
        let d = self.options.dispersion;
        let e = if d == 0.0 {
            self.through(v, n, 1.0 / ior, &mut reflected)
        } else {
            let eta = |k: f32| 1.0 / (ior + d * k).max(1e-3);
            let r = self.through(v, n, eta(-1.0), &mut reflected).r;
            let g = self.through(v, n, eta(0.0), &mut reflected).g;
            let b = self.through(v, n, eta(1.0), &mut reflected).b;
            Rgb::new(r, g, b)
        };
        specular * e
    }
}

impl WithEnvironment for Refraction<'_> {
    #[inline(always)]
    fn phong(&self) -> &PhongIllumination {
        &self.options.phong
    }

    /// Point by point: refraction is all lookups (one to four per point) and branches.
    #[inline(always)]
    fn environment_term<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>) -> Rgb<L> {
        Rgb::from_fn(|k| self.environment_at(material.specular.lane(k), material.ior, &surface.lane(k)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reflection::{ReflectionModel, Terms};

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    #[test]
    fn refract_against_hand_computed_vectors() {
        // 45° into glass (η = 1/1.5): sin θ_T = sin 45° / 1.5 = 0.471405,
        // cos θ_T = √(1 − 0.222222) = 0.881917.
        let v = Vec3::new(1.0, -1.0, 0.0).normalize();
        let t = refract(v, Vec3::Y, 1.0 / 1.5).unwrap();
        assert!(close(t, Vec3::new(0.471405, -0.881917, 0.0)), "{t}");
        // Head on: straight through, whatever η.
        assert!(close(refract(Vec3::NEG_Y, Vec3::Y, 0.7).unwrap(), Vec3::NEG_Y));
        // Out of glass at 30°: sin θ_T = 1.5 · 0.5 = 0.75, cos θ_T = 0.661438.
        let v = Vec3::new(0.5, -(0.75f32.sqrt()), 0.0);
        assert!(close(refract(v, Vec3::Y, 1.5).unwrap(), Vec3::new(0.75, -0.661438, 0.0)));
    }

    #[test]
    fn a_ratio_of_one_passes_straight_through() {
        for v in [Vec3::new(0.3, -0.9, 0.1), Vec3::new(-0.99, -0.05, 0.1), Vec3::NEG_Y] {
            let v = v.normalize();
            assert!(close(refract(v, Vec3::Y, 1.0).unwrap(), v));
        }
    }

    #[test]
    fn total_internal_reflection_begins_at_the_critical_angle() {
        // From glass (η = 1.5) the critical angle is asin(1/1.5) = 41.8103°.
        let eta = 1.5f32;
        let critical = (1.0 / eta).asin();
        let at = |theta: f32| refract(Vec3::new(theta.sin(), -theta.cos(), 0.0), Vec3::Y, eta);
        let just_below = at(critical - 1e-3).expect("refracts below the critical angle");
        // Grazing out: θ_T approaches 90°.
        assert!(just_below.y.abs() < 0.1, "{just_below}");
        assert!(at(critical + 1e-3).is_none());
        assert!(at(80f32.to_radians()).is_none());
        // Into the denser medium there is no critical angle.
        assert!(refract(Vec3::new(0.9999, -0.0141, 0.0).normalize(), Vec3::Y, 1.0 / eta).is_some());
        assert_eq!(schlick((critical + 1e-3).cos(), eta), 1.0);
    }

    #[test]
    fn schlick_at_normal_and_grazing_incidence() {
        // F0 for glass: ((1 − 1.5)/(1 + 1.5))² = 0.04.
        assert!((schlick(1.0, 1.0 / 1.5) - 0.04).abs() < 1e-6);
        assert!((schlick(1.0, 1.5) - 0.04).abs() < 1e-6);
        assert!((schlick(0.0, 1.0 / 1.5) - 1.0).abs() < 1e-6);
        // No change of medium: F0 = 0.
        assert_eq!(schlick(1.0, 1.0), 0.0);
    }

    #[test]
    fn the_model_looks_through_reflects_under_tir_and_disperses() {
        let faces: [Vec<Rgb>; 6] = std::array::from_fn(|f| vec![Rgb::splat(f as f32 + 1.0); 4]);
        let env = CubeMap::from_faces(2, faces);
        let none = Terms { ambient: false, diffuse: false, specular: false };
        let phong = PhongIllumination { terms: none, ..Default::default() };
        let model = Refraction { env: &env, options: RefractOptions { phong, ..Default::default() } };
        let m = Material { specular: Rgb::WHITE, ior: 1.5, ..Material::default() };
        // Head on, from +z: T = −z, the −Z face (6).
        let head_on = Surface { position: Vec3::ZERO, normal: Vec3::Z, to_eye: Vec3::Z };
        assert_eq!(model.shade(&m, &head_on, &[], Rgb::BLACK), Rgb::splat(6.0));
        // Fresnel at normal incidence: 0.04·L(+Z) + 0.96·L(−Z).
        let fresnel = Refraction { options: RefractOptions { fresnel: true, ..model.options }, ..model };
        let c = fresnel.shade(&m, &head_on, &[], Rgb::BLACK);
        assert!((c.r - (0.04 * 5.0 + 0.96 * 6.0)).abs() < 1e-5);
        // Inside a denser medium (ior < 1 seen from here), beyond the critical angle: L(R).
        let thin = Material { ior: 1.0 / 1.5, ..m };
        let grazing =
            Surface { position: Vec3::ZERO, normal: Vec3::Y, to_eye: Vec3::new(-0.9, 0.1, 0.0).normalize() };
        // R = (0.9, 0.1, 0)/|…| is on the +X face (1).
        assert_eq!(model.shade(&thin, &grazing, &[], Rgb::BLACK), Rgb::splat(1.0));
        // Dispersion: each channel refracts with its own index; with δ = 0 all agree.
        let d = Refraction { options: RefractOptions { dispersion: 0.2, ..model.options }, ..model };
        let oblique: Surface =
            Surface { position: Vec3::ZERO, normal: Vec3::Z, to_eye: Vec3::new(0.9, 0.0, 0.45).normalize() };
        let per = |ior: f32| env.sample(refract(-oblique.to_eye, Vec3::Z, 1.0 / ior).unwrap());
        let c = d.shade(&m, &oblique, &[], Rgb::BLACK);
        assert_eq!(c, Rgb::new(per(1.3).r, per(1.5).g, per(1.7).b));
    }
}
