//! The lane types over AVX2's 256-bit registers: one instruction per eight lanes, where the
//! portable [`F32x8`](super::F32x8) of the default build takes two SSE instructions.
//!
//! **Soundness.** An AVX2 instruction on a CPU without AVX2 is undefined behaviour, so the
//! types of this module are private to the crate and only ever exist inside
//! [`with_avx2`]'s function, which the pixel loops enter with an [`Avx2`] token, and a token
//! is only made where the CPU has AVX2 and the scalar extensions its functions are also
//! compiled for, BMI1, BMI2, LZCNT and POPCNT ([`Avx2::detect`]; the two
//! `#[target_feature]` lists below name the same set). That is the whole of the module's
//! invariant; the constructors check it in debug builds. Every operation is the IEEE
//! operation of [`F32x8`](super::F32x8)'s (no fused multiply-add, the same conversions and
//! the same masks), so the bits of each lane are those of the portable path.
#![allow(unsafe_code)]

use super::{Int8, Kernel, Lane, Simd8, Vec3s, WithLanes, LANES};
use std::arch::x86_64::*;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Sub};

/// Proof that this CPU has AVX2: the only way into the AVX2 instance of a pixel loop.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2(());

impl Avx2 {
    /// The token, where the CPU has AVX2 and the scalar extensions the AVX2 functions are
    /// also compiled for: BMI1, BMI2, LZCNT and POPCNT (every AVX2 CPU has them; they give
    /// setup's scalar code, which runs in the same functions, its shorter encodings).
    #[inline]
    pub(crate) fn detect() -> Option<Avx2> {
        let has = is_x86_feature_detected!("avx2")
            && is_x86_feature_detected!("bmi1")
            && is_x86_feature_detected!("bmi2")
            && is_x86_feature_detected!("lzcnt")
            && is_x86_feature_detected!("popcnt");
        has.then_some(Avx2(()))
    }
}

/// `work.run()` on the AVX2 lanes, compiled for AVX2 (and BMI1, BMI2, LZCNT, POPCNT): `run`
/// and all it inlines (the pixel loops are `#[inline(always)]` down to each lane operation)
/// use 256-bit registers.
#[inline(always)]
pub(crate) fn with_avx2<T: WithLanes>(_proof: Avx2, work: T) -> T::Output {
    #[target_feature(enable = "avx2,bmi1,bmi2,lzcnt,popcnt")]
    fn run<T: WithLanes>(work: T) -> T::Output {
        work.run::<F32x8Avx2>()
    }
    // SAFETY: the token exists, so the CPU has AVX2, BMI1, BMI2, LZCNT and POPCNT.
    unsafe { run(work) }
}

#[inline(always)]
fn checked() {
    debug_assert!(Avx2::detect().is_some(), "an AVX2 lane outside with_avx2");
}

/// Eight `f32` lanes in one AVX register.
#[derive(Clone, Copy)]
#[repr(transparent)]
pub(crate) struct F32x8Avx2(__m256);

/// Eight `i32` lanes in one AVX2 register.
#[derive(Clone, Copy)]
#[repr(transparent)]
pub(crate) struct I32x8Avx2(__m256i);

// SAFETY (every `unsafe` block below): a value of these types only exists where the CPU has
// AVX2 (module docs), and the intrinsics used need nothing else; loads and stores go through
// `bytemuck`'s safe views, not pointers.

impl std::fmt::Debug for F32x8Avx2 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.as_array().fmt(f)
    }
}

impl Default for F32x8Avx2 {
    #[inline(always)]
    fn default() -> F32x8Avx2 {
        F32x8Avx2::splat(0.0)
    }
}

impl PartialEq for F32x8Avx2 {
    #[inline(always)]
    fn eq(&self, o: &F32x8Avx2) -> bool {
        self.as_array() == o.as_array()
    }
}

macro_rules! binary {
    ($trait:ident, $f:ident, $t:ident, $op:ident) => {
        impl $trait for $t {
            type Output = $t;
            #[inline(always)]
            fn $f(self, o: $t) -> $t {
                $t(unsafe { $op(self.0, o.0) })
            }
        }
    };
}

