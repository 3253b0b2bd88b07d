//! Toon shading: discrete colour steps for diffuse.
//!
//! ```text
//! Color    = M_a * S_ambient + Σ_lights (diffuse + specular)
//! diffuse  = M_d * S · L_k,      k = #{ i : t_i ≤ n·l }        (the band n·l falls in)
//! specular = M_s * S · [ max(0, v·r)^p ≥ t_s ]   where n·l > 0   (an optional hard band)
//! ```
//!
//! The diffuse term replaces Lambert's cosine `max(0, n·l)` by a step function of n·l: the
//! thresholds `t_1 < t_2 < … < t_{N−1}` cut n·l into N bands, and band k has the level L_k.
//! [`Toon::bands`]`(N)` cuts Lambert's range [0, 1] evenly, `t_i = i/N`, with levels
//! `L_k = k/(N − 1)`: the lowest band (including all of n·l ≤ 0) is unlit, the highest
//! is the full `M_d * S`. (For N = 1 the one level is 1: a flat, unshaded colour.) Explicit
//! thresholds and levels can be given instead ([`Toon::new`]). The specular band lights a
//! point fully with `M_s * S` where the Phong (or Blinn-Phong) lobe reaches `t_s`.
//!
//! Band edges are hard by default, as the lecture shows. With a [`softness`](Toon::softness)
//! `w > 0` each edge becomes a linear ramp between the neighbouring levels over
//! `t_i − w/2 ≤ n·l ≤ t_i + w/2` (and the specular band's edge likewise over its lobe value):
//! anti-aliased edges that do not depend on the image resolution.

use super::{ReflectionModel, Specular};
use crate::{Incident, Material, Rgb, Surface};
use illume_lane::{Lane, Vector};

/// The most diffuse bands a toon model can have.
pub const MAX_BANDS: usize = 16;

/// The optional hard specular band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToonSpecular {
    /// The lobe that is thresholded.
    pub lobe: Specular,
    /// t_s: the lobe value `(v·r)^p` (or `(n·h)^p`) from which the band is lit, in (0, 1].
    pub threshold: f32,
}

impl Default for ToonSpecular {
    /// The Phong lobe, lit from half its peak.
    fn default() -> ToonSpecular {
        ToonSpecular { lobe: Specular::Phong, threshold: 0.5 }
    }
}

/// The toon model: banded diffuse, an optional specular band, the usual ambient term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Toon {
    count: usize,
    thresholds: [f32; MAX_BANDS - 1],
    levels: [f32; MAX_BANDS],
    /// w: the width in n·l of the ramp at each band edge; 0 (the default) for hard edges.
    /// At most the smallest gap between two thresholds.
    pub softness: f32,
    /// The specular band, or `None` for none.
    pub specular: Option<ToonSpecular>,
}

impl Default for Toon {
    /// Three even bands and a specular band, hard edges.
    fn default() -> Toon {
        Toon::bands(3).expect("3 bands are valid")
    }
}

impl Toon {
    /// N even bands over Lambert's range: thresholds `i/N`, levels `k/(N − 1)` (see the
    /// module doc). `None` unless 1 ≤ N ≤ [`MAX_BANDS`].
    pub fn bands(n: usize) -> Option<Toon> {
        if !(1..=MAX_BANDS).contains(&n) {
            return None;
        }
        let mut t = Toon {
            count: n,
            thresholds: [0.0; MAX_BANDS - 1],
            levels: [0.0; MAX_BANDS],
            softness: 0.0,
            specular: Some(ToonSpecular::default()),
        };
        for i in 1..n {
            t.thresholds[i - 1] = i as f32 / n as f32;
        }
        for k in 0..n {
            t.levels[k] = if n == 1 { 1.0 } else { k as f32 / (n - 1) as f32 };
        }
        Some(t)
    }

    /// Explicit bands: `thresholds` in n·l, strictly increasing within (−1, 1), and one more
    /// level than thresholds, each ≥ 0 and finite. The error says what is wrong.
    pub fn new(thresholds: &[f32], levels: &[f32]) -> Result<Toon, String> {
        if levels.is_empty() || levels.len() > MAX_BANDS {
            return Err(format!("needs 1 to {MAX_BANDS} levels, not {}", levels.len()));
        }
        if thresholds.len() + 1 != levels.len() {
            return Err(format!(
                "needs one threshold fewer than levels: {} thresholds for {} levels",
                thresholds.len(),
                levels.len()
            ));
        }
        if let Some(t) = thresholds.iter().find(|t| !(**t > -1.0 && **t < 1.0)) {
            return Err(format!("thresholds are values of n·l in (−1, 1), not {t}"));
        }
        if thresholds.windows(2).any(|w| w[0] >= w[1]) {
            return Err("thresholds must be strictly increasing".into());
        }
        if let Some(l) = levels.iter().find(|l| !(l.is_finite() && **l >= 0.0)) {
            return Err(format!("levels must be finite and ≥ 0, not {l}"));
        }
        let mut t = Toon::bands(1).expect("1 band is valid");
        t.count = levels.len();
        t.thresholds[..thresholds.len()].copy_from_slice(thresholds);
        t.levels[..levels.len()].copy_from_slice(levels);
        Ok(t)
    }

