//! The vertex stage: every vertex transformed, classified against the clip planes,
//! projected and shaded once, however many triangles share it.

use super::buffers::Buffers;
use super::edges::{to_fixed, ONE};
use super::setup::Target;
use crate::clip::ClipPlanes;
use crate::shading::{Shader, VertexInput};
use crate::simd::{dispatch, Simd8, WithLanes, LANES};
use crate::simd::{Int8, Lane};
use glam::{Mat3, Mat4, Vec3, Vec4};
use illume_scene::{Mesh, Transform};
use rayon::prelude::*;

/// A vertex after the vertex stage: clip position, outcode and, when it is inside every
/// clip plane, its projection; plus the shader's output. In this order (`repr(C)`): what
/// setup reads of every corner (outcode, clip position, projection) in the first 33 bytes,
/// the shader's output after them. (Aligned to a cache line, a 64-byte vertex, Gouraud's or
/// Phong's, would never straddle two lines, but flat shading's would grow from 112 to 128
/// bytes; side by side the two layouts timed the same on the teapot's Gouraud and Phong
/// draws, within the noise.)
#[repr(C)]
pub(super) struct Vert<V> {
    pub(super) clip: Vec4,
    pub(super) projected: Stored,
    pub(super) code: u8,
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
    let transforms = Transforms {
        world_from_object: t.world_from_object(),
        normal_from_object: t.normal_from_object(),
        clip_from_world,
        planes: *planes,
        width,
        height,
    };
    let n = only.map_or(mesh.positions.len(), |ids| ids.len());
    let mut groups: Vec<[Vert<S::Vertex>; LANES]> = buffers.take();
    // Groups of LANES vertices (a short last group repeats its last vertex), each
    // transformed once on the dispatched lanes and, where the shader batches, shaded on
    // them; collected in place, in order.
    (0..n.div_ceil(LANES))
        .into_par_iter()
        .map(|g| {
            let i: [usize; LANES] = std::array::from_fn(|k| (g * LANES + k).min(n - 1));
            let positions = i.map(|i| mesh.positions[at(i)]);
            let normals = normals.map(|n| i.map(|i| n[at(i)]));
            dispatch(VertexGroup {
                shader,
                transforms: &transforms,
                positions,
                normals,
                inputs: i.map(input),
            })
        })
        .collect_into_vec(&mut groups);
    groups
}

/// What the vertex stage transforms a vertex with.
pub(super) struct Transforms {
    pub(super) world_from_object: Mat4,
    pub(super) normal_from_object: Mat3,
    pub(super) clip_from_world: Mat4,
    pub(super) planes: ClipPlanes,
    pub(super) width: i32,
    pub(super) height: i32,
}

impl Transforms {
    /// One vertex, as glam and the scalar [`project`] do it (and [`Transforms::lanes`], bit
    /// for bit): the world position and unit normal (zero where it has none, or it cannot
    /// be normalized), its clip position, outcode and projection.
    #[cfg(test)]
    pub(super) fn vertex(&self, p: Vec3, n: Option<Vec3>) -> (Vec3, Vec3, Vec4, u8, Stored) {
        let world = self.world_from_object.transform_point3(p);
        let normal = n.map_or(Vec3::ZERO, |n| (self.normal_from_object * n).normalize_or_zero());
        let clip = self.clip_from_world * world.extend(1.0);
        let code = self.planes.outcode(clip);
        let projected =
            Stored::new(if code == 0 { project(clip, self.width, self.height) } else { ([0; 2], 0.0, 0.0) });
        (world, normal, clip, code, projected)
    }

