//! Indexed triangle meshes in object space.
//!
//! A [`Mesh`] is what every loader and every built-in generator produces and what the
//! rasterizer consumes: positions, optional per-vertex normals and texture coordinates, and
//! counter-clockwise (front-facing) triangles as index triples. A mesh that passed
//! [`Mesh::validate`] has only finite coordinates and in-range indices; the renderer relies
//! on that and does not check again.

use glam::{Vec2, Vec3, Vec4};

/// An indexed triangle mesh in object space.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions, object space.
    pub positions: Vec<Vec3>,
    /// Per-vertex normals (same length as `positions`), unit length, or `None` when the
    /// source had none; [`crate::normals`] computes them.
    pub normals: Option<Vec<Vec3>>,
    /// Per-vertex texture coordinates (same length as `positions`), if the source had them.
    pub uvs: Option<Vec<Vec2>>,
    /// A second set of per-vertex texture coordinates (same length as `positions`), where a
    /// material's textures read two sets (glTF `TEXCOORD_1`, or another `TEXCOORD_n`); a
    /// texture says which it reads ([`illume_lighting::texture::TexCoord::set`]).
    pub uvs1: Option<Vec<Vec2>>,
    /// Per-vertex colours (same length as `positions`), linear RGBA, if the source had them
    /// (glTF `COLOR_0`, OBJ's `v x y z r g b`). RGB multiplies the material's diffuse (and
    /// ambient) colour, A its opacity, as glTF specifies for `COLOR_0`.
    pub colors: Option<Vec<Vec4>>,
    /// Per-vertex tangents (same length as `positions`), if the source had them (glTF
    /// `TANGENT`) or they were generated: xyz a unit object-space vector along +u of the
    /// texture coordinates, perpendicular to the normal; w = ±1, the sign of the bitangent
    /// `b = w·(n × t)`, glTF's convention. Normal maps need them.
    pub tangents: Option<Vec<Vec4>>,
    /// Triangles as indices into the vertex arrays, counter-clockwise seen from the front.
    pub indices: Vec<[u32; 3]>,
}

/// An axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Smallest corner.
    pub min: Vec3,
    /// Largest corner.
    pub max: Vec3,
}

impl Aabb {
    /// The empty box: `min` is +inf and `max` is -inf, so any point grows it.
    pub const EMPTY: Aabb = Aabb { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY };

    /// Grows the box to contain `p`.
    #[inline]
    pub fn include(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// Whether no point was ever added.
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    /// Centre of the box.
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// Half the length of the box's diagonal: the radius of a sphere around [`Aabb::center`]
    /// that contains the box.
    pub fn radius(&self) -> f32 {
        (self.max - self.min).length() * 0.5
    }

    /// The union of two boxes.
    pub fn union(&self, other: &Aabb) -> Aabb {
        Aabb { min: self.min.min(other.min), max: self.max.max(other.max) }
    }
}

/// What is wrong with a mesh; see [`Mesh::validate`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// The mesh has no triangles.
    #[error("the mesh has no triangles")]
    Empty,
    /// A coordinate is NaN or infinite.
    #[error("vertex {vertex} has a non-finite {what} ({value:?})")]
    NonFinite {
        /// Index of the vertex.
        vertex: usize,
        /// `"position"`, `"normal"`, `"texture coordinate"`, `"second texture coordinate"`,
        /// `"colour"` or `"tangent"`.
        what: &'static str,
        /// The offending value, for the message (its first three components).
        value: [f32; 3],
    },
    /// A triangle refers to a vertex that does not exist.
    #[error("triangle {triangle} refers to vertex {index}, but the mesh has {vertex_count} vertices")]
    IndexOutOfRange {
        /// Index of the triangle.
        triangle: usize,
        /// The out-of-range vertex index.
        index: u32,
        /// Number of vertices.
        vertex_count: usize,
    },
    /// A per-vertex array does not have one entry per position.
    #[error("the mesh has {positions} positions but {count} {what}")]
    LengthMismatch {
        /// `"normals"`, `"texture coordinates"`, `"second texture coordinates"`, `"colours"`
        /// or `"tangents"`.
        what: &'static str,
        /// Length of that array.
        count: usize,
        /// Number of positions.
        positions: usize,
    },
}

