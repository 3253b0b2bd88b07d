//! SIMD over pixels: the one place that knows about vector types.
//!
//! The pixel loops are written once over a [`Lane`]: `f32` (one pixel, the scalar path) or
//! [`F32x8`] (eight pixels, `wide`'s portable `f32x8`: AVX when the build enables it, two
//! SSE halves on any x86-64, plain arrays elsewhere). Every operation here is an IEEE
//! operation with one rounding (add, sub, mul, div, sqrt, compare, select, floor, bit
//! moves; never a fused multiply-add), so a lane of `F32x8` computes exactly what `f32`
//! computes: the scalar and the SIMD path give the same image, bit for bit.
//!
//! [`pow`] is the specular exponent's `x^p = 2^(p·log₂x)` with polynomial `log₂` and `2^x`:
//! one code path for all lanes instead of eight calls to `powf`, within 2·10⁻⁶ of `powf`
//! for x in [0, 1].

use std::ops::{Add, Div, Mul, Neg, Sub};
pub use wide::{f32x8 as F32x8, i32x8 as I32x8};

/// Pixels per SIMD batch.
pub const LANES: usize = 8;

/// A number per pixel: `f32` for one pixel, [`F32x8`] for eight.
pub trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// Per-lane booleans.
    type Mask: Copy;
    /// Lanes in one value.
    const N: usize;
    /// Every lane `v`.
    fn splat(v: f32) -> Self;
    /// Lane `i` from `f(i)`.
    fn from_fn(f: impl FnMut(usize) -> f32) -> Self;
    /// Lane `i`.
    fn lane(self, i: usize) -> f32;
    /// √x per lane.
    fn sqrt(self) -> Self;
    /// The larger of each pair of lanes (`self` where either is NaN is not relied on).
    fn max(self, o: Self) -> Self;
    /// The smaller of each pair.
    fn min(self, o: Self) -> Self;
    /// Largest integer ≤ x, for |x| < 2³¹.
    fn floor(self) -> Self;
    /// `self > o`.
    fn gt(self, o: Self) -> Self::Mask;
    /// Finite (not NaN, not ±∞).
    fn finite(self) -> Self::Mask;
    /// Both masks.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// `t` where `m`, else `f`.
    fn select(m: Self::Mask, t: Self, f: Self) -> Self;
    /// Whether any lane of `m` is set.
    fn any(m: Self::Mask) -> bool;
    /// `2^n` for integral `n` in [−126, 127].
    fn exp2_int(n: Self) -> Self;
    /// For a positive normal `x`: `(m, e)` with `x = m·2^e`, `m` in [1, 2), `e` integral.
    fn split_exponent(self) -> (Self, Self);
}

impl Lane for f32 {
    type Mask = bool;
    const N: usize = 1;
    #[inline(always)]
    fn splat(v: f32) -> f32 {
        v
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f32) -> f32 {
        f(0)
    }
    #[inline(always)]
    fn lane(self, _i: usize) -> f32 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> f32 {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn max(self, o: f32) -> f32 {
        if self > o {
            self
        } else {
            o
        }
    }
    #[inline(always)]
    fn min(self, o: f32) -> f32 {
        if self < o {
            self
        } else {
            o
        }
    }
    #[inline(always)]
    fn floor(self) -> f32 {
        // Truncate, then step down for negatives: exact, and the same as the lanes below.
        let t = self as i32 as f32;
        if t > self {
            t - 1.0
        } else {
            t
        }
    }
    #[inline(always)]
    fn gt(self, o: f32) -> bool {
        self > o
    }
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a & b
    }
    #[inline(always)]
    fn select(m: bool, t: f32, f: f32) -> f32 {
        if m {
            t
        } else {
            f
        }
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn exp2_int(n: f32) -> f32 {
        f32::from_bits(((n as i32 + 127) << 23) as u32)
    }
    #[inline(always)]
    fn split_exponent(self) -> (f32, f32) {
        let bits = self.to_bits();
        let e = ((bits >> 23) & 0xff) as i32 - 127;
        (f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000), e as f32)
    }
}

