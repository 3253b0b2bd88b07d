//! The built-in procedural environment: a sky gradient, a sun and a ground grid, so that
//! everything works with no files. Its colour for a unit direction d = (x, y, z) (y up) is
//! a formula anyone can evaluate (linear RGB):
//!
//! ```text
//! sky(d)    = H + (Z − H)·√y                                     for y ≥ 0
//! ground(d) = H + (G(d) − H)·min(1, −4y)                         for y < 0
//!             G(d) = L where the ray from the origin meets the plane y = −1 within w
//!                    of a grid line: with (u, v) = (x, z)/(−y),
//!                    min(|u − round(u)|, |v − round(v)|) < w;  G(d) = D elsewhere
//! sun(d)    = E · max(0, d·s)^k                                  (every direction)
//! L(d)      = sky(d) or ground(d), + sun(d)
//! ```
//!
//! with the horizon `H = (0.80, 0.85, 0.95)`, the zenith `Z = (0.10, 0.25, 0.65)`, the ground
//! `D = (0.16, 0.14, 0.12)`, the grid lines `L = (0.60, 0.60, 0.60)` of half-width `w = 0.03`
//! (grid spacing 1, the plane one unit below the viewer), the sun direction
//! `s = normalize(0.5, 1.0, 0.7)` (where the showcase's key light comes from), the sun's
//! colour `E = (40, 36, 30)` and its exponent `k = 1200` (about 2° across at half maximum).
//! The sky and the ground both give H at the horizon, so L is continuous there; the ground
//! fades into H towards the horizon, where the grid would be finer than any texel.
//!
//! [`procedural_cube`] bakes L into a cube map, each texel the mean of 2×2 sub-samples.

use super::{CubeMap, Face};
use crate::Rgb;
use glam::Vec3;

/// H: the horizon's colour.
pub const HORIZON: Rgb = Rgb::new(0.80, 0.85, 0.95);
/// Z: the zenith's colour.
pub const ZENITH: Rgb = Rgb::new(0.10, 0.25, 0.65);
/// D: the ground between the grid lines.
pub const GROUND: Rgb = Rgb::new(0.16, 0.14, 0.12);
/// L: the grid lines.
pub const GRID: Rgb = Rgb::new(0.60, 0.60, 0.60);
/// w: half-width of a grid line, in grid units.
pub const GRID_HALF_WIDTH: f32 = 0.03;
/// E: the sun's peak colour (HDR).
pub const SUN: Rgb = Rgb::new(40.0, 36.0, 30.0);
/// k: the sun lobe's exponent.
pub const SUN_EXPONENT: f32 = 1200.0;

/// s: the unit direction towards the sun.
pub fn sun_direction() -> Vec3 {
    Vec3::new(0.5, 1.0, 0.7).normalize()
}

/// L(d), the procedural environment's colour in unit direction `d` (see the module).
pub fn procedural(d: Vec3) -> Rgb {
    let base = if d.y >= 0.0 {
        HORIZON + (ZENITH - HORIZON) * d.y.sqrt()
    } else {
        let (u, v) = (d.x / -d.y, d.z / -d.y);
        let near_line = (u - u.round()).abs().min((v - v.round()).abs()) < GRID_HALF_WIDTH;
        let g = if near_line { GRID } else { GROUND };
        HORIZON + (g - HORIZON) * (-4.0 * d.y).min(1.0)
    };
    base + SUN * d.dot(sun_direction()).max(0.0).powf(SUN_EXPONENT)
}

/// The procedural environment baked into a cube map of `size × size` texels per face, each
/// texel the mean of [`procedural`] at 2×2 sub-sample directions.
pub fn procedural_cube(size: usize) -> CubeMap {
    let n = size as f32;
    let faces: [Vec<Rgb>; 6] = std::array::from_fn(|f| {
        let face = Face::ALL[f];
        let mut texels = Vec::with_capacity(size * size);
        for j in 0..size {
            for i in 0..size {
                let mut c = Rgb::BLACK;
                for (di, dj) in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)] {
                    let d = face.direction((i as f32 + di) / n, (j as f32 + dj) / n).normalize();
                    c += procedural(d);
                }
                texels.push(c * 0.25);
            }
        }
        texels
    });
    CubeMap::from_faces(size, faces)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_formula_at_known_directions() {
        // Zenith: Z plus the sun's tail (s·y = 1/√1.74 ≈ 0.758, and 0.758^1200 ≈ 0).
        assert!((procedural(Vec3::Y) - ZENITH).max_channel().abs() < 1e-6);
        // Straight down: the plane is hit at (0, 0), on a grid line.
        assert!((procedural(Vec3::NEG_Y) - GRID).max_channel().abs() < 1e-6);
        // Down at (0.5, −1, 0.5): the ground between lines.
        assert!((procedural(Vec3::new(0.5, -1.0, 0.5).normalize()) - GROUND).max_channel().abs() < 1e-6);
        // The horizon from above and below.
        let above = procedural(Vec3::new(1.0, 1e-7, 0.0).normalize());
        let below = procedural(Vec3::new(1.0, -1e-7, 0.0).normalize());
        assert!((above - HORIZON).max_channel().abs() < 1e-3 && (below - HORIZON).max_channel().abs() < 1e-3);
        // At the sun: the sky at y = s.y plus E.
        let s = sun_direction();
        let sky = HORIZON + (ZENITH - HORIZON) * s.y.sqrt();
        assert!((procedural(s) - (sky + SUN)).max_channel().abs() < 1e-4);
    }

    #[test]
    fn the_baked_cube_matches_the_formula_where_it_is_smooth() {
        let cube = procedural_cube(16);
        let d = Vec3::new(-0.3, 0.6, -0.74).normalize();
        assert!((cube.sample(d) - procedural(d)).max_channel().abs() < 0.02);
    }
}
