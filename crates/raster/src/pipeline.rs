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
use crate::shading::Shader;
use glam::{Mat4, Vec4};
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

/// One chunk's set-up triangles and, per tile, which of them touch it.
pub struct Chunk<S: Shader> {
    setups: Vec<Setup<S>>,
    bins: Vec<Vec<u32>>,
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
    let mesh = p.mesh;
    let t = p.transform;
    let clip_from_world = p.clip_from_world;
    let normals = mesh.normals.as_deref();
    let mut verts: Vec<(Vec4, S::Vertex)> = Vec::with_capacity(mesh.positions.len());
    mesh.positions
        .par_iter()
        .enumerate()
        .map(|(i, &pos)| {
            let world = t.point(pos);
            let normal = normals.map_or(glam::Vec3::ZERO, |n| t.normal(n[i]).normalize_or_zero());
            (clip_from_world * world.extend(1.0), shader.vertex(world, normal))
        })
        .collect_into_vec(&mut verts);

    let (w, h) = (fb.width, fb.height);
    let planes = ClipPlanes::new(2.0 * GUARD_PIXELS / w as f32, 2.0 * GUARD_PIXELS / h as f32);
    let ctx = SetupContext {
        verts: &verts,
        planes,
        width: w,
        height: h,
        tiles_x: fb.tiles_x,
        tile_count: fb.tiles.len(),
        cull: p.cull_back_faces,
        mirroring: t.is_mirroring(),
    };
    for batch in mesh.indices.chunks(BATCH) {
        let chunks: Vec<Chunk<S>> =
            batch.par_chunks(CHUNK).map(|tris| setup_chunk(shader, &ctx, tris)).collect();
        fb.tiles.par_iter_mut().enumerate().for_each(|(index, tile)| {
            raster_tile(shader, tile, index, &chunks, p.opacity);
            progress.tick();
        });
    }
    if mesh.indices.is_empty() {
        for _ in 0..fb.tiles.len() {
            progress.tick();
        }
    }
}

struct SetupContext<'a, V> {
    verts: &'a [(Vec4, V)],
    planes: ClipPlanes,
    width: i32,
    height: i32,
    tiles_x: i32,
    tile_count: usize,
    cull: bool,
    mirroring: bool,
}

/// Screen position (fixed point), depth and 1/w of a clip-space vertex with w > 0.
#[inline]
fn project(v: Vec4, width: i32, height: i32) -> ([i64; 2], f32, f32) {
    let inv_w = 1.0 / v.w;
    let x = (v.x * inv_w * 0.5 + 0.5) * width as f32;
    let y = (0.5 - v.y * inv_w * 0.5) * height as f32;
    let z = v.z * inv_w * 0.5 + 0.5;
    ([to_fixed(x), to_fixed(y)], z, inv_w)
}

fn setup_chunk<S: Shader>(shader: &S, ctx: &SetupContext<S::Vertex>, tris: &[[u32; 3]]) -> Chunk<S> {
    let mut chunk = Chunk { setups: Vec::with_capacity(tris.len()), bins: vec![Vec::new(); ctx.tile_count] };
    for tri in tris {
        let [a, b, c] = tri.map(|i| &ctx.verts[i as usize]);
        let clip = [a.0, b.0, c.0];
        let codes = clip.map(|v| ctx.planes.outcode(v));
        if codes[0] & codes[1] & codes[2] != 0 {
            continue;
        }
        // Orientation of the projected triangle from homogeneous coordinates: valid even
        // for corners behind the eye. Positive is counter-clockwise on screen.
        let h = clip.map(|v| glam::Vec3::new(v.x, v.y, v.w));
        let det = h[0].dot(h[1].cross(h[2]));
        if det == 0.0 || !det.is_finite() {
            continue;
        }
        let front = (det > 0.0) != ctx.mirroring;
        if ctx.cull && !front {
            continue;
        }
        let corners = [&a.1, &b.1, &c.1];
        let vary = corners.map(|v| shader.varying(v, front));
        let mut face: Option<S::Face> = None;

        if codes[0] | codes[1] | codes[2] == 0 {
            let pr = clip.map(|v| project(v, ctx.width, ctx.height));
            emit(shader, ctx, &mut chunk, &mut face, corners, front, [pr[0], pr[1], pr[2]], vary);
        } else {
            let poly = clip_triangle(&ctx.planes, clip, codes);
            if poly.len < 3 {
                continue;
            }
            let mut pr = [([0i64; 2], 0.0f32, 0.0f32); MAX_VERTICES];
            let mut pv = [vary[0]; MAX_VERTICES];
            for i in 0..poly.len {
                pr[i] = project(poly.pos[i], ctx.width, ctx.height);
                pv[i] = S::blend(&vary, poly.weights[i]);
            }
            for i in 1..poly.len - 1 {
                emit(
                    shader,
                    ctx,
                    &mut chunk,
                    &mut face,
                    corners,
                    front,
                    [pr[0], pr[i], pr[i + 1]],
                    [pv[0], pv[i], pv[i + 1]],
                );
            }
        }
    }
    chunk
}

