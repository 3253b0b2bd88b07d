//! The draw of one object: vertex stage, clipping, triangle setup, binning, tile raster.
//!
//! ```text
//! vertices ──par──▶ clip position + Shader::Vertex (Gouraud lights here)
//! triangles, in batches of BATCH, cut into chunks of CHUNK ──par──▶
//!     outcodes ─▶ cull (homogeneous orientation) ─▶ clip (rare) ─▶ Edges ─▶ Setup,
//!     binned into the tiles its bounding box touches
//! tiles ──par──▶ for each chunk in order, for each of its triangles in order:
//!     edge test (top-left rule) ─▶ depth test (less) ─▶ Shader::fragment
//!     ─▶ write colour and depth, or (opacity α < 1) blend α·C + (1 − α)·C_dst, no depth write
//! ```
//!
//! Determinism: chunk boundaries are fixed sizes (not thread counts), each tile is drawn by
//! one thread in submission order, and the depth test is strict, so the image is the same
//! byte for byte at any thread count. Batching bounds the memory of set-up triangles to one
//! batch, whatever the mesh size.

use crate::clip::{clip_triangle, ClipPlanes, MAX_VERTICES};
use crate::framebuffer::{Framebuffer, Tile, TILE};
use crate::setup::{to_fixed, Edges};
use crate::shading::{LaneShader, Shader, ATTRIBUTES};
use crate::simd::{F32x8, I32x8, LANES};
use glam::{Mat4, Vec4};
use illume_lighting::Rgb;
use illume_scene::{Mesh, Transform};
use rayon::prelude::*;

/// Triangles per batch: setup, binning and raster run batch after batch.
pub const BATCH: usize = 1 << 16;
/// Triangles per setup chunk (one parallel task).
pub const CHUNK: usize = 2048;
/// Guard band half-width in pixels beyond which triangles are clipped in x and y.
const GUARD_PIXELS: f32 = 65536.0;

/// A set-up triangle.
pub struct Setup<S: Shader> {
    edges: Edges,
    z: [f32; 3],
    inv_w: [f32; 3],
    face: S::Face,
    vary: [S::Varying; 3],
}

/// One chunk's set-up triangles and, per tile, which of them touch it: tile `t`'s bin is
/// `items[offsets[t]..offsets[t + 1]]`, in submission order.
pub struct Chunk<S: Shader> {
    setups: Vec<Setup<S>>,
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl<S: Shader> Chunk<S> {
    #[inline]
    fn bin(&self, tile: usize) -> &[u32] {
        &self.items[self.offsets[tile] as usize..self.offsets[tile + 1] as usize]
    }
}

/// What stays fixed during one object's draw.
pub struct DrawParams<'a> {
    /// The object's mesh.
    pub mesh: &'a Mesh,
    /// Its transform.
    pub transform: &'a Transform,
    /// The camera's `clip_from_world`.
    pub clip_from_world: Mat4,
    /// Skip triangles whose back the camera sees.
    pub cull_back_faces: bool,
    /// α in [0, 1]: 1 draws opaquely (depth test and write); below 1 each fragment that
    /// passes the depth test is blended over the sample, `α·C + (1 − α)·C_dst`, and depth is
    /// not written, so the caller draws such objects last, back to front.
    pub opacity: f32,
}

/// Counts finished work for a progress report.
pub struct Progress<'a> {
    done: std::sync::atomic::AtomicU64,
    total: u64,
    report: Option<&'a (dyn Fn(u64, u64) + Sync)>,
}

