//! Reflection models: how is light reflected by a surface, and what colour results?
//!
//! A reflection model turns a [`Surface`], its [`Material`], the light set and the ambient
//! light colour into one colour. The sum over lights lives here, once
//! ([`ReflectionModel::shade`]'s default, over [`Light::reaching`]); a model only says what
//! one light contributes ([`ReflectionModel::direct`]) and what the ambient term is
//! ([`ReflectionModel::ambient`]). Each light's direct term is scaled by its visibility
//! ([`ReflectionModel::shade_visible`], [`crate::shadow`]); ambient and environment terms
//! are not shadowed.
//!
//! Every model is written once over [`Lane`]s: `direct::<f32>` is one point, and
//! `direct::<F32x8>` eight, the same code with the same bits per lane (see
//! [`illume_lane`]). The renderer's shaders call these very functions, eight points at a
//! time where [`ReflectionModel::BATCHED`] says so.
//!
//! [`F32x8`]: illume_lane::F32x8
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
pub use mirror::{reflect, Lookup, Mirror, Reflected};
pub use phong::{blinn_phong_lobe, lambert, phong_lobe, PhongIllumination, Specular, Terms};
pub use refract::{refract, schlick, RefractOptions, Refraction};
pub use toon::{Toon, ToonSpecular, MAX_BANDS};

use crate::shadow::{Unshadowed, Visibility};
use crate::{Incident, Light, Material, Rgb, Surface};
use illume_lane::Lane;

/// A reflection model: the colour of a surface point, written once over [`Lane`]s so that
/// the renderer evaluates the same code for one point (`f32`) or eight (`F32x8`).
pub trait ReflectionModel: Send + Sync {
    /// Whether the renderer evaluates the model eight points at a time (for Phong shading,
    /// eight pixels; Gouraud, eight vertices; flat, eight triangles). The default: every
    /// model's lane code is the same code as its one-point instance, so batching changes no
    /// bit, only the speed. A model whose per-point work is mostly scalar anyway (a lookup
    /// per lane) may say `false`.
    const BATCHED: bool = true;

    /// Whether the renderer adds the material's emission ([`Material::emission`]) after the
    /// model's colour: true for every model of the image; false for the per-term images
    /// that are not the emission.
    const EMITS: bool = true;

    /// The ambient term for the global ambient light colour `s_ambient`.
    fn ambient<L: Lane>(&self, material: &Material<L>, s_ambient: Rgb) -> Rgb<L>;

    /// What one light contributes at each lane's surface point (where it reaches; the
    /// caller discards the other lanes).
    fn direct<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>, light: &Incident<L>) -> Rgb<L>;

    /// The lanes where [`ReflectionModel::direct`] may be non-zero for the light's
    /// `incident` (every lane by default): elsewhere it must be black, so that
    /// [`ReflectionModel::shade_visible`] skips the light's visibility there (and the
    /// light altogether where no lane is left).
    #[inline(always)]
    fn direct_lanes<L: Lane>(&self, _surface: &Surface<L>, _incident: &Incident<L>) -> L::Mask {
        L::all_set()
    }

    /// What the environment contributes at the surface points (the environment-mapped
    /// models); none by default.
    #[inline(always)]
    fn environment<L: Lane>(&self, _material: &Material<L>, _surface: &Surface<L>) -> Rgb<L> {
        Rgb::black()
    }

    /// The colour at `surface` under `lights` and ambient light `s_ambient`:
    /// `ambient + environment + Σ_lights direct`, the sum over the lights that reach, with
    /// no shadows: [`ReflectionModel::shade_visible`] with [`Unshadowed`], the same code.
    #[inline(always)]
    fn shade<L: Lane>(
        &self,
        material: &Material<L>,
        surface: &Surface<L>,
        lights: &[Light],
        s_ambient: Rgb,
    ) -> Rgb<L> {
        self.shade_visible(material, surface, lights, s_ambient, &Unshadowed)
    }

    /// The colour at `surface` under `lights`, each light's direct term scaled by its
    /// visibility: `ambient + environment + Σ_lights V · direct` (see [`crate::shadow`]).
    /// The one loop over lights; a model that combines its lights otherwise (Gooch)
    /// overrides this method, not [`ReflectionModel::shade`].
    #[inline(always)]
    fn shade_visible<L: Lane, V: Visibility>(
        &self,
        material: &Material<L>,
        surface: &Surface<L>,
        lights: &[Light],
        s_ambient: Rgb,
        visibility: &V,
    ) -> Rgb<L> {
        let mut color = self.ambient(material, s_ambient) + self.environment(material, surface);
        // A loop, not a closure: every call here must inline into the pixel loop's instance
        // for each instruction set (see illume-raster's `simd`).
        for (index, incident, reaches) in Light::reaching::<L>(lights, surface.position) {
            let incident = &incident;
            if V::NONE {
                let direct = self.direct(material, surface, incident);
                // Where every lane is reached (always, for a directional light) the select is moot.
                color += if L::all(reaches) { direct } else { Rgb::select(reaches, direct, Rgb::black()) };
                continue;
            }
            // Where the direct term is black V changes nothing: no lookup there.
            let wanted = L::and(reaches, self.direct_lanes(surface, incident));
            if !L::any(wanted) {
                continue;
            }
            let v = visibility.visibility(index, surface, incident, wanted);
            let reaches = L::and(reaches, v.gt(L::splat(0.0)));
            if !L::any(reaches) {
                continue;
            }
            let direct = self.direct(material, surface, incident) * v;
            color += if L::all(reaches) { direct } else { Rgb::select(reaches, direct, Rgb::black()) };
        }
        color
    }
}

/// An environment-mapped model: a Phong illumination model plus an environment term. Its
/// [`ReflectionModel`] is `(ambient + environment) + Σ_lights direct` with the Phong model's
/// ambient and direct terms.
pub trait WithEnvironment: Send + Sync {
    /// The Phong illumination model it adds to.
    fn phong(&self) -> &PhongIllumination;

    /// What the environment contributes at the surface points.
    fn environment_term<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>) -> Rgb<L>;
}

impl<T: WithEnvironment> ReflectionModel for T {
    #[inline(always)]
    fn ambient<L: Lane>(&self, material: &Material<L>, s_ambient: Rgb) -> Rgb<L> {
        self.phong().ambient(material, s_ambient)
    }

    #[inline(always)]
    fn direct<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>, light: &Incident<L>) -> Rgb<L> {
        self.phong().direct(material, surface, light)
    }

    #[inline(always)]
    fn direct_lanes<L: Lane>(&self, surface: &Surface<L>, incident: &Incident<L>) -> L::Mask {
        self.phong().direct_lanes(surface, incident)
    }

    #[inline(always)]
    fn environment<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>) -> Rgb<L> {
        self.environment_term(material, surface)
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
