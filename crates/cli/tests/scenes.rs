//! `illume render INPUT`: scene files, mesh files, flags over the file, and bad input that
//! must be refused with exit code 2, a message naming the file and line or key, and the
//! existing output left alone.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn illume(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illume")).args(args).current_dir(dir).output().expect("runs")
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-scenes-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn scene_files_render_with_their_render_settings_and_flags_override_them() {
    let d = tempdir("render");
    let scene = examples().join("lights.toml");
    let scene = scene.to_str().unwrap();
    // The file says 320×240, 8-bit sRGB.
    let o = illume(&["render", "-q", scene, "--samples", "1", "--out", "a.png"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let a = image::open(d.join("a.png")).unwrap();
    assert_eq!((a.width(), a.height()), (320, 240));
    // Flags win over the file.
    let o = illume(
        &[
            "render",
            "-q",
            scene,
            "--width",
            "64",
            "--height",
            "40",
            "--samples",
            "1",
            "--bit-depth",
            "16",
            "--out",
            "b.png",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let b = image::open(d.join("b.png")).unwrap();
    assert_eq!((b.width(), b.height(), b.color()), (64, 40, image::ColorType::Rgb16));
    // --shading overrides every object's shading model.
    let small = ["render", "-q", scene, "--width", "64", "--height", "40", "--samples", "1"];
    for (extra, out) in [(&["--shading", "flat"][..], "c.png"), (&[][..], "d.png")] {
        let o = illume(&[&small[..], extra, &["--out", out]].concat(), &d);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_ne!(fs::read(d.join("c.png")).unwrap(), fs::read(d.join("d.png")).unwrap());
    // A glTF renders with its own lights and camera; an OBJ with its materials.
    for (input, out) in [("assets/lit-floor.gltf", "g.png"), ("assets/boxes.obj", "o.png")] {
        let path = examples().join(input);
        let o = illume(
            &["render", "-q", path.to_str().unwrap(), "--width", "48", "--height", "36", "--out", out],
            &d,
        );
        assert!(o.status.success(), "{input}: {}", stderr(&o));
        assert!(d.join(out).exists());
    }
    fs::remove_dir_all(&d).unwrap();
}

/// Runs a command that must fail with exit code 2, mention every one of `needles`, and
/// leave the existing output file untouched.
fn refused(d: &Path, args: &[&str], needles: &[&str]) {
    let out = d.join("keep.png");
    fs::write(&out, b"existing").unwrap();
    let mut full = vec!["render", "-q", "--out", "keep.png"];
    full.extend_from_slice(args);
    let o = illume(&full, d);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    let err = stderr(&o);
    for n in needles {
        assert!(err.contains(n), "{args:?}: '{err}' lacks '{n}'");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(fs::read(&out).unwrap(), b"existing", "{args:?} touched the output");
}

#[test]
fn bad_scene_and_mesh_files_are_refused_with_exit_code_2() {
    let d = tempdir("bad");
    let w = |name: &str, text: &[u8]| fs::write(d.join(name), text).unwrap();
    w("typo.toml", b"[[object]]\nmesh = \"cube\"\nshadng = \"flat\"\n");
    refused(&d, &["typo.toml"], &["typo.toml:3:", "shadng"]);
    w("angle.toml", b"[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\nangle = 200\n[[object]]\nmesh = \"cube\"\n");
    refused(&d, &["angle.toml"], &["angle.toml:5:", "light[0].angle"]);
    w("huge.toml", b"[render]\nwidth = 16384\nheight = 16384\nsamples = 64\n[[object]]\nmesh = \"cube\"\n");
    refused(&d, &["huge.toml"], &["huge.toml", "render."]);
    // The flag that gives the absurd value is named instead.
    w("ok.toml", b"[[object]]\nmesh = \"cube\"\n");
    refused(&d, &["ok.toml", "--width", "0"], &["--width"]);
    w("missing.toml", b"[[object]]\nmesh = \"nowhere/bunny.obj\"\n");
    refused(&d, &["missing.toml"], &["missing.toml:2:", "no such file"]);
    w("fake.glb", b"{\"asset\": {\"version\": \"2.0\"}}");
    refused(&d, &["fake.glb"], &["fake.glb", "does not start with 'glTF'"]);
    w("empty.obj", b"# nothing\n");
    refused(&d, &["empty.obj"], &["empty.obj", "no faces"]);
    refused(&d, &["no-such-scene.toml"], &["no-such-scene.toml", "cannot read"]);
    refused(&d, &["hexagon"], &["hexagon", "neither a built-in mesh"]);
    refused(&d, &["ok.toml", "--mesh", "cube"], &["--mesh", "not both"]);
    fs::remove_dir_all(&d).unwrap();
}
