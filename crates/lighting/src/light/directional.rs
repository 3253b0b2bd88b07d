//! Directional light: infinitely far away, parallel rays, like the sun.
//!
//! `l = -dir`, where `dir` is the direction in which the light travels. No falloff.

use super::Incident;
use crate::{Rgb, Shadow};
use glam::Vec3;
use illume_lane::{Lane, Vector};

/// A light infinitely far away whose rays travel along `direction`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Directional {
    /// Unit vector in which the light travels (world space). The lecture's `dir`.
    direction: Vec3,
    /// The light colour S (linear RGB, ≥ 0).
    pub color: Rgb,
    /// Its shadow, if it casts one (see [`crate::shadow`]); `None` by default.
    pub shadow: Option<Shadow>,
}

impl Directional {
    /// A directional light travelling along `direction` (normalized here; a zero vector
    /// becomes straight down, -y).
    pub fn new(direction: Vec3, color: Rgb) -> Directional {
        Directional { direction: direction.try_normalize().unwrap_or(Vec3::NEG_Y), color, shadow: None }
    }

    /// Unit vector in which the light travels.
    pub fn direction(&self) -> Vec3 {
        self.direction
    }

    /// The same for every point: `l = -dir`.
    #[inline(always)]
    pub fn incident<L: Lane>(&self) -> Incident<L> {
        Incident {
            to_light: L::Vec3::uniform(-self.direction),
            color: Rgb::uniform(self.color),
            distance: L::splat(f32::INFINITY),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn l_is_minus_dir_normalized() {
        let l = Directional::new(Vec3::new(0.0, -2.0, 0.0), Rgb::WHITE).incident::<f32>();
        assert_eq!(l.to_light, Vec3::Y);
        assert_eq!(l.color, Rgb::WHITE);
    }
}
