//! Material colours: the lecture's M for each term of the Phong illumination model.

use crate::Rgb;

/// The surface's reflectances, one material colour M per term, and the specular exponent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// M_a: reflects the ambient light, `ambient = M_a * S_ambient`. Linear RGB, ≥ 0.
    pub ambient: Rgb,
    /// M_d: Lambertian reflectance, `diffuse = M_d * S · max(0, n·l)`. Linear RGB, ≥ 0.
    pub diffuse: Rgb,
    /// M_s: specular reflectance, `specular = M_s * S · (v·r)^p`. Linear RGB, ≥ 0.
    pub specular: Rgb,
    /// p: the specular exponent; large is shiny, small is dull. ≥ 0.
    pub shininess: f32,
}

impl Material {
    /// A material whose ambient and diffuse colours are `color`, with a white specular
    /// reflectance of 0.5 and p = 32.
    pub fn new(color: Rgb) -> Material {
        Material { ambient: color, diffuse: color, specular: Rgb::splat(0.5), shininess: 32.0 }
    }
}

impl Default for Material {
    /// Light grey: `Material::new(Rgb::splat(0.8))`.
    fn default() -> Material {
        Material::new(Rgb::splat(0.8))
    }
}
