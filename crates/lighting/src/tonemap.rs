//! Exposure and tone mapping: the last step before a linear image is encoded for a display.
//!
//! The lecture's colours are linear and its scenes stay in [0, 1], so the lecture's output
//! step is a clamp ([`ToneMap::None`], the default). Scenes lit in real units (a glTF lit
//! with lux and candela, a bright HDR environment) go far beyond 1; exposure and a tone
//! curve bring them into the display's range. With `c` the linear colour of a pixel:
//!
//! ```text
//! exposure:          c' = c · 2^EV
//! none:              clamp(c', 0, 1)                                  (the lecture's)
//! reinhard:          c' / (1 + c')                                    (per channel)
//! aces:              clamp(M_out · fit(M_in · c' / 0.6), 0, 1)         (Stephen Hill's fit of
//!                    the ACES RRT + ODT, with three.js's 1/0.6 exposure normalisation:
//!                    fit(v) = (v·(v + 0.0245786) − 0.000090537)
//!                           / (v·(0.983729·v + 0.4329510) + 0.238081))
//! khronos-neutral:   the Khronos PBR Neutral operator: below 0.76 colours are kept (after a
//!                    small toe that lifts near-black by at most 0.04), above it the peak is
//!                    compressed to 1 − 0.24² / (peak − 0.52) and the colour desaturated
//!                    toward it by 1 − 1 / (0.15·(peak − new peak) + 1)
//! agx:               Troy Sobotka's AgX as Blender, Filament and three.js ship it: Rec. 2020
//!                    primaries, the inset matrix, log₂ over [−12.47393, 4.026069] EV,
//!                    the sixth-order sigmoid fit, the outset matrix, a 2.2 power, back to
//!                    Rec. 709 and clamped
//! ```
//!
//! The result is display-linear in [0, 1]; the sRGB transfer function (or none) follows in
//! the encoder. Every operator maps NaN to 0 and +∞ to its white, so no input can make a
//! non-finite output. The operators are those of three.js (`NoToneMapping` clamps,
//! `ReinhardToneMapping`, `ACESFilmicToneMapping`, `NeutralToneMapping`, `AgXToneMapping`)
//! and of the Khronos glTF sample viewer, so an image exposed and tone-mapped here can be
//! compared with theirs.

use crate::Rgb;

/// A tone-mapping operator (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ToneMap {
    /// Clamp to [0, 1]: the lecture's output, and the default.
    #[default]
    None,
    /// `c / (1 + c)` per channel.
    Reinhard,
    /// Stephen Hill's ACES fit (RRT + ODT), as three.js's `ACESFilmicToneMapping`.
    Aces,
    /// The Khronos PBR Neutral operator.
    KhronosNeutral,
    /// AgX (Blender's default view transform since 4.0), as three.js's `AgXToneMapping`.
    Agx,
}

impl ToneMap {
    /// The display-linear colour, in [0, 1], of the (already exposed) linear colour `c`.
    pub fn apply(self, c: Rgb) -> Rgb {
        let c = Rgb::new(sanitize(c.r), sanitize(c.g), sanitize(c.b));
        match self {
            ToneMap::None => c.clamp01(),
            ToneMap::Reinhard => Rgb::new(reinhard(c.r), reinhard(c.g), reinhard(c.b)),
            ToneMap::Aces => aces(c),
            ToneMap::KhronosNeutral => khronos_neutral(c),
            ToneMap::Agx => agx(c),
        }
    }
}

/// What the display step does to a linear image: exposure, then a tone curve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Display {
    /// Exposure in stops: colours are multiplied by `2^exposure`.
    pub exposure: f32,
    /// The tone curve applied after the exposure.
    pub tone_map: ToneMap,
}

impl Display {
    /// The lecture's display step: no exposure change, a clamp.
    pub const LECTURE: Display = Display { exposure: 0.0, tone_map: ToneMap::None };

