//! Polygons to triangles by ear clipping, for OBJ faces with more than three corners.
//!
//! A face is projected onto its best-fit plane, whose normal is Newell's
//! `n = Σ (p_i − p_{i+1}) × … ` (componentwise `n_x = Σ (y_i − y_j)(z_i + z_j)` over the
//! edges i → j, and cyclically for y and z): the polygon's vector area, which exists for
//! concave and slightly non-planar polygons alike and points the way the corners wind. In
//! that plane, with axes `u`, `v = n × u`, the polygon winds counter-clockwise; an ear is a
//! corner `b` with neighbours `a`, `c` where the turn `a → b → c` is convex and no other
//! corner lies in the triangle `a b c`. Clipping ears one by one leaves `k − 2` triangles that
//! tile a simple polygon exactly, each in the face's own winding. A face that is not simple
//! (it crosses itself) or has no area may leave no ear: its rest is fanned, as before.
//!
//! Cost: O(k²) for k corners (each ear test scans the corners); faces beyond [`MAX_CLIPPED`]
//! corners are fanned, so no file can make loading quadratic in its size.

use glam::{Vec2, Vec3};

/// Faces with more corners than this are fanned instead (ear clipping is O(k²)).
pub const MAX_CLIPPED: usize = 4096;

/// Newell's normal of the polygon `points` (not normalized: its length is twice the area of
/// a planar polygon).
pub fn newell_normal(points: &[Vec3]) -> Vec3 {
    let mut n = Vec3::ZERO;
    for (i, &p) in points.iter().enumerate() {
        let q = points[(i + 1) % points.len()];
        n += Vec3::new((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x), (p.x - q.x) * (p.y + q.y));
    }
    n
}

/// Scratch space reused from face to face.
#[derive(Default)]
pub struct EarClipper {
    flat: Vec<Vec2>,
    left: Vec<usize>,
}