binary!(Add, add, F32x8Avx2, _mm256_add_ps);
binary!(Sub, sub, F32x8Avx2, _mm256_sub_ps);
binary!(Mul, mul, F32x8Avx2, _mm256_mul_ps);
binary!(Div, div, F32x8Avx2, _mm256_div_ps);
binary!(Add, add, I32x8Avx2, _mm256_add_epi32);
binary!(BitAnd, bitand, I32x8Avx2, _mm256_and_si256);
binary!(BitOr, bitor, I32x8Avx2, _mm256_or_si256);

impl Neg for F32x8Avx2 {
    type Output = F32x8Avx2;
    /// The sign bit flipped, as `f32`'s negation (and `wide`'s).
    #[inline(always)]
    fn neg(self) -> F32x8Avx2 {
        F32x8Avx2(unsafe { _mm256_xor_ps(self.0, _mm256_set1_ps(-0.0)) })
    }
}

impl F32x8Avx2 {
    /// Each lane truncated toward zero (`0x8000_0000` where out of range, as SSE's).
    #[inline(always)]
    fn trunc_int(self) -> I32x8Avx2 {
        I32x8Avx2(unsafe { _mm256_cvttps_epi32(self.0) })
    }
}

impl Lane for F32x8Avx2 {
    type Mask = F32x8Avx2;
    type Vec3 = Vec3s<F32x8Avx2>;
    const N: usize = LANES;
    #[inline(always)]
    fn splat(v: f32) -> F32x8Avx2 {
        checked();
        F32x8Avx2(unsafe { _mm256_set1_ps(v) })
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f32) -> F32x8Avx2 {
        <F32x8Avx2 as Simd8>::new(std::array::from_fn(f))
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f32 {
        self.as_array()[i]
    }
    #[inline(always)]
    fn array(self) -> [f32; LANES] {
        *self.as_array()
    }
    #[inline(always)]
    fn ints(self) -> [i32; LANES] {
        wide::bytemuck::cast(self.trunc_int().0)
    }
    #[inline(always)]
    fn sqrt(self) -> F32x8Avx2 {
        F32x8Avx2(unsafe { _mm256_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn max(self, o: F32x8Avx2) -> F32x8Avx2 {
        // `vmaxps` is `self > o ? self : o` per lane (the second operand where either is
        // NaN, or both are zeros): the select the trait asks for, in one instruction where
        // LLVM left the compare and the blend.
        F32x8Avx2(unsafe { _mm256_max_ps(self.0, o.0) })
    }
    #[inline(always)]
    fn min(self, o: F32x8Avx2) -> F32x8Avx2 {
        // `vminps` is `self < o ? self : o` per lane, as `vmaxps` above.
        F32x8Avx2(unsafe { _mm256_min_ps(self.0, o.0) })
    }
    #[inline(always)]
    fn floor(self) -> F32x8Avx2 {
        let t = self.trunc_int().to_float();
        Lane::select(t.gt(self), t - F32x8Avx2::splat(1.0), t)
    }
    #[inline(always)]
    fn trunc(self) -> F32x8Avx2 {
        self.trunc_int().to_float()
    }
    #[inline(always)]
    fn gt(self, o: F32x8Avx2) -> F32x8Avx2 {
        F32x8Avx2(unsafe { _mm256_cmp_ps::<_CMP_GT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn ge(self, o: F32x8Avx2) -> F32x8Avx2 {
        F32x8Avx2(unsafe { _mm256_cmp_ps::<_CMP_GE_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn finite(self) -> F32x8Avx2 {
        // The exponent not all ones.
        let exponent = I32x8Avx2::splat(0x7f80_0000);
        let e = self.to_bits() & exponent;
        F32x8Avx2(unsafe { _mm256_xor_ps(e.eq(exponent).bits_to_float().0, F32x8Avx2::all_set().0) })
    }
    #[inline(always)]
    fn all_set() -> F32x8Avx2 {
        I32x8Avx2::splat(-1).bits_to_float()
    }
    #[inline(always)]
    fn and(a: F32x8Avx2, b: F32x8Avx2) -> F32x8Avx2 {
        F32x8Avx2(unsafe { _mm256_and_ps(a.0, b.0) })
    }
    #[inline(always)]
    fn select(m: F32x8Avx2, t: F32x8Avx2, f: F32x8Avx2) -> F32x8Avx2 {
        // Masks are all ones or zero per lane, so blending on the sign bit is the bitwise
        // select of the portable path.
        F32x8Avx2(unsafe { _mm256_blendv_ps(f.0, t.0, m.0) })
    }
    #[inline(always)]
    fn any(m: F32x8Avx2) -> bool {
        m.bitmask() != 0
    }
    #[inline(always)]
    fn all(m: F32x8Avx2) -> bool {
        m.bitmask() == 0xff
    }
    #[inline(always)]
    fn exp2_int(n: F32x8Avx2) -> F32x8Avx2 {
        let rounded = I32x8Avx2(unsafe { _mm256_cvtps_epi32(n.0) });
        let biased = rounded + I32x8Avx2::splat(127);
        I32x8Avx2(unsafe { _mm256_slli_epi32::<23>(biased.0) }).bits_to_float()
    }
    #[inline(always)]
    fn split_exponent(self) -> (F32x8Avx2, F32x8Avx2) {
        let bits = self.to_bits();
        let shifted = I32x8Avx2(unsafe { _mm256_srli_epi32::<23>(bits.0) });
        let e = (shifted & I32x8Avx2::splat(0xff)) + I32x8Avx2::splat(-127);
        let m = (bits & I32x8Avx2::splat(0x007f_ffff)) | I32x8Avx2::splat(0x3f80_0000);
        (m.bits_to_float(), e.to_float())
    }
}

impl Simd8 for F32x8Avx2 {
    type Int = I32x8Avx2;
    #[inline(always)]
    fn new(v: [f32; LANES]) -> F32x8Avx2 {
        checked();
        F32x8Avx2(wide::bytemuck::cast(v))
    }
    #[inline(always)]
    fn as_array(&self) -> &[f32; LANES] {
        wide::bytemuck::cast_ref(&self.0)
    }
    #[inline(always)]
    fn as_array_mut(&mut self) -> &mut [f32; LANES] {
        wide::bytemuck::cast_mut(&mut self.0)
    }
    #[inline(always)]
    fn lt(self, o: F32x8Avx2) -> F32x8Avx2 {
        F32x8Avx2(unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn bitmask(self) -> u32 {
        (unsafe { _mm256_movemask_ps(self.0) }) as u32
    }
    #[inline(always)]
    fn to_bits(self) -> I32x8Avx2 {
        I32x8Avx2(unsafe { _mm256_castps_si256(self.0) })
    }
    #[inline(always)]
    fn store_rgb(
        r: F32x8Avx2,
        g: F32x8Avx2,
        b: F32x8Avx2,
        bits: u32,
        lo: &mut [[f32; 3]; 4],
        hi: &mut [[f32; 3]; 4],
    ) {
        // Bit k of `bits` as an all-ones lane k.
        let lane_bit = <I32x8Avx2 as Int8>::new([1, 2, 4, 8, 16, 32, 64, 128]);
        let m = (I32x8Avx2::splat(bits as i32) & lane_bit).eq(lane_bit).bits_to_float().0;
        let (r, g, b) = (r.0, g.0, b.0);
        unsafe {
            // In each 128-bit half (lanes 0–3, lanes 4–7) the four triples interleaved into
            // three vectors, [r0 g0 b0 r1], [g1 b1 r2 g2], [b2 r3 g3 b3], from shuffles
            // within the half (`shuffle_ps`: two lanes of its first operand, two of its
            // second), and the lane masks spread the same way.
            let v0 = _mm256_shuffle_ps::<0x84>(_mm256_unpacklo_ps(r, g), _mm256_shuffle_ps::<0x50>(b, r));
            let v1 =
                _mm256_shuffle_ps::<0x88>(_mm256_shuffle_ps::<0x55>(g, b), _mm256_shuffle_ps::<0xAA>(r, g));
            let v2 =
                _mm256_shuffle_ps::<0x88>(_mm256_shuffle_ps::<0xFA>(b, r), _mm256_shuffle_ps::<0xFF>(g, b));
            let m0 = _mm256_permute_ps::<0x40>(m);
            let m1 = _mm256_permute_ps::<0xA5>(m);
            let m2 = _mm256_permute_ps::<0xFE>(m);
            // The samples as they are (lanes 0–3's in the low halves, 4–7's in the high),
            // each lane's new triple or old one, written back.
            let old_lo: [__m128; 3] = wide::bytemuck::cast(*lo);
            let old_hi: [__m128; 3] = wide::bytemuck::cast(*hi);
            let n0 = _mm256_blendv_ps(_mm256_set_m128(old_hi[0], old_lo[0]), v0, m0);
            let n1 = _mm256_blendv_ps(_mm256_set_m128(old_hi[1], old_lo[1]), v1, m1);
            let n2 = _mm256_blendv_ps(_mm256_set_m128(old_hi[2], old_lo[2]), v2, m2);
            *lo = wide::bytemuck::cast([
                _mm256_castps256_ps128(n0),
                _mm256_castps256_ps128(n1),
                _mm256_castps256_ps128(n2),
            ]);
            *hi = wide::bytemuck::cast([
                _mm256_extractf128_ps::<1>(n0),
                _mm256_extractf128_ps::<1>(n1),
                _mm256_extractf128_ps::<1>(n2),
            ]);
        }
    }
    #[inline(always)]
    fn call<K: Kernel<F32x8Avx2>>(kernel: K) -> K::Output {
        #[target_feature(enable = "avx2,bmi1,bmi2,lzcnt,popcnt")]
        #[inline(never)]
        fn call_avx2<K: Kernel<F32x8Avx2>>(kernel: K) -> K::Output {
            kernel.run()
        }
        checked();
        // SAFETY: the lanes are AVX2's, so the CPU has AVX2 and the extensions (module docs).
        unsafe { call_avx2(kernel) }
    }
}

impl Int8 for I32x8Avx2 {
    type Float = F32x8Avx2;
    #[inline(always)]
    fn splat(v: i32) -> I32x8Avx2 {
        checked();
        I32x8Avx2(unsafe { _mm256_set1_epi32(v) })
    }
    #[inline(always)]
    fn new(v: [i32; LANES]) -> I32x8Avx2 {
        checked();
        I32x8Avx2(wide::bytemuck::cast(v))
    }
    #[inline(always)]
    fn gt(self, o: I32x8Avx2) -> I32x8Avx2 {
        I32x8Avx2(unsafe { _mm256_cmpgt_epi32(self.0, o.0) })
    }
    #[inline(always)]
    fn eq(self, o: I32x8Avx2) -> I32x8Avx2 {
        I32x8Avx2(unsafe { _mm256_cmpeq_epi32(self.0, o.0) })
    }
    #[inline(always)]
    fn to_float(self) -> F32x8Avx2 {
        F32x8Avx2(unsafe { _mm256_cvtepi32_ps(self.0) })
    }
    #[inline(always)]
    fn bits_to_float(self) -> F32x8Avx2 {
        F32x8Avx2(unsafe { _mm256_castsi256_ps(self.0) })
    }
}

#[cfg(test)]
mod tests {
    use super::super::{pow, F32x8, I32x8, Vector};
    use super::*;
    use illume_lane::pow_lanes;

    /// Values with every special case the lanes meet: zeros of both signs, infinities, NaN,
    /// subnormals, the limits of the conversions, and ordinary values.
    const VALUES: [f32; 24] = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        -2.5,
        2.5,
        1e-30,
        -1e-39,
        f32::MIN_POSITIVE,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
        3.0e9,
        -3.0e9,
        2147483520.0,
        -2147483648.0,
        std::f32::consts::FRAC_1_SQRT_2,
        std::f32::consts::SQRT_2,
        123.456,
        -0.25,
        7.9999995,
        1e20,
        0.99,
    ];

    fn groups() -> impl Iterator<Item = ([f32; 8], [f32; 8])> {
        (0..VALUES.len()).map(|i| {
            let a = std::array::from_fn(|k| VALUES[(i + k) % VALUES.len()]);
            let b = std::array::from_fn(|k| VALUES[(i * 7 + k * 5 + 3) % VALUES.len()]);
            (a, b)
        })
    }

    fn bits(v: [f32; 8]) -> [u32; 8] {
        v.map(f32::to_bits)
    }

    /// The interleaving store against the portable lanes' (lane by lane): every lane mask,
    /// NaN payloads and signed zeros among the values, and what it leaves unwritten.
    #[test]
    fn interleaved_colour_stores_write_what_the_portable_lanes_write() {
        if Avx2::detect().is_none() {
            eprintln!("this CPU has no AVX2: nothing to compare");
            return;
        }
        let nan = f32::from_bits(0x7fc0_1234);
        let value = |i: usize| if i % 11 == 5 { nan } else { VALUES[i % VALUES.len()] };
        for bits in 0..256u32 {
            let [r, g, b]: [[f32; 8]; 3] =
                std::array::from_fn(|c| std::array::from_fn(|k| value(bits as usize * 3 + c * 8 + k)));
            let before: [[[f32; 3]; 4]; 2] =
                std::array::from_fn(|h| std::array::from_fn(|k| [-(h as f32) - 0.0, k as f32, -0.0]));
            let (mut plo, mut phi) = (before[0], before[1]);
            <F32x8 as Simd8>::store_rgb(
                F32x8::new(r),
                F32x8::new(g),
                F32x8::new(b),
                bits,
                &mut plo,
                &mut phi,
            );
            let (mut vlo, mut vhi) = (before[0], before[1]);
            let v = |a: [f32; 8]| <F32x8Avx2 as Simd8>::new(a);
            <F32x8Avx2 as Simd8>::store_rgb(v(r), v(g), v(b), bits, &mut vlo, &mut vhi);
            let flat = |lo: [[f32; 3]; 4], hi: [[f32; 3]; 4]| -> Vec<u32> {
                lo.iter().chain(&hi).flatten().map(|x| x.to_bits()).collect()
            };
            assert_eq!(flat(plo, phi), flat(vlo, vhi), "lanes {bits:#010b}");
            // And what the portable lanes wrote is each lane's triple or the old one.
            for k in 0..8 {
                let got = if k < 4 { plo[k] } else { phi[k - 4] };
                let want = if bits >> k & 1 == 1 { [r[k], g[k], b[k]] } else { before[k / 4][k % 4] };
                assert_eq!(got.map(f32::to_bits), want.map(f32::to_bits), "lane {k} of {bits:#010b}");
            }
        }
    }

    /// Each operation against the portable lanes', bit for bit (masks as their bit masks).
    #[test]
    fn every_operation_gives_the_bits_of_the_portable_lanes() {
        if Avx2::detect().is_none() {
            eprintln!("this CPU has no AVX2: nothing to compare");
            return;
        }
        for (a, b) in groups() {
            let (pa, pb) = (F32x8::new(a), F32x8::new(b));
            let (va, vb) = (<F32x8Avx2 as Simd8>::new(a), <F32x8Avx2 as Simd8>::new(b));
            let same = |p: F32x8, v: F32x8Avx2, what: &str| {
                assert_eq!(bits(p.to_array()), bits(v.array()), "{what} of {a:?}, {b:?}");
            };
            same(pa + pb, va + vb, "+");
            same(pa - pb, va - vb, "-");
            same(pa * pb, va * vb, "*");
            same(pa / pb, va / vb, "/");
            same(-pa, -va, "neg");
            same(Lane::sqrt(pa), Lane::sqrt(va), "sqrt");
            same(Lane::max(pa, pb), Lane::max(va, vb), "max");
            same(Lane::min(pa, pb), Lane::min(va, vb), "min");
            // floor, trunc, ints and exp2_int are specified for |x| < 2³¹ (and integral n).
            let small = a.map(|x| if x.is_finite() && x.abs() < 2e9 { x } else { 0.5 });
            let (ps, vs) = (F32x8::new(small), <F32x8Avx2 as Simd8>::new(small));
            same(Lane::floor(ps), Lane::floor(vs), "floor");
            same(Lane::trunc(ps), Lane::trunc(vs), "trunc");
            assert_eq!(Lane::ints(ps), Lane::ints(vs));
            let n = small.map(|x| x.clamp(-126.0, 127.0).trunc());
            same(Lane::exp2_int(F32x8::new(n)), Lane::exp2_int(<F32x8Avx2 as Simd8>::new(n)), "exp2_int");
            let positive = a.map(|x| if x.is_finite() && x > 0.0 { x } else { 1.5 });
            let (pm, pe) = F32x8::new(positive).split_exponent();
            let (vm, ve) = <F32x8Avx2 as Simd8>::new(positive).split_exponent();
            same(pm, vm, "mantissa");
            same(pe, ve, "exponent");
            for (p, v, what) in [
                (pa.gt(pb), va.gt(vb), "gt"),
                (pa.ge(pb), va.ge(vb), "ge"),
                (Simd8::lt(pa, pb), Simd8::lt(va, vb), "lt"),
                (pa.finite(), va.finite(), "finite"),
                (F32x8::and(pa.gt(pb), pa.finite()), F32x8Avx2::and(va.gt(vb), va.finite()), "and"),
            ] {
                assert_eq!(p.bitmask(), v.bitmask(), "{what} of {a:?}, {b:?}");
                same(F32x8::select(p, pa, pb), F32x8Avx2::select(v, va, vb), what);
                assert_eq!((F32x8::any(p), F32x8::all(p)), (F32x8Avx2::any(v), F32x8Avx2::all(v)));
            }
            for p in [0.0, 1.0, 20.0, 900.0] {
                same(pow(pa, p), pow(va, p), "pow");
            }
            same(
                pow_lanes(pa, pb.max(F32x8::splat(0.0))),
                pow_lanes(va, vb.max(F32x8Avx2::splat(0.0))),
                "pow_lanes",
            );
            let (pv, vv) = (Vec3s { x: pa, y: pb, z: pa * pb }, Vec3s { x: va, y: vb, z: va * vb });
            let (pn, vn) = (
                pv.normalize_or(Vector::uniform(glam::Vec3::Z)),
                vv.normalize_or(Vector::uniform(glam::Vec3::Z)),
            );
            same(pn.x, vn.x, "normalize x");
            same(pn.z, vn.z, "normalize z");
        }
        let ints: [i32; 8] = [0, -1, 1, i32::MAX, i32::MIN, 12345, -999, 1 << 30];
        let (pi, vi) = (I32x8::new(ints), <I32x8Avx2 as Int8>::new(ints));
        let other: [i32; 8] = [5, -1, i32::MAX, 1, 0, -12345, 7, -(1 << 30)];
        let (po, vo) = (I32x8::new(other), <I32x8Avx2 as Int8>::new(other));
        let int_bits =
            |p: I32x8, v: I32x8Avx2| (p.to_array(), wide::bytemuck::cast::<__m256i, [i32; 8]>(v.0));
        for (p, v) in [
            (pi + po, vi + vo),
            (pi & po, vi & vo),
            (pi | po, vi | vo),
            (Int8::gt(pi, po), Int8::gt(vi, vo)),
            (Int8::eq(pi, po), Int8::eq(vi, vo)),
        ] {
            let (p, v) = int_bits(p, v);
            assert_eq!(p, v);
        }
        assert_eq!(bits(pi.to_float().to_array()), bits(vi.to_float().array()));
        assert_eq!(bits(pi.bits_to_float().to_array()), bits(vi.bits_to_float().array()));
    }

    #[test]
    fn a_kernel_runs_on_the_avx2_lanes() {
        struct Double([f32; 8]);
        impl Kernel<F32x8Avx2> for Double {
            type Output = [f32; 8];
            #[inline(always)]
            fn run(self) -> [f32; 8] {
                let v = <F32x8Avx2 as Simd8>::new(self.0);
                (v + v).array()
            }
        }
        if let Some(proof) = Avx2::detect() {
            struct Work;
            impl WithLanes for Work {
                type Output = [f32; 8];
                #[inline(always)]
                fn run<W: Simd8>(self) -> [f32; 8] {
                    (W::from_fn(|k| k as f32) * W::splat(3.0)).array()
                }
            }
            assert_eq!(with_avx2(proof, Work), std::array::from_fn(|k| 3.0 * k as f32));
            assert_eq!(F32x8Avx2::call(Double([1.5; 8])), [3.0; 8]);
        }
    }
}
