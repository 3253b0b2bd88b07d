//! The figures, in the lecture's order, and the scenes they share.
//!
//! | figure | module | panels |
//! |---|---|---|
//! | colour multiplication | [`color`] | swatches of S, M and S * M |
//! | light sources, spot angle | [`lights`] | directional, point, spot; θ sweep |
//! | Phong illumination, light from behind, p, Phong vs Blinn-Phong | [`phong`] | terms, clamping, exponent sweep, lobes |
//! | Gooch, toon and cel | [`npr`] | Phong for reference, Gooch, toon, cel |
//! | environment mapping | [`environment`] | a sphere: mirror, glossy at 3 levels, refraction at 3 ratios and with Fresnel; the teapot: mirror, glossy, refraction, glass |
//! | flat / Gouraud / Phong, vertex normals, transforming normals | [`shading`] | whole and close-up; normals as lines; M vs (M^T)^-1 |
//! | shading is not shadowing | [`shadows`] | directional, spot and point light: shading only, hard and soft shadows |
//! | textures, glTF's metallic-roughness | [`materials`] | a textured torus under five models; spheres from smooth to rough, dielectric to metal |
//! | exposure and tone mapping | [`tonemap`] | one bright scene under each operator |
//!
//! Every panel is an ordinary illume render ([`illume_raster::render`], per-term
//! [`aov`](illume_raster::aov) passes, or a [`passes`](illume_raster::passes) pass with a
//! gallery-only model), at [`Options`]' size.

pub mod color;
pub mod environment;
pub mod lights;
pub mod materials;
pub mod npr;
pub mod phong;
pub mod shading;
pub mod shadows;
pub mod tonemap;

use crate::{FigureSpec, Options, Panel};
use glam::Vec3;
use illume_lighting::{Material, ReflectionModel, Rgb};
use illume_raster::{passes, Image, RenderSettings};
use illume_scene::{Camera, InputError, Scene};

/// Every figure, in the lecture's order.
pub const ALL: [FigureSpec; 17] = [
    color::COLOR_MULTIPLICATION,
    lights::LIGHT_SOURCES,
    lights::SPOT_ANGLE,
    phong::PHONG_TERMS,
    phong::LIGHT_FROM_BEHIND,
    phong::SPECULAR_EXPONENT,
    phong::PHONG_VS_BLINN,
    npr::NPR,
    environment::ENVIRONMENT,
    environment::TEAPOT,
    shading::SHADING_MODELS,
    shading::VERTEX_NORMALS,
    shading::TRANSFORMING_NORMALS,
    shadows::SHADOWS,
    materials::TEXTURED,
    materials::METAL_ROUGH,
    tonemap::TONE_MAPPING,
];

/// The render settings of a panel.
pub fn settings(opts: &Options) -> RenderSettings {
    RenderSettings {
        width: opts.panel_width,
        height: opts.panel_height,
        samples: opts.samples,
        background: Rgb::splat(0.035),
        cull_back_faces: false,
    }
}

/// The scene rendered as it is configured.
pub fn beauty(scene: &Scene, opts: &Options) -> Result<Image, InputError> {
    illume_raster::render(scene, &settings(opts))
}

/// The scene with every object lit by `model` instead of its own reflection model.
pub fn with_model<R: ReflectionModel + Copy>(
    scene: &Scene,
    opts: &Options,
    model: R,
) -> Result<Image, InputError> {
    let st = settings(opts);
    Ok(passes::render_with_model(scene, &st, |_| model, None)?.resolve(st.grid()))
}

/// A labelled panel, after which `tick` is called.
pub fn panel(label: impl Into<String>, image: Image, tick: &dyn Fn()) -> Panel {
    tick();
    Panel { label: label.into(), image }
}

/// A camera at `eye` looking at `target`, y up, with a `fov` degree vertical field of view.
pub fn camera(eye: Vec3, target: Vec3, fov: f32) -> Camera {
    let distance = (eye - target).length();
    Camera {
        eye,
        target,
        up: Vec3::Y,
        fov_y_deg: fov,
        orthographic: None,
        near: distance * 0.05,
        far: distance * 4.0,
    }
}

/// A material with colour `color` for ambient and diffuse, white specular `ks`, exponent `p`.
pub fn material(color: Rgb, ks: f32, p: f32) -> Material {
    Material { specular: Rgb::splat(ks), shininess: p, ..Material::new(color) }
}

#[cfg(test)]
mod tests;
