//! `illume bench --vs-llvmpipe GLREF`: illume against Mesa's llvmpipe, side by side.
//!
//! The reference is `glref` (`shared/peers/glref`: OSMesa, llvmpipe, the lecture's lighting
//! in GLSL). Two scenes, each in flat, Gouraud and Phong shading at the bench's size (1920×1080
//! by default):
//!
//! - `teapot`: the standard scene of `illume bench` (70k-triangle teapot framed to cover 20%
//!   of the frame, a directional and a point light, Blinn-Phong);
//! - `relief`: a generated height field of 69,192 triangles (a 187 × 187 grid of bumps) under
//!   the same lights, framed the same way: about 6 pixels per triangle, the small-triangle case.
//!
//! Each scene is written as an OBJ (world-space positions and normals) and glref gets the
//! same camera (with illume's near and far set to glref's fixed 0.1 and 100), lights,
//! ambient, material, background and shading (Gouraud: unclamped vertex colours, clamped per
//! fragment, as illume does). Both images are compared once (PSNR and differing pixels of
//! the 8-bit linear values, which is what glref writes); then `--rounds` rounds time every
//! case through both renderers in alternating order (glref first in even rounds), each run
//! `--warmup` (glref: 3) untimed frames and `--frames` timed ones, with the same number of
//! threads (`--threads`, default 2; `LP_NUM_THREADS` for llvmpipe). glref times clear, draw
//! and `glFinish`, without the readback; illume's time is likewise the clear and the draw,
//! and the resolve into an image (the readback's counterpart) is timed beside it and given
//! in its own columns. The table gives, per case, the median over the rounds of each
//! renderer's per-run median, and their ratio; the range is that of the per-round ratios.

use crate::args::BenchArgs;
use crate::bench::{bench_scene, frame, median, teapot};
use crate::pool::with_threads;
use crate::scene_args::flag_names;
use crate::Failure;
use illume_lighting::{Light, Rgb};
use illume_raster::compare::compare;
use illume_raster::{render_into, render_samples_into, Canvas, Image, RenderSettings};
use illume_scene::{InputError, Mesh, Scene, ShadingModel};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// glref's projection: `gluPerspective(fov, W/H, 0.1, 100)`.
const GLREF_NEAR: f32 = 0.1;
const GLREF_FAR: f32 = 100.0;

/// Vertices per side of the generated relief: 2·186² = 69,192 triangles.
const RELIEF_SIDE: usize = 187;

/// One case: a scene in one shading model, and the glref command line that renders it.
struct Case {
    mesh: &'static str,
    shading: ShadingModel,
    scene: Scene,
    glref: Vec<String>,
}

/// Runs the comparison.
pub fn run(a: &BenchArgs, glref: &Path) -> Result<(), Failure> {
    if a.frames == 0 {
        return Err(InputError::at_key("--frames", "must be at least 1").into());
    }
    if a.rounds == 0 {
        return Err(InputError::at_key("--rounds", "must be at least 1").into());
    }
    if !glref.is_file() {
        return Err(InputError::at_key(
            "--vs-llvmpipe",
            format!("{}: no such file (build it with scripts/vs-llvmpipe.sh)", glref.display()),
        )
        .into());
    }
    let threads = a.image.threads.unwrap_or(2);
    if threads == 0 {
        return Err(InputError::at_key("--threads", "must be at least 1").into());
    }
    let settings = crate::scene_args::render_settings(&a.image, &a.scene, &Scene::default())?;
    let settings = RenderSettings { samples: 1, ..settings };
    let dir = std::env::temp_dir().join(format!("illume-vs-llvmpipe-{}", std::process::id()));
    std::fs::create_dir_all(&dir)
        .map_err(|e| Failure::Other(format!("cannot create {}: {e}", dir.display())))?;
    let result = compare_and_time(a, glref, &dir, threads, &settings);
    let _ = std::fs::remove_dir_all(&dir);
    result
}

