//! What a reflection model sees of the geometry at one point.

use glam::Vec3;

/// A surface point in world space, with every direction pointing away from the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// World-space position.
    pub position: Vec3,
    /// The lecture's n: unit surface normal, on the side being lit (two-sided lighting flips
    /// it for back faces before it gets here).
    pub normal: Vec3,
    /// The lecture's v: unit vector from the surface point towards the eye.
    pub to_eye: Vec3,
}

impl Surface {
    /// A surface point seen from `eye`. `normal` is normalized here; a zero or non-finite
    /// normal falls back to facing the eye, so that no NaN reaches a pixel.
    #[inline]
    pub fn new(position: Vec3, normal: Vec3, eye: Vec3) -> Surface {
        let to_eye = (eye - position).try_normalize().unwrap_or(Vec3::Z);
        let normal = normal.try_normalize().unwrap_or(to_eye);
        Surface { position, normal, to_eye }
    }
}
