//! The broken-file corpus (`tests/corpus/`): every file is refused with a message that names
//! the file and the line or key, and never panics; and a property test that feeds random and
//! mutated bytes to every parser (scene file, OBJ, MTL, glTF, binary glTF), which must return
//! (an error or a valid result) without panicking, in bounded time.

use illume_scene::{file, gltf, mtl, obj, InputError, Location};
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn corpus(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus").join(name)
}

/// What a refusal must say: the location (a line, a key, or just the file) and a fragment
/// of the message.
enum At {
    Line(usize),
    Key(&'static str),
    File,
}

#[test]
fn every_broken_file_is_refused_with_file_and_line_or_key() {
    let cases: &[(&str, At, &str)] = &[
        // Scene files.
        ("unknown-key.toml", At::Line(7), "unknown field `colour`"),
        ("bad-syntax.toml", At::Line(1), ""),
        ("spot-angle-180.toml", At::Line(5), "'light[0].angle': must be in (0, 180) degrees"),
        ("negative-shininess.toml", At::Line(4), "'object[0].material.shininess'"),
        ("fov-zero.toml", At::Line(4), "'camera.fov'"),
        ("nan-position.toml", At::Line(3), "'light[0].position': must be finite"),
        ("missing-mesh.toml", At::Line(2), "missing.obj: no such file"),
        ("not-utf8.toml", At::Line(2), "not text"),
        ("zero-width.toml", At::Line(2), "'render.width': must be at least 1"),
        ("wrong-type.toml", At::Line(2), "invalid type: string \"four\""),
        ("no-objects.toml", At::File, "no [[object]]"),
        // A broken mesh referenced by a scene: the mesh's own file and line, and where.
        ("broken-mesh.toml", At::Line(5), "the mesh of object[0], "),
        // OBJ and MTL.
        ("index-out-of-range.obj", At::Line(5), "vertex index 9 is out of range"),
        ("nan-vertex.obj", At::Line(2), "'nan' is not a finite number"),
        ("empty.obj", At::File, "no faces"),
        ("binary.obj", At::Line(1), "not text"),
        ("broken-mtl.obj", At::Line(2), "'Kd': needs r g b"),
        // glTF and binary glTF.
        ("not-json.gltf", At::File, "not JSON"),
        ("text-as.glb", At::File, "does not start with 'glTF'"),
        ("truncated.glb", At::File, "wrong length"),
        ("index-out-of-range.gltf", At::Key("meshes[0].primitives[0]"), "refers to vertex 7"),
        ("accessor-too-long.gltf", At::Key("meshes[0].primitives[0].attributes.POSITION"), "do not fit"),
        ("missing-buffer.gltf", At::Key("buffers[0]"), "nothing-here.bin"),
        ("cyclic-nodes.gltf", At::Key("nodes[0]"), "used twice"),
        ("points-only.gltf", At::File, "no triangles"),
        ("singular-node.gltf", At::Key("nodes[0]"), "singular"),
        ("spot-cone-too-wide.gltf", At::Key("extensions.KHR_lights_punctual.lights[0]"), "outerConeAngle"),
        ("spot-cone-over-half-pi.gltf", At::Key("extensions.KHR_lights_punctual.lights[0]"), "(0, π/2]"),
        // Confinement: files may only refer to regular files in their own folder.
        ("buffer-dev-zero.gltf", At::Key("buffers[0]"), "'/dev/zero' is an absolute path"),
        ("buffer-etc-passwd.gltf", At::Key("buffers[0]"), "'/etc/passwd' is an absolute path"),
        ("buffer-outside.gltf", At::Key("buffers[0]"), "'../corpus.rs' lies outside the folder"),
        ("buffer-file-scheme.gltf", At::Key("buffers[0]"), "not other schemes"),
        ("buffer-folder.gltf", At::Key("buffers[0]"), "it is a folder, not a regular file"),
        ("buffer-too-short.gltf", At::Key("buffers[0]"), "fewer than its byteLength 100000"),
        ("buffer-data-too-short.gltf", At::Key("buffers[0]"), "fewer than its byteLength 44"),
        ("mtllib-outside.obj", At::Line(1), "lies outside the folder"),
        ("mtllib-absolute.obj", At::Line(1), "'/etc/passwd' is an absolute path"),
        ("mesh-outside.toml", At::Line(2), "lies outside the folder"),
        ("environment-device.toml", At::Line(1), "'/dev/zero' is an absolute path"),
    ];
    for (name, at, fragment) in cases {
        let path = corpus(name);
        let e: InputError = match illume_scene::open(path.to_str().unwrap(), None) {
            Ok(_) => panic!("{name} was accepted"),
            Err(e) => e,
        };
        let shown = e.to_string();
        // The file named is the broken one (the mesh file for a scene's broken mesh, the
        // library for an OBJ's broken MTL).
        let file = e.path.as_deref().unwrap_or_else(|| panic!("{name}: no file in '{shown}'"));
        let expected_file = match *name {
            "broken-mesh.toml" => corpus("index-out-of-range.obj"),
            "broken-mtl.obj" => corpus("broken.mtl"),
            _ => path.clone(),
        };
        assert_eq!(file, expected_file, "{name}: {shown}");
        match at {
            At::Line(l) => assert_eq!(e.location, Some(Location::Line(*l)), "{name}: {shown}"),
            At::Key(k) => assert_eq!(e.location, Some(Location::Key(k.to_string())), "{name}: {shown}"),
            At::File => assert_eq!(e.location, None, "{name}: {shown}"),
        }
        assert!(e.message.contains(fragment), "{name}: '{shown}' lacks '{fragment}'");
    }
}

/// Flawed but usable files, as Blender and three.js load them: read with a default and one
/// warning, at the flaw's file and line (the CLI's `--strict` makes it the error).
const LENIENT: [(&str, &str, usize, &str); 4] = [
    ("missing-mtl.obj", "missing-mtl.obj", 1, "'nothing-here.mtl' does not exist"),
    ("unknown-material.obj", "unknown-material.obj", 5, "no material 'nosuch'"),
    ("latin1-name.obj", "latin1-name.obj", 4, "read as Latin-1"),
    ("ni-zero.obj", "ni-zero.mtl", 3, "'Ni' (the index of refraction) must be > 0, not 0"),
];

#[test]
fn flawed_but_usable_files_load_with_one_warning_each() {
    for (name, file, line, fragment) in LENIENT {
        let scene = illume_scene::open(corpus(name).to_str().unwrap(), None)
            .unwrap_or_else(|e| panic!("{name} was refused: {e}"));
        assert_eq!(scene.warnings.len(), 1, "{name}: {:?}", scene.warnings);
        let w = &scene.warnings[0];
        assert_eq!(w.path.as_deref(), Some(corpus(file).as_path()), "{name}: {w}");
        assert_eq!(w.location, Some(Location::Line(line)), "{name}: {w}");
        assert!(w.message.contains(fragment), "{name}: '{w}' lacks '{fragment}'");
        // The default: the triangle is there, with the default material where one is missing.
        assert_eq!(scene.objects.iter().map(|o| o.mesh.triangle_count()).sum::<usize>(), 1, "{name}");
    }
    let scene = illume_scene::open(corpus("ni-zero.obj").to_str().unwrap(), None).unwrap();
    assert_eq!(scene.objects[0].material.ior, illume_lighting::Material::default().ior);
    // A scene file passes its meshes' warnings on.
    let d = std::env::temp_dir().join(format!("illume-lenient-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::copy(corpus("unknown-material.obj"), d.join("u.obj")).unwrap();
    std::fs::copy(corpus("good.mtl"), d.join("good.mtl")).unwrap();
    std::fs::write(d.join("s.toml"), "[[object]]\nmesh = \"u.obj\"\n").unwrap();
    let scene = illume_scene::open(d.join("s.toml").to_str().unwrap(), None).unwrap();
    assert_eq!(scene.warnings.len(), 1, "{:?}", scene.warnings);
    assert_eq!(scene.warnings[0].path.as_deref(), Some(d.join("u.obj").as_path()));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_corpus_is_all_listed() {
    // Every broken file has a case above; the valid ones are used by the property tests.
    let n = std::fs::read_dir(corpus("")).unwrap().count();
    assert_eq!(
        n,
        39 + LENIENT.len() + 4,
        "valid-triangle.gltf, good.mtl, broken.mtl and ni-zero.mtl are not cases"
    );
}

/// A binary glTF with the same content as a `.gltf` whose one buffer is a `data:` URI.
fn glb_of(gltf_text: &str) -> Vec<u8> {
    use base64::Engine as _;
    let start = gltf_text.find("data:application/octet-stream;base64,").unwrap();
    let payload_start = start + "data:application/octet-stream;base64,".len();
    let end = payload_start + gltf_text[payload_start..].find('"').unwrap();
    let bin = base64::engine::general_purpose::STANDARD.decode(&gltf_text[payload_start..end]).unwrap();
    // Drop `"uri": "..."` (and the comma before it): the buffer becomes the BIN chunk.
    let key = gltf_text[..start].rfind("\"uri\"").unwrap();
    let comma = gltf_text[..key].rfind(',').unwrap();
    let mut json = format!("{}{}", &gltf_text[..comma], &gltf_text[end + 1..]).into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = bin;
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

fn lit_floor() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes/assets/lit-floor.gltf"),
    )
    .unwrap()
}

#[test]
fn glb_and_gltf_give_the_same_scene() {
    let text = lit_floor();
    let a = gltf::parse_gltf(text.as_bytes(), Path::new("lit-floor.gltf")).unwrap();
    let b = gltf::parse_gltf(&glb_of(&text), Path::new("lit-floor.glb")).unwrap();
    assert_eq!(a.lights, b.lights);
    assert_eq!(a.camera, b.camera);
    assert_eq!(a.objects.len(), 2);
    for (x, y) in a.objects.iter().zip(&b.objects) {
        assert_eq!((&x.mesh, x.transform, x.material), (&y.mesh, y.transform, y.material));
    }
    // The hierarchy: the box (scale 0.5 under a parent at (0.8, 0.25, -0.8)) spans y in [0, 0.5].
    let bounds = a.objects[1].world_bounds();
    assert!((bounds.min.y - 0.0).abs() < 1e-5 && (bounds.max.y - 0.5).abs() < 1e-5, "{bounds:?}");
    // Materials: KHR_materials_ior on the box, roughness 0.4 → p = 2/0.16² − 2.
    assert_eq!(a.objects[1].material.ior, 1.45);
    assert!((a.objects[1].material.shininess - (2.0 / (0.16f32 * 0.16) - 2.0)).abs() < 1e-2);
    // Lights where the file puts them: the spot at (-1, 2, 0) pointing down.
    match a.lights[0] {
        illume_lighting::Light::Spot(s) => {
            assert!((s.position - glam::Vec3::new(-1.0, 2.0, 0.0)).length() < 1e-5);
            assert!((s.direction() - glam::Vec3::NEG_Y).length() < 1e-5);
            assert_eq!((s.angle(), s.inner_angle()), (0.35, Some(0.3)));
        }
        other => panic!("light 0 is the spot, not {other:?}"),
    }
}

/// Runs `f`, which must finish within a generous bound (the inputs are a few kB).
fn bounded<T>(f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let out = f();
    assert!(start.elapsed() < Duration::from_secs(2), "took {:?}", start.elapsed());
    out
}

const SCENE: &str = "ambient = 0.1\n[camera]\neye = [0, 1, 5]\ntarget = [0, 0, 0]\nfov = 40\n\
                     [render]\nwidth = 64\nsamples = 4\nbackground = \"environment\"\n\
                     [[light]]\ntype = \"spot\"\nposition = [0, 2, 0]\ndirection = [0, -1, 0]\nangle = 30\n\
                     attenuation = { type = \"inverse-square\", range = 4 }\n\
                     [[object]]\nmesh = \"cube\"\ntransform = { translate = [1, 0, 0], scale = 2 }\n\
                     material = { model = \"toon\", bands = 3, color = [1, 0, 0] }\n";
const MTL: &str = "newmtl a\nKa 0.1 0.1 0.1\nKd 1 0 0\nKs 0.5\nNs 40\nd 0.5\nNi 1.3\nnewmtl b\nTr 0.2\n";

const PIECES: [&str; 24] = [
    "0",
    "-1",
    "1e39",
    "nan",
    "inf",
    "[",
    "]",
    "{",
    "}",
    "=",
    "\"",
    ",",
    "\n",
    " ",
    "#",
    ".",
    "[[object]]",
    "type = \"spot\"",
    "mesh = \"x.obj\"",
    "\u{0}",
    "9999999999",
    "-0",
    "\\",
    "é",
];

fn mutate(base: &[u8], edits: &[(usize, u8, usize, usize)]) -> Vec<u8> {
    let mut v = base.to_vec();
    for &(at, op, piece, len) in edits {
        let at = at % (v.len() + 1);
        let end = (at + len).min(v.len());
        let p = PIECES[piece % PIECES.len()].as_bytes();
        match op % 4 {
            0 => {
                v.splice(at..at, p.iter().copied());
            }
            1 => {
                v.drain(at..end);
            }
            2 => {
                v.splice(at..end, p.iter().copied());
            }
            _ => {
                if at < v.len() {
                    v[at] ^= 1 << (len % 8);
                }
            }
        }
    }
    v
}

fn edits() -> impl Strategy<Value = Vec<(usize, u8, usize, usize)>> {
    proptest::collection::vec((any::<usize>(), any::<u8>(), any::<usize>(), 0usize..12), 1..8)
}

fn check_scene_bytes(bytes: &[u8]) {
    let dir = corpus("");
    if let Ok(text) = std::str::from_utf8(bytes) {
        if let Ok(s) = bounded(|| file::parse_scene(text, &dir.join("fuzz.toml"))) {
            for o in &s.objects {
                assert_eq!(o.mesh.validate(), Ok(()));
            }
        }
    }
}

fn check_gltf_bytes(bytes: &[u8], name: &str) {
    if let Ok(imported) = bounded(|| gltf::parse_gltf(bytes, &corpus(name))) {
        assert!(!imported.objects.is_empty());
        for o in &imported.objects {
            assert_eq!(o.mesh.validate(), Ok(()));
        }
        if let Some(c) = imported.camera {
            assert_eq!(c.validate(), Ok(()));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn scene_parser_survives_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        check_scene_bytes(&bytes);
    }

    #[test]
    fn scene_parser_survives_mutations(e in edits()) {
        check_scene_bytes(&mutate(SCENE.as_bytes(), &e));
    }

    #[test]
    fn mtl_parser_survives_mutations(e in edits()) {
        if let Ok(text) = String::from_utf8(mutate(MTL.as_bytes(), &e)) {
            if let Ok(ms) = bounded(|| mtl::parse_mtl(&text, Path::new("f.mtl"))) {
                for m in ms {
                    prop_assert!(m.material.shininess >= 0.0 && (0.0..=1.0).contains(&m.material.opacity));
                    prop_assert!(m.material.ior > 0.0 && m.material.diffuse.is_finite());
                }
            }
        }
    }

    #[test]
    fn obj_with_materials_survives_mutations(e in edits()) {
        let base = "mtllib good.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nusemtl good\nf 1//1 2//1 3//1\n";
        if let Ok(text) = String::from_utf8(mutate(base.as_bytes(), &e)) {
            if let Ok(imported) = bounded(|| obj::parse_obj_objects(&text, &corpus("fuzz.obj"))) {
                for o in &imported.objects {
                    prop_assert_eq!(o.mesh.validate(), Ok(()));
                }
            }
        }
    }

    #[test]
    fn gltf_parser_survives_random_and_mutated_bytes(
        bytes in proptest::collection::vec(any::<u8>(), 0..200),
        e in edits(),
    ) {
        check_gltf_bytes(&bytes, "r.gltf");
        check_gltf_bytes(&bytes, "r.glb");
        let valid = std::fs::read_to_string(corpus("valid-triangle.gltf")).unwrap();
        check_gltf_bytes(&mutate(valid.as_bytes(), &e), "m.gltf");
        check_gltf_bytes(&mutate(&glb_of(&valid), &e), "m.glb");
    }

    #[test]
    fn lit_floor_gltf_survives_mutations(e in edits()) {
        let text = lit_floor();
        check_gltf_bytes(&mutate(text.as_bytes(), &e), "f.gltf");
        check_gltf_bytes(&mutate(&glb_of(&text), &e), "f.glb");
    }
}

/// A folder of its own under the system's temporary folder.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-corpus-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The corpus's missing-buffer.gltf with its buffer `uri` replaced.
fn gltf_with_uri(uri: &str) -> String {
    std::fs::read_to_string(corpus("missing-buffer.gltf")).unwrap().replace("nothing-here.bin", uri)
}

#[cfg(unix)]
#[test]
fn links_fifos_and_devices_inside_the_folder_are_refused_without_blocking() {
    let d = scratch("links");
    let secret = d.join("secret.bin");
    std::fs::write(&secret, b"root:x:0:0:root:/root:/bin/bash\n").unwrap();
    let inner = d.join("model");
    std::fs::create_dir_all(&inner).unwrap();
    std::os::unix::fs::symlink(&secret, inner.join("out.bin")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", inner.join("zero.bin")).unwrap();
    let fifo = inner.join("fifo.bin");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    for (uri, needle) in [
        ("out.bin", "lies outside the folder"),
        ("zero.bin", "lies outside the folder"),
        ("fifo.bin", "it is a FIFO (named pipe), not a regular file"),
        ("..%2Fsecret.bin", "lies outside the folder"),
    ] {
        let path = inner.join("m.gltf");
        std::fs::write(&path, gltf_with_uri(uri)).unwrap();
        let e = bounded(|| gltf::load_gltf(&path)).unwrap_err();
        let shown = e.to_string();
        assert_eq!(e.location, Some(Location::Key("buffers[0]".into())), "{uri}: {shown}");
        assert!(shown.contains(needle), "{uri}: {shown}");
        assert!(!shown.contains("root"), "{uri}: the message shows the file's bytes: {shown}");
    }
    // A link that stays inside the folder is followed.
    std::fs::write(inner.join("real.bin"), [0u8; 44]).unwrap();
    std::os::unix::fs::symlink("real.bin", inner.join("alias.bin")).unwrap();
    let path = inner.join("m.gltf");
    std::fs::write(&path, gltf_with_uri("alias.bin")).unwrap();
    // (All zero bytes: a degenerate but valid triangle, so it loads.)
    assert!(gltf::load_gltf(&path).is_ok());
    // A FIFO as a material library or as a scene's mesh: refused, not waited on.
    std::fs::write(inner.join("m.obj"), "mtllib fifo.bin\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let e = bounded(|| obj::load_obj_objects(&inner.join("m.obj"))).unwrap_err();
    assert!(e.to_string().contains("FIFO"), "{e}");
    let mkfifo = |p: &Path| assert!(std::process::Command::new("mkfifo").arg(p).status().unwrap().success());
    mkfifo(&inner.join("pipe.obj"));
    let scene = inner.join("s.toml");
    std::fs::write(&scene, "[[object]]\nmesh = \"pipe.obj\"\n").unwrap();
    let e = bounded(|| file::load_scene(&scene)).unwrap_err();
    assert!(e.to_string().contains("FIFO"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_hundred_thousand_materials_load_each_to_its_faces() {
    // One triangle per material, each material used once: the lookups were quadratic.
    const N: usize = 100_000;
    let d = scratch("materials");
    let mut mtl = String::with_capacity(N * 40);
    let mut obj = String::from("mtllib many.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
    for i in 0..N {
        mtl += &format!("newmtl m{i}\nKd {} 0 0\n", i as f32 / N as f32);
        obj += &format!("usemtl m{i}\nf 1 2 3\n");
    }
    std::fs::write(d.join("many.mtl"), mtl).unwrap();
    std::fs::write(d.join("many.obj"), obj).unwrap();
    let imported = obj::load_obj_objects(&d.join("many.obj")).unwrap();
    assert_eq!(imported.objects.len(), N);
    for i in [0, 1, 4_321, N - 1] {
        let o = &imported.objects[i];
        assert_eq!(o.name, format!("m{i}"));
        assert_eq!(o.material.diffuse.r, i as f32 / N as f32);
        assert_eq!(o.mesh.triangle_count(), 1);
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn valid_obj_statements_are_read() {
    let d = scratch("statements");
    std::fs::write(d.join("a.mtl"), "newmtl red\nKd 1 0 0\n").unwrap();
    std::fs::write(d.join("b.mtl"), "newmtl blue\nKd 0 0 1\n").unwrap();
    std::fs::write(d.join("with space.mtl"), "newmtl grey\nKd 0.5\n").unwrap();
    // A byte order mark, `vt u` with one coordinate, two libraries on one `mtllib` and a
    // library whose name has a space.
    let text = "\u{feff}v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.25\nvt 0.5\nvt 1\n\
                mtllib a.mtl b.mtl\nmtllib with space.mtl\nusemtl red\nf 1/1 2/2 3/3\n\
                usemtl blue\nf 1/1 3/3 2/2\nusemtl grey\nf 2/2 1/1 3/3\n";
    std::fs::write(d.join("s.obj"), text).unwrap();
    let imported = obj::load_obj_objects(&d.join("s.obj")).unwrap();
    let names: Vec<&str> = imported.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["red", "blue", "grey"]);
    assert_eq!(imported.objects[1].material.diffuse, illume_lighting::Rgb::new(0.0, 0.0, 1.0));
    // The first vertex is kept despite the mark, and v defaults to 0.
    let mesh = obj::load_obj(&d.join("s.obj")).unwrap();
    assert_eq!(mesh.positions.len(), 3);
    let uvs = mesh.uvs.as_ref().unwrap();
    assert!(uvs.iter().all(|uv| uv.y == 0.0) && uvs.iter().any(|uv| uv.x == 0.25), "{uvs:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn an_unsupported_required_extension_is_one_error_naming_it() {
    let json = r#"{"asset":{"version":"2.0"},"extensionsUsed":["KHR_draco_mesh_compression"],
        "extensionsRequired":["KHR_draco_mesh_compression"],"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
        "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"accessors":[{"componentType":5126,"count":3,"type":"VEC3"}]}"#;
    let e = gltf::parse_gltf(json.as_bytes(), std::path::Path::new("draco.gltf")).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("KHR_draco_mesh_compression") && text.contains("extensionsRequired[0]"), "{text}");
    assert_eq!(text.lines().count(), 1, "{text}");
}
