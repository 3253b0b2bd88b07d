//! What a reflection model sees of the geometry at one point (or at one point per lane).

use glam::Vec3;
use illume_lane::{Lane, Vector};

/// A surface point in world space, with every direction pointing away from the surface;
/// `Surface<L>` holds one point per lane of `L` (see [`illume_lane`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface<L: Lane = f32> {
    /// World-space position.
    pub position: L::Vec3,
    /// The lecture's n: unit surface normal, on the side being lit (two-sided lighting flips
    /// it for back faces before it gets here).
    pub normal: L::Vec3,
    /// The lecture's v: unit vector from the surface point towards the eye.
    pub to_eye: L::Vec3,
}

impl Surface {
    /// A surface point seen from `eye`: [`Surface::seen_from`] for one point.
    #[inline]
    pub fn new(position: Vec3, normal: Vec3, eye: Vec3) -> Surface {
        Surface::seen_from(position, normal, eye)
    }
}

impl<L: Lane> Surface<L> {
    /// Surface points seen from `eye`: `v = normalize(eye − position)`, and `normal`
    /// normalized. A point at the eye looks along +z (`v = (0, 0, 1)`), and a zero or
    /// non-finite normal falls back to facing the eye (`n = v`), so that no NaN reaches a
    /// pixel.
    #[inline(always)]
    pub fn seen_from(position: L::Vec3, normal: L::Vec3, eye: Vec3) -> Surface<L> {
        let to_eye = (L::Vec3::uniform(eye) - position).normalize_or(L::Vec3::uniform(Vec3::Z));
        let normal = normal.normalize_or(to_eye);
        Surface { position, normal, to_eye }
    }

    /// The point of lane `i`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Surface {
        Surface { position: self.position.lane(i), normal: self.normal.lane(i), to_eye: self.to_eye.lane(i) }
    }
}
