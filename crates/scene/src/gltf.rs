//! glTF 2.0 (`.gltf` with its `.bin` or `data:` buffers, and binary `.glb`), read with the
//! `gltf` crate; accessors are read here, with every offset, stride and count checked
//! against the buffer, so that no file makes this panic or allocate more than it holds.
//!
//! What is kept, from the default scene (or the first, or every root node when there is no
//! scene), walking the node hierarchy with `world = parent · node` (the node's matrix or
//! its translation · rotation · scale):
//!
//! - **Meshes**: every primitive with mode triangles, triangle strip or triangle fan (points
//!   and lines are skipped, and named in the warning): `POSITION`, `NORMAL` (normalized;
//!   dropped and recomputed if any is zero), the `TEXCOORD_n` sets the material's textures
//!   read (one or two, `uv_plan`; flipped to OBJ's convention, `v = 1 − v_glTF`),
//!   `COLOR_0` (linear RGBA, clamped to [0, 1]), `TANGENT` (xyz normalized, w ±1), indices
//!   (`u8`/`u16`/`u32`, or none), quantized (`KHR_mesh_quantization`) or sparse (the
//!   `accessor` module), with the default morph weights applied (the node's `weights`, else
//!   the mesh's). glTF's counter-clockwise front faces are illume's; a material that is
//!   not `doubleSided` (glTF's default) makes the object one-sided
//!   ([`Object::double_sided`]: back faces culled).
//! - **Instances** (`EXT_mesh_gpu_instancing`): the node's mesh once per instance, at
//!   `world · T·R·S` from the instance's `TRANSLATION`, `ROTATION` and `SCALE`, sharing the
//!   mesh.
//! - **Materials** (pbrMetallicRoughness factors and the base-colour texture), mapped to the
//!   Phong illumination model with the Blinn-Phong lobe by [`metallic_roughness`], with
//!   base colour `C`, metallic `m` and roughness `r`: `M_a = C`, `M_d = C·(1 − m)`,
//!   `M_s = 0.04·(1 − m) + C·m` (the usual reflectance at normal incidence), the exponent
//!   `p = 2/α² − 2` with `α = max(r², 0.01)` (the Blinn-Phong exponent whose lobe matches a
//!   microfacet distribution of roughness α; r = 1 gives p = 0, r = 0.5 gives p = 30,
//!   r = 0.2 gives p ≈ 1250, r = 0 gives p = 19 998), a normalised highlight
//!   ([`Material::normalized`]: `N·M_s` with `N = (p + 8)/8`, weighted by `n·l`, so a rough
//!   surface is dull and a smooth one has a small bright highlight) and the glossiness whose environment lobe
//!   matches p ([`glossiness_from_shininess`]). docs/scene-format.md has the table.
//!   In `BLEND` mode the base colour factor's alpha is the opacity and each point is
//!   blended with `alpha = factor.a · texture.a · COLOR_0.a` there ([`Maps::blend`]);
//!   `KHR_materials_ior` gives the index of refraction (default 1.5, glTF's too). A primitive without a material gets
//!   glTF's default (white, m = 1, r = 1).
//! - **Textures**: `baseColorTexture` (its image from a bufferView, a `data:` URI or a file
//!   in the folder; PNG; sRGB decoded) with its sampler's wrap modes and filters; it
//!   multiplies the base colour `C` wherever the mapping uses it ([`Maps`]: `M_a·t`,
//!   `M_d·t`, `M_s + C·m·(t − 1)`). Also `metallicRoughnessTexture` (B·m, G·r mapped at
//!   every point), `normalTexture` (tangent space, its `scale`; tangents from `TANGENT` or
//!   MikkTSpace at load, on the set the normal texture reads), `emissiveTexture` times `emissiveFactor` and
//!   `KHR_materials_emissive_strength`, `occlusionTexture` (R, its `strength`: the ambient
//!   term only) and `alphaMode: MASK` with `alphaCutoff`; data textures are read linear,
//!   colour ones sRGB decoded. Each texture reads its own `texCoord` set through its own
//!   `KHR_texture_transform` (offset, rotation, scale, and the extension's `texCoord`),
//!   applied when it is sampled ([`TexCoord`]); where every texture of a material reads the
//!   same set through the same transform, the transform is applied to the mesh's
//!   coordinates at load instead and the mesh keeps that one set (`uv_plan`). A texture
//!   that cannot be used (another format, a broken image) is left out (the object is drawn
//!   with the factors alone) and named in one warning line on stderr for the file, as is a
//!   texture on a third set (it reads the first set kept) or on a set the primitive lacks
//!   (it reads TEXCOORD_0).
//! - **Lights** (`KHR_lights_punctual`), at the node's world position, pointing along its
//!   world −z, in the file's photometric units converted to the lecture's `S` as the
//!   Khronos glTF sample viewer does: `S = color · intensity / π`. glTF's intensity is lux
//!   (lm/m²) for directional lights and candela (lm/sr) for point and spot lights; the
//!   sample viewer multiplies it into a Lambertian BRDF `c_diff / π`, where the lecture's
//!   diffuse term is `M_d · S · (n·l)` with no `1/π`, so the `1/π` moves into `S`: a
//!   white (`M_d = 1`) surface facing a 1-lux sun has linear radiance `1/π ≈ 0.318` here
//!   and there. Point and spot lights fall off as `1/d²`, cut off at `range` by glTF's
//!   window `clamp(1 − (d/range)⁴, 0, 1)` when given ([`Attenuation::InverseSquare`]),
//!   which is the sample viewer's too (three.js squares the window). Real light levels go
//!   far beyond 1: render such files with an exposure and a tone curve
//!   ([`illume_lighting::tonemap`]). A spot's `outerConeAngle` is θ and its
//!   `innerConeAngle` (default 0) θ_i, glTF's own soft edge ([`Spot::with_inner_angle`]).
//! - **Cameras**: every camera met in the walk (the first is the default), at the node's
//!   world position, looking along its world −z with its world +y up; perspective: `yfov`
//!   is the vertical field of view, `znear`/`zfar` the planes (no `zfar`: fitted to the
//!   scene); orthographic: the view `2·ymag` tall, `znear` (0: 10⁻⁶·`zfar`) and `zfar`.
//!   The image's aspect ratio is the render's.
//!
//! Problems are reported as `file: 'key': message` with the glTF key (e.g.
//! `meshes[0].primitives[1].indices`). A required extension that is not one of
//! [`SUPPORTED`] (Draco, meshopt, ...) is one such error, naming it; the optional ones that
//! are not, skins, animations and point and line primitives, are drawn without and named
//! in one warning line on stderr. The `gltf` crate's validation refuses every required
//! extension it does not parse itself; `validate` keeps the rest of it.

