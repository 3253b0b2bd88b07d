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

use crate::{Rgb, Shadow};
use glam::Vec3;
use illume_lane::{Lane, Vector};

/// What a light delivers to one surface point (or to one point per lane of `L`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incident<L: Lane = f32> {
    /// The lecture's l: unit vector from the surface point towards the light.
    pub to_light: L::Vec3,
    /// The lecture's S at this point: the light colour after attenuation and cone factor.
    pub color: Rgb<L>,
    /// Distance to the light (`f32::INFINITY` for a directional light).
    pub distance: L,
}

/// What [`Light::reach`] answers: the incident light, and in which lanes it reaches the
/// point (elsewhere the incident values mean nothing).
pub type Reach<L> = (Incident<L>, <L as Lane>::Mask);

/// The one-point answer of a [`Reach`]: `None` where the light does not reach.
#[inline]
pub(crate) fn one((incident, reaches): Reach<f32>) -> Option<Incident> {
    reaches.then_some(incident)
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

/// The lights that reach a point, in order: [`Light::reaching`].
pub struct Reaching<'a, L: Lane> {
    lights: &'a [Light],
    position: L::Vec3,
    next: usize,
}

impl<L: Lane> Iterator for Reaching<'_, L> {
    type Item = (usize, Incident<L>, L::Mask);

    #[inline(always)]
    fn next(&mut self) -> Option<Self::Item> {
        while let Some(light) = self.lights.get(self.next) {
            let index = self.next;
            self.next += 1;
            let (incident, reaches) = light.reach::<L>(self.position);
            if L::any(reaches) {
                return Some((index, incident, reaches));
            }
        }
        None
    }
}

impl Light {
    /// The light arriving at `position` (world space), or `None` where this light does not
    /// reach it (outside a spot's cone, beyond a range window, or at the light's own
    /// position): [`Light::reach`] for one point.
    #[inline]
    pub fn incident(&self, position: Vec3) -> Option<Incident> {
        one(self.reach::<f32>(position))
    }

    /// The light arriving at each lane's `position`, and where it reaches.
    #[inline(always)]
    pub fn reach<L: Lane>(&self, position: L::Vec3) -> Reach<L> {
        match self {
            Light::Directional(l) => (l.incident(), L::all_set()),
            Light::Point(l) => l.reach(position),
            Light::Spot(l) => l.reach(position),
        }
    }

    /// What each light delivers at `position`, for the lights that reach at least one lane:
    /// `(index in lights, incident, lanes reached)`, the one loop over lights of the
    /// reflection models. An iterator with no closure, so that a `for` loop over it inlines
    /// whole into each instruction set's instance of the pixel loop.
    #[inline(always)]
    pub fn reaching<L: Lane>(lights: &[Light], position: L::Vec3) -> Reaching<'_, L> {
        Reaching { lights, position, next: 0 }
    }

    /// The light's colour before attenuation.
    pub fn color(&self) -> Rgb {
        match self {
            Light::Directional(l) => l.color,
            Light::Point(l) => l.color,
            Light::Spot(l) => l.color,
        }
    }

    /// Its shadow, if it casts one.
    pub fn shadow(&self) -> Option<Shadow> {
        match self {
            Light::Directional(l) => l.shadow,
            Light::Point(l) => l.shadow,
            Light::Spot(l) => l.shadow,
        }
    }

    /// The shadow it casts set to `shadow` (`None`: none).
    pub fn set_shadow(&mut self, shadow: Option<Shadow>) {
        match self {
            Light::Directional(l) => l.shadow = shadow,
            Light::Point(l) => l.shadow = shadow,
            Light::Spot(l) => l.shadow = shadow,
        }
    }

    /// The same light casting `shadow` (`None`: none).
    pub fn with_shadow(mut self, shadow: Option<Shadow>) -> Light {
        self.set_shadow(shadow);
        self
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

/// Unit vector and distance from each lane's `from` to `to`, and where there is a
/// direction (the points do not coincide and the distance is finite).
#[inline(always)]
pub(crate) fn direction_and_distance<L: Lane>(from: L::Vec3, to: Vec3) -> (L::Vec3, L, L::Mask) {
    let d = L::Vec3::uniform(to) - from;
    let len2 = d.dot(d);
    let ok = L::and(len2.gt(L::splat(0.0)), len2.finite());
    let len = len2.sqrt();
    (d / len, len, ok)
}