    /// The thresholds t_1 … t_{N−1}.
    pub fn thresholds(&self) -> &[f32] {
        &self.thresholds[..self.count - 1]
    }

    /// The levels L_0 … L_{N−1}.
    pub fn levels(&self) -> &[f32] {
        &self.levels[..self.count]
    }

    /// The largest softness the thresholds allow (the smallest gap between two of them;
    /// 1 with fewer than two thresholds).
    pub fn max_softness(&self) -> f32 {
        self.thresholds().windows(2).map(|w| w[1] - w[0]).fold(1.0, f32::min)
    }

    /// The diffuse level for `n_dot_l`: L_k of its band, ramped near an edge when soft.
    #[inline(always)]
    pub fn level<L: Lane>(&self, n_dot_l: L) -> L {
        let t = self.thresholds();
        let lv = |k: usize| L::splat(self.levels[k]);
        // Per lane: k, the band (how many thresholds are ≤ n·l), as L_k, and the edges
        // t_{k−1} below and t_k above (±∞ where there is none) with the levels on each side.
        let mut level = lv(0);
        let (mut below, mut below_lo, mut below_hi) = (L::splat(f32::NEG_INFINITY), lv(0), lv(0));
        for (i, &ti) in t.iter().enumerate() {
            let passed = n_dot_l.ge(L::splat(ti));
            level = L::select(passed, lv(i + 1), level);
            below = L::select(passed, L::splat(ti), below);
            below_lo = L::select(passed, lv(i), below_lo);
            below_hi = L::select(passed, lv(i + 1), below_hi);
        }
        let half = 0.5 * self.softness;
        if half <= 0.0 {
            return level;
        }
        let (mut above, mut above_lo, mut above_hi) = (L::splat(f32::INFINITY), lv(0), lv(0));
        for (i, &ti) in t.iter().enumerate().rev() {
            let ahead = L::splat(ti).gt(n_dot_l);
            above = L::select(ahead, L::splat(ti), above);
            above_lo = L::select(ahead, lv(i), above_lo);
            above_hi = L::select(ahead, lv(i + 1), above_hi);
        }
        let soft = L::splat(self.softness);
        let half = L::splat(half);
        // Just above the edge below, or else just below the edge above: ramp across it.
        let f = L::splat(0.5) - (above - n_dot_l) / soft;
        let level = L::select(half.gt(above - n_dot_l), above_lo + (above_hi - above_lo) * f, level);
        let f = L::splat(0.5) + (n_dot_l - below) / soft;
        L::select(half.gt(n_dot_l - below), below_lo + (below_hi - below_lo) * f, level)
    }

    /// The specular band's weight, 0 or 1 (between the two on a soft edge).
    #[inline(always)]
    fn specular_weight<L: Lane>(
        &self,
        material: &Material<L>,
        surface: &Surface<L>,
        light: &Incident<L>,
        n_dot_l: L,
    ) -> L {
        let zero = L::splat(0.0);
        let Some(spec) = self.specular else { return zero };
        let lit = n_dot_l.gt(zero);
        if !L::any(lit) {
            return zero;
        }
        let lobe = spec.lobe.lobe(surface, light.to_light, n_dot_l, material.shininess);
        let weight = if self.softness > 0.0 {
            ((lobe - L::splat(spec.threshold)) / L::splat(self.softness) + L::splat(0.5)).clamp(0.0, 1.0)
        } else {
            L::select(lobe.ge(L::splat(spec.threshold)), L::splat(1.0), zero)
        };
        L::select(lit, weight, zero)
    }
}

impl ReflectionModel for Toon {
    /// `M_a * S_ambient`, as in the Phong illumination model: the unlit band's colour.
    #[inline(always)]
    fn ambient<L: Lane>(&self, material: &Material<L>, s_ambient: Rgb) -> Rgb<L> {
        material.ambient * Rgb::uniform(s_ambient)
    }

