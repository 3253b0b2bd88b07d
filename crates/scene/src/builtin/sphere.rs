//! The UV sphere: radius 1, centre at the origin, poles on the y axis.
//!
//! Ring r of R (polar angle θ = π r / R from +y) and segment s of S (azimuth φ = 2π s / S,
//! from +z towards +x) give the point
//!
//! ```text
//! p(θ, φ) = (sin θ sin φ, cos θ, sin θ cos φ),    n = p,    uv = (s / S, 1 - r / R)
//! ```
//!
//! The seam at φ = 0 and the poles are duplicated vertices, so that the texture coordinates can
//! wrap; at a pole each segment has its own vertex with u at the segment's middle. Each band
//! between two rings is S quads of two triangles, except the two polar bands, whose quads
//! collapse to one triangle: 2 S (R - 1) triangles and (R + 1)(S + 1) vertices.

use std::f64::consts::{PI, TAU};

use glam::{Vec2, Vec3};

use crate::mesh::Mesh;

/// A UV sphere with `segments` around the y axis (at least 3, at most 8192) and `rings` from
/// pole to pole (at least 2, at most 4096); see the module docs.
pub fn uv_sphere(segments: u32, rings: u32) -> Mesh {
    let segments = segments.clamp(3, 8192);
    let rings = rings.clamp(2, 4096);
    let cols = segments as usize + 1;
    let vertex_count = (rings as usize + 1) * cols;

    // One table entry per segment; the seam column reuses entry 0, so it is bitwise equal.
    let azimuth: Vec<(f32, f32)> = (0..=segments)
        .map(|s| {
            let (sin, cos) = (TAU * f64::from(s % segments) / f64::from(segments)).sin_cos();
            (sin as f32, cos as f32)
        })
        .collect();

    let mut positions = Vec::with_capacity(vertex_count);
    let mut uvs = Vec::with_capacity(vertex_count);
    for r in 0..=rings {
        let (sin_theta, cos_theta) = match r {
            0 => (0.0, 1.0),
            _ if r == rings => (0.0, -1.0),
            _ => {
                let (sin, cos) = (PI * f64::from(r) / f64::from(rings)).sin_cos();
                (sin as f32, cos as f32)
            }
        };
        let v = 1.0 - r as f32 / rings as f32;
        let pole = r == 0 || r == rings;
        for (s, &(sin_phi, cos_phi)) in azimuth.iter().enumerate() {
            let p = Vec3::new(sin_theta * sin_phi, cos_theta, sin_theta * cos_phi).normalize();
            positions.push(p);
            let u = if pole { (s as f32 + 0.5) / segments as f32 } else { s as f32 / segments as f32 };
            uvs.push(Vec2::new(u, v));
        }
    }

    let mut indices = Vec::with_capacity(2 * segments as usize * (rings as usize - 1));
    for r in 0..rings {
        for s in 0..segments {
            // a, d on ring r; b, c on ring r + 1 (further from +y); s grows eastwards, so
            // a -> b -> c is counter-clockwise seen from outside.
            let a = r * cols as u32 + s;
            let b = a + cols as u32;
            let (c, d) = (b + 1, a + 1);
            if r + 1 != rings {
                indices.push([a, b, c]);
            }
            if r != 0 {
                indices.push([a, c, d]);
            }
        }
    }

    Mesh {
        normals: Some(positions.clone()),
        positions,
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
    fn counts_and_poles() {
        let m = uv_sphere(64, 32);
        assert_eq!(m.triangle_count(), 2 * 64 * 31);
        assert_eq!(m.vertex_count(), 33 * 65);
        assert_eq!(m.positions[0], Vec3::Y);
        assert_eq!(*m.positions.last().unwrap(), Vec3::NEG_Y);
        // The seam column is bitwise the first column.
        for r in 0..=32 {
            assert_eq!(m.positions[r * 65], m.positions[r * 65 + 64]);
        }
        // Clamped: a tetrahedron-like minimum.
        assert_eq!(uv_sphere(0, 0).triangle_count(), 2 * 3);
    }

    #[test]
    fn front_point_and_texture_coordinates() {
        let m = uv_sphere(4, 2);
        // Ring 1 is the equator; segment 0 faces +z, segment 1 faces +x.
        let equator = &m.positions[5..10];
        assert!(equator[0].abs_diff_eq(Vec3::Z, 1e-6));
        assert!(equator[1].abs_diff_eq(Vec3::X, 1e-6));
        assert_eq!(m.uvs.as_ref().unwrap()[6], Vec2::new(0.25, 0.5));
    }
}