impl<'a> Progress<'a> {
    /// A counter towards `total` units that calls `report(done, total)` after each.
    pub fn new(total: u64, report: Option<&'a (dyn Fn(u64, u64) + Sync)>) -> Progress<'a> {
        Progress { done: 0.into(), total, report }
    }

    fn tick(&self) {
        let done = self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        if let Some(r) = self.report {
            r(done, self.total);
        }
    }
}

/// Work units (tile passes) that drawing `mesh` into `fb` takes.
pub fn work_units(mesh: &Mesh, fb: &Framebuffer) -> u64 {
    (mesh.indices.len().div_ceil(BATCH).max(1) * fb.tiles.len()) as u64
}

/// Draws one object with `shader` into `fb`.
pub fn draw<S: Shader>(fb: &mut Framebuffer, shader: &S, p: &DrawParams, progress: &Progress) {
    draw_with(fb, shader, p, progress, |stages, fb, chunks| {
        stages.raster_with(fb, chunks, p.opacity, progress)
    })
}

/// [`draw`] for a [`LaneShader`]: attributes interpolated eight pixels at a time, the pixels
/// that pass the depth test packed into full lanes and shaded eight at a time. The same
/// image as [`draw`] and [`draw_scalar`], bit for bit (the tests check).
pub fn draw_lanes<S: LaneShader>(fb: &mut Framebuffer, shader: &S, p: &DrawParams, progress: &Progress) {
    draw_with(fb, shader, p, progress, |stages, fb, chunks| {
        stages.raster_packed_with(fb, chunks, p.opacity, progress)
    })
}

/// [`draw`] with the reference pixel loop: scalar 64-bit edge functions and one
/// [`Shader::fragment`] call per pixel, no SIMD and no batching. It gives the same image as
/// [`draw`], bit for bit (the tests check), and is slower.
pub fn draw_scalar<S: Shader>(fb: &mut Framebuffer, shader: &S, p: &DrawParams, progress: &Progress) {
    draw_with(fb, shader, p, progress, |stages, fb, chunks| {
        stages.for_tiles(fb, chunks, progress, |tile, index| {
            raster_tile_scalar(shader, tile, index, chunks, p.opacity)
        })
    })
}

fn draw_with<S: Shader>(
    fb: &mut Framebuffer,
    shader: &S,
    p: &DrawParams,
    progress: &Progress,
    raster: impl Fn(&Stages<S>, &mut Framebuffer, &[Chunk<S>]),
) {
    let stages = Stages::vertex(fb, shader, p);
    for batch in p.mesh.indices.chunks(BATCH) {
        let chunks = stages.setup_batch(batch);
        raster(&stages, fb, &chunks);
    }
    if p.mesh.indices.is_empty() {
        for _ in 0..fb.tiles.len() {
            progress.tick();
        }
    }
}

/// The stages of [`draw`], one call each: what [`draw`] runs, opened up for benchmarks
/// (`crates/raster/benches/pipeline.rs`) and profiling.
///
/// ```text
/// Stages::vertex ─▶ for each batch of BATCH triangles:
///     Stages::setup_batch (= per CHUNK: Stages::setup ─▶ Stages::bin) ─▶ Stages::raster
/// ```
pub struct Stages<'a, S: Shader> {
    shader: &'a S,
    verts: Vec<Vert<S::Vertex>>,
    target: Target,
}

impl<'a, S: Shader> Stages<'a, S> {
    /// The vertex stage of `p.mesh` for a draw into `fb` (its size and tiling): every vertex
    /// transformed, classified against the clip planes, projected and shaded once.
    pub fn vertex(fb: &Framebuffer, shader: &'a S, p: &DrawParams) -> Stages<'a, S> {
        let (w, h) = (fb.width, fb.height);
        let planes = ClipPlanes::new(2.0 * GUARD_PIXELS / w as f32, 2.0 * GUARD_PIXELS / h as f32);
        let verts = vertex_stage(shader, p.mesh, p.transform, p.clip_from_world, &planes, w, h);
        let target = Target {
            planes,
            width: w,
            height: h,
            tiles_x: fb.tiles_x,
            tile_count: fb.tiles.len(),
            cull: p.cull_back_faces,
            mirroring: p.transform.is_mirroring(),
        };
        Stages { shader, verts, target }
    }

    fn context(&self) -> SetupContext<'_, S::Vertex> {
        SetupContext { verts: &self.verts, target: self.target }
    }

    /// Triangle setup of one chunk of triangles (at most [`CHUNK`] for the sizes the
    /// pipeline uses; any number works): trivial reject, culling, clipping, fixed-point edge
    /// functions, the shader's per-triangle stage, and the tiles each one touches.
    pub fn setup(&self, tris: &[[u32; 3]]) -> Unbinned<S> {
        setup_triangles(self.shader, &self.context(), tris)
    }

    /// Binning of one set-up chunk: its triangles sorted into per-tile lists.
    pub fn bin(&self, u: Unbinned<S>) -> Chunk<S> {
        bin(self.target.tile_count, u)
    }

    /// Setup and binning of one batch (at most [`BATCH`] triangles), chunk by chunk in
    /// parallel.
    pub fn setup_batch(&self, tris: &[[u32; 3]]) -> Vec<Chunk<S>> {
        let ctx = self.context();
        tris.par_chunks(CHUNK).map(|t| setup_chunk(self.shader, &ctx, t)).collect()
    }

    /// The tile raster of set-up chunks into `fb` (which must be the framebuffer, or one of
    /// the same size, that [`Stages::vertex`] was given): per tile in parallel, edge tests,
    /// depth test and the shader's fragment stage, with `opacity` as in [`DrawParams`].
    pub fn raster(&self, fb: &mut Framebuffer, chunks: &[Chunk<S>], opacity: f32) {
        self.raster_with(fb, chunks, opacity, &Progress::new(0, None));
    }

    fn raster_with(&self, fb: &mut Framebuffer, chunks: &[Chunk<S>], opacity: f32, progress: &Progress) {
        let shader = self.shader;
        self.for_tiles(fb, chunks, progress, |tile, index| {
            raster_tile(shader, tile, index, chunks, opacity, &mut PerPixel { opacity })
        });
    }