fn compare_and_time(
    a: &BenchArgs,
    glref: &Path,
    dir: &Path,
    threads: usize,
    settings: &RenderSettings,
) -> Result<(), Failure> {
    let mut cases = vec![];
    for (name, mesh) in [("teapot", teapot(70_000)), ("relief", relief(RELIEF_SIDE))] {
        let mut scene = bench_scene(name, mesh, 2);
        frame(&mut scene, settings, Some(threads))?;
        if let Some(c) = &mut scene.camera {
            c.near = GLREF_NEAR;
            c.far = GLREF_FAR;
        }
        let obj = dir.join(format!("{name}.obj"));
        write_obj(&scene, &obj)?;
        for shading in ShadingModel::ALL {
            let mut sc = scene.clone();
            sc.objects.iter_mut().for_each(|o| o.shading = shading);
            let glref = glref_args(&sc, settings, &obj, shading)?;
            cases.push(Case { mesh: name, shading, scene: sc, glref });
        }
    }

    outln!(
        "illume vs llvmpipe (glref), {}×{}, {threads} threads each, illume's pixel loops on {}",
        settings.width,
        settings.height,
        illume_raster::simd::Simd::current().name()
    )?;
    outln!()?;
    outln!("| mesh | triangles | shading | PSNR (dB) | differing pixels |")?;
    outln!("|---|---:|---|---:|---:|")?;
    for c in &cases {
        let ppm = dir.join(format!("{}-{}.ppm", c.mesh, c.shading.name()));
        let mut args = c.glref.clone();
        args.extend(["--out".into(), ppm.display().to_string()]);
        run_glref(glref, &args, threads)?;
        let reference = read_ppm(&ppm)?;
        let ours = quantized(&render_once(&c.scene, settings, threads)?);
        let d = compare(&ours, &reference)
            .map_err(|e| Failure::Other(format!("{}: glref wrote another size: {e}", ppm.display())))?;
        outln!(
            "| {} | {} | {} | {:.1} | {} ({:.3}%) |",
            c.mesh,
            triangles(&c.scene),
            c.shading.name(),
            d.psnr,
            d.differing_pixels,
            100.0 * d.differing_pixels as f64 / (ours.width as f64 * ours.height as f64)
        )?;
    }

    // Interleaved timing: per case and round, one run of each (alternating which goes first).
    let mut ours = vec![vec![]; cases.len()];
    let mut theirs = vec![vec![]; cases.len()];
    for round in 0..a.rounds {
        for (i, c) in cases.iter().enumerate() {
            let mut args = c.glref.clone();
            args.extend(["--frames".into(), a.frames.to_string()]);
            for first in [round % 2 == 0, round % 2 == 1] {
                if first {
                    theirs[i].push(glref_median(glref, &args, threads)?);
                } else {
                    ours[i].push(illume_median(&c.scene, settings, threads, a.warmup, a.frames)?);
                }
            }
            let (o, t) = (ours[i].last().expect("timed"), theirs[i].last().expect("timed"));
            say!(
                "round {}/{}: {} {}: illume {:.2} ms ({:.2} ms with the resolve), llvmpipe {t:.2} ms",
                round + 1,
                a.rounds,
                c.mesh,
                c.shading.name(),
                o.draw,
                o.frame,
            );
        }
    }
    outln!()?;
    outln!(
        "| mesh | shading | illume ms | llvmpipe ms | illume / llvmpipe | per-round range | llvmpipe / illume | illume ms with resolve | ratio with resolve |"
    )?;
    outln!("|---|---|---:|---:|---:|---:|---:|---:|---:|")?;
    for (i, c) in cases.iter().enumerate() {
        let o = median(ours[i].iter().map(|t: &Timing| t.draw).collect());
        let of = median(ours[i].iter().map(|t: &Timing| t.frame).collect());
        let t = median(theirs[i].clone());
        let ratios: Vec<f64> = ours[i].iter().zip(&theirs[i]).map(|(o, t)| o.draw / t).collect();
        let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ratios.iter().copied().fold(0.0, f64::max);
        outln!(
            "| {} | {} | {o:.2} | {t:.2} | {:.2} | {lo:.2}–{hi:.2} | {:.1}× | {of:.2} | {:.2} |",
            c.mesh,
            c.shading.name(),
            o / t,
            t / o,
            of / t
        )?;
    }
    outln!()?;
    outln!(
        "{} rounds; each run {} untimed + {} timed frames (glref: 3 + {}); medians of the per-run medians; illume ms and the ratio and range: clear and draw, the work glref times (clear, draw, glFinish; no readback); with resolve: also the copy of the samples into the image",
        a.rounds,
        a.warmup,
        a.frames,
        a.frames
    )?;
    Ok(())
}

fn triangles(scene: &Scene) -> usize {
    scene.objects.iter().map(|o| o.mesh.triangle_count()).sum()
}

