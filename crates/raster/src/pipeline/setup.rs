//! Triangle setup: trivial reject, culling, clipping, the fixed-point [`Edges`], the
//! shader's per-triangle stage, and the tiles each triangle touches.

use super::edges::{extent, pixel_box, Edges, ONE};
use super::order::{BACK, PENDING};
use super::vertex::{project, Projected, Vert};
use crate::clip::{clip_triangle, ClipPlanes, MAX_VERTICES};
use crate::framebuffer::TILE;
use crate::shading::Shader;
use crate::simd::{dispatch, Simd8, WithLanes, LANES};

/// A set-up triangle, with its face `F` and corner varyings `V` (those of a [`Shader`]:
/// [`Setup`]).
pub struct Triangle<F, V> {
    pub(super) edges: Edges,
    pub(super) z: [f32; 3],
    pub(super) inv_w: [f32; 3],
    pub(super) face: F,
    pub(super) vary: [V; 3],
}

/// A set-up triangle of shader `S`.
pub type Setup<S> = Triangle<<S as Shader>::Face, <S as Shader>::Varying>;

/// The render target and the draw's settings, as triangle setup needs them.
#[derive(Clone, Copy)]
pub(super) struct Target {
    pub(super) planes: ClipPlanes,
    pub(super) width: i32,
    pub(super) height: i32,
    pub(super) tiles_x: i32,
    pub(super) tile_count: usize,
    pub(super) cull: bool,
    pub(super) mirroring: bool,
    /// Leave the setup of back faces inside every clip plane to the tiles ([`Pending`]):
    /// for opaque draws, whose tiles take back faces last and skip most of them unseen.
    pub(super) defer_backs: bool,
}

/// What triangle setup reads: the vertex stage's output and the [`Target`].
pub(super) struct SetupContext<'a, V> {
    pub(super) verts: &'a [Vert<V>],
    pub(super) target: Target,
}

/// Set-up triangles of one chunk, each with the tiles its bounding box touches, in
/// submission order: what [`bin`] sorts into a [`Chunk`].
pub struct Unbinned<S: Shader> {
    pub(super) setups: Vec<Setup<S>>,
    /// Per set-up triangle: its submission order in the chunk (the index of the triangle it
    /// came from; the pieces of a clipped triangle share it).
    pub(super) orders: Vec<u32>,
    /// Back faces whose setup waits for the tiles, in submission order.
    pub(super) pending: Vec<Pending<S::Face>>,
    /// Runs of consecutive `pending` back faces, each binned as one.
    pub(super) runs: Vec<Run>,
    /// (tile, entry) pairs: a setup's index, or with [`PENDING`] a run's, flagged [`BACK`]
    /// for a back face.
    pub(super) pairs: Vec<(u32, u32)>,
    /// Triangles in the chunk (set up or not): the submission orders it spans.
    pub(super) triangles: u32,
}

/// A back face of an opaque draw whose setup waits for the tile: the tile takes back faces
/// last, after the front faces that hide nearly all of them, and sets up only those that a
/// coarse depth test cannot reject ([`Pending::set_up`]). A face that is never seen costs no
/// edge functions, no varyings and no face stage (a flat-shaded face's lighting), and in
/// setup not even its own bounding box: consecutive waiting back faces are gathered into a
/// [`Run`], binned and tested as one. A triangle that needs clipping is set up at once.
#[derive(Clone, Copy, Debug)]
pub struct Pending<F> {
    /// Its face where the shader batches the per-triangle stage ([`Shader::FACE_BATCHED`]),
    /// computed with the others' (made one at a time in the tile, a flat-shaded face's
    /// lighting cost more than the faces set up early); else `None`, and the face is made
    /// where the triangle is set up.
    pub(super) face: Option<F>,
    /// Its corners' indices in the vertex stage's output.
    pub(super) corners: [u32; 3],
    /// Its submission order in the chunk.
    pub(super) order: u32,
}

/// Consecutive waiting back faces (`len` of them from `first` in the chunk's [`Pending`]
/// list; consecutive in submission order too, with nothing set up between them), with a
/// bounding box and depth range that hold each of theirs: binned once, and skipped whole
/// where the tile's coarse test says the box is hidden at the range's least depth.
#[derive(Clone, Copy, Debug)]
pub struct Run {
    /// The pixel box of the corners' common extent (each face's own box lies in it).
    pub(super) bbox: [i32; 4],
    /// The least and the greatest of the corners' window depths.
    pub(super) z: [f32; 2],
    /// The first face's index in the pending list, and the faces' number.
    pub(super) first: u32,
    pub(super) len: u32,
}

