//! Pre-filtering for specular environment mapping: the environment convolved with the Phong
//! lobe, one cube map level per exponent, looked up by glossiness (like `textureLod`).
//!
//! Level k holds, for every direction R,
//!
//! ```text
//! L_n(R) = ∫ L(ω) · max(0, ω·R)^n dω  /  ∫ max(0, ω·R)^n dω          n = n_k = 4^(7 − k)
//! ```
//!
//! the solid-angle weighted mean of the environment L under the cos^n lobe around R (not a box
//! blur). The denominator is `2π/(n + 1)`; dividing by the discrete sum of the same weights
//! makes a constant environment come out exactly constant, and the mean over the sphere is
//! kept (the lobe is symmetric and normalized).
//!
//! **Exponent ↔ level.** The lod runs from 0 to 7: a material's glossiness g ∈ [0, 1] picks
//! `lod = 7·(1 − g)`, so `n = 4^(7g)`; an exponent n picks `lod = log4(16384 / n)` clamped to
//! [0, 7]. Each lod step widens the lobe twice (the width goes as 1/√n), like a mip chain.
//! [`LEVELS`] = 13 levels are stored, at the lods [`LEVEL_LODS`]: one per step for the sharp
//! lobes (n = 16384, 4096, 1024) and two per step from n = 1024 down (512, 256, …, 2, 1),
//! level k for `n_k = 4^(7 − lod_k)`; a lod between two levels blends them linearly
//! (trilinear filtering). Blending lobes four exponents apart was the largest error: a
//! mixture of the cos^64 and cos^256 results is not the cos^128 one, and on a high-contrast
//! map it missed the brute-force sum by up to 1.4 8-bit levels on average; lobes a factor 2
//! apart, with the finer output below, stay within one level at every n up to 1024 (the
//! tests check). Above n = 1024 (glossiness over 5/7) the lobes are a few base texels wide
//! and their levels at the base's size dominate the cost, so they keep one level per step.
//!
//! **Level sizes.** A level's face has two texels per half width at half maximum of its
//! lobe, θ½ = acos(0.5^(1/n)), for n ≤ 1024, one above: `size_k = clamp(next_pow2(c/θ½), 8,
//! base size)` with c = 4 or 2, i.e. 256, 128, 128, 128, 64, 64, 32, 32, 16, 16, 8, 8, 8 for
//! a base of 256 or more;
//! bilinear filtering of the filtered signal needs no finer grid (one texel per θ½ added up
//! to a quarter of a level of error on sharp edges). So the cost is bounded by the lobes, not by the base size.
//!
//! **Integration.** Narrow lobes (support under 40°) are integrated on a regular grid in the
//! plane tangent to the sphere at R: the point (a, b) of the plane at distance 1 is the
//! direction ω = (R + aT + bB)/√(1 + a² + b²), with cos θ = 1/√(1 + a² + b²) and solid angle
//! `dω = da db / (1 + a² + b²)^(3/2)`, so each grid point weighs `(1 + a² + b²)^(−(n+3)/2)`,
//! the same for every R of a level: the weights are computed once per level and no power is
//! taken per sample. Each sample is a seamless bilinear lookup into the coarsest level of the
//! box mip chain whose texels are no wider than θ½ / 1.5, and the grid spacing is θ½ / 1.5 or that
//! level's texel width if smaller, so that every source texel gets a sample (a coarser grid
//! over a finer mip aliased: up to 0.9 levels of error). The lobe is cut where its weight
//! drops below 1% of the peak (the weights are renormalized). Wide lobes (n ≤ 16)
//! are summed over every texel of a small mip level (16² to 32² per face), each weighted by
//! `max(0, ω·R)^n · Ω_texel`. Levels are computed in parallel (rayon), once per environment.

use super::{texel_solid_angle, CubeMap, Face};
use crate::Rgb;
use glam::Vec3;
use rayon::prelude::*;