    /// Runs `raster(tile, index)` on every tile in parallel, after marking the tiles that
    /// something is binned into as no longer blank.
    fn for_tiles(
        &self,
        fb: &mut Framebuffer,
        chunks: &[Chunk<S>],
        progress: &Progress,
        raster: impl Fn(&mut Tile, usize) + Sync,
    ) {
        assert_eq!(fb.tiles.len(), self.target.tile_count, "the framebuffer the stages were set up for");
        fb.tiles.par_iter_mut().enumerate().for_each(|(index, tile)| {
            if tile.blank.is_some() && chunks.iter().any(|c| !c.bin(index).is_empty()) {
                tile.blank = None;
            }
            raster(tile, index);
            progress.tick();
        });
    }
}

impl<S: LaneShader> Stages<'_, S> {
    /// [`Stages::raster`] as [`draw_lanes`] does it: attributes interpolated in lanes and
    /// the pixels that pass packed into full lanes.
    pub fn raster_packed(&self, fb: &mut Framebuffer, chunks: &[Chunk<S>], opacity: f32) {
        self.raster_packed_with(fb, chunks, opacity, &Progress::new(0, None));
    }

    fn raster_packed_with(
        &self,
        fb: &mut Framebuffer,
        chunks: &[Chunk<S>],
        opacity: f32,
        progress: &Progress,
    ) {
        let shader = self.shader;
        self.for_tiles(fb, chunks, progress, |tile, index| {
            let mut sink = Packed { attrs: [[0.0; LANES]; ATTRIBUTES], at: [0; LANES], len: 0, opacity };
            raster_tile(shader, tile, index, chunks, opacity, &mut sink)
        });
    }
}

/// A vertex after the vertex stage: clip position, outcode and, when it is inside every
/// clip plane, its projection; plus the shader's output.
struct Vert<V> {
    clip: Vec4,
    code: u8,
    projected: Stored,
    out: V,
}

/// [`Projected`] as a vertex keeps it: inside the guard band the fixed-point position fits 32
/// bits (|x| < 2^18 pixels · 2^8 subpixels), which keeps the per-vertex state small.
#[derive(Clone, Copy)]
struct Stored {
    xy: [i32; 2],
    z: f32,
    inv_w: f32,
}

impl Stored {
    #[inline]
    fn new(p: Projected) -> Stored {
        debug_assert!(p.0.iter().all(|v| i32::try_from(*v).is_ok()), "inside the guard band");
        Stored { xy: [p.0[0] as i32, p.0[1] as i32], z: p.1, inv_w: p.2 }
    }

    #[inline]
    fn get(self) -> Projected {
        ([self.xy[0] as i64, self.xy[1] as i64], self.z, self.inv_w)
    }
}

/// Screen position (fixed point), depth and 1/w.
type Projected = ([i64; 2], f32, f32);

/// The vertex stage, in parallel: each vertex is transformed, classified and projected
/// once, however many triangles share it.
fn vertex_stage<S: Shader>(
    shader: &S,
    mesh: &Mesh,
    t: &Transform,
    clip_from_world: Mat4,
    planes: &ClipPlanes,
    width: i32,
    height: i32,
) -> Vec<Vert<S::Vertex>> {
    let normals = mesh.normals.as_deref();
    let world = |i: usize| {
        let normal = normals.map_or(glam::Vec3::ZERO, |n| t.normal(n[i]).normalize_or_zero());
        (t.point(mesh.positions[i]), normal)
    };
    let vert = |world: glam::Vec3, out: S::Vertex| {
        let clip = clip_from_world * world.extend(1.0);
        let code = planes.outcode(clip);
        let projected =
            Stored::new(if code == 0 { project(clip, width, height) } else { ([0; 2], 0.0, 0.0) });
        Vert { clip, code, projected, out }
    };
    let n = mesh.positions.len();
    let mut verts = Vec::with_capacity(n);
    if S::VERTEX_BATCHED {
        // The shader's outputs in groups of LANES vertices (a short last group repeats its
        // last vertex), then the vertices; both collected in place, in order.
        let mut groups = Vec::with_capacity(n.div_ceil(LANES));
        (0..n.div_ceil(LANES))
            .into_par_iter()
            .map(|g| {
                let w: [(glam::Vec3, glam::Vec3); LANES] =
                    std::array::from_fn(|k| world((g * LANES + k).min(n - 1)));
                shader.vertices(w.map(|w| w.0), w.map(|w| w.1))
            })
            .collect_into_vec(&mut groups);
        (0..n)
            .into_par_iter()
            .map(|i| vert(t.point(mesh.positions[i]), groups[i / LANES][i % LANES]))
            .collect_into_vec(&mut verts);
        return verts;
    }
    (0..n)
        .into_par_iter()
        .map(|i| {
            let (world, normal) = world(i);
            vert(world, shader.vertex(world, normal))
        })
        .collect_into_vec(&mut verts);
    verts
}

