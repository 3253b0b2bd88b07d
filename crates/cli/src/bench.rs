//! `illume bench`: time the renderer on standard scenes or on the user's own mesh.
//!
//! Every case renders the same frame `--warmup` times untimed, then `--frames` times timed,
//! as a viewer would: [`illume_raster::render_into`] clears the framebuffer, draws and
//! resolves into an image, reusing both allocations (no encoding, no file). It reports the
//! median and the minimum time per frame, the median of the draw alone (clear and draw,
//! without the resolve into the image: the llvmpipe anchor excludes its readback likewise),
//! megapixels and megatriangles per second at the median, the fraction of the frame the mesh
//! covers, and the peak resident memory while the case ran (`VmHWM`, reset per case where
//! the kernel allows it).
//!
//! The standard scene follows the llvmpipe anchor of issue 6: one mesh covering about 20%
//! of the frame (the camera is moved until it does), one directional and one point light,
//! Blinn-Phong highlights, no supersampling.

use crate::args::{BenchArgs, BenchSuite};
use crate::pool::with_threads;
use crate::scene_args::{apply_overrides, flag_names, load_mesh};
use crate::Failure;
use illume_lighting::texture::{Maps, Sampler, Texture};
use illume_lighting::{Directional, Light, PhongIllumination, Point, Reflection, Rgb, Specular, Terms};
use illume_raster::{render_into, render_samples, render_samples_into, Canvas, Image, RenderSettings};
use illume_scene::builtin::{self, Detail};
use illume_scene::{Camera, InputError, Mesh, Named, Overrides, Scene, ShadingModel};
use std::fmt::Write as _;
use std::sync::Arc;
use std::time::Instant;

/// Fraction of the frame the standard scenes' mesh covers.
const TARGET_COVERAGE: f64 = 0.2;

/// Builds a group of cases (and their meshes) when it runs, so a big mesh is alive only
/// during its own cases.
type CaseMaker = Box<dyn Fn() -> Result<Vec<Case>, InputError>>;

/// One thing to time.
struct Case {
    /// What it measures, for the table.
    name: String,
    /// The mesh's name.
    mesh: String,
    scene: Scene,
    settings: RenderSettings,
    /// Worker threads; `None` is the global pool (one per core).
    threads: Option<usize>,
}

/// One case's result.
struct Timing {
    name: String,
    mesh: String,
    triangles: u64,
    width: u32,
    height: u32,
    threads: usize,
    coverage: f64,
    median_ms: f64,
    min_ms: f64,
    /// Median of the draw alone (clear and draw into the framebuffer, without the resolve
    /// into the image: llvmpipe's anchor excludes its readback the same way).
    draw_ms: f64,
    /// Processor time (all threads, user + system) per frame, averaged.
    cpu_ms: Option<f64>,
    peak_mib: Option<f64>,
}