/// The largest lod (exponent 1).
pub const MAX_LOD: f32 = 7.0;
/// The lod of each stored level: one per step up to lod 2 (n = 1024), then two per step.
pub const LEVEL_LODS: [f32; LEVELS] = [0.0, 1.0, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0];
/// Number of pre-filtered levels.
pub const LEVELS: usize = 13;
/// Weights below this fraction of the lobe's peak are left out.
const CUTOFF: f32 = 1e-2;
/// Output texels per half width at half maximum of the lobe (at a face centre), for n ≤ 1024.
const OUTPUT_TEXELS_PER_HALF_WIDTH: f32 = 2.0;
/// Grid samples per half width at half maximum of the lobe.
const SAMPLES_PER_HALF_WIDTH: f32 = 1.5;
/// Lobes whose support is wider than this (radians) are summed over every texel.
const WIDE: f32 = 40.0 * std::f32::consts::PI / 180.0;
/// The range of face sizes summed over for wide lobes.
const WIDE_SOURCE: (usize, usize) = (16, 32);

/// The exponent n of level `k`: `4^(7 − lod_k)` = `2^(14 − 2·lod_k)`.
#[inline]
pub fn level_exponent(k: usize) -> f32 {
    2f32.powi(14 - (2.0 * level_lod(k)) as i32)
}

/// The lod of level `k` ([`LEVEL_LODS`]).
#[inline]
pub fn level_lod(k: usize) -> f32 {
    LEVEL_LODS[k.min(LEVELS - 1)]
}

/// The lod for glossiness `g` ∈ [0, 1]: `7·(1 − g)`.
#[inline]
pub fn lod_for_glossiness(g: f32) -> f32 {
    (MAX_LOD * (1.0 - g)).clamp(0.0, MAX_LOD)
}

/// The lod for exponent `n` > 0: `log4(16384 / n)`, clamped to [0, 7].
pub fn lod_for_exponent(n: f32) -> f32 {
    (0.5 * (level_exponent(0) / n).log2()).clamp(0.0, MAX_LOD)
}

/// The exponent that glossiness `g` selects: `4^(7g)`.
pub fn exponent_for_glossiness(g: f32) -> f32 {
    4f32.powf(MAX_LOD * g.clamp(0.0, 1.0))
}

/// θ½ = acos(0.5^(1/n)): the lobe's half width at half maximum, radians.
fn half_width(n: f32) -> f32 {
    0.5f32.powf(1.0 / n).acos()
}

/// The face size of the level with exponent `n` for a base of `base` texels.
fn level_size(n: f32, base: usize) -> usize {
    // The sharp levels (above n = 1024, one per lod step) keep one texel per θ½: at two they
    // would be the base's size or more and cost most of the pre-filter.
    let per = if n > 1024.0 { 1.0 } else { OUTPUT_TEXELS_PER_HALF_WIDTH };
    let want = (per * 2.0 / half_width(n)).ceil() as usize;
    want.next_power_of_two().max(8).min(base)
}

/// The environment pre-filtered with the Phong lobe: [`LEVELS`] cube maps, level k for
/// exponent [`level_exponent`]`(k)`.
#[derive(Clone, Debug)]
pub struct Prefiltered {
    levels: Vec<CubeMap>,
}

impl Prefiltered {
    /// Pre-filters the environment whose box mip chain is `mips` (`mips[0]` the base, each
    /// next level half the size).
    pub fn new(mips: &[CubeMap]) -> Prefiltered {
        let levels = (0..LEVELS).map(|k| prefilter_level(mips, level_exponent(k))).collect();
        Prefiltered { levels }
    }

    /// The pre-filtered levels: level k for exponent [`level_exponent`]`(k)`, at lod
    /// [`level_lod`]`(k)`.
    pub fn levels(&self) -> &[CubeMap] {
        &self.levels
    }

