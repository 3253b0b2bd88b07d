//! Distance attenuation for point and spot lights.
//!
//! The lecture's point light does not fall off with distance, so [`Attenuation::None`] is
//! the default. Two common models are optional:
//!
//! - OpenGL's fixed-function model: `1 / (k_c + k_l·d + k_q·d²)`;
//! - glTF's (KHR_lights_punctual) physically based model: `1 / d²`, optionally multiplied by
//!   the range window `clamp(1 - (d / range)⁴, 0, 1)` so that the light reaches exactly zero
//!   at `range`.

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
    /// The factor at distance `d` (scene units, ≥ 0). Never NaN or infinite for finite
    /// `d`: the inverse square is capped where `d` is tiny.
    #[inline]
    pub fn factor(&self, d: f32) -> f32 {
        match *self {
            Attenuation::None => 1.0,
            Attenuation::Polynomial { constant, linear, quadratic } => {
                let denom = constant + linear * d + quadratic * d * d;
                if denom > 0.0 {
                    1.0 / denom
                } else {
                    1.0
                }
            }
            Attenuation::InverseSquare { range } => {
                // 1e-4 keeps the factor finite at the light's own position.
                let inv_sq = 1.0 / (d * d).max(1e-8);
                match range {
                    Some(r) => {
                        let q = d / r;
                        let q4 = (q * q) * (q * q);
                        inv_sq * (1.0 - q4).clamp(0.0, 1.0)
                    }
                    None => inv_sq,
                }
            }
        }
    }

    /// Whether the light is cut off entirely at distance `d` (beyond a range window).
    #[inline]
    pub fn beyond_range(&self, d: f32) -> bool {
        matches!(*self, Attenuation::InverseSquare { range: Some(r) } if d >= r)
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
        assert!(w.beyond_range(4.0));
        assert!(a.factor(0.0).is_finite());
    }
}
