//! Distance attenuation for point and spot lights.
//!
//! The lecture's point light does not fall off with distance, so [`Attenuation::None`] is
//! the default. Two common models are optional:
//!
//! - OpenGL's fixed-function model: `1 / (k_c + k_l·d + k_q·d²)`;
//! - glTF's (KHR_lights_punctual) physically based model: `1 / d²`, optionally multiplied by
//!   the range window `clamp(1 - (d / range)⁴, 0, 1)` so that the light reaches exactly zero
//!   at `range`.

use illume_lane::Lane;

/// How a point or spot light's colour falls off with the distance `d` to the surface.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Attenuation {
    /// No falloff: the lecture's model.
    #[default]
    None,
    /// `1 / (constant + linear·d + quadratic·d²)`; all coefficients ≥ 0, not all zero.
    Polynomial {
        /// k_c, unitless.
        constant: f32,
        /// k_l, per scene unit.
        linear: f32,
        /// k_q, per square scene unit.
        quadratic: f32,
    },
    /// `1 / d²`, times the window `clamp(1 - (d/range)⁴, 0, 1)` when `range` is given.
    InverseSquare {
        /// Distance (scene units, > 0) at which the light reaches zero; `None` for no cut-off.
        range: Option<f32>,
    },
}

impl Attenuation {
    /// The factor at distance `d` (scene units, ≥ 0), per lane. Never NaN or infinite for
    /// finite `d`: the inverse square is capped where `d` is tiny.
    #[inline(always)]
    pub fn factor<L: Lane>(&self, d: L) -> L {
        match *self {
            Attenuation::None => L::splat(1.0),
            Attenuation::Polynomial { constant, linear, quadratic } => {
                let denom = L::splat(constant) + L::splat(linear) * d + L::splat(quadratic) * d * d;
                // Capped like the inverse square (≤ 10⁸), so k_c = 0 cannot blow up next to
                // the light: the renderer's arithmetic stays finite (scene::limits).
                L::select(denom.gt(L::splat(0.0)), L::splat(1.0) / denom.max(L::splat(1e-8)), L::splat(1.0))
            }
            Attenuation::InverseSquare { range } => {
                // 1e-4 keeps the factor finite at the light's own position.
                let inv_sq = L::splat(1.0) / (d * d).max(L::splat(1e-8));
                match range {
                    Some(r) => {
                        let q = d / L::splat(r);
                        let q4 = (q * q) * (q * q);
                        inv_sq * (L::splat(1.0) - q4).clamp(0.0, 1.0)
                    }
                    None => inv_sq,
                }
            }
        }
    }

    /// Where the light reaches distance `d` at all (not beyond a range window), per lane.
    #[inline(always)]
    pub fn in_range<L: Lane>(&self, d: L) -> L::Mask {
        match *self {
            Attenuation::InverseSquare { range: Some(r) } => L::splat(r).gt(d),
            _ => L::all_set(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lecture_default_has_no_falloff() {
        assert_eq!(Attenuation::None.factor(0.0), 1.0);
        assert_eq!(Attenuation::None.factor(1e6), 1.0);
    }

    #[test]
    fn opengl_polynomial() {
        let a = Attenuation::Polynomial { constant: 1.0, linear: 0.5, quadratic: 0.25 };
        // 1 / (1 + 0.5·2 + 0.25·4) = 1/3
        assert!((a.factor(2.0) - 1.0 / 3.0).abs() < 1e-6);
        // No constant term: 1/(k_l·d) next to the light is capped at 10⁸, never infinite.
        let a = Attenuation::Polynomial { constant: 0.0, linear: 1e-3, quadratic: 0.0 };
        assert_eq!(a.factor(1e-30), 1e8);
        assert!((a.factor(2.0) - 500.0).abs() < 1e-3);
    }

    #[test]
    fn gltf_inverse_square_and_range_window() {
        let a = Attenuation::InverseSquare { range: None };
        assert!((a.factor(2.0) - 0.25).abs() < 1e-7);
        let w = Attenuation::InverseSquare { range: Some(4.0) };
        // d = 2: (1/4)·(1 - (1/2)^4) = 0.25 · 15/16
        assert!((w.factor(2.0) - 0.25 * 15.0 / 16.0).abs() < 1e-7);
        assert_eq!(w.factor(4.0), 0.0);
        assert_eq!(w.factor(5.0), 0.0);
        assert!(!w.in_range(4.0f32) && w.in_range(3.9f32) && a.in_range(1e30f32));
        assert!(a.factor(0.0).is_finite());
    }
}
