//! Light sources: where is the light coming from?
//!
//! Each light answers one question for a surface point: the direction to the light `l`
//! (the lecture's l, unit length, pointing away from the surface) and the light colour `S`
//! arriving there. That answer is an [`Incident`]; reflection models see nothing else of a
//! light, and lights know nothing of materials.
//!
//! | light | l | S at the point |
//! |---|---|---|
//! | [`Directional`] | `-dir` | colour |
//! | [`Point`] | `normalize(light_pos - pos)` | colour · attenuation(d) |
//! | [`Spot`] | `normalize(light_pos - pos)` | colour · attenuation(d) · cone(l), zero outside the cone |
//!
//! The global ambient light `S_ambient` has no direction and is passed to reflection models
//! separately.

mod attenuation;
mod directional;
mod point;
mod spot;

pub use attenuation::Attenuation;
pub use directional::Directional;
pub use point::Point;
pub use spot::Spot;

use crate::Rgb;
use glam::Vec3;

/// What a light delivers to one surface point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incident {
    /// The lecture's l: unit vector from the surface point towards the light.
    pub to_light: Vec3,
    /// The lecture's S at this point: the light colour after attenuation and cone factor.
    pub color: Rgb,
    /// Distance to the light (`f32::INFINITY` for a directional light).
    pub distance: f32,
}

/// A light source of any kind. A closed set, so an enum: the per-pixel loop matches on it
/// instead of calling through a trait object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// Infinitely far away, parallel rays.
    Directional(Directional),
    /// A position radiating in all directions.
    Point(Point),
    /// A position and a cone.
    Spot(Spot),
}

impl Light {
    /// The light arriving at `position` (world space), or `None` where this light does not
    /// reach it (outside a spot's cone, beyond a range window, or at the light's own
    /// position).
    #[inline]
    pub fn incident(&self, position: Vec3) -> Option<Incident> {
        match self {
            Light::Directional(l) => Some(l.incident()),
            Light::Point(l) => l.incident(position),
            Light::Spot(l) => l.incident(position),
        }
    }

    /// The light's colour before attenuation.
    pub fn color(&self) -> Rgb {
        match self {
            Light::Directional(l) => l.color,
            Light::Point(l) => l.color,
            Light::Spot(l) => l.color,
        }
    }

    /// A short name of the light's type: `"directional"`, `"point"` or `"spot"`.
    pub fn kind(&self) -> &'static str {
        match self {
            Light::Directional(_) => "directional",
            Light::Point(_) => "point",
            Light::Spot(_) => "spot",
        }
    }
}

impl From<Directional> for Light {
    fn from(l: Directional) -> Light {
        Light::Directional(l)
    }
}
impl From<Point> for Light {
    fn from(l: Point) -> Light {
        Light::Point(l)
    }
}
impl From<Spot> for Light {
    fn from(l: Spot) -> Light {
        Light::Spot(l)
    }
}

/// Unit vector and distance from `from` to `to`; `None` when they coincide (no direction).
#[inline]
pub(crate) fn direction_and_distance(from: Vec3, to: Vec3) -> Option<(Vec3, f32)> {
    let d = to - from;
    let len2 = d.length_squared();
    if len2 > 0.0 && len2.is_finite() {
        let len = len2.sqrt();
        Some((d / len, len))
    } else {
        None
    }
}
