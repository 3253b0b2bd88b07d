//! One frame of a scene, set up in one place.
//!
//! A [`Frame`] validates the settings, the camera and the background once, and holds what
//! every draw of the frame shares: the camera's matrices, the draw order (transparent objects
//! last, back to front), the scene's environment and the shadowed lights' maps (drawn once
//! per frame, before any object). The beauty image ([`crate::render`]),
//! the per-term images ([`crate::aov`]) and the extra passes ([`crate::passes`]) all draw
//! through it, so they line up sample for sample and validate the same way.
//!
//! A [`Canvas`] is what one frame leaves for the next to reuse: the framebuffer and the
//! outline pass's scratch (its G-buffer and marks). Keeping the scratch here, not in the
//! [`Framebuffer`], leaves the framebuffer knowing nothing of the passes drawn into it.

use crate::pipeline::{self, DrawParams, Progress};
use crate::post::outline::OutlineScratch;
use crate::shading::{with_object_shader, LaneShader, ShadeContext, Shader, UseShader};
use crate::shadow::{ShadowCache, ShadowMaps};
use crate::{Framebuffer, RenderSettings};
use glam::{Mat4, Vec3};
use illume_lighting::environment::Environment;
use illume_lighting::{Glossy, Mirror, Reflection, ReflectionModel, Refraction, Rgb};
use illume_scene::{Background, Camera, InputError, Mesh, Object, Scene};
use std::sync::Arc;

/// What a frame leaves for the next: the framebuffer (its samples before the resolve) and
/// the outline pass's scratch, both reused while the size stays the same.
pub struct Canvas {
    pub(crate) fb: Framebuffer,
    pub(crate) outline: Option<Box<OutlineScratch>>,
    /// The last frame's shadow maps, reused while lights and geometry stay the same.
    pub(crate) shadows: ShadowCache,
}

impl Default for Canvas {
    fn default() -> Canvas {
        Canvas::new()
    }
}

impl Canvas {
    /// An empty canvas; the first frame allocates it.
    pub fn new() -> Canvas {
        Canvas { fb: Framebuffer::new(0, 0, Rgb::BLACK), outline: None, shadows: ShadowCache::default() }
    }

    /// The last frame's samples.
    pub fn framebuffer(&self) -> &Framebuffer {
        &self.fb
    }

    /// The shadow maps kept from the last frame.
    pub fn shadow_cache(&self) -> &ShadowCache {
        &self.shadows
    }

    /// The shadow maps kept from the last frame, for passes over the same scene
    /// ([`aov::render_aov_cached`](crate::aov::render_aov_cached)) to reuse.
    pub fn shadow_cache_mut(&mut self) -> &mut ShadowCache {
        &mut self.shadows
    }

    /// The last frame's samples, without the scratch.
    pub fn into_framebuffer(self) -> Framebuffer {
        self.fb
    }
}

/// Something that draws with a reflection model chosen at run time: [`Frame::with_model`]
/// turns an object's [`Reflection`] into its model type, then calls [`UseModel::with`]
/// once, monomorphized for that type.
pub(crate) trait UseModel {
    /// Draws with `model`.
    fn with<R: ReflectionModel>(self, model: &R);
}

/// One frame of `scene` under `settings`, validated.
pub(crate) struct Frame<'a> {
    pub scene: &'a Scene,
    pub settings: &'a RenderSettings,
    pub aspect: f32,
    pub camera: Camera,
    /// What the lighting's view vector points to: the eye, or for an orthographic camera a
    /// point far behind it along the view direction (parallel rays).
    pub eye: Vec3,
    pub clip_from_world: Mat4,
    pub view_from_world: Mat4,
    /// The colour behind the objects (the scene's, else the settings').
    pub background: Rgb,
    /// Whether the environment is drawn behind the objects instead.
    skybox: bool,
    /// The scene's environment, or the shared procedural one, when something uses it.
    environment: Option<Arc<Environment>>,
    /// The shadowed lights' maps, drawn once per frame (or kept from the last frame of the
    /// canvas); `None` when no light casts shadows.
    shadows: Option<Arc<ShadowMaps>>,
}