    /// `L_n(d)` for the exponent that `lod` ∈ [0, 7] stands for: the two nearest levels,
    /// each sampled bilinearly (seamless), blended linearly.
    #[inline]
    pub fn sample(&self, d: Vec3, lod: f32) -> Rgb {
        // The position among the levels: one per lod up to 2, two per lod after.
        let lod = lod.clamp(0.0, MAX_LOD);
        let x = if lod <= 2.0 { lod } else { 2.0 + 2.0 * (lod - 2.0) };
        let k = (x as usize).min(LEVELS - 2);
        let f = x - k as f32;
        let a = self.levels[k].sample(d);
        if f <= 0.0 {
            return a;
        }
        a.lerp(self.levels[k + 1].sample(d), f)
    }
}

/// The weights of one level's tangent-plane grid: offsets (a, b) and normalized weights.
fn tangent_kernel(n: f32, spacing: f32) -> Vec<(f32, f32, f32)> {
    let support = CUTOFF.powf(1.0 / n).acos();
    let m = (support.tan() / spacing).ceil() as i32;
    let mut k = Vec::new();
    for j in -m..=m {
        for i in -m..=m {
            let (a, b) = (i as f32 * spacing, j as f32 * spacing);
            let q = 1.0 + a * a + b * b;
            // cos^n θ = q^(−n/2); keep the lobe above the cutoff.
            if q.powf(-0.5 * n) >= CUTOFF {
                k.push((a, b, q.powf(-0.5 * (n + 3.0))));
            }
        }
    }
    let sum: f64 = k.iter().map(|w| w.2 as f64).sum();
    for w in &mut k {
        w.2 = (w.2 as f64 / sum) as f32;
    }
    k
}

/// An orthonormal frame (T, B) perpendicular to the unit vector `r`, without trigonometry.
#[inline]
fn frame(r: Vec3) -> (Vec3, Vec3) {
    let sign = 1f32.copysign(r.z);
    let a = -1.0 / (sign + r.z);
    let b = r.x * r.y * a;
    (Vec3::new(1.0 + sign * r.x * r.x * a, sign * b, -sign * r.x), Vec3::new(b, sign + r.y * r.y * a, -r.y))
}

/// The coarsest mip whose face is at least `size` texels (or the base).
fn mip_at_least(mips: &[CubeMap], size: usize) -> &CubeMap {
    mips.iter().rev().find(|m| m.size() >= size).unwrap_or(&mips[0])
}

/// One pre-filtered level for exponent `n`.
fn prefilter_level(mips: &[CubeMap], n: f32) -> CubeMap {
    let size = level_size(n, mips[0].size());
    let spacing = half_width(n) / SAMPLES_PER_HALF_WIDTH;
    let support = CUTOFF.powf(1.0 / n).acos();
    let rows: Vec<(Face, usize)> = Face::ALL.iter().flat_map(|&f| (0..size).map(move |j| (f, j))).collect();
    let texels: Vec<Vec<Rgb>> = if support <= WIDE {
        let source = mip_at_least(mips, (2.0 / spacing).ceil() as usize);
        // At least one sample per source texel (a face-centre texel spans 2/size).
        let kernel = tangent_kernel(n, spacing.min(2.0 / source.size() as f32));
        rows.par_iter()
            .map(|&(face, j)| {
                (0..size)
                    .map(|i| {
                        let r = super::texel_direction(face, size, i, j);
                        let (t, b) = frame(r);
                        let mut c = Rgb::BLACK;
                        for &(da, db, w) in &kernel {
                            c += source.sample(r + da * t + db * b) * w;
                        }
                        c
                    })
                    .collect()
            })
            .collect()
    } else {
        let source =
            mip_at_least(mips, ((2.0 / spacing).ceil() as usize).clamp(WIDE_SOURCE.0, WIDE_SOURCE.1));
        let texels = source_texels(source);
        rows.par_iter()
            .map(|&(face, j)| {
                (0..size).map(|i| lobe_sum(&texels, super::texel_direction(face, size, i, j), n)).collect()
            })
            .collect()
    };
    let mut faces: [Vec<Rgb>; 6] = std::array::from_fn(|_| Vec::with_capacity(size * size));
    for (&(face, _), row) in rows.iter().zip(texels) {
        faces[face as usize].extend(row);
    }
    CubeMap::from_faces(size, faces)
}

