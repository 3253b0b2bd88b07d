//! Tangents for normal maps, generated with the MikkTSpace algorithm (the `bevy_mikktspace`
//! crate): the tangent frame that the tools which bake normal maps (Blender, xNormal,
//! Substance) assume, so that a baked map shades as it was baked. glTF asks for it where a
//! file has a normal map and no `TANGENT`.
//!
//! MikkTSpace gives a tangent per triangle corner; a vertex whose corners get different
//! tangents (a seam of the texture coordinates, a mirrored half) is split, as a loader
//! splits a vertex that needs two normals ([`Mesh::push_copy_of`]).

use crate::Mesh;
use glam::{Vec3, Vec4};

/// The mesh seen through MikkTSpace's interface: triangles, and a tangent per corner.
struct Corners<'m> {
    mesh: &'m Mesh,
    normals: &'m [Vec3],
    uvs: &'m [glam::Vec2],
    tangents: Vec<Vec4>,
}

impl bevy_mikktspace::Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len()
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.mesh.indices[face][vert] as usize].to_array()
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.mesh.indices[face][vert] as usize].to_array()
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.uvs[self.mesh.indices[face][vert] as usize].to_array()
    }

    fn set_tangent(&mut self, tangent: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
        if let Some(t) = tangent {
            self.tangents[face * 3 + vert] = Vec4::from_array(t.tangent_encoded());
        }
    }
}

/// Gives `mesh` MikkTSpace tangents (xyz unit, w the bitangent sign, glTF's convention)
/// from its normals and texture coordinates, splitting the vertices whose corners disagree;
/// false (and the mesh unchanged) where it has no normals or texture coordinates, already
/// has tangents, or the algorithm fails. Corners the algorithm leaves out (degenerate
/// triangles) get a zero tangent: their normal map is not applied.
pub fn generate(mesh: &mut Mesh) -> bool {
    generate_for_set(mesh, 0)
}

/// [`generate`] from the mesh's coordinate set `set` (0: `Mesh::uvs`, 1: `Mesh::uvs1`,
/// the first where there is no second): the one the normal map reads. The frame is that
/// of the set as the mesh holds it; a texture transform the map is sampled through does
/// not turn it (glTF's `TANGENT` is given for the set, not the transform).
pub fn generate_for_set(mesh: &mut Mesh, set: usize) -> bool {
    let uvs = if set == 1 { mesh.uvs1.clone().or_else(|| mesh.uvs.clone()) } else { mesh.uvs.clone() };
    let (Some(normals), Some(uvs)) = (mesh.normals.clone(), uvs) else { return false };
    if mesh.tangents.is_some() {
        return false;
    }
    let mut corners =
        Corners { mesh, normals: &normals, uvs: &uvs, tangents: vec![Vec4::ZERO; mesh.indices.len() * 3] };
    if bevy_mikktspace::generate_tangents(&mut corners).is_err() {
        return false;
    }
    let per_corner = corners.tangents;
    let n = mesh.positions.len();
    mesh.tangents = Some(vec![Vec4::ZERO; n]);
    let mut assigned = vec![false; n];
    let source = mesh.clone();
    for (t, tri) in mesh.indices.clone().iter().enumerate() {
        for (k, &v) in tri.iter().enumerate() {
            let tangent = per_corner[t * 3 + k];
            let v = v as usize;
            let tangents = mesh.tangents.as_mut().expect("set above");
            if !assigned[v] {
                assigned[v] = true;
                tangents[v] = tangent;
            } else if tangents[v] != tangent {
                // Another tangent at this vertex: a copy of it carries this corner's.
                let copy = mesh.push_copy_of(&source, v);
                if let Some(normals) = &mut mesh.normals {
                    normals.push(normals[v]);
                }
                mesh.tangents.as_mut().expect("set above")[copy as usize] = tangent;
                mesh.indices[t][k] = copy;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_gets_the_tangent_along_u_and_the_bitangent_along_v() {
        // u along +x, v along +y on a plane facing +z: t = +x, b = n × t = +y, so w = 1.
        let mut mesh = crate::builtin::plane(2);
        let n = mesh.positions.len();
        assert!(generate(&mut mesh));
        let tangents = mesh.tangents.as_ref().unwrap();
        assert_eq!(tangents.len(), mesh.positions.len());
        assert!(mesh.positions.len() >= n);
        let uvs = mesh.uvs.as_ref().unwrap();
        // The plane's texture coordinates: which way +u runs in object space.
        let [a, b, c] = mesh.indices[0].map(|i| i as usize);
        let (dp1, dp2) = (mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
        let (du1, du2) = (uvs[b] - uvs[a], uvs[c] - uvs[a]);
        let r = 1.0 / (du1.x * du2.y - du2.x * du1.y);
        let along_u = ((dp1 * du2.y - dp2 * du1.y) * r).normalize();
        let along_v = ((dp2 * du1.x - dp1 * du2.x) * r).normalize();
        let normal = mesh.normals.as_ref().unwrap()[a];
        for t in tangents {
            assert!((t.truncate() - along_u).length() < 1e-4, "{t:?} vs {along_u:?}");
            let bitangent = normal.cross(t.truncate()) * t.w;
            assert!((bitangent - along_v).length() < 1e-4, "{bitangent:?} vs {along_v:?}");
        }
        // Already there: left alone.
        assert!(!generate(&mut mesh));
        mesh.validate().unwrap();
    }
}
