//! SIMD over pixels: the lane types of [`illume_lane`], which the lighting formulas are
//! written over, re-exported for the pixel loops.

pub use illume_lane::{pow, F32x8, I32x8, Lane, Vec3x8, Vector, LANES, POW_MAX_ERROR};
