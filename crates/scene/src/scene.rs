//! The scene: objects (mesh, transform, material, reflection and shading model), lights,
//! the ambient light colour and an optional camera.

use crate::builtin::{self, Detail};
use crate::camera::Camera;
use crate::mesh::{Aabb, Mesh};
use crate::names::{self, Named};
use crate::normals;
use crate::outline::Outline;
use crate::transform::Transform;
use glam::Vec3;
use illume_lighting::{
    Directional, Environment, Light, Maps, Material, Point, Reflection, Rgb, Shadow, Spot,
};
use std::path::PathBuf;
use std::sync::Arc;

/// When the reflection model is evaluated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ShadingModel {
    /// Once per triangle, with its face normal at its centroid.
    Flat,
    /// Once per vertex, with the vertex normal; colours interpolated across the triangle.
    Gouraud,
    /// Once per pixel, with the interpolated and renormalized normal.
    #[default]
    Phong,
}

impl ShadingModel {
    /// All shading models, in the lecture's order: the values of [`names::SHADING`].
    pub const ALL: [ShadingModel; 3] = {
        let mut all = [ShadingModel::Phong; 3];
        let mut i = 0;
        while i < all.len() {
            all[i] = names::SHADING[i].value;
            i += 1;
        }
        assert!(names::SHADING.len() == all.len(), "one row per shading model");
        all
    };

    /// The name as the command line spells it (from [`names::SHADING`]).
    pub fn name(self) -> &'static str {
        Named::name(&self)
    }
}

/// One thing to draw.
#[derive(Clone, Debug)]
pub struct Object {
    /// A name for messages.
    pub name: String,
    /// The object-space mesh; it has normals (computed if the source had none) and passed
    /// [`Mesh::validate`].
    pub mesh: Arc<Mesh>,
    /// Object to world.
    pub transform: Transform,
    /// Material colours and exponent.
    pub material: Material,
    /// The material's textures (none by default): what of `material` varies over the
    /// surface, sampled at the mesh's texture coordinates.
    pub maps: Maps,
    /// How light is reflected.
    pub reflection: Reflection,
    /// When the reflection model is evaluated.
    pub shading: ShadingModel,
    /// Draw outlines around this object in the scene's [`Outline`] style, whatever its
    /// reflection model (a [`Reflection::Cel`] object is outlined either way).
    pub outline: bool,
    /// Whether it is drawn into the shadow maps of the lights that cast shadows (default
    /// `true`).
    pub cast_shadows: bool,
    /// Whether the shadows of the lights that cast them fall on it (default `true`); `false`
    /// lights it as if no light cast a shadow.
    pub receive_shadows: bool,
    /// Whether both sides are drawn (default `true`: illume lights the side the camera sees);
    /// `false` culls the triangles whose back faces the camera, as glTF specifies for a
    /// material that is not `doubleSided`.
    pub double_sided: bool,
}

impl Object {
    /// An object with the default material, the Phong illumination model and Phong shading.
    /// Computes vertex normals if the mesh has none.
    pub fn new(name: impl Into<String>, mesh: Mesh, transform: Transform) -> Object {
        Object {
            name: name.into(),
            mesh: Arc::new(normals::ensure_normals(mesh)),
            transform,
            material: Material::default(),
            maps: Maps::default(),
            reflection: Reflection::default(),
            shading: ShadingModel::default(),
            outline: false,
            cast_shadows: true,
            receive_shadows: true,
            double_sided: true,
        }
    }

    /// Whether it is drawn with the transparent objects (after the opaque ones, back to
    /// front, blended, without writing depth): its opacity is below 1, or its alpha blends
    /// per point ([`Maps::blend`](illume_lighting::texture::Maps::blend)).
    pub fn is_transparent(&self) -> bool {
        self.material.opacity < 1.0 || self.maps.blend
    }

    /// Whether the renderer outlines this object: its `outline` flag, or the cel model.
    pub fn is_outlined(&self) -> bool {
        self.outline || matches!(self.reflection, Reflection::Cel(_))
    }

    /// The world-space bounding box.
    pub fn world_bounds(&self) -> Aabb {
        let mut b = Aabb::EMPTY;
        for &p in &self.mesh.positions {
            b.include(self.transform.point(p));
        }
        b
    }
}

/// What is seen where no object is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Background {
    /// One colour, linear RGB.
    Color(Rgb),
    /// The environment (a skybox): the scene's, or the procedural one if it has none.
    Environment,
}