impl<'a> Frame<'a> {
    /// Validates `settings`, the camera and the background; draws the shadow maps, or takes
    /// them from `cache` when nothing they depend on has changed since its last frame.
    pub fn new_cached(
        scene: &'a Scene,
        settings: &'a RenderSettings,
        cache: Option<&mut ShadowCache>,
    ) -> Result<Frame<'a>, InputError> {
        settings.validate()?;
        let aspect = settings.width as f32 / settings.height as f32;
        let camera = scene.camera_or_framing(aspect);
        camera.validate()?;
        let background = match scene.background {
            Some(Background::Color(c)) if !c.is_finite() => {
                return Err(InputError::at_key("background", "the colour must be finite"));
            }
            Some(Background::Color(c)) => c,
            _ => settings.background,
        };
        let uses_environment = scene.background == Some(Background::Environment)
            || scene.objects.iter().any(|o| o.reflection.uses_environment());
        ShadowMaps::validate(scene)?;
        let shadows = scene.lights.iter().any(|l| l.shadow().is_some()).then(|| match cache {
            Some(cache) => cache.maps(scene),
            None => Arc::new(ShadowMaps::build(scene)),
        });
        Ok(Frame {
            scene,
            settings,
            aspect,
            camera,
            eye: camera.view_point(),
            clip_from_world: camera.clip_from_world(aspect),
            view_from_world: camera.view_from_world(),
            background,
            skybox: scene.background == Some(Background::Environment),
            environment: uses_environment.then(|| scene.environment_or_procedural()),
            shadows,
        })
    }

    /// The same frame on a plain background colour, with no skybox (the extra passes).
    pub fn on_background(self, background: Rgb) -> Frame<'a> {
        Frame { background, skybox: false, ..self }
    }

    /// Samples across and down.
    pub fn size(&self) -> (i32, i32) {
        let s = self.settings.grid() as i32;
        (self.settings.width as i32 * s, self.settings.height as i32 * s)
    }

    /// `fb` made this frame's size and cleared to its background, keeping the allocation
    /// when the size is the same; the environment drawn behind when it is the background.
    pub fn clear(&self, fb: &mut Framebuffer) {
        self.clear_lazily(fb);
        fb.settle();
    }

    /// [`Frame::clear`] with the tiles' samples left to the draws that write them
    /// ([`Framebuffer::clear_lazily`]): nothing may read `fb` before
    /// [`Framebuffer::settle`].
    pub(crate) fn clear_lazily(&self, fb: &mut Framebuffer) {
        let (w, h) = self.size();
        if fb.width == w && fb.height == h {
            fb.clear_lazily(self.background);
        } else {
            *fb = Framebuffer::new(w, h, self.background);
        }
        if self.skybox {
            let env = self.environment.as_ref().expect("the environment is the background");
            crate::background::fill_environment(fb, env.base(), self.clip_from_world, self.eye);
        }
    }

    /// A framebuffer for this frame, cleared.
    pub fn framebuffer(&self) -> Framebuffer {
        let mut fb = Framebuffer::new(0, 0, self.background);
        self.clear(&mut fb);
        fb
    }

    /// Tile passes of drawing every object `passes(object)` times into `fb`: what a
    /// [`Progress`] counts towards.
    pub fn work_units(&self, fb: &Framebuffer, passes: impl Fn(&Object) -> u64) -> u64 {
        self.scene.objects.iter().map(|o| passes(o) * pipeline::work_units(&o.mesh, fb)).sum()
    }

    /// The objects in the order they are drawn: the opaque ones in scene order, then the
    /// transparent ones ([`Object::is_transparent`]) back to front by the view depth of their bounding
    /// box's centre, each with its triangles sorted back to front by the view depth of their
    /// centroids (the blended draws of the pipeline need far before near). Ties keep the
    /// scene's (and the mesh's) order, so the order, and the image, are deterministic.
    pub fn order(&self) -> Vec<(&'a Object, Option<Mesh>)> {
        let view_from_world = self.view_from_world;
        let depth = |p: Vec3| -view_from_world.transform_point3(p).z;
        let objects = &self.scene.objects;
        let mut order: Vec<(&Object, Option<Mesh>)> =
            objects.iter().filter(|o| !o.is_transparent()).map(|o| (o, None)).collect();
        let mut transparent: Vec<(f32, &Object)> = objects
            .iter()
            .filter(|o| o.is_transparent())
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
                uvs1: mesh.uvs1.clone(),
                colors: mesh.colors.clone(),
                tangents: mesh.tangents.clone(),
                indices: tris.into_iter().map(|(_, t)| t).collect(),
            };
            order.push((o, Some(sorted)));
        }
        order
    }

    /// How `object` is drawn, with its triangles in `mesh` (its own, or sorted).
    pub fn params<'o>(&self, object: &'o Object, mesh: &'o Mesh) -> DrawParams<'o> {
        DrawParams {
            mesh,
            transform: &object.transform,
            clip_from_world: self.clip_from_world,
            cull_back_faces: self.settings.cull_back_faces || !object.double_sided,
            opacity: object.material.opacity,
        }
    }

    /// Calls `use_model.with(&model)` with the model `reflection` names, the
    /// environment-mapped ones given this frame's environment.
    pub fn with_model(&self, reflection: &Reflection, use_model: impl UseModel) {
        with_model(self.environment.as_deref(), reflection, use_model)
    }

    /// The environment, when an object or the background uses it.
    pub fn environment(&self) -> Option<Arc<Environment>> {
        self.environment.clone()
    }

    /// Draws `object` into `fb` with `model` under the object's shading model
    /// ([`with_object_shader`]: the one `match` per draw). Phong shading of a
    /// [batched](ReflectionModel::BATCHED) model draws through the packed lanes
    /// ([`pipeline::draw_lanes`]); flat and Gouraud shading batch their per-triangle and
    /// per-vertex stages by themselves.
    pub fn draw<R: ReflectionModel>(
        &self,
        fb: &mut Framebuffer,
        object: &Object,
        model: &R,
        params: &DrawParams,
        progress: &Progress,
    ) {
        let shadows = self.shadows.as_deref().filter(|_| object.receive_shadows);
        let ctx = ShadeContext::of_object(
            model,
            object,
            params.mesh,
            &self.scene.lights,
            self.scene.ambient,
            self.eye,
            shadows,
        );
        let two_sided = !params.cull_back_faces;
        let size = (fb.width, fb.height);
        with_object_shader(
            ctx,
            object.shading,
            two_sided,
            self.clip_from_world,
            size,
            ColourDraw { fb, params, progress },
        );
    }
}