use crate::camera::Camera;
use crate::confine;
use crate::error::InputError;
use crate::load::Imported;
use crate::mesh::Mesh;
use crate::normals::normalize_robust;
use crate::scene::Object;
use crate::texture::Encoding;
use crate::transform::Transform;
use ::gltf::accessor::Dimensions;
use ::gltf::mesh::Mode;
use ::gltf::Semantic;
use base64::Engine as _;
use glam::{Mat4, Vec2, Vec3, Vec4};
use illume_lighting::texture::{
    Coords, Filter, Maps, Mask, MetallicRoughness, NormalMap, Occlusion, Sampler, TexCoord, Texture, Wrap,
};
use illume_lighting::{
    Attenuation, Directional, Light, Material, PhongIllumination, Point, Reflection, Rgb, Specular, Spot,
};
use std::path::Path;
use std::sync::Arc;

mod accessor;
use accessor::{read_floats, read_indices, Kind};

/// The glTF extensions illume reads.
pub const SUPPORTED: [&str; 6] = [
    "EXT_mesh_gpu_instancing",
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_mesh_quantization",
    "KHR_texture_transform",
];

/// The most objects (primitives placed by nodes and instances) one file may make: nodes,
/// primitives and instances multiply, so a small file could otherwise ask for billions.
pub const MAX_OBJECTS: usize = 1 << 20;

/// Reads the glTF (`.gltf`) or binary glTF (`.glb`) file at `path`; buffers in other files
/// are read relative to its folder.
pub fn load_gltf(path: &Path) -> Result<Imported, InputError> {
    let bytes = confine::read_named(path).map_err(|m| InputError::in_file(path, m))?;
    parse_gltf(&bytes, path)
}

