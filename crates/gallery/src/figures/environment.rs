//! Environment mapping: a sphere in the environment as a mirror, glossy at several levels,
//! and refracting at several ratios; then the teapot as a mirror, glossy, refracting with
//! Fresnel, and as see-through dispersive glass; both in front of the environment drawn as
//! a skybox.
//!
//! ```text
//! mirror   R = reflect(V, N) = V − 2(N·V)N,   Color = Phong + M_s * L(R)
//! glossy   the environment pre-filtered with a cos^n lobe, level from the glossiness g
//! refract  η1 sin θ_I = η2 sin θ_T,  T = refract(V, N, η1/η2),   Color = Phong + M_s * L(T)
//! glass    refract, with opacity 0.5 and dispersion (ior 1.5 ∓ 0.04 for red/blue)
//! ```
//!
//! with V the incident vector (eye to surface); the environment is illume's procedural one.

use super::{beauty, camera, material, panel};
use crate::{FigureSpec, Options, Panel};
use glam::Vec3;
use illume_lighting::reflection::RefractOptions;
use illume_lighting::{Directional, PhongIllumination, Reflection, Rgb, Terms};
use illume_scene::builtin::{self, Detail};
use illume_scene::{Background, InputError, Object, Scene, Transform};

/// The figure.
pub const ENVIRONMENT: FigureSpec = FigureSpec {
    id: "environment-mapping",
    title: "Environment mapping",
    caption: "The environment as light. Mirror: the lookup in R = reflect(V, N), angle of incidence = \
              angle of reflection. Glossy: the environment pre-filtered with a Phong lobe, the level \
              chosen by the glossiness g. Refraction: the lookup in the refracted vector (Snell's law \
              eta1 sin theta_I = eta2 sin theta_T) for several ratios eta1/eta2, the last mixed with the \
              reflection by Schlick's Fresnel term. Behind: the same environment as a skybox.",
    columns: 4,
    panel_count: 8,
    build,
};

/// The glossiness levels shown.
pub const GLOSSINESS: [f32; 3] = [0.9, 0.6, 0.3];
/// The indices of refraction shown (the ratio is 1/ior, from air).
pub const IORS: [f32; 3] = [1.1, 1.33, 1.5];

/// A sphere with `reflection` and glossiness `g`, index of refraction `ior`, in the
/// procedural environment, which is also the background.
pub fn sphere_in_environment(reflection: Reflection, g: f32, ior: f32) -> Scene {
    let mut ball = Object::new("sphere", builtin::uv_sphere(96, 48), Transform::IDENTITY);
    ball.material = illume_lighting::Material {
        glossiness: g,
        ior,
        specular: Rgb::splat(0.9),
        ..material(Rgb::splat(0.03), 0.9, 200.0)
    };
    ball.reflection = reflection;
    Scene {
        objects: vec![ball],
        lights: vec![Directional::new(Vec3::new(0.4, -0.6, -0.7), Rgb::splat(0.8)).into()],
        ambient: Rgb::splat(0.05),
        camera: Some(camera(Vec3::new(0.0, 0.3, 3.6), Vec3::ZERO, 40.0)),
        background: Some(Background::Environment),
        ..Scene::default()
    }
}

fn build(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let phong = PhongIllumination::default();
    let mut panels = vec![panel(
        "mirror: R = reflect(V, N)",
        beauty(&sphere_in_environment(Reflection::Mirror(phong), 1.0, 1.5), opts)?,
        tick,
    )];
    for g in GLOSSINESS {
        let scene = sphere_in_environment(Reflection::Glossy(phong), g, 1.5);
        panels.push(panel(format!("glossy, g = {g}"), beauty(&scene, opts)?, tick));
    }
    for ior in IORS {
        let scene = sphere_in_environment(
            Reflection::Refract(RefractOptions { phong, ..Default::default() }),
            1.0,
            ior,
        );
        panels.push(panel(format!("refraction, eta1/eta2 = 1/{ior}"), beauty(&scene, opts)?, tick));
    }
    let fresnel = RefractOptions { phong, fresnel: true, ..Default::default() };
    let scene = sphere_in_environment(Reflection::Refract(fresnel), 1.0, 1.5);
    panels.push(panel("refraction 1/1.5 + Fresnel", beauty(&scene, opts)?, tick));
    Ok(panels)
}

/// The teapot figure.
pub const TEAPOT: FigureSpec = FigureSpec {
    id: "environment-teapot",
    title: "Environment mapping on the teapot",
    caption: "The teapot in front of the procedural environment, drawn as a skybox. Mirror: the \
              environment in the reflected direction R = V - 2(N.V)N; glossy: the environment \
              pre-filtered with a Phong cos^n lobe, the level chosen by glossiness g (n = 4^(7g)); \
              refraction: the refracted direction from Snell's law (ior 1.5) mixed with the \
              reflection by Schlick's Fresnel term; glass: the same, half transparent and with \
              dispersion. Each adds M_s times the environment to the Phong illumination model \
              (here its specular term only, so the highlight of the one light stays).",
    columns: 5,
    panel_count: 5,
    build: build_teapot,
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

fn build_teapot(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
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