/// The most back faces one [`Run`] gathers.
pub(super) const RUN_LEN: u32 = 8;
/// The widest and tallest a [`Run`]'s extent may grow, in fixed point: past that its box
/// covers so much that the coarse test would reject it less often than its faces.
const RUN_SPAN: i64 = 16 * ONE;

/// A [`Run`] being gathered: the corners' fixed-point extent and depth range so far.
struct OpenRun {
    extent: [i64; 4],
    z: [f32; 2],
    first: u32,
    len: u32,
}

impl<F: Copy> Pending<F> {
    /// Its pixel box and corner depths, as setup would have given them: `None` where it
    /// covers no pixel centre (or has no area), which setup would have dropped.
    #[inline(always)]
    pub(super) fn bounds<V>(&self, ctx: &SetupContext<V>) -> Option<([i32; 4], [f32; 3])> {
        let [a, b, c] = self.corners.map(|i| ctx.verts[i as usize].projected.get());
        let bbox = Edges::bounds([a.0, b.0, c.0], ctx.target.width, ctx.target.height)?;
        Some((bbox, [a.1, b.1, c.1]))
    }

    /// The set-up triangle, as setup would have made it (bit for bit: the same edge
    /// functions, varyings and face, through the same code); `None` where setup would have
    /// dropped it (which its bounds already rule out). Out of line, so that the tile loop
    /// stays as small as it was (all of it is scalar code: a batched face was made in setup).
    #[inline(never)]
    pub(super) fn set_up<S: Shader<Face = F>>(
        &self,
        shader: &S,
        ctx: &SetupContext<S::Vertex>,
    ) -> Option<Setup<S>> {
        let [a, b, c] = self.corners.map(|i| &ctx.verts[i as usize]);
        let pr = [a.projected.get(), b.projected.get(), c.projected.get()];
        let edges = Edges::new([pr[0].0, pr[1].0, pr[2].0], ctx.target.width, ctx.target.height)?;
        let corners = [&a.out, &b.out, &c.out];
        let vary = corners.map(|v| shader.varying(v, false));
        let face = match self.face {
            Some(face) => face,
            None => shader.face(corners, false),
        };
        Some(triangle(face, edges, pr, vary))
    }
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
pub(super) fn setup_triangles<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    tris: &[[u32; 3]],
) -> Unbinned<S> {
    setup_triangles_into(shader, ctx, tris, Vec::new())
}

/// [`setup_triangles`] into `setups` (emptied; its capacity reused, see
/// [`Buffers`](super::buffers::Buffers)).
pub(super) fn setup_triangles_into<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    tris: &[[u32; 3]],
    setups: Vec<Setup<S>>,
) -> Unbinned<S> {
    dispatch(SetupWork { shader, ctx, tris, setups })
}

/// [`setup_triangles_into`]'s work, for [`dispatch`]: scalar code (its lanes unused but for
/// the face batch's), compiled for the instruction set the pixel loops use, so that on AVX2
/// its arithmetic gets three-operand VEX forms and BMI's shifts (a flat draw of small
/// triangles 7–9% faster on one thread in the quietest runs: docs/performance.md, 24
/// December, 18:20). The same operations, so the same bits.
struct SetupWork<'a, S: Shader> {
    shader: &'a S,
    ctx: &'a SetupContext<'a, S::Vertex>,
    tris: &'a [[u32; 3]],
    setups: Vec<Setup<S>>,
}

impl<S: Shader> WithLanes for SetupWork<'_, S> {
    type Output = Unbinned<S>;
    #[inline(always)]
    fn run<W: Simd8>(self) -> Unbinned<S> {
        setup_body(self.shader, self.ctx, self.tris, self.setups)
    }
}