impl Mesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The bounding box of the positions.
    pub fn bounds(&self) -> Aabb {
        let mut b = Aabb::EMPTY;
        for &p in &self.positions {
            b.include(p);
        }
        b
    }

    /// The three corner positions of triangle `t`.
    #[inline]
    pub fn triangle(&self, t: usize) -> [Vec3; 3] {
        let [a, b, c] = self.indices[t];
        [self.positions[a as usize], self.positions[b as usize], self.positions[c as usize]]
    }

    /// Appends a copy of vertex `v` of `from` (position and whichever of texture coordinates,
    /// colour and tangent both meshes have; not the normal) and returns its index: how a
    /// loader splits a vertex that needs two normals.
    pub fn push_copy_of(&mut self, from: &Mesh, v: usize) -> u32 {
        let index = self.positions.len() as u32;
        self.positions.push(from.positions[v]);
        if let (Some(out), Some(src)) = (&mut self.uvs, &from.uvs) {
            out.push(src[v]);
        }
        if let (Some(out), Some(src)) = (&mut self.uvs1, &from.uvs1) {
            out.push(src[v]);
        }
        if let (Some(out), Some(src)) = (&mut self.colors, &from.colors) {
            out.push(src[v]);
        }
        if let (Some(out), Some(src)) = (&mut self.tangents, &from.tangents) {
            out.push(src[v]);
        }
        index
    }

    /// Checks what the renderer assumes: at least one triangle, finite coordinates, in-range
    /// indices and per-vertex arrays of the right length. Degenerate triangles and zero
    /// normals are allowed: the renderer skips the former and never divides by the latter.
    pub fn validate(&self) -> Result<(), MeshError> {
        if self.indices.is_empty() {
            return Err(MeshError::Empty);
        }
        for (i, p) in self.positions.iter().enumerate() {
            if !p.is_finite() {
                return Err(MeshError::NonFinite { vertex: i, what: "position", value: p.to_array() });
            }
        }
        if let Some(normals) = &self.normals {
            if normals.len() != self.positions.len() {
                return Err(MeshError::LengthMismatch {
                    what: "normals",
                    count: normals.len(),
                    positions: self.positions.len(),
                });
            }
            for (i, n) in normals.iter().enumerate() {
                if !n.is_finite() {
                    return Err(MeshError::NonFinite { vertex: i, what: "normal", value: n.to_array() });
                }
            }
        }
        for (what, each, uvs) in [
            ("texture coordinate", "texture coordinates", &self.uvs),
            ("second texture coordinate", "second texture coordinates", &self.uvs1),
        ] {
            let Some(uvs) = uvs else { continue };
            if uvs.len() != self.positions.len() {
                return Err(MeshError::LengthMismatch {
                    what: each,
                    count: uvs.len(),
                    positions: self.positions.len(),
                });
            }
            for (i, uv) in uvs.iter().enumerate() {
                if !uv.is_finite() {
                    return Err(MeshError::NonFinite { vertex: i, what, value: [uv.x, uv.y, 0.0] });
                }
            }
        }
        for (what, each, array) in
            [("colour", "colours", &self.colors), ("tangent", "tangents", &self.tangents)]
        {
            let Some(array) = array else { continue };
            if array.len() != self.positions.len() {
                return Err(MeshError::LengthMismatch {
                    what: each,
                    count: array.len(),
                    positions: self.positions.len(),
                });
            }
            for (i, c) in array.iter().enumerate() {
                if !c.is_finite() {
                    return Err(MeshError::NonFinite { vertex: i, what, value: c.truncate().to_array() });
                }
            }
        }
        let n = self.positions.len();
        for (t, tri) in self.indices.iter().enumerate() {
            for &index in tri {
                if index as usize >= n {
                    return Err(MeshError::IndexOutOfRange { triangle: t, index, vertex_count: n });
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> Mesh {
        Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: None,
            uvs: None,
            uvs1: None,
            colors: None,
            tangents: None,
            indices: vec![[0, 1, 2]],
        }
    }

    #[test]
    fn valid_triangle_passes() {
        assert_eq!(tri().validate(), Ok(()));
    }

    #[test]
    fn rejects_nan_out_of_range_and_empty() {
        let mut m = tri();
        m.positions[1].y = f32::NAN;
        assert!(matches!(m.validate(), Err(MeshError::NonFinite { vertex: 1, .. })));
        let mut m = tri();
        m.indices[0][2] = 3;
        assert!(matches!(m.validate(), Err(MeshError::IndexOutOfRange { index: 3, .. })));
        let mut m = tri();
        m.indices.clear();
        assert_eq!(m.validate(), Err(MeshError::Empty));
        let mut m = tri();
        m.normals = Some(vec![Vec3::Z]);
        assert!(matches!(m.validate(), Err(MeshError::LengthMismatch { .. })));
        let mut m = tri();
        m.uvs1 = Some(vec![Vec2::ZERO; 2]);
        assert!(matches!(
            m.validate(),
            Err(MeshError::LengthMismatch { what: "second texture coordinates", .. })
        ));
        let mut m = tri();
        m.uvs1 = Some(vec![Vec2::ZERO, Vec2::new(f32::NAN, 0.0), Vec2::ZERO]);
        assert!(matches!(
            m.validate(),
            Err(MeshError::NonFinite { vertex: 1, what: "second texture coordinate", .. })
        ));
        let mut m = tri();
        m.colors = Some(vec![Vec4::ONE; 2]);
        assert!(matches!(m.validate(), Err(MeshError::LengthMismatch { what: "colours", .. })));
        let mut m = tri();
        m.tangents = Some(vec![Vec4::X, Vec4::X, Vec4::new(f32::INFINITY, 0.0, 0.0, 1.0)]);
        assert!(matches!(m.validate(), Err(MeshError::NonFinite { vertex: 2, what: "tangent", .. })));
    }

    #[test]
    fn bounds_cover_positions() {
        let b = tri().bounds();
        assert_eq!(b.min, Vec3::ZERO);
        assert_eq!(b.max, Vec3::new(1.0, 1.0, 0.0));
    }
}