    /// The largest exposure, in stops, either way: `2^±64` keeps every finite f32 colour
    /// finite or zero after scaling, and no real scene needs more.
    pub const MAX_EXPOSURE: f32 = 64.0;

    /// The display step with `exposure` stops and `tone_map`.
    pub fn new(exposure: f32, tone_map: ToneMap) -> Display {
        Display { exposure, tone_map }
    }

    /// Whether this is the lecture's plain clamp (what the encoder does anyway).
    pub fn is_lecture(&self) -> bool {
        self.exposure == 0.0 && self.tone_map == ToneMap::None
    }

    /// The factor `2^exposure`.
    pub fn scale(&self) -> f32 {
        self.exposure.clamp(-Display::MAX_EXPOSURE, Display::MAX_EXPOSURE).exp2()
    }

    /// The display-linear colour, in [0, 1], of the linear colour `c`.
    pub fn map(&self, c: Rgb) -> Rgb {
        // `apply` maps NaN to 0 and +∞ (also from an overflowing scale) to white.
        self.tone_map.apply(c * self.scale())
    }

    /// Applies [`Display::map`] to every colour of `pixels`.
    pub fn map_all(&self, pixels: &mut [Rgb]) {
        for p in pixels {
            *p = self.map(*p);
        }
    }
}

/// NaN and negative values are 0, +∞ the largest finite value.
#[inline]
fn sanitize(x: f32) -> f32 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, f32::MAX)
    }
}

#[inline]
fn reinhard(x: f32) -> f32 {
    // x / (1 + x) would be ∞/∞ at the largest values; 1 is the limit there.
    if x >= 1e30 {
        1.0
    } else {
        x / (1.0 + x)
    }
}

/// `m · c` for a row-major 3×3 matrix.
#[inline]
fn mul(m: &[[f32; 3]; 3], c: Rgb) -> Rgb {
    let row = |r: &[f32; 3]| r[0] * c.r + r[1] * c.g + r[2] * c.b;
    Rgb::new(row(&m[0]), row(&m[1]), row(&m[2]))
}

/// Linear sRGB to the ACES fit's working space (sRGB → XYZ → D60 → AP1, with the RRT's
/// saturation), rows.
const ACES_IN: [[f32; 3]; 3] =
    [[0.59719, 0.35458, 0.04823], [0.07600, 0.90834, 0.01566], [0.02840, 0.13383, 0.83777]];
/// Back from the ODT's output to linear sRGB, rows.
const ACES_OUT: [[f32; 3]; 3] =
    [[1.60475, -0.53108, -0.07367], [-0.10208, 1.10813, -0.00605], [-0.00327, -0.07276, 1.07602]];

fn aces(c: Rgb) -> Rgb {
    // The fit tends to 1/0.983729 for large v; beyond 1e6 it has reached it to f32 precision
    // (and the products would overflow).
    let fit = |v: f32| {
        let v = v.min(1e6);
        (v * (v + 0.024_578_6) - 0.000_090_537) / (v * (0.983_729 * v + 0.432_951) + 0.238_081)
    };
    let v = mul(&ACES_IN, c * (1.0 / 0.6));
    mul(&ACES_OUT, Rgb::new(fit(v.r), fit(v.g), fit(v.b))).clamp01()
}

fn khronos_neutral(c: Rgb) -> Rgb {
    const START: f32 = 0.8 - 0.04;
    const DESATURATION: f32 = 0.15;
    let x = c.r.min(c.g).min(c.b);
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    let c = Rgb::new(c.r - offset, c.g - offset, c.b - offset);
    let peak = c.max_channel();
    if peak < START {
        return c.clamp01();
    }
    let d = 1.0 - START;
    let new_peak = 1.0 - d * d / (peak + d - START);
    // peak ≥ 0.76 here, so the division is safe; a huge peak gives new_peak → 1, g → 1.
    let scaled = c * (new_peak / peak);
    let g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0);
    scaled.lerp(Rgb::splat(new_peak), g).clamp01()
}

