//! Cameras and lights from the command line: `--mesh` against INPUT, `--camera`, `--eye`,
//! `--orthographic`, `--frame`, `--no-file-lights`, planes fitted to the scene's bounds,
//! and the warnings (a camera that sees nothing, a light that reaches nothing) that
//! `--strict` turns into errors. Pixel counts come from the projection's geometry.

use base64::Engine as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn illume(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illume")).args(args).current_dir(dir).output().expect("runs")
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-camera-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A glTF: a white 2×2 quad in z = 0 facing +z, with the `lights` (JSON list of
/// KHR_lights_punctual lights, each on its own node with `light_nodes`' transform) and
/// the `cameras` (JSON list, each on a node at the matching `camera_nodes` transform).
fn quad(lights: &[(&str, &str)], cameras: &[(&str, &str)]) -> String {
    let mut bin = Vec::new();
    for p in [[-1.0f32, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]] {
        for c in p {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    for _ in 0..4 {
        for c in [0.0f32, 0.0, 1.0] {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in [0u16, 1, 2, 0, 2, 3] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&bin)
    );
    let mut nodes = vec![r#"{ "mesh": 0 }"#.to_string()];
    for (i, (_, at)) in lights.iter().enumerate() {
        nodes.push(format!(r#"{{ "extensions": {{ "KHR_lights_punctual": {{ "light": {i} }} }}, {at} }}"#));
    }
    for (i, (_, at)) in cameras.iter().enumerate() {
        nodes.push(format!(r#"{{ "camera": {i}, {at} }}"#));
    }
    let ids: Vec<String> = (0..nodes.len()).map(|i| i.to_string()).collect();
    let light_list: Vec<&str> = lights.iter().map(|l| l.0).collect();
    let camera_list: Vec<&str> = cameras.iter().map(|c| c.0).collect();
    let cams = if cameras.is_empty() {
        String::new()
    } else {
        format!(r#""cameras": [{}],"#, camera_list.join(","))
    };
    format!(
        r#"{{
  "asset": {{ "version": "2.0" }},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{ "KHR_lights_punctual": {{ "lights": [{lights}] }} }},
  "scene": 0,
  "scenes": [ {{ "nodes": [{ids}] }} ],
  "nodes": [{nodes}],
  {cams}
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0, "NORMAL": 1 }}, "indices": 2, "material": 0 }} ] }} ],
  "materials": [ {{ "pbrMetallicRoughness": {{ "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0, "roughnessFactor": 1 }} }} ],
  "buffers": [ {{ "byteLength": {len}, "uri": "{uri}" }} ],
  "bufferViews": [
    {{ "buffer": 0, "byteOffset": 0, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 48, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 96, "byteLength": 12 }}
  ],
  "accessors": [
    {{ "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0] }},
    {{ "bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3" }},
    {{ "bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR" }}
  ]
}}"#,
        lights = light_list.join(","),
        ids = ids.join(","),
        nodes = nodes.join(","),
        len = bin.len()
    )
}

const SUN: (&str, &str) = (r#"{ "type": "directional", "intensity": 2 }"#, r#""translation": [0, 0, 1]"#);
const FRONT: (&str, &str) = (
    r#"{ "name": "front", "type": "perspective", "perspective": { "yfov": 0.5, "znear": 0.1, "zfar": 10 } }"#,
    r#""translation": [0, 0, 2]"#,
);
/// Orthographic, 4 units tall (ymag 2), square, far back.
const SIDE: (&str, &str) = (
    r#"{ "name": "side", "type": "orthographic", "orthographic": { "xmag": 2, "ymag": 2, "znear": 1, "zfar": 100 } }"#,
    r#""translation": [0, 0, 50]"#,
);

const SMALL: [&str; 7] = ["-q", "--width", "64", "--height", "64", "--samples", "1"];

fn render(d: &Path, input: &[&str], out: &str, extra: &[&str]) -> Output {
    let mut args = vec!["render"];
    args.extend_from_slice(input);
    args.extend_from_slice(&SMALL);
    args.extend_from_slice(&["--out", out]);
    args.extend_from_slice(extra);
    illume(&args, d)
}

fn pixels(path: &Path) -> image::RgbImage {
    image::open(path).unwrap().into_rgb8()
}

/// Pixels that differ from the top-left corner's (the background there).
fn covered(path: &Path) -> usize {
    let img = pixels(path);
    let bg = *img.get_pixel(0, 0);
    img.pixels().filter(|p| **p != bg).count()
}

#[test]
fn mesh_flag_drops_the_files_lights_and_cameras() {
    let d = tempdir("mesh");
    fs::write(d.join("q.gltf"), quad(&[SUN], &[FRONT])).unwrap();
    fs::write(d.join("bare.gltf"), quad(&[], &[])).unwrap();
    let o = render(&d, &["q.gltf"], "input.png", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = render(&d, &["--mesh", "q.gltf"], "mesh.png", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = render(&d, &["bare.gltf"], "bare.png", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    // As documented: --mesh is the file without its lights and cameras, under the rig.
    assert_eq!(pixels(&d.join("mesh.png")), pixels(&d.join("bare.png")));
    assert_ne!(pixels(&d.join("mesh.png")), pixels(&d.join("input.png")));
    // The file's camera (yfov 0.5 rad at distance 2) shows the quad larger than the frame:
    // every pixel is the quad.
    assert_eq!(covered(&d.join("input.png")), 0, "the quad fills the whole frame");
    // --no-file-lights keeps the camera (same coverage) and changes the light.
    let o = render(&d, &["q.gltf"], "rig.png", &["--no-file-lights"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(pixels(&d.join("rig.png")), pixels(&d.join("input.png")));
    // --no-file-camera frames the quad from the front and above: it no longer fills the
    // frame, and the lights stay the file's (the same quad colour at the centre).
    let o = render(&d, &["q.gltf"], "framed.png", &["--no-file-camera"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let n = covered(&d.join("framed.png"));
    assert!(n > 64 * 64 / 4 && n < 64 * 64, "{n}");
    let centre = |p: &str| *pixels(&d.join(p)).get_pixel(32, 32);
    assert_eq!(centre("framed.png"), centre("input.png"));
    // --camera needs INPUT's cameras.
    let o = render(&d, &["--mesh", "q.gltf"], "x.png", &["--camera", "front"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn camera_picks_one_of_the_files_cameras_by_name_or_index() {
    let d = tempdir("pick");
    fs::write(d.join("q.gltf"), quad(&[SUN], &[FRONT, SIDE])).unwrap();
    for (out, pick) in [("name.png", "side"), ("index.png", "1")] {
        let o = render(&d, &["q.gltf"], out, &["--camera", pick]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(pixels(&d.join("name.png")), pixels(&d.join("index.png")));
    // The orthographic camera is 4 units tall at 64 pixels: the 2×2 quad covers 32×32
    // pixels exactly (its edges fall on pixel boundaries), wherever the eye is.
    assert_eq!(covered(&d.join("name.png")), 32 * 32);
    let o = render(&d, &["q.gltf"], "default.png", &[]);
    assert!(o.status.success());
    assert_eq!(covered(&d.join("default.png")), 0, "the first camera is the default");
    let o = render(&d, &["q.gltf"], "x.png", &["--camera", "top"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("'--camera'") && e.contains("0 'front'") && e.contains("1 'side'"), "{e}");
}

#[test]
fn orthographic_flag_covers_its_analytic_area_at_any_distance() {
    let d = tempdir("ortho");
    fs::write(d.join("q.gltf"), quad(&[SUN], &[FRONT])).unwrap();
    for (out, eye) in [("near.png", "0,0,3"), ("far.png", "0,0,800")] {
        let o = render(&d, &["q.gltf"], out, &["--orthographic", "8", "--eye", eye, "--target", "0,0,0"]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
        // 8 units over 64 pixels: the quad is 16×16 pixels.
        assert_eq!(covered(&d.join(out)), 16 * 16, "{out}");
    }
    let o = render(&d, &["q.gltf"], "x.png", &["--orthographic", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("'--orthographic'"), "{}", stderr(&o));
    let o = render(&d, &["q.gltf"], "x.png", &["--orthographic", "4", "--outline"]);
    assert_eq!(o.status.code(), Some(2), "outlines need a perspective camera");
}

#[test]
fn a_far_camera_sees_the_model_with_fitted_planes_or_warns() {
    let d = tempdir("far");
    fs::write(d.join("q.gltf"), quad(&[], &[])).unwrap();
    let scene = |far: &str| {
        format!(
            "[camera]\neye = [0, 0, 800]\ntarget = [0, 0, 0]\nfov = 1\n{far}\n\
             [[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\ncolor = [1, 1, 1]\n\
             [[object]]\nmesh = \"q.gltf\"\n"
        )
    };
    fs::write(d.join("fitted.toml"), scene("")).unwrap();
    fs::write(d.join("short.toml"), scene("far = 100")).unwrap();
    let o = render(&d, &["fitted.toml"], "fitted.png", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    // fov 1° at 800 units: the view is 2·800·tan 0.5° = 13.96 units tall; the quad is
    // 2/13.96 of 64 pixels ≈ 9.2 pixels on a side.
    let n = covered(&d.join("fitted.png"));
    let side = 2.0 / (2.0 * 800.0 * 0.5f64.to_radians().tan()) * 64.0;
    assert!(((n as f64).sqrt() - side).abs() <= 2.0, "{n} pixels, expected about {}", side * side);
    let o = render(&d, &["short.toml"], "short.png", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert_eq!(e.matches("warning").count(), 1, "one line: {e}");
    assert!(e.contains("no object is in the camera's view"), "{e}");
    let o = render(&d, &["short.toml"], "strict.png", &["--strict"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!d.join("strict.png").exists());
    // --eye far away from the command line: planes fitted again.
    let o = render(&d, &["short.toml"], "eye.png", &["--eye", "0,0,900"]);
    assert!(o.status.success() && !stderr(&o).contains("warning"), "{}", stderr(&o));
    assert!(covered(&d.join("eye.png")) > 0);
}

#[test]
fn frame_fits_the_bounding_sphere() {
    let d = tempdir("frame");
    fs::write(d.join("q.gltf"), quad(&[SUN], &[FRONT])).unwrap();
    let o = render(&d, &["q.gltf"], "framed.png", &["--eye", "0,0,500", "--frame"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The sphere of radius √2 fills the 0.5 rad field of view with a 5% margin: the quad's
    // side is 2 / (2·d·tan 0.25) of the frame at d = √2·1.05 / sin 0.25.
    let dist = 2f64.sqrt() * 1.05 / 0.25f64.sin();
    let side = 2.0 / (2.0 * dist * 0.25f64.tan()) * 64.0;
    let n = covered(&d.join("framed.png")) as f64;
    assert!((n.sqrt() - side).abs() <= 1.5, "{n} pixels, expected about {}", side * side);
}

#[test]
fn a_light_that_reaches_nothing_warns_and_fails_under_strict() {
    let d = tempdir("light");
    // A spot at z = 2 pointing away from the quad (its node's −z turned to +z).
    let away = (
        r#"{ "type": "spot", "intensity": 10, "spot": { "outerConeAngle": 0.3 } }"#,
        r#""translation": [0, 0, 2], "rotation": [0, 1, 0, 0]"#,
    );
    let short = (r#"{ "type": "point", "intensity": 10, "range": 1 }"#, r#""translation": [0, 0, 5]"#);
    fs::write(d.join("q.gltf"), quad(&[SUN, away, short], &[FRONT])).unwrap();
    let o = render(&d, &["q.gltf"], "q.png", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("light 1 (spot) reaches no object"), "{e}");
    assert!(e.contains("light 2 (point) reaches no object"), "{e}");
    assert_eq!(e.lines().count(), 2, "one line each: {e}");
    let o = render(&d, &["q.gltf"], "q.png", &["--strict"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn bad_camera_flags_are_refused_with_exit_2() {
    let d = tempdir("bad");
    for (args, needle) in [
        (&["--eye", "1,2"][..], "'--eye'"),
        (&["--eye", "1,2,nan"], "'--eye'"),
        (&["--fov", "200"], "'--fov'"),
        (&["--up", "0,0,1", "--eye", "0,0,5", "--target", "0,0,0"], "'--up'"),
        (&["--target", "0,0,5", "--eye", "0,0,5"], "'--eye'"),
        (&["--near", "-1"], "'--near'"),
        (&["--camera", "0"], "'--camera'"),
    ] {
        let o = render(&d, &["sphere"], "x.png", args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
}
