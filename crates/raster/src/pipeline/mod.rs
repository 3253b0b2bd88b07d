//! The draw of one object: vertex stage, clipping, triangle setup, binning, tile raster.
//!
//! ```text
//! vertices ──par──▶ clip position + Shader::Vertex (Gouraud lights here)
//! triangles, in batches of BATCH (the last up to BATCH + TAIL), cut into chunks of CHUNK ──par──▶
//!     outcodes ─▶ cull (homogeneous orientation) ─▶ clip (rare) ─▶ Edges ─▶ Setup,
//!     binned into the tiles its bounding box touches (an opaque draw's back faces inside
//!     every clip plane: only their box and depths, setup::Pending, set up in the tile
//!     where a coarse depth test cannot reject them)
//! tiles ──par──▶ for each chunk in order, for each of its triangles in order:
//!     edge test (top-left rule) ─▶ depth test (less) ─▶ alpha mask (Shader::kept) ─▶ Shader::fragment
//!     (draw_lanes, opaque: the sample's attributes kept, and each covered sample shaded once
//!     after the tile's last triangle)
//!     ─▶ write colour and depth, or (opacity < 1, or Shader::blends) blend α·C + (1 − α)·C_dst
//!        with α = opacity (· Shader::alpha per fragment where the shader blends), no depth
//!        write, and a fragment of α = 0 leaves the sample as it was
//! ```
//!
//! Determinism: chunk boundaries are fixed sizes (not thread counts), each tile is drawn by
//! one thread in submission order, and the depth test is strict, so the image is the same
//! byte for byte at any thread count. Batching bounds the memory of set-up triangles to one
//! batch, whatever the mesh size.
//!
//! One module per stage: [`vertex`] (transform, outcodes, projection, the shader's vertex
//! stage), [`setup`] (reject, cull, clip, [`edges`], the shader's face stage), [`bin`]
//! (per-tile lists) and [`tile`] (the fast pixel loop, an opaque draw's tile in two passes:
//! `order`), with [`reference`] beside it (the scalar loop it must match bit for bit).

pub mod bin;
pub mod buffers;
pub mod edges;
mod order;
pub mod reference;
pub mod setup;
pub mod tile;
pub mod vertex;

pub use bin::Chunk;
pub use setup::{Setup, Unbinned};

use crate::clip::ClipPlanes;
use crate::framebuffer::{Framebuffer, Tile};
use crate::shading::{LaneShader, Shader};
use crate::simd::{dispatch, Simd8, WithLanes};
use bin::{setup_chunk, setup_chunk_into};
use buffers::Buffers;
use glam::Mat4;
use illume_lighting::Rgb;
use illume_scene::{Mesh, Transform};
use order::OrderScratch;
use rayon::prelude::*;
use reference::{for_each_covered, raster_tile_scalar};
use setup::{setup_triangles, SetupContext, Target};
use tile::{raster_tile, Deferred, DeferredScratch, Packed, PerPixel};
use vertex::{batch_vertices, vertex_stage, Vert};

/// Triangles per batch: setup, binning and raster run batch after batch ([`batches`]).
pub const BATCH: usize = 1 << 16;

/// A remainder of at most this many triangles after the last full batch joins that batch
/// rather than making one of its own (see [`batches`]).
pub const TAIL: usize = BATCH / 4;

/// The batches [`draw`] cuts `tris` into, in order: [`BATCH`] triangles each, except that a
/// remainder of at most [`TAIL`] joins the last full batch (so a batch holds at most
/// `BATCH + TAIL`). Each batch is a pass of two parallel phases, setup and raster, which
/// costs about as much as a few thousand small triangles (docs/performance.md): the
/// benchmark's 69,432-triangle teapot draws in one pass instead of 65,536 triangles and
/// then 3,896.
pub fn batches(tris: &[[u32; 3]]) -> impl Iterator<Item = &[[u32; 3]]> {
    let n = tris.len();
    let count = batch_count(n);
    (0..count).map(move |i| &tris[i * BATCH..if i + 1 == count { n } else { (i + 1) * BATCH }])
}

