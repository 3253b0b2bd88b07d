//! Extra passes over a scene: every object drawn with another reflection model or another
//! shader, through the same generic [`pipeline::draw`], into a framebuffer of its own.
//!
//! This is how per-term images ([`aov`](crate::aov)) and the gallery's teaching figures
//! (an unclamped Lambert term, say) are made without touching the objects' configured
//! models: the caller picks, per object, a [`ReflectionModel`] (kept with the object's
//! shading model) or a whole [`Shader`]. Both are generic, so each pass is monomorphized
//! like an ordinary render. Objects are drawn in the render's order (transparent objects
//! last, back to front, blended with their opacity), so a pass lines up with the image.

use crate::frame::Frame;
use crate::pipeline::{self, Progress};
use crate::shading::Shader;
use crate::shadow::ShadowCache;
use crate::{Framebuffer, RenderSettings};
use glam::Vec3;
use illume_lighting::environment::Environment;
use illume_lighting::ReflectionModel;
use illume_scene::{InputError, Mesh, Object, Scene};
use std::sync::Arc;

/// What a pass shares across its objects: its frame (on the settings' background colour, with
/// no skybox: a pass shows the objects), its framebuffer and progress.
struct Pass<'a> {
    frame: Frame<'a>,
    fb: Framebuffer,
    progress: Progress<'a>,
}

impl<'a> Pass<'a> {
    fn new(
        scene: &'a Scene,
        settings: &'a RenderSettings,
        report: Option<&'a (dyn Fn(u64, u64) + Sync)>,
        shadows: Option<&mut ShadowCache>,
    ) -> Result<Pass<'a>, InputError> {
        let frame = Frame::new_cached(scene, settings, shadows)?.on_background(settings.background);
        let fb = frame.framebuffer();
        let progress = Progress::new(frame.work_units(&fb, |_| 1), report);
        Ok(Pass { frame, fb, progress })
    }
}

/// One object's draw within a pass: the caller picks the model (a `match` per object, so
/// that each object's model can be a different type).
pub struct ObjectDraw<'p, 'a> {
    pass: &'p mut Pass<'a>,
    object: &'p Object,
    mesh: &'p Mesh,
}

impl ObjectDraw<'_, '_> {
    /// Draws the object with `model`, keeping its material and shading model.
    pub fn with_model<R: ReflectionModel>(&mut self, model: &R) {
        let p = &mut *self.pass;
        let params = p.frame.params(self.object, self.mesh);
        p.frame.draw(&mut p.fb, self.object, model, &params, &p.progress);
    }

    /// The frame's environment, when an object or the background uses it.
    pub fn environment(&self) -> Option<Arc<Environment>> {
        self.pass.frame.environment()
    }
}

/// Renders `scene` calling `draw(object, drawer)` for each object in the render's order;
/// `drawer.with_model(&model)` draws it. Returns the supersampled framebuffer (resolve it
/// with `settings.grid()`).
pub fn render_each(
    scene: &Scene,
    settings: &RenderSettings,
    draw: impl FnMut(&Object, &mut ObjectDraw),
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
) -> Result<Framebuffer, InputError> {
    render_each_cached(scene, settings, draw, progress, None)
}

/// [`render_each`], the shadow maps taken from `shadows` (and kept there) when given.
pub fn render_each_cached(
    scene: &Scene,
    settings: &RenderSettings,
    mut draw: impl FnMut(&Object, &mut ObjectDraw),
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
    shadows: Option<&mut ShadowCache>,
) -> Result<Framebuffer, InputError> {
    let mut pass = Pass::new(scene, settings, progress, shadows)?;
    for (object, sorted) in pass.frame.order() {
        let mesh = sorted.as_ref().unwrap_or(&object.mesh);
        draw(object, &mut ObjectDraw { pass: &mut pass, object, mesh });
    }
    Ok(pass.fb)
}

/// Renders `scene` with every object's reflection model replaced by `model_for(object)`,
/// each object keeping its material and shading model. Returns the supersampled
/// framebuffer (resolve it with `settings.grid()`).
pub fn render_with_model<R: ReflectionModel>(
    scene: &Scene,
    settings: &RenderSettings,
    model_for: impl Fn(&Object) -> R,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
) -> Result<Framebuffer, InputError> {
    render_with_model_cached(scene, settings, model_for, progress, None)
}

/// [`render_with_model`], the shadow maps taken from `shadows` (and kept there) when given.
pub fn render_with_model_cached<R: ReflectionModel>(
    scene: &Scene,
    settings: &RenderSettings,
    model_for: impl Fn(&Object) -> R,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
    shadows: Option<&mut ShadowCache>,
) -> Result<Framebuffer, InputError> {
    render_each_cached(scene, settings, |o, d| d.with_model(&model_for(o)), progress, shadows)
}

/// Renders `scene` drawing each object with the shader `shader_for(object, eye)` (`eye`
/// is the camera position, world space). Returns the supersampled framebuffer.
pub fn render_with_shader<S: Shader>(
    scene: &Scene,
    settings: &RenderSettings,
    shader_for: impl Fn(&Object, Vec3) -> S,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
) -> Result<Framebuffer, InputError> {
    render_with_shader_cached(scene, settings, shader_for, progress, None)
}

/// [`render_with_shader`], the shadow maps taken from `shadows` (and kept there) when given.
pub fn render_with_shader_cached<S: Shader>(
    scene: &Scene,
    settings: &RenderSettings,
    shader_for: impl Fn(&Object, Vec3) -> S,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
    shadows: Option<&mut ShadowCache>,
) -> Result<Framebuffer, InputError> {
    let mut pass = Pass::new(scene, settings, progress, shadows)?;
    for (object, sorted) in pass.frame.order() {
        let shader = shader_for(object, pass.frame.eye);
        let params = pass.frame.params(object, sorted.as_ref().unwrap_or(&object.mesh));
        pipeline::draw(&mut pass.fb, &shader, &params, &pass.progress);
    }
    Ok(pass.fb)
}