/// The body of [`setup_triangles_into`], inlined into each instruction set's function.
#[inline(always)]
fn setup_body<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    tris: &[[u32; 3]],
    mut setups: Vec<Setup<S>>,
) -> Unbinned<S> {
    setups.clear();
    setups.reserve(tris.len());
    // (tile, setup index) pairs, sorted by tile below.
    let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(tris.len() * 2);
    let mut orders: Vec<u32> = Vec::with_capacity(tris.len());
    // Trivial reject and culling: for a shader with batched faces first, which then gets
    // the faces of the triangles that are left, LANES at a time; for the others as each
    // triangle comes (its corners, just read, are then still in the first-level cache for
    // the rest of its setup).
    let mut kept: Vec<(u32, bool)> = Vec::new();
    let mut backs = tris.len();
    if S::FACE_BATCHED {
        kept.reserve(tris.len());
        backs = 0;
        for (k, tri) in tris.iter().enumerate() {
            if let Some(front) = kept_side(ctx, tri) {
                kept.push((k as u32, front));
                backs += usize::from(!front);
            }
        }
    }
    // Room for every waiting back face at once (counted where the culling came first, else
    // one per triangle): grown as it went, the list was copied over and over.
    let mut pending: Vec<Pending<S::Face>> =
        Vec::with_capacity(if ctx.target.defer_backs { backs } else { 0 });
    let mut runs: Vec<Run> = Vec::new();
    let mut open: Option<OpenRun> = None;
    let faces = if S::FACE_BATCHED { batched_faces(shader, ctx, tris, &kept) } else { Vec::new() };
    for n in 0..if S::FACE_BATCHED { kept.len() } else { tris.len() } {
        let (k, front) = if S::FACE_BATCHED {
            kept[n]
        } else {
            match kept_side(ctx, &tris[n]) {
                Some(front) => (n as u32, front),
                None => continue,
            }
        };
        let tri = &tris[k as usize];
        let [a, b, c] = tri.map(|i| &ctx.verts[i as usize]);
        let codes = [a.code, b.code, c.code];
        if ctx.target.defer_backs && !front && codes[0] | codes[1] | codes[2] == 0 {
            // A back face inside every clip plane waits for its tiles (`Pending`), in a run.
            let pr = [a.projected.get(), b.projected.get(), c.projected.get()];
            let e = extent([pr[0].0, pr[1].0, pr[2].0]);
            let z = [pr[0].1.min(pr[1].1).min(pr[2].1), pr[0].1.max(pr[1].1).max(pr[2].1)];
            let face = if S::FACE_BATCHED { Some(faces[n]) } else { None };
            match &mut open {
                Some(o) if o.len < RUN_LEN && grows_within(o.extent, e) => {
                    o.extent = [
                        o.extent[0].min(e[0]),
                        o.extent[1].min(e[1]),
                        o.extent[2].max(e[2]),
                        o.extent[3].max(e[3]),
                    ];
                    o.z = [o.z[0].min(z[0]), o.z[1].max(z[1])];
                    o.len += 1;
                }
                _ => {
                    close_run(ctx, &mut pairs, &mut runs, &mut pending, open.take());
                    open = Some(OpenRun { extent: e, z, first: pending.len() as u32, len: 1 });
                }
            }
            pending.push(Pending { face, corners: *tri, order: k });
            continue;
        }
        // (A run holds consecutive faces only: a blended pass merges its entries with the
        // others' by the first one's submission order.)
        close_run(ctx, &mut pairs, &mut runs, &mut pending, open.take());
        let clip = [a.clip, b.clip, c.clip];
        let corners = [&a.out, &b.out, &c.out];
        let mut face: Option<S::Face> = if S::FACE_BATCHED { Some(faces[n]) } else { None };
        let mut out = Emit { setups: &mut setups, pairs: &mut pairs, orders: &mut orders, order: k };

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
    close_run(ctx, &mut pairs, &mut runs, &mut pending, open.take());
    Unbinned { setups, orders, pending, runs, pairs, triangles: tris.len() as u32 }
}

/// Whether a run's extent `run`, joined with a face's `e`, stays within [`RUN_SPAN`] each way.
#[inline(always)]
fn grows_within(run: [i64; 4], e: [i64; 4]) -> bool {
    run[2].max(e[2]) - run[0].min(e[0]) <= RUN_SPAN && run[3].max(e[3]) - run[1].min(e[1]) <= RUN_SPAN
}

/// Bins the gathered run `open` (if any) as one entry; a run whose extent holds no pixel
/// centre is dropped, with its faces.
#[inline(always)]
fn close_run<V, F>(
    ctx: &SetupContext<V>,
    pairs: &mut Vec<(u32, u32)>,
    runs: &mut Vec<Run>,
    pending: &mut Vec<Pending<F>>,
    open: Option<OpenRun>,
) {
    let Some(o) = open else {
        return;
    };
    let Some(bbox) = pixel_box(o.extent, ctx.target.width, ctx.target.height) else {
        pending.truncate(o.first as usize);
        return;
    };
    bin_box(ctx, pairs, bbox, runs.len() as u32 | PENDING | BACK);
    runs.push(Run { bbox, z: o.z, first: o.first, len: o.len });
}

/// Bins `entry` into every tile the pixel box `bbox` touches.
#[inline(always)]
fn bin_box<V>(ctx: &SetupContext<V>, pairs: &mut Vec<(u32, u32)>, bbox: [i32; 4], entry: u32) {
    let [x0, y0, x1, y1] = bbox;
    if ctx.target.tile_count == 1 {
        pairs.push((0, entry));
    } else {
        for ty in y0 / TILE..=y1 / TILE {
            for tx in x0 / TILE..=x1 / TILE {
                pairs.push(((ty * ctx.target.tiles_x + tx) as u32, entry));
            }
        }
    }
}

/// A set-up triangle from its edge functions, projected corners and varyings (in the
/// corners' order; reordered here as the edges were).
#[inline(always)]
fn triangle<F, V>(face: F, edges: Edges, pr: [Projected; 3], mut vary: [V; 3]) -> Triangle<F, V> {
    let mut z = [pr[0].1, pr[1].1, pr[2].1];
    let mut inv_w = [pr[0].2, pr[1].2, pr[2].2];
    if edges.swapped {
        vary.swap(1, 2);
        z.swap(1, 2);
        inv_w.swap(1, 2);
    }
    Triangle { edges, z, inv_w, face, vary }
}

/// Whether triangle `tri` is drawn at all (not entirely outside one clip plane, not
/// degenerate, not culled), and if so whether the camera sees its front.
#[inline]
pub(super) fn kept_side<V>(ctx: &SetupContext<V>, tri: &[u32; 3]) -> Option<bool> {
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
/// [`LANES`] (a short last group repeats its last triangle), on the lanes of the instruction
/// set the pixel loops use ([`dispatch`]).
pub(super) fn batched_faces<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    tris: &[[u32; 3]],
    kept: &[(u32, bool)],
) -> Vec<S::Face> {
    dispatch(BatchedFaces { shader, ctx, tris, kept })
}

/// [`batched_faces`]' work, for [`dispatch`].
struct BatchedFaces<'a, S: Shader> {
    shader: &'a S,
    ctx: &'a SetupContext<'a, S::Vertex>,
    tris: &'a [[u32; 3]],
    kept: &'a [(u32, bool)],
}

