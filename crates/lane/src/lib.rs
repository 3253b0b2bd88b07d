//! # illume-lane
//!
//! A number per pixel, so that each formula of the lecture is written once and runs on one
//! pixel or on eight.
//!
//! The lighting formulas are written over a [`Lane`]: `f32` (one pixel, the scalar path) or
//! [`F32x8`] (eight pixels, `wide`'s portable `f32x8`: AVX when the build enables it, two
//! SSE halves on any x86-64, plain arrays elsewhere), and over its vector type
//! [`Lane::Vec3`] (glam's [`Vec3`] for `f32`, [`Vec3x8`] for eight). Every operation here is
//! an IEEE operation with one rounding (add, sub, mul, div, sqrt, compare, select, floor,
//! bit moves; never a fused multiply-add), so a lane of `F32x8` computes exactly what `f32`
//! computes: the scalar and the SIMD path give the same image, bit for bit.
//!
//! [`pow`] is the specular exponent's `x^p` for all lanes at once (one polynomial code path
//! instead of eight calls to `powf`); its error against `powf` is [`POW_MAX_ERROR`].

#![forbid(unsafe_code)]

use glam::Vec3;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Sub};
pub use wide::{f32x8 as F32x8, i32x8 as I32x8};

/// Pixels per SIMD batch.
pub const LANES: usize = 8;

/// A number per pixel: `f32` for one pixel, [`F32x8`] for eight.
pub trait Lane:
    Copy
    + Send
    + Sync
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Per-lane booleans.
    type Mask: Copy;
    /// A vector per lane: glam's [`Vec3`] for `f32`, [`Vec3x8`] for [`F32x8`].
    type Vec3: Vector<Self>;
    /// Lanes in one value.
    const N: usize;
    /// Every lane `v`.
    fn splat(v: f32) -> Self;
    /// Lane `i` from `f(i)`.
    fn from_fn(f: impl FnMut(usize) -> f32) -> Self;
    /// Lane `i`.
    fn lane(self, i: usize) -> f32;
    /// The lanes, then zeros up to [`LANES`]: every lane read at once (one store for
    /// eight), where a loop reads several of them.
    fn array(self) -> [f32; LANES];
    /// Each lane truncated toward zero to an integer, then zeros up to [`LANES`]: for indices
    /// held as integral values in `[0, 2³¹)` (one conversion for eight lanes, without the
    /// range checks of Rust's `as usize` per lane).
    fn ints(self) -> [i32; LANES];
    /// √x per lane.
    fn sqrt(self) -> Self;
    /// The larger of each pair of lanes (`self > o ? self : o`; which one where either is
    /// NaN is not relied on).
    fn max(self, o: Self) -> Self;
    /// The smaller of each pair (`self < o ? self : o`).
    fn min(self, o: Self) -> Self;
    /// Largest integer ≤ x, for |x| < 2³¹.
    fn floor(self) -> Self;
    /// x rounded toward zero, for |x| < 2³¹: [`Lane::floor`] where `x ≥ 0`, in fewer
    /// operations.
    fn trunc(self) -> Self;
    /// `self > o`.
    fn gt(self, o: Self) -> Self::Mask;
    /// `self ≥ o`.
    fn ge(self, o: Self) -> Self::Mask;
    /// Finite (not NaN, not ±∞).
    fn finite(self) -> Self::Mask;
    /// Every lane set.
    fn all_set() -> Self::Mask;
    /// Both masks.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// `t` where `m`, else `f`.
    fn select(m: Self::Mask, t: Self, f: Self) -> Self;
    /// Whether any lane of `m` is set.
    fn any(m: Self::Mask) -> bool;
    /// Whether every lane of `m` is set.
    fn all(m: Self::Mask) -> bool;
    /// `2^n` for integral `n` in [−126, 127].
    fn exp2_int(n: Self) -> Self;
    /// For a positive normal `x`: `(m, e)` with `x = m·2^e`, `m` in [1, 2), `e` integral.
    fn split_exponent(self) -> (Self, Self);

    /// `x` clamped to `[lo, hi]` (as `max` then `min`).
    #[inline(always)]
    fn clamp(self, lo: f32, hi: f32) -> Self {
        self.max(Self::splat(lo)).min(Self::splat(hi))
    }
}

