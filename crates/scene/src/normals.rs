//! Face normals and the lecture's averaged vertex normals.
//!
//! The face normal of a counter-clockwise triangle (a, b, c) is
//!
//! ```text
//! n_f = normalize((b - a) × (c - a))
//! ```
//!
//! and a vertex normal is the normalized sum of the unit normals of the N faces that share the
//! vertex, as in the lecture:
//!
//! ```text
//! n_v = Σ_k n_k / ‖ Σ_k n_k ‖        k = 1..N
//! ```
//!
//! The sum is deliberately **unweighted** (no area or angle weights): every face counts once,
//! whatever its size. That is the lecture's formula, and it is why a cube's corner normal is
//! only the exact diagonal when each of the three faces brings the same number of triangles
//! to the corner (see [`crate::builtin::cube`]).
//!
//! Options ([`NormalOptions`]):
//! - **weld**: vertices at bitwise the same position (after mapping -0.0 to 0.0) count as one
//!   vertex for the sum, even where the index buffer splits them (at a texture seam, say).
//!   Each keeps its own index and texture coordinates.
//! - **crease angle** a: a face k contributes to the normal at a corner of face f only if
//!   `n_k · n_f ≥ cos a` (the cosine is computed once). Corners of one vertex can then end up
//!   with different normals; such vertices are split, so the output can have more vertices
//!   than the input and its indices are rewritten.
//!
//! Degenerate faces (zero area, or non-finite coordinates) contribute nothing. A vertex whose
//! sum vanishes falls back to the normal of the first non-degenerate face using it, and a
//! vertex without any gets [`Vec3::Y`], so no normal is ever NaN. The output depends only on
//! the input (hash maps are used for lookup only, never iterated).

use std::collections::HashMap;

use glam::Vec3;

use crate::mesh::Mesh;

/// The unit normal of the counter-clockwise triangle (a, b, c), `normalize((b - a) × (c - a))`,
/// or `None` if the triangle is degenerate (zero area) or has non-finite coordinates.
///
/// Both edges are scaled to a largest component of 1 before the cross product, so neither
/// tiny (edges around 1e-30) nor huge (around 1e38) triangles lose their normal to underflow
/// or overflow.
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Option<Vec3> {
    let unit_max = |e: Vec3| {
        let m = e.abs().max_element();
        (m.is_finite() && m > 0.0).then(|| e / m)
    };
    normalize_robust(unit_max(b - a)?.cross(unit_max(c - a)?))
}

/// `v / |v|`, or `None` when `v` is zero or not finite. Dividing by the largest component
/// first keeps the squared length from underflowing or overflowing.
pub(crate) fn normalize_robust(v: Vec3) -> Option<Vec3> {
    let m = v.abs().max_element();
    if !(m.is_finite() && m > 0.0) {
        return None;
    }
    let n = (v / m).normalize();
    n.is_finite().then_some(n)
}

/// How [`compute_vertex_normals`] averages.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NormalOptions {
    /// Treat vertices at bitwise the same position (-0.0 counts as 0.0) as one vertex for the
    /// sum, so that seams in the index buffer do not show as seams in the shading.
    pub weld: bool,
    /// Crease angle in degrees, clamped to [0, 180] (NaN counts as 0). A face contributes to
    /// a corner of another face only if their normals are within this angle; sharper edges
    /// stay sharp. `None`: every face sharing a vertex contributes (smooth everywhere).
    pub crease_angle_deg: Option<f32>,
}

/// Returns `mesh` with averaged vertex normals `n_v = normalize(Σ n_k)` (see the module
/// docs), replacing any normals it had.
///
/// Without a crease angle the output has the input's vertices and indices. With one, a vertex
/// whose corners get different normals is split: the first normal (in triangle order) stays
/// at the vertex's index, each further one becomes a new vertex appended at the end (with the
/// same position and texture coordinates), and the indices are rewritten.
///
/// The cost is linear in the mesh size without a crease angle, and `O(Σ_v deg(v)²)` with one.
///
/// # Panics
/// If an index is out of range or `uvs` is shorter than `positions`; a mesh that passed
/// [`Mesh::validate`] does neither.
pub fn compute_vertex_normals(mesh: &Mesh, opts: &NormalOptions) -> Mesh {
    let smooth = Smooth::new(mesh, opts.weld);
    match opts.crease_angle_deg {
        None => Mesh { normals: Some(smooth.vertex_normals()), ..mesh.clone() },
        Some(angle) => with_crease(mesh, &smooth, angle),
    }
}

