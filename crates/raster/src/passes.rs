//! Extra passes over a scene: every object drawn with another reflection model or another
//! shader, through the same generic [`pipeline::draw`], into a framebuffer of its own.
//!
//! This is how per-term images ([`aov`](crate::aov)) and the gallery's teaching figures
//! (an unclamped Lambert term, say) are made without touching the objects' configured
//! models: the caller picks, per object, a [`ReflectionModel`] (kept with the object's
//! shading model) or a whole [`Shader`]. Both are generic, so each pass is monomorphized
//! like an ordinary render. Objects are drawn in the render's order (transparent objects
//! last, back to front, blended with their opacity), so a pass lines up with the image.

use crate::pipeline::{self, DrawParams, Progress};
use crate::shading::Shader;
use crate::{Framebuffer, RenderSettings};
use glam::{Mat4, Vec3};
use illume_lighting::ReflectionModel;
use illume_scene::{InputError, Mesh, Object, Scene};

/// What a pass shares across its objects.
struct Pass<'a> {
    fb: Framebuffer,
    eye: Vec3,
    clip_from_world: Mat4,
    view_from_world: Mat4,
    progress: Progress<'a>,
}

impl<'a> Pass<'a> {
    fn new(
        scene: &Scene,
        settings: &RenderSettings,
        report: Option<&'a (dyn Fn(u64, u64) + Sync)>,
    ) -> Result<Pass<'a>, InputError> {
        settings.validate()?;
        let aspect = settings.width as f32 / settings.height as f32;
        let camera = scene.camera_or_framing(aspect);
        camera.validate()?;
        let s = settings.grid() as i32;
        let fb = Framebuffer::new(settings.width as i32 * s, settings.height as i32 * s, settings.background);
        let total = scene.objects.iter().map(|o| pipeline::work_units(&o.mesh, &fb)).sum();
        Ok(Pass {
            fb,
            eye: camera.view_point(),
            clip_from_world: camera.clip_from_world(aspect),
            view_from_world: camera.view_from_world(),
            progress: Progress::new(total, report),
        })
    }

    fn params<'o>(&self, object: &'o Object, mesh: &'o Mesh, settings: &RenderSettings) -> DrawParams<'o> {
        DrawParams {
            mesh,
            transform: &object.transform,
            clip_from_world: self.clip_from_world,
            cull_back_faces: settings.cull_back_faces,
            opacity: object.material.opacity,
        }
    }
}

/// One object's draw within a pass: the caller picks the model (a `match` per object, so
/// that each object's model can be a different type).
pub struct ObjectDraw<'p, 'a> {
    pass: &'p mut Pass<'a>,
    scene: &'p Scene,
    object: &'p Object,
    params: DrawParams<'p>,
    settings: &'p RenderSettings,
}

impl ObjectDraw<'_, '_> {
    /// Draws the object with `model`, keeping its material and shading model.
    pub fn with_model<R: ReflectionModel>(&mut self, model: &R) {
        let p = &mut *self.pass;
        crate::draw_object(
            &mut p.fb,
            self.scene,
            self.object,
            model,
            p.eye,
            self.settings,
            &self.params,
            &p.progress,
        );
    }
}

/// Renders `scene` calling `draw(object, drawer)` for each object in the render's order;
/// `drawer.with_model(&model)` draws it. Returns the supersampled framebuffer (resolve it
/// with `settings.grid()`).
pub fn render_each(
    scene: &Scene,
    settings: &RenderSettings,
    mut draw: impl FnMut(&Object, &mut ObjectDraw),
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
) -> Result<Framebuffer, InputError> {
    let mut pass = Pass::new(scene, settings, progress)?;
    let view_from_world = pass.view_from_world;
    for (object, sorted) in crate::draw_order(scene, view_from_world) {
        let params = pass.params(object, sorted.as_ref().unwrap_or(&object.mesh), settings);
        let mut drawer = ObjectDraw { pass: &mut pass, scene, object, params, settings };
        draw(object, &mut drawer);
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
    render_each(scene, settings, |o, d| d.with_model(&model_for(o)), progress)
}

/// Renders `scene` drawing each object with the shader `shader_for(object, eye)` (`eye`
/// is the camera position, world space). Returns the supersampled framebuffer.
pub fn render_with_shader<S: Shader>(
    scene: &Scene,
    settings: &RenderSettings,
    shader_for: impl Fn(&Object, Vec3) -> S,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
) -> Result<Framebuffer, InputError> {
    let mut pass = Pass::new(scene, settings, progress)?;
    for (object, sorted) in crate::draw_order(scene, pass.view_from_world) {
        let shader = shader_for(object, pass.eye);
        let params = pass.params(object, sorted.as_ref().unwrap_or(&object.mesh), settings);
        pipeline::draw(&mut pass.fb, &shader, &params, &pass.progress);
    }
    Ok(pass.fb)
}