    /// [`Transforms::vertex`] for [`LANES`] vertices on lanes `W`, bit for bit: the same IEEE
    /// operations in the order glam's (SSE2) matrix and vector code does them.
    #[inline(always)]
    fn lanes<W: Simd8>(&self, p: [Vec3; LANES], n: Option<[Vec3; LANES]>) -> TransformedLanes {
        let s = W::splat;
        let m = &self.world_from_object;
        let p = xyz::<W>(&p);
        // Mat4::transform_point3: ((c0·x + c1·y) + c2·z) + c3.
        let w = [affine(m.row(0), p), affine(m.row(1), p), affine(m.row(2), p)];
        let normal = match n {
            Some(n) => {
                let k = &self.normal_from_object;
                let [nx, ny, nz] = xyz::<W>(&n);
                // Mat3 · v: (c0·x + c1·y) + c2·z; then normalize_or_zero: 1/√((x·x + y·y) + z·z),
                // where finite and positive.
                let v = [
                    (s(k.x_axis.x) * nx + s(k.y_axis.x) * ny) + s(k.z_axis.x) * nz,
                    (s(k.x_axis.y) * nx + s(k.y_axis.y) * ny) + s(k.z_axis.y) * nz,
                    (s(k.x_axis.z) * nx + s(k.y_axis.z) * ny) + s(k.z_axis.z) * nz,
                ];
                let rcp = s(1.0) / ((v[0] * v[0] + v[1] * v[1]) + v[2] * v[2]).sqrt();
                let ok = W::and(rcp.finite(), rcp.gt(s(0.0)));
                let zero = s(0.0);
                [
                    W::select(ok, v[0] * rcp, zero),
                    W::select(ok, v[1] * rcp, zero),
                    W::select(ok, v[2] * rcp, zero),
                ]
            }
            None => [s(0.0); 3],
        };
        // Mat4 · (w, 1): ((c0·x + c1·y) + c2·z) + c3·1 (c3·1 is c3).
        let c = &self.clip_from_world;
        let clip = [affine(c.row(0), w), affine(c.row(1), w), affine(c.row(2), w), affine(c.row(3), w)];
        // The outcode: bit i where plane i's Vec4::dot, (x·px + z·pz) + (y·py + w·pw), is < 0.
        let mut code = W::Int::splat(0);
        for (i, q) in self.planes.planes().iter().enumerate() {
            let dot = (clip[0] * s(q.x) + clip[2] * s(q.z)) + (clip[1] * s(q.y) + clip[3] * s(q.w));
            code = code | (dot.lt(s(0.0)).to_bits() & W::Int::splat(1 << i));
        }
        // project(): the window position, then to_fixed's rounding (per lane, below).
        let inv_w = s(1.0) / clip[3];
        let half = s(0.5);
        let x = ((clip[0] * inv_w) * half + half) * s(self.width as f32);
        let y = (half - (clip[1] * inv_w) * half) * s(self.height as f32);
        let z = (clip[2] * inv_w) * half + half;
        let one = s(ONE as f32);
        let (sx, sy) = (x * one, y * one);
        let (tx, ty) = (Lane::trunc(sx), Lane::trunc(sy));
        TransformedLanes {
            world: [w[0].array(), w[1].array(), w[2].array()],
            normal: [normal[0].array(), normal[1].array(), normal[2].array()],
            clip: [clip[0].array(), clip[1].array(), clip[2].array(), clip[3].array()],
            code: code.to_float().array(),
            fixed: [tx.ints(), ty.ints()],
            rest: [(sx - tx).array(), (sy - ty).array()],
            z: z.array(),
            inv_w: inv_w.array(),
        }
    }
}

/// Row `r` of a matrix applied to the point `v` (w = 1) in lanes, in the order of glam's
/// SSE2 `Mat4 · Vec4` and `transform_point3` per component: `((r.x·x + r.y·y) + r.z·z) + r.w`.
#[inline(always)]
fn affine<W: Simd8>(r: Vec4, v: [W; 3]) -> W {
    ((W::splat(r.x) * v[0] + W::splat(r.y) * v[1]) + W::splat(r.z) * v[2]) + W::splat(r.w)
}

