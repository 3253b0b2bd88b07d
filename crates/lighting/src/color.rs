//! Linear RGB colour and the lecture's colour multiplication.
//!
//! The lecture's `*` operator multiplies channels independently:
//!
//! ```text
//! (S_R, S_G, S_B) * (M_R, M_G, M_B) := (S_R·M_R, S_G·M_G, S_B·M_B)
//! ```
//!
//! with S a light colour and M a material colour. [`Rgb`] implements it as `Mul<Rgb>`,
//! beside scaling by a scalar (`Mul<f32>`) and addition. Values are linear (not sRGB) and
//! unbounded: lighting sums may exceed 1, and clamping happens only when an image is
//! written.

use illume_lane::Lane;
use std::ops::{Add, AddAssign, Mul, MulAssign, Sub};

/// A linear RGB colour (or light colour), one `f32` per channel, unbounded; `Rgb<L>` holds
/// one colour per lane of `L` (the lighting formulas are written once over lanes, see
/// [`illume_lane`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct Rgb<L = f32> {
    /// Red.
    pub r: L,
    /// Green.
    pub g: L,
    /// Blue.
    pub b: L,
}

impl Rgb {
    /// (0, 0, 0).
    pub const BLACK: Rgb = Rgb::new(0.0, 0.0, 0.0);
    /// (1, 1, 1).
    pub const WHITE: Rgb = Rgb::new(1.0, 1.0, 1.0);

    /// A colour from its three channels.
    #[inline]
    pub const fn new(r: f32, g: f32, b: f32) -> Rgb {
        Rgb { r, g, b }
    }

    /// The grey `(v, v, v)`.
    #[inline]
    pub const fn splat(v: f32) -> Rgb {
        Rgb { r: v, g: v, b: v }
    }

    /// The channels as an array.
    #[inline]
    pub const fn to_array(self) -> [f32; 3] {
        [self.r, self.g, self.b]
    }

    /// A colour from an array of channels.
    #[inline]
    pub const fn from_array(a: [f32; 3]) -> Rgb {
        Rgb { r: a[0], g: a[1], b: a[2] }
    }

    /// Each channel clamped to `[0, 1]`: what an 8-bit output can show.
    #[inline]
    pub fn clamp01(self) -> Rgb {
        Rgb::new(self.r.clamp(0.0, 1.0), self.g.clamp(0.0, 1.0), self.b.clamp(0.0, 1.0))
    }

    /// The largest channel.
    #[inline]
    pub fn max_channel(self) -> f32 {
        self.r.max(self.g).max(self.b)
    }

    /// Whether all channels are finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.r.is_finite() && self.g.is_finite() && self.b.is_finite()
    }
}

impl<L: Lane> Rgb<L> {
    /// `c` in every lane.
    #[inline(always)]
    pub fn uniform(c: Rgb) -> Rgb<L> {
        Rgb { r: L::splat(c.r), g: L::splat(c.g), b: L::splat(c.b) }
    }

    /// Grey `v` (per lane) in all three channels.
    #[inline(always)]
    pub fn splat_lanes(v: L) -> Rgb<L> {
        Rgb { r: v, g: v, b: v }
    }

    /// Black in every lane.
    #[inline(always)]
    pub fn black() -> Rgb<L> {
        Rgb::uniform(Rgb::BLACK)
    }

    /// `t` where `m`, else `f`.
    #[inline(always)]
    pub fn select(m: L::Mask, t: Rgb<L>, f: Rgb<L>) -> Rgb<L> {
        Rgb { r: L::select(m, t.r, f.r), g: L::select(m, t.g, f.g), b: L::select(m, t.b, f.b) }
    }

    /// The colour of lane `i`.
    #[inline(always)]
    pub fn lane(self, i: usize) -> Rgb {
        Rgb::new(self.r.lane(i), self.g.lane(i), self.b.lane(i))
    }

    /// Lane `i` from `f(i)`.
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> Rgb) -> Rgb<L> {
        let c: [Rgb; illume_lane::LANES] = std::array::from_fn(|k| if k < L::N { f(k) } else { Rgb::BLACK });
        Rgb { r: L::from_fn(|k| c[k].r), g: L::from_fn(|k| c[k].g), b: L::from_fn(|k| c[k].b) }
    }

    /// `self·(1 - t) + other·t`.
    #[inline(always)]
    pub fn lerp(self, other: Rgb<L>, t: L) -> Rgb<L> {
        self + (other - self) * t
    }

    /// Rec. 709 relative luminance, `0.2126 R + 0.7152 G + 0.0722 B`.
    #[inline(always)]
    pub fn luminance(self) -> L {
        L::splat(0.2126) * self.r + L::splat(0.7152) * self.g + L::splat(0.0722) * self.b
    }
}

/// The lecture's colour multiplication `S * M`, channel by channel.
impl<L: Lane> Mul<Rgb<L>> for Rgb<L> {
    type Output = Rgb<L>;
    #[inline(always)]
    fn mul(self, m: Rgb<L>) -> Rgb<L> {
        Rgb { r: self.r * m.r, g: self.g * m.g, b: self.b * m.b }
    }
}

impl<L: Lane> MulAssign<Rgb<L>> for Rgb<L> {
    #[inline(always)]
    fn mul_assign(&mut self, m: Rgb<L>) {
        *self = *self * m;
    }
}

/// Scaling by a scalar, e.g. `M * S · max(0, n·l)`.
impl<L: Lane> Mul<L> for Rgb<L> {
    type Output = Rgb<L>;
    #[inline(always)]
    fn mul(self, s: L) -> Rgb<L> {
        Rgb { r: self.r * s, g: self.g * s, b: self.b * s }
    }
}

impl Mul<Rgb> for f32 {
    type Output = Rgb;
    #[inline(always)]
    fn mul(self, c: Rgb) -> Rgb {
        c * self
    }
}

impl<L: Lane> MulAssign<L> for Rgb<L> {
    #[inline(always)]
    fn mul_assign(&mut self, s: L) {
        *self = *self * s;
    }
}

impl<L: Lane> Add for Rgb<L> {
    type Output = Rgb<L>;
    #[inline(always)]
    fn add(self, o: Rgb<L>) -> Rgb<L> {
        Rgb { r: self.r + o.r, g: self.g + o.g, b: self.b + o.b }
    }
}

impl<L: Lane> AddAssign for Rgb<L> {
    #[inline(always)]
    fn add_assign(&mut self, o: Rgb<L>) {
        *self = *self + o;
    }
}

impl<L: Lane> Sub for Rgb<L> {
    type Output = Rgb<L>;
    #[inline(always)]
    fn sub(self, o: Rgb<L>) -> Rgb<L> {
        Rgb { r: self.r - o.r, g: self.g - o.g, b: self.b - o.b }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn star_operator_is_channel_wise() {
        let s = Rgb::new(1.0, 0.5, 0.25);
        let m = Rgb::new(0.2, 0.4, 0.8);
        assert_eq!(s * m, Rgb::new(0.2, 0.2, 0.2));
        // Commutative, and white is the identity.
        assert_eq!(m * s, s * m);
        assert_eq!(Rgb::WHITE * m, m);
        // A red light on a green material reflects nothing.
        assert_eq!(Rgb::new(1.0, 0.0, 0.0) * Rgb::new(0.0, 1.0, 0.0), Rgb::BLACK);
    }

    #[test]
    fn no_clamping_until_asked() {
        let c = Rgb::splat(0.75) + Rgb::splat(0.75);
        assert_eq!(c, Rgb::splat(1.5));
        assert_eq!(c.clamp01(), Rgb::WHITE);
    }
}