/// How many [`batches`] `n` triangles make.
fn batch_count(n: usize) -> usize {
    // A whole number of batches (rest 0) gives n / BATCH either way.
    if n > BATCH && n % BATCH <= TAIL {
        n / BATCH
    } else {
        n.div_ceil(BATCH)
    }
}

/// Up to this size (16 MiB: 256k vertices with Phong shading) the vertex stage runs once for
/// the whole mesh; a larger mesh of several batches gets it per batch, for the vertices each
/// batch uses, so that no per-vertex output outlives its batch.
pub const WHOLE_MESH_VERTEX_BYTES: usize = 16 << 20;
/// Triangles per setup chunk (one parallel task).
pub const CHUNK: usize = 2048;

/// Guard band half-width in pixels beyond which triangles are clipped in x and y.
pub(super) const GUARD_PIXELS: f32 = 65536.0;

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
    /// not written, so the caller draws such objects last, back to front. A shader that
    /// blends per fragment ([`Shader::blends`]) is drawn so whatever the opacity, with
    /// α = opacity · [`Shader::alpha`] per fragment.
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
    (batch_count(mesh.indices.len()).max(1) * fb.tiles.len()) as u64
}

/// Draws one object with `shader` into `fb`.
pub fn draw<S: Shader>(fb: &mut Framebuffer, shader: &S, p: &DrawParams, progress: &Progress) {
    draw_with(fb, shader, p, progress, defers_backs(shader, p), |stages, fb, chunks| {
        stages.raster_with(fb, chunks, p.opacity, progress)
    })
}

/// [`draw`] for a [`LaneShader`]: attributes interpolated eight pixels at a time, the pixels
/// that pass the depth test packed into full lanes and shaded eight at a time. The same
/// image as [`draw`] and [`draw_scalar`], bit for bit (the tests check).
pub fn draw_lanes<S: LaneShader>(fb: &mut Framebuffer, shader: &S, p: &DrawParams, progress: &Progress) {
    draw_with(fb, shader, p, progress, defers_backs(shader, p), |stages, fb, chunks| {
        stages.raster_packed_with(fb, chunks, p.opacity, progress)
    })
}

/// [`draw`] with the reference pixel loop: scalar 64-bit edge functions and one
/// [`Shader::fragment`] call per pixel, no SIMD and no batching, and every triangle set up
/// before any tile (no [`Pending`](setup::Pending) back faces). It gives the same image as
/// [`draw`], bit for bit (the tests check), and is slower.
pub fn draw_scalar<S: Shader>(fb: &mut Framebuffer, shader: &S, p: &DrawParams, progress: &Progress) {
    draw_with(fb, shader, p, progress, false, |stages, fb, chunks| {
        let ctx = stages.context();
        stages.for_tiles(fb, chunks, progress, |tile, index| {
            raster_tile_scalar(shader, &ctx, tile, index, chunks, p.opacity)
        })
    })
}

/// Whether a draw of `shader` with `p` leaves its back faces' setup to the tiles: an opaque
/// one (whose tiles take the back faces after the front faces that hide them).
fn defers_backs<S: Shader>(shader: &S, p: &DrawParams) -> bool {
    p.opacity >= 1.0 && !shader.blends()
}

fn draw_with<S: Shader>(
    fb: &mut Framebuffer,
    shader: &S,
    p: &DrawParams,
    progress: &Progress,
    defer_backs: bool,
    raster: impl Fn(&Stages<S>, &mut Framebuffer, &[Chunk<S>]),
) {
    // The buffers of the last draw into `fb`, and back when done (see `buffers`).
    let mut buffers = std::mem::take(&mut fb.buffers);
    if !Stages::<S>::per_batch(p.mesh) {
        // Every vertex, as numbered, once.
        let stages = Stages::of(fb, shader, p, None, defer_backs, &mut buffers);
        for batch in batches(&p.mesh.indices) {
            let chunks = stages.setup_batch_in(batch, &mut buffers);
            raster(&stages, fb, &chunks);
            keep_chunks(chunks, &mut buffers);
        }
        buffers.keep(stages.verts);
    } else {
        // The vertex stage batch by batch, for the vertices each batch uses: its output ends
        // with its batch (its buffer emptied for the next; a 10M-triangle mesh would otherwise
        // hold 64 B per vertex for the whole draw). Vertices shared between batches are
        // shaded again, with the same bits, so the image is the same.
        for batch in batches(&p.mesh.indices) {
            let (stages, tris) = Stages::batch_in(fb, shader, p, batch, defer_backs, &mut buffers);
            let chunks = stages.setup_batch_in(&tris, &mut buffers);
            raster(&stages, fb, &chunks);
            keep_chunks(chunks, &mut buffers);
            buffers.keep(stages.verts);
        }
    }
    fb.buffers = buffers;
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
/// Stages::vertex ─▶ for each of the batches (pipeline::batches):
///     Stages::setup_batch (= per CHUNK: Stages::setup ─▶ Stages::bin) ─▶ Stages::raster
/// ```
pub struct Stages<'a, S: Shader> {
    shader: &'a S,
    /// The vertex stage's output, in groups ([`vertex_stage`]).
    verts: Vec<[Vert<S::Vertex>; crate::simd::LANES]>,
    target: Target,
}