/// The x, y and z of eight vectors, as lanes.
#[inline(always)]
fn xyz<W: Simd8>(v: &[Vec3; LANES]) -> [W; 3] {
    let mut out = [[0.0; LANES]; 3];
    for (k, v) in v.iter().enumerate() {
        out[0][k] = v.x;
        out[1][k] = v.y;
        out[2][k] = v.z;
    }
    [W::new(out[0]), W::new(out[1]), W::new(out[2])]
}

/// [`Transforms::lanes`]' results, per lane.
struct TransformedLanes {
    world: [[f32; LANES]; 3],
    normal: [[f32; LANES]; 3],
    clip: [[f32; LANES]; 4],
    /// The outcodes, as floats (0–63).
    code: [f32; LANES],
    /// The fixed-point positions truncated, and what truncation left off (`to_fixed`).
    fixed: [[i32; LANES]; 2],
    rest: [[f32; LANES]; 2],
    z: [f32; LANES],
    inv_w: [f32; LANES],
}

impl TransformedLanes {
    fn world(&self, k: usize) -> Vec3 {
        Vec3::new(self.world[0][k], self.world[1][k], self.world[2][k])
    }

    fn normal(&self, k: usize) -> Vec3 {
        Vec3::new(self.normal[0][k], self.normal[1][k], self.normal[2][k])
    }

    /// Lane k's clip position, outcode and projection.
    fn vert<V>(&self, k: usize, out: V) -> Vert<V> {
        let code = self.code[k] as u8;
        // to_fixed's rounding of the truncated value (half away from zero).
        let fixed = |a: usize| {
            let (t, d) = (self.fixed[a][k] as i64, self.rest[a][k]);
            t + (d >= 0.5) as i64 - (d <= -0.5) as i64
        };
        let projected = if code == 0 {
            Stored::new(([fixed(0), fixed(1)], self.z[k], self.inv_w[k]))
        } else {
            Stored::new(([0; 2], 0.0, 0.0))
        };
        let clip = Vec4::new(self.clip[0][k], self.clip[1][k], self.clip[2][k], self.clip[3][k]);
        Vert { clip, code, projected, out }
    }
}

/// One group of [`LANES`] vertices, for [`dispatch`]: transformed on the lanes of the
/// instruction set the pixel loops use, and shaded on them ([`Shader::vertices_uv`]) where
/// the shader batches, else one by one.
struct VertexGroup<'a, S> {
    shader: &'a S,
    transforms: &'a Transforms,
    positions: [Vec3; LANES],
    normals: Option<[Vec3; LANES]>,
    inputs: [VertexInput; LANES],
}

