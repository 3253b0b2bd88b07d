//! The vertex stage: every vertex transformed, classified against the clip planes,
//! projected and shaded once, however many triangles share it.

use super::buffers::Buffers;
use super::edges::to_fixed;
use super::setup::Target;
use crate::shading::{Shader, VertexInput};
use crate::simd::{dispatch, Simd8, WithLanes, LANES};
use glam::{Mat4, Vec4};
use illume_scene::{Mesh, Transform};
use rayon::prelude::*;

/// A vertex after the vertex stage: clip position, outcode and, when it is inside every
/// clip plane, its projection; plus the shader's output.
pub(super) struct Vert<V> {
    pub(super) clip: Vec4,
    pub(super) code: u8,
    pub(super) projected: Stored,
    pub(super) out: V,
}

/// [`Projected`] as a vertex keeps it: inside the guard band the fixed-point position fits 32
/// bits (|x| < 2^18 pixels · 2^8 subpixels), which keeps the per-vertex state small.
#[derive(Clone, Copy)]
pub(super) struct Stored {
    pub(super) xy: [i32; 2],
    pub(super) z: f32,
    pub(super) inv_w: f32,
}

impl Stored {
    #[inline]
    pub(super) fn new(p: Projected) -> Stored {
        debug_assert!(p.0.iter().all(|v| i32::try_from(*v).is_ok()), "inside the guard band");
        Stored { xy: [p.0[0] as i32, p.0[1] as i32], z: p.1, inv_w: p.2 }
    }

    #[inline]
    pub(super) fn get(self) -> Projected {
        ([self.xy[0] as i64, self.xy[1] as i64], self.z, self.inv_w)
    }
}

/// Screen position (fixed point), depth and 1/w.
pub(super) type Projected = ([i64; 2], f32, f32);

/// The vertex stage, in parallel: each vertex is transformed, classified and projected
/// once, however many triangles share it; every vertex of `mesh`, or the ones `only` lists
/// (a batch's, see [`batch_vertices`]). In groups of [`LANES`], in order (vertex i is
/// element `i % LANES` of group `i / LANES`: the groups flattened, `as_flattened`); the
/// last group is filled up with copies of the last vertex. One pass per group: the
/// positions transformed once, for the shader and for the clip position, and each group's
/// output written where it stays.
pub(super) fn vertex_stage<S: Shader>(
    shader: &S,
    mesh: &Mesh,
    t: &Transform,
    clip_from_world: Mat4,
    target: &Target,
    only: Option<&[u32]>,
    buffers: &mut Buffers,
) -> Vec<[Vert<S::Vertex>; LANES]> {
    let (planes, width, height) = (&target.planes, target.width, target.height);
    let normals = mesh.normals.as_deref();
    // Output vertex i is mesh vertex at(i): all of them in order, or those in `only`.
    let at = |i: usize| only.map_or(i, |ids| ids[i] as usize);
    let uvs = mesh.uvs.as_deref();
    // The second set, where the mesh has one; else the first again.
    let uvs1 = mesh.uvs1.as_deref().or(uvs);
    let world = |i: usize| {
        let i = at(i);
        let normal = normals.map_or(glam::Vec3::ZERO, |n| t.normal(n[i]).normalize_or_zero());
        (t.point(mesh.positions[i]), normal)
    };
    let colors = mesh.colors.as_deref();
    let tangents = mesh.tangents.as_deref();
    // A mirroring transform reverses the bitangent n × t relative to the transformed one.
    let handedness = if t.is_mirroring() { -1.0 } else { 1.0 };
    let input = |i: usize| {
        let i = at(i);
        VertexInput {
            uv: uvs.map_or(glam::Vec2::ZERO, |u| u[i]),
            uv1: uvs1.map_or(glam::Vec2::ZERO, |u| u[i]),
            color: colors.map_or(Vec4::ONE, |c| c[i]),
            tangent: tangents.map_or(Vec4::ZERO, |tg| {
                t.vector(tg[i].truncate()).normalize_or_zero().extend(tg[i].w * handedness)
            }),
        }
    };
    let vert = |world: glam::Vec3, out: S::Vertex| {
        let clip = clip_from_world * world.extend(1.0);
        let code = planes.outcode(clip);
        let projected =
            Stored::new(if code == 0 { project(clip, width, height) } else { ([0; 2], 0.0, 0.0) });
        Vert { clip, code, projected, out }
    };
    let n = only.map_or(mesh.positions.len(), |ids| ids.len());
    let mut groups: Vec<[Vert<S::Vertex>; LANES]> = buffers.take();
    // Groups of LANES vertices (a short last group repeats its last vertex), each
    // transformed once and, where the shader batches, shaded on the dispatched lanes;
    // collected in place, in order.
    (0..n.div_ceil(LANES))
        .into_par_iter()
        .map(|g| {
            let i: [usize; LANES] = std::array::from_fn(|k| (g * LANES + k).min(n - 1));
            let w = i.map(world);
            let out: [S::Vertex; LANES] = if S::VERTEX_BATCHED {
                let (positions, normals) = (w.map(|w| w.0), w.map(|w| w.1));
                dispatch(VertexGroup { shader, positions, normals, inputs: i.map(input) })
            } else {
                std::array::from_fn(|k| shader.vertex_uv(w[k].0, w[k].1, &input(i[k])))
            };
            std::array::from_fn(|k| vert(w[k].0, out[k]))
        })
        .collect_into_vec(&mut groups);
    groups
}

/// One group of [`LANES`] vertices through [`Shader::vertices_uv`], for [`dispatch`]: on the
/// lanes of the instruction set the pixel loops use.
struct VertexGroup<'a, S> {
    shader: &'a S,
    positions: [glam::Vec3; LANES],
    normals: [glam::Vec3; LANES],
    inputs: [VertexInput; LANES],
}

impl<S: Shader> WithLanes for VertexGroup<'_, S> {
    type Output = [S::Vertex; LANES];
    #[inline(always)]
    fn run<W: Simd8>(self) -> [S::Vertex; LANES] {
        self.shader.vertices_uv::<W>(self.positions, self.normals, self.inputs)
    }
}

/// Screen position (fixed point), depth and 1/w of a clip-space vertex with w > 0.
#[inline]
pub(super) fn project(v: Vec4, width: i32, height: i32) -> Projected {
    let inv_w = 1.0 / v.w;
    let x = (v.x * inv_w * 0.5 + 0.5) * width as f32;
    let y = (0.5 - v.y * inv_w * 0.5) * height as f32;
    let z = v.z * inv_w * 0.5 + 0.5;
    ([to_fixed(x), to_fixed(y)], z, inv_w)
}

/// The vertices a batch of triangles uses, in increasing order, and the triangles with their
/// corners renumbered into that list: what lets the vertex stage run per batch, so that no
/// per-vertex output outlives its batch, however large the mesh.
pub(super) fn batch_vertices(tris: &[[u32; 3]]) -> (Vec<u32>, Vec<[u32; 3]>) {
    let mut ids: Vec<u32> = tris.iter().flatten().copied().collect();
    ids.par_sort_unstable();
    ids.dedup();
    let local = tris
        .par_iter()
        .map(|t| t.map(|i| ids.binary_search(&i).expect("a corner of the batch") as u32))
        .collect();
    (ids, local)
}
