//! Spot light: a position and a cone.
//!
//! The cone has a central direction `dir` and an opening angle θ from the central direction
//! to the edge. The lecture's test is
//!
//! ```text
//! point is lit  ⇔  acos(dot(l, -dir)) < θ  ⇔  dot(l, -dir) > cos θ
//! ```
//!
//! and the right-hand form is what is evaluated: cos θ is stored at construction, so no
//! `acos` runs per pixel. The edge is hard by default. An optional inner angle θ_i < θ gives
//! a soft edge with glTF's (KHR_lights_punctual) smoothing: with
//! `t = clamp((dot(l, -dir) - cos θ) / (cos θ_i - cos θ), 0, 1)`, the cone factor is `t²`.
//! Distance attenuation is as for point lights.

use super::{direction_and_distance, one, Attenuation, Incident, Reach};
use crate::{Rgb, Shadow};
use glam::Vec3;
use illume_lane::{Lane, Vector};

/// A light at a position that lights only a cone around its central direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    /// World-space position.
    pub position: Vec3,
    /// Unit central direction, where the cone points (world space).
    direction: Vec3,
    /// The light colour S (linear RGB, ≥ 0).
    pub color: Rgb,
    /// Falloff with distance; none by default.
    pub attenuation: Attenuation,
    /// cos θ for the outer angle θ.
    cos_outer: f32,
    /// For a soft edge: `1 / (cos θ_i - cos θ)`; 0 for a hard edge.
    soft_scale: f32,
    /// θ in radians, kept for reporting.
    outer: f32,
    /// θ_i in radians, if soft.
    inner: Option<f32>,
    /// Its shadow, if it casts one (see [`crate::shadow`]); `None` by default.
    pub shadow: Option<Shadow>,
}

impl Spot {
    /// A hard-edged spot at `position` pointing along `direction` (normalized here; a zero
    /// vector becomes -y) with opening angle `angle_rad` (θ, radians, in (0, π)) from the
    /// central direction to the edge.
    pub fn new(position: Vec3, direction: Vec3, angle_rad: f32, color: Rgb) -> Spot {
        Spot {
            position,
            direction: direction.try_normalize().unwrap_or(Vec3::NEG_Y),
            color,
            attenuation: Attenuation::None,
            cos_outer: angle_rad.cos(),
            soft_scale: 0.0,
            outer: angle_rad,
            inner: None,
            shadow: None,
        }
    }

    /// The same spot with a soft edge from `inner_rad` (θ_i, full light inside) to the outer
    /// angle θ (no light outside). An inner angle ≥ θ keeps the edge hard.
    pub fn with_inner_angle(mut self, inner_rad: f32) -> Spot {
        let cos_inner = inner_rad.cos();
        if inner_rad < self.outer && cos_inner > self.cos_outer {
            self.soft_scale = 1.0 / (cos_inner - self.cos_outer);
            self.inner = Some(inner_rad);
        } else {
            self.soft_scale = 0.0;
            self.inner = None;
        }
        self
    }

    /// The same spot with distance attenuation.
    pub fn with_attenuation(mut self, attenuation: Attenuation) -> Spot {
        self.attenuation = attenuation;
        self
    }

    /// Unit central direction.
    pub fn direction(&self) -> Vec3 {
        self.direction
    }

    /// The opening angle θ in radians.
    pub fn angle(&self) -> f32 {
        self.outer
    }

    /// The inner angle θ_i in radians, for a soft-edged spot.
    pub fn inner_angle(&self) -> Option<f32> {
        self.inner
    }

    /// The cone factor for `cos_angle = dot(l, -dir)`: 0 outside the cone, 1 inside a hard
    /// cone, glTF's `t²` ramp inside a soft one.
    #[inline(always)]
    pub fn cone<L: Lane>(&self, cos_angle: L) -> L {
        let inside = cos_angle.gt(L::splat(self.cos_outer));
        let factor = if self.soft_scale == 0.0 {
            L::splat(1.0)
        } else {
            let t = ((cos_angle - L::splat(self.cos_outer)) * L::splat(self.soft_scale)).min(L::splat(1.0));
            t * t
        };
        L::select(inside, factor, L::splat(0.0))
    }

    /// The light at `pos`; `None` outside the cone, at the light's position or beyond range.
    #[inline]
    pub fn incident(&self, pos: Vec3) -> Option<Incident> {
        one(self.reach::<f32>(pos))
    }

    /// The light at each lane's `pos`, and where it reaches (inside the cone, not at the
    /// light's position, not beyond range).
    #[inline(always)]
    pub fn reach<L: Lane>(&self, pos: L::Vec3) -> Reach<L> {
        let (to_light, distance, ok) = direction_and_distance::<L>(pos, self.position);
        let cone = self.cone(to_light.dot(L::Vec3::uniform(-self.direction)));
        let reaches = L::and(L::and(ok, cone.gt(L::splat(0.0))), self.attenuation.in_range(distance));
        let color = Rgb::uniform(self.color) * (cone * self.attenuation.factor(distance));
        (Incident { to_light, color, distance }, reaches)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spot_down(deg: f32) -> Spot {
        Spot::new(Vec3::new(0.0, 1.0, 0.0), Vec3::NEG_Y, deg.to_radians(), Rgb::WHITE)
    }

    /// A point on the floor at `deg` degrees from the spot's axis, seen from 1 unit above.
    fn floor_at(deg: f32) -> Vec3 {
        Vec3::new(deg.to_radians().tan(), 0.0, 0.0)
    }

    #[test]
    fn cone_boundary_is_theta() {
        let s = spot_down(30.0);
        assert!(s.incident(floor_at(29.9)).is_some(), "just inside is lit");
        assert!(s.incident(floor_at(30.1)).is_none(), "just outside is dark");
        let i = s.incident(Vec3::ZERO).unwrap();
        assert_eq!(i.color, Rgb::WHITE, "hard edge: full light inside");
    }

    #[test]
    fn soft_edge_ramps_between_inner_and_outer() {
        let s = spot_down(30.0).with_inner_angle(20.0_f32.to_radians());
        assert_eq!(s.incident(floor_at(10.0)).unwrap().color, Rgb::WHITE);
        let mid = s.incident(floor_at(25.0)).unwrap().color.r;
        assert!(mid > 0.0 && mid < 1.0);
        // glTF: t = (cos 25° - cos 30°) / (cos 20° - cos 30°), factor t².
        let c = |d: f32| d.to_radians().cos();
        let t = (c(25.0) - c(30.0)) / (c(20.0) - c(30.0));
        assert!((mid - t * t).abs() < 1e-4);
        assert!(s.incident(floor_at(30.5)).is_none());
    }

    #[test]
    fn wide_spot_beyond_ninety_degrees() {
        let s = spot_down(120.0);
        // 100° from the axis: above the spot's plane, still inside a 120° cone.
        let p = Vec3::new(1.0, 1.0 + 100.0_f32.to_radians().cos().abs() / 100.0_f32.to_radians().sin(), 0.0);
        assert!(s.incident(p).is_some());
    }
}