/// Linear Rec. 709 (sRGB primaries) to linear Rec. 2020, rows.
const REC709_TO_REC2020: [[f32; 3]; 3] =
    [[0.6274, 0.3293, 0.0433], [0.0691, 0.9195, 0.0113], [0.0164, 0.0880, 0.8956]];
/// Linear Rec. 2020 to linear Rec. 709, rows.
const REC2020_TO_REC709: [[f32; 3]; 3] =
    [[1.6605, -0.5876, -0.0728], [-0.1246, 1.1329, -0.0083], [-0.0182, -0.1006, 1.1187]];
/// AgX's inset (toward the achromatic axis), rows.
const AGX_INSET: [[f32; 3]; 3] = [
    [0.856_627_15, 0.095_121_24, 0.048_251_606],
    [0.137_318_97, 0.761_242, 0.101_439_04],
    [0.111_898_21, 0.076_799_42, 0.811_302_4],
];
/// AgX's outset, rows.
const AGX_OUTSET: [[f32; 3]; 3] = [
    [1.127_100_6, -0.110_606_64, -0.016_493_939],
    [-0.141_329_76, 1.157_823_7, -0.016_493_939],
    [-0.141_329_76, -0.110_606_64, 1.251_936_4],
];

fn agx(c: Rgb) -> Rgb {
    const MIN_EV: f32 = -12.473_93;
    const MAX_EV: f32 = 4.026_069;
    // The sigmoid, a polynomial fit of AgX's default contrast curve over [0, 1].
    let contrast = |x: f32| {
        let x2 = x * x;
        let x4 = x2 * x2;
        15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2 + 0.1191 * x - 0.00232
    };
    let log = |v: f32| ((v.max(1e-10).log2() - MIN_EV) / (MAX_EV - MIN_EV)).clamp(0.0, 1.0);
    let v = mul(&AGX_INSET, mul(&REC709_TO_REC2020, c));
    let v = Rgb::new(contrast(log(v.r)), contrast(log(v.g)), contrast(log(v.b)));
    let v = mul(&AGX_OUTSET, v);
    let v = Rgb::new(v.r.max(0.0).powf(2.2), v.g.max(0.0).powf(2.2), v.b.max(0.0).powf(2.2));
    mul(&REC2020_TO_REC709, v).clamp01()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Rgb, b: [f32; 3], tol: f32) -> bool {
        (a.r - b[0]).abs() <= tol && (a.g - b[1]).abs() <= tol && (a.b - b[2]).abs() <= tol
    }

    #[test]
    fn none_is_the_lecture_clamp() {
        assert_eq!(ToneMap::None.apply(Rgb::new(-1.0, 0.25, 7.0)), Rgb::new(0.0, 0.25, 1.0));
        assert!(Display::LECTURE.is_lecture());
        assert_eq!(Display::LECTURE.map(Rgb::new(0.5, 2.0, 0.125)), Rgb::new(0.5, 1.0, 0.125));
    }

    #[test]
    fn exposure_is_a_power_of_two() {
        let d = Display::new(1.0, ToneMap::None);
        assert_eq!(d.map(Rgb::splat(0.25)), Rgb::splat(0.5));
        let d = Display::new(-2.0, ToneMap::Reinhard);
        // 4 · 2^-2 = 1 → 1 / (1 + 1)
        assert_eq!(d.map(Rgb::splat(4.0)), Rgb::splat(0.5));
        assert_eq!(Display::new(0.5, ToneMap::None).scale(), 2f32.sqrt());
    }

    #[test]
    fn reinhard_curve() {
        let t = ToneMap::Reinhard;
        assert_eq!(t.apply(Rgb::new(0.0, 1.0, 3.0)), Rgb::new(0.0, 0.5, 0.75));
        assert_eq!(t.apply(Rgb::splat(f32::INFINITY)), Rgb::WHITE);
    }

    // Expected values below were computed independently, in double precision, from the
    // published formulas (module docs).
    #[test]
    fn aces_curve() {
        let t = ToneMap::Aces;
        assert_eq!(t.apply(Rgb::BLACK).max_channel(), 0.0, "black stays black (clamped)");
        // Grey stays (nearly) grey: the matrices' rows sum to ≈ 1.
        assert!(close(t.apply(Rgb::splat(0.18)), [0.2131, 0.2131, 0.2131], 1e-3));
        assert!(close(t.apply(Rgb::splat(1.0)), [0.7634, 0.7634, 0.7634], 1e-3));
        assert!(close(t.apply(Rgb::splat(1000.0)), [1.0, 1.0, 1.0], 1e-3));
        // Monotonic in grey.
        let mut last = -1.0;
        for i in 0..200 {
            let y = t.apply(Rgb::splat(i as f32 * 0.05)).g;
            assert!(y >= last);
            last = y;
        }
    }

    #[test]
    fn khronos_neutral_curve() {
        let t = ToneMap::KhronosNeutral;
        // Below the start of compression, colours only lose the toe's offset.
        let c = t.apply(Rgb::new(0.5, 0.3, 0.1));
        assert!(close(c, [0.46, 0.26, 0.06], 1e-6), "{c:?}");
        // Near black: offset = x − 6.25·x², so a grey 0.04 becomes 6.25·0.04² = 0.01.
        assert!(close(t.apply(Rgb::splat(0.04)), [0.01, 0.01, 0.01], 1e-6));
        // Grey 1: peak 0.96, new peak 1 − 0.0576/0.44 = 0.869091, g = 1 − 1/(0.15·0.090909 + 1).
        assert!(close(t.apply(Rgb::splat(1.0)), [0.869_091, 0.869_091, 0.869_091], 1e-5));
        assert!(close(t.apply(Rgb::splat(1e30)), [1.0, 1.0, 1.0], 1e-6));
        // A saturated bright red is desaturated toward its peak.
        let r = t.apply(Rgb::new(4.0, 0.0, 0.0));
        assert!(r.r > 0.9 && r.g > 0.0 && r.g == r.b, "{r:?}");
    }

    #[test]
    fn agx_curve() {
        let t = ToneMap::Agx;
        // Middle grey and white, from the formula in double precision.
        assert!(
            close(t.apply(Rgb::splat(0.18)), [0.2145, 0.2145, 0.2145], 1e-3),
            "{:?}",
            t.apply(Rgb::splat(0.18))
        );
        assert!(
            close(t.apply(Rgb::splat(1.0)), [0.5901, 0.5901, 0.5901], 1e-3),
            "{:?}",
            t.apply(Rgb::splat(1.0))
        );
        // Black is (nearly) black, huge values white.
        assert!(t.apply(Rgb::BLACK).max_channel() < 1e-3);
        assert!(close(t.apply(Rgb::splat(1e6)), [0.9969, 0.9969, 0.9969], 1e-3));
    }

    #[test]
    fn every_operator_is_finite_and_in_range() {
        const ALL: [ToneMap; 5] =
            [ToneMap::None, ToneMap::Reinhard, ToneMap::Aces, ToneMap::KhronosNeutral, ToneMap::Agx];
        let inputs = [
            Rgb::new(f32::NAN, f32::INFINITY, f32::NEG_INFINITY),
            Rgb::splat(f32::MAX),
            Rgb::new(-5.0, 0.5, 3e38),
            Rgb::splat(1e-30),
        ];
        for t in ALL {
            for &c in &inputs {
                for ev in [-64.0, 0.0, 64.0] {
                    let o = Display::new(ev, t).map(c);
                    assert!(o.is_finite(), "{t:?} {c:?} {ev}: {o:?}");
                    assert!(o.r >= 0.0 && o.r <= 1.0 && o.g >= 0.0 && o.g <= 1.0 && o.b >= 0.0 && o.b <= 1.0);
                }
            }
        }
    }
}