/// The render target and the draw's settings, as triangle setup needs them.
#[derive(Clone, Copy)]
struct Target {
    planes: ClipPlanes,
    width: i32,
    height: i32,
    tiles_x: i32,
    tile_count: usize,
    cull: bool,
    mirroring: bool,
}

/// What triangle setup reads: the vertex stage's output and the [`Target`].
struct SetupContext<'a, V> {
    verts: &'a [Vert<V>],
    target: Target,
}

/// Screen position (fixed point), depth and 1/w of a clip-space vertex with w > 0.
#[inline]
fn project(v: Vec4, width: i32, height: i32) -> Projected {
    let inv_w = 1.0 / v.w;
    let x = (v.x * inv_w * 0.5 + 0.5) * width as f32;
    let y = (0.5 - v.y * inv_w * 0.5) * height as f32;
    let z = v.z * inv_w * 0.5 + 0.5;
    ([to_fixed(x), to_fixed(y)], z, inv_w)
}

fn setup_chunk<S: Shader>(shader: &S, ctx: &SetupContext<S::Vertex>, tris: &[[u32; 3]]) -> Chunk<S> {
    bin(ctx.target.tile_count, setup_triangles(shader, ctx, tris))
}

/// Set-up triangles of one chunk, each with the tiles its bounding box touches, in
/// submission order: what [`bin`] sorts into a [`Chunk`].
pub struct Unbinned<S: Shader> {
    setups: Vec<Setup<S>>,
    /// (tile, setup index) pairs.
    pairs: Vec<(u32, u32)>,
}

impl<S: Shader> Unbinned<S> {
    /// Set-up triangles (after culling and clipping).
    pub fn len(&self) -> usize {
        self.setups.len()
    }

    /// Whether no triangle survived culling and clipping.
    pub fn is_empty(&self) -> bool {
        self.setups.is_empty()
    }
}

/// Triangle setup of one chunk: trivial reject, culling, clipping, edge functions, the
/// shader's per-triangle stage, and the tiles each triangle touches.
fn setup_triangles<S: Shader>(shader: &S, ctx: &SetupContext<S::Vertex>, tris: &[[u32; 3]]) -> Unbinned<S> {
    let mut setups = Vec::with_capacity(tris.len());
    // (tile, setup index) pairs, sorted by tile below.
    let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(tris.len() * 2);
    // Trivial reject and culling first; a shader with batched faces then gets the faces of
    // the triangles that are left, LANES at a time.
    let mut kept: Vec<(u32, bool)> = Vec::with_capacity(tris.len());
    for (k, tri) in tris.iter().enumerate() {
        if let Some(front) = kept_side(ctx, tri) {
            kept.push((k as u32, front));
        }
    }
    let faces = if S::FACE_BATCHED { batched_faces(shader, ctx, tris, &kept) } else { Vec::new() };
    for (n, &(k, front)) in kept.iter().enumerate() {
        let [a, b, c] = tris[k as usize].map(|i| &ctx.verts[i as usize]);
        let codes = [a.code, b.code, c.code];
        let clip = [a.clip, b.clip, c.clip];
        let corners = [&a.out, &b.out, &c.out];
        let mut face: Option<S::Face> = if S::FACE_BATCHED { Some(faces[n]) } else { None };
        let mut out = Emit { setups: &mut setups, pairs: &mut pairs };

        if codes[0] | codes[1] | codes[2] == 0 {
            let pr = [a.projected.get(), b.projected.get(), c.projected.get()];
            let Some(edges) = Edges::new([pr[0].0, pr[1].0, pr[2].0], ctx.target.width, ctx.target.height)
            else {
                continue;
            };
            let vary = corners.map(|v| shader.varying(v, front));
            out.push(shader, ctx, &mut face, corners, front, edges, pr, vary);
        } else {
            let vary = corners.map(|v| shader.varying(v, front));
            let poly = clip_triangle(&ctx.target.planes, clip, codes);
            if poly.len < 3 {
                continue;
            }
            let mut pr = [([0i64; 2], 0.0f32, 0.0f32); MAX_VERTICES];
            let mut pv = [vary[0]; MAX_VERTICES];
            for i in 0..poly.len {
                pr[i] = project(poly.pos[i], ctx.target.width, ctx.target.height);
                pv[i] = S::blend(&vary, poly.weights[i]);
            }
            for i in 1..poly.len - 1 {
                let p3 = [pr[0], pr[i], pr[i + 1]];
                let Some(edges) =
                    Edges::new([p3[0].0, p3[1].0, p3[2].0], ctx.target.width, ctx.target.height)
                else {
                    continue;
                };
                out.push(shader, ctx, &mut face, corners, front, edges, p3, [pv[0], pv[i], pv[i + 1]]);
            }
        }
    }
    Unbinned { setups, pairs }
}