/// Runs `illume bench`.
pub fn run(a: &BenchArgs) -> Result<(), Failure> {
    if let Some(glref) = &a.vs_llvmpipe {
        return crate::llvmpipe::run(a, glref);
    }
    if a.frames == 0 {
        return Err(InputError::at_key("--frames", "must be at least 1").into());
    }
    if let Some(flag) = crate::scene_args::camera_flag(&a.scene) {
        return Err(InputError::at_key(
            flag,
            "the bench places its own camera and lights (the mesh framed to cover 20% of the frame)",
        )
        .into());
    }
    // The bench builds its own scenes: no scene file gives render settings.
    let settings = crate::scene_args::render_settings(&a.image, &a.scene, &illume_scene::Scene::default())?;
    let threads = a.image.threads;
    if threads == Some(0) {
        return Err(InputError::at_key("--threads", "must be at least 1").into());
    }
    let cases: Vec<CaseMaker> = match &a.scene.mesh {
        Some(mesh) => {
            let mesh = mesh.clone();
            let args = a.scene.clone();
            vec![Box::new(move || {
                let m = load_mesh(&mesh, args.detail)?;
                let base = bench_scene(&mesh, m, 2);
                let shadings = match args.shading {
                    Some(_) => vec![None],
                    None => ShadingModel::ALL.iter().map(|&s| Some(s)).collect(),
                };
                let mut out = vec![];
                for s in shadings {
                    let mut scene = base.clone();
                    if let Some(s) = s {
                        set_shading(&mut scene, s);
                    }
                    apply_overrides(&mut scene, &args)?;
                    let name = scene.objects[0].shading.name().to_string();
                    out.push(Case { name, mesh: mesh.clone(), scene, settings, threads });
                }
                Ok(out)
            })]
        }
        None => standard_cases(a.suite, settings, threads),
    };

    let mut results = vec![];
    // The table goes to stdout row by row (`illume bench > file`), as each case is timed.
    let mut names = vec![];
    for make in cases {
        for mut case in make()? {
            if let Some(only) = &a.case {
                let chosen = match only.strip_prefix('=') {
                    Some(exact) => case.name == exact,
                    None => case.name.contains(only.as_str()),
                };
                if !chosen {
                    names.push(case.name);
                    continue;
                }
            }
            frame(&mut case.scene, &case.settings, case.threads)?;
            let t = time_case(&case, a.warmup, a.frames)?;
            if !a.json {
                if results.is_empty() {
                    say!("pixel loops: {} (--simd)", illume_raster::simd::Simd::current().name());
                    outln!("{}", header())?;
                }
                outln!("{}", row(&t))?;
            }
            results.push(t);
        }
    }
    if results.is_empty() {
        let only = a.case.as_deref().unwrap_or_default();
        return Err(InputError::at_key(
            "--case",
            match only.strip_prefix('=') {
                Some(exact) => format!("no case is named {exact:?}; the cases: {}", names.join("; ")),
                None => format!("no case's name contains {only:?}; the cases: {}", names.join("; ")),
            },
        )
        .into());
    }
    if a.json {
        crate::print_stdout(&format!("{}\n", json(&results, a.frames)))?;
    }
    Ok(())
}