impl<S: Shader> WithLanes for BatchedFaces<'_, S> {
    type Output = Vec<S::Face>;
    #[inline(always)]
    fn run<W: Simd8>(self) -> Vec<S::Face> {
        let BatchedFaces { shader, ctx, tris, kept } = self;
        let mut faces = Vec::with_capacity(kept.len());
        for group in kept.chunks(LANES) {
            let at = |j: usize| group[j.min(group.len() - 1)];
            let corners = std::array::from_fn(|j| tris[at(j).0 as usize].map(|i| &ctx.verts[i as usize].out));
            let out = shader.faces::<W>(corners, std::array::from_fn(|j| at(j).1));
            faces.extend_from_slice(&out[..group.len()]);
        }
        faces
    }
}

/// Where [`setup_triangles`] puts set-up triangles and their tile bins.
pub(super) struct Emit<'a, S: Shader> {
    pub(super) setups: &'a mut Vec<Setup<S>>,
    pub(super) pairs: &'a mut Vec<(u32, u32)>,
    pub(super) orders: &'a mut Vec<u32>,
    /// The submission order of the triangle being set up.
    pub(super) order: u32,
}

impl<S: Shader> Emit<'_, S> {
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn push(
        &mut self,
        shader: &S,
        ctx: &SetupContext<S::Vertex>,
        face: &mut Option<S::Face>,
        corners: [&S::Vertex; 3],
        front: bool,
        edges: Edges,
        pr: [Projected; 3],
        vary: [S::Varying; 3],
    ) {
        let face = *face.get_or_insert_with(|| shader.face(corners, front));
        // The bin entry: the index, flagged where the camera sees the triangle's back (an
        // opaque draw's tile takes those last: `order`).
        let index = self.setups.len() as u32 | if front { 0 } else { BACK };
        bin_box(ctx, self.pairs, edges.bbox, index);
        self.setups.push(triangle(face, edges, pr, vary));
        self.orders.push(self.order);
    }
}
