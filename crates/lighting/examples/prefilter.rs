//! Measures the Phong-lobe pre-filter: its time for 256² and 512² faces (median of a few
//! runs), and the error of the level lookup against brute-force integration of the lobe
//! over the whole environment, for several exponents (at and between the levels).
//!
//! `cargo run --release -p illume-lighting --example prefilter [RUNS] [DIRECTIONS]`
//! (`DIRECTIONS` 0: the pre-filter times only)

use glam::Vec3;
use illume_lighting::environment::prefilter::{lod_for_exponent, LobeReference};
use illume_lighting::environment::{CubeMap, Environment, Prefiltered};
use illume_lighting::Rgb;
use rayon::prelude::*;
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let runs: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    let dirs: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(48);
    println!("threads: {}", rayon::current_num_threads());
    for size in [256, 512] {
        let env = Environment::procedural(size);
        let mut times: Vec<f64> = (0..runs)
            .map(|_| {
                let t = Instant::now();
                let p = Prefiltered::new(env.mips());
                std::hint::black_box(&p);
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        times.sort_by(f64::total_cmp);
        let sizes: Vec<usize> = Prefiltered::new(env.mips()).levels().iter().map(|l| l.size()).collect();
        println!(
            "pre-filter {size}² faces: median {:.1} ms over {runs} runs (min {:.1}, max {:.1}); level sizes {sizes:?}",
            times[runs / 2],
            times[0],
            times[runs - 1]
        );
    }

    if dirs == 0 {
        return;
    }
    // Error of the lookup against brute force: the procedural environment (hard edges: the
    // HDR sun and the grid lines), and a smooth one (no edges), both at 256².
    let smooth =
        CubeMap::from_fn(256, |d| Rgb::new(1.0 + 0.8 * d.x, 1.0 + 0.5 * d.y * d.y, 1.2 + 0.7 * d.z * d.x));
    measure("procedural 256²", &Environment::procedural(256), dirs);
    measure("smooth 256²", &Environment::new(smooth), dirs);
}

fn measure(name: &str, env: &Environment, dirs: usize) {
    // The reference integrates the base level's bilinear reconstruction, 2×2 points per texel.
    let reference = LobeReference::supersampled(env.base(), 2);
    let p = env.prefiltered();
    // Directions spread over the sphere (a Fibonacci lattice), deterministic.
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    let directions: Vec<Vec3> = (0..dirs)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f32 + 0.5) / dirs as f32;
            let r = (1.0 - y * y).sqrt();
            let phi = golden * i as f32;
            Vec3::new(r * phi.cos(), y, r * phi.sin())
        })
        .collect();
    println!("lookup error vs brute force ({dirs} directions, {name}, reference 2×2 points per texel), relative to the reference's");
    println!("largest channel: exponent, lod, mean, 95th percentile, max");
    for n in [16384.0, 8192.0, 4096.0, 2048.0, 1024.0, 300.0, 64.0, 20.0, 4.0, 1.0f32] {
        let lod = lod_for_exponent(n);
        let mut errs: Vec<f32> = directions
            .par_iter()
            .map(|&d| {
                let want = reference.integral(d, n);
                let got = p.sample(d, lod);
                (got - want).to_array().iter().fold(0.0f32, |m, x| m.max(x.abs())) / want.max_channel()
            })
            .collect();
        errs.sort_by(f32::total_cmp);
        let mean = errs.iter().sum::<f32>() / errs.len() as f32;
        println!(
            "n = {n:>7}  lod {lod:.2}  mean {:.2}%  p95 {:.2}%  max {:.2}%",
            mean * 100.0,
            errs[errs.len() * 95 / 100] * 100.0,
            errs[errs.len() - 1] * 100.0
        );
    }
}
