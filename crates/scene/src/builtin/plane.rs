//! The plane: the square [-1, 1]² in the XZ plane at y = 0, facing +y, as n × n quads.
//!
//! Grid point (i, j), 0 ≤ i, j ≤ n, is
//!
//! ```text
//! p = (-1 + 2i/n, 0, 1 - 2j/n),    n = +y,    uv = (i/n, j/n)
//! ```
//!
//! so seen from above with -z up, u points right and v up. That is 2n² triangles over
//! (n + 1)² vertices. Subdividing a flat plane changes nothing for flat or Phong shading, but
//! Gouraud shading only sees the lighting at the vertices, so a spot light on a coarse plane
//! shows the lecture's point.

use glam::{Vec2, Vec3};

use crate::mesh::Mesh;

/// The plane with `subdivisions` × `subdivisions` quads (clamped to 1..=4096); see the module
/// docs.
pub fn plane(subdivisions: u32) -> Mesh {
    let n = subdivisions.clamp(1, 4096);
    let side = n as usize + 1;
    let mut positions = Vec::with_capacity(side * side);
    let mut uvs = Vec::with_capacity(side * side);
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            positions.push(Vec3::new(2.0 * u - 1.0, 0.0, 1.0 - 2.0 * v));
            uvs.push(Vec2::new(u, v));
        }
    }
    let mut indices = Vec::with_capacity(2 * n as usize * n as usize);
    for j in 0..n {
        for i in 0..n {
            let a = j * side as u32 + i;
            let (b, c, d) = (a + 1, a + 1 + side as u32, a + side as u32);
            indices.extend([[a, b, c], [a, c, d]]);
        }
    }
    Mesh {
        normals: Some(vec![Vec3::Y; positions.len()]),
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
    use crate::normals::face_normal;

    #[test]
    fn faces_up_with_exact_corners() {
        let m = plane(4);
        assert_eq!((m.vertex_count(), m.triangle_count()), (25, 32));
        assert_eq!(m.positions[0], Vec3::new(-1.0, 0.0, 1.0));
        assert_eq!(m.positions[24], Vec3::new(1.0, 0.0, -1.0));
        for t in 0..m.triangle_count() {
            let [a, b, c] = m.triangle(t);
            assert_eq!(face_normal(a, b, c), Some(Vec3::Y));
        }
    }
}