impl EarClipper {
    /// Appends triangles that tile the polygon `points` (corner indices into `points`, in the
    /// polygon's winding) to `out`: `points.len() − 2` of them.
    pub fn triangulate(&mut self, points: &[Vec3], out: &mut Vec<[usize; 3]>) {
        let k = points.len();
        if k < 3 {
            return;
        }
        let fan = |from: &[usize], out: &mut Vec<[usize; 3]>| {
            for w in 1..from.len().saturating_sub(1) {
                out.push([from[0], from[w], from[w + 1]]);
            }
        };
        self.left.clear();
        self.left.extend(0..k);
        if k == 3 || k > MAX_CLIPPED {
            fan(&self.left, out);
            return;
        }
        let n = newell_normal(points);
        let Some(n) = n.try_normalize() else {
            fan(&self.left, out);
            return;
        };
        let u = n.any_orthonormal_vector();
        let v = n.cross(u);
        // Centred, so that far-away faces keep their precision.
        let centre = points.iter().copied().sum::<Vec3>() / k as f32;
        self.flat.clear();
        self.flat.extend(points.iter().map(|&p| Vec2::new((p - centre).dot(u), (p - centre).dot(v))));
        let flat = &self.flat;
        let left = &mut self.left;
        let cross = |a: Vec2, b: Vec2, c: Vec2| (b - a).perp_dot(c - b);
        // From corner 1, moving on after each ear: a convex polygon gets the fan around
        // corner 0, as before ear clipping.
        let mut i = 1;
        let mut misses = 0;
        while left.len() > 3 {
            let m = left.len();
            let (ia, ib, ic) = (left[(i + m - 1) % m], left[i % m], left[(i + 1) % m]);
            let (a, b, c) = (flat[ia], flat[ib], flat[ic]);
            let convex = cross(a, b, c) > 0.0;
            let ear = convex
                && !left.iter().any(|&j| {
                    if j == ia || j == ib || j == ic {
                        return false;
                    }
                    let p = flat[j];
                    // Inside or on the triangle (a corner that only touches it, at a, b or
                    // c's position, does not block).
                    p != a
                        && p != b
                        && p != c
                        && (b - a).perp_dot(p - a) >= 0.0
                        && (c - b).perp_dot(p - b) >= 0.0
                        && (a - c).perp_dot(p - c) >= 0.0
                });
            if ear {
                out.push([ia, ib, ic]);
                left.remove(i % m);
                misses = 0;
                i %= m - 1;
            } else {
                misses += 1;
                if misses > m {
                    // No ear: a polygon that crosses itself, or degenerate.
                    break;
                }
                i = (i + 1) % m;
            }
        }
        fan(left, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The area of the 2-D polygon (shoelace), positive counter-clockwise.
    fn shoelace(p: &[Vec2]) -> f32 {
        (0..p.len()).map(|i| p[i].perp_dot(p[(i + 1) % p.len()])).sum::<f32>() * 0.5
    }

    fn check(points: &[Vec3]) -> Vec<[usize; 3]> {
        let mut out = Vec::new();
        EarClipper::default().triangulate(points, &mut out);
        assert_eq!(out.len(), points.len() - 2);
        let n = newell_normal(points).normalize();
        let (u, v) = (n.any_orthonormal_vector(), n.cross(n.any_orthonormal_vector()));
        let flat: Vec<Vec2> = points.iter().map(|p| Vec2::new(p.dot(u), p.dot(v))).collect();
        let mut sum = 0.0;
        for t in &out {
            let a = shoelace(&[flat[t[0]], flat[t[1]], flat[t[2]]]);
            assert!(a > -1e-6, "every triangle winds as the polygon: {t:?} has area {a}");
            sum += a;
        }
        let area = shoelace(&flat);
        assert!((sum - area).abs() <= 1e-4 * area.abs().max(1.0), "the triangles tile it: {sum} vs {area}");
        out
    }

    #[test]
    fn concave_polygons_are_tiled_exactly() {
        // A U shape: a fan from corner 0 would cover its notch.
        let u =
            [(0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (2.0, 3.0), (2.0, 1.0), (1.0, 1.0), (1.0, 3.0), (0.0, 3.0)];
        check(&u.map(|(x, y)| Vec3::new(x, y, 0.0)));
        // A five-pointed star, and a comb, in a tilted plane.
        let star: Vec<Vec3> = (0..10)
            .map(|i| {
                let a = i as f32 * std::f32::consts::PI / 5.0;
                let r = if i % 2 == 0 { 1.0 } else { 0.4 };
                Vec3::new(r * a.cos(), r * a.sin(), 0.3 * r * a.cos())
            })
            .collect();
        check(&star);
        let comb = [
            (0.0, 0.0),
            (5.0, 0.0),
            (5.0, 3.0),
            (4.0, 3.0),
            (4.0, 1.0),
            (3.0, 1.0),
            (3.0, 3.0),
            (2.0, 3.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 3.0),
            (0.0, 3.0),
        ];
        check(&comb.map(|(x, y)| Vec3::new(x, 0.5 * y, y)));
        // Clockwise as seen from +z: the normal points to −z and the tiling holds.
        let cw: Vec<Vec3> = u.iter().rev().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect();
        check(&cw);
        assert!(newell_normal(&cw).z < 0.0);
    }

    #[test]
    fn non_planar_polygons_use_the_best_fit_plane() {
        // A concave hexagon whose corners are lifted alternately off z = 0.
        let p = [
            (0.0, 0.0, 0.05),
            (4.0, 0.0, -0.05),
            (4.0, 4.0, 0.05),
            (2.0, 1.0, -0.05),
            (0.0, 4.0, 0.05),
            (0.5, 2.0, -0.05),
        ]
        .map(|(x, y, z)| Vec3::new(x, y, z));
        let n = newell_normal(&p).normalize();
        assert!(n.z > 0.99, "{n:?}");
        let tris = check(&p);
        // Corner 3 (the dent) is never the tip of a fan across the notch: no triangle holds
        // both neighbours of the dent with a corner beyond it.
        assert!(!tris.iter().any(|t| t.contains(&2) && t.contains(&4) && !t.contains(&3)));
    }

    #[test]
    fn degenerate_and_huge_faces_fan() {
        let line = [Vec3::ZERO, Vec3::X, Vec3::X * 2.0, Vec3::X * 3.0];
        let mut out = Vec::new();
        EarClipper::default().triangulate(&line, &mut out);
        assert_eq!(out, [[0, 1, 2], [0, 2, 3]]);
        // A convex face gets the fan around corner 0 (what fanning gave before).
        let pentagon: Vec<Vec3> = (0..5)
            .map(|i| {
                let a = i as f32 * std::f32::consts::TAU / 5.0;
                Vec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        out.clear();
        EarClipper::default().triangulate(&pentagon, &mut out);
        assert_eq!(out, [[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
        let big: Vec<Vec3> = (0..MAX_CLIPPED + 1)
            .map(|i| {
                let a = i as f32 / (MAX_CLIPPED + 1) as f32 * std::f32::consts::TAU;
                Vec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        out.clear();
        EarClipper::default().triangulate(&big, &mut out);
        assert_eq!(out.len(), big.len() - 2);
        assert!(out.iter().all(|t| t[0] == 0));
    }
}