/// Whether triangle `tri` is drawn at all (not entirely outside one clip plane, not
/// degenerate, not culled), and if so whether the camera sees its front.
#[inline]
fn kept_side<V>(ctx: &SetupContext<V>, tri: &[u32; 3]) -> Option<bool> {
    let [a, b, c] = tri.map(|i| &ctx.verts[i as usize]);
    if a.code & b.code & c.code != 0 {
        return None;
    }
    // Orientation of the projected triangle from homogeneous coordinates: valid even for
    // corners behind the eye. Positive is counter-clockwise on screen.
    let h = [a.clip, b.clip, c.clip].map(|v| glam::Vec3::new(v.x, v.y, v.w));
    let det = h[0].dot(h[1].cross(h[2]));
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let front = (det > 0.0) != ctx.target.mirroring;
    if ctx.target.cull && !front {
        return None;
    }
    Some(front)
}

/// The faces of the `kept` triangles of `tris`, through [`Shader::faces`] in groups of
/// [`LANES`] (a short last group repeats its last triangle).
fn batched_faces<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    tris: &[[u32; 3]],
    kept: &[(u32, bool)],
) -> Vec<S::Face> {
    let mut faces = Vec::with_capacity(kept.len());
    for group in kept.chunks(LANES) {
        let at = |j: usize| group[j.min(group.len() - 1)];
        let corners = std::array::from_fn(|j| tris[at(j).0 as usize].map(|i| &ctx.verts[i as usize].out));
        let out = shader.faces(corners, std::array::from_fn(|j| at(j).1));
        faces.extend_from_slice(&out[..group.len()]);
    }
    faces
}

/// Binning: a counting sort of the chunk's (tile, triangle) pairs by tile; stable, so each
/// tile keeps submission order.
fn bin<S: Shader>(tile_count: usize, u: Unbinned<S>) -> Chunk<S> {
    let Unbinned { setups, pairs } = u;
    let mut offsets = vec![0u32; tile_count + 1];
    for &(t, _) in &pairs {
        offsets[t as usize + 1] += 1;
    }
    for i in 0..tile_count {
        offsets[i + 1] += offsets[i];
    }
    let mut items = vec![0u32; pairs.len()];
    let mut cursor: Vec<u32> = offsets[..tile_count].to_vec();
    for &(t, i) in &pairs {
        let c = &mut cursor[t as usize];
        items[*c as usize] = i;
        *c += 1;
    }
    Chunk { setups, offsets, items }
}

/// Where [`setup_chunk`] puts set-up triangles and their tile bins.
struct Emit<'a, S: Shader> {
    setups: &'a mut Vec<Setup<S>>,
    pairs: &'a mut Vec<(u32, u32)>,
}

impl<S: Shader> Emit<'_, S> {
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn push(
        &mut self,
        shader: &S,
        ctx: &SetupContext<S::Vertex>,
        face: &mut Option<S::Face>,
        corners: [&S::Vertex; 3],
        front: bool,
        edges: Edges,
        pr: [Projected; 3],
        mut vary: [S::Varying; 3],
    ) {
        let face = *face.get_or_insert_with(|| shader.face(corners, front));
        let mut z = [pr[0].1, pr[1].1, pr[2].1];
        let mut inv_w = [pr[0].2, pr[1].2, pr[2].2];
        if edges.swapped {
            vary.swap(1, 2);
            z.swap(1, 2);
            inv_w.swap(1, 2);
        }
        let index = self.setups.len() as u32;
        let [x0, y0, x1, y1] = edges.bbox;
        if ctx.target.tile_count == 1 {
            self.pairs.push((0, index));
        } else {
            for ty in y0 / TILE..=y1 / TILE {
                for tx in x0 / TILE..=x1 / TILE {
                    self.pairs.push(((ty * ctx.target.tiles_x + tx) as u32, index));
                }
            }
        }
        self.setups.push(Setup { edges, z, inv_w, face, vary });
    }
}