impl<S: Shader> WithLanes for VertexGroup<'_, S> {
    type Output = [Vert<S::Vertex>; LANES];
    #[inline(always)]
    fn run<W: Simd8>(self) -> [Vert<S::Vertex>; LANES] {
        let t = self.transforms.lanes::<W>(self.positions, self.normals);
        let world: [Vec3; LANES] = std::array::from_fn(|k| t.world(k));
        let normals: [Vec3; LANES] = std::array::from_fn(|k| t.normal(k));
        let out: [S::Vertex; LANES] = if S::VERTEX_BATCHED {
            self.shader.vertices_uv::<W>(world, normals, self.inputs)
        } else {
            std::array::from_fn(|k| self.shader.vertex_uv(world[k], normals[k], &self.inputs[k]))
        };
        std::array::from_fn(|k| t.vert(k, out[k]))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simd::F32x8;

    #[test]
    fn a_vertex_is_as_large_as_its_shader_output_needs() {
        // What setup reads of every corner comes first, in 33 bytes.
        assert_eq!(std::mem::offset_of!(Vert<Vec3>, out), 36);
        // Flat shading without maps keeps the position alone; with maps, the inputs too.
        assert_eq!(std::mem::size_of::<Vert<Vec3>>(), 48);
        assert_eq!(std::mem::size_of::<Vert<(Vec3, VertexInput)>>(), 112);
    }

    /// A small deterministic generator in [0, 1).
    struct Random(u64);

    impl Random {
        fn unit(&mut self) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }

        fn range(&mut self, lo: f32, hi: f32) -> f32 {
            lo + (hi - lo) * self.unit()
        }

        fn vec3(&mut self, r: f32) -> Vec3 {
            Vec3::new(self.range(-r, r), self.range(-r, r), self.range(-r, r))
        }
    }

    fn same_bits(a: &[f32], b: &[f32]) -> bool {
        a.iter().zip(b).all(|(a, b)| a.to_bits() == b.to_bits())
    }

    /// Lanes `W` against the scalar transforms, bit for bit: cameras and object transforms
    /// of many scales, vertices in view, behind the eye and past the guard band, and normals
    /// that are zero or tiny.
    fn lanes_match<W: Simd8>() {
        let mut rng = Random(0x9e37_79b9_7f4a_7c15);
        let (width, height) = (1920, 1080);
        let guard = 2.0 * crate::pipeline::GUARD_PIXELS;
        let planes = ClipPlanes::new(guard / width as f32, guard / height as f32);
        let mut inside = 0;
        for round in 0..400 {
            let eye = rng.vec3(6.0) + Vec3::new(0.0, 0.0, 8.0);
            let view = Mat4::look_at_rh(eye, rng.vec3(1.0), Vec3::Y);
            let near = rng.range(0.01, 1.0);
            let proj =
                Mat4::perspective_rh_gl(rng.range(0.2, 2.5), width as f32 / height as f32, near, near * 1e3);
            let rotation =
                glam::Quat::from_euler(glam::EulerRot::XYZ, rng.unit() * 6.0, rng.unit() * 6.0, rng.unit());
            let scale = Vec3::new(rng.range(0.01, 5.0), rng.range(0.01, 5.0), rng.range(-5.0, 5.0));
            let world_from_object = Mat4::from_scale_rotation_translation(scale, rotation, rng.vec3(3.0));
            let t = Transforms {
                world_from_object,
                normal_from_object: Mat3::from_mat4(world_from_object).inverse().transpose(),
                clip_from_world: proj * view,
                planes,
                width,
                height,
            };
            let reach = [1.0, 10.0, 1e3][round % 3];
            let p: [Vec3; LANES] = std::array::from_fn(|_| rng.vec3(reach));
            let n: [Vec3; LANES] = std::array::from_fn(|k| match k {
                0 => Vec3::ZERO,
                1 => Vec3::splat(1e-30),
                _ => rng.vec3(1.0),
            });
            for normals in [Some(n), None] {
                let got = t.lanes::<W>(p, normals);
                for k in 0..LANES {
                    let (world, normal, clip, code, stored) = t.vertex(p[k], normals.map(|n| n[k]));
                    let case = format!("round {round}, lane {k}");
                    assert!(same_bits(&world.to_array(), &got.world(k).to_array()), "world, {case}");
                    assert!(same_bits(&normal.to_array(), &got.normal(k).to_array()), "normal, {case}");
                    let v = got.vert(k, ());
                    assert!(same_bits(&clip.to_array(), &v.clip.to_array()), "clip, {case}");
                    assert_eq!(code, v.code, "outcode, {case}");
                    assert_eq!(stored.xy, v.projected.xy, "screen position, {case}");
                    assert!(
                        same_bits(&[stored.z, stored.inv_w], &[v.projected.z, v.projected.inv_w]),
                        "{case}"
                    );
                    inside += usize::from(code == 0);
                }
            }
        }
        // Enough of them projected to test the projection.
        assert!(inside > 1000, "{inside} vertices inside the clip planes");
    }

    #[test]
    fn the_lanes_transform_and_project_as_the_scalar_code_does() {
        lanes_match::<F32x8>();
        #[cfg(target_arch = "x86_64")]
        if crate::simd::Simd::Avx2.available() {
            lanes_match::<crate::simd::avx2::F32x8Avx2>();
        }
    }
}