#[allow(clippy::too_many_arguments)]
#[inline]
fn emit<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    chunk: &mut Chunk<S>,
    face: &mut Option<S::Face>,
    corners: [&S::Vertex; 3],
    front: bool,
    pr: [([i64; 2], f32, f32); 3],
    mut vary: [S::Varying; 3],
) {
    let Some(edges) = Edges::new([pr[0].0, pr[1].0, pr[2].0], ctx.width, ctx.height) else {
        return;
    };
    let face = *face.get_or_insert_with(|| shader.face(corners, front));
    let mut z = [pr[0].1, pr[1].1, pr[2].1];
    let mut inv_w = [pr[0].2, pr[1].2, pr[2].2];
    if edges.swapped {
        vary.swap(1, 2);
        z.swap(1, 2);
        inv_w.swap(1, 2);
    }
    let index = chunk.setups.len() as u32;
    let [x0, y0, x1, y1] = edges.bbox;
    if ctx.tile_count == 1 {
        chunk.bins[0].push(index);
    } else {
        for ty in y0 / TILE..=y1 / TILE {
            for tx in x0 / TILE..=x1 / TILE {
                chunk.bins[(ty * ctx.tiles_x + tx) as usize].push(index);
            }
        }
    }
    chunk.setups.push(Setup { edges, z, inv_w, face, vary });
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
                f(x, y, [ev[0] as f32 * e.inv_area2, ev[1] as f32 * e.inv_area2, ev[2] as f32 * e.inv_area2]);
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

/// Rasterizes every binned triangle that touches `tile`, in submission order.
fn raster_tile<S: Shader>(shader: &S, tile: &mut Tile, index: usize, chunks: &[Chunk<S>], opacity: f32) {
    let blend = opacity < 1.0;
    let rect = [tile.x0, tile.y0, tile.x0 + tile.width - 1, tile.y0 + tile.height - 1];
    let (tx0, ty0, tw) = (tile.x0, tile.y0, tile.width);
    let (depth, color) = (&mut tile.depth, &mut tile.color);
    for chunk in chunks {
        for &i in &chunk.bins[index] {
            let s = &chunk.setups[i as usize];
            for_each_covered(&s.edges, rect, |x, y, l| {
                let idx = ((y - ty0) * tw + (x - tx0)) as usize;
                let z = l[0] * s.z[0] + l[1] * s.z[1] + l[2] * s.z[2];
                if z < depth[idx] {
                    // Perspective correction: weights ∝ l_i / w_i.
                    let q = [l[0] * s.inv_w[0], l[1] * s.inv_w[1], l[2] * s.inv_w[2]];
                    let inv_sum = 1.0 / (q[0] + q[1] + q[2]);
                    let b = [q[0] * inv_sum, q[1] * inv_sum, q[2] * inv_sum];
                    let c = shader.fragment(&s.face, &s.vary, b);
                    if blend {
                        color[idx] = c * opacity + color[idx] * (1.0 - opacity);
                    } else {
                        depth[idx] = z;
                        color[idx] = c;
                    }
                }
            });
        }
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
            illume_lighting::Rgb::BLACK
        }
    }
    let verts: Vec<(Vec4, ())> =
        mesh.positions.iter().map(|&p| (clip_from_world * transform.point(p).extend(1.0), ())).collect();
    let ctx = SetupContext {
        verts: &verts,
        planes: ClipPlanes::new(2.0 * GUARD_PIXELS / width as f32, 2.0 * GUARD_PIXELS / height as f32),
        width,
        height,
        // One bin for the whole target: the binning is not what is being counted.
        tiles_x: 1,
        tile_count: 1,
        cull: false,
        mirroring: transform.is_mirroring(),
    };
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