/// Calls `f(x, y, l)` for every pixel centre inside the triangle `e` within the inclusive
/// rectangle `rect` = (x0, y0, x1, y1), with `l` its screen-space barycentric coordinates.
#[inline(always)]
pub(crate) fn for_each_covered(e: &Edges, rect: [i32; 4], mut f: impl FnMut(i32, i32, [f32; 3])) {
    let x0 = e.bbox[0].max(rect[0]);
    let x1 = e.bbox[2].min(rect[2]);
    let y0 = e.bbox[1].max(rect[1]);
    let y1 = e.bbox[3].min(rect[3]);
    if x0 > x1 || y0 > y1 {
        return;
    }
    let mut row = e.at(x0, y0);
    for y in y0..=y1 {
        let mut ev = row;
        for x in x0..=x1 {
            if (ev[0] | ev[1] | ev[2]) >= 0 {
                f(x, y, e.weights(ev));
            }
            ev[0] += e.step_x[0];
            ev[1] += e.step_x[1];
            ev[2] += e.step_x[2];
        }
        row[0] += e.step_y[0];
        row[1] += e.step_y[1];
        row[2] += e.step_y[2];
    }
}

/// Depth `z` and perspective-correct barycentrics from screen-space barycentrics `l`
/// (weights ∝ l_i / w_i). The SIMD loop computes the same, in the same order, per lane.
#[inline(always)]
fn depth_and_weights<S: Shader>(s: &Setup<S>, l: [f32; 3]) -> (f32, [f32; 3]) {
    let z = l[0] * s.z[0] + l[1] * s.z[1] + l[2] * s.z[2];
    let q = [l[0] * s.inv_w[0], l[1] * s.inv_w[1], l[2] * s.inv_w[2]];
    let inv_sum = 1.0 / (q[0] + q[1] + q[2]);
    (z, [q[0] * inv_sum, q[1] * inv_sum, q[2] * inv_sum])
}

/// The reference pixel loop: every binned triangle that touches `tile`, in submission
/// order, one pixel and one `fragment` at a time.
fn raster_tile_scalar<S: Shader>(
    shader: &S,
    tile: &mut Tile,
    index: usize,
    chunks: &[Chunk<S>],
    opacity: f32,
) {
    let rect = [tile.x0, tile.y0, tile.x0 + tile.width - 1, tile.y0 + tile.height - 1];
    let (tx0, ty0, tw) = (tile.x0, tile.y0, tile.width);
    let (depth, color) = (&mut tile.depth, &mut tile.color);
    for chunk in chunks {
        for &i in chunk.bin(index) {
            let s = &chunk.setups[i as usize];
            for_each_covered(&s.edges, rect, |x, y, l| {
                let idx = ((y - ty0) * tw + (x - tx0)) as usize;
                let (z, b) = depth_and_weights(s, l);
                if z < depth[idx] {
                    if opacity >= 1.0 {
                        depth[idx] = z;
                    }
                    write(color, idx, shader.fragment(&s.face, &s.vary, b), opacity);
                }
            });
        }
    }
}

/// Writes a fragment's colour: opaque (`α = 1`) replaces, else `α·C + (1 − α)·C_dst`.
#[inline(always)]
fn write(color: &mut [Rgb], idx: usize, c: Rgb, opacity: f32) {
    color[idx] = if opacity >= 1.0 { c } else { c * opacity + color[idx] * (1.0 - opacity) };
}

/// Where the fast pixel loop sends the pixels of a triangle that passed the depth test.
trait Sink<S: Shader> {
    /// The pixels `at + k` for the bits `k` of `bits`, of triangle `s`, with
    /// perspective-correct barycentrics `b` per lane.
    fn span(&mut self, shader: &S, s: &Setup<S>, at: usize, bits: u32, b: [F32x8; 3], color: &mut [Rgb]);
    /// One pixel `at` (the 64-bit fallback loop).
    fn one(&mut self, shader: &S, s: &Setup<S>, at: usize, b: [f32; 3], color: &mut [Rgb]);
    /// Shades and writes whatever is still waiting.
    fn flush(&mut self, shader: &S, color: &mut [Rgb]);
}

/// Shades each pixel as it comes, with [`Shader::fragment`].
struct PerPixel {
    opacity: f32,
}

impl<S: Shader> Sink<S> for PerPixel {
    #[inline(always)]
    fn span(&mut self, shader: &S, s: &Setup<S>, at: usize, bits: u32, b: [F32x8; 3], color: &mut [Rgb]) {
        let b = b.map(|v| v.to_array());
        let mut bits = bits;
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            self.one(shader, s, at + k, [b[0][k], b[1][k], b[2][k]], color);
        }
    }

    #[inline(always)]
    fn one(&mut self, shader: &S, s: &Setup<S>, at: usize, b: [f32; 3], color: &mut [Rgb]) {
        write(color, at, shader.fragment(&s.face, &s.vary, b), self.opacity);
    }

    #[inline(always)]
    fn flush(&mut self, _shader: &S, _color: &mut [Rgb]) {}
}

/// For [`LaneShader`]s: the attributes are interpolated eight pixels at a time, the pixels
/// that passed are packed (from any number of triangles) into full lanes, and shaded
/// [`LANES`] at a time; colours are written in the order the pixels arrived.
struct Packed {
    attrs: [[f32; LANES]; ATTRIBUTES],
    at: [usize; LANES],
    len: usize,
    opacity: f32,
}