impl<'a, S: Shader> Stages<'a, S> {
    /// The vertex stage of `p.mesh` for a draw into `fb` (its size and tiling): every vertex
    /// transformed, classified against the clip planes, projected and shaded once. Where
    /// `p` draws opaquely, setup leaves back faces to the tiles, as [`draw`] does.
    pub fn vertex(fb: &Framebuffer, shader: &'a S, p: &DrawParams) -> Stages<'a, S> {
        Stages::of(fb, shader, p, None, defers_backs(shader, p), &mut Buffers::default())
    }

    /// Whether [`draw`] runs the vertex stage of `mesh` per batch ([`Stages::batch`]) rather
    /// than once for the whole mesh ([`Stages::vertex`]): for a mesh of several batches whose
    /// vertex-stage output would exceed [`WHOLE_MESH_VERTEX_BYTES`]. Held for the whole draw,
    /// a small output costs nothing beside the framebuffer and saves renumbering per batch.
    pub fn per_batch(mesh: &Mesh) -> bool {
        let whole_bytes = mesh.positions.len() * std::mem::size_of::<Vert<S::Vertex>>();
        batch_count(mesh.indices.len()) > 1 && whole_bytes > WHOLE_MESH_VERTEX_BYTES
    }

    /// The vertex stage of the vertices `tris` (a batch of `p.mesh`'s triangles) uses, and
    /// the triangles renumbered for it.
    pub fn batch(
        fb: &Framebuffer,
        shader: &'a S,
        p: &DrawParams,
        tris: &[[u32; 3]],
    ) -> (Stages<'a, S>, Vec<[u32; 3]>) {
        Stages::batch_in(fb, shader, p, tris, defers_backs(shader, p), &mut Buffers::default())
    }

    /// [`Stages::batch`] with its output in a vector from `buffers`.
    fn batch_in(
        fb: &Framebuffer,
        shader: &'a S,
        p: &DrawParams,
        tris: &[[u32; 3]],
        defer_backs: bool,
        buffers: &mut Buffers,
    ) -> (Stages<'a, S>, Vec<[u32; 3]>) {
        let (ids, local) = batch_vertices(tris);
        (Stages::of(fb, shader, p, Some(&ids), defer_backs, buffers), local)
    }

    fn of(
        fb: &Framebuffer,
        shader: &'a S,
        p: &DrawParams,
        only: Option<&[u32]>,
        defer_backs: bool,
        buffers: &mut Buffers,
    ) -> Stages<'a, S> {
        let (w, h) = (fb.width, fb.height);
        let planes = ClipPlanes::new(2.0 * GUARD_PIXELS / w as f32, 2.0 * GUARD_PIXELS / h as f32);
        let target = Target {
            planes,
            width: w,
            height: h,
            tiles_x: fb.tiles_x,
            tile_count: fb.tiles.len(),
            cull: p.cull_back_faces,
            mirroring: p.transform.is_mirroring(),
            defer_backs,
        };
        let verts = vertex_stage(shader, p.mesh, p.transform, p.clip_from_world, &target, only, buffers);
        Stages { shader, verts, target }
    }

