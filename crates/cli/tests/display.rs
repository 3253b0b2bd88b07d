//! The display step end to end: glTF light units, `--exposure`, `--tonemap`, the scene
//! file's `[render]` keys, and OpenEXR left linear unless asked. Expected pixels come from
//! the formulas (docs/scene-format.md), not from the renderer.

use base64::Engine as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn illume(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illume")).args(args).current_dir(dir).output().expect("runs")
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-display-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A glTF: a white non-metal (base colour 1, metallic 0, roughness 1) 2×2 quad in z = 0
/// facing +z, a directional light of `lux` lux travelling along −z (the node's −z), and a
/// perspective camera at z = 2 looking down −z at it.
fn lit_quad(lux: f32) -> String {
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
    format!(
        r#"{{
  "asset": {{ "version": "2.0" }},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{ "KHR_lights_punctual": {{ "lights": [ {{ "type": "directional", "intensity": {lux} }} ] }} }},
  "scene": 0,
  "scenes": [ {{ "nodes": [0, 1, 2] }} ],
  "nodes": [
    {{ "mesh": 0 }},
    {{ "extensions": {{ "KHR_lights_punctual": {{ "light": 0 }} }} }},
    {{ "camera": 0, "translation": [0, 0, 2] }}
  ],
  "cameras": [ {{ "type": "perspective", "perspective": {{ "yfov": 0.5, "znear": 0.1, "zfar": 10 }} }} ],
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
        len = bin.len()
    )
}

/// The quad's linear colour head on under `lux` lux: S = lux/π; the material maps to
/// M_a = M_d = 1, M_s = 0.04, p = 0 (roughness 1), and a glTF with lights gets S_ambient =
/// 0.1: M_a·0.1 + M_d·S·(n·l = 1) + M_s·S·1.
fn quad_value(lux: f32) -> f32 {
    0.1 + (1.0 + 0.04) * lux / std::f32::consts::PI
}

fn centre16(path: &Path) -> [u16; 3] {
    let img = image::open(path).unwrap().into_rgb16();
    img.get_pixel(img.width() / 2, img.height() / 2).0
}

fn centre_f32(path: &Path) -> [f32; 3] {
    let img = image::open(path).unwrap().into_rgb32f();
    img.get_pixel(img.width() / 2, img.height() / 2).0
}

const SMALL: [&str; 7] = ["-q", "--width", "32", "--height", "32", "--samples", "1"];

fn render(d: &Path, input: &str, out: &str, extra: &[&str]) -> Output {
    let mut args = vec!["render", input];
    args.extend_from_slice(&SMALL);
    args.extend_from_slice(&["--out", out]);
    args.extend_from_slice(extra);
    illume(&args, d)
}

