//! What a user names on the command line or in a scene file's `mesh` key, loaded:
//! a built-in mesh, a Wavefront `.obj` (with its `.mtl` materials), a glTF 2.0 `.gltf` /
//! `.glb` (meshes, materials, lights and cameras), or a scene file `.toml`.
//!
//! The file's extension says what it is; a file whose content does not match its extension
//! (a `.glb` without the glTF magic, a binary `.obj`) is refused with a message that says so.

use crate::builtin::{self, Detail};
use crate::camera::Camera;
use crate::error::InputError;
use crate::scene::{Object, Scene};
use crate::transform::Transform;
use illume_lighting::Light;
use std::path::{Path, PathBuf};

/// What a mesh file holds: objects (mesh, transform, material), and the lights and camera
/// of formats that have them (glTF).
#[derive(Clone, Debug, Default)]
pub struct Imported {
    /// The objects, with their transforms and materials.
    pub objects: Vec<Object>,
    /// The file's lights, world space.
    pub lights: Vec<Light>,
    /// The file's camera, if any: the first of `cameras`.
    pub camera: Option<Camera>,
    /// Every camera of the file, with its name (`camera<index>` for an unnamed one), in
    /// the order of the scene's nodes.
    pub cameras: Vec<(String, Camera)>,
    /// What was wrong but could be read with a default: one line each, with the file and
    /// the line or key ([`crate::Scene::warnings`]).
    pub warnings: Vec<InputError>,
}

/// The kinds of file [`open`] and [`mesh_objects`] read, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// `.toml`: a scene file.
    Scene,
    /// `.obj`: Wavefront OBJ.
    Obj,
    /// `.gltf` (JSON) or `.glb` (binary): glTF 2.0.
    Gltf,
}

impl FileKind {
    /// The kind for a path's extension (case-insensitive).
    pub fn of(path: &Path) -> Option<FileKind> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "toml" => Some(FileKind::Scene),
            "obj" => Some(FileKind::Obj),
            "gltf" | "glb" => Some(FileKind::Gltf),
            _ => None,
        }
    }
}

/// What `illume render INPUT` renders: a scene file as it says; a mesh file with its own
/// lights and camera, or (lacking lights) framed under the default light rig; a built-in
/// mesh alone under the light rig. `detail` applies to built-in meshes.
pub fn open(input: &str, detail: Option<u32>) -> Result<Scene, InputError> {
    if let Some(mesh) = builtin::by_name(input, detail.map_or(Detail::Default, Detail::Level)) {
        return Ok(Scene::single(input, mesh));
    }
    let path = Path::new(input);
    let scene = match FileKind::of(path) {
        Some(FileKind::Scene) => crate::file::load_scene(path)?,
        Some(_) => scene_of(load_file(path)?),
        None => Err(InputError::new(format!(
            "'{input}' is neither a built-in mesh ({}) nor a file illume reads (.toml, .obj, .gltf, .glb)",
            builtin::NAMES.join(", ")
        )))?,
    };
    // Without a camera the scene is framed: coordinates too large for that are the file's
    // problem, reported with it.
    if scene.camera.is_none() {
        scene.camera_or_framing(1.0).validate().map_err(|e| {
            InputError::in_file(
                path,
                format!(
                    "the objects cannot be framed ({}): are its coordinates too large (beyond about ±1e18)?",
                    e.message
                ),
            )
        })?;
    }
    Ok(scene)
}

/// The scene for a mesh file: its lights and camera when it has lights; without lights,
/// the default light rig scaled and moved to the objects' bounding sphere, keeping the
/// file's camera if it has one; with neither, the objects framed under the rig
/// ([`Scene::around`]).
pub fn scene_of(imported: Imported) -> Scene {
    let Imported { objects, lights, camera, cameras, warnings } = imported;
    let ambient = illume_lighting::Rgb::splat(0.1);
    if !lights.is_empty() {
        return Scene { objects, lights, ambient, camera, cameras, warnings, ..Scene::default() };
    }
    if camera.is_none() {
        return Scene { warnings, ..Scene::around(objects) };
    }
    let mut scene =
        Scene { objects, lights: Vec::new(), ambient, camera, cameras, warnings, ..Scene::default() };
    scene.lights = scene.rig_around();
    scene
}

impl Scene {
    /// The default light rig ([`Scene::light_rig`], made for a subject of radius 1 at the
    /// origin) moved and scaled to the objects' bounding sphere.
    pub fn rig_around(&self) -> Vec<Light> {
        let b = self.bounds();
        let (center, radius) =
            if b.is_empty() { (glam::Vec3::ZERO, 1.0) } else { (b.center(), b.radius().max(1e-6)) };
        Scene::light_rig()
            .into_iter()
            .map(|l| match l {
                Light::Point(p) => {
                    Light::Point(illume_lighting::Point { position: center + p.position * radius, ..p })
                }
                Light::Spot(s) => Light::Spot(illume_lighting::Spot::new(
                    center + s.position * radius,
                    s.direction(),
                    s.angle(),
                    s.color,
                )),
                other => other,
            })
            .collect()
    }
}

/// The objects a scene file's `mesh = "..."` names: a built-in mesh (one object with the
/// default material), or a mesh file relative to `base_dir` and inside it
/// ([`crate::confine`]). Lights and cameras of the file
/// are returned too; the scene file ignores them.
pub fn mesh_objects(spec: &str, detail: Option<u32>, base_dir: &Path) -> Result<Imported, InputError> {
    if let Some(mesh) = builtin::by_name(spec, detail.map_or(Detail::Default, Detail::Level)) {
        return Ok(Imported {
            objects: vec![Object::new(spec, mesh, Transform::IDENTITY)],
            ..Imported::default()
        });
    }
    let path: PathBuf = base_dir.join(spec);
    match FileKind::of(&path) {
        Some(FileKind::Obj) | Some(FileKind::Gltf) => {
            if !path.exists() {
                return Err(InputError::new(format!("{}: no such file", path.display())));
            }
            // Only a regular file in the scene file's folder (see `crate::confine`).
            crate::confine::resolve(base_dir, spec).map_err(InputError::new)?;
            load_file(&path)
        }
        Some(FileKind::Scene) => Err(InputError::new("a scene file cannot be used as a mesh")),
        None => Err(InputError::new(format!(
            "'{spec}' is neither a built-in mesh ({}) nor a .obj, .gltf or .glb file",
            builtin::NAMES.join(", ")
        ))),
    }
}

/// Loads a mesh file by its extension: `.obj` (with materials) or `.gltf` / `.glb`.
/// Objects with a normal map and texture coordinates but no tangents get MikkTSpace ones
/// ([`crate::tangents`]).
pub fn load_file(path: &Path) -> Result<Imported, InputError> {
    let mut imported = match FileKind::of(path) {
        Some(FileKind::Obj) => crate::obj::load_obj_objects(path),
        Some(FileKind::Gltf) => crate::gltf::load_gltf(path),
        _ => Err(InputError::in_file(path, "not a mesh file (.obj, .gltf or .glb)")),
    }?;
    for o in &mut imported.objects {
        if o.maps.normal.is_some() && o.mesh.tangents.is_none() {
            let set = o.maps.coords.normal.set();
            crate::tangents::generate_for_set(std::sync::Arc::make_mut(&mut o.mesh), set);
        }
    }
    Ok(imported)
}