    fn context(&self) -> SetupContext<'_, S::Vertex> {
        SetupContext { verts: self.verts.as_flattened(), target: self.target }
    }

    /// Triangle setup of one chunk of triangles (at most [`CHUNK`] for the sizes the
    /// pipeline uses; any number works): trivial reject, culling, clipping, fixed-point edge
    /// functions, the shader's per-triangle stage, and the tiles each one touches.
    pub fn setup(&self, tris: &[[u32; 3]]) -> Unbinned<S> {
        setup_triangles(self.shader, &self.context(), tris)
    }

    /// Binning of one set-up chunk: its triangles sorted into per-tile lists.
    pub fn bin(&self, u: Unbinned<S>) -> Chunk<S> {
        bin::bin(self.target.tile_count, u)
    }

    /// Setup and binning of one batch (at most [`BATCH`] + [`TAIL`] triangles), chunk by chunk in
    /// parallel.
    pub fn setup_batch(&self, tris: &[[u32; 3]]) -> Vec<Chunk<S>> {
        self.setup_batch_in(tris, &mut Buffers::default())
    }

    /// [`Stages::setup_batch`] with the set-up triangles in vectors from `buffers`.
    fn setup_batch_in(&self, tris: &[[u32; 3]], buffers: &mut Buffers) -> Vec<Chunk<S>> {
        let ctx = self.context();
        let vecs: Vec<Vec<Setup<S>>> = (0..tris.len().div_ceil(CHUNK)).map(|_| buffers.take()).collect();
        tris.par_chunks(CHUNK).zip(vecs).map(|(t, v)| setup_chunk_into(self.shader, &ctx, t, v)).collect()
    }

    /// The tile raster of set-up chunks into `fb` (which must be the framebuffer, or one of
    /// the same size, that [`Stages::vertex`] was given): per tile in parallel, edge tests,
    /// depth test and the shader's fragment stage, with `opacity` as in [`DrawParams`].
    pub fn raster(&self, fb: &mut Framebuffer, chunks: &[Chunk<S>], opacity: f32) {
        self.raster_with(fb, chunks, opacity, &Progress::new(0, None));
    }

    fn raster_with(&self, fb: &mut Framebuffer, chunks: &[Chunk<S>], opacity: f32, progress: &Progress) {
        let (shader, ctx) = (self.shader, &self.context());
        self.for_tiles(fb, chunks, progress, |tile, index| {
            ORDER.with_borrow_mut(|order| {
                dispatch(TileRaster { shader, ctx, tile, index, chunks, opacity, order })
            })
        });
    }

    /// Runs `raster(tile, index)` in parallel on every tile that something is binned into.
    fn for_tiles(
        &self,
        fb: &mut Framebuffer,
        chunks: &[Chunk<S>],
        progress: &Progress,
        raster: impl Fn(&mut Tile, usize) + Sync,
    ) {
        assert_eq!(fb.tiles.len(), self.target.tile_count, "the framebuffer the stages were set up for");
        fb.tiles.par_iter_mut().enumerate().for_each(|(index, tile)| {
            // A tile nothing is binned into is not touched (and stays blank if it is).
            if chunks.iter().any(|c| c.touches(index)) {
                raster(tile, index);
            }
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
        let (shader, ctx) = (self.shader, &self.context());
        // Opaque draws shade each sample once, after the tile's last triangle (Deferred);
        // blended ones shade every fragment that passes, as it comes.
        let deferred = opacity >= 1.0 && !shader.blends();
        self.for_tiles(fb, chunks, progress, |tile, index| {
            ORDER.with_borrow_mut(|order| {
                let t = TileRaster { shader, ctx, tile, index, chunks, opacity, order };
                if deferred {
                    SCRATCH.with_borrow_mut(|scratch| dispatch(DeferredRaster(t, scratch)))
                } else {
                    dispatch(PackedRaster(t))
                }
            })
        });
    }
}

/// One tile's raster through [`PerPixel`], for [`dispatch`] to run on the CPU's lanes.
struct TileRaster<'a, S: Shader> {
    shader: &'a S,
    /// The vertex stage's output and the target, for the back faces set up in the tile.
    ctx: &'a SetupContext<'a, S::Vertex>,
    tile: &'a mut Tile,
    index: usize,
    chunks: &'a [Chunk<S>],
    opacity: f32,
    /// The thread's buffers for the two passes of an opaque draw.
    order: &'a mut OrderScratch,
}

