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
