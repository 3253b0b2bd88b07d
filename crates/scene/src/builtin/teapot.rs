//! The Utah teapot, tessellated from Newell's 32 bicubic Bezier patches.
//!
//! A patch with control points P_ij (i, j = 0..3) is the surface
//!
//! ```text
//! P(u, v) = Σ_i Σ_j B_i(u) B_j(v) P_ij,    B_0..3(t) = (1-t)³, 3(1-t)²t, 3(1-t)t², t³
//! n(u, v) = normalize(∂P/∂v × ∂P/∂u)
//! ```
//!
//! (the data's patches are all parameterized so that ∂P/∂u × ∂P/∂v points inwards, hence the
//! order), evaluated (in f64) on an n × n grid of steps per patch. The data is z up; the mesh maps
//! (x, y, z) to (x, z, -y) (y up, spout towards +x, handle towards -x) and scales by
//! [`TEAPOT_SCALE`] = 0.5, so it stands on y = 0, its body axis is the y axis and its height
//! (the lid's knob) is [`TEAPOT_HEIGHT`] = 1.575. The body is 2 wide (radius 1); the spout's
//! tip reaches x ≈ 1.72 and the handle x = -1.5.
//!
//! Seams: neighbouring patches share the control points of their common edge, and the cubic
//! is evaluated in a form symmetric under t ↔ 1 - t (both computed from integers), so every
//! seam point comes out bitwise identical from both sides, even where the two patches run
//! along the edge in opposite directions (body and bottom). Points are then welded by exact
//! position within each of the four parts (body with rim and bottom, lid with knob, handle,
//! spout), giving connected parts; the handle only touches the body at one point, which is
//! kept as two vertices so that neither part's normal is bent. The normal of a welded vertex is
//! the normalized sum of its patches' normals. At the lid's top and the bottom's centre a whole
//! patch edge collapses to one point, where ∂P/∂v = 0; there the normal is taken a small step
//! into the patch, and the quads along that edge lose their zero-area half, which is dropped:
//! 64 n² - 8 n triangles. The original model is not closed (rim and lid leave a gap, spout and
//! handle are open tubes that pierce the body), so some back faces can be seen.

use std::collections::HashMap;

use glam::{DVec3, Vec3};

use super::teapot_data::{PATCHES, POINTS};
use crate::mesh::Mesh;
use crate::normals::face_normal;

/// Uniform scale from the teapot data to the mesh: the data is 3.15 high, the mesh
/// [`TEAPOT_HEIGHT`].
pub const TEAPOT_SCALE: f32 = 0.5;
/// Height of the teapot mesh (top of the lid's knob) above y = 0, where it stands.
pub const TEAPOT_HEIGHT: f32 = 3.15 * TEAPOT_SCALE;

/// A parameter t together with 1 - t, both from integers (k / n and (n - k) / n), so that
/// walking an edge backwards swaps them exactly.
#[derive(Clone, Copy)]
struct Param {
    t: f64,
    s: f64,
}

impl Param {
    fn at(k: usize, n: usize) -> Param {
        Param { t: k as f64 / n as f64, s: (n - k) as f64 / n as f64 }
    }

    fn offset(t: f64) -> Param {
        Param { t, s: 1.0 - t }
    }

    /// Bernstein weights; weight 2 is weight 1 with t and s swapped, so the curve below is
    /// bitwise the same evaluated forwards at t or backwards at 1 - t.
    fn bernstein(self) -> [f64; 4] {
        let (t, s) = (self.t, self.s);
        [s * s * s, 3.0 * (s * s) * t, 3.0 * (t * t) * s, t * t * t]
    }

    /// Derivatives of the Bernstein weights with respect to t.
    fn bernstein_dt(self) -> [f64; 4] {
        let (t, s) = (self.t, self.s);
        [-3.0 * s * s, 3.0 * s * (s - 2.0 * t), 3.0 * t * (2.0 * s - t), 3.0 * t * t]
    }
}

/// Σ w_i q_i, summed as (end points) + (inner points), which is symmetric under reversal.
fn curve(q: [DVec3; 4], w: [f64; 4]) -> DVec3 {
    (q[0] * w[0] + q[3] * w[3]) + (q[1] * w[1] + q[2] * w[2])
}

/// The 4 × 4 control points of a patch, `cp[i][j]`.
type Patch = [[DVec3; 4]; 4];

fn control_points(patch: &[u16; 16]) -> Patch {
    std::array::from_fn(|i| std::array::from_fn(|j| DVec3::from_array(POINTS[patch[4 * i + j] as usize])))
}