impl<S: Shader> WithLanes for TileRaster<'_, S> {
    type Output = ();
    #[inline(always)]
    fn run<W: Simd8>(self) {
        let t = self;
        raster_tile::<S, W, _>(t.shader, t.ctx, t.tile, t.index, t.chunks, t.opacity, &mut PerPixel, t.order)
    }
}

/// One tile's raster of a [`LaneShader`] through [`Packed`], for [`dispatch`].
struct PackedRaster<'a, S: Shader>(TileRaster<'a, S>);

impl<S: LaneShader> WithLanes for PackedRaster<'_, S> {
    type Output = ();
    #[inline(always)]
    fn run<W: Simd8>(self) {
        let t = self.0;
        let mut sink = Packed::<S::Attributes<W>>::new();
        raster_tile::<S, W, _>(t.shader, t.ctx, t.tile, t.index, t.chunks, t.opacity, &mut sink, t.order)
    }
}

/// One tile's raster of a [`LaneShader`] through [`Deferred`] (an opaque draw), for
/// [`dispatch`], with the thread's buffers.
struct DeferredRaster<'a, S: Shader>(TileRaster<'a, S>, &'a mut DeferredScratch);

impl<S: LaneShader> WithLanes for DeferredRaster<'_, S> {
    type Output = ();
    #[inline(always)]
    fn run<W: Simd8>(self) {
        let DeferredRaster(t, scratch) = self;
        let samples = (t.tile.width * t.tile.height) as usize;
        let mut sink = Deferred::<S::Attributes<W>>::new(scratch, samples);
        raster_tile::<S, W, _>(t.shader, t.ctx, t.tile, t.index, t.chunks, t.opacity, &mut sink, t.order)
    }
}

thread_local! {
    /// Each thread's buffers for [`Deferred`] (its planes: up to 330 KB, for the shader of
    /// most attributes), reused from tile to tile and draw to draw.
    static SCRATCH: std::cell::RefCell<DeferredScratch> = std::cell::RefCell::default();
    /// Each thread's buffers for the two passes of an opaque draw's tile (20 KB), reused.
    static ORDER: std::cell::RefCell<OrderScratch> = std::cell::RefCell::default();
}

/// Keeps the set-up triangles' vectors of `chunks` in `buffers`, for the next batch or draw.
fn keep_chunks<S: Shader>(chunks: Vec<Chunk<S>>, buffers: &mut Buffers) {
    for c in chunks {
        buffers.keep(c.setups);
    }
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
    let target = Target {
        planes,
        width,
        height,
        // One bin for the whole target: the binning is not what is being counted.
        tiles_x: 1,
        tile_count: 1,
        cull: false,
        mirroring: transform.is_mirroring(),
        defer_backs: false,
    };
    let verts =
        vertex_stage(&Count, mesh, transform, clip_from_world, &target, None, &mut Buffers::default());
    let ctx = SetupContext { verts: verts.as_flattened(), target };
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batches_cover_every_triangle_in_order_and_a_short_tail_joins_the_last() {
        for (n, count) in [
            (0, 0),
            (1, 1),
            (BATCH, 1),
            (BATCH + 1, 1),
            (BATCH + TAIL, 1),
            (BATCH + TAIL + 1, 2),
            (2 * BATCH, 2),
            (2 * BATCH + 5, 2),
            (3 * BATCH - 1, 3),
        ] {
            let tris: Vec<[u32; 3]> = (0..n as u32).map(|i| [i, i, i]).collect();
            let got: Vec<&[[u32; 3]]> = batches(&tris).collect();
            assert_eq!((got.len(), batch_count(n)), (count, count), "{n} triangles");
            assert_eq!(got.concat(), tris, "{n} triangles, in order");
            for (i, b) in got.iter().enumerate() {
                let last = i + 1 == got.len();
                assert!(
                    b.len() == BATCH || (last && b.len() <= BATCH + TAIL),
                    "{n}: batch {i} of {}",
                    b.len()
                );
            }
        }
    }
}