/// Everything that is rendered.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// The objects, drawn in this order.
    pub objects: Vec<Object>,
    /// Any number of lights of any kind.
    pub lights: Vec<Light>,
    /// S_ambient, the global ambient light colour.
    pub ambient: Rgb,
    /// The camera; `None` frames the scene's bounding box.
    pub camera: Option<Camera>,
    /// The cameras of the file the scene was read from, by name (a glTF's; `--camera`
    /// picks one); `camera` is the first of them unless something else chose it.
    pub cameras: Vec<(String, Camera)>,
    /// What was wrong in the input but read with a default (a missing material, an
    /// undecodable name, a harmless value out of range): one line each, with the file and
    /// its line or key. Front ends print them, or refuse the input with the first
    /// (`--strict`).
    pub warnings: Vec<crate::InputError>,
    /// The environment that the environment-mapped reflection models and the skybox look
    /// up, in world coordinates; `None` uses the built-in procedural one
    /// ([`crate::environment::procedural`]). Shared, so its pre-filtered levels are computed
    /// once.
    pub environment: Option<Arc<Environment>>,
    /// The background; `None` uses the render settings' colour.
    pub background: Option<Background>,
    /// How outlined objects' outlines look.
    pub outline: Outline,
    /// Render settings the scene's file asks for (its `[render]` table); command-line flags
    /// override them. All `None` for scenes built in code.
    pub render: RenderHints,
}

/// Output transfer function a scene file asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputEncoding {
    /// The sRGB curve.
    Srgb,
    /// No transfer function.
    Linear,
}

/// The render settings a scene file gives (its `[render]` table; its `background` goes to
/// [`Scene::background`]); `None` where it gives none. The renderer does not read these: whoever builds the render settings (the CLI)
/// merges them with its flags and validates the result.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderHints {
    /// The scene file they come from, for messages.
    pub source: Option<PathBuf>,
    /// `render.width`, pixels.
    pub width: Option<u32>,
    /// `render.height`, pixels.
    pub height: Option<u32>,
    /// `render.samples`, samples per pixel.
    pub samples: Option<u32>,
    /// `render.encoding`.
    pub encoding: Option<OutputEncoding>,
    /// `render.bit_depth`, 8 or 16.
    pub bit_depth: Option<u8>,
    /// `render.cull_back_faces`.
    pub cull_back_faces: Option<bool>,
    /// `render.exposure`, stops.
    pub exposure: Option<f32>,
    /// `render.tonemap`.
    pub tone_map: Option<illume_lighting::ToneMap>,
}

impl Scene {
    /// The environment to look up: the scene's, or the shared procedural one.
    pub fn environment_or_procedural(&self) -> Arc<Environment> {
        self.environment.clone().unwrap_or_else(crate::environment::procedural)
    }

    /// The world-space bounding box of all objects.
    pub fn bounds(&self) -> Aabb {
        self.objects.iter().fold(Aabb::EMPTY, |b, o| b.union(&o.world_bounds()))
    }

    /// The scene's camera, or one that frames its bounding box from the front and slightly
    /// above, with a 40° vertical field of view.
    pub fn camera_or_framing(&self, aspect: f32) -> Camera {
        self.camera
            .unwrap_or_else(|| Camera::framing(&self.bounds(), Vec3::new(0.0, 0.45, 1.0), 40.0, aspect))
    }

    /// What makes a frame come out empty or a light pointless, one line each, for the
    /// camera the scene is rendered with at `aspect`: no object's bounding box in the view
    /// volume; a point or spot light whose range window ends before every object, or a spot
    /// whose cone misses every object's bounding sphere. Conservative: what is said is
    /// true; a light hidden behind another object is not found.
    pub fn view_warnings(&self, aspect: f32) -> Vec<String> {
        let mut out = Vec::new();
        let camera = self.camera_or_framing(aspect);
        if !self.objects.is_empty() && !self.objects.iter().any(|o| camera.may_see(&o.world_bounds(), aspect))
        {
            out.push(format!(
                "no object is in the camera's view (eye {}, target {}, near {}, far {})",
                fmt_vec(camera.eye),
                fmt_vec(camera.target),
                camera.near,
                camera.far
            ));
        }
        let spheres: Vec<(Vec3, f32)> = self
            .objects
            .iter()
            .map(|o| o.world_bounds())
            .filter(|b| !b.is_empty())
            .map(|b| (b.center(), b.radius()))
            .collect();
        for (i, light) in self.lights.iter().enumerate() {
            let (position, attenuation) = match light {
                Light::Point(p) => (p.position, p.attenuation),
                Light::Spot(s) => (s.position, s.attenuation),
                _ => continue,
            };
            let range = match attenuation {
                illume_lighting::Attenuation::InverseSquare { range: Some(r) } => r,
                _ => f32::INFINITY,
            };
            let within = |&&(c, r): &&(Vec3, f32)| (c - position).length() - r < range;
            if !spheres.iter().any(|s| within(&s)) {
                out.push(format!(
                    "light {i} ({}) reaches no object: its range {range} ends before all of them",
                    light.kind()
                ));
                continue;
            }
            if let Light::Spot(s) = light {
                let lit = spheres.iter().filter(within).any(|&(c, r)| {
                    let to = c - position;
                    let d = to.length();
                    if d <= r {
                        return true;
                    }
                    // The sphere seen from the light spans asin(r/d) around its centre.
                    let off_axis = to.angle_between(s.direction());
                    off_axis - (r / d).asin() < s.angle()
                });
                if !lit {
                    out.push(format!("light {i} (spot) reaches no object: its cone misses all of them"));
                }
            }
        }
        out
    }