/// P(u, v), ∂P/∂u and ∂P/∂v.
fn evaluate(cp: &Patch, u: Param, v: Param) -> (DVec3, DVec3, DVec3) {
    let (bv, dv) = (v.bernstein(), v.bernstein_dt());
    let rows: [DVec3; 4] = std::array::from_fn(|i| curve(cp[i], bv));
    let rows_dv: [DVec3; 4] = std::array::from_fn(|i| curve(cp[i], dv));
    (curve(rows, u.bernstein()), curve(rows, u.bernstein_dt()), curve(rows_dv, u.bernstein()))
}

/// The outward unit normal ∂P/∂v × ∂P/∂u, or `None` where a derivative vanishes or the two
/// are parallel.
fn normal_at(cp: &Patch, u: Param, v: Param) -> Option<DVec3> {
    let (_, pu, pv) = evaluate(cp, u, v);
    let n = pv.cross(pu);
    let scale = pu.length_squared().max(pv.length_squared());
    (n.length() > 1e-9 * scale).then(|| n.normalize())
}

/// The surface normal at (u, v); at a collapsed edge, the normal a small step towards the
/// patch's centre, which tends to the tangent plane's normal there.
fn surface_normal(cp: &Patch, u: Param, v: Param) -> Option<DVec3> {
    normal_at(cp, u, v).or_else(|| {
        [1e-5, 1e-3, 1e-2].into_iter().find_map(|step| {
            let inward = |p: Param| Param::offset(p.t + step * (0.5 - p.t).signum());
            normal_at(cp, inward(u), inward(v))
        })
    })
}

/// Which connected part a patch belongs to: 0 body (rim, body, bottom), 1 handle, 2 spout,
/// 3 lid (knob and lid).
fn part(patch: usize) -> u8 {
    match patch {
        12..=15 => 1,
        16..=19 => 2,
        20..=27 => 3,
        _ => 0,
    }
}

/// Data (z up) to mesh (y up) coordinates: a rotation about x, then the scale.
fn to_mesh(p: DVec3, scale: f64) -> DVec3 {
    DVec3::new(p.x, p.z, -p.y) * scale
}

