//! Environment mapping: the teapot as a mirror, glossy at two glossinesses, refracting with
//! Fresnel, and as see-through glass, in front of the procedural environment (a skybox).
//!
//! ```text
//! mirror   E = L(R),   R = reflect(V, N) = V − 2(N·V)N
//! glossy   E = L_n(R), the environment pre-filtered with cos^n, n = 4^(7g)  (textureLod)
//! refract  E = F·L(R) + (1 − F)·L(T),  T from Snell's law with η = 1/1.5, F Schlick's
//! glass    refract, with opacity 0.5 and dispersion (ior 1.5 ∓ 0.04 for red/blue)
//! Color = Phong illumination + M_s * E
//! ```

use super::{beauty, material, panel};
use crate::{FigureSpec, Options, Panel};
use glam::Vec3;
use illume_lighting::{Directional, PhongIllumination, Reflection, RefractOptions, Rgb, Terms};
use illume_scene::builtin::{self, Detail};
use illume_scene::{Background, InputError, Scene};

/// The figure.
pub const ENVIRONMENT: FigureSpec = FigureSpec {
    id: "environment",
    title: "Environment mapping: mirror, glossy, refraction",
    caption: "The teapot in front of the procedural environment, drawn as a skybox. Mirror: the \
              environment in the reflected direction R = V - 2(N.V)N; glossy: the environment \
              pre-filtered with a Phong cos^n lobe, the level chosen by glossiness g (n = 4^(7g)); \
              refraction: the refracted direction from Snell's law (ior 1.5) mixed with the \
              reflection by Schlick's Fresnel term; glass: the same, half transparent and with \
              dispersion. Each adds M_s times the environment to the Phong illumination model \
              (here its specular term only, so the highlight of the one light stays).",
    columns: 5,
    panel_count: 5,
    build,
};

/// The teapot under one key light, with only the specular Phong term beside `reflection`'s
/// environment term, in front of the procedural environment.
pub fn teapot(reflection: Reflection, glossiness: f32, opacity: f32) -> Scene {
    let mesh = builtin::by_name("teapot", Detail::Default).expect("built in");
    let mut scene = Scene::single("teapot", mesh);
    scene.lights = vec![Directional::new(Vec3::new(-0.5, -1.0, -0.7), Rgb::splat(0.9)).into()];
    scene.ambient = Rgb::splat(0.12);
    scene.background = Some(Background::Environment);
    for o in &mut scene.objects {
        o.material = illume_lighting::Material {
            glossiness,
            opacity,
            ..material(Rgb::new(0.75, 0.35, 0.2), 0.9, 80.0)
        };
        o.reflection = reflection;
    }
    scene
}

fn build(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let phong = PhongIllumination {
        terms: Terms { ambient: false, diffuse: false, specular: true },
        ..Default::default()
    };
    let refract = RefractOptions { phong, fresnel: true, dispersion: 0.0 };
    let glass = RefractOptions { dispersion: 0.04, ..refract };
    Ok(vec![
        panel("mirror", beauty(&teapot(Reflection::Mirror(phong), 1.0, 1.0), opts)?, tick),
        panel("glossy, g = 0.8", beauty(&teapot(Reflection::Glossy(phong), 0.8, 1.0), opts)?, tick),
        panel("glossy, g = 0.5", beauty(&teapot(Reflection::Glossy(phong), 0.5, 1.0), opts)?, tick),
        panel("refraction + Fresnel", beauty(&teapot(Reflection::Refract(refract), 1.0, 1.0), opts)?, tick),
        panel("glass: opacity 0.5", beauty(&teapot(Reflection::Refract(glass), 1.0, 0.5), opts)?, tick),
    ])
}