/// Every texel of `cube`: direction, solid angle, colour.
fn source_texels(cube: &CubeMap) -> Vec<(Vec3, f32, Rgb)> {
    let n = cube.size();
    let mut v = Vec::with_capacity(6 * n * n);
    for face in Face::ALL {
        for j in 0..n {
            for i in 0..n {
                v.push((
                    cube.texel_direction(face, i, j),
                    texel_solid_angle(n, i, j),
                    cube.texel(face, i, j),
                ));
            }
        }
    }
    v
}

/// `Σ c·Ω·max(0, ω·r)^n / Σ Ω·max(0, ω·r)^n` over `texels`, in double precision (terms
/// whose weight is below 10⁻¹² of the peak are skipped).
fn lobe_sum(texels: &[(Vec3, f32, Rgb)], r: Vec3, n: f32) -> Rgb {
    let (mut sum, mut wsum) = ([0.0f64; 3], 0.0f64);
    let least = 1e-12f64.powf(1.0 / n as f64).max(0.0) as f32;
    for &(d, omega, c) in texels {
        let cos = d.dot(r);
        if cos > least {
            let w = (cos as f64).powf(n as f64) * omega as f64;
            sum[0] += c.r as f64 * w;
            sum[1] += c.g as f64 * w;
            sum[2] += c.b as f64 * w;
            wsum += w;
        }
    }
    if wsum == 0.0 {
        return Rgb::BLACK;
    }
    Rgb::new((sum[0] / wsum) as f32, (sum[1] / wsum) as f32, (sum[2] / wsum) as f32)
}

/// The reference: `L_n(r)` by brute force, the lobe integrated over every texel of `cube`
/// (each weighted by its exact solid angle). Slow (all 6·size² texels per call); for tests
/// and for measuring the error of [`Prefiltered::sample`]. See [`LobeReference`] for many
/// calls on one cube map.
pub fn lobe_integral(cube: &CubeMap, r: Vec3, n: f32) -> Rgb {
    LobeReference::new(cube).integral(r, n)
}

/// Brute-force lobe integration over every texel of a cube map, with the texels' directions
/// and solid angles computed once.
pub struct LobeReference {
    texels: Vec<(Vec3, f32, Rgb)>,
}

impl LobeReference {
    /// Prepares `cube`'s texels.
    pub fn new(cube: &CubeMap) -> LobeReference {
        LobeReference { texels: source_texels(cube) }
    }

    /// Integrates the bilinear reconstruction of `cube` (what its lookups return) with
    /// `k × k` points per texel, for lobes only a few texels wide.
    pub fn supersampled(cube: &CubeMap, k: usize) -> LobeReference {
        LobeReference::new(&CubeMap::from_fn(cube.size() * k, |d| cube.sample(d)))
    }

    /// `Σ c·Ω·max(0, ω·r)^n / Σ Ω·max(0, ω·r)^n` over every texel.
    pub fn integral(&self, r: Vec3, n: f32) -> Rgb {
        lobe_sum(&self.texels, r.normalize(), n)
    }
}

#[cfg(test)]
mod tests {
    use super::super::Environment;
    use super::*;

    #[test]
    fn exponents_and_lods_correspond() {
        assert_eq!(level_exponent(0), 16384.0);
        assert_eq!(level_exponent(LEVELS - 1), 1.0);
        assert_eq!(level_exponent(1), 4096.0);
        assert_eq!(level_exponent(3), 512.0);
        assert_eq!(level_lod(LEVELS - 1), MAX_LOD);
        assert_eq!(lod_for_glossiness(1.0), 0.0);
        assert_eq!(lod_for_glossiness(0.0), 7.0);
        for k in 0..LEVELS {
            assert!((lod_for_exponent(level_exponent(k)) - level_lod(k)).abs() < 1e-5);
            let g = 1.0 - level_lod(k) / MAX_LOD;
            assert!((exponent_for_glossiness(g) / level_exponent(k) - 1.0).abs() < 1e-4);
        }
        assert_eq!(lod_for_exponent(1e9), 0.0);
        assert_eq!(lod_for_exponent(0.01), MAX_LOD);
    }

