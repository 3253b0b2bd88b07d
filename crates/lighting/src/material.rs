//! Material colours: the lecture's M for each term of the Phong illumination model, and the
//! parameters of the environment-mapped models and of transparency.

use crate::Rgb;

/// The surface's reflectances, one material colour M per term, the specular exponent, and
/// the parameters of the environment-mapped models (glossiness, index of refraction) and of
/// transparency (opacity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// M_a: reflects the ambient light, `ambient = M_a * S_ambient`. Linear RGB, ≥ 0.
    pub ambient: Rgb,
    /// M_d: Lambertian reflectance, `diffuse = M_d * S · max(0, n·l)`. Linear RGB, ≥ 0.
    pub diffuse: Rgb,
    /// M_s: specular reflectance, `specular = M_s * S · (v·r)^p`. Also the weight of the
    /// environment seen by the environment-mapped models. Linear RGB, ≥ 0.
    pub specular: Rgb,
    /// p: the specular exponent; large is shiny, small is dull. ≥ 0.
    pub shininess: f32,
    /// g: how sharp the glossy environment reflection is, in [0, 1]: 1 is the sharpest
    /// pre-filtered level (cos^16384 lobe), 0 the widest (cos^1); the lobe exponent is
    /// `n = 4^(7g)` (see `environment::prefilter`).
    pub glossiness: f32,
    /// Index of refraction η2 of the material, seen from a medium of index η1 = 1 (air):
    /// the refraction ratio is `η1/η2 = 1/ior`. > 0; 1 passes light straight through.
    pub ior: f32,
    /// α: opacity in [0, 1]; 1 is opaque, below 1 the object is blended over what lies
    /// behind it, `C = α·C_object + (1 − α)·C_behind`.
    pub opacity: f32,
}

impl Material {
    /// A material whose ambient and diffuse colours are `color`, with a white specular
    /// reflectance of 0.5, p = 32, glossiness 0.75, the index of refraction of glass (1.5)
    /// and full opacity.
    pub fn new(color: Rgb) -> Material {
        Material {
            ambient: color,
            diffuse: color,
            specular: Rgb::splat(0.5),
            shininess: 32.0,
            glossiness: 0.75,
            ior: 1.5,
            opacity: 1.0,
        }
    }
}

impl Default for Material {
    /// Light grey: `Material::new(Rgb::splat(0.8))`.
    fn default() -> Material {
        Material::new(Rgb::splat(0.8))
    }
}