/// The teapot with `steps` × `steps` quads per patch (clamped to 2..=1024; with one step the
/// spout's tip would collapse to a line); see the module docs.
pub fn teapot(steps: u32) -> Mesh {
    let n = steps.clamp(2, 1024) as usize;
    let params: Vec<Param> = (0..=n).map(|k| Param::at(k, n)).collect();
    let grid_points = (n + 1) * (n + 1);
    let triangles = 64 * n * n - 8 * n;
    // Upper bound: every patch's own grid; seams and poles merge fewer than that.
    let capacity = PATCHES.len() * grid_points;

    let mut positions: Vec<Vec3> = Vec::with_capacity(capacity);
    let mut normal_sums: Vec<DVec3> = Vec::with_capacity(capacity);
    let mut welded: HashMap<(u8, [u32; 3]), u32> = HashMap::with_capacity(capacity);
    let mut indices: Vec<[u32; 3]> = Vec::with_capacity(triangles);
    let mut grid = vec![0u32; grid_points];

    for (p, patch) in PATCHES.iter().enumerate() {
        let cp = control_points(patch);
        for (iu, &u) in params.iter().enumerate() {
            for (iv, &v) in params.iter().enumerate() {
                let (point, _, _) = evaluate(&cp, u, v);
                let point = to_mesh(point, f64::from(TEAPOT_SCALE)).as_vec3();
                // -0.0 and 0.0 are the same point.
                let point = Vec3::from_array(point.to_array().map(|c| if c == 0.0 { 0.0 } else { c }));
                let key = (part(p), point.to_array().map(f32::to_bits));
                let index = *welded.entry(key).or_insert_with(|| {
                    positions.push(point);
                    normal_sums.push(DVec3::ZERO);
                    (positions.len() - 1) as u32
                });
                if let Some(normal) = surface_normal(&cp, u, v) {
                    normal_sums[index as usize] += to_mesh(normal, 1.0);
                }
                grid[iu * (n + 1) + iv] = index;
            }
        }
        for iu in 0..n {
            for iv in 0..n {
                let at = |du: usize, dv: usize| grid[(iu + du) * (n + 1) + iv + dv];
                let (a, b, c, d) = (at(0, 0), at(1, 0), at(1, 1), at(0, 1));
                // (a, b, c) would turn along ∂P/∂u × ∂P/∂v, which points inwards.
                for tri in [[a, c, b], [a, d, c]] {
                    let [x, y, z] = tri.map(|i| positions[i as usize]);
                    if face_normal(x, y, z).is_some() {
                        indices.push(tri);
                    }
                }
            }
        }
    }

    let normals =
        normal_sums.iter().map(|s| s.try_normalize().map_or(Vec3::Y, |n| n.as_vec3().normalize())).collect();
    Mesh { positions, normals: Some(normals), uvs: None, uvs1: None, colors: None, tangents: None, indices }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::{BTreeMap, BTreeSet};

    #[test]
    fn data_has_32_patches_over_306_points() {
        assert_eq!(PATCHES.len(), 32);
        assert_eq!(POINTS.len(), 306);
        let used: BTreeSet<u16> = PATCHES.iter().flatten().copied().collect();
        assert_eq!(used.len(), 302);
        assert_eq!(*used.last().unwrap(), 305);
    }

    #[test]
    fn triangle_count_is_64n2_minus_8n() {
        for n in [2, 3, 4, 7, 12, 20] {
            assert_eq!(teapot(n).triangle_count(), 64 * n as usize * n as usize - 8 * n as usize);
        }
    }

    #[test]
    fn stands_on_y0_with_documented_size() {
        let m = teapot(16);
        let b = m.bounds();
        assert_eq!(b.min.y, 0.0);
        assert_eq!(b.max.y, TEAPOT_HEIGHT);
        assert!((TEAPOT_HEIGHT - 1.575).abs() < 1e-6);
        assert!((b.min.x + 1.5).abs() < 0.02, "handle {}", b.min.x);
        assert!((b.max.x - 1.72).abs() < 0.02, "spout {}", b.max.x);
        assert!((b.min.z + 1.0).abs() < 1e-3 && (b.max.z - 1.0).abs() < 1e-3, "{b:?}");
    }

    /// Welding worked: positions are distinct except the one point where the handle touches
    /// the body; every edge is used at most twice, once in each direction (consistent
    /// winding across seams); and the only open edges are the documented boundaries (rim and
    /// lid edges, both ends of handle and spout): 4 n + 4 n + 2 · 2 n + 2 · 2 n.
    #[test]
    fn seams_are_welded_and_consistently_wound() {
        for n in [3, 8, 13] {
            let m = teapot(n);
            let distinct: BTreeSet<[u32; 3]> =
                m.positions.iter().map(|p| p.to_array().map(f32::to_bits)).collect();
            assert_eq!(distinct.len(), m.vertex_count() - 1, "n = {n}");

            let mut directed: BTreeMap<(u32, u32), u32> = BTreeMap::new();
            for &[a, b, c] in &m.indices {
                for e in [(a, b), (b, c), (c, a)] {
                    *directed.entry(e).or_default() += 1;
                }
            }
            assert!(directed.values().all(|&k| k == 1), "an edge runs the same way twice");
            let open = directed.keys().filter(|&&(a, b)| !directed.contains_key(&(b, a))).count();
            assert_eq!(open, 16 * n as usize, "n = {n}");
        }
    }

    #[test]
    fn normals_are_finite_and_point_outwards() {
        let m = teapot(10);
        let normals = m.normals.as_ref().unwrap();
        assert!(normals.iter().all(|n| n.is_finite() && n.is_normalized()));
        // The poles: lid's top up, bottom's centre down.
        let top = m.positions.iter().position(|p| *p == Vec3::new(0.0, TEAPOT_HEIGHT, 0.0)).unwrap();
        assert!(normals[top].abs_diff_eq(Vec3::Y, 1e-6), "{}", normals[top]);
        let bottom = m.positions.iter().position(|p| *p == Vec3::ZERO).unwrap();
        assert!(normals[bottom].abs_diff_eq(Vec3::NEG_Y, 1e-6), "{}", normals[bottom]);
        // Body (rim to bottom seam): away from the axis, up to the lid, down at the bottom.
        for (p, n) in m.positions.iter().zip(normals) {
            let radial = Vec3::new(p.x, 0.0, p.z);
            if p.y > 0.1 && p.y < 1.2 && radial.length() > 0.9 && p.x.abs() < 0.75 {
                assert!(n.dot(radial) > 0.0, "body {p} {n}");
            }
        }
    }

    /// Handle and spout are tubes: at the middle of each patch the normal points away from the
    /// tube's plane of symmetry (z = 0 in the mesh), like the point does.
    #[test]
    fn tube_patches_face_outwards() {
        for (p, patch) in PATCHES.iter().enumerate().take(20).skip(12) {
            let cp = control_points(patch);
            let mid = Param::at(1, 2);
            let point = to_mesh(evaluate(&cp, mid, mid).0, 1.0);
            let normal = to_mesh(surface_normal(&cp, mid, mid).unwrap(), 1.0);
            assert!(point.z * normal.z > 0.0, "patch {p}: {point} {normal}");
        }
    }
}
