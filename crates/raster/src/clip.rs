//! Clipping in homogeneous clip space.
//!
//! A triangle that crosses the near plane cannot be projected (w ≤ 0 behind the eye), so it
//! is clipped against `z ≥ −w` and cut into a fan of triangles that keeps exactly its
//! visible part. The far plane (`z ≤ w`) and a wide guard band in x and y (which keeps
//! fixed-point screen coordinates in range) are clipped the same way. Each output vertex
//! carries its barycentric weights with respect to the original triangle, so any attribute
//! is found by weighting the original corners: attributes are linear in clip space, which is
//! what makes this exact.
//!
//! Nearly every triangle is entirely inside and takes the outcode fast path; the clipper
//! works on fixed-size arrays on the stack (no allocation).

use glam::Vec4;

/// The most vertices a triangle clipped by [`PLANES`] planes can have: 3 + one per plane.
pub const MAX_VERTICES: usize = 3 + PLANES;
/// Number of clip planes: near, far, and four guard-band planes.
pub const PLANES: usize = 6;

/// The clip planes as `dot(plane, v) ≥ 0` inside.
#[derive(Clone, Copy, Debug)]
pub struct ClipPlanes {
    planes: [Vec4; PLANES],
}

impl ClipPlanes {
    /// Near (`z + w ≥ 0`), far (`w − z ≥ 0`) and the guard band `|x| ≤ gx·w`, `|y| ≤ gy·w`.
    pub fn new(guard_x: f32, guard_y: f32) -> ClipPlanes {
        ClipPlanes {
            planes: [
                Vec4::new(0.0, 0.0, 1.0, 1.0),
                Vec4::new(0.0, 0.0, -1.0, 1.0),
                Vec4::new(1.0, 0.0, 0.0, guard_x),
                Vec4::new(-1.0, 0.0, 0.0, guard_x),
                Vec4::new(0.0, 1.0, 0.0, guard_y),
                Vec4::new(0.0, -1.0, 0.0, guard_y),
            ],
        }
    }

    /// The planes, in the order of the outcode's bits.
    #[inline]
    pub fn planes(&self) -> &[Vec4; PLANES] {
        &self.planes
    }

    /// A bit per plane that `v` is outside of.
    #[inline]
    pub fn outcode(&self, v: Vec4) -> u8 {
        let mut code = 0;
        for (i, p) in self.planes.iter().enumerate() {
            if p.dot(v) < 0.0 {
                code |= 1 << i;
            }
        }
        code
    }
}

/// A convex polygon in clip space with each vertex's weights over the original triangle.
#[derive(Clone, Copy, Debug)]
pub struct Polygon {
    /// Number of vertices in use.
    pub len: usize,
    /// Clip-space positions.
    pub pos: [Vec4; MAX_VERTICES],
    /// Barycentric weights with respect to the original triangle's corners.
    pub weights: [[f32; 3]; MAX_VERTICES],
}

impl Polygon {
    /// The unclipped triangle.
    pub fn triangle(v: [Vec4; 3]) -> Polygon {
        let mut p = Polygon { len: 3, pos: [Vec4::ZERO; MAX_VERTICES], weights: [[0.0; 3]; MAX_VERTICES] };
        p.pos[..3].copy_from_slice(&v);
        p.weights[0] = [1.0, 0.0, 0.0];
        p.weights[1] = [0.0, 1.0, 0.0];
        p.weights[2] = [0.0, 0.0, 1.0];
        p
    }
}

/// Clips the triangle `v` whose vertices have outcodes `codes` (see
/// [`ClipPlanes::outcode`]). Returns the visible polygon; `len < 3` when nothing is left.
pub fn clip_triangle(planes: &ClipPlanes, v: [Vec4; 3], codes: [u8; 3]) -> Polygon {
    let mut poly = Polygon::triangle(v);
    let any = codes[0] | codes[1] | codes[2];
    for (i, plane) in planes.planes.iter().enumerate() {
        if any & (1 << i) == 0 {
            continue;
        }
        poly = clip_polygon(&poly, *plane);
        if poly.len < 3 {
            break;
        }
    }
    poly
}

/// Sutherland–Hodgman against one plane.
fn clip_polygon(input: &Polygon, plane: Vec4) -> Polygon {
    let mut out = Polygon { len: 0, pos: [Vec4::ZERO; MAX_VERTICES], weights: [[0.0; 3]; MAX_VERTICES] };
    let n = input.len;
    for i in 0..n {
        let j = if i + 1 == n { 0 } else { i + 1 };
        let (a, b) = (input.pos[i], input.pos[j]);
        let (da, db) = (plane.dot(a), plane.dot(b));
        if da >= 0.0 {
            push(&mut out, a, input.weights[i]);
        }
        if (da >= 0.0) != (db >= 0.0) {
            // The crossing point, interpolated from the inside vertex for stability.
            let t = da / (da - db);
            let (wa, wb) = (input.weights[i], input.weights[j]);
            let w = [wa[0] + (wb[0] - wa[0]) * t, wa[1] + (wb[1] - wa[1]) * t, wa[2] + (wb[2] - wa[2]) * t];
            push(&mut out, a + (b - a) * t, w);
        }
    }
    out
}

#[inline]
fn push(out: &mut Polygon, p: Vec4, w: [f32; 3]) {
    if out.len < MAX_VERTICES {
        out.pos[out.len] = p;
        out.weights[out.len] = w;
        out.len += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_crossing_near_plane_keeps_front_part() {
        let planes = ClipPlanes::new(10.0, 10.0);
        // One vertex behind the eye (z < -w).
        let v =
            [Vec4::new(0.0, 0.0, 0.5, 1.0), Vec4::new(1.0, 0.0, 0.5, 1.0), Vec4::new(0.0, 0.0, -3.0, 1.0)];
        let codes = v.map(|p| planes.outcode(p));
        let poly = clip_triangle(&planes, v, codes);
        assert_eq!(poly.len, 4, "a quad remains");
        for i in 0..poly.len {
            let p = poly.pos[i];
            assert!(p.z + p.w >= -1e-6);
            // Weights reproduce the position.
            let w = poly.weights[i];
            let q = v[0] * w[0] + v[1] * w[1] + v[2] * w[2];
            assert!((q - p).length() < 1e-5);
        }
    }
}
