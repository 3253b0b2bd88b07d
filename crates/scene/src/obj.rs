//! Wavefront OBJ meshes, read with the `tobj` crate.
//!
//! What is kept: positions (`v x y z [w]`, divided by w), texture coordinates (`vt u [v]`,
//! as in the file: v points up, 0 when not given), normals (`vn`, normalized) and faces (`f`;
//! polygons of more than three corners, concave or not quite planar, ear-clipped into
//! triangles in the file's winding by [`crate::polygon`], convex ones into the fan around
//! their first corner). Every object and group (`o`,
//! `g`) goes into one [`Mesh`] ([`load_obj`]), or into one mesh per material
//! ([`load_obj_objects`], with the `mtllib` libraries read by [`crate::mtl`]); a vertex used
//! with different `vt`/`vn` becomes several vertices. Normals are kept only if every face
//! vertex in the file has one (and all can be normalized), texture coordinates only if every face vertex has one; [`load_obj`] leaves
//! them `None` otherwise (to be averaged later, [`crate::normals::ensure_normals`]), while
//! [`load_obj_objects`] (what INPUT, `--mesh` and scene files use) gives a file without
//! normals face normals, the flat look Blender and three.js give it (each vertex split
//! where its faces' normals differ: [`crate::normals::compute_vertex_normals`] with a crease
//! angle of 0), unless [`set_average_missing_normals`] asks for averaged ones (the CLI's
//! `--normals average`). Vertex colours (`v x y z r g b`) go into [`Mesh::colors`],
//! sRGB-decoded to linear ([`vertex_color`]), when every vertex has one (else they are
//! dropped, and [`load_obj_objects`] says so in a warning). Materials are ignored by [`load_obj`]; lines
//! (`l`) and everything else always.
//!
//! `tobj` reports no line numbers, so the text is first scanned once for what can be checked
//! per line: the numbers of `v`, `vt` and `vn` (present, parseable and finite, also after the
//! division by w) and the references of `f` (at least three, each `v`, `v/vt`, `v//vn` or
//! `v/vt/vn`, not 0, and in range: 1..=count over the whole file, or -count-so-far..=-1 for
//! relative references). Those problems are reported as `path:line: message`; what only
//! shows after loading (an empty mesh, say) as `path: message`. No input makes this panic.

use std::borrow::Cow;
use std::collections::HashMap;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use glam::{Vec2, Vec3, Vec4};

use crate::confine;
use crate::error::InputError;
use crate::load::Imported;
use crate::mesh::Mesh;
use crate::mtl::{parse_mtl_bytes as load_mtl_bytes, MtlMaterial};
use crate::scene::Object;
use crate::transform::Transform;

/// Reads and parses the OBJ file at `path`; see the module docs. Errors name the file and,
/// where the problem is on one line, the line.
pub fn load_obj(path: &Path) -> Result<Mesh, InputError> {
    let bytes = confine::read_named(path).map_err(|m| InputError::in_file(path, m))?;
    parse_obj_bytes(&bytes, path)
}

/// [`parse_obj`] for raw file contents (names that are not UTF-8 are read as Latin-1; the
/// names are not used here, so neither is the warning).
fn parse_obj_bytes(bytes: &[u8], path: &Path) -> Result<Mesh, InputError> {
    parse_obj(&text_of(bytes, path, &mut Vec::new())?, path)
}

/// Whether OBJ files without normals get averaged ones instead of face normals.
static AVERAGE_MISSING_NORMALS: AtomicBool = AtomicBool::new(false);

/// For the whole process: OBJ files without `vn` get averaged vertex normals (`true`, smooth)
/// instead of face normals (`false`, flat, the default). The CLI sets it from `--normals`
/// before loading anything, so a scene file's OBJ meshes and reloads follow it too.
pub fn set_average_missing_normals(average: bool) {
    AVERAGE_MISSING_NORMALS.store(average, Ordering::Relaxed);
}

/// `mesh` with face normals if it has none (see [`set_average_missing_normals`]).
fn flat_unless_given(mesh: Mesh) -> Mesh {
    if mesh.normals.is_some() || AVERAGE_MISSING_NORMALS.load(Ordering::Relaxed) {
        return mesh;
    }
    let opts = crate::normals::NormalOptions { weld: false, crease_angle_deg: Some(0.0) };
    crate::normals::compute_vertex_normals(&mesh, &opts)
}

