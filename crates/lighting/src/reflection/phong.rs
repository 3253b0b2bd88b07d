//! The Phong illumination model.
//!
//! ```text
//! Color    = ambient + Σ_lights (diffuse + specular)
//! ambient  = M_a * S_ambient
//! diffuse  = M_d * S · max(0, n·l)                  (Lambert; light from behind is ignored)
//! specular = M_s * S · max(0, v·r)^p,  r = 2(n·l)n − l          (Phong)
//!          = M_s * S · max(0, n·h)^p,  h = (l + v) / |l + v|      (Blinn-Phong)
//! ```
//!
//! A [normalised](Material::normalized) material (glTF's) has the specular term
//! `N·M_s * S · lobe · max(0, n·l)`: the lobe's normalisation N ([`Specular::normalization`])
//! makes it a BRDF, and a BRDF is weighted by the cosine n·l as the diffuse term is, so a
//! rough surface (p → 0) is shaded like a Lambertian one instead of being uniformly bright
//! wherever it faces the light. The lecture's materials are not normalised, and the formula
//! is exactly as above.
//!
//! with n the unit normal, l the unit direction to the light, v the unit direction to the
//! eye, S the light colour, M_* the material colours and p the specular exponent. Where
//! n·l ≤ 0 the surface faces away from the light and gets neither diffuse nor specular: a
//! highlight never appears on a surface turned away from the light (both lobes can be
//! positive there otherwise). Each term can be switched off ([`Terms`]), so the lecture's
//! ambient-only, diffuse-only and specular-only images can be made. `x^p` is
//! [`illume_lane::pow`], within [`POW_MAX_ERROR`](illume_lane::POW_MAX_ERROR) of `powf`.

use super::ReflectionModel;
use crate::{Incident, Material, Rgb, Surface};
use illume_lane::{pow_lanes, Lane, Vector};

/// Which specular lobe the model uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Specular {
    /// Phong's `(v·r)^p` with the mirrored light direction r.
    #[default]
    Phong,
    /// Blinn-Phong's `(n·h)^p` with the halfway vector h.
    BlinnPhong,
}

/// Which terms of the model are evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Terms {
    /// Include `M_a * S_ambient`.
    pub ambient: bool,
    /// Include the Lambert term.
    pub diffuse: bool,
    /// Include the specular term.
    pub specular: bool,
}

impl Terms {
    /// All three terms.
    pub const ALL: Terms = Terms { ambient: true, diffuse: true, specular: true };
}

impl Default for Terms {
    fn default() -> Terms {
        Terms::ALL
    }
}

/// The Phong illumination model with a choice of specular lobe and of terms.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhongIllumination {
    /// The specular lobe.
    pub specular: Specular,
    /// Which terms are summed.
    pub terms: Terms,
}

/// Lambert's cosine `max(0, n·l)`.
#[inline(always)]
pub fn lambert<L: Lane>(n_dot_l: L) -> L {
    n_dot_l.max(L::splat(0.0))
}

/// Phong's lobe `max(0, v·r)^p` with `r = 2(n·l)n − l` and an exponent per lane; `x^p` is
/// [`pow_lanes`] (within [`POW_MAX_ERROR`](illume_lane::POW_MAX_ERROR) of `powf`).
#[inline(always)]
pub fn phong_lobe<L: Lane>(surface: &Surface<L>, to_light: L::Vec3, n_dot_l: L, p: L) -> L {
    let r = surface.normal * (L::splat(2.0) * n_dot_l) - to_light;
    pow_lanes(surface.to_eye.dot(r).max(L::splat(0.0)), p)
}

/// Blinn-Phong's lobe `max(0, n·h)^p` with `h = (l + v) / |l + v|`; zero when l = −v.
#[inline(always)]
pub fn blinn_phong_lobe<L: Lane>(surface: &Surface<L>, to_light: L::Vec3, p: L) -> L {
    let (h, ok) = (to_light + surface.to_eye).normalized();
    L::select(ok, pow_lanes(surface.normal.dot(h).max(L::splat(0.0)), p), L::splat(0.0))
}

impl Specular {
    /// The lobe's normalisation N for exponent p: the factor that makes the light a lobe
    /// reflects, `∫ N·lobe · cos θ_v dω_v` over the hemisphere, the same `π` (a white
    /// Lambertian's) for every p at normal incidence (exactly for Phong, about for
    /// Blinn-Phong), so that widening the lobe spreads the
    /// highlight rather than adding light. Phong `(v·r)^p`: `∫ cos^p σ cos θ dω = 2π/(p + 2)`
    /// around the normal, N = `(p + 2)/2`; Blinn-Phong `(n·h)^p`: the usual `(p + 8)/8`
    /// (the `(p + 8)/(8π)` of the normalised Blinn-Phong BRDF, its `1/π` in S as for glTF's
    /// lights). Both are 1 at p = 0.
    #[inline]
    pub fn normalization(self, p: f32) -> f32 {
        self.normalization_lanes(p)
    }