/// A 3-vector per lane, with the operations of glam's [`Vec3`] that the lighting formulas
/// use, each computed as glam computes it (so that `f32`'s instance is glam's result).
pub trait Vector<L: Lane>:
    Copy
    + std::fmt::Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<L, Output = Self>
    + Div<L, Output = Self>
{
    /// The vector from its components.
    fn new(x: L, y: L, z: L) -> Self;
    /// `v` in every lane.
    fn uniform(v: Vec3) -> Self;
    /// The x components.
    fn x(self) -> L;
    /// The y components.
    fn y(self) -> L;
    /// The z components.
    fn z(self) -> L;
    /// The vector of lane `i`.
    #[inline(always)]
    fn lane(self, i: usize) -> Vec3 {
        Vec3::new(self.x().lane(i), self.y().lane(i), self.z().lane(i))
    }
    /// Lane `i` from `f(i)`.
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> Vec3) -> Self {
        let v: [Vec3; LANES] = std::array::from_fn(|k| if k < L::N { f(k) } else { Vec3::ZERO });
        Self::new(L::from_fn(|k| v[k].x), L::from_fn(|k| v[k].y), L::from_fn(|k| v[k].z))
    }
    /// `a·b = a_x b_x + a_y b_y + a_z b_z`, summed left to right.
    #[inline(always)]
    fn dot(self, o: Self) -> L {
        self.x() * o.x() + self.y() * o.y() + self.z() * o.z()
    }
    /// `a/|a|` and whether that is finite and nonzero (glam's `try_normalize` test: the
    /// reciprocal length finite and positive).
    #[inline(always)]
    fn normalized(self) -> (Self, L::Mask) {
        let rcp = L::splat(1.0) / self.dot(self).sqrt();
        // Finite and positive: above zero and below infinity (a NaN is neither), in two
        // comparisons rather than `finite`'s three operations and a third comparison.
        (self * rcp, L::and(rcp.gt(L::splat(0.0)), L::splat(f32::INFINITY).gt(rcp)))
    }
    /// `a/|a|`, or `fallback` where that is not finite or zero (glam's
    /// `try_normalize().unwrap_or(fallback)`).
    #[inline(always)]
    fn normalize_or(self, fallback: Self) -> Self {
        let (u, ok) = self.normalized();
        Self::select(ok, u, fallback)
    }
    /// `t` where `m`, else `f`.
    #[inline(always)]
    fn select(m: L::Mask, t: Self, f: Self) -> Self {
        Self::new(L::select(m, t.x(), f.x()), L::select(m, t.y(), f.y()), L::select(m, t.z(), f.z()))
    }
}