impl Packed {
    #[inline(always)]
    fn push_lane<S: LaneShader>(
        &mut self,
        shader: &S,
        a: &[[f32; LANES]; ATTRIBUTES],
        k: usize,
        at: usize,
        color: &mut [Rgb],
    ) {
        for (dst, src) in self.attrs.iter_mut().zip(a) {
            dst[self.len] = src[k];
        }
        self.at[self.len] = at;
        self.len += 1;
        if self.len == LANES {
            self.shade(shader, color);
        }
    }

    #[inline(always)]
    fn shade<S: LaneShader>(&mut self, shader: &S, color: &mut [Rgb]) {
        // Spare lanes repeat the last pixel.
        let n = self.len;
        for a in &mut self.attrs {
            let last = a[n - 1];
            a[n..].fill(last);
        }
        let c = shader.shade_lanes(self.attrs.map(F32x8::new)).map(|v| v.to_array());
        for (k, &at) in self.at[..n].iter().enumerate() {
            write(color, at, Rgb::new(c[0][k], c[1][k], c[2][k]), self.opacity);
        }
        self.len = 0;
    }
}

impl<S: LaneShader> Sink<S> for Packed {
    #[inline(always)]
    fn span(&mut self, shader: &S, s: &Setup<S>, at: usize, bits: u32, b: [F32x8; 3], color: &mut [Rgb]) {
        let a = shader.attributes(&s.face, &s.vary, b).map(|v| v.to_array());
        let mut bits = bits;
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            self.push_lane(shader, &a, k, at + k, color);
        }
    }

    #[inline(always)]
    fn one(&mut self, shader: &S, s: &Setup<S>, at: usize, b: [f32; 3], color: &mut [Rgb]) {
        let a = shader.attributes(&s.face, &s.vary, b.map(F32x8::splat)).map(|v| v.to_array());
        self.push_lane(shader, &a, 0, at, color);
    }

    #[inline(always)]
    fn flush(&mut self, shader: &S, color: &mut [Rgb]) {
        if self.len > 0 {
            self.shade(shader, color);
        }
    }
}

/// The fast pixel loop: rows of [`LANES`] pixels with 32-bit SIMD edge functions where the
/// triangle's values fit (nearly always; else the 64-bit scalar loop), a SIMD depth test
/// before any shading, and the pixels that pass handed to `sink`.
fn raster_tile<S: Shader, K: Sink<S>>(
    shader: &S,
    tile: &mut Tile,
    index: usize,
    chunks: &[Chunk<S>],
    opacity: f32,
    sink: &mut K,
) {
    let rect = [tile.x0, tile.y0, tile.x0 + tile.width - 1, tile.y0 + tile.height - 1];
    let (tx0, ty0, tw) = (tile.x0, tile.y0, tile.width);
    let (depth, color) = (&mut tile.depth, &mut tile.color);
    let lane_index = I32x8::new([0, 1, 2, 3, 4, 5, 6, 7]);
    // Blended (transparent) draws test depth but do not write it.
    let opaque = opacity >= 1.0;
    for chunk in chunks {
        for &i in chunk.bin(index) {
            let s = &chunk.setups[i as usize];
            let e = &s.edges;
            let x0 = e.bbox[0].max(rect[0]);
            let x1 = e.bbox[2].min(rect[2]);
            let y0 = e.bbox[1].max(rect[1]);
            let y1 = e.bbox[3].min(rect[3]);
            if x0 > x1 || y0 > y1 {
                continue;
            }
            // The last lane the rows reach: x0 + 8k − 1 ≥ x1.
            let x_end = x0 + ((x1 - x0) / LANES as i32 + 1) * LANES as i32 - 1;
            if !fits_i32(e, [x0, y0, x_end, y1]) {
                for_each_covered(e, [x0, y0, x1, y1], |x, y, l| {
                    let idx = ((y - ty0) * tw + (x - tx0)) as usize;
                    let (z, b) = depth_and_weights(s, l);
                    if z < depth[idx] {
                        if opaque {
                            depth[idx] = z;
                        }
                        sink.one(shader, s, idx, b, color);
                    }
                });
                continue;
            }
            let lane_step: [I32x8; 3] =
                std::array::from_fn(|k| lane_index * I32x8::splat(e.step_x[k] as i32));
            let inv_area2 = F32x8::splat(e.inv_area2);
            let bias = e.bias.map(I32x8::splat);
            let sz = s.z.map(F32x8::splat);
            let siw = s.inv_w.map(F32x8::splat);
            let mut row = e.at(x0, y0);
            for y in y0..=y1 {
                let row_at = (y - ty0) * tw - tx0;
                let mut ex = row;
                let mut x = x0;
                while x <= x1 {
                    let n = ((x1 - x + 1) as usize).min(LANES);
                    let ev: [I32x8; 3] = std::array::from_fn(|k| I32x8::splat(ex[k] as i32) + lane_step[k]);
                    let all_ge0: F32x8 =
                        wide::bytemuck::cast((ev[0] | ev[1] | ev[2]).simd_gt(I32x8::splat(-1)));
                    let inside = all_ge0.to_bitmask() & ((1u32 << n) - 1);
                    ex[0] += e.step_x[0] * LANES as i64;
                    ex[1] += e.step_x[1] * LANES as i64;
                    ex[2] += e.step_x[2] * LANES as i64;
                    let at = (row_at + x) as usize;
                    x += LANES as i32;
                    if inside == 0 {
                        continue;
                    }
                    // The fill-rule bias added back: weights that sum to one (Edges::weights).
                    let l: [F32x8; 3] = std::array::from_fn(|k| (ev[k] + bias[k]).round_float() * inv_area2);
                    let z = l[0] * sz[0] + l[1] * sz[1] + l[2] * sz[2];
                    let d = match depth.get(at..at + LANES) {
                        Some(d) => F32x8::new(d.try_into().expect("eight lanes")),
                        None => F32x8::new(std::array::from_fn(|k| if k < n { depth[at + k] } else { 0.0 })),
                    };
                    let pass = inside & z.simd_lt(d).to_bitmask();
                    if pass == 0 {
                        continue;
                    }
                    if opaque {
                        let z = z.to_array();
                        let mut bits = pass;
                        while bits != 0 {
                            let k = bits.trailing_zeros() as usize;
                            bits &= bits - 1;
                            depth[at + k] = z[k];
                        }
                    }
                    let q = [l[0] * siw[0], l[1] * siw[1], l[2] * siw[2]];
                    let inv_sum = F32x8::splat(1.0) / (q[0] + q[1] + q[2]);
                    sink.span(shader, s, at, pass, q.map(|q| q * inv_sum), color);
                }
                row[0] += e.step_y[0];
                row[1] += e.step_y[1];
                row[2] += e.step_y[2];
            }
        }
    }
    sink.flush(shader, color);
}

