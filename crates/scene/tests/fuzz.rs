//! A time-bounded fuzzer over every parser: each file of the corpus (`tests/corpus/`) and a
//! few small valid environment images, mutated at random (bytes inserted, removed, replaced,
//! bits flipped, pieces of syntax spliced in) and handed to the parser its extension names:
//! scene file, OBJ (with its MTL libraries), MTL, glTF, binary glTF, environment image (PNG,
//! Radiance HDR, OpenEXR). Each must return, an error or a valid result, without panicking.
//!
//! It runs for `ILLUME_FUZZ_SECONDS` seconds in all (default 3; CI gives it more), with a
//! fresh random seed each run; a panic reports the parser and the input that caused it.

use illume_scene::{environment, file, gltf, mtl, obj};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus")
}

/// Pieces of syntax of the formats, spliced in by the mutations.
const PIECES: [&str; 20] = [
    "0",
    "-1",
    "1e39",
    "nan",
    "inf",
    "[",
    "]",
    "{",
    "}",
    "=",
    "\"",
    ",",
    "\n",
    "/",
    "f 1 2 3",
    "v ",
    "usemtl a",
    "\"uri\": \"/dev/zero\"",
    "\u{feff}",
    "99999999999",
];

/// One edit: (where, what, which piece, how long).
type Edit = (usize, u8, usize, usize);

fn mutate(base: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut v = base.to_vec();
    for &(at, op, piece, len) in edits {
        let at = at % (v.len() + 1);
        let end = (at + len).min(v.len());
        let p = PIECES[piece % PIECES.len()].as_bytes();
        match op % 4 {
            0 => drop(v.splice(at..at, p.iter().copied())),
            1 => drop(v.drain(at..end)),
            2 => drop(v.splice(at..end, p.iter().copied())),
            _ => {
                if at < v.len() {
                    v[at] ^= 1 << (len % 8);
                }
            }
        }
    }
    v
}

/// The seeds: every corpus file and three tiny environment images, with their extension.
fn seeds(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(corpus())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            (name, std::fs::read(e.path()).unwrap())
        })
        .collect();
    out.sort();
    let img = image::Rgb32FImage::from_fn(8, 4, |x, y| image::Rgb([x as f32 * 0.1, y as f32 * 0.3, 2.0]));
    for ext in ["png", "hdr", "exr"] {
        let p = dir.join(format!("seed.{ext}"));
        let dynamic = image::DynamicImage::ImageRgb32F(img.clone());
        match ext {
            "png" => dynamic.to_rgb8().save(&p).unwrap(),
            _ => dynamic.save(&p).unwrap(),
        }
        out.push((format!("env.{ext}"), std::fs::read(&p).unwrap()));
    }
    out
}

/// Hands `bytes` to the parser for `name`'s extension; `dir` is a scratch folder.
fn parse(name: &str, bytes: &[u8], dir: &Path) {
    let ext = name.rsplit('.').next().unwrap_or("");
    let here = corpus().join(name);
    match ext {
        "toml" => {
            if let Ok(text) = std::str::from_utf8(bytes) {
                if let Ok(s) = file::parse_scene(text, &here) {
                    assert!(s.objects.iter().all(|o| o.mesh.validate().is_ok()));
                }
            }
        }
        "obj" => {
            if let Ok(text) = std::str::from_utf8(bytes) {
                if let Ok(i) = obj::parse_obj_objects(text, &here) {
                    assert!(i.objects.iter().all(|o| o.mesh.validate().is_ok()));
                }
            }
        }
        "mtl" => {
            if let Ok(text) = std::str::from_utf8(bytes) {
                let _ = mtl::parse_mtl(text, &here);
            }
        }
        "gltf" | "glb" => {
            if let Ok(i) = gltf::parse_gltf(bytes, &here) {
                assert!(i.objects.iter().all(|o| o.mesh.validate().is_ok()));
                assert!(i.camera.is_none_or(|c| c.validate().is_ok()));
            }
        }
        "png" | "hdr" | "exr" => {
            let p = dir.join(format!("fuzz.{ext}"));
            std::fs::write(&p, bytes).unwrap();
            let _ = environment::load_cube(p.to_str().unwrap(), 8);
        }
        _ => {}
    }
}

#[test]
fn every_parser_survives_mutated_inputs_for_a_while() {
    let seconds: f64 = std::env::var("ILLUME_FUZZ_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(3.0);
    let budget = Duration::from_secs_f64(seconds);
    let dir = std::env::temp_dir().join(format!("illume-fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let seeds = seeds(&dir);
    let edits = proptest::collection::vec(
        (proptest::num::usize::ANY, proptest::num::u8::ANY, proptest::num::usize::ANY, 0usize..16),
        1..10,
    );
    let mut runner = TestRunner::default();
    let start = Instant::now();
    let mut runs = 0u64;
    while runs < seeds.len() as u64 || start.elapsed() < budget {
        let (name, base) = &seeds[runs as usize % seeds.len()];
        let e = edits.new_tree(&mut runner).unwrap().current();
        let input = mutate(base, &e);
        if catch_unwind(AssertUnwindSafe(|| parse(name, &input, &dir))).is_err() {
            let shown = String::from_utf8_lossy(&input);
            panic!("the parser for {name} panicked on this input (edits {e:?}):\n{shown}");
        }
        runs += 1;
    }
    std::fs::remove_dir_all(&dir).unwrap();
    eprintln!("fuzzed {runs} inputs in {:.1} s", start.elapsed().as_secs_f64());
}
