//! `illume bench` end to end, on tiny frames.

use std::process::{Command, Output};

fn illume(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illume")).args(args).output().expect("runs")
}

/// The number after `"key": ` in each case of the JSON output.
fn values(json: &str, key: &str) -> Vec<f64> {
    json.split(&format!("\"{key}\": "))
        .skip(1)
        .map(|rest| rest.split([',', '}']).next().unwrap().trim().parse().unwrap())
        .collect()
}

#[test]
fn bench_times_a_mesh_framed_to_a_fifth_of_the_frame() {
    let o = illume(&[
        "bench", "--mesh", "sphere", "--detail", "12", "--width", "160", "--height", "90", "--frames", "3",
        "--warmup", "1", "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json = String::from_utf8_lossy(&o.stdout);
    assert!(json.starts_with('{') && json.trim_end().ends_with('}'), "{json}");
    // Each shading model when --shading is not given.
    for s in ["\"flat\"", "\"gouraud\"", "\"phong\""] {
        assert!(json.contains(s), "{json}");
    }
    assert_eq!(values(&json, "triangles"), vec![4.0 * 12.0 * 11.0; 3]);
    for c in values(&json, "coverage") {
        assert!((0.17..0.23).contains(&c), "coverage {c}");
    }
    let (median, min) = (values(&json, "median_ms"), values(&json, "min_ms"));
    for (m, n) in median.iter().zip(&min) {
        assert!(*n > 0.0 && n <= m, "min {n} median {m}");
    }
    // Each frame's draw is part of its time, so the medians keep that order.
    let draw = values(&json, "draw_ms");
    assert_eq!(draw.len(), 3, "{json}");
    for (d, m) in draw.iter().zip(&median) {
        assert!(*d > 0.0 && d <= m, "draw {d} median {m}");
    }
}

#[test]
fn bench_prints_a_table_and_refuses_bad_flags() {
    let o = illume(&[
        "bench",
        "--mesh",
        "cube",
        "--shading",
        "flat",
        "--width",
        "64",
        "--height",
        "48",
        "--frames",
        "2",
    ]);
    assert!(o.status.success());
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("median ms") && table.contains("Mpix/s") && table.contains("flat"), "{table}");
    assert!(!String::from_utf8_lossy(&o.stderr).contains("median ms"), "the table is on stdout only");
    // `illume bench | head -1`: the reader is gone; the run ends quietly with exit 0.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_illume"))
        .args([
            "bench",
            "--mesh",
            "cube",
            "--shading",
            "flat",
            "--width",
            "32",
            "--height",
            "24",
            "--frames",
            "1",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
    let o = illume(&["bench", "--mesh", "cube", "--frames", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--frames"));
    let o = illume(&["bench", "--mesh", "nothing.obj", "--frames", "1"]);
    assert_eq!(o.status.code(), Some(2));
    // The bench frames its own camera: camera flags would be ignored, so they are refused.
    let o = illume(&["bench", "--mesh", "cube", "--eye", "0,0,9"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("'--eye'"));
}

#[test]
fn bench_case_times_only_the_cases_it_names() {
    // `--case` keeps the cases whose name contains the text: here flat and gouraud's
    // "gouraud" only.
    let o = illume(&[
        "bench", "--mesh", "cube", "--case", "gour", "--width", "64", "--height", "48", "--frames", "1",
        "--warmup", "0", "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json = String::from_utf8_lossy(&o.stdout);
    assert!(
        json.contains("\"gouraud\"") && !json.contains("\"flat\"") && !json.contains("\"phong\""),
        "{json}"
    );
    // None matching: exit 2, the flag and the cases there are named.
    let o = illume(&["bench", "--mesh", "cube", "--case", "nonesuch", "--width", "64", "--height", "48"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--case") && err.contains("nonesuch") && err.contains("flat; gouraud; phong"),
        "{err}"
    );
    assert!(o.stdout.is_empty(), "no table header without a row");
}

/// The binary gives its drawing threads their stacks itself: without `RUST_MIN_STACK` (which
/// `.cargo/config.toml` sets for what cargo runs), a debug build, whose raster crate is
/// unoptimized, overflowed the 2 MiB default in this case, on the global pool and on a
/// `--threads` pool.
#[test]
fn the_workers_stacks_do_not_depend_on_rust_min_stack() {
    let base =
        ["bench", "--mesh", "sphere", "--detail", "12", "--width", "160", "--height", "90", "--frames", "1"];
    for threads in [None, Some("2")] {
        let mut args = base.to_vec();
        if let Some(n) = threads {
            args.extend(["--threads", n]);
        }
        let o = Command::new(env!("CARGO_BIN_EXE_illume"))
            .args(&args)
            .env_remove("RUST_MIN_STACK")
            .output()
            .expect("runs");
        assert!(o.status.success(), "{threads:?}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

/// A stand-in for glref (`shared/peers/glref`) that answers as it does: with `--out`, a
/// binary PPM of `--width × --height` black pixels (`wide` adds one column, as a renderer
/// that wrote another size would); with `--frames`, glref's timing line, 40 ms; with
/// `fail`, glref's way of failing (a message on stderr, exit 1).
#[cfg(unix)]
fn stand_in_glref(dir: &std::path::Path, mode: &str) -> std::path::PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let script = format!(
        r#"#!/bin/sh
w=640; h=480; out=; frames=
while [ $# -gt 0 ]; do
  case "$1" in
    --width) w=$2; shift;;
    --height) h=$2; shift;;
    --out) out=$2; shift;;
    --frames) frames=$2; shift;;
  esac
  shift
done
if [ "{mode}" = fail ]; then echo "glref: cannot create the OSMesa context" >&2; exit 1; fi
if [ "{mode}" = wide ]; then w=$((w + 1)); fi
if [ -n "$out" ]; then {{ printf 'P6\n%d %d\n255\n' "$w" "$h"; head -c $((w * h * 3)) /dev/zero; }} > "$out"; fi
if [ -n "$frames" ]; then echo "median_ms: 40.000  min_ms: 39.000  Mpix_per_s(median): 1.0  Mtri_per_s(median): 1.00"; fi
"#
    );
    let path = dir.join(format!("glref-{mode}"));
    std::fs::write(&path, script).unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    // A file just written may not run at once: a process that another test forked meanwhile
    // holds the writing descriptor until it execs (ETXTBSY). Once it has run, none does.
    for _ in 0..200 {
        match Command::new(&path).output() {
            Err(e) if e.kind() == std::io::ErrorKind::ExecutableFileBusy => {
                std::thread::sleep(std::time::Duration::from_millis(10))
            }
            r => {
                r.unwrap();
                break;
            }
        }
    }
    path
}

/// `--vs-llvmpipe` end to end, against the stand-in: both scenes in each shading model,
/// compared (with the background, every pixel differs from the stand-in's black image)
/// and timed (illume / llvmpipe is illume's median over the stand-in's 40 ms); a failing
/// reference and one that writes another size end with exit 1 and a message that names it.
#[cfg(unix)]
#[test]
fn vs_llvmpipe_compares_and_times_both_renderers() {
    let dir = std::env::temp_dir().join(format!("illume-bench-glref-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let run = |glref: &std::path::Path| {
        let glref = glref.to_str().unwrap();
        illume(&[
            "bench",
            "--vs-llvmpipe",
            glref,
            "--width",
            "64",
            "--height",
            "36",
            "--rounds",
            "2",
            "--frames",
            "1",
            "--warmup",
            "0",
        ])
    };
    let o = run(&stand_in_glref(&dir, "ok"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    let rows = |cells: usize| -> Vec<Vec<String>> {
        out.lines()
            .filter(|l| l.starts_with("| teapot |") || l.starts_with("| relief |"))
            .map(|l| l.trim_matches('|').split('|').map(|c| c.trim().to_string()).collect::<Vec<_>>())
            .filter(|c| c.len() == cells)
            .collect()
    };
    // The comparison: mesh, triangles, shading, PSNR, differing pixels.
    let compared = rows(5);
    assert_eq!(compared.len(), 6, "{out}");
    for (row, (mesh, shading)) in compared
        .iter()
        .zip(["teapot", "relief"].iter().flat_map(|m| ["flat", "gouraud", "phong"].map(|s| (*m, s))))
    {
        assert_eq!((row[0].as_str(), row[2].as_str()), (mesh, shading), "{out}");
        let triangles: u32 = row[1].parse().unwrap();
        assert!((60_000..80_000).contains(&triangles), "{out}");
        // Against the stand-in's black image, at least the lit mesh (a fifth of the 64 × 36
        // pixels) differs, and the share printed is that count over all of them.
        let (count, share) = row[4].split_once(' ').unwrap();
        let count: u32 = count.parse().unwrap();
        let share: f64 = share.trim_matches(['(', ')', '%']).parse().unwrap();
        assert!((64 * 36 / 5..=64 * 36).contains(&count), "{out}");
        assert!((share - 100.0 * count as f64 / (64.0 * 36.0)).abs() <= 0.0005, "{out}");
        // Each differing pixel is off by a level at least: MSE ≥ (count / N) / 255², so the
        // PSNR, 10·log10(1 / MSE), is at most 10·log10(255² · N / count).
        let psnr: f64 = row[3].parse().unwrap();
        let most = 10.0 * (255.0f64.powi(2) * 64.0 * 36.0 / count as f64).log10();
        assert!(psnr > 0.0 && psnr <= most + 0.05, "{out}");
    }
    // The timing: mesh, shading, illume ms, llvmpipe ms, the ratio, its range, the speed-up,
    // illume ms with the resolve, that ratio.
    let timed = rows(9);
    assert_eq!(timed.len(), 6, "{out}");
    for row in &timed {
        let num = |i: usize| row[i].trim_end_matches('×').parse::<f64>().unwrap();
        let (ours, theirs) = (num(2), num(3));
        assert_eq!(theirs, 40.0, "{out}");
        assert!(ours > 0.0 && num(7) >= ours, "{out}");
        assert!((num(4) - ours / theirs).abs() <= 0.006, "{out}");
        assert!((num(8) - num(7) / theirs).abs() <= 0.006, "{out}");
        let (lo, hi) = row[5].split_once('–').unwrap();
        let (lo, hi) = (lo.parse::<f64>().unwrap(), hi.parse::<f64>().unwrap());
        assert!(lo <= num(4) + 0.005 && num(4) <= hi + 0.005, "{out}");
    }
    // A reference that fails is named with what it said; one that writes another size, by
    // the image it wrote.
    let glref = stand_in_glref(&dir, "fail");
    let o = run(&glref);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains(&format!("{} failed", glref.display())), "{err}");
    assert!(err.contains("cannot create the OSMesa context"), "{err}");
    let o = run(&stand_in_glref(&dir, "wide"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("teapot-flat.ppm: glref wrote another size") && err.contains("64×36 and 65×36"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
