//! # illume-lighting
//!
//! The lighting lecture's math as pure functions, with no I/O and no allocation, so the same
//! formulas run per pixel on the CPU, can be mirrored in a shader language, and are tested
//! analytically. Each is written once over a [`Lane`] (`f32` for one point, `F32x8` for
//! eight: [`illume_lane`]), and the renderer runs exactly these functions:
//!
//! - [`Rgb`]: linear colour with the lecture's channel-wise `*` ([`color`]);
//! - [`light`]: directional, point and spot lights, each answering with an [`Incident`]
//!   (direction to the light l and light colour S at a point);
//! - [`reflection`]: reflection models: the Phong illumination model (ambient + Lambert
//!   diffuse + Phong or Blinn-Phong specular), the stylised Gooch tones and toon bands, and
//!   the environment-mapped mirror, glossy and refraction models;
//! - [`shadow`]: the visibility of each light at a point (`V`, scaling its direct term)
//!   and a light's shadow-map settings;
//! - [`environment`]: cube maps (OpenGL faces, seamless bilinear, mip chain), the Phong-lobe
//!   pre-filter and the built-in procedural environment.
//!
//! ```
//! use illume_lighting::{Directional, Light, Material, PhongIllumination, ReflectionModel, Rgb, Surface};
//! use glam::Vec3;
//!
//! let lights = [Light::from(Directional::new(Vec3::NEG_Z, Rgb::WHITE))];
//! let surface = Surface::new(Vec3::ZERO, Vec3::Z, Vec3::new(0.0, 0.0, 5.0));
//! let m = Material::new(Rgb::new(0.8, 0.2, 0.2));
//! let c = PhongIllumination::default().shade(&m, &surface, &lights, Rgb::splat(0.1));
//! // ambient + diffuse + specular, head on: M_a*S_a + M_d*S + M_s*S
//! assert!((c.r - (0.08 + 0.8 + 0.5)).abs() < 1e-5);
//! ```

#![forbid(unsafe_code)]

pub mod color;
pub mod environment;
pub mod light;
pub mod material;
pub mod reflection;
pub mod shadow;
pub mod surface;
pub mod texture;
pub mod tonemap;

pub use color::Rgb;
pub use environment::{CubeMap, Environment};
/// The lane types the formulas are written over (see [`illume_lane`]).
pub use illume_lane::{self as lane, Lane, Vector};
pub use light::{Attenuation, Directional, Incident, Light, Point, Reach, Spot};
pub use material::Material;
pub use reflection::{
    Glossy, Gooch, Mirror, PhongIllumination, Reflection, ReflectionModel, RefractOptions, Refraction,
    Specular, Terms, Toon, ToonSpecular, WithEnvironment,
};
pub use shadow::{Shadow, Unshadowed, Visibility};
pub use surface::Surface;
pub use texture::{Maps, Texture};
pub use tonemap::{Display, ToneMap};
