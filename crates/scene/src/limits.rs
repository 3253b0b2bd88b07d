//! The largest values input may give, chosen so that the renderer's arithmetic stays finite.
//!
//! Light adds up: a pixel is a sum over lights of `M · S · attenuation`, averaged over
//! samples, blended by opacity. With every colour channel (light colours, reflectances,
//! ambient, background, environment texels) at most [`MAX_COLOR`] and every intensity at
//! most [`MAX_INTENSITY`], one light's term is at most 10⁶ · 10⁶ · 10⁹ · 10⁸ (the inverse
//! square's cap) = 10²⁹, far below `f32::MAX` ≈ 3.4 · 10³⁸, so no product overflows and
//! no `∞ · 0` or `∞ − ∞` makes a NaN. The bounds are far beyond any real scene (the sun in
//! a glTF file is about 10⁵ lux).

/// The largest colour channel accepted anywhere (linear units).
pub const MAX_COLOR: f32 = 1e6;

/// The largest light intensity (a multiplier of the light's colour) accepted.
pub const MAX_INTENSITY: f32 = 1e9;
