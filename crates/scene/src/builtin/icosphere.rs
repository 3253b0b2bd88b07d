//! The icosphere: a regular icosahedron whose triangles are split into four, `k` times, with
//! every new vertex pushed out onto the unit sphere.
//!
//! The icosahedron's 12 vertices are the cyclic permutations of (0, ±1, ±ϕ), ϕ = (1 + √5) / 2,
//! normalized; its 20 faces are the vertex triples at mutual distance 2 (the edge length).
//! One subdivision replaces triangle (a, b, c) with the midpoints m_ab, m_bc, m_ca by
//!
//! ```text
//! (a, m_ab, m_ca)  (m_ab, b, m_bc)  (m_ca, m_bc, c)  (m_ab, m_bc, m_ca),   m_xy = normalize(x + y)
//! ```
//!
//! so level k has 20 · 4^k triangles and 10 · 4^k + 2 shared vertices, with n = p. There are no
//! texture coordinates (the sphere has no seam to put them on).

use std::collections::HashMap;

use glam::Vec3;

use crate::mesh::Mesh;

/// The icosphere after `subdivisions` (at most 10) splits; see the module docs.
pub fn icosphere(subdivisions: u32) -> Mesh {
    let levels = subdivisions.min(10);
    let final_vertices = 10 * (1usize << (2 * levels)) + 2;
    let final_triangles = 20 * (1usize << (2 * levels));

    let phi = (1.0 + 5f32.sqrt()) / 2.0;
    let mut corners = Vec::with_capacity(12);
    for a in [-1.0, 1.0] {
        for b in [-phi, phi] {
            corners.extend([Vec3::new(0.0, a, b), Vec3::new(a, b, 0.0), Vec3::new(b, 0.0, a)]);
        }
    }
    let mut indices = Vec::with_capacity(final_triangles);
    let adjacent = |i: usize, j: usize| ((corners[i] - corners[j]).length() - 2.0).abs() < 1e-4;
    for i in 0..12 {
        for j in i + 1..12 {
            for k in j + 1..12 {
                if adjacent(i, j) && adjacent(j, k) && adjacent(i, k) {
                    let (a, b, c) = (corners[i], corners[j], corners[k]);
                    let outward = (b - a).cross(c - a).dot(a + b + c) > 0.0;
                    let [i, j, k] = [i, j, k].map(|x| x as u32);
                    indices.push(if outward { [i, j, k] } else { [i, k, j] });
                }
            }
        }
    }
    debug_assert_eq!(indices.len(), 20);
    let mut positions: Vec<Vec3> = Vec::with_capacity(final_vertices);
    positions.extend(corners.iter().map(|c| c.normalize()));

    for _ in 0..levels {
        // Lookup only: the new vertices are numbered in triangle order.
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::with_capacity(indices.len() * 3 / 2);
        let mut next = Vec::with_capacity(indices.len() * 4);
        for &[a, b, c] in &indices {
            let mut mid = |x: u32, y: u32| {
                *midpoints.entry((x.min(y), x.max(y))).or_insert_with(|| {
                    let m = (positions[x as usize] + positions[y as usize]).normalize();
                    positions.push(m);
                    (positions.len() - 1) as u32
                })
            };
            let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
            next.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
        }
        indices = next;
    }

    Mesh {
        normals: Some(positions.clone()),
        positions,
        uvs: None,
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
    fn counts_per_level() {
        for k in 0..4 {
            let m = icosphere(k);
            assert_eq!(m.triangle_count(), 20 << (2 * k));
            assert_eq!(m.vertex_count(), 10 * (1 << (2 * k)) + 2);
        }
    }
}