/// Computes normals (welded, no crease angle) only if `mesh` has none; a mesh that has
/// normals is returned unchanged.
pub fn ensure_normals(mut mesh: Mesh) -> Mesh {
    if mesh.normals.is_none() {
        let normals = Smooth::new(&mesh, true).vertex_normals();
        mesh.normals = Some(normals);
    }
    mesh
}

/// Per-face normals, the vertex groups and the smooth (uncreased) normal of each group.
struct Smooth {
    face_normals: Vec<Option<Vec3>>,
    /// Group of each vertex: the vertex itself, or its welded position.
    group_of: Vec<u32>,
    /// Smooth normal of each group, already with the fallbacks applied.
    group_normal: Vec<Vec3>,
}

impl Smooth {
    fn new(mesh: &Mesh, weld: bool) -> Smooth {
        let p = &mesh.positions;
        let face_normals: Vec<Option<Vec3>> = mesh
            .indices
            .iter()
            .map(|&[a, b, c]| face_normal(p[a as usize], p[b as usize], p[c as usize]))
            .collect();
        let (group_of, groups) = if weld { weld_groups(p) } else { ((0..p.len() as u32).collect(), p.len()) };

        let mut sum = vec![Vec3::ZERO; groups];
        let mut first: Vec<Option<Vec3>> = vec![None; groups];
        for (tri, n) in mesh.indices.iter().zip(&face_normals) {
            // A non-degenerate face has three distinct positions, hence three distinct
            // groups: no face is counted twice at one vertex.
            let Some(n) = *n else { continue };
            for &v in tri {
                let g = group_of[v as usize] as usize;
                sum[g] += n;
                first[g].get_or_insert(n);
            }
        }
        let group_normal =
            sum.iter().zip(&first).map(|(&s, &f)| normalize_robust(s).or(f).unwrap_or(Vec3::Y)).collect();
        Smooth { face_normals, group_of, group_normal }
    }

    fn vertex_normals(&self) -> Vec<Vec3> {
        self.group_of.iter().map(|&g| self.group_normal[g as usize]).collect()
    }
}

/// Maps every vertex to a group id shared by all vertices at bitwise the same position
/// (-0.0 taken as 0.0). Sorting, not hashing, decides the ids, so they are deterministic.
fn weld_groups(positions: &[Vec3]) -> (Vec<u32>, usize) {
    let key = |p: Vec3| p.to_array().map(|c| if c == 0.0 { 0u32 } else { c.to_bits() });
    let mut order: Vec<u32> = (0..positions.len() as u32).collect();
    order.sort_unstable_by_key(|&i| key(positions[i as usize]));
    let mut group_of = vec![0u32; positions.len()];
    let mut groups = 0usize;
    let mut previous = None;
    for &i in &order {
        let k = key(positions[i as usize]);
        if previous != Some(k) {
            previous = Some(k);
            groups += 1;
        }
        group_of[i as usize] = (groups - 1) as u32;
    }
    (group_of, groups)
}