/// The cases of a suite.
fn standard_cases(suite: BenchSuite, base: RenderSettings, threads: Option<usize>) -> Vec<CaseMaker> {
    let mut out: Vec<CaseMaker> = vec![];
    let hd = RenderSettings { width: 1920, height: 1080, samples: 1, ..base };
    if matches!(suite, BenchSuite::Standard | BenchSuite::All) {
        out.push(Box::new(move || {
            let scene = bench_scene("teapot", teapot(70_000), 2);
            let mut cases = vec![];
            for s in ShadingModel::ALL {
                let mut sc = scene.clone();
                set_shading(&mut sc, s);
                cases.push(Case {
                    name: s.name().into(),
                    mesh: "teapot".into(),
                    scene: sc,
                    settings: hd,
                    threads,
                });
            }
            let phong = |f: &dyn Fn(&mut Scene)| {
                let mut sc = scene.clone();
                set_shading(&mut sc, ShadingModel::Phong);
                f(&mut sc);
                sc
            };
            cases.push(Case {
                name: "phong 1280×720".into(),
                mesh: "teapot".into(),
                scene: phong(&|_| {}),
                settings: RenderSettings { width: 1280, height: 720, ..hd },
                threads,
            });
            cases.push(Case {
                name: "phong, Phong lobe".into(),
                mesh: "teapot".into(),
                scene: phong(&|s| set_specular(s, Specular::Phong)),
                settings: hd,
                threads,
            });
            // Every reflection model of the one list but Phong (timed above), with the
            // standard scene's Blinn-Phong highlights, as `--reflection NAME --specular
            // blinn-phong` would give them.
            for c in Reflection::choices().iter().filter(|c| !matches!(c.value, Reflection::Phong(_))) {
                let model = Overrides {
                    reflection: Some(c.value),
                    specular: Some(Specular::BlinnPhong),
                    ..Overrides::default()
                };
                let mut sc = phong(&|_| {});
                model.apply(&mut sc, &|key, m| InputError::at_key(format!("{key:?}"), m))?;
                cases.push(Case {
                    name: format!("phong, {}", c.name),
                    mesh: "teapot".into(),
                    scene: sc,
                    settings: hd,
                    threads,
                });
            }
            // Shadows at the default settings (2048 texels, softness 1): the key light
            // alone, then three lights (the key, the fill and one more point light, each
            // casting); against "phong" (the same lights unshadowed) and "phong, 3 lights".
            // A canvas keeps its maps from frame to frame of a still scene, so after the
            // warm-up these time the lookups; `--warmup 0 --frames 1` times a first frame,
            // maps drawn included.
            let shadowed = |s: &mut Scene, n: usize| {
                for l in s.lights.iter_mut().take(n) {
                    l.set_shadow(Some(illume_lighting::Shadow::default()));
                }
            };
            cases.push(Case {
                name: "phong, 1 shadowed light".into(),
                mesh: "teapot".into(),
                scene: phong(&|s| shadowed(s, 1)),
                settings: hd,
                threads,
            });
            cases.push(Case {
                name: "phong, 3 lights".into(),
                mesh: "teapot".into(),
                scene: phong(&|s| s.lights = lights(3)),
                settings: hd,
                threads,
            });
            cases.push(Case {
                name: "phong, 3 shadowed lights".into(),
                mesh: "teapot".into(),
                scene: phong(&|s| {
                    s.lights = lights(3);
                    shadowed(s, 3)
                }),
                settings: hd,
                threads,
            });
            cases.push(Case {
                name: "phong, 8 lights".into(),
                mesh: "teapot".into(),
                scene: phong(&|s| s.lights = lights(8)),
                settings: hd,
                threads,
            });
            Ok(cases)
        }));
    }
    if matches!(suite, BenchSuite::Threads | BenchSuite::All) {
        out.push(Box::new(move || {
            let scene = bench_scene("teapot", teapot(70_000), 2);
            let mut cases = vec![];
            for s in ShadingModel::ALL {
                for t in [1, 2] {
                    let mut sc = scene.clone();
                    set_shading(&mut sc, s);
                    cases.push(Case {
                        name: format!("{} ({t} thread{})", s.name(), if t == 1 { "" } else { "s" }),
                        mesh: "teapot".into(),
                        scene: sc,
                        settings: hd,
                        threads: Some(t),
                    });
                }
            }
            Ok(cases)
        }));
    }
    if matches!(suite, BenchSuite::Textures | BenchSuite::All) {
        out.push(Box::new(move || {
            let mesh = builtin::by_name("sphere", Detail::Triangles(1_000_000)).expect("built in");
            let plain = bench_scene("sphere", mesh, 2);
            let mut textured = plain.clone();
            let maps = Maps { base_color: Some(Arc::new(bench_texture(1024))), ..Maps::default() };
            for o in &mut textured.objects {
                o.maps = maps.clone();
            }
            let mut cases = vec![];
            for round in 1..=2 {
                for (what, scene) in [("untextured", &plain), ("textured", &textured)] {
                    cases.push(Case {
                        name: format!("phong, {what} ({round})"),
                        mesh: "sphere 1M".into(),
                        scene: scene.clone(),
                        settings: hd,
                        threads,
                    });
                }
            }
            Ok(cases)
        }));
    }
    if matches!(suite, BenchSuite::Scaling | BenchSuite::All) {
        let sizes = [(1280, 720), (1920, 1080), (3840, 2160)];
        for (name, tris) in [("teapot", 100_000u64), ("teapot", 1_000_000), ("sphere", 10_000_000)] {
            out.push(Box::new(move || {
                let mesh = builtin::by_name(name, Detail::Triangles(tris)).expect("built in");
                let scene = bench_scene(name, mesh, 2);
                Ok(sizes
                    .iter()
                    .map(|&(w, h)| Case {
                        name: format!("phong {w}×{h}"),
                        mesh: name.into(),
                        scene: scene.clone(),
                        settings: RenderSettings { width: w, height: h, ..hd },
                        threads,
                    })
                    .collect())
            }));
        }
    }
    out
}

/// A `size × size` texture for the textured cases: 16-texel checks over a colour gradient,
/// so that every mip level differs.
fn bench_texture(size: usize) -> Texture {
    let texels = (0..size * size)
        .map(|i| {
            let (x, y) = (i % size, i / size);
            let check = if (x / 16 + y / 16).is_multiple_of(2) { 1.0 } else { 0.4 };
            [check * x as f32 / size as f32, check * y as f32 / size as f32, check * 0.6, 1.0]
        })
        .collect();
    Texture::new(size, size, texels, Sampler::default()).expect("a valid texture")
}

pub(crate) fn teapot(triangles: u64) -> Mesh {
    builtin::by_name("teapot", Detail::Triangles(triangles)).expect("the teapot is built in")
}

/// `mesh` alone under `n` lights with Blinn-Phong highlights (the camera is set by [`frame`]).
pub(crate) fn bench_scene(name: &str, mesh: Mesh, n: usize) -> Scene {
    let mut scene = Scene::single(name, mesh);
    scene.lights = lights(n);
    set_specular(&mut scene, Specular::BlinnPhong);
    scene
}

