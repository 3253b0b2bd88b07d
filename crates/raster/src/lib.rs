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
//! - [`aov`]: per-term images (ambient, diffuse, specular, normal, depth, n·l), as extra
//!   [`passes`] with other reflection models or shaders;
//! - [`compare`]: PSNR, error and SSIM between two images, error heat maps;
//! - [`background`]: the environment as a skybox behind the scene;
//! - [`post`]: outlines (silhouettes, creases, object borders) from a G-buffer drawn through
//!   the same pipeline, before the resolve;
//! - [`output`]: sRGB or linear PNG (8/16-bit) and float OpenEXR, written atomically.
//!
//! The per-pixel path allocates nothing and calls nothing dynamically: the reflection model
//! and shading model are matched once per object and the loops below are monomorphized.
//! The environment-mapped models get the scene's prepared environment (or the shared
//! procedural one) at draw time; the glossy model's pre-filtered levels are computed on
//! first use and cached in the environment.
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

#![forbid(unsafe_code)]

pub mod aov;
pub mod background;
pub mod clip;
pub mod compare;
pub mod framebuffer;
pub mod output;
pub mod passes;
pub mod pipeline;
pub mod post;
pub mod settings;
pub mod setup;
pub mod shading;
pub mod simd;

pub use framebuffer::{Framebuffer, Image};
pub use output::{Encoding, Format};
pub use settings::RenderSettings;

use illume_lighting::{Glossy, Mirror, Reflection, ReflectionModel, Refraction};
use illume_scene::{Background, InputError, Mesh, Object, Scene, ShadingModel};
use pipeline::{DrawParams, Progress};
use post::outline::OutlineScratch;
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
    let mut fb = Framebuffer::new(0, 0, settings.background);
    render_samples_into(scene, settings, &mut fb, progress)?;
    Ok(fb)
}

/// Renders one frame into `fb` and resolves it into `image`, reusing both allocations when
/// the size has not changed: what an interactive viewer or a benchmark does frame after
/// frame. The result is the same as [`render`]'s.
pub fn render_into(
    scene: &Scene,
    settings: &RenderSettings,
    fb: &mut Framebuffer,
    image: &mut Image,
) -> Result<(), InputError> {
    render_samples_into(scene, settings, fb, None)?;
    fb.resolve_into(settings.grid(), image);
    Ok(())
}