/// Parses glTF or binary glTF `bytes` as if read from `path` (external buffers are read
/// relative to its folder, confined to it: see [`crate::confine`]).
pub fn parse_gltf(bytes: &[u8], path: &Path) -> Result<Imported, InputError> {
    let file_err = |m: String| InputError::in_file(path, m);
    let binary = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    if bytes.starts_with(b"glTF") {
        // The crate subtracts the header size from the declared length unchecked.
        let declared = bytes.get(8..12).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
        if declared.is_none_or(|n| n < 12 || n > bytes.len()) {
            return Err(file_err("a binary glTF whose header gives a wrong length (truncated file?)".into()));
        }
    } else if binary {
        return Err(file_err("not a binary glTF file: it does not start with 'glTF'".into()));
    } else if bytes.iter().find(|b| !b.is_ascii_whitespace()).is_none_or(|&b| b != b'{') {
        return Err(file_err("not a glTF file: it is not JSON (it should start with '{')".into()));
    }
    // gltf-json 1.4's validation indexes the accessors with a primitive's POSITION index
    // before checking it: check that first, on an unvalidated parse.
    let gltf = ::gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| file_err(format!("not valid glTF 2.0: {e}")))?;
    {
        let root = gltf.document.as_json();
        // A required extension illume cannot read: one line that names it.
        if let Some((i, ext)) =
            root.extensions_required.iter().enumerate().find(|(_, e)| !SUPPORTED.contains(&e.as_str()))
        {
            return Err(InputError::at_key(
                format!("extensionsRequired[{i}]"),
                format!(
                    "the file needs the extension {ext}, which illume does not read (it reads {})",
                    SUPPORTED.join(", ")
                ),
            )
            .with_path(path));
        }
        for (mi, mesh) in root.meshes.iter().enumerate() {
            for (pi, prim) in mesh.primitives.iter().enumerate() {
                if prim.attributes.values().any(|a| a.value() >= root.accessors.len()) {
                    return Err(InputError::at_key(
                        format!("meshes[{mi}].primitives[{pi}].attributes"),
                        format!(
                            "refers to an accessor the file does not have (it has {})",
                            root.accessors.len()
                        ),
                    )
                    .with_path(path));
                }
            }
        }
    }
    validate(&gltf.document).map_err(|e| file_err(format!("not valid glTF 2.0: {e}")))?;
    let doc = &gltf.document;
    let dir = confine::folder_of(path);
    let buffers = load_buffers(doc, gltf.blob.as_deref(), dir, path)?;
    let key_err = |key: String, m: String| InputError::at_key(key, m).with_path(path);

    let mut textures =
        Textures { buffers: &buffers, dir, cache: vec![None; 2 * doc.textures().len()], problems: vec![] };
    // Each primitive once, shared by every node that uses its mesh.
    let mut meshes: Vec<Vec<Object>> = Vec::new();
    // The primitive each object is, to read it again under a node's own morph weights.
    let mut prim_of: Vec<Vec<usize>> = Vec::new();
    let mut points_and_lines = 0;
    for mesh in doc.meshes() {
        let mut prims = Vec::new();
        let mut indices = Vec::new();
        let count = mesh.primitives().len();
        for prim in mesh.primitives() {
            let key = format!("meshes[{}].primitives[{}]", mesh.index(), prim.index());
            let weights = mesh.weights().unwrap_or_default();
            let Some(m) =
                primitive(&prim, &buffers, weights).map_err(|(k, m)| key_err(format!("{key}{k}"), m))?
            else {
                points_and_lines += 1;
                continue;
            };
            let base = mesh.name().map_or_else(|| format!("mesh{}", mesh.index()), str::to_string);
            let name = if count == 1 { base } else { format!("{base}.{}", prim.index()) };
            let mut object = Object::new(name, m, Transform::IDENTITY);
            object.material = material(&prim.material());
            let plan = uv_plan(&prim);
            for note in plan.notes {
                if !textures.problems.contains(&note) {
                    textures.problems.push(note);
                }
            }
            object.maps = maps(&prim.material(), plan.slots, &mut textures);
            // The exponent from roughness is Blinn-Phong's (module docs).
            object.reflection = Reflection::Phong(PhongIllumination {
                specular: Specular::BlinnPhong,
                ..PhongIllumination::default()
            });
            // glTF's default is one-sided: back faces culled (doubleSided false).
            object.double_sided = prim.material().double_sided();
            prims.push(object);
            indices.push(prim.index());
        }
        meshes.push(prims);
        prim_of.push(indices);
    }

    // Optional features drawn without: one line for the file.
    let mut without: Vec<String> =
        doc.extensions_used().filter(|e| !SUPPORTED.contains(e)).map(str::to_string).collect();
    for (what, n) in [("skins", doc.skins().len()), ("animations", doc.animations().len())] {
        if n > 0 {
            without.push(format!("{what} ({n})"));
        }
    }
    if points_and_lines > 0 {
        let s = if points_and_lines == 1 { "" } else { "s" };
        without.push(format!("points and lines ({points_and_lines} primitive{s})"));
    }
    // Warnings travel with the import (the front end prints them; --strict refuses them).
    let mut warnings = Vec::new();
    if !without.is_empty() {
        let what = format!("drawn without what illume does not read: {}", without.join(", "));
        warnings.push(InputError::in_file(path, what));
    }
    if !textures.problems.is_empty() {
        // One line for the file: what is drawn without its texture, and why.
        warnings.push(InputError::in_file(path, format!("drawn without {}", textures.problems.join("; "))));
    }

    let roots: Vec<::gltf::Node> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => {
            let mut child = vec![false; doc.nodes().len()];
            for n in doc.nodes() {
                for c in n.children() {
                    child[c.index()] = true;
                }
            }
            doc.nodes().filter(|n| !child[n.index()]).collect()
        }
    };
    let mut out = Imported { warnings, ..Imported::default() };
    // The cameras met, with the world transforms of their nodes.
    let mut cameras: Vec<(::gltf::Camera, Mat4)> = Vec::new();
    let mut visited = vec![false; doc.nodes().len()];
    // Depth-first, parents before children, with an explicit stack (no recursion depth).
    let mut stack: Vec<(::gltf::Node, Mat4)> = roots.into_iter().rev().map(|n| (n, Mat4::IDENTITY)).collect();
    while let Some((node, parent)) = stack.pop() {
        let key = format!("nodes[{}]", node.index());
        if std::mem::replace(&mut visited[node.index()], true) {
            return Err(key_err(key, "is used twice (glTF nodes form a tree)".into()));
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let world = parent * local;
        if !world.is_finite() {
            return Err(key_err(key, "its transform is not finite".into()));
        }
        if let Some(mesh) = node.mesh() {
            // The node's own morph weights read its mesh's primitives again.
            let own: Option<Vec<Object>> = match node.weights() {
                Some(w) if Some(w) != mesh.weights() => {
                    let mut objects = Vec::new();
                    for (o, &p) in meshes[mesh.index()].iter().zip(&prim_of[mesh.index()]) {
                        let Some(prim) = mesh.primitives().nth(p) else { continue };
                        let prim_key = format!("meshes[{}].primitives[{p}]", mesh.index());
                        let read = primitive(&prim, &buffers, w)
                            .map_err(|(k, m)| key_err(format!("{prim_key}{k} (with {key}.weights)"), m))?;
                        if let Some(m) = read {
                            objects.push(Object {
                                mesh: Arc::new(crate::normals::ensure_normals(m)),
                                ..o.clone()
                            });
                        }
                    }
                    Some(objects)
                }
                _ => None,
            };
            let objects = own.as_ref().unwrap_or(&meshes[mesh.index()]);
            // EXT_mesh_gpu_instancing: one placement per instance, else the node's.
            let places = match node.extension_value("EXT_mesh_gpu_instancing") {
                Some(ext) => instances(ext, doc, &buffers)
                    .map_err(|(k, m)| key_err(format!("{key}.extensions.EXT_mesh_gpu_instancing{k}"), m))?,
                None => vec![Mat4::IDENTITY],
            };
            if places.len().saturating_mul(objects.len()).saturating_add(out.objects.len()) > MAX_OBJECTS {
                return Err(key_err(
                    key.clone(),
                    format!(
                        "places {} primitives {} times, more than the {MAX_OBJECTS} objects a file may make",
                        objects.len(),
                        places.len()
                    ),
                ));
            }
            for (i, place) in places.iter().enumerate() {
                let transform = Transform::new(world * *place).ok_or_else(|| {
                    let which = if places.len() > 1 { format!(" (instance {i})") } else { String::new() };
                    key_err(
                        key.clone(),
                        format!("its transform{which} is singular or not affine, so it cannot place a mesh"),
                    )
                })?;
                for o in objects {
                    // Clones share the mesh (an Arc).
                    let mut o = o.clone();
                    o.transform = transform;
                    out.objects.push(o);
                }
            }
        }
        if let Some(light) = node.light() {
            out.lights.push(punctual(&light, world).map_err(|m| {
                key_err(format!("extensions.KHR_lights_punctual.lights[{}]", light.index()), m)
            })?);
        }
        if let Some(camera) = node.camera() {
            cameras.push((camera, world));
        }
        for child in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((child, world));
        }
    }
    if out.objects.is_empty() {
        return Err(file_err("the file has no triangles in its scene, so there is nothing to draw".into()));
    }
    let bounds = out.objects.iter().fold(crate::mesh::Aabb::EMPTY, |b, o| b.union(&o.world_bounds()));
    for (camera, world) in cameras {
        let key = format!("cameras[{}]", camera.index());
        let eye = world.transform_point3(Vec3::ZERO);
        let forward = world.transform_vector3(Vec3::NEG_Z);
        let up = world.transform_vector3(Vec3::Y);
        let base = Camera { eye, target: eye + forward.normalize_or(Vec3::NEG_Z), up, ..Camera::default() };
        let camera_of = match camera.projection() {
            ::gltf::camera::Projection::Perspective(p) => {
                let c = Camera { fov_y_deg: p.yfov().to_degrees(), near: p.znear(), far: f32::MAX, ..base };
                // No zfar: an infinite projection, here the far plane fitted to the objects.
                match p.zfar() {
                    Some(far) => Camera { far, ..c },
                    None => c.fit_far(&bounds),
                }
            }
            // ymag is half the view height.
            ::gltf::camera::Projection::Orthographic(o) => {
                Camera { orthographic: Some(2.0 * o.ymag().abs()), near: o.znear(), far: o.zfar(), ..base }
            }
        };
        // An orthographic znear of 0 (common in exporters) is kept just in front of the eye.
        let camera_of = if camera_of.near == 0.0 && camera_of.far > 0.0 {
            Camera { near: camera_of.far * 1e-6, ..camera_of }
        } else {
            camera_of
        };
        camera_of.validate().map_err(|e| key_err(key, e.message))?;
        let name = camera.name().map_or_else(|| format!("camera{}", camera.index()), str::to_string);
        out.camera.get_or_insert(camera_of);
        out.cameras.push((name, camera_of));
    }
    Ok(out)
}