/// `n` lights: the rig's directional key and point fill first, then more of each around.
fn lights(n: usize) -> Vec<Light> {
    let mut out = vec![
        Light::from(Directional::new(glam::Vec3::new(0.5, -0.8, -0.6), Rgb::new(0.7, 0.68, 0.62))),
        Light::from(Point::new(glam::Vec3::new(3.0, 1.0, 2.5), Rgb::new(0.25, 0.3, 0.4))),
    ];
    let mut i = 0;
    while out.len() < n {
        let a = i as f32 * 0.9;
        let c = Rgb::splat(0.08);
        out.push(if i % 2 == 0 {
            Light::from(Point::new(glam::Vec3::new(3.0 * a.cos(), 1.5 - 0.3 * i as f32, 3.0 * a.sin()), c))
        } else {
            Light::from(Directional::new(glam::Vec3::new(-a.cos(), -0.5, -a.sin()), c))
        });
        i += 1;
    }
    out.truncate(n);
    out
}

fn set_shading(scene: &mut Scene, s: ShadingModel) {
    for o in &mut scene.objects {
        o.shading = s;
    }
}

fn set_specular(scene: &mut Scene, specular: Specular) {
    for o in &mut scene.objects {
        o.reflection = Reflection::Phong(PhongIllumination { specular, terms: Terms::ALL });
    }
}

/// Moves the camera along its viewing direction until the mesh covers about
/// [`TARGET_COVERAGE`] of the frame (measured on a small render; coverage scales with the
/// inverse square of the distance).
pub(crate) fn frame(
    scene: &mut Scene,
    settings: &RenderSettings,
    threads: Option<usize>,
) -> Result<(), Failure> {
    let aspect = settings.width as f32 / settings.height as f32;
    let mut camera = scene.camera_or_framing(aspect);
    let probe = RenderSettings { width: 480, height: (480.0 / aspect).round().max(1.0) as u32, ..*settings };
    for _ in 0..4 {
        scene.camera = Some(camera);
        let cov = coverage(scene, &probe, threads)?;
        if cov <= 0.0 || (cov - TARGET_COVERAGE).abs() < 0.005 {
            break;
        }
        let scale = (cov / TARGET_COVERAGE).sqrt() as f32;
        let offset = camera.eye - camera.target;
        let radius = scene.bounds().radius();
        let d = offset.length() * scale;
        camera = Camera {
            eye: camera.target + offset * scale,
            near: (d - 1.5 * radius).max(d * 1e-3),
            far: d + 1.5 * radius,
            ..camera
        };
    }
    scene.camera = Some(camera);
    Ok(())
}

/// The fraction of samples something was drawn on.
fn coverage(scene: &Scene, settings: &RenderSettings, threads: Option<usize>) -> Result<f64, Failure> {
    let fb = with_threads(threads, || render_samples(scene, settings, None))?.map_err(flag_names)?;
    let (mut hit, mut all) = (0u64, 0u64);
    for t in fb.tiles() {
        hit += t.depth().iter().filter(|d| d.is_finite()).count() as u64;
        all += t.depth().len() as u64;
    }
    Ok(hit as f64 / all.max(1) as f64)
}

fn time_case(case: &Case, warmup: u32, frames: u32) -> Result<Timing, Failure> {
    let coverage = coverage(&case.scene, &case.settings, case.threads)?;
    reset_peak_memory();
    let ((times, draws), threads, cpu_ms) = with_threads(case.threads, || {
        let mut fb = Canvas::new();
        let mut image = Image { width: 0, height: 0, pixels: Vec::new() };
        for _ in 0..warmup {
            render_into(&case.scene, &case.settings, &mut fb, &mut image)?;
        }
        let mut times = Vec::with_capacity(frames as usize);
        let mut draws = Vec::with_capacity(frames as usize);
        let cpu0 = cpu_seconds();
        for _ in 0..frames {
            // render_into, in its two steps, so that the draw is timed on its own too.
            let t0 = Instant::now();
            render_samples_into(&case.scene, &case.settings, &mut fb, None)?;
            let t1 = Instant::now();
            fb.framebuffer().resolve_into(case.settings.grid(), &mut image);
            std::hint::black_box(&image);
            let t2 = Instant::now();
            times.push((t2 - t0).as_secs_f64() * 1e3);
            draws.push((t1 - t0).as_secs_f64() * 1e3);
        }
        let cpu = cpu_seconds().zip(cpu0).map(|(b, a)| (b - a) * 1e3 / frames as f64);
        Ok::<_, InputError>(((times, draws), rayon::current_num_threads(), cpu))
    })?
    .map_err(flag_names)?;
    let (median, min) = median_and_min(times);
    let (draw_ms, _) = median_and_min(draws);
    Ok(Timing {
        name: case.name.clone(),
        mesh: case.mesh.clone(),
        triangles: case.scene.objects.iter().map(|o| o.mesh.triangle_count() as u64).sum(),
        width: case.settings.width,
        height: case.settings.height,
        threads,
        coverage,
        median_ms: median,
        min_ms: min,
        draw_ms,
        cpu_ms,
        peak_mib: peak_memory_mib(),
    })
}