/// The statements whose rest is a name, read as Latin-1 when it is not UTF-8.
const NAME_STATEMENTS: [&str; 5] = ["usemtl", "o", "g", "s", "mg"];

/// The text of an OBJ file's bytes ([`crate::text::decode`]): an error at the first line
/// that is not UTF-8 and holds no name.
fn text_of<'a>(
    bytes: &'a [u8],
    path: &Path,
    warnings: &mut Vec<InputError>,
) -> Result<Cow<'a, str>, InputError> {
    crate::text::decode(bytes, path, "an OBJ file", &NAME_STATEMENTS, warnings)
}

/// Parses OBJ `text` as if read from `path` (used in error messages only; material libraries
/// are not loaded); see the module docs.
pub fn parse_obj(text: &str, path: &Path) -> Result<Mesh, InputError> {
    let text = without_bom(text);
    let (models, _) = parse_models(text, path, &[])?;
    let mesh = merge(models.iter().map(|m| &m.mesh), path)?;
    mesh.validate().map_err(|e| InputError::in_file(path, e.to_string()))?;
    Ok(mesh)
}

/// Reads the OBJ file at `path` with its materials: one [`Object`] per material used
/// (faces without a material share one with [`Scene::single_material`]'s colours), each
/// with the Phong material its MTL entry maps to ([`crate::mtl`]). Every `mtllib` must
/// name files in the OBJ's folder ([`crate::confine`]). Read with a default and one
/// warning each ([`Imported::warnings`], at their line), as Blender and three.js do: a
/// library that does not exist (its materials get the default colours; no further warning
/// for the names it would have defined), a `usemtl` naming a material no library defines
/// (once per name), a name that is not UTF-8 (Latin-1), the MTL's harmless values out of
/// range.
///
/// [`Scene::single_material`]: crate::Scene::single_material
pub fn load_obj_objects(path: &Path) -> Result<Imported, InputError> {
    let bytes = confine::read_named(path).map_err(|m| InputError::in_file(path, m))?;
    let mut warnings = Vec::new();
    let text = text_of(&bytes, path, &mut warnings)?;
    let mut imported = parse_obj_objects(&text, path)?;
    warnings.append(&mut imported.warnings);
    imported.warnings = warnings;
    Ok(imported)
}