/// The `gltf` crate's validation, less its refusal of the required extensions it does not
/// parse itself: every required extension was checked to be one of [`SUPPORTED`] before.
fn validate(doc: &::gltf::Document) -> Result<(), ::gltf::Error> {
    use ::gltf::json::validation::{Error, Validate};
    let root = doc.as_json();
    let mut errors = Vec::new();
    root.validate(root, ::gltf::json::Path::new, &mut |path, error| {
        let path = path();
        if !(error == Error::Unsupported && path.as_str().starts_with("extensionsRequired")) {
            errors.push((path, error));
        }
    });
    if errors.is_empty() {
        Ok(())
    } else {
        Err(::gltf::Error::Validation(errors))
    }
}

/// The data of every buffer: the GLB's binary chunk, a `data:` URI or a file in the glTF's
/// folder ([`crate::confine`]), each checked to hold at least its `byteLength` and cut to it;
/// a file is never read beyond it.
fn load_buffers(
    doc: &::gltf::Document,
    blob: Option<&[u8]>,
    dir: &Path,
    path: &Path,
) -> Result<Vec<Vec<u8>>, InputError> {
    let mut out = Vec::with_capacity(doc.buffers().len());
    for buffer in doc.buffers() {
        let key = format!("buffers[{}]", buffer.index());
        let err = |m: String| InputError::at_key(key.clone(), m).with_path(path);
        let declared = buffer.length();
        let short = |held: usize| format!("holds {held} bytes, fewer than its byteLength {declared}");
        let mut data = match buffer.source() {
            ::gltf::buffer::Source::Bin => {
                blob.ok_or_else(|| err("refers to the binary chunk, but the file has none".into()))?.to_vec()
            }
            ::gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => {
                let (_, payload) = uri
                    .split_once(";base64,")
                    .ok_or_else(|| err("a data URI must be base64 (data:...;base64,...)".into()))?;
                // Every 4 characters are 3 bytes (less the padding): check before decoding.
                let most = payload.len() / 4 * 3 + 2;
                if most < declared {
                    return Err(err(short(most)));
                }
                base64::engine::general_purpose::STANDARD
                    .decode(payload)
                    .map_err(|e| err(format!("its data URI is not valid base64: {e}")))?
            }
            ::gltf::buffer::Source::Uri(uri) => {
                if confine::has_scheme(uri) {
                    return Err(err(format!(
                        "'{uri}': only data: URIs and relative file paths are read, not other schemes"
                    )));
                }
                let name = confine::percent_decode(uri)
                    .ok_or_else(|| err(format!("'{uri}' is not a valid URI (a bad % escape)")))?;
                let file = confine::resolve(dir, &name).map_err(&err)?;
                read_buffer_file(&file, declared).map_err(|m| err(format!("'{uri}': {m}")))?
            }
        };
        if data.len() < declared {
            return Err(err(short(data.len())));
        }
        data.truncate(declared);
        out.push(data);
    }
    Ok(out)
}

/// The first `declared` bytes of the regular file `file`: a shorter file is refused before it
/// is read, and nothing past `declared` is read.
fn read_buffer_file(file: &Path, declared: usize) -> Result<Vec<u8>, String> {
    use std::io::Read as _;
    let handle = confine::open_regular(file, true)?;
    let len = handle.metadata().map_err(|e| format!("cannot be read: {e}"))?.len();
    if len < declared as u64 {
        return Err(format!("it holds {len} bytes, fewer than its byteLength {declared}"));
    }
    let mut data = Vec::with_capacity(declared);
    handle.take(declared as u64).read_to_end(&mut data).map_err(|e| format!("cannot be read: {e}"))?;
    Ok(data)
}

/// A problem in a primitive: the key below the primitive (e.g. `.indices`) and the message.
type PrimError = (String, String);