/// The median of some times.
pub(crate) fn median(times: Vec<f64>) -> f64 {
    median_and_min(times).0
}

/// The median and the minimum of some times.
fn median_and_min(mut times: Vec<f64>) -> (f64, f64) {
    times.sort_by(f64::total_cmp);
    let n = times.len();
    let median = if n % 2 == 1 { times[n / 2] } else { 0.5 * (times[n / 2 - 1] + times[n / 2]) };
    (median, times[0])
}

/// User + system time of the whole process so far, in seconds (`/proc/self/stat`, which
/// counts in clock ticks of 10 ms: averaged over the frames of a case).
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name, which is in parentheses and may contain spaces.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// Resets the process's peak resident set size (Linux: `5` to `/proc/self/clear_refs`).
fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The peak resident set size in MiB (`VmHWM` of `/proc/self/status`), where available.
fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

fn header() -> String {
    format!(
        "{:<24} {:<7} {:>10} {:>10} {:>3} {:>6} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>9}",
        "case",
        "mesh",
        "triangles",
        "size",
        "thr",
        "cover",
        "median ms",
        "min ms",
        "draw ms",
        "cpu ms",
        "Mpix/s",
        "Mtri/s",
        "peak MiB"
    )
}

fn row(t: &Timing) -> String {
    let secs = t.median_ms / 1e3;
    format!(
        "{:<24} {:<7} {:>10} {:>10} {:>3} {:>5.1}% {:>9.2} {:>9.2} {:>8.2} {:>8} {:>8.1} {:>8.1} {:>9}",
        t.name,
        t.mesh,
        t.triangles,
        format!("{}×{}", t.width, t.height),
        t.threads,
        t.coverage * 100.0,
        t.median_ms,
        t.min_ms,
        t.draw_ms,
        t.cpu_ms.map_or("-".into(), |m| format!("{m:.1}")),
        (t.width as f64 * t.height as f64) / secs / 1e6,
        t.triangles as f64 / secs / 1e6,
        t.peak_mib.map_or("-".into(), |m| format!("{m:.0}")),
    )
}

fn json(results: &[Timing], frames: u32) -> String {
    let mut s = String::from("{\"frames\": ");
    let simd = illume_raster::simd::Simd::current().name();
    let _ = write!(s, "{frames}, \"simd\": {simd:?}, \"cases\": [");
    for (i, t) in results.iter().enumerate() {
        let secs = t.median_ms / 1e3;
        if i > 0 {
            s.push_str(", ");
        }
        let _ = write!(
            s,
            "{{\"case\": {:?}, \"mesh\": {:?}, \"triangles\": {}, \"width\": {}, \"height\": {}, \
             \"threads\": {}, \"coverage\": {:.4}, \"median_ms\": {:.3}, \"min_ms\": {:.3}, \"draw_ms\": {:.3}, \"cpu_ms\": {}, \
             \"mpixel_per_s\": {:.2}, \"mtriangle_per_s\": {:.2}, \"peak_mib\": {}}}",
            t.name,
            t.mesh,
            t.triangles,
            t.width,
            t.height,
            t.threads,
            t.coverage,
            t.median_ms,
            t.min_ms,
            t.draw_ms,
            t.cpu_ms.map_or("null".into(), |m| format!("{m:.3}")),
            (t.width as f64 * t.height as f64) / secs / 1e6,
            t.triangles as f64 / secs / 1e6,
            t.peak_mib.map_or("null".into(), |m| format!("{m:.1}")),
        );
    }
    s.push_str("]}");
    s
}
