//! The Phong illumination model: its terms, light from behind, the specular exponent p, and
//! Phong's lobe against Blinn-Phong's.
//!
//! ```text
//! Color    = ambient + diffuse + specular
//! ambient  = M * S_ambient
//! diffuse  = M * S · max(0, dot(n, l))
//! specular = M * S · (v·r)^p,  r = 2·dot(n, l)·n − l       (Phong)
//!          = M * S · (n·h)^p,  h = (l + v) / |l + v|        (Blinn-Phong)
//! ```
//!
//! Near the mirror direction the angle between n and h is about half the angle σ between
//! v and r, so `cos^p' (σ/2) ≈ cos^p σ` for `p' ≈ 4p`: Blinn-Phong needs about four times
//! the exponent for a highlight of the same size.

use super::{beauty, camera, material, panel, with_model};
use crate::models::UnclampedLambert;
use crate::{FigureSpec, Options, Panel};
use glam::Vec3;
use illume_lighting::{Directional, Light, PhongIllumination, Point, Reflection, Rgb, Specular, Terms};
use illume_raster::aov::{render_aov, Aov};
use illume_scene::builtin::{self, Detail};
use illume_scene::{InputError, Object, Scene, Transform};

/// The terms figure.
pub const PHONG_TERMS: FigureSpec = FigureSpec {
    id: "phong-illumination",
    title: "Phong illumination: ambient + diffuse + specular",
    caption: "Color = ambient + diffuse + specular. Ambient, M * S_ambient, has no direction: the \
              colour inside shadow. Diffuse, M * S max(0, n.l), depends on the orientation of the \
              surface. Specular, M * S (v.r)^p, is the light reflected into the eye. The last panel \
              is their sum (each term is what illume render --aov writes).",
    columns: 4,
    panel_count: 4,
    build: build_terms,
};

/// The light-from-behind figure.
pub const LIGHT_FROM_BEHIND: FigureSpec = FigureSpec {
    id: "light-from-behind",
    title: "Light from behind: max(0, n.l)",
    caption: "A light behind and to the left of the sphere (ambient + diffuse only). With \
              max(0, dot(n, l)) the side turned away keeps the ambient colour; the unclamped dot \
              product subtracts light there and paints it black. The two differ only where \
              n.l < 0, shown blue in the last panel.",
    columns: 3,
    panel_count: 3,
    build: build_behind,
};

/// The exponent sweep.
pub const SPECULAR_EXPONENT: FigureSpec = FigureSpec {
    id: "specular-exponent",
    title: "The specular exponent p",
    caption: "L_spec = M * S cos^p(sigma). p large: a small, sharp highlight (a shiny surface); \
              p small: a broad one (a dull surface).",
    columns: 4,
    panel_count: 8,
    build: build_exponent,
};

/// The exponents of the sweep.
pub const EXPONENTS: [f32; 8] = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0];

/// Phong against Blinn-Phong.
pub const PHONG_VS_BLINN: FigureSpec = FigureSpec {
    id: "phong-vs-blinn-phong",
    title: "Phong vs Blinn-Phong",
    caption: "Phong's (v.r)^p against Blinn-Phong's (n.h)^p with the halfway vector h = (l + v)/|l + v|. \
              At the same p the Blinn-Phong highlight is larger; at about 4p it matches Phong's in \
              size, and at grazing angles (the floor) it stretches towards the viewer.",
    columns: 3,
    panel_count: 3,
    build: build_blinn,
};

/// The exponent of the Phong-vs-Blinn-Phong figure; Blinn-Phong is also shown at 4p.
pub const BLINN_P: f32 = 20.0;

/// The direction the key light of the studio travels.
pub const KEY_DIRECTION: Vec3 = Vec3::new(0.55, -0.45, -0.7);