impl Lane for f32 {
    type Mask = bool;
    type Vec3 = Vec3;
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
    fn array(self) -> [f32; LANES] {
        std::array::from_fn(|k| if k == 0 { self } else { 0.0 })
    }
    #[inline(always)]
    fn ints(self) -> [i32; LANES] {
        std::array::from_fn(|k| if k == 0 { self as i32 } else { 0 })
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
    fn trunc(self) -> f32 {
        self as i32 as f32
    }
    #[inline(always)]
    fn gt(self, o: f32) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge(self, o: f32) -> bool {
        self >= o
    }
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline(always)]
    fn all_set() -> bool {
        true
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
    fn all(m: bool) -> bool {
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

impl Vector<f32> for Vec3 {
    #[inline(always)]
    fn new(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z)
    }
    #[inline(always)]
    fn uniform(v: Vec3) -> Vec3 {
        v
    }
    #[inline(always)]
    fn x(self) -> f32 {
        self.x
    }
    #[inline(always)]
    fn y(self) -> f32 {
        self.y
    }
    #[inline(always)]
    fn z(self) -> f32 {
        self.z
    }
}

impl Lane for F32x8 {
    type Mask = F32x8;
    type Vec3 = Vec3x8;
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
    fn array(self) -> [f32; LANES] {
        self.to_array()
    }
    #[inline(always)]
    fn ints(self) -> [i32; LANES] {
        self.trunc_int().to_array()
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
    fn trunc(self) -> F32x8 {
        self.trunc_int().round_float()
    }
    #[inline(always)]
    fn gt(self, o: F32x8) -> F32x8 {
        self.simd_gt(o)
    }
    #[inline(always)]
    fn ge(self, o: F32x8) -> F32x8 {
        self.simd_ge(o)
    }
    #[inline(always)]
    fn finite(self) -> F32x8 {
        self.is_finite()
    }
    #[inline(always)]
    fn all_set() -> F32x8 {
        wide::bytemuck::cast(I32x8::splat(-1))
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
    fn all(m: F32x8) -> bool {
        m.all()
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

/// A 3-vector per lane of an eight-lane type `F` ([`Vec3x8`] for [`F32x8`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec3s<F> {
    /// The x components.
    pub x: F,
    /// The y components.
    pub y: F,
    /// The z components.
    pub z: F,
}

/// Eight 3-vectors, one per lane of [`F32x8`].
pub type Vec3x8 = Vec3s<F32x8>;

impl<F: Simd8> Vector<F> for Vec3s<F> {
    #[inline(always)]
    fn new(x: F, y: F, z: F) -> Vec3s<F> {
        Vec3s { x, y, z }
    }
    #[inline(always)]
    fn uniform(v: Vec3) -> Vec3s<F> {
        Vec3s { x: F::splat(v.x), y: F::splat(v.y), z: F::splat(v.z) }
    }
    #[inline(always)]
    fn x(self) -> F {
        self.x
    }
    #[inline(always)]
    fn y(self) -> F {
        self.y
    }
    #[inline(always)]
    fn z(self) -> F {
        self.z
    }
}

impl<F: Add<Output = F>> Add for Vec3s<F> {
    type Output = Vec3s<F>;
    #[inline(always)]
    fn add(self, o: Vec3s<F>) -> Vec3s<F> {
        Vec3s { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl<F: Sub<Output = F>> Sub for Vec3s<F> {
    type Output = Vec3s<F>;
    #[inline(always)]
    fn sub(self, o: Vec3s<F>) -> Vec3s<F> {
        Vec3s { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl<F: Neg<Output = F>> Neg for Vec3s<F> {
    type Output = Vec3s<F>;
    #[inline(always)]
    fn neg(self) -> Vec3s<F> {
        Vec3s { x: -self.x, y: -self.y, z: -self.z }
    }
}

impl<F: Copy + Mul<Output = F>> Mul<F> for Vec3s<F> {
    type Output = Vec3s<F>;
    #[inline(always)]
    fn mul(self, s: F) -> Vec3s<F> {
        Vec3s { x: self.x * s, y: self.y * s, z: self.z * s }
    }
}

impl<F: Copy + Div<Output = F>> Div<F> for Vec3s<F> {
    type Output = Vec3s<F>;
    #[inline(always)]
    fn div(self, s: F) -> Vec3s<F> {
        Vec3s { x: self.x / s, y: self.y / s, z: self.z / s }
    }
}

/// Eight `f32` lanes on one instruction set: the operations of the pixel loops beyond
/// [`Lane`]'s. [`F32x8`] is the one every x86-64 runs (two SSE halves in the default
/// build); the renderer adds one over AVX2's 256-bit registers for the CPUs that have them.
/// Every instance computes the same bits per lane, so the instruction set changes no pixel.
pub trait Simd8: Lane<Mask = Self, Vec3 = Vec3s<Self>> + Default + PartialEq + std::fmt::Debug {
    /// Eight `i32` lanes on the same instruction set.
    type Int: Int8<Float = Self>;
    /// The lanes from an array.
    fn new(v: [f32; LANES]) -> Self;
    /// The lanes, viewed as an array.
    fn as_array(&self) -> &[f32; LANES];
    /// The lanes, viewed as an array for writing.
    fn as_array_mut(&mut self) -> &mut [f32; LANES];
    /// `self < o`.
    fn lt(self, o: Self) -> Self;
    /// Bit k set where lane k of the mask is set.
    fn bitmask(self) -> u32;
    /// The lanes' bits as integers.
    fn to_bits(self) -> Self::Int;
    /// `kernel.run()`, as a call kept out of line and compiled for this lane type's
    /// instruction set: where a pixel loop inlines a large stage (the lighting) at several
    /// places, one copy of it serves them all.
    fn call<K: Kernel<Self>>(kernel: K) -> K::Output;
    /// The colours `(r, g, b)` of the lanes whose bit is set in `bits`, written as
    /// interleaved triples: lane k's to `lo[k]` for k < 4 and to `hi[k − 4]` for the others
    /// (two runs of four pixels of an RGB image); the other triples keep their values. This
    /// default writes lane by lane; an instruction set with shuffles overrides it (the same
    /// bits are written either way: it only moves them).
    #[inline(always)]
    fn store_rgb(r: Self, g: Self, b: Self, bits: u32, lo: &mut [[f32; 3]; 4], hi: &mut [[f32; 3]; 4]) {
        let (r, g, b) = (r.as_array(), g.as_array(), b.as_array());
        let mut bits = bits & 0xff;
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let out = if k < 4 { &mut lo[k] } else { &mut hi[k - 4] };
            *out = [r[k], g[k], b[k]];
        }
    }
}

/// A stage of the pixel loops on lanes `W`, for [`Simd8::call`]. Its `run` is
/// `#[inline(always)]` down to each lane operation, so that it is compiled for the
/// instruction set of the function `call` makes for it.
pub trait Kernel<W> {
    /// What the stage gives.
    type Output;
    /// The stage.
    fn run(self) -> Self::Output;
}

/// The portable lanes' [`Simd8::call`].
#[inline(never)]
fn call_portable<K: Kernel<F32x8>>(kernel: K) -> K::Output {
    kernel.run()
}

/// Eight `i32` lanes of a [`Simd8`]'s instruction set (wrapping arithmetic).
pub trait Int8: Copy + Add<Output = Self> + BitAnd<Output = Self> + BitOr<Output = Self> {
    /// The float lanes of the same instruction set.
    type Float;
    /// Every lane `v`.
    fn splat(v: i32) -> Self;
    /// The lanes from an array.
    fn new(v: [i32; LANES]) -> Self;
    /// `self > o` per lane, as all ones or zero.
    fn gt(self, o: Self) -> Self;
    /// `self == o` per lane, as all ones or zero.
    fn eq(self, o: Self) -> Self;
    /// Each lane converted to the nearest float.
    fn to_float(self) -> Self::Float;
    /// The lanes' bits as floats (a mask stays a mask).
    fn bits_to_float(self) -> Self::Float;
}

impl Simd8 for F32x8 {
    type Int = I32x8;
    #[inline(always)]
    fn new(v: [f32; LANES]) -> F32x8 {
        F32x8::new(v)
    }
    #[inline(always)]
    fn as_array(&self) -> &[f32; LANES] {
        wide::bytemuck::cast_ref(self)
    }
    #[inline(always)]
    fn as_array_mut(&mut self) -> &mut [f32; LANES] {
        wide::bytemuck::cast_mut(self)
    }
    #[inline(always)]
    fn lt(self, o: F32x8) -> F32x8 {
        self.simd_lt(o)
    }
    #[inline(always)]
    fn bitmask(self) -> u32 {
        self.to_bitmask()
    }
    #[inline(always)]
    fn to_bits(self) -> I32x8 {
        wide::bytemuck::cast(self)
    }
    #[inline(always)]
    fn call<K: Kernel<F32x8>>(kernel: K) -> K::Output {
        call_portable(kernel)
    }
}

impl Int8 for I32x8 {
    type Float = F32x8;
    #[inline(always)]
    fn splat(v: i32) -> I32x8 {
        I32x8::splat(v)
    }
    #[inline(always)]
    fn new(v: [i32; LANES]) -> I32x8 {
        I32x8::new(v)
    }
    #[inline(always)]
    fn gt(self, o: I32x8) -> I32x8 {
        self.simd_gt(o)
    }
    #[inline(always)]
    fn eq(self, o: I32x8) -> I32x8 {
        self.simd_eq(o)
    }
    #[inline(always)]
    fn to_float(self) -> F32x8 {
        self.round_float()
    }
    #[inline(always)]
    fn bits_to_float(self) -> F32x8 {
        wide::bytemuck::cast(self)
    }
}

/// The largest difference between [`pow`] and `powf` for `x` in [0, 1] and any exponent
/// `p ≥ 0`, as measured by this crate's test (every whole exponent from 1 to 64, and
/// fractional and larger ones from 0.5 to 2000, 20 001 values of `x` each): far below an
/// 8-bit step (1/255 ≈ 0.0039). The squaring of a whole exponent sets it (1.1·10⁻⁶, from
/// `n − 1` roundings at x near 1); the series are within 2.4·10⁻⁷.
pub const POW_MAX_ERROR: f32 = 1.2e-6;

/// `x^p` for `x ≥ 0` and a uniform exponent `p ≥ 0`, with `0^p = 0` for `p > 0` and
/// `x^0 = 1` (as `powf`); negative `x` gives 0. Within [`POW_MAX_ERROR`] of `powf` for `x`
/// in [0, 1], the range of the specular lobes.
///
/// A whole `p` up to [`SQUARING_MAX`] is taken by repeated squaring (at most eleven
/// multiplications, the first of them by 1, where the series below cost some thirty
/// operations and a division);
/// any other by `x^p = 2^(p·log₂x)`: `log₂x = e + ln(m)/ln 2` with `x = m·2^e`, `m` in [√½, √2), and
/// `ln m = 2·atanh(s)`, `s = (m−1)/(m+1)`, by its odd series to `s⁷`; then `2^t = 2^n·2^f`
/// with `n` the integer nearest `t`, `f` in [−½, ½], and `2^f = e^(f·ln 2)` by its Taylor
/// series to degree 6. Both polynomials are summed in Estrin's order (powers of the
/// argument, then short sums), not Horner's: a few short chains of dependent operations
/// instead of one long one, which is what bounds a pixel loop's time here. `t` is kept
/// at or above −100, so that the result times a colour is never a subnormal number
/// (slow on some CPUs). Only IEEE operations, so every lane computes what `f32` computes.
#[inline(always)]
pub fn pow<L: Lane>(x: L, p: f32) -> L {
    if p == 0.0 {
        return L::splat(1.0);
    }
    pow_positive(x, L::splat(p))
}

/// [`pow`] with an exponent per lane (`p ≥ 0` in every lane; a textured material's exponent
/// varies from point to point): the same operations, so a uniform `p` gives the bits of
/// [`pow`], and each lane those of `pow` at its own exponent.
#[inline(always)]
pub fn pow_lanes<L: Lane>(x: L, p: L) -> L {
    let positive_p = p.gt(L::splat(0.0));
    if !L::any(positive_p) {
        return L::splat(1.0);
    }
    L::select(positive_p, pow_positive(x, p), L::splat(1.0))
}

/// The largest exponent that [`pow`] takes by repeated squaring where it is a whole number.
pub const SQUARING_MAX: f32 = 64.0;

/// `x^p` for `p > 0` in every lane (the code of [`pow`]): by repeated squaring where `p` is
/// a whole number up to [`SQUARING_MAX`] (a specular exponent usually is: 32, 40, 64), in
/// a loop over its bits that is one branch per bit where every lane has the same exponent
/// ([`pow_whole`]); by the logarithm and the exponential otherwise ([`pow_fractional`]).
/// A lane's result depends on its own `x` and `p` alone, whichever way its neighbours go.
#[inline(always)]
fn pow_positive<L: Lane>(x: L, p: L) -> L {
    let p0 = p.lane(0);
    let max = L::splat(SQUARING_MAX);
    if (1.0..=SQUARING_MAX).contains(&p0)
        && p0 as u32 as f32 == p0
        && L::all(L::and(p.ge(L::splat(p0)), L::splat(p0).ge(p)))
    {
        return pow_whole(x, p0 as u32);
    }
    // (p ≤ 64 first: `floor` holds for |p| < 2³¹ only.)
    let p_small = p.min(max);
    let floor = p_small.floor();
    let whole = L::and(max.ge(p), L::and(p.ge(floor), floor.ge(p)));
    if !L::any(whole) {
        return pow_fractional(x, p);
    }
    let w = pow_whole_lanes(x, p_small);
    if L::all(whole) {
        return w;
    }
    L::select(whole, w, pow_fractional(x, p))
}

/// `x^n` for a whole `n` in [1, [`SQUARING_MAX`]] in every lane, by squaring: the powers
/// `x^(2^i)` multiplied together where bit i of `n` is set, lowest first. `x` is held at or
/// above `2^−⌊100/n⌋`, so that the result and every power on the way stay at or above
/// `2^−100` (never a subnormal number, as in [`pow_fractional`]); below that the lobe is
/// far under any colour's resolution. Zero (and NaN) give 0.
#[inline(always)]
fn pow_whole<L: Lane>(x: L, n: u32) -> L {
    // 2^−⌊100/n⌋ (n ≥ 1, so the exponent is at most 100).
    let mut base = x.max(L::splat(f32::from_bits((127 - 100 / n) << 23)));
    // (`1·y = y` exactly: starting from 1 gives the bits of starting from the first factor.)
    let mut acc = L::splat(1.0);
    let mut bits = n;
    loop {
        if bits & 1 == 1 {
            acc = acc * base;
        }
        bits >>= 1;
        if bits == 0 {
            break;
        }
        base = base * base;
    }
    L::select(x.gt(L::splat(0.0)), acc, L::splat(0.0))
}

/// [`pow_whole`] with a whole exponent per lane (in [0, [`SQUARING_MAX`]]): the same
/// products in the same order (a lane whose bit is clear keeps its product), so each lane
/// gets the bits `pow_whole` gives it.
#[inline(always)]
fn pow_whole_lanes<L: Lane>(x: L, p: L) -> L {
    let hundred = L::splat(100.0);
    // ⌊100/p⌋, capped at 100 (p = 0 in a lane that `pow_lanes` then sets to 1).
    let floor = (hundred / p).min(hundred).floor();
    let mut base = x.max(L::exp2_int(-floor));
    let mut acc = L::splat(1.0);
    let mut e = p;
    // 64 = 2⁶: seven bits.
    for _ in 0..7 {
        let half = (e * L::splat(0.5)).floor();
        let bit = e - (half + half);
        acc = L::select(bit.gt(L::splat(0.0)), acc * base, acc);
        base = base * base;
        e = half;
    }
    L::select(x.gt(L::splat(0.0)), acc, L::splat(0.0))
}

/// `x^p` for `p > 0` in every lane by `2^(p·log₂x)` ([`pow`]'s series).
#[inline(always)]
fn pow_fractional<L: Lane>(x: L, p: L) -> L {
    let positive = x.gt(L::splat(0.0));
    let (m, e) = x.max(L::splat(f32::MIN_POSITIVE)).split_exponent();
    let big = m.gt(L::splat(std::f32::consts::SQRT_2));
    let m = L::select(big, m * L::splat(0.5), m);
    let e = L::select(big, e + L::splat(1.0), e);
    let s = (m - L::splat(1.0)) / (m + L::splat(1.0));
    let s2 = s * s;
    let s4 = s2 * s2;
    // 1 + s²/3 + s⁴/5 + s⁶/7 (|s| ≤ 0.172: the rest is below 10⁻⁷ of it).
    let series =
        (L::splat(1.0) + s2 * L::splat(1.0 / 3.0)) + s4 * (L::splat(1.0 / 5.0) + s2 * L::splat(1.0 / 7.0));
    let log2x = e + s * series * L::splat(2.0 * std::f32::consts::LOG2_E);
    let t = (p * log2x).max(L::splat(-100.0)).min(L::splat(127.0));
    let n = (t + L::splat(0.5)).floor();
    let g = (t - n) * L::splat(std::f32::consts::LN_2);
    let g2 = g * g;
    let g4 = g2 * g2;
    // e^g = 1 + g + g²/2 + g³/6 + g⁴/24 + g⁵/120 + g⁶/720 (|g| ≤ ln 2 / 2: the rest is
    // below 1.2·10⁻⁷ of it).
    let poly = (L::splat(1.0) + g)
        + g2 * (L::splat(0.5) + g * L::splat(1.0 / 6.0))
        + g4 * ((L::splat(1.0 / 24.0) + g * L::splat(1.0 / 120.0)) + g2 * L::splat(1.0 / 720.0));
    L::select(positive, poly * L::exp2_int(n), L::splat(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pow_error_against_powf_is_the_documented_bound() {
        // Whole exponents up to SQUARING_MAX (by squaring), fractional and larger ones.
        let whole = (1..=SQUARING_MAX as u32).map(|n| n as f32);
        let others = [0.5f32, 2.5, 7.5, 20.3, 65.0, 128.0, 500.0, 2000.0];
        let mut worst = [0.0f32; 2];
        for (i, p) in whole.map(|p| (0, p)).chain(others.map(|p| (1, p))) {
            for k in 0..=20_000 {
                let x = k as f32 / 20_000.0;
                worst[i] = worst[i].max((pow(x, p) - x.powf(p)).abs());
            }
        }
        let worst = worst[0].max(worst[1]);
        assert!(worst <= POW_MAX_ERROR, "measured {worst}");
        // The bound is not loose by orders of magnitude: it is the measured error, rounded up.
        assert!(worst > POW_MAX_ERROR / 10.0, "measured {worst}");
        assert_eq!(pow(0.0f32, 0.0), 1.0);
        assert_eq!(pow(0.3f32, 0.0), 1.0);
        assert_eq!(pow(0.0f32, 3.0), 0.0);
        assert_eq!(pow(-0.5f32, 3.0), 0.0);
        assert_eq!(pow(1.0f32, 37.0), 1.0);
    }

    #[test]
    fn an_exponent_per_lane_gives_each_lane_its_own_power() {
        let xs = F32x8::new([0.0, 1e-30, 0.1, 0.5, 0.7072, 0.99, 1.0, 0.3]);
        let ps = [0.0f32, 1.0, 7.5, 40.0, 900.0, 0.0, 3.0, 2.0];
        let got = pow_lanes(xs, F32x8::new(ps)).to_array();
        for k in 0..8 {
            assert_eq!(got[k].to_bits(), pow(xs.to_array()[k], ps[k]).to_bits(), "lane {k}");
        }
        // A uniform exponent: the bits of the uniform pow.
        for p in [0.0f32, 1.0, 40.0] {
            let a = pow_lanes(xs, F32x8::splat(p)).to_array();
            let b = pow(xs, p).to_array();
            assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits));
        }
        // Every whole exponent that is squared: per lane, beside fractional and larger
        // ones, as all lanes at once, and on one lane, the same bits.
        let xs = F32x8::new([0.05, 0.2, 0.5, 0.7, 0.9, 0.99, 0.999_9, 1.0]);
        for n in 1..=SQUARING_MAX as u32 {
            let p = n as f32;
            let mixed = F32x8::new([p, 2.5, p, 65.0, p, 0.5, p, p]);
            let got = pow_lanes(xs, mixed).to_array();
            let whole = pow_lanes(xs, F32x8::new([p, p, p, p, p, p, p, p + 1.0])).to_array();
            let uniform = pow(xs, p).to_array();
            for k in 0..8 {
                let x = xs.to_array()[k];
                assert_eq!(
                    got[k].to_bits(),
                    pow(x, mixed.to_array()[k]).to_bits(),
                    "{x}^{}",
                    mixed.to_array()[k]
                );
                assert_eq!(uniform[k].to_bits(), pow(x, p).to_bits(), "{x}^{p}");
                if k < 7 {
                    assert_eq!(whole[k].to_bits(), pow(x, p).to_bits(), "{x}^{p}");
                }
            }
        }
        assert_eq!(pow_lanes(0.3f32, 2.0), pow(0.3f32, 2.0));
        assert!((pow_lanes(0.5f32, 2.0) - 0.25).abs() < 1e-6);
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
            assert_eq!(Lane::trunc(a).lane(i), Lane::trunc(x));
            assert_eq!(a.ints()[i], x.ints()[0]);
            assert_eq!(a.array()[i].to_bits(), x.to_bits());
            if x >= 0.0 && x.is_finite() {
                assert_eq!(Lane::trunc(x), Lane::floor(x));
            }
            assert_eq!(Lane::clamp(a, 0.0, 1.0).lane(i), Lane::clamp(x, 0.0, 1.0));
            let pick = |m: F32x8| F32x8::select(m, F32x8::splat(1.0), F32x8::splat(0.0)).lane(i) == 1.0;
            assert_eq!(pick(a.gt(b)), x.gt(y));
            assert_eq!(pick(a.ge(b)), x.ge(y));
            assert_eq!(pick(a.finite()), x.finite());
        }
        assert_eq!((Lane::trunc(-2.5f32), Lane::floor(-2.5f32)), (-2.0, -3.0));
        assert_eq!(Lane::array(2.5f32), [2.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(Lane::ints(-2.5f32), [-2, 0, 0, 0, 0, 0, 0, 0]);
        assert!(F32x8::select(F32x8::all_set(), F32x8::splat(1.0), F32x8::splat(0.0)) == F32x8::splat(1.0));
        assert!(F32x8::all(F32x8::all_set()) && F32x8::any(F32x8::all_set()));
        let some = a.gt(b);
        assert!(!F32x8::all(some) && F32x8::any(some));
    }

    #[test]
    fn vectors_compute_what_glam_computes() {
        let vs = [
            Vec3::new(0.3, -0.4, 1.2),
            Vec3::ZERO,
            Vec3::new(1e-30, 0.0, 0.0),
            Vec3::new(f32::INFINITY, 1.0, 0.0),
            Vec3::new(3.0, 4.0, 12.0),
            Vec3::new(-0.0, 2.0, -7.5),
            Vec3::new(1e20, 1e20, 1e20),
            Vec3::new(0.001, 0.002, -0.003),
        ];
        let w = Vec3::new(0.5, 0.25, -2.0);
        let lanes = Vec3x8::from_fn(|k| vs[k]);
        let bits = |v: Vec3| v.to_array().map(f32::to_bits);
        for (k, v) in vs.iter().enumerate() {
            assert_eq!(lanes.lane(k), *v);
            assert_eq!(lanes.dot(Vec3x8::uniform(w)).lane(k).to_bits(), v.dot(w).to_bits());
            let fallback = Vec3::Z;
            let want = v.try_normalize().unwrap_or(fallback);
            assert_eq!(bits(Vector::normalize_or(*v, fallback)), bits(want), "{v}");
            assert_eq!(bits(lanes.normalize_or(Vec3x8::uniform(fallback)).lane(k)), bits(want), "{v}");
        }
    }
}
