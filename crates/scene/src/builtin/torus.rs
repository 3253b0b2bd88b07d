//! The torus around the y axis, lying in the XZ plane: major radius R = 1 (centre of the tube),
//! minor radius r = 0.35 (the tube).
//!
//! With φ the angle around the y axis (from +z towards +x) and θ the angle around the tube
//! (from outside towards +y), the point, its unit normal and texture coordinates are
//!
//! ```text
//! c = (sin φ, 0, cos φ)
//! p(φ, θ) = (R + r cos θ) c + r sin θ ŷ,    n = cos θ c + sin θ ŷ,    uv = (φ / 2π, θ / 2π)
//! ```
//!
//! M segments around and m around the tube give 2 M m triangles over (M + 1)(m + 1) vertices
//! (the seams are duplicated for the texture coordinates).

use std::f64::consts::TAU;

use glam::{Vec2, Vec3};

use crate::mesh::Mesh;

/// Distance from the torus's centre to the centre of its tube.
pub const TORUS_MAJOR_RADIUS: f32 = 1.0;
/// Radius of the torus's tube.
pub const TORUS_MINOR_RADIUS: f32 = 0.35;

/// Unit circle table `(sin, cos)` of `k / n` turns, `k = 0..=n`; the last entry is bitwise the
/// first, so the seam welds.
fn circle(n: u32) -> Vec<(f32, f32)> {
    (0..=n)
        .map(|k| {
            let (sin, cos) = (TAU * f64::from(k % n) / f64::from(n)).sin_cos();
            (sin as f32, cos as f32)
        })
        .collect()
}

/// The torus with `major_segments` around the y axis and `minor_segments` around the tube
/// (each clamped to 3..=8192); see the module docs.
pub fn torus(major_segments: u32, minor_segments: u32) -> Mesh {
    let big = major_segments.clamp(3, 8192);
    let small = minor_segments.clamp(3, 8192);
    let cols = small as usize + 1;
    let vertex_count = (big as usize + 1) * cols;
    let (around, tube) = (circle(big), circle(small));

    let mut positions = Vec::with_capacity(vertex_count);
    let mut normals = Vec::with_capacity(vertex_count);
    let mut uvs = Vec::with_capacity(vertex_count);
    for (i, &(sin_phi, cos_phi)) in around.iter().enumerate() {
        let c = Vec3::new(sin_phi, 0.0, cos_phi);
        for (j, &(sin_theta, cos_theta)) in tube.iter().enumerate() {
            let n = (cos_theta * c + sin_theta * Vec3::Y).normalize();
            positions.push(TORUS_MAJOR_RADIUS * c + TORUS_MINOR_RADIUS * n);
            normals.push(n);
            uvs.push(Vec2::new(i as f32 / big as f32, j as f32 / small as f32));
        }
    }
    let mut indices = Vec::with_capacity(2 * big as usize * small as usize);
    for i in 0..big {
        for j in 0..small {
            // ∂p/∂φ × ∂p/∂θ points along n, so (φ, θ) order is counter-clockwise outside.
            let a = i * cols as u32 + j;
            let (b, d) = (a + cols as u32, a + 1);
            let c = b + 1;
            indices.extend([[a, b, c], [a, c, d]]);
        }
    }
    Mesh {
        positions,
        normals: Some(normals),
        uvs: Some(uvs),
        uvs1: None,
        colors: None,
        tangents: None,
        indices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_lie_on_the_tube_with_normals_from_its_centre() {
        let m = torus(24, 12);
        assert_eq!(m.triangle_count(), 2 * 24 * 12);
        assert_eq!(m.vertex_count(), 25 * 13);
        for (p, n) in m.positions.iter().zip(m.normals.as_ref().unwrap()) {
            let ring = Vec3::new(p.x, 0.0, p.z).normalize() * TORUS_MAJOR_RADIUS;
            let from_ring = *p - ring;
            assert!((from_ring.length() - TORUS_MINOR_RADIUS).abs() < 1e-6, "{p}");
            assert!(n.abs_diff_eq(from_ring / TORUS_MINOR_RADIUS, 1e-5), "{p} {n}");
        }
    }
}
