//! The cube [-1, 1]³ with flat faces: 6 faces × 4 vertices (split, so each face has its own
//! normal and texture coordinates [0, 1]²), 12 triangles.
//!
//! Face n with tangents u (the texture's u axis) and v, u × v = n, has corners n ± u ± v. It is
//! split along the diagonal through its two corners with an even number of negative
//! coordinates. Then every cube corner gets the same number of triangles from each of its
//! three faces, so the lecture's unweighted average of face normals at a welded corner is the
//! exact diagonal (±1, ±1, ±1)/√3 (see [`crate::normals`]).

use glam::{Vec2, Vec3};

use crate::mesh::Mesh;

/// The cube [-1, 1]³; see the module docs.
pub fn cube() -> Mesh {
    // (normal, u, v): seen from outside, u points right and v up.
    const FACES: [(Vec3, Vec3, Vec3); 6] = [
        (Vec3::X, Vec3::NEG_Z, Vec3::Y),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
    ];
    let mut m = Mesh {
        positions: Vec::with_capacity(24),
        normals: Some(Vec::with_capacity(24)),
        uvs: Some(Vec::with_capacity(24)),
        uvs1: None,
        colors: None,
        tangents: None,
        indices: Vec::with_capacity(12),
    };
    for (n, u, v) in FACES {
        let base = m.positions.len() as u32;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            m.positions.push(n + su * u + sv * v);
            m.normals.as_mut().unwrap().push(n);
            m.uvs.as_mut().unwrap().push(Vec2::new((su + 1.0) / 2.0, (sv + 1.0) / 2.0));
        }
        let first = m.positions[base as usize];
        let negatives = first.to_array().iter().filter(|&&c| c < 0.0).count();
        let [a, b, c, d] = [base, base + 1, base + 2, base + 3];
        if negatives % 2 == 0 {
            m.indices.extend([[a, b, c], [a, c, d]]);
        } else {
            m.indices.extend([[a, b, d], [b, c, d]]);
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normals::face_normal;

    #[test]
    fn faces_point_outward_along_their_normal() {
        let m = cube();
        assert_eq!((m.vertex_count(), m.triangle_count()), (24, 12));
        for t in 0..12 {
            let [a, b, c] = m.triangle(t);
            let n = m.normals.as_ref().unwrap()[m.indices[t][0] as usize];
            assert_eq!(face_normal(a, b, c), Some(n));
            assert_eq!((a + b + c).dot(n), 3.0, "on the face plane at distance 1");
        }
    }
}
