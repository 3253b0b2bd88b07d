//! Files and flags from strangers, end to end: what a file names is confined to its folder
//! and read within its declared size; outputs cannot be hijacked or half-written; the
//! checks cannot pass a broken image; closed pipes and odd flag values end cleanly.

use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-hostile-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs illume in `dir`, killing it if it has not finished after `limit`: a load that
/// blocks or reads without end fails the test instead of hanging it.
fn illume_within(args: &[&str], dir: &Path, limit: Duration) -> (Output, Duration) {
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_illume"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("illume {args:?} did not finish within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let elapsed = start.elapsed();
    let mut out = Vec::new();
    let mut err = Vec::new();
    child.stdout.take().unwrap().read_to_end(&mut out).unwrap();
    child.stderr.take().unwrap().read_to_end(&mut err).unwrap();
    let status = child.wait().unwrap();
    (Output { status, stdout: out, stderr: err }, elapsed)
}

fn illume(args: &[&str], dir: &Path) -> Output {
    illume_within(args, dir, Duration::from_secs(120)).0
}

/// A glTF with one triangle whose one buffer (44 bytes: 3 positions, 3 u16 indices) is at
/// `uri`, declared `length` bytes long.
fn gltf_with_buffer(uri: &str, length: u64) -> String {
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
 "nodes": [{{"mesh": 0}}],
 "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}],
 "accessors": [
  {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
  {{"bufferView": 1, "componentType": 5125, "count": 1, "type": "SCALAR"}}],
 "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 8}}],
 "buffers": [{{"byteLength": {length}, "uri": "{uri}"}}]}}"#
    )
}