/// A unit sphere, seen from the front, lit by `lights`.
pub fn studio(lights: Vec<Light>, color: Rgb, ks: f32, p: f32, ambient: f32) -> Scene {
    let mut ball = Object::new("sphere", builtin::uv_sphere(96, 48), Transform::IDENTITY);
    ball.material = material(color, ks, p);
    Scene {
        objects: vec![ball],
        lights,
        ambient: Rgb::splat(ambient),
        camera: Some(camera(Vec3::new(0.0, 0.0, 3.6), Vec3::ZERO, 40.0)),
        ..Scene::default()
    }
}

fn build_terms(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let teapot = builtin::by_name("teapot", Detail::Default).expect("built in");
    let mut scene = Scene::single("teapot", teapot);
    scene.ambient = Rgb::splat(0.25);
    for o in &mut scene.objects {
        o.material = material(Rgb::new(0.75, 0.45, 0.2), 0.7, 40.0);
    }
    let st = super::settings(opts);
    let mut panels = Vec::new();
    for (aov, label) in [
        (Aov::Ambient, "ambient = M * S_a"),
        (Aov::Diffuse, "diffuse = M * S max(0, n.l)"),
        (Aov::Specular, "specular = M * S (v.r)^p"),
    ] {
        panels.push(panel(label, render_aov(&scene, &st, aov, None)?, tick));
    }
    panels.push(panel("ambient + diffuse + specular", beauty(&scene, opts)?, tick));
    Ok(panels)
}

/// The light-from-behind scene: a sphere lit from behind on the left.
pub fn behind_scene() -> Scene {
    let light = Directional::new(Vec3::new(1.0, -0.35, 0.45), Rgb::splat(0.9));
    studio(vec![light.into()], Rgb::new(0.8, 0.75, 0.65), 0.0, 1.0, 0.3)
}

/// The clamped model of the light-from-behind figure: ambient and diffuse.
pub const CLAMPED: PhongIllumination = PhongIllumination {
    specular: Specular::Phong,
    terms: Terms { ambient: true, diffuse: true, specular: false },
};

fn build_behind(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let scene = behind_scene();
    Ok(vec![
        panel("M * S max(0, n.l)", with_model(&scene, opts, CLAMPED)?, tick),
        panel("M * S n.l (unclamped)", with_model(&scene, opts, UnclampedLambert)?, tick),
        panel("n.l (blue: n.l < 0)", render_aov(&scene, &super::settings(opts), Aov::NDotL, None)?, tick),
    ])
}

fn build_exponent(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    EXPONENTS
        .iter()
        .map(|&p| {
            let key = Directional::new(KEY_DIRECTION, Rgb::splat(0.9));
            let scene = studio(vec![key.into()], Rgb::new(0.2, 0.3, 0.6), 0.8, p, 0.08);
            Ok(panel(format!("p = {p}"), beauty(&scene, opts)?, tick))
        })
        .collect()
}

/// The Phong-vs-Blinn-Phong scene: a sphere on a floor with a low light behind on the right,
/// every object with lobe `specular` and exponent `p`.
pub fn blinn_scene(specular: Specular, p: f32) -> Scene {
    let back = Point::new(Vec3::new(1.8, 0.7, -2.6), Rgb::splat(0.9));
    let fill = Directional::new(Vec3::new(-0.3, -0.6, -1.0), Rgb::splat(0.25));
    let mut scene = super::lights::stage(vec![back.into(), fill.into()]);
    for o in &mut scene.objects {
        o.material.shininess = p;
        o.material.specular = Rgb::splat(0.8);
        o.reflection = Reflection::Phong(PhongIllumination { specular, terms: Terms::ALL });
    }
    scene
}

fn build_blinn(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let p = BLINN_P;
    Ok(vec![
        panel(format!("Phong (v.r)^p, p = {p}"), beauty(&blinn_scene(Specular::Phong, p), opts)?, tick),
        panel(
            format!("Blinn-Phong (n.h)^p, p = {p}"),
            beauty(&blinn_scene(Specular::BlinnPhong, p), opts)?,
            tick,
        ),
        panel(
            format!("Blinn-Phong p = {} (4p)", 4.0 * p),
            beauty(&blinn_scene(Specular::BlinnPhong, 4.0 * p), opts)?,
            tick,
        ),
    ])
}
