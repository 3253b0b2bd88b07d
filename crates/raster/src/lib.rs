//! # illume-raster
//!
//! illume's CPU renderer: a tile-based, multi-threaded triangle rasterizer that evaluates the
//! lecture's reflection models under its three shading models.
//!
//! - [`render`] draws a [`Scene`] into a linear-light [`Image`];
//! - [`shading`]: flat, Gouraud and Phong shading as [`shading::Shader`] pipelines;
//! - [`pipeline`]: vertex stage, near-plane clipping ([`clip`]), fixed-point triangle setup
//!   with the top-left fill rule ([`setup`]), binning into tiles, depth test;
//! - [`framebuffer`]: tiles of colour and depth, supersample resolve;
//! - [`output`]: sRGB or linear PNG (8/16-bit) and float OpenEXR, written atomically.
//!
//! The per-pixel path allocates nothing and calls nothing dynamically: the reflection model
//! and shading model are matched once per object and the loops below are monomorphized.
//!
//! ```
//! use illume_raster::{render, RenderSettings};
//! use illume_scene::Scene;
//!
//! let scene = Scene::showcase();
//! let settings = RenderSettings { width: 64, height: 48, ..RenderSettings::default() };
//! let image = render(&scene, &settings).unwrap();
//! assert_eq!(image.pixels.len(), 64 * 48);
//! ```

pub mod clip;
pub mod framebuffer;
pub mod output;
pub mod pipeline;
pub mod settings;
pub mod setup;
pub mod shading;

pub use framebuffer::{Framebuffer, Image};
pub use output::{Encoding, Format};
pub use settings::RenderSettings;

use illume_lighting::{Reflection, ReflectionModel};
use illume_scene::{InputError, Object, Scene, ShadingModel};
use pipeline::{DrawParams, Progress};
use shading::{Flat, Gouraud, PhongShading, ShadeContext};

/// Renders `scene` with `settings`; see [`render_with_progress`].
pub fn render(scene: &Scene, settings: &RenderSettings) -> Result<Image, InputError> {
    render_with_progress(scene, settings, None)
}

/// Renders `scene` with `settings` into a linear-light image, calling `progress(done,
/// total)` as tiles finish. Uses the current rayon thread pool; the image does not depend
/// on its size.
///
/// Errors when the settings or the scene's camera are out of range.
pub fn render_with_progress(
    scene: &Scene,
    settings: &RenderSettings,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
) -> Result<Image, InputError> {
    let fb = render_samples(scene, settings, progress)?;
    Ok(fb.resolve(settings.grid()))
}

/// Renders into the supersampled framebuffer, before the resolve: for callers that need the
/// per-sample colour and depth.
pub fn render_samples(
    scene: &Scene,
    settings: &RenderSettings,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
) -> Result<Framebuffer, InputError> {
    settings.validate()?;
    let aspect = settings.width as f32 / settings.height as f32;
    let camera = scene.camera_or_framing(aspect);
    camera.validate()?;
    let s = settings.grid() as i32;
    let mut fb = Framebuffer::new(settings.width as i32 * s, settings.height as i32 * s, settings.background);
    let total = scene.objects.iter().map(|o| pipeline::work_units(&o.mesh, &fb)).sum();
    let progress = Progress::new(total, progress);
    let clip_from_world = camera.clip_from_world(aspect);
    for object in &scene.objects {
        let params = DrawParams {
            mesh: &object.mesh,
            transform: &object.transform,
            clip_from_world,
            cull_back_faces: settings.cull_back_faces,
        };
        match &object.reflection {
            Reflection::Phong(model) => {
                draw_object(&mut fb, scene, object, model, camera.eye, settings, &params, &progress)
            }
        }
    }
    Ok(fb)
}

/// Picks the shading pipeline for one object and draws it: the one `match` per draw.
#[allow(clippy::too_many_arguments)]
fn draw_object<R: ReflectionModel>(
    fb: &mut Framebuffer,
    scene: &Scene,
    object: &Object,
    model: &R,
    eye: glam::Vec3,
    settings: &RenderSettings,
    params: &DrawParams,
    progress: &Progress,
) {
    let ctx = ShadeContext {
        model,
        material: &object.material,
        lights: &scene.lights,
        ambient: scene.ambient,
        eye,
        mirroring: object.transform.is_mirroring(),
    };
    match object.shading {
        ShadingModel::Flat => pipeline::draw(fb, &Flat { ctx }, params, progress),
        ShadingModel::Gouraud => {
            pipeline::draw(fb, &Gouraud { ctx, two_sided: !settings.cull_back_faces }, params, progress)
        }
        ShadingModel::Phong => pipeline::draw(fb, &PhongShading { ctx }, params, progress),
    }
}