/// A relief of `side × side` vertices over [−1, 1]², facing +z: overlapping bumps of a few
/// grid cells and a gentle swell, so that triangles are small and their normals vary.
pub fn relief(side: usize) -> Mesh {
    let n = side.max(2);
    let at = |i: usize| i as f32 / (n - 1) as f32 * 2.0 - 1.0;
    let mut positions = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (at(i), at(j));
            let bumps = (x * 23.0).sin() * (y * 19.0).cos() * 0.025 + ((x + y) * 9.0).sin() * 0.04;
            positions.push(glam::Vec3::new(x, y, bumps + 0.15 * (1.0 - x * x) * (1.0 - y * y)));
        }
    }
    let mut indices = Vec::with_capacity(2 * (n - 1) * (n - 1));
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let v = |i: usize, j: usize| (j * n + i) as u32;
            // Counter-clockwise seen from +z.
            indices.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
            indices.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    illume_scene::normals::ensure_normals(Mesh {
        positions,
        normals: None,
        uvs: None,
        uvs1: None,
        colors: None,
        tangents: None,
        indices,
    })
}

/// Writes the scene's objects as one OBJ in world space (positions and unit normals).
fn write_obj(scene: &Scene, path: &Path) -> Result<(), Failure> {
    let mut s = String::new();
    let mut base = 1usize;
    for o in &scene.objects {
        let normals = o.mesh.normals.as_deref();
        for (i, &p) in o.mesh.positions.iter().enumerate() {
            let p = o.transform.point(p);
            let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
            let n = normals.map_or(glam::Vec3::Z, |n| o.transform.normal(n[i]).normalize_or_zero());
            let _ = writeln!(s, "vn {} {} {}", n.x, n.y, n.z);
        }
        for t in &o.mesh.indices {
            let [a, b, c] = t.map(|i| i as usize + base);
            let _ = writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}");
        }
        base += o.mesh.positions.len();
    }
    let fail = |e: std::io::Error| Failure::Other(format!("cannot write {}: {e}", path.display()));
    let mut f = std::fs::File::create(path).map_err(fail)?;
    f.write_all(s.as_bytes()).map_err(fail)
}

fn v3(v: glam::Vec3) -> String {
    format!("{},{},{}", v.x, v.y, v.z)
}

fn rgb(c: Rgb) -> String {
    format!("{},{},{}", c.r, c.g, c.b)
}