    #[inline(always)]
    fn direct<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>, light: &Incident<L>) -> Rgb<L> {
        let n_dot_l = surface.normal.dot(light.to_light);
        let diffuse = material.diffuse * light.color * self.level(n_dot_l);
        let spec = self.specular_weight(material, surface, light, n_dot_l);
        let with_band = diffuse + material.specular * light.color * spec;
        Rgb::select(spec.gt(L::splat(0.0)), with_band, diffuse)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn even_bands_step_at_i_over_n() {
        let t = Toon::bands(4).unwrap();
        assert_eq!(t.thresholds(), &[0.25, 0.5, 0.75]);
        assert_eq!(t.levels(), &[0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]);
        assert_eq!(t.level::<f32>(-0.7), 0.0);
        assert_eq!(t.level::<f32>(0.2499), 0.0);
        assert_eq!(t.level::<f32>(0.25), 1.0 / 3.0);
        assert_eq!(t.level::<f32>(0.7499), 2.0 / 3.0);
        assert_eq!(t.level::<f32>(0.75), 1.0);
        assert_eq!(t.level::<f32>(1.0), 1.0);
        assert_eq!(Toon::bands(1).unwrap().level::<f32>(-1.0), 1.0);
        assert!(Toon::bands(0).is_none() && Toon::bands(MAX_BANDS + 1).is_none());
    }

    #[test]
    fn soft_edges_ramp_only_near_thresholds() {
        let mut t = Toon::bands(2).unwrap();
        t.softness = 0.1;
        assert_eq!(t.level::<f32>(0.44), 0.0);
        assert_eq!(t.level::<f32>(0.56), 1.0);
        assert!((t.level::<f32>(0.5) - 0.5).abs() < 1e-6);
        assert!((t.level::<f32>(0.475) - 0.25).abs() < 1e-6);
        assert!((t.level::<f32>(0.525) - 0.75).abs() < 1e-6);
        // Monotonic across the ramp.
        let mut last = 0.0;
        for i in 0..=100 {
            let v = t.level::<f32>(0.4 + 0.002 * i as f32);
            assert!(v >= last);
            last = v;
        }
    }

    #[test]
    fn explicit_bands_are_validated() {
        let t = Toon::new(&[0.0, 0.6], &[0.1, 0.5, 1.0]).unwrap();
        assert_eq!(t.level::<f32>(-0.5), 0.1);
        assert_eq!(t.level::<f32>(0.3), 0.5);
        assert_eq!(t.level::<f32>(0.9), 1.0);
        assert!((t.max_softness() - 0.6).abs() < 1e-6);
        assert!(Toon::new(&[0.5], &[1.0]).is_err());
        assert!(Toon::new(&[0.6, 0.5], &[0.0, 0.5, 1.0]).is_err());
        assert!(Toon::new(&[1.0], &[0.0, 1.0]).is_err());
        assert!(Toon::new(&[0.5], &[0.0, f32::NAN]).is_err());
        assert!(Toon::new(&[], &[]).is_err());
    }

    #[test]
    fn diffuse_is_the_level_times_md_s_and_the_specular_band_is_hard() {
        let m = Material {
            ambient: Rgb::splat(0.1),
            diffuse: Rgb::new(0.8, 0.4, 0.2),
            specular: Rgb::splat(0.5),
            shininess: 10.0,
            ..Material::default()
        };
        let s = Rgb::new(1.0, 0.9, 0.8);
        let t = Toon::bands(3).unwrap();
        let surface = Surface { position: Vec3::ZERO, normal: Vec3::Y, to_eye: Vec3::Y };
        let at = |deg: f32| {
            let l = Vec3::new(deg.to_radians().sin(), deg.to_radians().cos(), 0.0);
            t.direct(&m, &surface, &Incident { to_light: l, color: s, distance: 1.0 })
        };
        // Head on: top band and the specular band (lobe = 1).
        assert_eq!(at(0.0), m.diffuse * s + m.specular * s);
        // 60°: n·l = 0.5, the middle band; r is at 60° from v = n: (v·r)^p = 0.5^10, no band.
        assert_eq!(at(60.0), m.diffuse * s * 0.5);
        // 80°: n·l = 0.17 < 1/3: unlit.
        assert_eq!(at(80.0), Rgb::BLACK);
        // The specular band's edge: with v = n, v·r = cos θ, so the Phong lobe cos(θ)^10 ≥ 0.5
        // ⟺ θ ≤ acos(0.5^0.1) ≈ 21.5°.
        let edge = 0.5f32.powf(0.1).acos().to_degrees();
        let spec = |deg: f32| at(deg).r - m.diffuse.r * s.r * t.level::<f32>(deg.to_radians().cos());
        assert!((spec(edge - 0.1) - 0.5).abs() < 1e-6);
        assert_eq!(spec(edge + 0.1), 0.0);
    }
}
