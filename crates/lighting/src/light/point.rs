//! Point light: a position in space radiating equally in all directions.
//!
//! `l = normalize(light_pos - pos)`; `S = colour · attenuation(|light_pos - pos|)`, where the
//! attenuation is 1 by default (the lecture's model) and optionally one of [`Attenuation`]'s.

use super::{direction_and_distance, Attenuation, Incident, Reach};
use crate::{Rgb, Shadow};
use glam::Vec3;
use illume_lane::Lane;

/// A light at a position, radiating in all directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// World-space position.
    pub position: Vec3,
    /// The light colour S (linear RGB, ≥ 0).
    pub color: Rgb,
    /// Falloff with distance; none by default.
    pub attenuation: Attenuation,
    /// Its shadow, if it casts one (see [`crate::shadow`]); `None` by default.
    pub shadow: Option<Shadow>,
}

impl Point {
    /// A point light with no attenuation.
    pub fn new(position: Vec3, color: Rgb) -> Point {
        Point { position, color, attenuation: Attenuation::None, shadow: None }
    }

    /// The light at each lane's `pos`, and where it reaches (not at the light's own position,
    /// not beyond its range).
    #[inline(always)]
    pub fn reach<L: Lane>(&self, pos: L::Vec3) -> Reach<L> {
        let (to_light, distance, ok) = direction_and_distance::<L>(pos, self.position);
        let reaches = L::and(ok, self.attenuation.in_range(distance));
        let color = match self.attenuation {
            // The lecture's point light: S as it is (the same bits as S · 1).
            Attenuation::None => Rgb::uniform(self.color),
            a => Rgb::uniform(self.color) * a.factor(distance),
        };
        (Incident { to_light, color, distance }, reaches)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Light;

    #[test]
    fn l_points_to_the_light() {
        let p = Point::new(Vec3::new(0.0, 3.0, 4.0), Rgb::WHITE);
        let i = Light::from(p).incident(Vec3::ZERO).unwrap();
        assert!((i.to_light - Vec3::new(0.0, 0.6, 0.8)).length() < 1e-6);
        assert_eq!(i.distance, 5.0);
        assert_eq!(i.color, Rgb::WHITE, "no attenuation by default");
        assert!(Light::from(p).incident(p.position).is_none());
    }
}
