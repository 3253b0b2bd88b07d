//! The `illume` binary end to end: defaults, flags, exit codes, bad input, determinism.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn illume(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illume")).args(args).current_dir(dir).output().expect("runs")
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-cli-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn render_with_no_arguments_writes_the_showcase() {
    let d = tempdir("default");
    let o = illume(&["render", "--quiet"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(d.join("render.png")).unwrap();
    assert_eq!((img.width(), img.height()), (960, 720));
    // Not a blank image: the teapot's red dominates somewhere.
    let rgb = img.into_rgb8();
    assert!(rgb.pixels().any(|p| p[0] > 150 && p[1] < 90));
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn flags_change_the_image_and_threads_do_not() {
    let d = tempdir("flags");
    let run = |extra: &[&str], out: &str| {
        let mut args = vec!["render", "--quiet", "--width", "120", "--height", "90", "--out", out];
        args.extend_from_slice(extra);
        let o = illume(&args, &d);
        assert!(o.status.success(), "{:?}: {}", extra, stderr(&o));
        fs::read(d.join(out)).unwrap()
    };
    let one = run(&["--threads", "1"], "t1.png");
    let two = run(&["--threads", "2"], "t2.png");
    let four = run(&["--threads", "4"], "t4.png");
    assert!(one == two && one == four, "thread count changed the image");
    let flat = run(&["--shading", "flat"], "flat.png");
    let gouraud = run(&["--shading", "gouraud"], "gouraud.png");
    assert!(flat != one && gouraud != one && flat != gouraud);
    let spec = run(&["--terms", "specular", "--specular", "blinn-phong", "--shininess", "10"], "s.png");
    assert!(spec != one);
    let lin = run(&["--encoding", "linear"], "lin.png");
    assert!(lin != one);
    let sixteen = run(&["--bit-depth", "16"], "16.png");
    assert_eq!(image::load_from_memory(&sixteen).unwrap().color(), image::ColorType::Rgb16);
    run(&["--mesh", "torus", "--samples", "1"], "torus.png");
    run(&["--mesh", "sphere", "--detail", "8", "--normals", "average", "--weld"], "sphere.png");
    run(&[], "x.exr");
    let exr = image::open(d.join("x.exr")).unwrap();
    assert_eq!(exr.color(), image::ColorType::Rgb32F);
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn environment_flags_render_and_change_the_image() {
    let d = tempdir("env");
    let run = |extra: &[&str], out: &str| {
        let mut args =
            vec!["render", "--quiet", "--width", "64", "--height", "48", "--samples", "1", "--out", out];
        args.extend_from_slice(extra);
        let o = illume(&args, &d);
        assert!(o.status.success(), "{:?}: {}", extra, stderr(&o));
        fs::read(d.join(out)).unwrap()
    };
    let env = ["--environment", "procedural", "--environment-size", "16"];
    let plain = run(&env, "plain.png");
    let mirror = run(&[&env[..], &["--reflection", "mirror"]].concat(), "mirror.png");
    let glossy = run(&[&env[..], &["--reflection", "glossy", "--glossiness", "0.3"]].concat(), "g.png");
    let sharp = run(&[&env[..], &["--reflection", "glossy", "--glossiness", "0.9"]].concat(), "s.png");
    let refract =
        run(&[&env[..], &["--reflection", "refract", "--eta", "0.75", "--fresnel"]].concat(), "r.png");
    let sky = run(&[&env[..], &["--background", "environment"]].concat(), "sky.png");
    let grey = run(&["--background", "#808080"], "grey.png");
    let glass = run(
        &[&env[..], &["--reflection", "refract", "--opacity", "0.5", "--dispersion", "0.05"]].concat(),
        "glass.png",
    );
    let all = [&plain, &mirror, &glossy, &sharp, &refract, &sky, &grey, &glass];
    for (i, a) in all.iter().enumerate() {
        for b in &all[i + 1..] {
            assert!(a != b, "two different flag sets gave the same image");
        }
    }
    // A cross image as the environment.
    image::RgbImage::from_fn(16, 12, |x, y| image::Rgb([(x * 15) as u8, (y * 20) as u8, 128]))
        .save(d.join("cross.png"))
        .unwrap();
    run(&["--environment", "cross.png", "--reflection", "mirror", "--background", "environment"], "c.png");
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn obj_files_render() {
    let d = tempdir("obj");
    fs::write(d.join("quad.obj"), "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n").unwrap();
    let o = illume(
        &["render", "-q", "--mesh", "quad.obj", "--width", "64", "--height", "64", "--out", "q.png"],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(d.join("q.png").exists());
    fs::remove_dir_all(&d).unwrap();
}

/// Runs a command that must fail with exit code 2, mention `needle`, and leave the
/// existing output file untouched.
fn refused(d: &Path, args: &[&str], needle: &str) {
    let out = d.join("keep.png");
    fs::write(&out, b"previous contents").unwrap();
    let mut all = vec!["render", "--quiet", "--out", "keep.png"];
    all.extend_from_slice(args);
    let o = illume(&all, d);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: expected '{needle}' in: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(fs::read(&out).unwrap(), b"previous contents", "{args:?} overwrote the output");
}

#[test]
fn shadows_flag_makes_every_light_cast_shadows() {
    let d = tempdir("shadows");
    let run = |extra: &[&str], out: &str| {
        let mut args =
            vec!["render", "-q", "--mesh", "teapot", "--width", "96", "--height", "72", "--out", out];
        args.extend_from_slice(extra);
        let o = illume(&args, &d);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        image::open(d.join(out)).unwrap().into_rgb8()
    };
    let plain = run(&[], "plain.png");
    let shadowed = run(&["--shadows", "--shadow-map-size", "512", "--shadow-softness", "0"], "shadowed.png");
    // The teapot shadows itself (its spout and handle, its lid's rim): darker, never lighter.
    let mut darker = 0;
    for (a, b) in plain.pixels().zip(shadowed.pixels()) {
        assert!((0..3).all(|c| b[c] <= a[c]), "a shadow only takes light away");
        darker += (a != b) as u32;
    }
    assert!(darker > 20, "{darker} pixels in shadow");
}

#[test]
fn bad_input_is_refused_with_exit_code_2() {
    let d = tempdir("bad");
    fs::write(d.join("garbage.obj"), [0xff, 0xfe, 0x00, 0x13, 0x37, b'\n', b'f', b' ', b'x']).unwrap();
    fs::write(d.join("nan.obj"), "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n").unwrap();
    fs::write(d.join("range.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    fs::write(d.join("empty.obj"), "# nothing\n").unwrap();
    refused(&d, &["--mesh", "missing.obj"], "missing.obj");
    refused(&d, &["--mesh", "garbage.obj"], "garbage.obj");
    refused(&d, &["--mesh", "nan.obj"], "nan.obj:3");
    refused(&d, &["--mesh", "range.obj"], "range.obj:4");
    refused(&d, &["--mesh", "empty.obj"], "empty.obj");
    refused(&d, &["--mesh", "no-such-builtin"], "--mesh");
    refused(&d, &["--width", "0"], "--width");
    refused(&d, &["--width", "16384", "--height", "16384", "--samples", "4"], "GiB");
    refused(&d, &["--width", "16384", "--samples", "16"], "32768");
    refused(&d, &["--height", "99999"], "--height");
    refused(&d, &["--samples", "3"], "--samples");
    refused(&d, &["--shininess", "-1"], "--shininess");
    refused(&d, &["--shininess", "NaN"], "--shininess");
    refused(&d, &["--threads", "0"], "--threads");
    refused(&d, &["--bit-depth", "12"], "--bit-depth");
    refused(&d, &["--crease-angle", "200"], "--crease-angle");
    refused(&d, &["--shading", "wireframe"], "wireframe");
    refused(&d, &["--no-such-flag"], "--no-such-flag");
    refused(&d, &["--environment", "missing.hdr"], "missing.hdr");
    fs::write(d.join("junk.exr"), b"not an image").unwrap();
    refused(&d, &["--environment", "junk.exr"], "junk.exr");
    refused(&d, &["--environment", "procedural", "--environment-size", "0"], "--environment-size");
    refused(&d, &["--background", "purple"], "--background");
    refused(&d, &["--background", "#12345"], "--background");
    refused(&d, &["--background", "1,2"], "--background");
    refused(&d, &["--glossiness", "1.5"], "--glossiness");
    refused(&d, &["--opacity", "-0.1"], "--opacity");
    refused(&d, &["--ior", "0"], "--ior");
    refused(&d, &["--eta", "-1"], "--eta");
    refused(&d, &["--ior", "1.5", "--eta", "0.7"], "--eta");
    refused(&d, &["--dispersion", "2", "--ior", "1.5"], "--dispersion");
    refused(&d, &["--shadows", "--shadow-map-size", "8"], "--shadow-map-size");
    refused(&d, &["--shadows", "--shadow-softness", "-1"], "--shadow-softness");
    refused(&d, &["--mesh", "sphere", "--shadow-softness", "2"], "--shadows");
    // The llvmpipe comparison checks its reference and its flags before rendering anything.
    for (args, needle) in [
        (&["bench", "--vs-llvmpipe", "no-such-glref"][..], "no-such-glref"),
        (&["bench", "--vs-llvmpipe", "garbage.obj", "--rounds", "0"][..], "--rounds"),
    ] {
        let o = illume(args, &d);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
    // A bad output name is refused before rendering.
    let o = illume(&["render", "-q", "--out", "x.jpg"], &d);
    assert_eq!(o.status.code(), Some(2));
    let o = illume(&["render", "-q", "--out", "no/such/dir/x.png"], &d);
    assert_eq!(o.status.code(), Some(2));
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn help_documents_flags_and_exit_codes() {
    let d = tempdir("help");
    let o = illume(&["render", "--help"], &d);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    for flag in [
        "--out",
        "--width",
        "--height",
        "--mesh",
        "--shading",
        "--reflection",
        "--specular",
        "--shininess",
        "--terms",
        "--samples",
        "--encoding",
        "--threads",
        "--quiet",
        "--environment",
        "--background",
        "--glossiness",
        "--ior",
        "--eta",
        "--opacity",
        "Exit codes",
    ] {
        assert!(text.contains(flag), "help lacks {flag}");
    }
    let o = illume(&["--help"], &d);
    assert!(o.status.success());
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn simd_picks_the_pixel_loops_and_not_the_image() {
    let d = tempdir("simd");
    let run = |simd: &str, out: &str| {
        illume(
            &[
                "render",
                "--quiet",
                "--width",
                "120",
                "--height",
                "90",
                "--shading",
                "phong",
                "--simd",
                simd,
                "--out",
                out,
            ],
            &d,
        )
    };
    let o = run("portable", "portable.png");
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run("auto", "auto.png");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(fs::read(d.join("portable.png")).unwrap() == fs::read(d.join("auto.png")).unwrap());
    let o = run("avx2", "avx2.png");
    if o.status.success() {
        assert!(fs::read(d.join("portable.png")).unwrap() == fs::read(d.join("avx2.png")).unwrap());
    } else {
        // A CPU without AVX2: a usage error that names the flag, and no image.
        assert_eq!(o.status.code(), Some(2));
        assert!(stderr(&o).contains("--simd"), "{}", stderr(&o));
        assert!(!d.join("avx2.png").exists());
    }
    // A name that is no instruction set is refused by the parser (exit code 2).
    let o = run("sse9", "bad.png");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--simd"), "{}", stderr(&o));
    fs::remove_dir_all(&d).unwrap();
}
