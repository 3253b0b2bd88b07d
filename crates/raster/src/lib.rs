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
//! - [`shadow`]: shadow maps (orthographic, perspective, cube) drawn by the same pipeline,
//!   and the visibility V of each shadowed light;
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

#![deny(unsafe_code)]

pub mod aov;
pub mod background;
pub mod clip;
pub mod compare;
pub mod frame;
pub mod framebuffer;
pub mod output;
pub mod passes;
pub mod pipeline;
pub mod post;
pub mod settings;
pub mod shading;
pub mod shadow;
pub mod simd;

pub use framebuffer::{Framebuffer, Image};
pub use output::{Encoding, Format};
pub use settings::RenderSettings;

pub use frame::Canvas;

/// The stack a thread that draws should have: 16 MiB of address space (pages are committed only
/// as they are used). Optimized builds need far less; in the debug profile this crate is built
/// unoptimized (the workspace's Cargo.toml), and there a pixel loop, inlined whole, keeps every
/// temporary on the stack and its frame can pass the 2 MiB threads get by default. The
/// command-line tool's and the viewer's threads are given it; rayon's global pool in another
/// program takes `RUST_MIN_STACK` (which `.cargo/config.toml` sets for what cargo runs).
pub const THREAD_STACK: usize = 16 << 20;

use frame::{DrawWith, Frame};
use illume_scene::{InputError, Object, Scene};
use pipeline::Progress;
use post::outline::OutlineScratch;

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
    let mut canvas = Canvas::new();
    render_samples_into(scene, settings, &mut canvas, progress)?;
    // One frame only: the draws' kept buffers are not needed again (and would be held
    // through the resolve beside the image).
    canvas.fb.buffers = Default::default();
    Ok(canvas.fb)
}

/// Renders one frame into `canvas` and resolves it into `image`, reusing both allocations
/// when the size has not changed: what an interactive viewer or a benchmark does frame after
/// frame. The result is the same as [`render`]'s.
pub fn render_into(
    scene: &Scene,
    settings: &RenderSettings,
    canvas: &mut Canvas,
    image: &mut Image,
) -> Result<(), InputError> {
    render_samples_into(scene, settings, canvas, None)?;
    canvas.fb.resolve_into(settings.grid(), image);
    Ok(())
}

/// [`render_samples`] into `canvas` (reallocated only if its size differs).
pub fn render_samples_into(
    scene: &Scene,
    settings: &RenderSettings,
    canvas: &mut Canvas,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
) -> Result<(), InputError> {
    let frame = Frame::new_cached(scene, settings, Some(&mut canvas.shadows))?;
    let outlines = scene.objects.iter().any(|o| o.is_outlined());
    if outlines {
        validate_outlines(&frame)?;
    }
    let fb = &mut canvas.fb;
    // Each tile's samples are cleared by the first draw into it, right before it draws
    // (Framebuffer::clear_lazily); those nothing drew into, by the settle below.
    frame.clear_lazily(fb);
    // The G-buffer pass draws the opaque objects once more.
    let passes = |o: &Object| if outlines && !o.is_transparent() { 2 } else { 1 };
    let progress = Progress::new(frame.work_units(fb, passes), progress);
    // The outline scratch (G-buffer target, marks) is kept in the canvas from frame to frame.
    let mut scratch = outlines.then(|| {
        let s = canvas.outline.get_or_insert_with(|| Box::new(OutlineScratch::new(fb.width, fb.height)));
        s.gbuffer.reset(fb, frame.view_from_world);
        s
    });
    let order = frame.order();
    // outlined[id]: id 0 is the background, objects are numbered in draw order from 1.
    let mut outlined = vec![false];
    if let Some(s) = &mut scratch {
        // The G-buffer first, as a depth pre-pass. Transparent objects stay out of it: they
        // are not outlined and do not hide the outlines of what is seen through them.
        for (object, sorted) in order.iter().filter(|(o, _)| !o.is_transparent()) {
            outlined.push(object.is_outlined());
            let params = frame.params(object, sorted.as_ref().unwrap_or(&object.mesh));
            s.gbuffer.draw_object(outlined.len() as u32 - 1, object, &params, &progress);
        }
        // Its depth is what the opaque draws below leave, the same geometry in the same order:
        // primed with it, the colour target's strict depth test lets through exactly the
        // fragment that ends up visible in each sample (the first at the nearest depth), so
        // the image is the same and hidden fragments are never shaded.
        fb.prime_depth(&s.gbuffer.target);
    }
    for (object, sorted) in &order {
        let params = frame.params(object, sorted.as_ref().unwrap_or(&object.mesh));
        let draw = DrawWith { frame: &frame, fb: &mut *fb, object, params: &params, progress: &progress };
        frame.with_model(&object.reflection, draw);
    }
    fb.settle();
    if let Some(s) = scratch {
        post::outline::draw_outlines(
            fb,
            s,
            &outlined,
            &scene.outline,
            frame.camera.clip_from_view(frame.aspect),
            settings.grid(),
        );
    }
    Ok(())
}

/// The outline pass's limits: the outline style, a perspective camera, the number of opaque
/// objects (ids in the G-buffer) and the memory of its targets.
fn validate_outlines(frame: &Frame) -> Result<(), InputError> {
    let (scene, settings) = (frame.scene, frame.settings);
    scene.outline.validate()?;
    // The outline pass reconstructs view positions with a perspective's depth.
    if frame.camera.orthographic.is_some() {
        return Err(InputError::at_key("camera.orthographic", "outlines need a perspective camera"));
    }
    let opaque = scene.objects.iter().filter(|o| !o.is_transparent()).count();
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
    Ok(())
}
