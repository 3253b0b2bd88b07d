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

pub mod glossy;
mod gooch;
pub mod mirror;
mod phong;
pub mod refract;
mod toon;

pub use glossy::Glossy;
pub use gooch::{blend_weight, Gooch};
pub use mirror::{reflect, Mirror};
pub use phong::{PhongIllumination, Specular, Terms};
pub use refract::{refract, schlick, RefractOptions, Refraction};
pub use toon::{Toon, ToonSpecular, MAX_BANDS};

use crate::{Incident, Light, Material, Rgb, Surface};

/// A reflection model: the colour of one surface point.
pub trait ReflectionModel: Send + Sync {
    /// The ambient term for the global ambient light colour `s_ambient`.
    fn ambient(&self, material: &Material, s_ambient: Rgb) -> Rgb;

    /// What one light contributes at the surface point.
    fn direct(&self, material: &Material, surface: &Surface, light: &Incident) -> Rgb;

    /// What the environment contributes at the surface point (the environment-mapped
    /// models); none by default.
    #[inline]
    fn environment(&self, _material: &Material, _surface: &Surface) -> Rgb {
        Rgb::BLACK
    }

    /// The colour at `surface` under `lights` and ambient light `s_ambient`:
    /// `ambient + environment + Σ_lights direct`.
    #[inline]
    fn shade(&self, material: &Material, surface: &Surface, lights: &[Light], s_ambient: Rgb) -> Rgb {
        let mut color = self.ambient(material, s_ambient) + self.environment(material, surface);
        for light in lights {
            if let Some(incident) = light.incident(surface.position) {
                color += self.direct(material, surface, &incident);
            }
        }
        color
    }
}

/// The reflection model of an object, as configured. The environment-mapped variants hold
/// only their configuration; the renderer passes the prepared environment in at draw time.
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
    /// [`Mirror`]: the environment in the reflected direction, plus this Phong model.
    Mirror(PhongIllumination),
    /// [`Glossy`]: the pre-filtered environment chosen by glossiness, plus this Phong model.
    Glossy(PhongIllumination),
    /// [`Refraction`]: the environment through the surface (Snell, optional Fresnel and
    /// dispersion), plus the Phong model in the options.
    Refract(RefractOptions),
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
            Reflection::Mirror(_) => "mirror",
            Reflection::Glossy(_) => "glossy",
            Reflection::Refract(_) => "refract",
        }
    }

    /// Whether the model looks up the environment.
    pub fn uses_environment(&self) -> bool {
        matches!(self, Reflection::Mirror(_) | Reflection::Glossy(_) | Reflection::Refract(_))
    }

    /// The Phong illumination model this model is or combines with, if any.
    pub fn phong(&self) -> Option<&PhongIllumination> {
        match self {
            Reflection::Phong(p) | Reflection::Mirror(p) | Reflection::Glossy(p) => Some(p),
            Reflection::Refract(o) => Some(&o.phong),
            Reflection::Gooch(_) | Reflection::Toon(_) | Reflection::Cel(_) => None,
        }
    }

    /// The Phong illumination model this model is or combines with, to change it, if any.
    pub fn phong_mut(&mut self) -> Option<&mut PhongIllumination> {
        match self {
            Reflection::Phong(p) | Reflection::Mirror(p) | Reflection::Glossy(p) => Some(p),
            Reflection::Refract(o) => Some(&mut o.phong),
            Reflection::Gooch(_) | Reflection::Toon(_) | Reflection::Cel(_) => None,
        }
    }
}