fn with_crease(mesh: &Mesh, smooth: &Smooth, angle_deg: f32) -> Mesh {
    let angle = if angle_deg.is_nan() { 0.0 } else { angle_deg.clamp(0.0, 180.0) };
    let cos_limit = angle.to_radians().cos();
    let groups = smooth.group_normal.len();

    // The non-degenerate faces around each group, in increasing face order (CSR layout).
    let mut start = vec![0u32; groups + 1];
    for (tri, n) in mesh.indices.iter().zip(&smooth.face_normals) {
        if n.is_some() {
            for &v in tri {
                start[smooth.group_of[v as usize] as usize + 1] += 1;
            }
        }
    }
    for g in 0..groups {
        start[g + 1] += start[g];
    }
    let mut fill = start.clone();
    let mut faces = vec![0u32; start[groups] as usize];
    for (t, (tri, n)) in mesh.indices.iter().zip(&smooth.face_normals).enumerate() {
        if n.is_some() {
            for &v in tri {
                let g = smooth.group_of[v as usize] as usize;
                faces[fill[g] as usize] = t as u32;
                fill[g] += 1;
            }
        }
    }

    let vertex_count = mesh.positions.len();
    let mut out = Mesh {
        positions: mesh.positions.clone(),
        normals: None,
        uvs: mesh.uvs.clone(),
        uvs1: mesh.uvs1.clone(),
        colors: mesh.colors.clone(),
        tangents: mesh.tangents.clone(),
        indices: Vec::with_capacity(mesh.indices.len()),
    };
    // First normal assigned to each input vertex (kept at its index) and further ones
    // (appended); the map is only looked up, never iterated.
    let mut assigned: Vec<Option<Vec3>> = vec![None; vertex_count];
    let mut extra: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
    let mut normals = vec![Vec3::ZERO; vertex_count];

    for (t, tri) in mesh.indices.iter().enumerate() {
        let mut new_tri = [0u32; 3];
        for (k, &v) in tri.iter().enumerate() {
            let g = smooth.group_of[v as usize] as usize;
            let n = match smooth.face_normals[t] {
                None => smooth.group_normal[g],
                Some(nf) => {
                    // Summing in increasing face order makes corners that see the same set
                    // of faces come out bitwise equal, so they share a vertex.
                    let mut sum = Vec3::ZERO;
                    for &f in &faces[start[g] as usize..start[g + 1] as usize] {
                        let nk = smooth.face_normals[f as usize].unwrap_or(Vec3::ZERO);
                        if f as usize == t || nk.dot(nf) >= cos_limit {
                            sum += nk;
                        }
                    }
                    normalize_robust(sum).unwrap_or(nf)
                }
            };
            new_tri[k] = match assigned[v as usize] {
                None => {
                    assigned[v as usize] = Some(n);
                    normals[v as usize] = n;
                    v
                }
                Some(a) if a.to_array().map(f32::to_bits) == n.to_array().map(f32::to_bits) => v,
                Some(_) => *extra.entry((v, n.to_array().map(f32::to_bits))).or_insert_with(|| {
                    normals.push(n);
                    out.push_copy_of(mesh, v as usize)
                }),
            };
        }
        out.indices.push(new_tri);
    }
    // Vertices no triangle uses keep their group's smooth normal (or the fallback).
    for (v, a) in assigned.iter().enumerate() {
        if a.is_none() {
            normals[v] = smooth.group_normal[smooth.group_of[v] as usize];
        }
    }
    out.normals = Some(normals);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin;

    const EPS: f32 = 1e-6;

    /// A cube with 8 shared corners; every face is split along the diagonal through its two
    /// corners with an even number of negative coordinates, so each corner gets the same
    /// number of triangles from each of its three faces.
    fn shared_cube() -> Mesh {
        let positions: Vec<Vec3> = (0..8)
            .map(|i| {
                let s = |bit: u32| if i & (1 << bit) != 0 { 1.0 } else { -1.0 };
                Vec3::new(s(0), s(1), s(2))
            })
            .collect();
        let idx = |p: Vec3| positions.iter().position(|&q| q == p).unwrap() as u32;
        let mut indices = Vec::new();
        let faces = [
            (Vec3::X, Vec3::NEG_Z, Vec3::Y),
            (Vec3::NEG_X, Vec3::Z, Vec3::Y),
            (Vec3::Y, Vec3::X, Vec3::NEG_Z),
            (Vec3::NEG_Y, Vec3::X, Vec3::Z),
            (Vec3::Z, Vec3::X, Vec3::Y),
            (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
        ];
        for (n, u, v) in faces {
            let q = [n - u - v, n + u - v, n + u + v, n - u + v].map(idx);
            let even = |p: Vec3| p.to_array().iter().filter(|&&c| c < 0.0).count() % 2 == 0;
            if even(positions[q[0] as usize]) {
                indices.extend([[q[0], q[1], q[2]], [q[0], q[2], q[3]]]);
            } else {
                indices.extend([[q[0], q[1], q[3]], [q[1], q[2], q[3]]]);
            }
        }
        Mesh { positions, normals: None, uvs: None, uvs1: None, colors: None, tangents: None, indices }
    }

    fn normals_of(m: &Mesh) -> &[Vec3] {
        m.normals.as_deref().unwrap()
    }

    #[test]
    fn face_normal_of_ccw_triangle_and_degenerate_cases() {
        assert_eq!(face_normal(Vec3::ZERO, Vec3::X, Vec3::Y), Some(Vec3::Z));
        assert_eq!(face_normal(Vec3::ZERO, Vec3::Y, Vec3::X), Some(Vec3::NEG_Z));
        assert_eq!(face_normal(Vec3::ZERO, Vec3::X, Vec3::X * 2.0), None);
        assert_eq!(face_normal(Vec3::ONE, Vec3::ONE, Vec3::ONE), None);
        assert_eq!(face_normal(Vec3::ZERO, Vec3::X, Vec3::new(0.0, f32::NAN, 0.0)), None);
        assert_eq!(face_normal(Vec3::ZERO, Vec3::X * f32::MAX, Vec3::Y * f32::MAX), Some(Vec3::Z));
        let tiny = 1e-30;
        assert_eq!(face_normal(Vec3::ZERO, Vec3::X * tiny, Vec3::Y * tiny), Some(Vec3::Z));
    }

    #[test]
    fn shared_cube_gets_corner_diagonals() {
        let m = compute_vertex_normals(&shared_cube(), &NormalOptions::default());
        assert_eq!(m.vertex_count(), 8);
        for (p, n) in m.positions.iter().zip(normals_of(&m)) {
            assert!(n.abs_diff_eq(*p / 3f32.sqrt(), EPS), "{p} -> {n}");
        }
    }

    #[test]
    fn split_cube_face_normals_without_weld_diagonals_with_weld() {
        let cube = builtin::cube();
        assert_eq!(cube.vertex_count(), 24);
        let face_of = |m: &Mesh, v: usize| {
            let t = m.indices.iter().position(|t| t.contains(&(v as u32))).unwrap();
            let [a, b, c] = m.triangle(t);
            face_normal(a, b, c).unwrap()
        };

        let plain = compute_vertex_normals(&cube, &NormalOptions::default());
        for (v, n) in normals_of(&plain).iter().enumerate() {
            assert_eq!(*n, face_of(&cube, v));
        }

        let welded = compute_vertex_normals(&cube, &NormalOptions { weld: true, ..Default::default() });
        assert_eq!(welded.indices, cube.indices);
        assert_eq!(welded.uvs, cube.uvs);
        for (p, n) in welded.positions.iter().zip(normals_of(&welded)) {
            assert!(n.abs_diff_eq(*p / 3f32.sqrt(), EPS), "{p} -> {n}");
        }

        let creased =
            compute_vertex_normals(&cube, &NormalOptions { weld: true, crease_angle_deg: Some(30.0) });
        assert_eq!(creased.vertex_count(), 24, "already split: nothing more to split");
        assert_eq!(creased.indices, cube.indices);
        assert_eq!(creased.uvs, cube.uvs);
        for (v, n) in normals_of(&creased).iter().enumerate() {
            assert_eq!(*n, face_of(&cube, v));
        }
    }

    #[test]
    fn crease_splits_shared_cube_into_faces() {
        let cube = shared_cube();
        let m = compute_vertex_normals(&cube, &NormalOptions { weld: false, crease_angle_deg: Some(30.0) });
        assert_eq!(m.vertex_count(), 24);
        assert_eq!(m.validate(), Ok(()));
        for t in 0..m.triangle_count() {
            let [a, b, c] = m.triangle(t);
            let nf = face_normal(a, b, c).unwrap();
            for (k, &v) in m.indices[t].iter().enumerate() {
                assert_eq!(normals_of(&m)[v as usize], nf);
                assert_eq!(m.positions[v as usize], cube.positions[cube.indices[t][k] as usize]);
            }
        }
        // At 180 degrees everything is smooth again, with the input layout.
        let smooth =
            compute_vertex_normals(&cube, &NormalOptions { weld: false, crease_angle_deg: Some(180.0) });
        let plain = compute_vertex_normals(&cube, &NormalOptions::default());
        assert_eq!(smooth, plain);
    }

    #[test]
    fn crease_keeps_positions_and_uvs_of_split_vertices() {
        let mut cube = shared_cube();
        cube.uvs = Some((0..8).map(|i| glam::Vec2::new(i as f32, 0.5)).collect());
        let m = compute_vertex_normals(&cube, &NormalOptions { weld: false, crease_angle_deg: Some(10.0) });
        for (t, tri) in m.indices.iter().enumerate() {
            for (k, &v) in tri.iter().enumerate() {
                let original = cube.indices[t][k] as usize;
                assert_eq!(m.positions[v as usize], cube.positions[original]);
                assert_eq!(m.uvs.as_ref().unwrap()[v as usize], cube.uvs.as_ref().unwrap()[original]);
            }
        }
    }

    #[test]
    fn degenerate_triangles_give_finite_normals() {
        let m = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0, Vec3::Y, Vec3::new(5.0, 5.0, 5.0)],
            normals: None,
            uvs: None,
            uvs1: None,
            colors: None,
            tangents: None,
            // A line (0, 1, 2), a proper triangle (0, 1, 3), a repeated index (4, 4, 4).
            indices: vec![[0, 1, 2], [0, 1, 3], [4, 4, 4]],
        };
        for opts in [
            NormalOptions::default(),
            NormalOptions { weld: true, crease_angle_deg: None },
            NormalOptions { weld: true, crease_angle_deg: Some(45.0) },
            NormalOptions { weld: false, crease_angle_deg: Some(f32::NAN) },
        ] {
            let out = compute_vertex_normals(&m, &opts);
            assert_eq!(out.validate(), Ok(()));
            let n = normals_of(&out);
            assert!(n.iter().all(|n| n.is_finite() && n.is_normalized()), "{opts:?}: {n:?}");
            assert_eq!(n[0], Vec3::Z);
            assert_eq!(n[2], Vec3::Y, "only on a degenerate face: fallback");
            assert_eq!(n[4], Vec3::Y);
        }
    }

    #[test]
    fn opposite_faces_fall_back_to_first_face() {
        let m = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: None,
            uvs: None,
            uvs1: None,
            colors: None,
            tangents: None,
            indices: vec![[0, 1, 2], [0, 2, 1]],
        };
        let out = compute_vertex_normals(&m, &NormalOptions::default());
        assert!(normals_of(&out).iter().all(|&n| n == Vec3::Z));
    }

    #[test]
    fn flat_plane_gets_exactly_its_face_normal() {
        let plane = builtin::plane(8);
        for weld in [false, true] {
            let out = compute_vertex_normals(&plane, &NormalOptions { weld, crease_angle_deg: None });
            assert!(normals_of(&out).iter().all(|&n| n == Vec3::Y));
        }
    }

    #[test]
    fn fine_uv_sphere_normals_follow_position() {
        let mut sphere = builtin::uv_sphere(128, 64);
        sphere.normals = None;
        let out = ensure_normals(sphere);
        for (p, n) in out.positions.iter().zip(normals_of(&out)) {
            assert!(n.dot(p.normalize()) > 0.9995, "{p} -> {n}");
        }
    }

    #[test]
    fn ensure_normals_keeps_existing() {
        let cube = builtin::cube();
        assert_eq!(ensure_normals(cube.clone()), cube);
        let mut bare = cube.clone();
        bare.normals = None;
        let welded = ensure_normals(bare);
        assert_ne!(welded.normals, cube.normals);
        assert_eq!(welded.indices, cube.indices);
    }

    #[test]
    fn weld_treats_negative_zero_as_zero() {
        let m = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(-0.0, 0.0, -0.0), Vec3::Z],
            normals: None,
            uvs: None,
            uvs1: None,
            colors: None,
            tangents: None,
            indices: vec![[0, 1, 2], [3, 4, 1]],
        };
        let out = compute_vertex_normals(&m, &NormalOptions { weld: true, crease_angle_deg: None });
        let n = normals_of(&out);
        assert_eq!(n[0], n[3]);
        // (0, X, Y) faces +z; (-0, Z, X) faces +y.
        let expected = (Vec3::Z + Vec3::Y).normalize();
        assert!(n[0].abs_diff_eq(expected, EPS), "{}", n[0]);
    }
}
