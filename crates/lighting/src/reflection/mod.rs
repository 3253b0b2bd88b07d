//! Reflection models: how is light reflected by a surface, and what colour results?
//!
//! A reflection model turns a [`Surface`], its [`Material`], the light set and the ambient
//! light colour into one colour. The loop over lights lives here, once
//! ([`ReflectionModel::shade`]'s default); a model only says what one light contributes
//! ([`ReflectionModel::direct`]) and what the ambient term is ([`ReflectionModel::ambient`]).
//!
//! The set of models is closed, so the configuration is the enum [`Reflection`], matched once
//! per draw; the renderer's loops are generic over [`ReflectionModel`] and monomorphized for
//! each model, with no dynamic dispatch per pixel.

mod gooch;
mod phong;
mod toon;

pub use gooch::{blend_weight, Gooch};
pub use phong::{PhongIllumination, Specular, Terms};
pub use toon::{Toon, ToonSpecular, MAX_BANDS};

use crate::{Incident, Light, Material, Rgb, Surface};

/// A reflection model: the colour of one surface point.
pub trait ReflectionModel: Send + Sync {
    /// The ambient term for the global ambient light colour `s_ambient`.
    fn ambient(&self, material: &Material, s_ambient: Rgb) -> Rgb;

    /// What one light contributes at the surface point.
    fn direct(&self, material: &Material, surface: &Surface, light: &Incident) -> Rgb;

    /// The colour at `surface` under `lights` and ambient light `s_ambient`:
    /// `ambient + Σ_lights direct`.
    #[inline]
    fn shade(&self, material: &Material, surface: &Surface, lights: &[Light], s_ambient: Rgb) -> Rgb {
        let mut color = self.ambient(material, s_ambient);
        for light in lights {
            if let Some(incident) = light.incident(surface.position) {
                color += self.direct(material, surface, &incident);
            }
        }
        color
    }
}

/// The reflection model of an object, as configured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reflection {
    /// The Phong illumination model: ambient + diffuse + specular (Phong or Blinn-Phong lobe).
    Phong(PhongIllumination),
    /// Gooch's cool-to-warm tones, with an optional highlight.
    Gooch(Gooch),
    /// Toon shading: banded diffuse, an optional specular band.
    Toon(Toon),
    /// Cel shading: toon bands here; the renderer also outlines the object (silhouettes,
    /// creases, borders), as it does for any object whose outline is switched on.
    Cel(Toon),
}

impl Default for Reflection {
    fn default() -> Reflection {
        Reflection::Phong(PhongIllumination::default())
    }
}

impl Reflection {
    /// The model's name as the command line spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Reflection::Phong(_) => "phong",
            Reflection::Gooch(_) => "gooch",
            Reflection::Toon(_) => "toon",
            Reflection::Cel(_) => "cel",
        }
    }
}