/// The mesh of one primitive; `None` for points and lines.
///
/// `weights` are the morph targets' weights (the node's, else the mesh's; missing ones 0):
/// `POSITION`, `NORMAL` and `TANGENT` are `base + Σ wᵢ·Δᵢ` over the targets, once, here
/// (normals and tangents normalized after).
fn primitive(
    prim: &::gltf::Primitive,
    buffers: &[Vec<u8>],
    weights: &[f32],
) -> Result<Option<Mesh>, PrimError> {
    let mode = prim.mode();
    if !matches!(mode, Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
        return Ok(None);
    }
    let attr = |name: &str| format!(".attributes.{name}");
    let positions_acc =
        prim.get(&Semantic::Positions).ok_or_else(|| (attr("POSITION"), "is missing".to_string()))?;
    let mut positions: Vec<Vec3> = read_floats::<3>(&positions_acc, buffers, Kind::Quantized)
        .map_err(|m| (attr("POSITION"), m))?
        .into_iter()
        .map(Vec3::from_array)
        .collect();
    let n = positions.len();
    let mut normals: Option<Vec<Vec3>> = match prim.get(&Semantic::Normals) {
        Some(acc) => {
            let v = read_floats::<3>(&acc, buffers, Kind::Unit).map_err(|m| (attr("NORMAL"), m))?;
            if v.len() != n {
                return Err((attr("NORMAL"), format!("has {} entries for {n} positions", v.len())));
            }
            Some(v.into_iter().map(Vec3::from_array).collect())
        }
        None => None,
    };
    // The sets the material's textures read (TEXCOORD_0 without textures), flipped to OBJ's
    // convention; the first through the transform every texture shares, if they do.
    let plan = uv_plan(prim);
    let read_set = |set: u32, through: TexCoord| -> Result<Option<Vec<Vec2>>, PrimError> {
        let name = format!("TEXCOORD_{set}");
        let Some(acc) = prim.get(&Semantic::TexCoords(set)) else { return Ok(None) };
        let v = read_floats::<2>(&acc, buffers, Kind::Quantized).map_err(|m| (attr(&name), m))?;
        if v.len() != n {
            return Err((attr(&name), format!("has {} entries for {n} positions", v.len())));
        }
        let flipped = v.into_iter().map(|[u, v]| [u, 1.0 - v]);
        Ok(Some(flipped.map(|uv| Vec2::from_array(through.apply(uv))).collect()))
    };
    let uvs = read_set(plan.first, plan.baked)?;
    let uvs1 = match plan.second {
        Some(set) => read_set(set, TexCoord::IDENTITY)?,
        None => None,
    };
    let colors = match prim.get(&Semantic::Colors(0)) {
        Some(acc) => {
            let v: Vec<Vec4> = match acc.dimensions() {
                Dimensions::Vec3 => read_floats::<3>(&acc, buffers, Kind::Color)
                    .map(|v| v.into_iter().map(|c| Vec3::from_array(c).extend(1.0)).collect()),
                _ => read_floats::<4>(&acc, buffers, Kind::Color)
                    .map(|v| v.into_iter().map(Vec4::from_array).collect()),
            }
            .map_err(|m| (attr("COLOR_0"), m))?;
            // In [0, 1], as the base colour factor it multiplies.
            let v: Vec<Vec4> = v.into_iter().map(|c| c.clamp(Vec4::ZERO, Vec4::ONE)).collect();
            if v.len() != n {
                return Err((attr("COLOR_0"), format!("has {} entries for {n} positions", v.len())));
            }
            Some(v)
        }
        None => None,
    };
    let mut tangents: Option<Vec<[f32; 4]>> = match prim.get(&Semantic::Tangents) {
        Some(acc) => {
            let v = read_floats::<4>(&acc, buffers, Kind::Unit).map_err(|m| (attr("TANGENT"), m))?;
            if v.len() != n {
                return Err((attr("TANGENT"), format!("has {} entries for {n} positions", v.len())));
            }
            Some(v)
        }
        None => None,
    };
    for (t, target) in prim.morph_targets().enumerate() {
        let Some(w) = weights.get(t).copied().filter(|w| w.is_finite() && *w != 0.0) else { continue };
        let deltas =
            |acc: Option<::gltf::Accessor>, what: &str, kind: Kind| -> Result<Option<Vec<Vec3>>, PrimError> {
                let key = || format!(".targets[{t}].{what}");
                let Some(acc) = acc else { return Ok(None) };
                let d = read_floats::<3>(&acc, buffers, kind).map_err(|m| (key(), m))?;
                if d.len() != n {
                    return Err((key(), format!("has {} entries for {n} positions", d.len())));
                }
                Ok(Some(d.into_iter().map(|d| Vec3::from_array(d) * w).collect()))
            };
        if let Some(d) = deltas(target.positions(), "POSITION", Kind::SignedQuantized)? {
            positions.iter_mut().zip(d).for_each(|(p, d)| *p += d);
        }
        if let (Some(d), Some(normals)) = (deltas(target.normals(), "NORMAL", Kind::Unit)?, &mut normals) {
            normals.iter_mut().zip(d).for_each(|(v, d)| *v += d);
        }
        if let (Some(d), Some(tangents)) = (deltas(target.tangents(), "TANGENT", Kind::Unit)?, &mut tangents)
        {
            tangents
                .iter_mut()
                .zip(d)
                .for_each(|(v, d)| (v[0], v[1], v[2]) = (v[0] + d.x, v[1] + d.y, v[2] + d.z));
        }
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err((format!(".targets[{t}].POSITION"), format!("moves vertex {i} out of range")));
        }
    }
    // Unit normals; one that cannot be normalized drops them all (they are recomputed).
    let normals = normals.and_then(|v| v.into_iter().map(normalize_robust).collect::<Option<Vec<_>>>());
    let tangents = tangents.and_then(|v| tangents_of(&v));
    let order: Vec<u32> = match prim.indices() {
        Some(acc) => read_indices(&acc, buffers).map_err(|m| (".indices".to_string(), m))?,
        None => (0..n as u32).collect(),
    };
    let indices: Vec<[u32; 3]> = match mode {
        Mode::Triangles => {
            if !order.len().is_multiple_of(3) {
                return Err((".indices".into(), format!("{} indices are not whole triangles", order.len())));
            }
            order.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect()
        }
        // Every other strip triangle is flipped to keep the winding.
        Mode::TriangleStrip => (0..order.len().saturating_sub(2))
            .map(|i| {
                if i % 2 == 0 {
                    [order[i], order[i + 1], order[i + 2]]
                } else {
                    [order[i + 1], order[i], order[i + 2]]
                }
            })
            .collect(),
        _ => (1..order.len().saturating_sub(1)).map(|i| [order[0], order[i], order[i + 1]]).collect(),
    };
    let mesh = Mesh { positions, normals, uvs, uvs1, colors, tangents, indices };
    mesh.validate().map_err(|e| (String::new(), e.to_string()))?;
    Ok(Some(mesh))
}

/// The instances of an `EXT_mesh_gpu_instancing` node, each `T·R·S` from its
/// `TRANSLATION`, `ROTATION` (a unit quaternion, normalized here) and `SCALE` (defaults 0,
/// identity, 1), in the node's space; all the attributes given have the same count.
fn instances(
    ext: &::gltf::json::Value,
    doc: &::gltf::Document,
    buffers: &[Vec<u8>],
) -> Result<Vec<Mat4>, PrimError> {
    let attributes = ext.get("attributes").and_then(|a| a.as_object());
    let attributes = attributes.ok_or_else(|| (".attributes".to_string(), "is missing".to_string()))?;
    let accessor = |name: &str| -> Result<Option<::gltf::Accessor>, PrimError> {
        let key = || format!(".attributes.{name}");
        let Some(v) = attributes.get(name) else { return Ok(None) };
        let i = v.as_u64().ok_or_else(|| (key(), format!("must be an accessor index, not {v}")))?;
        let found = usize::try_from(i).ok().and_then(|i| doc.accessors().nth(i));
        found.map(Some).ok_or_else(|| {
            (
                key(),
                format!(
                    "refers to accessor {i}, which the file does not have (it has {})",
                    doc.accessors().len()
                ),
            )
        })
    };
    let read3 = |name: &str, kind: Kind| -> Result<Option<Vec<Vec3>>, PrimError> {
        let Some(acc) = accessor(name)? else { return Ok(None) };
        let v = read_floats::<3>(&acc, buffers, kind).map_err(|m| (format!(".attributes.{name}"), m))?;
        Ok(Some(v.into_iter().map(Vec3::from_array).collect()))
    };
    let translation = read3("TRANSLATION", Kind::Quantized)?;
    let scale = read3("SCALE", Kind::Quantized)?;
    let rotation = match accessor("ROTATION")? {
        Some(acc) => {
            let v = read_floats::<4>(&acc, buffers, Kind::Unit)
                .map_err(|m| (".attributes.ROTATION".to_string(), m))?;
            let mut out = Vec::with_capacity(v.len());
            for (i, q) in v.into_iter().enumerate() {
                let v = glam::Vec4::from_array(q);
                let unit = v.try_normalize().ok_or_else(|| {
                    (
                        ".attributes.ROTATION".to_string(),
                        format!("element {i} is not a rotation (a zero quaternion)"),
                    )
                })?;
                out.push(glam::Quat::from_vec4(unit));
            }
            Some(out)
        }
        None => None,
    };
    let counts =
        [translation.as_ref().map(Vec::len), rotation.as_ref().map(Vec::len), scale.as_ref().map(Vec::len)];
    let count = counts.iter().flatten().copied().max().ok_or_else(|| {
        (".attributes".to_string(), "gives none of TRANSLATION, ROTATION and SCALE".to_string())
    })?;
    if counts.iter().flatten().any(|&c| c != count) {
        return Err((".attributes".into(), format!("its accessors have different counts ({counts:?})")));
    }
    Ok((0..count)
        .map(|i| {
            Mat4::from_scale_rotation_translation(
                scale.as_ref().map_or(Vec3::ONE, |s| s[i]),
                rotation.as_ref().map_or(glam::Quat::IDENTITY, |r| r[i]),
                translation.as_ref().map_or(Vec3::ZERO, |t| t[i]),
            )
        })
        .collect())
}

