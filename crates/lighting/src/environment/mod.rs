//! Environment maps: the light arriving from every direction, stored in a cube map and looked
//! up in world coordinates (where the map was made), for the environment-mapped reflection
//! models (mirror, glossy, refraction) and the skybox background.
//!
//! - [`CubeMap`]: six faces in the OpenGL order and orientation (+X, −X, +Y, −Y, +Z, −Z),
//!   seamless bilinear filtering ([`cubemap`]);
//! - [`Environment`]: a cube map with its box mip chain and, computed once on first use and
//!   cached, its Phong-lobe pre-filtered levels ([`prefilter`]);
//! - [`procedural`]: the built-in sky, sun and ground grid, a formula of the direction.
//!
//! Values are linear RGB and may exceed 1 (HDR); they are kept in `f32`.

pub mod cubemap;
pub mod prefilter;
pub mod procedural;

pub use cubemap::{face_coordinates, texel_direction, texel_solid_angle, CubeMap, Face};
pub use prefilter::Prefiltered;
pub use procedural::{procedural, procedural_cube};

use crate::Rgb;
use glam::Vec3;
use std::sync::OnceLock;

/// A prepared environment: the cube map, its box mip chain, and (lazily, once) its
/// pre-filtered levels. Share it with an `Arc`: every render that uses it reuses the cache.
pub struct Environment {
    mips: Vec<CubeMap>,
    prefiltered: OnceLock<Prefiltered>,
}

impl std::fmt::Debug for Environment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Environment {{ size: {}, prefiltered: {} }}",
            self.mips[0].size(),
            self.prefiltered.get().is_some()
        )
    }
}

impl Environment {
    /// The environment of `base`, with its box mip chain down to 1×1 faces.
    pub fn new(base: CubeMap) -> Environment {
        let mut mips = vec![base];
        while mips[mips.len() - 1].size() > 1 {
            let next = mips[mips.len() - 1].downsample();
            mips.push(next);
        }
        Environment { mips, prefiltered: OnceLock::new() }
    }

    /// The built-in procedural environment ([`procedural`]) baked at `size` texels per face.
    pub fn procedural(size: usize) -> Environment {
        Environment::new(procedural_cube(size))
    }

    /// The full-resolution cube map.
    #[inline]
    pub fn base(&self) -> &CubeMap {
        &self.mips[0]
    }

    /// The box mip chain: `mips()[0]` is the base, each next level half the size.
    pub fn mips(&self) -> &[CubeMap] {
        &self.mips
    }

    /// The unfiltered environment in direction `d` (seamless bilinear, base level).
    #[inline]
    pub fn sample(&self, d: Vec3) -> Rgb {
        self.mips[0].sample(d)
    }

    /// The Phong-lobe pre-filtered levels, computed on the first call (in parallel) and
    /// cached for the environment's lifetime.
    pub fn prefiltered(&self) -> &Prefiltered {
        self.prefiltered.get_or_init(|| Prefiltered::new(&self.mips))
    }

    /// Whether the pre-filtered levels have been computed.
    pub fn is_prefiltered(&self) -> bool {
        self.prefiltered.get().is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mip_chain_halves_down_to_one_texel_and_prefilters_once() {
        let env = Environment::procedural(16);
        let sizes: Vec<usize> = env.mips().iter().map(|m| m.size()).collect();
        assert_eq!(sizes, [16, 8, 4, 2, 1]);
        assert!(!env.is_prefiltered());
        let a = env.prefiltered() as *const Prefiltered;
        assert!(env.is_prefiltered());
        assert_eq!(a, env.prefiltered() as *const Prefiltered);
    }
}