impl Lane for F32x8 {
    type Mask = F32x8;
    const N: usize = LANES;
    #[inline(always)]
    fn splat(v: f32) -> F32x8 {
        F32x8::splat(v)
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f32) -> F32x8 {
        F32x8::new(std::array::from_fn(f))
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f32 {
        self.as_array()[i]
    }
    #[inline(always)]
    fn sqrt(self) -> F32x8 {
        F32x8::sqrt(self)
    }
    #[inline(always)]
    fn max(self, o: F32x8) -> F32x8 {
        // Written as a select so that it is the same operation as `f32::max` above.
        self.simd_gt(o).select(self, o)
    }
    #[inline(always)]
    fn min(self, o: F32x8) -> F32x8 {
        self.simd_lt(o).select(self, o)
    }
    #[inline(always)]
    fn floor(self) -> F32x8 {
        // Without SSE4.1 `f32x8::floor` calls libm per lane; truncation is one instruction.
        let t = self.trunc_int().round_float();
        t.simd_gt(self).select(t - F32x8::splat(1.0), t)
    }
    #[inline(always)]
    fn gt(self, o: F32x8) -> F32x8 {
        self.simd_gt(o)
    }
    #[inline(always)]
    fn finite(self) -> F32x8 {
        self.is_finite()
    }
    #[inline(always)]
    fn and(a: F32x8, b: F32x8) -> F32x8 {
        a & b
    }
    #[inline(always)]
    fn select(m: F32x8, t: F32x8, f: F32x8) -> F32x8 {
        m.select(t, f)
    }
    #[inline(always)]
    fn any(m: F32x8) -> bool {
        m.any()
    }
    #[inline(always)]
    fn exp2_int(n: F32x8) -> F32x8 {
        let bits = (n.round_int() + I32x8::splat(127)) << 23;
        wide::bytemuck::cast(bits)
    }
    #[inline(always)]
    fn split_exponent(self) -> (F32x8, F32x8) {
        let bits: I32x8 = wide::bytemuck::cast(self);
        let e: I32x8 = ((bits >> 23) & I32x8::splat(0xff)) - I32x8::splat(127);
        let m = (bits & I32x8::splat(0x007f_ffff)) | I32x8::splat(0x3f80_0000);
        (wide::bytemuck::cast(m), e.round_float())
    }
}

/// `x^p` for `x ≥ 0` and a uniform exponent `p ≥ 0`, with `0^p = 0` for `p > 0` and
/// `x^0 = 1` (as `powf`). Within 2·10⁻⁶ of `powf` for x in [0, 1].
#[inline(always)]
pub fn pow<L: Lane>(x: L, p: f32) -> L {
    if p == 0.0 {
        return L::splat(1.0);
    }
    let positive = x.gt(L::splat(0.0));
    // log₂x = e + ln(m)/ln 2 with m in [√½, √2) and ln m = 2·atanh(s), s = (m−1)/(m+1).
    let (m, e) = x.max(L::splat(f32::MIN_POSITIVE)).split_exponent();
    let big = m.gt(L::splat(std::f32::consts::SQRT_2));
    let m = L::select(big, m * L::splat(0.5), m);
    let e = L::select(big, e + L::splat(1.0), e);
    let s = (m - L::splat(1.0)) / (m + L::splat(1.0));
    let s2 = s * s;
    let series = L::splat(1.0)
        + s2 * (L::splat(1.0 / 3.0)
            + s2 * (L::splat(1.0 / 5.0) + s2 * (L::splat(1.0 / 7.0) + s2 * L::splat(1.0 / 9.0))));
    let log2x = e + s * series * L::splat(2.0 * std::f32::consts::LOG2_E);
    // 2^t = 2^n · 2^f with n = ⌊t⌋ and f in [0, 1): Taylor series of e^(f·ln 2) to degree 7.
    let t = (L::splat(p) * log2x).max(L::splat(-126.0)).min(L::splat(127.0));
    let n = t.floor();
    let g = (t - n) * L::splat(std::f32::consts::LN_2);
    let mut poly = L::splat(1.0 / 5040.0);
    for c in [1.0 / 720.0, 1.0 / 120.0, 1.0 / 24.0, 1.0 / 6.0, 0.5, 1.0, 1.0] {
        poly = poly * g + L::splat(c);
    }
    L::select(positive, poly * L::exp2_int(n), L::splat(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pow_stays_close_to_powf() {
        let mut worst = 0.0f32;
        for p in [0.5f32, 1.0, 2.0, 5.0, 20.0, 40.0, 60.0, 128.0, 500.0, 2000.0] {
            for i in 0..=20_000 {
                let x = i as f32 / 20_000.0;
                let got = pow(x, p);
                let want = x.powf(p);
                worst = worst.max((got - want).abs());
                assert!((got - want).abs() <= 2e-6, "{x}^{p}: {got} vs {want}");
            }
        }
        assert!(worst < 1.0 / 255.0);
        assert_eq!(pow(0.0f32, 0.0), 1.0);
        assert_eq!(pow(0.3f32, 0.0), 1.0);
        assert_eq!(pow(0.0f32, 3.0), 0.0);
        assert_eq!(pow(-0.5f32, 3.0), 0.0);
    }

    #[test]
    fn lanes_compute_what_scalars_compute() {
        let xs: [f32; 8] = [0.0, 1e-30, 0.1, 0.5, 0.7072, 0.99, 1.0, 1.0001];
        for p in [0.0f32, 1.0, 7.5, 40.0, 900.0] {
            let v = pow(F32x8::new(xs), p).to_array();
            for (x, got) in xs.iter().zip(v) {
                assert_eq!(got.to_bits(), pow(*x, p).to_bits(), "{x}^{p}");
            }
        }
        let a = F32x8::new([1.5, -2.0, 0.0, 3.0, f32::INFINITY, -0.0, 7.0, 0.25]);
        let b = F32x8::splat(0.5);
        for i in 0..8 {
            let (x, y) = (a.lane(i), 0.5f32);
            assert_eq!(Lane::max(a, b).lane(i), Lane::max(x, y));
            assert_eq!(Lane::min(a, b).lane(i), Lane::min(x, y));
            assert_eq!((a / b).lane(i), x / y);
            assert_eq!(Lane::sqrt(a).lane(i).to_bits(), Lane::sqrt(x).to_bits());
            assert_eq!(Lane::floor(a).lane(i), Lane::floor(x));
        }
    }
}