/// Whether the edge values over the rectangle `r` (inclusive) fit the 32-bit lanes: an
/// edge function is linear, so its extremes are at the corners; 2^30 leaves room for the
/// lane offsets `k·∂E/∂x`, differences of two such values.
#[inline]
fn fits_i32(e: &Edges, r: [i32; 4]) -> bool {
    const LIMIT: i64 = 1 << 30;
    [(r[0], r[1]), (r[2], r[1]), (r[0], r[3]), (r[2], r[3])]
        .iter()
        .all(|&(x, y)| e.at(x, y).iter().all(|v| v.abs() < LIMIT))
}

/// Draws `mesh` with no depth test and no culling and counts, per sample, how many
/// triangles covered it: the rasterizer's fill rule made visible. A closed mesh seen from
/// outside covers each pixel it hides twice (front and back); a mesh that tiles the screen
/// once covers every pixel exactly once.
pub fn coverage_counts(
    mesh: &Mesh,
    transform: &Transform,
    clip_from_world: Mat4,
    width: i32,
    height: i32,
) -> Vec<u32> {
    struct Count;
    impl Shader for Count {
        type Vertex = ();
        type Face = ();
        type Varying = ();
        fn vertex(&self, _p: glam::Vec3, _n: glam::Vec3) {}
        fn face(&self, _c: [&(); 3], _front: bool) {}
        fn varying(&self, _v: &(), _front: bool) {}
        fn blend(_v: &[(); 3], _w: [f32; 3]) {}
        fn fragment(&self, _f: &(), _c: &[(); 3], _b: [f32; 3]) -> illume_lighting::Rgb {
            Rgb::BLACK
        }
    }
    let planes = ClipPlanes::new(2.0 * GUARD_PIXELS / width as f32, 2.0 * GUARD_PIXELS / height as f32);
    let verts = vertex_stage(&Count, mesh, transform, clip_from_world, &planes, width, height);
    let target = Target {
        planes,
        width,
        height,
        // One bin for the whole target: the binning is not what is being counted.
        tiles_x: 1,
        tile_count: 1,
        cull: false,
        mirroring: transform.is_mirroring(),
    };
    let ctx = SetupContext { verts: &verts, target };
    let mut counts = vec![0u32; (width * height) as usize];
    for tris in mesh.indices.chunks(CHUNK) {
        let chunk = setup_chunk(&Count, &ctx, tris);
        for s in &chunk.setups {
            for_each_covered(&s.edges, [0, 0, width - 1, height - 1], |x, y, _| {
                counts[(y * width + x) as usize] += 1;
            });
        }
    }
    counts
}