/// [`load_obj_objects`] for OBJ `text` read from `path` (material libraries are looked up
/// in its folder).
pub fn parse_obj_objects(text: &str, path: &Path) -> Result<Imported, InputError> {
    let text = without_bom(text);
    let dir = confine::folder_of(path);
    let mut warnings = Vec::new();
    let mut missing_library = false;
    // The libraries, read first so that a missing or broken one is reported at its line:
    // (what follows `mtllib`, as `tobj` hands it back; the materials of its files).
    let mut libraries: Vec<(String, Vec<MtlMaterial>)> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.split_whitespace().next() == Some("mtllib") {
            let err = |m: String| InputError::at_line(path, i + 1, m);
            let rest = line.split_once(' ').map_or("", |(_, n)| n.trim());
            if rest.is_empty() {
                return Err(err("'mtllib' needs a file name".into()));
            }
            // One file whose name has spaces, or several names (`mtllib a.mtl b.mtl`).
            let names: Vec<&str> = if confine::resolve(dir, rest).is_ok() {
                vec![rest]
            } else {
                rest.split_whitespace().collect()
            };
            let mut materials = Vec::new();
            for name in names {
                // A library that is not there at all: its materials get the default.
                if std::fs::symlink_metadata(dir.join(name)).is_err() && confine::resolve(dir, name).is_err()
                {
                    warnings.push(err(format!(
                        "the material library '{name}' does not exist: its materials get the default colours"
                    )));
                    missing_library = true;
                    continue;
                }
                let (_, bytes) = confine::read_referenced(dir, name)
                    .map_err(|m| err(format!("the material library {m}")))?;
                materials.extend(load_mtl_bytes(&bytes, &dir.join(name), &mut warnings)?);
            }
            libraries.push((rest.to_string(), materials));
        }
    }
    // Each material by name, looked up in constant time (a file may have 100 000 of them):
    // the last library that defines a name wins, and within it the first definition.
    let mut by_name: HashMap<&str, &MtlMaterial> = HashMap::new();
    for m in libraries.iter().rev().flat_map(|(_, l)| l.iter()) {
        by_name.entry(m.name.as_str()).or_insert(m);
    }
    if !missing_library {
        let mut told: Vec<&str> = Vec::new();
        for (i, line) in text.lines().enumerate() {
            if line.split_whitespace().next() == Some("usemtl") {
                let name = line.split_once(' ').map_or("", |(_, n)| n.trim());
                if !name.is_empty() && !by_name.contains_key(name) && !told.contains(&name) {
                    told.push(name);
                    let files: Vec<&str> = libraries.iter().map(|(f, _)| f.as_str()).collect();
                    let place = if files.is_empty() {
                        "and the file names no material library ('mtllib')".to_string()
                    } else {
                        format!("in the material libraries ({})", files.join(", "))
                    };
                    warnings.push(InputError::at_line(
                        path,
                        i + 1,
                        format!("no material '{name}' {place}: the default colours are used"),
                    ));
                }
            }
        }
    }
    let (models, materials) = parse_models(text, path, &libraries)?;
    if let Some((some, all)) = partly_coloured(text) {
        warnings.push(InputError::in_file(
            path,
            format!("drawn without vertex colours: {some} of the {all} vertices ('v') have one, and each needs one"),
        ));
    }
    // Group the models by material, in order of first use.
    let mut groups: Vec<(Option<usize>, Vec<&tobj::Mesh>)> = Vec::new();
    let mut group_of: HashMap<Option<usize>, usize> = HashMap::new();
    for m in models.iter().filter(|m| !m.mesh.indices.is_empty()) {
        let id = m.mesh.material_id;
        let g = *group_of.entry(id).or_insert_with(|| {
            groups.push((id, Vec::new()));
            groups.len() - 1
        });
        groups[g].1.push(&m.mesh);
    }
    if groups.is_empty() {
        return Err(InputError::in_file(
            path,
            "the file has no faces ('f' lines), so there is nothing to draw",
        ));
    }
    let mut objects = Vec::with_capacity(groups.len());
    for (id, meshes) in groups {
        let mesh = merge(meshes.into_iter(), path)?;
        mesh.validate().map_err(|e| InputError::in_file(path, e.to_string()))?;
        let mesh = flat_unless_given(mesh);
        let name = id.and_then(|i| materials.get(i)).map(|m| m.name.clone());
        let found = name.as_deref().and_then(|n| by_name.get(n));
        let mut object =
            Object::new(name.clone().unwrap_or_else(|| "default".into()), mesh, Transform::IDENTITY);
        match found {
            Some(m) => {
                object.material = m.material;
                object.maps = m.maps.clone();
            }
            None => object.material = crate::Scene::single_material(),
        }
        objects.push(object);
    }
    Ok(Imported { objects, warnings, ..Imported::default() })
}

/// `text` without a UTF-8 byte order mark at its start (some Windows tools write one; it
/// would hide the first statement).
fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// The pre-scan, then `tobj`, with the materials of `libraries` (file name as written after
/// `mtllib`, its materials) handed to `tobj` by name.
fn parse_models(
    text: &str,
    path: &Path,
    libraries: &[(String, Vec<MtlMaterial>)],
) -> Result<(Vec<tobj::Model>, Vec<tobj::Material>), InputError> {
    let source = prescan(text, path)?;
    // The update is needed when another crate turns on tobj's `merging` or `reordering`
    // features, which add fields.
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        single_index: true,
        // Faces come back whole and are ear-clipped in `merge` ([`crate::polygon`]).
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let mut reader = source.as_bytes();
    let loader = |p: &Path| {
        let Some((_, list)) = libraries.iter().find(|(name, _)| Path::new(name) == p) else {
            return Err(tobj::LoadError::OpenFileFailed);
        };
        let map = list.iter().enumerate().map(|(i, m)| (m.name.clone(), i)).collect();
        let mats: Vec<tobj::Material> =
            list.iter().map(|m| tobj::Material { name: m.name.clone(), ..Default::default() }).collect();
        Ok((mats, map))
    };
    let (models, materials) = tobj::load_obj_buf(&mut reader, &options, loader)
        .map_err(|e| InputError::in_file(path, describe(e)))?;
    Ok((models, materials.unwrap_or_default()))
}

