//! Triangle setup: trivial reject, culling, clipping, the fixed-point [`Edges`], the
//! shader's per-triangle stage, and the tiles each triangle touches.

use super::edges::Edges;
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
    /// Back faces whose setup waits for the tiles.
    pub(super) pending: Vec<Pending<S::Face>>,
    /// (tile, entry) pairs: a setup's index, or with [`PENDING`] a pending one's, flagged
    /// [`BACK`] for a back face.
    pub(super) pairs: Vec<(u32, u32)>,
    /// Triangles in the chunk (set up or not): the submission orders it spans.
    pub(super) triangles: u32,
}

/// A back face of an opaque draw whose setup waits for the tile: the tile takes back faces
/// last, after the front faces that hide nearly all of them, and sets up only those that a
/// coarse depth test cannot reject ([`Pending::set_up`]). What binning and that test need
/// of it is kept here, in a quarter of a set-up triangle's bytes, and a face that is never
/// seen costs no edge functions, no varyings and no face stage (a flat-shaded face's
/// lighting). A triangle that needs clipping is set up at once, as before.
#[derive(Clone, Copy, Debug)]
pub struct Pending<F> {
    /// Its face where the shader batches the per-triangle stage ([`Shader::FACE_BATCHED`]),
    /// computed with the others' (made one at a time in the tile, a flat-shaded face's
    /// lighting cost more than the faces set up early); else `None`, and the face is made
    /// where the triangle is set up.
    pub(super) face: Option<F>,
    /// Its corners' indices in the vertex stage's output.
    pub(super) corners: [u32; 3],
    /// Its pixel bounding box, as [`Edges::bounds`] gives it.
    pub(super) bbox: [i32; 4],
    /// Its corners' window depths (in the corners' order; only their least and greatest
    /// matter to the coarse test).
    pub(super) z: [f32; 3],
    /// Its submission order in the chunk.
    pub(super) order: u32,
}

impl<F: Copy> Pending<F> {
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
    mut setups: Vec<Setup<S>>,
) -> Unbinned<S> {
    setups.clear();
    setups.reserve(tris.len());
    // (tile, setup index) pairs, sorted by tile below.
    let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(tris.len() * 2);
    let mut orders: Vec<u32> = Vec::with_capacity(tris.len());
    // Trivial reject and culling first; a shader with batched faces then gets the faces of
    // the triangles that are left, LANES at a time.
    let mut kept: Vec<(u32, bool)> = Vec::with_capacity(tris.len());
    let mut backs = 0;
    for (k, tri) in tris.iter().enumerate() {
        if let Some(front) = kept_side(ctx, tri) {
            kept.push((k as u32, front));
            backs += usize::from(!front);
        }
    }
    // (Room for every back face at once: grown as it went, the vector's copies cost a
    // tenth of the setup of an opaque draw's back faces.)
    let mut pending: Vec<Pending<S::Face>> =
        Vec::with_capacity(if ctx.target.defer_backs { backs } else { 0 });
    let faces = if S::FACE_BATCHED { batched_faces(shader, ctx, tris, &kept) } else { Vec::new() };
    for (n, &(k, front)) in kept.iter().enumerate() {
        let tri = &tris[k as usize];
        let [a, b, c] = tri.map(|i| &ctx.verts[i as usize]);
        let codes = [a.code, b.code, c.code];
        if ctx.target.defer_backs && !front && codes[0] | codes[1] | codes[2] == 0 {
            // A back face inside every clip plane waits for its tiles (`Pending`).
            let pr = [a.projected.get(), b.projected.get(), c.projected.get()];
            let Some(bbox) = Edges::bounds([pr[0].0, pr[1].0, pr[2].0], ctx.target.width, ctx.target.height)
            else {
                continue;
            };
            let face = if S::FACE_BATCHED { Some(faces[n]) } else { None };
            bin_box(ctx, &mut pairs, bbox, pending.len() as u32 | PENDING | BACK);
            pending.push(Pending { face, corners: *tri, bbox, z: [pr[0].1, pr[1].1, pr[2].1], order: k });
            continue;
        }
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
    Unbinned { setups, orders, pending, pairs, triangles: tris.len() as u32 }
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