    #[test]
    fn the_frame_is_orthonormal() {
        for r in
            [Vec3::Z, Vec3::NEG_Z, Vec3::X, Vec3::new(0.3, -0.5, 0.8).normalize(), Vec3::new(0.0, 0.0, -1.0)]
        {
            let (t, b) = frame(r);
            assert!(t.dot(r).abs() < 1e-6 && b.dot(r).abs() < 1e-6 && t.dot(b).abs() < 1e-6);
            assert!((t.length() - 1.0).abs() < 1e-6 && (b.length() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn a_constant_environment_stays_constant_at_every_level() {
        let c = Rgb::new(0.3, 1.5, 7.0);
        let env = Environment::new(CubeMap::constant(32, c));
        let p = env.prefiltered();
        for (k, level) in p.levels().iter().enumerate() {
            for face in Face::ALL {
                for (i, j) in [(0, 0), (level.size() - 1, level.size() / 2), (level.size() / 3, 1)] {
                    let got = level.texel(face, i, j);
                    assert!((got - c).max_channel().abs() < 1e-5 * 7.0, "level {k} {face:?}: {got:?}");
                }
            }
        }
        let d = Vec3::new(0.2, 0.9, -0.4);
        for lod in [0.0, 0.5, 3.3, 7.0] {
            assert!((p.sample(d, lod) - c).max_channel().abs() < 1e-5 * 7.0);
        }
    }

    /// For the linear environment L(ω) = ω + 1, the filtered value is known in closed form:
    /// `L_n(R) = 1 + R · ∫cos^(n+1) / ∫cos^n = 1 + R·(n + 1)/(n + 2)`, which tends to the
    /// mirror value `1 + R` as n grows.
    #[test]
    fn every_level_matches_the_closed_form_and_high_exponents_approach_the_mirror() {
        let env = Environment::new(CubeMap::from_fn(64, |d| Rgb::new(d.x + 1.0, d.y + 1.0, d.z + 1.0)));
        let p = env.prefiltered();
        let dirs = [Vec3::new(0.3, -0.5, 0.8), Vec3::new(1.0, 1.0, 1.0), Vec3::X, Vec3::new(-0.9, 0.1, -0.2)];
        for k in 0..LEVELS {
            let n = level_exponent(k);
            let c_n = (n + 1.0) / (n + 2.0);
            for d in dirs {
                let r = d.normalize();
                let got = p.sample(r, level_lod(k));
                let expect = Rgb::new(1.0 + c_n * r.x, 1.0 + c_n * r.y, 1.0 + c_n * r.z);
                assert!((got - expect).max_channel().abs() < 0.01, "n = {n}, R = {r}: {got:?} vs {expect:?}");
            }
        }
        // lod 0 (n = 16384) against the unfiltered (mirror) lookup.
        for d in dirs {
            let mirror = env.base().sample(d);
            assert!((p.sample(d, 0.0) - mirror).max_channel().abs() < 2e-3);
        }
    }

    #[test]
    fn tiny_environments_prefilter_too() {
        for size in [1, 2, 5] {
            let p = Environment::new(CubeMap::constant(size, Rgb::splat(2.0))).prefiltered().clone();
            assert!(p.levels().iter().all(|l| l.size() == size));
            assert!((p.sample(Vec3::new(0.3, 0.2, -0.9), 3.5) - Rgb::splat(2.0)).max_channel().abs() < 1e-5);
        }
    }

    #[test]
    fn the_mean_over_the_sphere_is_preserved() {
        // A hard-edged environment: bright above a tilted plane, dark below, plus a hot spot.
        let hot = Vec3::new(0.5, 0.5, -0.7).normalize();
        let env = Environment::new(CubeMap::from_fn(64, |d| {
            let base = if d.y + 0.3 * d.x > 0.1 { Rgb::new(1.0, 0.8, 0.6) } else { Rgb::new(0.05, 0.1, 0.2) };
            base + Rgb::splat(20.0 * d.dot(hot).max(0.0).powf(200.0))
        }));
        let mean = env.base().mean();
        for (k, level) in env.prefiltered().levels().iter().enumerate() {
            let m = level.mean();
            let err = (m - mean).max_channel().abs() / mean.max_channel();
            assert!(err < 0.01, "level {k}: mean {m:?} vs {mean:?}");
        }
    }

    /// A high-contrast LDR map, stored in 8 bits: each face's own hue with dark lines every
    /// 22.5° of latitude and longitude (a quarter of the brightness, a texel or two wide),
    /// like the reference renderer's procedural test environment.
    fn grid_map(size: usize) -> CubeMap {
        CubeMap::from_fn(size, |d| {
            let u = d.normalize();
            let base = Vec3::splat(0.5) + 0.5 * u;
            let lat = u.y.clamp(-1.0, 1.0).asin().to_degrees();
            let lon = u.x.atan2(u.z).to_degrees();
            let step = 22.5f32;
            let dlat = (lat - step * (lat / step).round()).abs();
            let dlon = (lon - step * (lon / step).round()).abs() * lat.to_radians().cos();
            let w = (90.0 / size as f32).max(1.0);
            let c = if dlat < w || dlon < w { 0.25 * base } else { base };
            let q = |x: f32| (255.0 * x).round() / 255.0;
            Rgb::new(q(c.x), q(c.y), q(c.z))
        })
    }

    /// Directions spread evenly over the sphere (a Fibonacci lattice).
    fn sphere_directions(count: usize) -> Vec<Vec3> {
        let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
        (0..count)
            .map(|i| {
                let y = 1.0 - 2.0 * (i as f32 + 0.5) / count as f32;
                let r = (1.0 - y * y).sqrt();
                let phi = golden * i as f32;
                Vec3::new(r * phi.cos(), y, r * phi.sin())
            })
            .collect()
    }

    /// The lookup against the brute-force sum over every texel of the base map, on a
    /// high-contrast LDR map, for exponents at and between the levels up to 1024: the mean
    /// error is at most one 8-bit level (1/255) per channel.
    #[test]
    fn glossy_lookups_are_within_one_level_of_brute_force_on_a_high_contrast_map() {
        let env = Environment::new(grid_map(96));
        let reference = LobeReference::new(env.base());
        let p = env.prefiltered();
        let dirs = sphere_directions(64);
        let mut report = String::new();
        let mut worst = 0.0f64;
        for n in [1.0, 3.0, 8.0, 16.0, 40.0, 64.0, 100.0, 128.0, 256.0, 400.0, 512.0, 700.0, 1024.0f32] {
            let lod = lod_for_exponent(n);
            let errors: Vec<f64> = dirs
                .par_iter()
                .map(|&d| {
                    let want = reference.integral(d, n);
                    let got = p.sample(d, lod);
                    (got - want).to_array().iter().map(|e| 255.0 * e.abs() as f64).sum::<f64>() / 3.0
                })
                .collect();
            let mean = errors.iter().sum::<f64>() / errors.len() as f64;
            worst = worst.max(mean);
            report += &format!("n = {n}: mean {mean:.3} levels\n");
        }
        println!("{report}");
        assert!(worst <= 1.0, "mean error above one level:\n{report}");
    }

    #[test]
    fn lookups_agree_with_brute_force_integration() {
        let env = Environment::new(super::super::procedural_cube(32));
        let p = env.prefiltered();
        for n in [4096.0, 300.0, 64.0, 10.0, 1.0] {
            let lod = lod_for_exponent(n);
            for d in [Vec3::new(0.4, 0.8, 0.5), Vec3::new(-0.3, -0.6, 0.7), Vec3::new(0.9, 0.05, -0.3)] {
                let reference = lobe_integral(env.base(), d, n);
                let got = p.sample(d.normalize(), lod);
                let err = (got - reference).max_channel().abs() / reference.max_channel();
                assert!(err < 0.1, "n = {n}, d = {d}: {got:?} vs {reference:?}");
            }
        }
    }
}