/// Readable words for what `tobj` reports; the pre-scan catches most of these with a line.
fn describe(e: tobj::LoadError) -> String {
    use tobj::LoadError as E;
    match e {
        E::ReadError => "cannot read the text".into(),
        E::PositionParseError => "a vertex ('v') is not three numbers".into(),
        E::ScalingByZeroError => "a vertex ('v') has w = 0".into(),
        E::ColorParseError => "a vertex ('v') has a malformed colour".into(),
        E::NormalParseError => "a normal ('vn') is not three numbers".into(),
        E::TexcoordParseError => "a texture coordinate ('vt') is not two numbers".into(),
        E::FaceParseError => "a face ('f') is malformed".into(),
        E::InvalidPolygon => "a face ('f') has fewer than three vertices".into(),
        E::FaceVertexOutOfBounds => "a face refers to a vertex the file does not define (yet)".into(),
        E::FaceTexCoordOutOfBounds => {
            "a face refers to a texture coordinate the file does not define (yet)".into()
        }
        E::FaceNormalOutOfBounds => "a face refers to a normal the file does not define (yet)".into(),
        E::FaceColorOutOfBounds => "some vertices have a colour and others not".into(),
        other => format!("cannot parse the OBJ data ({other})"),
    }
}

/// Number of `v`, `vt` and `vn` elements.
#[derive(Clone, Copy, Debug, Default)]
struct Counts {
    v: usize,
    vt: usize,
    vn: usize,
}

/// Checks every line `tobj` would trip over, with its line number, and returns the text to
/// hand to `tobj`: the input, or a copy in which lines and statements that are ignored here
/// anyway are blanked (lines, which `tobj` would turn into faces; malformed `usemtl`) or
/// trimmed (vertex colours when not every vertex has one, which `tobj` rejects). Blank lines
/// keep the line numbers.
fn prescan<'a>(text: &'a str, path: &Path) -> Result<Cow<'a, str>, InputError> {
    let mut total = Counts::default();
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => total.v += 1,
            Some("vt") => total.vt += 1,
            Some("vn") => total.vn += 1,
            _ => {}
        }
    }

    let mut seen = Counts::default();
    let mut rewrite = false;
    // Vertices with a colour: kept if every vertex has one, else trimmed (tobj refuses a mix).
    let mut colored = 0;
    for (i, line) in text.lines().enumerate() {
        let err = |message: String| InputError::at_line(path, i + 1, message);
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let numbers: Vec<&str> = words.collect();
                let xyz = numbers_at(&numbers, 3, "a vertex ('v') needs x y z").map_err(err)?;
                match numbers.len() {
                    3 => {}
                    4 => {
                        let w = number(numbers[3]).map_err(err)?;
                        if w == 0.0 {
                            return Err(err("a vertex ('v') has w = 0".into()));
                        }
                        if xyz.iter().any(|c| !(c / w).is_finite()) {
                            return Err(err("a vertex ('v') is out of range after dividing by w".into()));
                        }
                    }
                    6 => {
                        numbers_at(&numbers, 6, "").map_err(err)?;
                        colored += 1;
                    }
                    n => {
                        return Err(err(format!(
                            "a vertex ('v') has x y z, optionally w or r g b; this one has {n} numbers"
                        )))
                    }
                }
                seen.v += 1;
            }
            Some("vt") => {
                let numbers: Vec<&str> = words.take(2).collect();
                numbers_at(&numbers, 1, "a texture coordinate ('vt') needs u [v [w]]").map_err(err)?;
                if numbers.len() == 1 {
                    // `vt u` is valid OBJ (v defaults to 0); `tobj` needs both.
                    rewrite = true;
                } else {
                    numbers_at(&numbers, 2, "").map_err(err)?;
                }
                seen.vt += 1;
            }
            Some("vn") => {
                let numbers: Vec<&str> = words.take(3).collect();
                numbers_at(&numbers, 3, "a normal ('vn') needs x y z").map_err(err)?;
                seen.vn += 1;
            }
            Some("f") => {
                let mut corners = 0;
                for reference in words {
                    check_reference(reference, seen, total).map_err(err)?;
                    corners += 1;
                }
                if corners < 3 {
                    return Err(err(format!(
                        "a face ('f') needs at least 3 vertices, this one has {corners}"
                    )));
                }
            }
            Some("l") => rewrite = true,
            Some("usemtl") if usemtl_name_missing(line) => rewrite = true,
            _ => {}
        }
    }
    let trim_colors = colored > 0 && colored < total.v;
    if !rewrite && !trim_colors {
        return Ok(Cow::Borrowed(text));
    }

    let mut copy = String::with_capacity(text.len());
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("l") => {}
            Some("usemtl") if usemtl_name_missing(line) => {}
            Some("vt") if line.split_whitespace().count() == 2 => {
                copy.push_str(line.trim_end());
                copy.push_str(" 0");
            }
            Some("v") if trim_colors && line.split_whitespace().count() == 7 => {
                copy.push('v');
                for word in words.take(3) {
                    copy.push(' ');
                    copy.push_str(word);
                }
            }
            _ => copy.push_str(line),
        }
        copy.push('\n');
    }
    Ok(Cow::Owned(copy))
}