/// [`render_samples`] into an existing framebuffer (reallocated only if its size differs).
pub fn render_samples_into(
    scene: &Scene,
    settings: &RenderSettings,
    fb: &mut Framebuffer,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
) -> Result<(), InputError> {
    settings.validate()?;
    let aspect = settings.width as f32 / settings.height as f32;
    let camera = scene.camera_or_framing(aspect);
    camera.validate()?;
    // What the lighting's view vector points to (parallel rays for an orthographic camera).
    let eye = camera.view_point();
    let s = settings.grid() as i32;
    let outlines = scene.objects.iter().any(|o| o.is_outlined());
    if outlines {
        scene.outline.validate()?;
        // The outline pass reconstructs view positions with a perspective's depth.
        if camera.orthographic.is_some() {
            return Err(InputError::at_key("camera.orthographic", "outlines need a perspective camera"));
        }
        let opaque = scene.objects.iter().filter(|o| o.material.opacity >= 1.0).count();
        if opaque as u64 >= post::gbuffer::MAX_ID as u64 {
            return Err(InputError::at_key(
                "object",
                format!("with outlines, at most {} opaque objects, not {opaque}", post::gbuffer::MAX_ID - 1),
            ));
        }
        let extra = settings.width as u64 * settings.height as u64 * settings.samples as u64;
        let bytes = settings.memory_needed() + extra * post::gbuffer::BYTES_PER_SAMPLE;
        if bytes > settings::MAX_BYTES {
            return Err(InputError::at_key(
                "render.samples",
                format!(
                    "with outlines, a {}×{} image with {} samples per pixel needs {:.1} GiB of memory; the limit is {} GiB",
                    settings.width,
                    settings.height,
                    settings.samples,
                    bytes as f64 / (1u64 << 30) as f64,
                    settings::MAX_BYTES >> 30
                ),
            ));
        }
    }
    let background = match scene.background {
        Some(Background::Color(c)) if !c.is_finite() => {
            return Err(InputError::at_key("background", "the colour must be finite"));
        }
        Some(Background::Color(c)) => c,
        _ => settings.background,
    };
    let (w, h) = (settings.width as i32 * s, settings.height as i32 * s);
    if fb.width == w && fb.height == h {
        fb.clear(background);
    } else {
        *fb = Framebuffer::new(w, h, background);
    }
    let fb = &mut *fb;
    // The G-buffer pass draws the opaque objects once more.
    let total = scene
        .objects
        .iter()
        .map(|o| {
            let passes = if outlines && o.material.opacity >= 1.0 { 2 } else { 1 };
            passes * pipeline::work_units(&o.mesh, fb)
        })
        .sum();
    let progress = Progress::new(total, progress);
    let clip_from_world = camera.clip_from_world(aspect);
    let view_from_world = camera.view_from_world();
    if scene.background == Some(Background::Environment) {
        background::fill_environment(fb, scene.environment_or_procedural().base(), clip_from_world, eye);
    }
    // The outline scratch (G-buffer target, marks) is kept in `fb` from frame to frame; it is
    // taken out while `fb` is drawn into.
    let mut scratch = outlines.then(|| {
        let mut s = fb.outline.take().unwrap_or_else(|| Box::new(OutlineScratch::new(fb.width, fb.height)));
        // Gives the G-buffer `fb`'s cleared depth; `fb` gets it back, primed, below.
        s.gbuffer.reset(fb, view_from_world);
        s
    });
    let order = draw_order(scene, view_from_world);
    let params = |object, sorted| draw_params(object, sorted, clip_from_world, settings);
    // outlined[id]: id 0 is the background, objects are numbered in draw order from 1.
    let mut outlined = vec![false];
    if let Some(s) = &mut scratch {
        // The G-buffer first, as a depth pre-pass. Transparent objects stay out of it: they
        // are not outlined and do not hide the outlines of what is seen through them.
        for (object, sorted) in order.iter().filter(|(o, _)| o.material.opacity >= 1.0) {
            outlined.push(object.is_outlined());
            s.gbuffer.draw(outlined.len() as u32 - 1, &params(object, sorted), &progress);
        }
        // Its depth is what the opaque draws below leave, the same geometry in the same order:
        // primed with it, the colour target's strict depth test lets through exactly the
        // fragment that ends up visible in each sample (the first at the nearest depth), so
        // the image is the same and hidden fragments are never shaded.
        fb.prime_depth(&s.gbuffer.target);
    }
    for (object, sorted) in &order {
        let params = params(object, sorted);
        match &object.reflection {
            Reflection::Phong(model) => {
                draw_object(fb, scene, object, model, eye, settings, &params, &progress)
            }
            Reflection::Gooch(model) => {
                draw_object(fb, scene, object, model, eye, settings, &params, &progress)
            }
            // Cel shades like toon; its outlines are a post pass.
            Reflection::Toon(model) | Reflection::Cel(model) => {
                draw_object(fb, scene, object, model, eye, settings, &params, &progress)
            }
            Reflection::Mirror(phong) => {
                let env = scene.environment_or_procedural();
                let model = Mirror { env: env.base(), phong: *phong };
                draw_object(fb, scene, object, &model, eye, settings, &params, &progress)
            }
            Reflection::Glossy(phong) => {
                let env = scene.environment_or_procedural();
                let model = Glossy { env: env.prefiltered(), phong: *phong };
                draw_object(fb, scene, object, &model, eye, settings, &params, &progress)
            }
            Reflection::Refract(options) => {
                let env = scene.environment_or_procedural();
                let model = Refraction { env: env.base(), options: *options };
                draw_object(fb, scene, object, &model, eye, settings, &params, &progress)
            }
        }
    }
    if let Some(mut s) = scratch {
        post::outline::draw_outlines(
            fb,
            &mut s,
            &outlined,
            &scene.outline,
            camera.clip_from_view(aspect),
            settings.grid(),
        );
        fb.outline = Some(s);
    }
    Ok(())
}