    /// [`Specular::normalization`] with an exponent per lane.
    #[inline(always)]
    pub fn normalization_lanes<L: Lane>(self, p: L) -> L {
        match self {
            Specular::Phong => (p + L::splat(2.0)) / L::splat(2.0),
            Specular::BlinnPhong => (p + L::splat(8.0)) / L::splat(8.0),
        }
    }

    /// This lobe for the light direction `to_light` (with `n_dot_l` = n·l) and exponent `p`
    /// (per lane).
    #[inline(always)]
    pub fn lobe<L: Lane>(self, surface: &Surface<L>, to_light: L::Vec3, n_dot_l: L, p: L) -> L {
        match self {
            Specular::Phong => phong_lobe(surface, to_light, n_dot_l, p),
            Specular::BlinnPhong => blinn_phong_lobe(surface, to_light, p),
        }
    }
}

impl ReflectionModel for PhongIllumination {
    const SIDES_SHARE_DIRECT: bool = true;

    #[inline(always)]
    fn ambient<L: Lane>(&self, material: &Material<L>, s_ambient: Rgb) -> Rgb<L> {
        if self.terms.ambient {
            material.ambient * Rgb::uniform(s_ambient)
        } else {
            Rgb::black()
        }
    }

    /// Where `n·l > 0`: [`ReflectionModel::direct`] is black elsewhere.
    #[inline(always)]
    fn direct_lanes<L: Lane>(&self, surface: &Surface<L>, incident: &Incident<L>) -> L::Mask {
        surface.normal.dot(incident.to_light).gt(L::splat(0.0))
    }

