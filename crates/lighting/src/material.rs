//! Material colours: the lecture's M for each term of the Phong illumination model, and the
//! parameters of the environment-mapped models and of transparency.

use crate::Rgb;
use illume_lane::Lane;

/// The surface's reflectances, one material colour M per term, the specular exponent, and
/// the parameters of the environment-mapped models (glossiness, index of refraction) and of
/// transparency (opacity).
///
/// `Material<L>` holds the colours per lane of `L` (a texture changes them from point to
/// point: see [`crate::texture`]); the numbers are one per material. `Material` (of `f32`)
/// is what scenes and loaders hold; [`Material::uniform`] gives it to every lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material<L = f32> {
    /// M_a: reflects the ambient light, `ambient = M_a * S_ambient`. Linear RGB, ≥ 0.
    pub ambient: Rgb<L>,
    /// M_d: Lambertian reflectance, `diffuse = M_d * S · max(0, n·l)`. Linear RGB, ≥ 0.
    pub diffuse: Rgb<L>,
    /// M_s: specular reflectance, `specular = M_s * S · (v·r)^p`. Also the weight of the
    /// environment seen by the environment-mapped models. Linear RGB, ≥ 0.
    pub specular: Rgb<L>,
    /// p: the specular exponent; large is shiny, small is dull. ≥ 0. Per lane, as a
    /// metallic-roughness texture changes it from point to point.
    pub shininess: L,
    /// Whether the lights' highlight is normalised: the direct specular term's material
    /// colour is then `N·M_s`, with the lobe's normalisation N
    /// ([`Specular::normalization`](crate::Specular::normalization): `(p + 2)/2` for Phong,
    /// `(p + 8)/8` for Blinn-Phong), so that a wide (rough) lobe is dim and a narrow (smooth)
    /// one bright, each reflecting about the same light; the normalised lobe, a BRDF, is
    /// weighted by `max(0, n·l)` as the diffuse term is. The environment keeps the weight
    /// M_s. `false` for the lecture's materials (its formula exactly, `N = 1`); the glTF
    /// loader sets it.
    pub normalized: bool,
    /// g: how sharp the glossy environment reflection is, in [0, 1]: 1 is the sharpest
    /// pre-filtered level (cos^16384 lobe), 0 the widest (cos^1); the lobe exponent is
    /// `n = 4^(7g)` (see `environment::prefilter`). Per lane, as the shininess.
    pub glossiness: L,
    /// Index of refraction η2 of the material, seen from a medium of index η1 = 1 (air):
    /// the refraction ratio is `η1/η2 = 1/ior`. > 0; 1 passes light straight through.
    pub ior: f32,
    /// α: opacity in [0, 1]; 1 is opaque, below 1 the object is blended over what lies
    /// behind it, `C = α·C_object + (1 − α)·C_behind`.
    pub opacity: f32,
    /// Emitted light, linear RGB ≥ 0 (glTF's `emissiveFactor` times
    /// `KHR_materials_emissive_strength`, an MTL `Ke`): added to the reflected light after
    /// lighting, not shadowed and not reflected; black for the lecture's materials.
    pub emission: Rgb<L>,
}

impl Material {
    /// A material whose ambient and diffuse colours are `color`, with a white specular
    /// reflectance of 0.5, p = 32, no highlight normalisation, glossiness 0.75, the index of
    /// refraction of glass (1.5), full opacity and no emission.
    pub fn new(color: Rgb) -> Material {
        Material {
            ambient: color,
            diffuse: color,
            specular: Rgb::splat(0.5),
            shininess: 32.0,
            normalized: false,
            glossiness: 0.75,
            ior: 1.5,
            opacity: 1.0,
            emission: Rgb::BLACK,
        }
    }
}

impl<L: Lane> Material<L> {
    /// `m` in every lane.
    #[inline(always)]
    pub fn uniform(m: &Material) -> Material<L> {
        Material {
            ambient: Rgb::uniform(m.ambient),
            diffuse: Rgb::uniform(m.diffuse),
            specular: Rgb::uniform(m.specular),
            shininess: L::splat(m.shininess),
            normalized: m.normalized,
            glossiness: L::splat(m.glossiness),
            ior: m.ior,
            opacity: m.opacity,
            emission: Rgb::uniform(m.emission),
        }
    }

    /// The material of lane `i`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Material {
        Material {
            ambient: self.ambient.lane(i),
            diffuse: self.diffuse.lane(i),
            specular: self.specular.lane(i),
            shininess: self.shininess.lane(i),
            normalized: self.normalized,
            glossiness: self.glossiness.lane(i),
            ior: self.ior,
            opacity: self.opacity,
            emission: self.emission.lane(i),
        }
    }
}

impl Default for Material {
    /// Light grey: `Material::new(Rgb::splat(0.8))`.
    fn default() -> Material {
        Material::new(Rgb::splat(0.8))
    }
}

/// The Blinn-Phong exponent for glTF roughness `r` in [0, 1]: `p = 2/α² − 2`,
/// `α = max(r², 0.01)`: the exponent whose `(n·h)^p` lobe has the shape of the Beckmann
/// microfacet distribution of roughness α (Walter et al. 2007), α being glTF's `r²`. Per
/// lane (a metallic-roughness texture gives a roughness per point).
#[inline(always)]
pub fn shininess_from_roughness<L: Lane>(r: L) -> L {
    let alpha = (r * r).max(L::splat(0.01));
    L::splat(2.0) / (alpha * alpha) - L::splat(2.0)
}

/// The glossiness g whose pre-filtered environment lobe `cos^n` around the reflected
/// direction, `n = 4^(7g)`, matches the Blinn-Phong exponent p: a `(n·h)^p` lobe is about a
/// `(v·r)^(p/4)` one (the halfway angle is half the angle to the mirror direction), so
/// `g = log₄(max(p/4, 1))/7`, in [0, 1]: r = 1 (p = 0) is the widest level, r ≤ 0.2 nearly
/// the sharpest. Point by point (a logarithm per lane).
#[inline]
pub fn glossiness_from_shininess<L: Lane>(p: L) -> L {
    L::from_fn(|k| ((p.lane(k) / 4.0).max(1.0).log2() / 2.0 / 7.0).clamp(0.0, 1.0))
}
