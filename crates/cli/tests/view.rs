//! `illume view` end to end: scripted sessions in a real window, whose screenshots must be
//! the images `illume render` writes with the same settings, byte for byte.
//!
//! The window needs a display (CI runs the tests under Xvfb, see `.ci/run`). Without one the
//! window tests fail when `CI=true` and are skipped, with a message, otherwise. Every run of
//! the viewer has a time limit, so a test can never hang.

use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Longest a viewer session may take (a debug build on a loaded two-core machine).
const TIMEOUT: Duration = Duration::from_secs(180);

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-view-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `illume ARGS` in `dir`, killing it after [`TIMEOUT`].
fn illume(args: &[&str], dir: &Path) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_illume"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    let start = Instant::now();
    loop {
        if child.try_wait().expect("waits").is_some() {
            return child.wait_with_output().expect("output");
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                let _ = e.read_to_string(&mut err);
            }
            panic!("illume {args:?} did not finish in {TIMEOUT:?}; stderr: {err}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Whether a window can be opened: fails loudly in CI, skips with a message elsewhere.
fn display() -> bool {
    let has =
        ["DISPLAY", "WAYLAND_DISPLAY"].iter().any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()));
    if !has {
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("no display: CI must run the viewer tests under Xvfb (see .ci/run)");
        }
        eprintln!("skipping: no DISPLAY for the viewer window (run under `xvfb-run -a` to include it)");
    }
    has
}

fn rgb(path: &Path) -> image::RgbImage {
    image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).into_rgb8()
}

const SCENE: [&str; 4] = ["--mesh", "sphere", "--detail", "10"];

#[test]
fn scripted_session_screenshots_are_the_render_images() {
    if !display() {
        return;
    }
    let d = tempdir("script");
    fs::write(
        d.join("session.txt"),
        "# switch the shading model, screenshot each\n\
         shading flat\nscreenshot flat.png\n\
         shading gouraud\nscreenshot gouraud.png\n\
         shading phong\nscreenshot phong.png\n\
         orbit 60 20\nscreenshot orbit.png\n\
         quit\n",
    )
    .unwrap();
    let size = ["--width", "120", "--height", "90", "--samples", "4"];
    let mut args = vec!["view", "--script", "session.txt"];
    args.extend_from_slice(&SCENE);
    args.extend_from_slice(&size);
    let o = illume(&args, &d);
    assert!(o.status.success(), "{}", stderr(&o));

    let mut shots = Vec::new();
    for model in ["flat", "gouraud", "phong"] {
        let shot = rgb(&d.join(format!("{model}.png")));
        assert_eq!(shot.dimensions(), (120, 90), "the image area has the size asked for");
        let out = format!("{model}-render.png");
        let mut args = vec!["render", "--quiet", "--shading", model, "--out", &out];
        args.extend_from_slice(&SCENE);
        args.extend_from_slice(&size);
        let r = illume(&args, &d);
        assert!(r.status.success(), "{}", stderr(&r));
        let reference = rgb(&d.join(&out));
        assert!(shot == reference, "{model}: the screenshot differs from illume render's image");
        shots.push(shot);
    }
    let differ =
        |a: &image::RgbImage, b: &image::RgbImage| a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        assert!(differ(&shots[i], &shots[j]) > 100, "shading models {i} and {j} look the same");
    }
    // Orbiting turns the sphere: a changed image, still a lit sphere on the background.
    let orbit = rgb(&d.join("orbit.png"));
    assert!(differ(&orbit, &shots[2]) > 100, "orbit did not move the camera");
    assert!(orbit.pixels().any(|p| p[0] > 120));
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn exposure_and_tone_curve_in_the_viewer_are_those_of_render() {
    if !display() {
        return;
    }
    let d = tempdir("display");
    fs::write(
        d.join("session.txt"),
        "exposure 1.5\ntonemap aces\nscreenshot aces.png\nexposure 0\ntonemap none\nscreenshot plain.png\n",
    )
    .unwrap();
    let size = ["--width", "64", "--height", "48", "--samples", "1"];
    let mut args = vec!["view", "--script", "session.txt", "--exposure", "-2", "--tonemap", "reinhard"];
    args.extend_from_slice(&SCENE);
    args.extend_from_slice(&size);
    let o = illume(&args, &d);
    assert!(o.status.success(), "{}", stderr(&o));
    for (shot, flags) in [
        ("aces.png", &["--exposure", "1.5", "--tonemap", "aces"]),
        ("plain.png", &["--exposure", "0", "--tonemap", "none"]),
    ] {
        let mut args = vec!["render", "--quiet", "--out", "r.png"];
        args.extend_from_slice(flags);
        args.extend_from_slice(&SCENE);
        args.extend_from_slice(&size);
        let r = illume(&args, &d);
        assert!(r.status.success(), "{}", stderr(&r));
        assert!(rgb(&d.join(shot)) == rgb(&d.join("r.png")), "{shot}: differs from illume render {flags:?}");
    }
    assert!(rgb(&d.join("aces.png")) != rgb(&d.join("plain.png")));
    // The starting display step from the flags: a screenshot right away.
    let mut args = vec!["view", "--screenshot", "start.png", "--exposure", "-2", "--tonemap", "reinhard"];
    args.extend_from_slice(&SCENE);
    args.extend_from_slice(&size);
    assert!(illume(&args, &d).status.success());
    let mut args = vec!["render", "--quiet", "--out", "r.png", "--exposure", "-2", "--tonemap", "reinhard"];
    args.extend_from_slice(&SCENE);
    args.extend_from_slice(&size);
    assert!(illume(&args, &d).status.success());
    assert!(rgb(&d.join("start.png")) == rgb(&d.join("r.png")));
}