/// glTF `TANGENT`s as the mesh keeps them: xyz normalized, w the sign ±1 (a w of 0 is taken
/// as +1). `None` (the tangents dropped, to be generated) if any xyz cannot be normalized.
fn tangents_of(v: &[[f32; 4]]) -> Option<Vec<Vec4>> {
    v.iter()
        .map(|&[x, y, z, w]| {
            normalize_robust(Vec3::new(x, y, z)).map(|t| t.extend(if w < 0.0 { -1.0 } else { 1.0 }))
        })
        .collect()
}

/// The texture slots of a glTF material in the order [`uv_plan`] reads them.
const SLOTS: [&str; 5] = ["base colour", "metallic-roughness", "normal", "emissive", "occlusion"];

/// How a primitive's textures read their coordinates: the glTF sets the mesh keeps
/// (`Mesh::uvs`, `Mesh::uvs1`), the transform baked into the first, and each slot's
/// [`TexCoord`] (in [`SLOTS`] order).
struct UvPlan {
    first: u32,
    second: Option<u32>,
    baked: TexCoord,
    slots: [TexCoord; 5],
    /// What is read otherwise than the file says, for the file's one texture warning.
    notes: Vec<String>,
}

/// The [`UvPlan`] of `prim`: where every texture of its material reads the same set through
/// the same transform (the usual file), that set is kept with the transform applied at load
/// and every slot reads it as it is, as if the file had one set; otherwise the mesh keeps
/// the first two sets its textures read (the base colour's first), untransformed, and each
/// slot reads its own through its own transform when it is sampled. A set the primitive
/// does not have, or a third, reads the first set instead, named in `notes`. Without
/// textures, TEXCOORD_0 as it is.
fn uv_plan(prim: &::gltf::Primitive) -> UvPlan {
    let m = prim.material();
    let which = m.index().map_or("default".to_string(), |i| i.to_string());
    let pbr = m.pbr_metallic_roughness();
    let mut keys: [Option<UvKey>; 5] = [
        pbr.base_color_texture().map(|i| UvKey::of(&i)),
        pbr.metallic_roughness_texture().map(|i| UvKey::of(&i)),
        m.normal_texture().map(|n| UvKey::of_json(n.tex_coord(), n.extension_value("KHR_texture_transform"))),
        m.emissive_texture().map(|i| UvKey::of(&i)),
        m.occlusion_texture()
            .map(|o| UvKey::of_json(o.tex_coord(), o.extension_value("KHR_texture_transform"))),
    ];
    let mut notes = Vec::new();
    for (slot, key) in keys.iter_mut().enumerate() {
        if let Some(k) =
            key.as_mut().filter(|k| k.set != 0 && prim.get(&Semantic::TexCoords(k.set)).is_none())
        {
            notes.push(format!(
                "material {which}'s {} texture's TEXCOORD_{} (its primitive has none; it reads TEXCOORD_0)",
                SLOTS[slot], k.set
            ));
            k.set = 0;
        }
    }
    let used: Vec<UvKey> = keys.iter().flatten().copied().collect();
    let plain = UvPlan {
        first: 0,
        second: None,
        baked: TexCoord::IDENTITY,
        slots: [TexCoord::IDENTITY; 5],
        notes: Vec::new(),
    };
    let Some(&first) = used.first() else { return UvPlan { notes, ..plain } };
    if used.iter().all(|k| *k == first) {
        return UvPlan { first: first.set, baked: first.coord(0), notes, ..plain };
    }
    let second = used.iter().map(|k| k.set).find(|&s| s != first.set);
    let slots = std::array::from_fn(|slot| match keys[slot] {
        None => TexCoord::IDENTITY,
        Some(k) if k.set == first.set => k.coord(0),
        Some(k) if Some(k.set) == second => k.coord(1),
        Some(k) => {
            notes.push(format!(
                "material {which}'s {} texture's TEXCOORD_{} (a third set; it reads TEXCOORD_{})",
                SLOTS[slot], k.set, first.set
            ));
            k.coord(0)
        }
    });
    UvPlan { first: first.set, second, baked: TexCoord::IDENTITY, slots, notes }
}

/// The material for a glTF material (module docs).
fn material(m: &::gltf::Material) -> Material {
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, a] = pbr.base_color_factor().map(|x| if x.is_finite() { x.clamp(0.0, 1.0) } else { 1.0 });
    let metallic = finite_or(pbr.metallic_factor(), 1.0).clamp(0.0, 1.0);
    let roughness = finite_or(pbr.roughness_factor(), 1.0).clamp(0.0, 1.0);
    Material {
        // glTF's default index of refraction is 1.5, as ours.
        ior: m.ior().filter(|x| x.is_finite() && *x > 0.0).unwrap_or(1.5),
        // Alpha is opacity only in blend mode; opaque and masked materials draw opaque.
        opacity: if m.alpha_mode() == ::gltf::material::AlphaMode::Blend { a } else { 1.0 },
        // Emission: the factor times KHR_materials_emissive_strength, bounded as colours are.
        emission: {
            let strength = m.emissive_strength().filter(|s| s.is_finite() && *s >= 0.0).unwrap_or(1.0);
            let [er, eg, eb] = m
                .emissive_factor()
                .map(|x| (finite_or(x, 0.0).max(0.0) * strength).min(crate::limits::MAX_COLOR));
            Rgb::new(er, eg, eb)
        },
        ..metallic_roughness(Rgb::new(r, g, b), metallic, roughness)
    }
}