/// `tobj` takes the material name after the first space and rejects an empty one.
fn usemtl_name_missing(line: &str) -> bool {
    match line.split_once(' ') {
        Some((_, name)) => name.trim().is_empty(),
        None => true,
    }
}

/// Parses the first `n` of `words` as finite numbers.
fn numbers_at(words: &[&str], n: usize, what: &str) -> Result<Vec<f32>, String> {
    if words.len() < n {
        return Err(format!("{what}, found {} number(s)", words.len()));
    }
    words[..n].iter().map(|w| number(w)).collect()
}

fn number(word: &str) -> Result<f32, String> {
    match word.parse::<f32>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("'{word}' is not a finite number")),
        Err(_) => Err(format!("'{word}' is not a number")),
    }
}

/// Checks one face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`.
fn check_reference(reference: &str, seen: Counts, total: Counts) -> Result<(), String> {
    let parts: Vec<&str> = reference.split('/').collect();
    if parts.len() > 3 {
        return Err(format!("'{reference}' is not a face vertex (v, v/vt, v//vn or v/vt/vn)"));
    }
    if parts[0].is_empty() {
        return Err(format!("'{reference}' has no vertex index"));
    }
    let kinds = [
        ("vertex", seen.v, total.v),
        ("texture coordinate", seen.vt, total.vt),
        ("normal", seen.vn, total.vn),
    ];
    for (part, (what, so_far, in_file)) in parts.iter().zip(kinds) {
        if part.is_empty() {
            continue;
        }
        let index: isize =
            part.parse().map_err(|_| format!("'{part}' in '{reference}' is not a {what} index"))?;
        if index == 0 {
            return Err(format!("{what} index 0 in '{reference}': OBJ indices start at 1"));
        }
        if index > 0 && index.unsigned_abs() > in_file {
            return Err(format!("{what} index {index} is out of range: the file has {in_file}"));
        }
        if index < 0 && index.unsigned_abs() > so_far {
            return Err(format!("relative {what} index {index} is out of range: only {so_far} so far"));
        }
    }
    Ok(())
}

/// `(with, all)` when some but not all vertices (`v` lines) have a colour (`v x y z r g b`):
/// the colours are then dropped.
fn partly_coloured(text: &str) -> Option<(usize, usize)> {
    let (mut with, mut all) = (0, 0);
    for line in text.lines() {
        let mut words = line.split_whitespace();
        if words.next() == Some("v") {
            all += 1;
            with += usize::from(words.count() == 6);
        }
    }
    (with > 0 && with < all).then_some((with, all))
}