    /// `mesh` alone, scaled uniformly to a bounding radius of 1 around the origin, under
    /// the default light rig (a key directional light, a point fill light and a spot from
    /// above), with a camera that frames it.
    pub fn single(name: &str, mesh: Mesh) -> Scene {
        let mut object = Object::new(name, mesh, Transform::IDENTITY);
        object.material = Scene::single_material();
        Scene::around(vec![object])
    }

    /// The material [`Scene::single`] gives a mesh that comes without one: a warm light grey
    /// with a white highlight.
    pub fn single_material() -> Material {
        Material {
            ambient: Rgb::new(0.75, 0.72, 0.65),
            diffuse: Rgb::new(0.75, 0.72, 0.65),
            specular: Rgb::splat(0.5),
            shininess: 40.0,
            ..Material::default()
        }
    }

    /// `objects` together, scaled uniformly to a bounding radius of 1 around the origin
    /// (their transforms are kept and followed by that scale), under the default light rig,
    /// with a camera that frames them: how a mesh file without lights is shown.
    pub fn around(mut objects: Vec<Object>) -> Scene {
        let b = objects.iter().fold(Aabb::EMPTY, |b, o| b.union(&o.world_bounds()));
        if !b.is_empty() {
            let scale = 1.0 / b.radius().max(1e-20);
            let fit = Transform::new(
                glam::Mat4::from_scale(Vec3::splat(scale)) * glam::Mat4::from_translation(-b.center()),
            );
            if let Some(fit) = fit {
                for o in &mut objects {
                    o.transform = o.transform.then(&fit).unwrap_or(o.transform);
                }
            }
        }
        Scene { objects, lights: Scene::light_rig(), ambient: Rgb::splat(0.1), ..Scene::default() }
    }

    /// The default light rig for a subject of radius about 1 at the origin: a directional
    /// key light from the upper left front, a point fill light on the right and a spot from
    /// above.
    pub fn light_rig() -> Vec<Light> {
        vec![
            Light::from(Directional::new(Vec3::new(0.5, -0.8, -0.6), Rgb::new(0.7, 0.68, 0.62))),
            Light::from(Point::new(Vec3::new(3.0, 1.0, 2.5), Rgb::new(0.25, 0.3, 0.4))),
            Light::from(Spot::new(
                Vec3::new(0.0, 4.0, 0.5),
                Vec3::new(0.0, -4.0, -0.5),
                25.0_f32.to_radians(),
                Rgb::splat(0.3),
            )),
        ]
    }

    /// The built-in showcase: the teapot on a plane, lit by a directional, a point and a
    /// spot light, seen from the front and above; the directional and the spot light cast
    /// shadows.
    pub fn showcase() -> Scene {
        let teapot_mesh = builtin::by_name("teapot", Detail::Default).expect("the teapot is built in");
        let mut teapot = Object::new("teapot", teapot_mesh, Transform::IDENTITY);
        teapot.material = Material {
            ambient: Rgb::new(0.70, 0.14, 0.07),
            diffuse: Rgb::new(0.70, 0.14, 0.07),
            specular: Rgb::splat(1.0),
            shininess: 60.0,
            ..Material::default()
        };
        let floor_transform =
            Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::new(3.0, 1.0, 3.0)).expect("finite scale");
        let mut floor = Object::new("floor", builtin::plane(8), floor_transform);
        floor.material = Material {
            ambient: Rgb::new(0.30, 0.32, 0.36),
            diffuse: Rgb::new(0.30, 0.32, 0.36),
            specular: Rgb::splat(0.2),
            shininess: 24.0,
            ..Material::default()
        };
        // The key light and the spot cast shadows (at the default settings); the point light
        // is a fill light and does not, as fill lights usually do not.
        let shadow = Some(Shadow::default());
        let lights = vec![
            Light::from(Directional::new(Vec3::new(-0.5, -1.0, -0.7), Rgb::new(0.6, 0.6, 0.56)))
                .with_shadow(shadow),
            Light::from(Point::new(Vec3::new(2.5, 1.6, 1.8), Rgb::new(0.25, 0.32, 0.5))),
            Light::from(Spot::new(
                Vec3::new(-1.6, 3.2, 1.4),
                Vec3::new(1.6, -3.2, -1.4),
                18.0_f32.to_radians(),
                Rgb::new(0.75, 0.62, 0.4),
            ))
            .with_shadow(shadow),
        ];
        Scene {
            objects: vec![floor, teapot],
            lights,
            ambient: Rgb::splat(0.08),
            camera: Some(Camera {
                eye: Vec3::new(0.6, 2.1, 4.6),
                target: Vec3::new(0.0, 0.5, 0.0),
                up: Vec3::Y,
                fov_y_deg: 40.0,
                orthographic: None,
                near: 0.1,
                far: 50.0,
            }),
            ..Scene::default()
        }
    }
}

/// `(x, y, z)` for messages.
fn fmt_vec(v: Vec3) -> String {
    format!("({}, {}, {})", v.x, v.y, v.z)
}