/// The lecture's material for glTF's metallic-roughness material with base colour `base`
/// (linear), `metallic` and `roughness` in [0, 1] (the table in the module docs and in
/// docs/scene-format.md): `M_a = C`, `M_d = C·(1 − m)`, `M_s = 0.04·(1 − m) + C·m`,
/// p from [`shininess_from_roughness`], a [normalised](Material::normalized) highlight, and
/// the glossiness whose pre-filtered environment lobe matches p
/// ([`glossiness_from_shininess`]).
pub fn metallic_roughness(base: Rgb, metallic: f32, roughness: f32) -> Material {
    let p = shininess_from_roughness(roughness);
    Material {
        ambient: base,
        diffuse: base * (1.0 - metallic),
        specular: Rgb::splat(0.04 * (1.0 - metallic)) + base * metallic,
        shininess: p,
        normalized: true,
        glossiness: glossiness_from_shininess(p),
        ..Material::default()
    }
}

/// The textures of a glTF file, each decoded once (by texture index) when a material first
/// uses it, and what could not be used.
struct Textures<'b> {
    buffers: &'b [Vec<u8>],
    dir: &'b Path,
    cache: Vec<Option<Option<Arc<Texture>>>>,
    problems: Vec<String>,
}

impl Textures<'_> {
    /// The texture `tex` as colour (sRGB) or data (linear); `None` (and a problem noted) if
    /// it cannot be read.
    fn get(&mut self, tex: &::gltf::Texture, encoding: Encoding) -> Option<Arc<Texture>> {
        let slot = 2 * tex.index() + usize::from(encoding == Encoding::Linear);
        if let Some(done) = &self.cache[slot] {
            return done.clone();
        }
        let read = match read_texture(tex, self.buffers, self.dir, encoding) {
            Ok(t) => Some(Arc::new(t)),
            Err(m) => {
                self.problems.push(format!("textures[{}] (its image {m})", tex.index()));
                None
            }
        };
        self.cache[slot] = Some(read.clone());
        read
    }
}

/// A glTF sampler as the renderer's: wrap modes, filters (glTF's defaults where the file
/// gives none: linear, and trilinear minification as the Khronos sample viewer).
fn sampler(s: &::gltf::texture::Sampler) -> Sampler {
    use ::gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |w: WrappingMode| match w {
        WrappingMode::ClampToEdge => Wrap::Clamp,
        WrappingMode::MirroredRepeat => Wrap::Mirror,
        WrappingMode::Repeat => Wrap::Repeat,
    };
    let mag = match s.mag_filter() {
        Some(MagFilter::Nearest) => Filter::Nearest,
        _ => Filter::Linear,
    };
    let (min, mip) = match s.min_filter() {
        Some(MinFilter::Nearest) => (Filter::Nearest, None),
        Some(MinFilter::Linear) => (Filter::Linear, None),
        Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, Some(Filter::Nearest)),
        Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, Some(Filter::Nearest)),
        Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, Some(Filter::Linear)),
        Some(MinFilter::LinearMipmapLinear) | None => (Filter::Linear, Some(Filter::Linear)),
    };
    Sampler { wrap_u: wrap(s.wrap_s()), wrap_v: wrap(s.wrap_t()), mag, min, mip }
}

/// The image of `tex` decoded as colour or data with its sampler; the message says what is wrong
/// (it follows "its image").
fn read_texture(
    tex: &::gltf::Texture,
    buffers: &[Vec<u8>],
    dir: &Path,
    encoding: Encoding,
) -> Result<Texture, String> {
    let image = tex.source();
    let which = format!("images[{}]", image.index());
    let bytes: std::borrow::Cow<[u8]> = match image.source() {
        ::gltf::image::Source::View { view, .. } => {
            let data = &buffers[view.buffer().index()];
            let end = view.offset().checked_add(view.length()).filter(|&e| e <= data.len());
            let end = end.ok_or_else(|| format!("{which}: its bufferView lies outside its buffer"))?;
            std::borrow::Cow::Borrowed(&data[view.offset()..end])
        }
        ::gltf::image::Source::Uri { uri, .. } if uri.starts_with("data:") => {
            let (_, payload) = uri
                .split_once(";base64,")
                .ok_or_else(|| format!("{which}: a data URI must be base64 (data:...;base64,...)"))?;
            let bytes = base64::engine::general_purpose::STANDARD
                .decode(payload)
                .map_err(|e| format!("{which}: its data URI is not valid base64: {e}"))?;
            std::borrow::Cow::Owned(bytes)
        }
        ::gltf::image::Source::Uri { uri, .. } => {
            if confine::has_scheme(uri) {
                return Err(format!("{which} '{uri}': only data: URIs and relative file paths are read"));
            }
            let name = confine::percent_decode(uri)
                .ok_or_else(|| format!("{which} '{uri}' is not a valid URI (a bad % escape)"))?;
            std::borrow::Cow::Owned(
                confine::read_referenced(dir, &name).map_err(|m| format!("{which} {m}"))?.1,
            )
        }
    };
    crate::texture::decode(&bytes, encoding, sampler(&tex.sampler())).map_err(|m| format!("{which} {m}"))
}

/// The textures of a glTF material (module docs): base colour (`metal = C·m` is the part of
/// M_s it multiplies), metallic-roughness (with the factors it multiplies), normal (with its
/// scale), emissive (multiplying the material's emission), occlusion (with its strength),
/// and `alphaMode: MASK` with its cutoff; each reads the coordinates `slots` gives it
/// ([`uv_plan`], in [`SLOTS`] order).
fn maps(m: &::gltf::Material, slots: [TexCoord; 5], textures: &mut Textures) -> Maps {
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, a] = pbr.base_color_factor().map(|x| if x.is_finite() { x.clamp(0.0, 1.0) } else { 1.0 });
    let metallic = finite_or(pbr.metallic_factor(), 1.0).clamp(0.0, 1.0);
    let roughness = finite_or(pbr.roughness_factor(), 1.0).clamp(0.0, 1.0);
    let base = Rgb::new(r, g, b);
    let mask = (m.alpha_mode() == ::gltf::material::AlphaMode::Mask)
        .then(|| Mask { cutoff: m.alpha_cutoff().filter(|c| c.is_finite()).unwrap_or(0.5), alpha: a });
    Maps {
        base_color: pbr.base_color_texture().and_then(|i| textures.get(&i.texture(), Encoding::Srgb)),
        metal: base * metallic,
        metallic_roughness: pbr.metallic_roughness_texture().and_then(|i| {
            let texture = textures.get(&i.texture(), Encoding::Linear)?;
            Some(MetallicRoughness { texture, base, metallic, roughness })
        }),
        specular: None,
        normal: m.normal_texture().and_then(|n| {
            let texture = textures.get(&n.texture(), Encoding::Linear)?;
            Some(NormalMap { texture, scale: finite_or(n.scale(), 1.0) })
        }),
        emissive: m.emissive_texture().and_then(|i| textures.get(&i.texture(), Encoding::Srgb)),
        occlusion: m.occlusion_texture().and_then(|o| {
            let texture = textures.get(&o.texture(), Encoding::Linear)?;
            Some(Occlusion { texture, strength: finite_or(o.strength(), 1.0).clamp(0.0, 1.0) })
        }),
        mask,
        // BLEND: the alpha (factor · texture · COLOR_0) blends each point, as the sample
        // viewer does; the factor is the material's opacity.
        blend: m.alpha_mode() == ::gltf::material::AlphaMode::Blend,
        dissolve: None,
        coords: Coords {
            base_color: slots[0],
            metallic_roughness: slots[1],
            specular: TexCoord::IDENTITY,
            normal: slots[2],
            emissive: slots[3],
            occlusion: slots[4],
        },
    }
}