/// An OBJ vertex colour (`v x y z r g b`) as the mesh keeps it: linear RGBA, opaque. The
/// values are sRGB-encoded, as Blender's OBJ importer and exporter treat them (and as the
/// 8-bit colours of scanners and MeshLab are), so they are clamped to [0, 1] and decoded with
/// the sRGB curve.
fn vertex_color(c: [f32; 3]) -> Vec4 {
    let decode = |x: f32| {
        let x = if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 };
        if x <= 0.04045 {
            x / 12.92
        } else {
            ((x + 0.055) / 1.055).powf(2.4)
        }
    };
    Vec4::new(decode(c[0]), decode(c[1]), decode(c[2]), 1.0)
}

/// Concatenates `tobj`'s meshes into one mesh, offsetting their indices.
fn merge<'a>(meshes: impl Iterator<Item = &'a tobj::Mesh>, path: &Path) -> Result<Mesh, InputError> {
    let models: Vec<&tobj::Mesh> = meshes.filter(|m| !m.indices.is_empty()).collect();
    if models.is_empty() {
        return Err(InputError::in_file(
            path,
            "the file has no faces ('f' lines), so there is nothing to draw",
        ));
    }
    let vertices: usize = models.iter().map(|m| m.positions.len() / 3).sum();
    if vertices > u32::MAX as usize {
        return Err(InputError::in_file(path, "too many vertices (more than 2^32)"));
    }
    // At most this many: a face of k corners gives k − 2.
    let triangles: usize = models.iter().map(|m| m.indices.len()).sum();
    let with_normals = models.iter().all(|m| m.normals.len() == m.positions.len());
    let with_uvs = models.iter().all(|m| m.texcoords.len() / 2 == m.positions.len() / 3);
    let with_colors = models.iter().all(|m| m.vertex_color.len() == m.positions.len());

    let mut mesh = Mesh {
        positions: Vec::with_capacity(vertices),
        normals: with_normals.then(|| Vec::with_capacity(vertices)),
        uvs: with_uvs.then(|| Vec::with_capacity(vertices)),
        uvs1: None,
        colors: with_colors.then(|| Vec::with_capacity(vertices)),
        tangents: None,
        indices: Vec::with_capacity(triangles),
    };
    let mut clipper = crate::polygon::EarClipper::default();
    let (mut corners, mut tris) = (Vec::new(), Vec::new());
    for m in models {
        let base = mesh.positions.len() as u32;
        let count = m.positions.len() / 3;
        mesh.positions.extend(m.positions.chunks_exact(3).map(Vec3::from_slice));
        if let Some(normals) = &mut mesh.normals {
            normals.extend(m.normals.chunks_exact(3).take(count).map(Vec3::from_slice));
        }
        if let Some(uvs) = &mut mesh.uvs {
            uvs.extend(m.texcoords.chunks_exact(2).take(count).map(Vec2::from_slice));
        }
        if let Some(colors) = &mut mesh.colors {
            colors
                .extend(m.vertex_color.chunks_exact(3).take(count).map(|c| vertex_color([c[0], c[1], c[2]])));
        }
        if m.indices.iter().any(|&i| i as usize >= count) {
            return Err(InputError::in_file(path, "a face refers to a vertex that does not exist"));
        }
        // No arities: every face is a triangle.
        if m.face_arities.is_empty() {
            if m.indices.len() % 3 != 0 {
                return Err(InputError::in_file(path, "the faces did not come out as triangles"));
            }
            mesh.indices.extend(m.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]].map(|i| base + i)));
            continue;
        }
        let mut start = 0;
        for &arity in &m.face_arities {
            let Some(face) = m.indices.get(start..start + arity as usize) else {
                return Err(InputError::in_file(path, "the faces do not add up to their indices"));
            };
            start += arity as usize;
            if face.len() < 3 {
                continue;
            }
            corners.clear();
            corners.extend(face.iter().map(|&i| mesh.positions[(base + i) as usize]));
            tris.clear();
            clipper.triangulate(&corners, &mut tris);
            mesh.indices.extend(tris.iter().map(|t| t.map(|c| base + face[c])));
        }
    }
    // Unit normals, as the mesh promises; one that cannot be normalized discards them all.
    if let Some(normals) = &mut mesh.normals {
        let unit: Option<Vec<Vec3>> = normals.iter().map(|n| crate::normals::normalize_robust(*n)).collect();
        mesh.normals = unit;
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Location;
    use proptest::prelude::*;

    fn parse(text: &str) -> Result<Mesh, InputError> {
        parse_obj(text, Path::new("test.obj"))
    }

    fn line_of(e: &InputError) -> Option<usize> {
        match e.location {
            Some(Location::Line(l)) => Some(l),
            _ => None,
        }
    }

    const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

    #[test]
    fn quad_becomes_two_ccw_triangles() {
        let m = parse(QUAD).unwrap();
        assert_eq!(m.triangle_count(), 2);
        assert_eq!(m.vertex_count(), 4);
        assert_eq!(m.normals, None);
        assert_eq!(m.uvs, None);
        for t in 0..2 {
            let [a, b, c] = m.triangle(t);
            assert_eq!(crate::normals::face_normal(a, b, c), Some(Vec3::Z));
        }
    }

    #[test]
    fn negative_indices_are_relative() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf -4 -3 -1\n";
        let m = parse(text).unwrap();
        assert_eq!(m.triangle_count(), 2);
        let [a, b, c] = m.triangle(1);
        assert_eq!((a, b, c), (Vec3::ZERO, Vec3::X, Vec3::splat(5.0)));
    }

    #[test]
    fn keeps_normals_and_uvs_when_every_vertex_has_them() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 2\n\
                    f 1/1/1 2/2/1 3/3/1\n";
        let m = parse(text).unwrap();
        assert_eq!(m.normals, Some(vec![Vec3::Z; 3]), "normalized");
        assert_eq!(m.uvs.as_ref().unwrap()[2], Vec2::new(0.0, 1.0));
        let missing = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3\n";
        assert_eq!(parse(missing).unwrap().normals, None);
    }

    #[test]
    fn merges_objects_and_drops_attributes_one_lacks() {
        let text = "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n\
                    o b\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf 4 5 6\n";
        let m = parse(text).unwrap();
        assert_eq!(m.triangle_count(), 2);
        assert_eq!(m.vertex_count(), 6);
        assert_eq!(m.normals, None);
        assert_eq!(m.triangle(1), [Vec3::Z, Vec3::new(1.0, 0.0, 1.0), Vec3::new(0.0, 1.0, 1.0)]);
    }

    #[test]
    fn w_divides_and_lines_colours_materials_are_ignored() {
        let text = "mtllib x.mtl\nv 0 0 0 1\nv 2 0 0 2\nv 0 1 0 0.5 0.5 0.5\nv 0 0 1\nusemtl\n\
                    usemtl red\nl 1 2 3\nf 1 2 3\n";
        let m = parse(text).unwrap();
        assert_eq!(m.triangle_count(), 1);
        assert_eq!(m.positions[1], Vec3::X);
        assert_eq!(m.colors, None, "colours on some vertices only are dropped");
    }

    #[test]
    fn missing_file_names_the_file() {
        let path = Path::new("/nonexistent/illume/missing.obj");
        let e = load_obj(path).unwrap_err();
        assert_eq!(e.path.as_deref(), Some(path));
        assert!(e.message.starts_with("cannot read: "), "{e}");
        assert!(e.to_string().contains("missing.obj"), "{e}");
    }

    #[test]
    fn loads_a_file() {
        let path = std::env::temp_dir().join(format!("illume-obj-test-{}.obj", std::process::id()));
        std::fs::write(&path, QUAD).unwrap();
        let m = load_obj(&path);
        std::fs::remove_file(&path).unwrap();
        assert_eq!(m.unwrap().triangle_count(), 2);
    }

    #[test]
    fn nan_vertex_names_its_line() {
        let e = parse("v 0 0 0\nv 1 0 0\n# comment\nv nan 1 0\nf 1 2 3\n").unwrap_err();
        assert_eq!(line_of(&e), Some(4), "{e}");
        assert_eq!(e.path.as_deref(), Some(Path::new("test.obj")));
        assert!(e.to_string().starts_with("test.obj:4: "), "{e}");
        assert!(e.message.contains("nan"), "{e}");
        let e = parse("v 0 0 0\nv 1e39 0 0\n").unwrap_err();
        assert_eq!(line_of(&e), Some(2), "{e}");
        let e = parse("v 0 0 0\nvn 0 inf 0\n").unwrap_err();
        assert_eq!(line_of(&e), Some(2), "{e}");
        let e = parse("v 0 0 0 0\n").unwrap_err();
        assert_eq!(line_of(&e), Some(1), "{e}");
    }

    #[test]
    fn index_out_of_range_names_its_line() {
        let e = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 99\n").unwrap_err();
        assert_eq!(line_of(&e), Some(5), "{e}");
        assert!(e.message.contains("99"), "{e}");
        for (text, line) in [
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\n", 4),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 4),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n", 4),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//2 2//1 3//1\n", 5),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", 4),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", 4),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n", 4),
            ("v 0 0\n", 1),
        ] {
            let e = parse(text).unwrap_err();
            assert_eq!(line_of(&e), Some(line), "{text:?}: {e}");
        }
    }

    #[test]
    fn garbage_and_empty_input_are_clear_errors() {
        let e = parse("").unwrap_err();
        assert!(e.message.contains("no faces"), "{e}");
        let e = parse("hello world\nthis is not a mesh\n").unwrap_err();
        assert!(e.message.contains("no faces"), "{e}");
        let e = parse_obj_bytes(b"v 0 0 0\n\xff\xfe\x00binary", Path::new("b.obj")).unwrap_err();
        assert_eq!(line_of(&e), Some(2), "{e}");
        assert!(e.message.contains("UTF-8"), "{e}");
    }

    const VALID: &str = "# cube corner\nmtllib m.mtl\no one\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1\n\
                         vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\ng side\nusemtl m\ns 1\n\
                         f 1/1/1 2/2/1 3/3/1 4/1/1\nf -4/-3/-1 -3/-2/-1 -2/-1/-1\nl 1 2\n\
                         o two\nv 0 0 1 0.5 0.5 0.5\nf 1 2 5\nf 5//1 3//1 4//1\n";

    const PIECES: [&str; 30] = [
        "0",
        "1",
        "-1",
        "-9",
        "99",
        "/",
        "//",
        " ",
        "\n",
        "v ",
        "vt ",
        "vn ",
        "f ",
        "l ",
        "o ",
        "g ",
        "usemtl",
        "nan",
        "inf",
        "-inf",
        "1e39",
        "1e-45",
        ".",
        "-",
        "#",
        "\t",
        "\r\n",
        "1/1/1",
        "-2147483649",
        "99999999999999999999999",
    ];

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
            if let Ok(m) = parse_obj_bytes(&bytes, Path::new("r.obj")) {
                prop_assert_eq!(m.validate(), Ok(()));
            }
        }

        #[test]
        fn random_text_never_panics(text in "[vtnfl/0-9 .e+\\-\n#ogsu]{0,300}") {
            if let Ok(m) = parse(&text) {
                prop_assert_eq!(m.validate(), Ok(()));
            }
        }

        #[test]
        fn mutated_obj_never_panics(
            edits in proptest::collection::vec((any::<usize>(), 0usize..3, 0..PIECES.len(), 0usize..8), 1..6)
        ) {
            let mut text = VALID.to_string();
            for (at, op, piece, len) in edits {
                let at = at % (text.len() + 1);
                let end = (at + len).min(text.len());
                match op {
                    0 => text.insert_str(at, PIECES[piece]),
                    1 => text.replace_range(at..end, ""),
                    _ => text.replace_range(at..end, PIECES[piece]),
                }
            }
            if let Ok(m) = parse(&text) {
                prop_assert_eq!(m.validate(), Ok(()));
                prop_assert!(m.normals.iter().flatten().all(|n| n.is_normalized()));
            }
        }
    }

    #[test]
    fn valid_sample_parses() {
        let m = parse(VALID).unwrap();
        assert_eq!(m.triangle_count(), 5);
        assert_eq!(m.normals, None, "the last face has a vertex without a normal");
    }
}