#[test]
fn screenshot_after_frames_is_the_render_image() {
    if !display() {
        return;
    }
    let d = tempdir("frames");
    let flags = ["--width", "96", "--height", "64", "--samples", "1", "--terms", "diffuse,specular"];
    let mut args = vec!["view", "--screenshot", "shot.png", "--frames", "3"];
    args.extend_from_slice(&SCENE);
    args.extend_from_slice(&flags);
    let o = illume(&args, &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut args = vec!["render", "--quiet", "--out", "render.png"];
    args.extend_from_slice(&SCENE);
    args.extend_from_slice(&flags);
    assert!(illume(&args, &d).status.success());
    assert!(rgb(&d.join("shot.png")) == rgb(&d.join("render.png")));
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_light_that_does_not_exist_is_a_script_error() {
    if !display() {
        return;
    }
    let d = tempdir("nolight");
    fs::write(d.join("s.txt"), "light 1 off\nlight 9 off\nscreenshot never.png\n").unwrap();
    let mut args = vec!["view", "--script", "s.txt", "--width", "64", "--height", "48"];
    args.extend_from_slice(&SCENE);
    let o = illume(&args, &d);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("s.txt:2") && stderr(&o).contains("light 9"), "{}", stderr(&o));
    assert!(!d.join("never.png").exists());
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_scripts_and_flags_fail_before_any_window() {
    // No display needed: these are rejected before the window opens.
    let d = tempdir("bad");
    fs::write(d.join("s.txt"), "shading flat\n\nshading glossy\n").unwrap();
    let o = illume(&["view", "--script", "s.txt"], &d);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("s.txt:3"), "{}", stderr(&o));
    let o = illume(&["view", "--script", "missing.txt"], &d);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing.txt"), "{}", stderr(&o));
    let o = illume(&["view", "--screenshot", "shot.jpg"], &d);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--screenshot"), "{}", stderr(&o));
    let o = illume(&["view", "--mesh", "nosuch.obj", "--screenshot", "s.png"], &d);
    assert_eq!(o.status.code(), Some(2));
    let o = illume(&["view", "--frames", "2"], &d);
    assert_eq!(o.status.code(), Some(2), "--frames needs --screenshot");
    fs::remove_dir_all(&d).unwrap();
}

/// A one-triangle OBJ file facing the camera, its corner at `x`.
fn triangle_obj(x: f32) -> String {
    format!("v -1 -1 0\nv {x} -1 0\nv 0 1 0\nf 1 2 3\n")
}

/// Replaces `path` at once (as editors do), so the viewer never reads it half-written.
fn replace(path: &Path, text: &str) {
    let tmp = path.with_extension("tmp");
    fs::write(&tmp, text).unwrap();
    fs::rename(&tmp, path).unwrap();
}

/// Waits (with the time limit) until `path` exists.
fn wait_for_file(path: &Path) {
    let start = Instant::now();
    while !path.exists() {
        assert!(start.elapsed() < TIMEOUT, "{} never appeared", path.display());
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn an_edited_mesh_is_reloaded_and_a_bad_edit_keeps_the_last_good_one() {
    if !display() {
        return;
    }
    let d = tempdir("reload");
    fs::write(d.join("m.obj"), triangle_obj(1.0)).unwrap();
    fs::write(d.join("s.txt"), "screenshot a.png\nreload\nscreenshot b.png\nreload\nscreenshot c.png\n")
        .unwrap();
    let dir = d.clone();
    let session = std::thread::spawn(move || {
        illume(&["view", "m.obj", "--width", "64", "--height", "48", "--script", "s.txt"], &dir)
    });
    wait_for_file(&d.join("a.png"));
    // A different triangle (the mesh is framed, so change its shape, not only its size).
    replace(&d.join("m.obj"), &triangle_obj(2.5));
    wait_for_file(&d.join("b.png"));
    replace(&d.join("m.obj"), "v 0 0 0\nf 1 2 3\n");
    let o = session.join().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let (a, b, c) = (rgb(&d.join("a.png")), rgb(&d.join("b.png")), rgb(&d.join("c.png")));
    assert!(a != b, "the edit was not reloaded");
    assert!(b == c, "a bad edit must keep the last good scene");
    // b is what illume render draws from the edited file.
    fs::write(d.join("m.obj"), triangle_obj(2.5)).unwrap();
    let r = illume(&["render", "--quiet", "m.obj", "--width", "64", "--height", "48", "--out", "r.png"], &d);
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(b == rgb(&d.join("r.png")));
    fs::remove_dir_all(&d).unwrap();
}