/// A texture's coordinates: its `texCoord` set (the transform's, if it gives one) and
/// `KHR_texture_transform` as `[offset x, offset y, rotation, scale x, scale y]`
/// (non-finite values replaced by the defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
struct UvKey {
    set: u32,
    transform: [f32; 5],
}

impl UvKey {
    /// TEXCOORD_0 untransformed.
    const PLAIN: UvKey = UvKey { set: 0, transform: [0.0, 0.0, 0.0, 1.0, 1.0] };

    /// A texture info's set and transform (read by the `gltf` crate).
    fn of(info: &::gltf::texture::Info) -> UvKey {
        match info.texture_transform() {
            Some(t) => {
                let [ox, oy] = t.offset().map(|x| finite_or(x, 0.0));
                let [sx, sy] = t.scale().map(|x| finite_or(x, 1.0));
                UvKey {
                    set: t.tex_coord().unwrap_or(info.tex_coord()),
                    transform: [ox, oy, finite_or(t.rotation(), 0.0), sx, sy],
                }
            }
            None => UvKey { set: info.tex_coord(), ..UvKey::PLAIN },
        }
    }

    /// The set `tex_coord` and the `KHR_texture_transform` object `ext` (JSON) of a normal or
    /// occlusion texture, which the `gltf` crate leaves unread: a member that is missing or
    /// not of its type keeps its default.
    fn of_json(tex_coord: u32, ext: Option<&::gltf::json::Value>) -> UvKey {
        let Some(ext) = ext else { return UvKey { set: tex_coord, ..UvKey::PLAIN } };
        let number = |v: Option<&::gltf::json::Value>, default: f32| {
            v.and_then(|v| v.as_f64()).map_or(default, |x| finite_or(x as f32, default))
        };
        let pair = |key: &str, default: f32| {
            let a = ext.get(key).and_then(|v| v.as_array()).filter(|a| a.len() == 2);
            [0, 1].map(|i| number(a.and_then(|a| a.get(i)), default))
        };
        let [ox, oy] = pair("offset", 0.0);
        let [sx, sy] = pair("scale", 1.0);
        let set = ext.get("texCoord").and_then(|v| v.as_u64()).and_then(|s| u32::try_from(s).ok());
        UvKey { set: set.unwrap_or(tex_coord), transform: [ox, oy, number(ext.get("rotation"), 0.0), sx, sy] }
    }

    /// The transform as the renderer applies it, on the mesh's set `set` (0 or 1).
    fn coord(&self, set: usize) -> TexCoord {
        let [ox, oy, rotation, sx, sy] = self.transform;
        TexCoord::from_gltf(set, [ox, oy], rotation, [sx, sy])
    }
}

/// The Blinn-Phong exponent for glTF roughness `r` in [0, 1]
/// ([`illume_lighting::material::shininess_from_roughness`]: `p = 2/α² − 2`, `α = max(r², 0.01)`).
pub fn shininess_from_roughness(r: f32) -> f32 {
    illume_lighting::material::shininess_from_roughness(r)
}

/// The glossiness whose pre-filtered environment lobe matches the Blinn-Phong exponent p
/// ([`illume_lighting::material::glossiness_from_shininess`]).
pub fn glossiness_from_shininess(p: f32) -> f32 {
    illume_lighting::material::glossiness_from_shininess(p)
}

fn finite_or(x: f32, default: f32) -> f32 {
    if x.is_finite() {
        x
    } else {
        default
    }
}

/// A `KHR_lights_punctual` light placed by its node's world matrix (module docs).
fn punctual(light: &::gltf::khr_lights_punctual::Light, world: Mat4) -> Result<Light, String> {
    use crate::limits::{MAX_COLOR, MAX_INTENSITY};
    let c = light.color();
    if c.iter().any(|x| !(0.0..=MAX_COLOR).contains(x)) {
        return Err(format!("color must be finite, ≥ 0 and ≤ {MAX_COLOR:e}, not {c:?}"));
    }
    let intensity = light.intensity();
    if !(0.0..=MAX_INTENSITY).contains(&intensity) {
        return Err(format!("intensity must be finite, ≥ 0 and ≤ {MAX_INTENSITY:e}, not {intensity}"));
    }
    // Photometric units to the lecture's S (module docs).
    let color = Rgb::new(c[0], c[1], c[2]) * (intensity * std::f32::consts::FRAC_1_PI);
    let range = match light.range() {
        Some(r) if !(r.is_finite() && r > 0.0) => return Err(format!("range must be > 0, not {r}")),
        r => r,
    };
    let position = world.transform_point3(Vec3::ZERO);
    let direction = world
        .transform_vector3(Vec3::NEG_Z)
        .try_normalize()
        .ok_or("its node's transform has no direction (−z maps to zero)")?;
    let attenuation = Attenuation::InverseSquare { range };
    Ok(match light.kind() {
        ::gltf::khr_lights_punctual::Kind::Directional => Directional::new(direction, color).into(),
        ::gltf::khr_lights_punctual::Kind::Point => {
            Point { attenuation, ..Point::new(position, color) }.into()
        }
        ::gltf::khr_lights_punctual::Kind::Spot { inner_cone_angle, outer_cone_angle } => {
            // The extension's own limit: 0 < outer ≤ π/2.
            if !(outer_cone_angle > 0.0 && outer_cone_angle <= std::f32::consts::FRAC_PI_2) {
                return Err(format!("spot.outerConeAngle must be in (0, π/2], not {outer_cone_angle}"));
            }
            if !(inner_cone_angle >= 0.0 && inner_cone_angle < outer_cone_angle) {
                return Err(format!(
                    "spot.innerConeAngle must be in [0, outerConeAngle = {outer_cone_angle}), not {inner_cone_angle}"
                ));
            }
            Spot::new(position, direction, outer_cone_angle, color)
                .with_inner_angle(inner_cone_angle)
                .with_attenuation(attenuation)
                .into()
        }
    })
}