#[test]
fn one_lux_on_a_white_lambertian_quad_is_one_over_pi() {
    let d = tempdir("lux");
    fs::write(d.join("q.gltf"), lit_quad(1.0)).unwrap();
    let o =
        render(&d, "q.gltf", "q.png", &["--tonemap", "none", "--encoding", "linear", "--bit-depth", "16"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let want = (quad_value(1.0) * 65535.0 + 0.5) as u16;
    for c in centre16(&d.join("q.png")) {
        assert!(c.abs_diff(want) <= 2, "{c} vs {want} (0.1 + 1.04/π)");
    }
}

#[test]
fn exposure_and_each_operator_follow_their_formulas() {
    let d = tempdir("ops");
    // 10 lux: linear 0.1 + 10.4/π ≈ 3.41, far beyond the display's 1.
    fs::write(d.join("q.gltf"), lit_quad(10.0)).unwrap();
    let v = quad_value(10.0);
    let lin = ["--encoding", "linear", "--bit-depth", "16"];
    let expect = |out: &str, want: f32| {
        let want = (want * 65535.0 + 0.5) as u16;
        for c in centre16(&d.join(out)) {
            assert!(c.abs_diff(want) <= 3, "{out}: {c} vs {want}");
        }
    };
    // The lecture's default: clamped to white.
    let o = render(&d, "q.gltf", "none.png", &lin);
    assert!(o.status.success(), "{}", stderr(&o));
    expect("none.png", 1.0);
    // −2 EV: a quarter, still a clamp.
    let o = render(&d, "q.gltf", "ev.png", &[&lin[..], &["--exposure", "-2"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    expect("ev.png", v / 4.0);
    // Reinhard at +1 EV: 2v / (1 + 2v).
    let o =
        render(&d, "q.gltf", "r.png", &[&lin[..], &["--exposure", "1", "--tonemap", "reinhard"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    expect("r.png", 2.0 * v / (1.0 + 2.0 * v));
    // Khronos PBR Neutral of a grey: offset 0.04, peak p = v − 0.04 ≥ 0.76, compressed to
    // 1 − 0.0576 / (p − 0.52); the desaturation leaves a grey grey.
    let o = render(&d, "q.gltf", "k.png", &[&lin[..], &["--tonemap", "khronos-neutral"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    expect("k.png", 1.0 - 0.0576 / (v - 0.04 - 0.52));
    // Every operator keeps a grey grey and below white.
    for op in ["aces", "agx"] {
        let out = format!("{op}.png");
        let o = render(&d, "q.gltf", &out, &[&lin[..], &["--tonemap", op]].concat());
        assert!(o.status.success(), "{}", stderr(&o));
        let c = centre16(&d.join(&out));
        assert!(c[0] < 65535 && c[0] > 30000, "{op}: {c:?}");
        assert!(c[0].abs_diff(c[1]) <= 64 && c[1].abs_diff(c[2]) <= 64, "{op}: {c:?}");
    }
}

#[test]
fn exr_stays_linear_unless_asked() {
    let d = tempdir("exr");
    fs::write(d.join("q.gltf"), lit_quad(10.0)).unwrap();
    let v = quad_value(10.0);
    let flags = ["--exposure", "1", "--tonemap", "reinhard"];
    let o = render(&d, "q.gltf", "a.exr", &flags);
    assert!(o.status.success(), "{}", stderr(&o));
    for c in centre_f32(&d.join("a.exr")) {
        assert!((c - v).abs() < 1e-3 * v, "{c} vs {v}: EXR is the linear render");
    }
    let o = render(&d, "q.gltf", "b.exr", &[&flags[..], &["--tonemap-exr"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let want = 2.0 * v / (1.0 + 2.0 * v);
    for c in centre_f32(&d.join("b.exr")) {
        assert!((c - want).abs() < 1e-3, "{c} vs {want}");
    }
}

#[test]
fn the_scene_files_render_keys_apply_and_flags_override_them() {
    let d = tempdir("file");
    fs::write(d.join("q.gltf"), lit_quad(10.0)).unwrap();
    fs::write(
        d.join("s.toml"),
        "[render]\nexposure = 1\ntonemap = \"reinhard\"\nencoding = \"linear\"\nbit_depth = 16\n\n\
         [[object]]\nmesh = \"q.gltf\"\n",
    )
    .unwrap();
    let plain = render(&d, "s.toml", "plain.png", &["--tonemap", "none", "--exposure", "0"]);
    assert!(plain.status.success(), "{}", stderr(&plain));
    let mapped = render(&d, "s.toml", "mapped.png", &[]);
    assert!(mapped.status.success(), "{}", stderr(&mapped));
    let plain = image::open(d.join("plain.png")).unwrap().into_rgb16();
    let mapped = image::open(d.join("mapped.png")).unwrap().into_rgb16();
    // Wherever the plain render is not clamped, the file's step is Reinhard of 2×.
    let mut checked = 0;
    for (p, m) in plain.pixels().zip(mapped.pixels()) {
        for (&a, &b) in p.0.iter().zip(m.0.iter()) {
            if a < 65535 {
                let x = 2.0 * a as f32 / 65535.0;
                let want = x / (1.0 + x) * 65535.0;
                assert!((b as f32 - want).abs() <= 2.0, "{a} → {b}, want {want}");
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "{checked} channels checked");
}

#[test]
fn bad_display_values_are_refused_with_exit_2() {
    let d = tempdir("bad");
    for (flags, key) in [
        (&["--exposure", "100"][..], "--exposure"),
        (&["--exposure", "nan"][..], "--exposure"),
        (&["--tonemap", "filmic"][..], "filmic"),
    ] {
        let mut args = vec!["render", "--mesh", "cube", "-q", "--out", "x.png"];
        args.extend_from_slice(flags);
        let o = illume(&args, &d);
        assert_eq!(o.status.code(), Some(2), "{flags:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(key), "{flags:?}: {}", stderr(&o));
        assert!(!d.join("x.png").exists());
    }
}