/// glref's command line for `scene` (one object, directional and point lights).
fn glref_args(
    scene: &Scene,
    settings: &RenderSettings,
    obj: &Path,
    shading: ShadingModel,
) -> Result<Vec<String>, Failure> {
    let cam = scene.camera.expect("framed");
    let m = &scene.objects[0].material;
    let mut args: Vec<String> = [
        "--mesh",
        &obj.display().to_string(),
        "--width",
        &settings.width.to_string(),
        "--height",
        &settings.height.to_string(),
        "--eye",
        &v3(cam.eye),
        "--target",
        &v3(cam.target),
        "--up",
        &v3(cam.up),
        "--fov",
        &cam.fov_y_deg.to_string(),
        "--bg",
        &rgb(settings.background),
        "--ambient",
        &rgb(scene.ambient),
        "--ka",
        &rgb(m.ambient),
        "--kd",
        &rgb(m.diffuse),
        "--ks",
        &rgb(m.specular),
        "--shininess",
        &m.shininess.to_string(),
        "--model",
        "blinn",
        "--normals",
        "file",
        "--gouraud-clamp",
        "fragment",
        "--shade",
        match shading {
            ShadingModel::Flat => "flat",
            ShadingModel::Gouraud => "gouraud",
            ShadingModel::Phong => "phong",
        },
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for l in &scene.lights {
        let spec = match l {
            Light::Directional(d) => format!("directional:{}:{}", v3(d.direction()), rgb(d.color)),
            Light::Point(p) => format!("point:{}:{}", v3(p.position), rgb(p.color)),
            _ => return Err(Failure::Other("glref takes directional and point lights here".into())),
        };
        args.extend(["--light".into(), spec]);
    }
    Ok(args)
}

fn run_glref(glref: &Path, args: &[String], threads: usize) -> Result<String, Failure> {
    let out = Command::new(glref)
        .args(args)
        .env("LP_NUM_THREADS", threads.to_string())
        .output()
        .map_err(|e| Failure::Other(format!("cannot run {}: {e}", glref.display())))?;
    if !out.status.success() {
        return Err(Failure::Other(format!(
            "{} failed ({}): {}",
            glref.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// One glref timing run: its `median_ms`.
fn glref_median(glref: &Path, args: &[String], threads: usize) -> Result<f64, Failure> {
    let out = run_glref(glref, args, threads)?;
    out.split_whitespace()
        .skip_while(|w| *w != "median_ms:")
        .nth(1)
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| Failure::Other(format!("no median_ms in glref's output: {}", out.trim())))
}

fn render_once(scene: &Scene, settings: &RenderSettings, threads: usize) -> Result<Image, Failure> {
    with_threads(Some(threads), || {
        let mut fb = Canvas::new();
        let mut image = Image { width: 0, height: 0, pixels: Vec::new() };
        render_into(scene, settings, &mut fb, &mut image).map(|()| image)
    })?
    .map_err(|e| flag_names(e).into())
}

/// One illume timing run, after `warmup` frames: the median over the timed frames of the
/// clear and draw (what glref times: clear, draw, `glFinish`), and of the whole frame with
/// the resolve into an image (the counterpart of a readback, which glref does not time).
fn illume_median(
    scene: &Scene,
    settings: &RenderSettings,
    threads: usize,
    warmup: u32,
    frames: u32,
) -> Result<Timing, Failure> {
    with_threads(Some(threads), || {
        let mut fb = Canvas::new();
        let mut image = Image { width: 0, height: 0, pixels: Vec::new() };
        for _ in 0..warmup {
            render_into(scene, settings, &mut fb, &mut image)?;
        }
        let mut draws = Vec::with_capacity(frames as usize);
        let mut wholes = Vec::with_capacity(frames as usize);
        for _ in 0..frames {
            let t0 = Instant::now();
            render_samples_into(scene, settings, &mut fb, None)?;
            let t1 = Instant::now();
            fb.framebuffer().resolve_into(settings.grid(), &mut image);
            std::hint::black_box(&image);
            let t2 = Instant::now();
            draws.push((t1 - t0).as_secs_f64() * 1e3);
            wholes.push((t2 - t0).as_secs_f64() * 1e3);
        }
        Ok::<_, InputError>(Timing { draw: median(draws), frame: median(wholes) })
    })?
    .map_err(|e| flag_names(e).into())
}

/// One illume timing run's medians, ms.
#[derive(Clone, Copy)]
struct Timing {
    /// Clear and draw: the work glref's timing covers.
    draw: f64,
    /// Clear, draw and the resolve into an image.
    frame: f64,
}

/// The image as glref stores it: `round(255·clamp(x, 0, 1))` per linear channel, / 255.
fn quantized(img: &Image) -> Image {
    let q = |x: f32| (255.0 * x.clamp(0.0, 1.0)).round() / 255.0;
    Image {
        width: img.width,
        height: img.height,
        pixels: img.pixels.iter().map(|c| Rgb::new(q(c.r), q(c.g), q(c.b))).collect(),
    }
}

/// Reads glref's binary PPM (P6, maxval 255) as values / 255.
fn read_ppm(path: &PathBuf) -> Result<Image, Failure> {
    let bytes =
        std::fs::read(path).map_err(|e| Failure::Other(format!("cannot read {}: {e}", path.display())))?;
    let bad = || Failure::Other(format!("{}: not a binary PPM with maxval 255", path.display()));
    // Header: "P6", width, height, maxval, separated by whitespace, then one whitespace byte.
    let mut fields = vec![];
    let mut at = 0;
    while fields.len() < 4 {
        while at < bytes.len() && bytes[at].is_ascii_whitespace() {
            at += 1;
        }
        let start = at;
        while at < bytes.len() && !bytes[at].is_ascii_whitespace() {
            at += 1;
        }
        if start == at {
            return Err(bad());
        }
        fields.push(String::from_utf8_lossy(&bytes[start..at]).into_owned());
    }
    let num = |s: &str| s.parse::<u32>().map_err(|_| bad());
    let (w, h) = (num(&fields[1])?, num(&fields[2])?);
    if fields[0] != "P6" || num(&fields[3])? != 255 {
        return Err(bad());
    }
    let data = bytes.get(at + 1..).ok_or_else(bad)?;
    if data.len() < w as usize * h as usize * 3 {
        return Err(bad());
    }
    let pixels = data
        .chunks_exact(3)
        .take(w as usize * h as usize)
        .map(|p| Rgb::new(p[0] as f32 / 255.0, p[1] as f32 / 255.0, p[2] as f32 / 255.0))
        .collect();
    Ok(Image { width: w, height: h, pixels })
}