    #[inline(always)]
    fn direct<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>, light: &Incident<L>) -> Rgb<L> {
        let n_dot_l = surface.normal.dot(light.to_light);
        let lit = n_dot_l.gt(L::splat(0.0));
        if !L::any(lit) {
            return Rgb::black();
        }
        let mut c = Rgb::black();
        if self.terms.diffuse {
            c += material.diffuse * light.color * lambert(n_dot_l);
        }
        if self.terms.specular {
            let lobe = self.specular.lobe(surface, light.to_light, n_dot_l, material.shininess);
            // A normalised lobe is a BRDF: it is weighted by n·l as the diffuse term is.
            let lobe = if material.normalized {
                lobe * self.specular.normalization_lanes(material.shininess) * lambert(n_dot_l)
            } else {
                lobe
            };
            c += material.specular * light.color * lobe;
        }
        Rgb::select(lit, c, Rgb::black())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Directional, Light, Point};
    use glam::Vec3;

    fn mat() -> Material {
        Material {
            ambient: Rgb::new(0.1, 0.2, 0.3),
            diffuse: Rgb::new(0.5, 0.4, 0.3),
            specular: Rgb::new(0.3, 0.3, 0.3),
            shininess: 20.0,
            ..Material::default()
        }
    }

    fn facing(n: Vec3, eye_dir: Vec3) -> Surface {
        Surface { position: Vec3::ZERO, normal: n, to_eye: eye_dir.normalize() }
    }

    #[test]
    fn head_on_light_gives_ka_sa_plus_kd_s_plus_ks_s() {
        let m = mat();
        let s = Rgb::new(1.0, 0.9, 0.8);
        let sa = Rgb::splat(0.2);
        let lights = [Light::from(Directional::new(-Vec3::Z, s))];
        let surf = facing(Vec3::Z, Vec3::Z);
        for spec in [Specular::Phong, Specular::BlinnPhong] {
            let model = PhongIllumination { specular: spec, terms: Terms::ALL };
            let c = model.shade(&m, &surf, &lights, sa);
            let expect = m.ambient * sa + m.diffuse * s + m.specular * s;
            assert!((c - expect).max_channel().abs() < 1e-6, "{spec:?}: {c:?} vs {expect:?}");
        }
    }

    #[test]
    fn lambert_follows_cosine_and_ignores_light_from_behind() {
        let m = mat();
        let model = PhongIllumination {
            terms: Terms { ambient: false, diffuse: true, specular: false },
            ..Default::default()
        };
        let surf = facing(Vec3::Y, Vec3::Y);
        let at = |deg: f32| {
            let l = Vec3::new(deg.to_radians().sin(), deg.to_radians().cos(), 0.0);
            let light = Light::from(Directional::new(-l, Rgb::WHITE));
            model.shade(&m, &surf, &[light], Rgb::BLACK)
        };
        let c60 = at(60.0);
        assert!((c60.r - 0.5 * 0.5).abs() < 1e-6);
        assert_eq!(at(120.0), Rgb::BLACK);
    }

    #[test]
    fn no_specular_on_a_face_turned_away() {
        let m = mat();
        // Light just below the horizon, eye at the mirror direction: r·v would be positive
        // without the n·l test.
        let l = Vec3::new(1.0, -0.05, 0.0).normalize();
        let surf = facing(Vec3::Y, Vec3::new(-1.0, 0.05, 0.0));
        let light = Incident { to_light: l, color: Rgb::WHITE, distance: 1.0 };
        for spec in [Specular::Phong, Specular::BlinnPhong] {
            let model = PhongIllumination { specular: spec, terms: Terms::ALL };
            assert_eq!(model.direct(&m, &surf, &light), Rgb::BLACK);
        }
    }

    #[test]
    fn phong_lobe_is_cos_power_of_angle_to_mirror() {
        // l at 30° from n, v at 30° on the other side rotated 10° further: σ = 10°.
        let n = Vec3::Y;
        let l = Vec3::new(30f32.to_radians().sin(), 30f32.to_radians().cos(), 0.0);
        let v = Vec3::new(-(40f32.to_radians().sin()), 40f32.to_radians().cos(), 0.0);
        let surf = facing(n, v);
        let got = phong_lobe(&surf, l, n.dot(l), 20.0f32);
        let expect = 10f32.to_radians().cos().powf(20.0);
        assert!((got - expect).abs() < 1e-5);
        // Blinn-Phong: h bisects l and v, at -5° from n.
        let got_b = blinn_phong_lobe::<f32>(&surf, l, 20.0f32);
        assert!((got_b - 5f32.to_radians().cos().powf(20.0)).abs() < 1e-5);
    }

    #[test]
    fn a_normalised_highlight_is_n_times_the_lecture_s_and_the_peak_grows_with_p() {
        let s = Rgb::new(1.0, 0.9, 0.8);
        let light = Incident { to_light: Vec3::Z, color: s, distance: 1.0 };
        let surf = facing(Vec3::Z, Vec3::Z);
        let only_specular = Terms { ambient: false, diffuse: false, specular: true };
        let phong: fn(f32) -> f32 = |p| (p + 2.0) / 2.0;
        let blinn: fn(f32) -> f32 = |p| (p + 8.0) / 8.0;
        for (spec, n) in [(Specular::Phong, phong), (Specular::BlinnPhong, blinn)] {
            let model = PhongIllumination { specular: spec, terms: only_specular };
            let mut last = 0.0;
            for p in [0.0, 1.0, 30.0, 1250.0] {
                let plain = Material { shininess: p, ..mat() };
                let normalized = Material { normalized: true, ..plain };
                // Head-on: the lobe is 1, the plain term M_s * S, the normalised N·M_s * S.
                assert_eq!(model.direct(&plain, &surf, &light), plain.specular * s);
                let got = model.direct(&normalized, &surf, &light);
                let want = plain.specular * n(p) * s;
                let close = |g: f32, w: f32| (g - w).abs() <= 1e-6 * w;
                assert!(
                    close(got.r, want.r) && close(got.g, want.g) && close(got.b, want.b),
                    "{spec:?} p = {p}"
                );
                assert!(got.r > last || p == 0.0, "the peak grows with p");
                last = got.r;
            }
            assert_eq!(spec.normalization(0.0), 1.0);
        }
    }

    #[test]
    fn a_normalised_lobe_is_weighted_by_the_cosine_so_a_rough_surface_is_lambertian() {
        // p = 0 (roughness 1): the lobe is 1 wherever n·l > 0. Light at 60° from the normal
        // (n·l = ½), eye along the normal: the normalised term is N·M_s * S · ½ with N = 1,
        // the lecture's (not normalised) M_s * S, whatever the angle.
        let s = Rgb::new(1.0, 0.9, 0.8);
        let to_light = Vec3::new(3f32.sqrt() / 2.0, 0.0, 0.5);
        let light = Incident { to_light, color: s, distance: 1.0 };
        let surf = facing(Vec3::Z, Vec3::Z);
        let only_specular = Terms { ambient: false, diffuse: false, specular: true };
        for spec in [Specular::Phong, Specular::BlinnPhong] {
            let model = PhongIllumination { specular: spec, terms: only_specular };
            let plain = Material { shininess: 0.0, ..mat() };
            let normalized = Material { normalized: true, ..plain };
            let want = plain.specular * s * 0.5;
            let got = model.direct(&normalized, &surf, &light);
            for (g, w) in [(got.r, want.r), (got.g, want.g), (got.b, want.b)] {
                assert!((g - w).abs() < 1e-6, "{spec:?}: {got:?} against {want:?}");
            }
            assert_eq!(model.direct(&plain, &surf, &light), plain.specular * s);
        }
    }

    #[test]
    fn terms_switch_off_independently() {
        let m = mat();
        let sa = Rgb::splat(0.5);
        let lights = [Light::from(Point::new(Vec3::new(0.0, 0.0, 5.0), Rgb::WHITE))];
        let surf = facing(Vec3::Z, Vec3::Z);
        let only = |a, d, s| {
            PhongIllumination {
                specular: Specular::Phong,
                terms: Terms { ambient: a, diffuse: d, specular: s },
            }
            .shade(&m, &surf, &lights, sa)
        };
        let sum = only(true, false, false) + only(false, true, false) + only(false, false, true);
        assert!((sum - only(true, true, true)).max_channel().abs() < 1e-6);
        assert_eq!(only(true, false, false), m.ambient * sa);
        assert_eq!(only(false, false, false), Rgb::BLACK);
    }
}