#[test]
fn buffers_outside_the_folder_devices_and_fifos_are_refused_at_once() {
    let d = tempdir("buffers");
    let passwd = fs::read_to_string("/etc/passwd").unwrap_or_default();
    let mut cases = vec![
        ("zero.gltf", gltf_with_buffer("/dev/zero", 8_000_000_000)),
        ("passwd.gltf", gltf_with_buffer("/etc/passwd", 44)),
        ("up.gltf", gltf_with_buffer("../../../../../../../../etc/passwd", 44)),
        ("link.gltf", gltf_with_buffer("zero-link.bin", 8_000_000_000)),
    ];
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink("/dev/zero", d.join("zero-link.bin")).unwrap();
        assert!(Command::new("mkfifo").arg(d.join("pipe.bin")).status().unwrap().success());
        cases.push(("fifo.gltf", gltf_with_buffer("pipe.bin", 44)));
    }
    for (name, text) in cases {
        fs::write(d.join(name), text).unwrap();
        let (o, took) =
            illume_within(&["render", "--quiet", name, "--out", "x.png"], &d, Duration::from_secs(10));
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert!(e.contains(name) && e.contains("'buffers[0]'"), "{name}: {e}");
        // No byte of the named file: not one of /etc/passwd's words shows.
        for word in
            passwd.split(|c: char| !c.is_ascii_alphanumeric()).filter(|w| w.len() >= 4 && *w != "passwd")
        {
            assert!(!e.contains(word), "{name}: the message shows '{word}' of /etc/passwd: {e}");
        }
        assert!(took < Duration::from_secs(5), "{name} took {took:?}");
        assert!(!d.join("x.png").exists());
    }
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn allow_outside_lifts_the_folder_rule_only() {
    let d = tempdir("allow");
    let model = d.join("model");
    fs::create_dir_all(&model).unwrap();
    // 3 positions (0,0,0) (1,0,0) (0,1,0), drawn without indices.
    let mut bin = Vec::new();
    for p in [[0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.]] {
        for c in p {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    bin.extend_from_slice(&[0; 8]);
    fs::write(d.join("shared.bin"), &bin).unwrap();
    let text = gltf_with_buffer("../shared.bin", 44).replace(r#""indices": 1"#, r#""mode": 4"#);
    fs::write(model.join("m.gltf"), text).unwrap();
    let o = illume(&["render", "--quiet", "model/m.gltf", "--width", "32", "--height", "24"], &d);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--allow-outside"), "the message says how: {}", stderr(&o));
    let o = illume(
        &["render", "--quiet", "--allow-outside", "model/m.gltf", "--width", "32", "--height", "24"],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // Devices stay refused with the flag.
    fs::write(model.join("z.gltf"), gltf_with_buffer("/dev/zero", 44)).unwrap();
    let (o, _) =
        illume_within(&["render", "--quiet", "--allow-outside", "model/z.gltf"], &d, Duration::from_secs(10));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("a device"), "{}", stderr(&o));
    fs::remove_dir_all(&d).unwrap();
}

/// The temporary files (`.NAME.XXXXXX.tmp`) in `dir`.
fn temporaries(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.') && n.ends_with(".tmp"))
        .collect()
}

const SMALL: [&str; 7] = ["render", "--quiet", "--mesh", "cube", "--width", "48", "--height"];

#[cfg(unix)]
#[test]
fn a_planted_link_cannot_redirect_the_output() {
    let d = tempdir("plant");
    fs::write(d.join("victim"), b"precious").unwrap();
    // The old temporary name was `.x.png.PID.tmp`: plant it for the next few thousand PIDs.
    let me = std::process::id();
    for pid in me..me + 3000 {
        std::os::unix::fs::symlink("victim", d.join(format!(".x.png.{pid}.tmp"))).unwrap();
    }
    let mut args = SMALL.to_vec();
    args.extend(["36", "--out", "x.png"]);
    let o = illume(&args, &d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(fs::read(d.join("victim")).unwrap(), b"precious");
    assert!(fs::symlink_metadata(d.join("x.png")).unwrap().file_type().is_file());
    // A link at --out is refused; with --force the link itself is replaced.
    std::os::unix::fs::symlink("victim", d.join("y.png")).unwrap();
    let mut args = SMALL.to_vec();
    args.extend(["36", "--out", "y.png"]);
    let o = illume(&args, &d);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("'--out'") && stderr(&o).contains("symbolic link"), "{}", stderr(&o));
    args.push("--force");
    let o = illume(&args, &d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(fs::read(d.join("victim")).unwrap(), b"precious");
    assert!(fs::symlink_metadata(d.join("y.png")).unwrap().file_type().is_file());
    // A FIFO at --out: refused at once, not opened.
    assert!(Command::new("mkfifo").arg(d.join("f.png")).status().unwrap().success());
    let mut args = SMALL.to_vec();
    args.extend(["36", "--out", "f.png"]);
    let (o, _) = illume_within(&args, &d, Duration::from_secs(20));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_failed_run_leaves_every_old_output_as_it_was() {
    let d = tempdir("aov");
    fs::write(d.join("main.png"), b"old image").unwrap();
    fs::create_dir(d.join("main.normal.png")).unwrap();
    let mut args = SMALL.to_vec();
    args.extend(["36", "--aov", "normal", "--out", "main.png"]);
    let o = illume(&args, &d);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("'--aov'") && stderr(&o).contains("main.normal.png"), "{}", stderr(&o));
    assert_eq!(fs::read(d.join("main.png")).unwrap(), b"old image");
    assert!(temporaries(&d).is_empty(), "{:?}", temporaries(&d));
    fs::remove_dir_all(&d).unwrap();
}

#[cfg(unix)]
#[test]
fn outputs_keep_their_mode_and_long_names_work() {
    use std::os::unix::fs::PermissionsExt;
    let d = tempdir("mode");
    fs::write(d.join("m.png"), b"old").unwrap();
    fs::set_permissions(d.join("m.png"), fs::Permissions::from_mode(0o640)).unwrap();
    let mut args = SMALL.to_vec();
    args.extend(["36", "--out", "m.png", "--aov", "depth"]);
    let o = illume(&args, &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let mode = |p: &str| fs::metadata(d.join(p)).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode("m.png"), 0o640, "an existing output keeps its mode");
    // A new output gets what any new file gets here (0666 less the umask), not 0600.
    fs::write(d.join("probe"), b"").unwrap();
    assert_eq!(mode("m.depth.png"), mode("probe"));
    // The longest name most file systems allow.
    let long = format!("{}.png", "n".repeat(250));
    assert_eq!(long.len(), 254);
    let mut args = SMALL.to_vec();
    args.extend(["36", "--out", &long]);
    let o = illume(&args, &d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(image::open(d.join(&long)).is_ok());
    // A temporary file left by a killed run (over a minute old) is removed by the next one.
    let stale = d.join(".m.png.abcdef.tmp");
    fs::write(&stale, b"left over").unwrap();
    let f = fs::File::options().write(true).open(&stale).unwrap();
    f.set_modified(std::time::SystemTime::now() - Duration::from_secs(3600)).unwrap();
    drop(f);
    let mut args = SMALL.to_vec();
    args.extend(["36", "--out", "m.png"]);
    assert!(illume(&args, &d).status.success());
    assert!(temporaries(&d).is_empty(), "{:?}", temporaries(&d));
    fs::remove_dir_all(&d).unwrap();
}

#[cfg(unix)]
#[test]
fn an_interrupted_run_leaves_no_temporary_file_and_no_output() {
    let d = tempdir("signal");
    for signal in ["-INT", "-TERM"] {
        // The image is staged first, then the per-term images render: stop it in between.
        let mut child = Command::new(env!("CARGO_BIN_EXE_illume"))
            .args(["render", "--quiet", "--mesh", "sphere", "--detail", "400", "--width", "1600"])
            .args(["--height", "1200", "--samples", "4", "--aov", "normal,depth,ambient,diffuse"])
            .args(["--out", "s.png"])
            .current_dir(&d)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let start = Instant::now();
        while temporaries(&d).is_empty() {
            if let Some(status) = child.try_wait().unwrap() {
                panic!("finished ({status}) before a temporary file was seen");
            }
            assert!(start.elapsed() < Duration::from_secs(300), "no temporary file appeared");
            std::thread::sleep(Duration::from_millis(2));
        }
        let pid = child.id().to_string();
        assert!(Command::new("kill").args([signal, &pid]).status().unwrap().success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "{signal}: {status}");
        assert!(temporaries(&d).is_empty(), "{signal}: {:?}", temporaries(&d));
        assert!(!d.join("s.png").exists(), "{signal}: nothing is renamed into place");
    }
    fs::remove_dir_all(&d).unwrap();
}

/// Every value of the EXR at `path`.
fn exr_values(path: &Path) -> Vec<f32> {
    image::open(path).unwrap().into_rgb32f().into_raw()
}

#[test]
fn extreme_but_accepted_values_give_only_finite_pixels() {
    let d = tempdir("extreme");
    // Everything at its largest accepted value: every colour 1e6, every intensity 1e9, a
    // point light right at the surface, every reflection and shading model.
    let mut scene = String::from(
        "ambient = 1e6\n[render]\nwidth = 48\nheight = 36\nsamples = 4\nbackground = 1e6\n\
         [camera]\neye = [0, 0.5, 4]\ntarget = [0, 0, 0]\nfov = 50\n",
    );
    for (kind, extra) in [
        ("directional", "direction = [0, -1, -1]"),
        ("point", "position = [0, 0.5, 0.5]"),
        ("point", "position = [0, 0, 1]\nattenuation = { type = \"inverse-square\" }"),
        ("spot", "position = [0, 2, 0]\ndirection = [0, -1, 0]\nangle = 60"),
    ] {
        scene += &format!("[[light]]\ntype = \"{kind}\"\ncolor = 1e6\nintensity = 1e9\n{extra}\n");
    }
    let models = ["phong", "gooch", "toon", "mirror", "glossy", "refract"];
    let shadings = ["flat", "gouraud", "phong"];
    for (i, model) in models.iter().enumerate() {
        let x = i as f32 - 2.5;
        scene += &format!(
            "[[object]]\nmesh = \"sphere\"\nshading = \"{}\"\ntransform = {{ translate = [{x}, 0, 0], scale = 0.5 }}\n\
             material = {{ model = \"{model}\", color = 1e6, specular = 1e6, shininess = 0 }}\n",
            shadings[i % 3]
        );
    }
    fs::write(d.join("s.toml"), &scene).unwrap();
    for extra in [&[][..], &["--background", "environment"], &["--opacity", "0.5"]] {
        let mut args = vec!["render", "--quiet", "s.toml", "--out", "s.exr"];
        args.extend_from_slice(extra);
        let o = illume(&args, &d);
        assert!(o.status.success(), "{extra:?}: {}", stderr(&o));
        let v = exr_values(&d.join("s.exr"));
        assert!(v.iter().all(|x| x.is_finite()), "{extra:?}: a pixel is not finite");
        assert!(v.iter().any(|&x| x > 1e12), "{extra:?}: the lights are that bright");
    }
    // Beyond the limits: refused with the key.
    for (from, to, key) in [
        ("ambient = 1e6", "ambient = 3e38", "'ambient'"),
        ("intensity = 1e9", "intensity = 3e38", "'light[0].intensity'"),
    ] {
        fs::write(d.join("big.toml"), scene.replacen(from, to, 1)).unwrap();
        let o = illume(&["render", "--quiet", "big.toml", "--out", "b.exr"], &d);
        assert_eq!(o.status.code(), Some(2), "{to}: {}", stderr(&o));
        assert!(stderr(&o).contains(key), "{to}: {}", stderr(&o));
    }
    fs::remove_dir_all(&d).unwrap();
}

/// Writes a 16×8 float EXR whose pixel (3, 2) is `bad` and the rest 0.5.
fn write_exr(path: &Path, bad: f32) {
    let img = image::Rgb32FImage::from_fn(16, 8, |x, y| {
        image::Rgb(if (x, y) == (3, 2) { [bad, 0.5, 0.5] } else { [0.5; 3] })
    });
    image::DynamicImage::ImageRgb32F(img).save(path).unwrap();
}

#[test]
fn diff_fails_every_threshold_on_nan_or_infinity() {
    let d = tempdir("nan");
    write_exr(&d.join("half.exr"), 0.5);
    write_exr(&d.join("nan.exr"), f32::NAN);
    write_exr(&d.join("inf.exr"), f32::INFINITY);
    for (a, b) in
        [("half.exr", "nan.exr"), ("nan.exr", "half.exr"), ("half.exr", "inf.exr"), ("nan.exr", "nan.exr")]
    {
        for threshold in [["--max-error", "0.01"], ["--min-psnr", "40"], ["--min-ssim", "0.99"]] {
            let o = illume(&["diff", a, b, threshold[0], threshold[1]], &d);
            let e = stderr(&o);
            assert_eq!(o.status.code(), Some(1), "{a} {b} {threshold:?}: {e}");
            assert!(e.contains("NaN or infinite") && e.contains("(3, 2)"), "{a} {b}: {e}");
        }
        let out = String::from_utf8_lossy(&illume(&["diff", a, b], &d).stdout).into_owned();
        assert!(out.contains("not finite  1 pixels") && !out.contains("(identical)"), "{out}");
    }
    // The heat map shows it (white) and is written.
    let o = illume(&["diff", "half.exr", "nan.exr", "--out", "heat.png"], &d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let heat = image::open(d.join("heat.png")).unwrap().into_rgb8();
    assert_eq!(heat.get_pixel(3, 2).0, [255, 255, 255]);
    assert_eq!(heat.get_pixel(0, 0).0, [0, 0, 0]);
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn closed_pipes_and_full_disks_end_cleanly() {
    let d = tempdir("pipe");
    write_exr(&d.join("a.exr"), 0.25);
    write_exr(&d.join("b.exr"), 0.75);
    // `| true`: the reader is gone before anything is written.
    for args in [&["diff", "a.exr", "b.exr"][..], &["diff", "a.exr", "b.exr", "--max-error", "0.1"]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_illume"))
            .args(args)
            .current_dir(&d)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let e = stderr(&o);
        assert!(matches!(o.status.code(), Some(0 | 1)), "{args:?}: {:?} {e}", o.status);
        assert!(!e.contains("panicked"), "{args:?}: {e}");
    }
    // A closed stderr: the exit code still tells (2: the file is missing), no panic.
    let mut child = Command::new(env!("CARGO_BIN_EXE_illume"))
        .args(["diff", "a.exr", "missing.exr", "--max-error", "0.1"])
        .current_dir(&d)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    assert_eq!(child.wait_with_output().unwrap().status.code(), Some(2));
    // A closed stderr under a run that warns (a missing .mtl) and reports what it wrote:
    // the messages are dropped, the run succeeds.
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/corpus/missing-mtl.obj");
    fs::copy(corpus, d.join("m.obj")).unwrap();
    // Its stderr is a pipe whose reader is gone before the run starts: every write fails
    // (EPIPE), with no race.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = Command::new(env!("CARGO_BIN_EXE_illume"))
        .args(["render", "m.obj", "--width", "16", "--height", "12", "--out", "m.png"])
        .current_dir(&d)
        .stderr(writer)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    assert!(d.join("m.png").is_file());
    #[cfg(target_os = "linux")]
    {
        let full = fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_illume"))
            .args([
                "bench",
                "--json",
                "--mesh",
                "cube",
                "--shading",
                "flat",
                "--width",
                "32",
                "--height",
                "24",
            ])
            .args(["--frames", "1", "--warmup", "0"])
            .stdout(full)
            .output()
            .unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{e}");
        assert!(e.contains("cannot write to standard output") && !e.contains("panicked"), "{e}");
    }
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn thread_counts_are_bounded_and_negative_values_reach_their_checks() {
    let d = tempdir("flags");
    let cores = std::thread::available_parallelism().unwrap().get();
    let too_many = (4 * cores + 1).to_string();
    for (args, needle) in [
        (vec!["--threads", "100000"], "'--threads': must be at most"),
        (vec!["--threads", &too_many], "'--threads': must be at most"),
        (vec!["--background", "-1"], "'--background'"),
        (vec!["--background", "-1,0,0"], "'--background'"),
        (vec!["--outline", "--outline-color", "-1,0,0"], "'--outline-color'"),
        (vec!["--reflection", "gooch", "--gooch", "-1,0,0,0"], "'--gooch'"),
        (vec!["--width", "-5"], "--width"),
    ] {
        let mut all = SMALL.to_vec();
        all.extend(["36", "--out", "t.png"]);
        all.extend(args.iter().copied());
        let o = illume(&all, &d);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains(needle) && !e.contains("unexpected argument"), "{args:?}: {e}");
    }
    let mut all = SMALL.to_vec();
    let most = (4 * cores).to_string();
    all.extend(["36", "--out", "t.png", "--threads", &most]);
    assert!(illume(&all, &d).status.success());
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn tiny_huge_and_invisible_scenes_are_told() {
    let d = tempdir("scale");
    // Without a camera, a scene a millionth of a unit across is framed and drawn.
    let tiny =
        "[render]\nwidth = 48\nheight = 36\n[[object]]\nmesh = \"sphere\"\ntransform = { scale = 1e-6 }\n";
    fs::write(d.join("tiny.toml"), tiny).unwrap();
    let o = illume(&["render", "--quiet", "tiny.toml", "--out", "tiny.png"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    let img = image::open(d.join("tiny.png")).unwrap().into_rgb8();
    let corner = *img.get_pixel(0, 0);
    assert!(img.pixels().any(|p| *p != corner), "the sphere is drawn");
    // A camera looking away: drawn, but said.
    let away = "[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 10]\n[render]\nwidth = 48\nheight = 36\n\
                [[object]]\nmesh = \"sphere\"\n";
    fs::write(d.join("away.toml"), away).unwrap();
    let o = illume(&["render", "--quiet", "away.toml", "--out", "away.png"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("warning: no object is in the camera's view") && e.contains("far 100)"), "{e}");
    // Coordinates too large to frame: an input error naming the file.
    fs::write(d.join("huge.obj"), "v -3e19 0 0\nv 3e19 0 0\nv 0 3e19 0\nf 1 2 3\n").unwrap();
    let o = illume(&["render", "--quiet", "huge.obj", "--out", "huge.png"], &d);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("huge.obj") && stderr(&o).contains("cannot be framed"), "{}", stderr(&o));
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_required_extension_illume_does_not_read_is_one_line_and_exit_2() {
    let d = tempdir("required");
    let json = r#"{"asset":{"version":"2.0"},"extensionsUsed":["KHR_mesh_quantization","EXT_meshopt_compression"],
        "extensionsRequired":["KHR_mesh_quantization","EXT_meshopt_compression"],"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
        "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"accessors":[{"componentType":5126,"count":3,"type":"VEC3"}]}"#;
    fs::write(d.join("meshopt.gltf"), json).unwrap();
    let (o, _) =
        illume_within(&["render", "--quiet", "meshopt.gltf", "--out", "x.png"], &d, Duration::from_secs(10));
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(e.contains("meshopt.gltf") && e.contains("EXT_meshopt_compression"), "{e}");
    assert!(e.contains("'extensionsRequired[1]'"), "the one illume does not read: {e}");
    assert!(!d.join("x.png").exists(), "nothing written");
}