/// How `object` (with its triangles in `sorted` order, if given) is drawn.
fn draw_params<'a>(
    object: &'a Object,
    sorted: &'a Option<Mesh>,
    clip_from_world: glam::Mat4,
    settings: &RenderSettings,
) -> DrawParams<'a> {
    DrawParams {
        mesh: sorted.as_ref().unwrap_or(object.mesh.as_ref()),
        transform: &object.transform,
        clip_from_world,
        cull_back_faces: settings.cull_back_faces,
        opacity: object.material.opacity,
    }
}

/// The order objects are drawn in: the opaque ones in scene order, then the transparent ones
/// (opacity < 1) back to front by the view depth of their bounding box's centre, each with its
/// triangles sorted back to front by the view depth of their centroids (the blended draws of
/// the pipeline need far before near). Ties keep the scene's (and the mesh's) order, so the
/// order, and the image, are deterministic.
pub(crate) fn draw_order(scene: &Scene, view_from_world: glam::Mat4) -> Vec<(&Object, Option<Mesh>)> {
    let depth = |p: glam::Vec3| -view_from_world.transform_point3(p).z;
    let mut order: Vec<(&Object, Option<Mesh>)> =
        scene.objects.iter().filter(|o| o.material.opacity >= 1.0).map(|o| (o, None)).collect();
    let mut transparent: Vec<(f32, &Object)> = scene
        .objects
        .iter()
        .filter(|o| o.material.opacity < 1.0)
        .map(|o| (depth(o.world_bounds().center()), o))
        .collect();
    transparent.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (_, o) in transparent {
        let mesh = &o.mesh;
        let mut tris: Vec<(f32, [u32; 3])> = mesh
            .indices
            .iter()
            .map(|t| {
                let c = t.map(|i| o.transform.point(mesh.positions[i as usize]));
                (depth((c[0] + c[1] + c[2]) / 3.0), *t)
            })
            .collect();
        tris.sort_by(|a, b| b.0.total_cmp(&a.0));
        let sorted = Mesh {
            positions: mesh.positions.clone(),
            normals: mesh.normals.clone(),
            uvs: mesh.uvs.clone(),
            indices: tris.into_iter().map(|(_, t)| t).collect(),
        };
        order.push((o, Some(sorted)));
    }
    order
}

/// Picks the shading pipeline for one object and draws it: the one `match` per draw. Phong
/// shading of a [batched](ReflectionModel::BATCHED) model draws through the packed lanes
/// ([`pipeline::draw_lanes`]); flat and Gouraud shading batch their per-triangle and
/// per-vertex stages by themselves.
#[allow(clippy::too_many_arguments)]
pub(crate) fn draw_object<R: ReflectionModel>(
    fb: &mut Framebuffer,
    scene: &Scene,
    object: &Object,
    model: &R,
    eye: glam::Vec3,
    settings: &RenderSettings,
    params: &DrawParams,
    progress: &Progress,
) {
    let ctx = shade_context(scene, object, model, eye);
    match object.shading {
        ShadingModel::Flat => pipeline::draw(fb, &Flat { ctx }, params, progress),
        ShadingModel::Gouraud => {
            pipeline::draw(fb, &Gouraud { ctx, two_sided: !settings.cull_back_faces }, params, progress)
        }
        ShadingModel::Phong if R::BATCHED => {
            pipeline::draw_lanes(fb, &PhongShading { ctx }, params, progress)
        }
        ShadingModel::Phong => pipeline::draw(fb, &PhongShading { ctx }, params, progress),
    }
}

/// What the shaders see of `object` and `scene`.
fn shade_context<'a, R>(
    scene: &'a Scene,
    object: &'a Object,
    model: &'a R,
    eye: glam::Vec3,
) -> ShadeContext<'a, R> {
    ShadeContext {
        model,
        material: &object.material,
        lights: &scene.lights,
        ambient: scene.ambient,
        eye,
        mirroring: object.transform.is_mirroring(),
    }
}