/// [`UseShader`] that draws the colour of one object.
struct ColourDraw<'f> {
    fb: &'f mut Framebuffer,
    params: &'f DrawParams<'f>,
    progress: &'f Progress<'f>,
}

impl UseShader for ColourDraw<'_> {
    fn with<S: Shader>(self, shader: &S) {
        pipeline::draw(self.fb, shader, self.params, self.progress)
    }

    fn with_lanes<S: LaneShader>(self, shader: &S) {
        pipeline::draw_lanes(self.fb, shader, self.params, self.progress)
    }
}

/// Calls `use_model.with(&model)` with the model `reflection` names, the environment-mapped
/// ones given `env` (which they need).
pub(crate) fn with_model(env: Option<&Environment>, reflection: &Reflection, use_model: impl UseModel) {
    let env = || env.expect("an environment-mapped model is given the environment");
    match reflection {
        Reflection::Phong(model) => use_model.with(model),
        Reflection::Gooch(model) => use_model.with(model),
        // Cel shades like toon; its outlines are a post pass.
        Reflection::Toon(model) | Reflection::Cel(model) => use_model.with(model),
        Reflection::Mirror(phong) => use_model.with(&Mirror { env: env().base(), phong: *phong }),
        Reflection::Glossy(phong) => use_model.with(&Glossy { env: env().prefiltered(), phong: *phong }),
        Reflection::Refract(options) => use_model.with(&Refraction { env: env().base(), options: *options }),
    }
}

/// [`UseModel`] that draws one object of a frame.
pub(crate) struct DrawWith<'f, 'a> {
    pub frame: &'f Frame<'a>,
    pub fb: &'f mut Framebuffer,
    pub object: &'f Object,
    pub params: &'f DrawParams<'f>,
    pub progress: &'f Progress<'f>,
}

impl UseModel for DrawWith<'_, '_> {
    fn with<R: ReflectionModel>(self, model: &R) {
        self.frame.draw(self.fb, self.object, model, self.params, self.progress);
    }
}
