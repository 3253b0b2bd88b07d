//! Binning: each chunk's set-up triangles sorted into per-tile lists: per tile the triangles
//! whose front the camera sees, then those whose back it sees, each in submission order.

use super::order::{Pass, BACK, INDEX, PENDING};
use super::setup::{setup_triangles, setup_triangles_into, Pending, Setup, SetupContext, Unbinned};
use crate::shading::Shader;

/// One chunk's set-up triangles and, per tile, which of them touch it: tile `t`'s bin is
/// `items[offsets[t]..offsets[t + 1]]`, its front faces first (up to `backs[t]`), then its
/// back faces, each in submission order. An entry is the triangle's index in `setups`, or
/// with [`PENDING`] set in `pending`, with [`BACK`] set on a back face.
pub struct Chunk<S: Shader> {
    pub(super) setups: Vec<Setup<S>>,
    /// The submission order in the chunk of each of `setups`.
    pub(super) orders: Vec<u32>,
    /// The back faces whose setup waits for the tiles.
    pub(super) pending: Vec<Pending<S::Face>>,
    /// The submission orders the chunk spans (its triangles).
    pub(super) triangles: u32,
    pub(super) offsets: Vec<u32>,
    pub(super) backs: Vec<u32>,
    pub(super) items: Vec<u32>,
}

impl<S: Shader> Chunk<S> {
    /// How many triangles (and pieces of clipped ones) were set up before the tiles.
    pub fn set_up_len(&self) -> usize {
        self.setups.len()
    }

    /// How many back faces wait for their tiles to be set up (an opaque draw's).
    pub fn pending_len(&self) -> usize {
        self.pending.len()
    }

    /// Whether anything touches tile `tile`.
    #[inline]
    pub(super) fn touches(&self, tile: usize) -> bool {
        self.offsets[tile] != self.offsets[tile + 1]
    }

    /// Whether a back face touches tile `tile`.
    #[inline]
    pub(super) fn has_backs(&self, tile: usize) -> bool {
        self.backs[tile] != self.offsets[tile + 1]
    }

    /// The entries of tile `tile` that `pass` draws, in submission order.
    #[inline(always)]
    pub(super) fn entries(&self, tile: usize, pass: Pass) -> Entries<'_, S::Face> {
        let (start, split, end) =
            (self.offsets[tile] as usize, self.backs[tile] as usize, self.offsets[tile + 1] as usize);
        let (fronts, backs) = (&self.items[start..split], &self.items[split..end]);
        match pass {
            Pass::All => Entries { fronts, backs, merge: Some((&self.orders, &self.pending)) },
            Pass::Front => Entries { fronts, backs: &[], merge: None },
            Pass::Back => Entries { fronts: backs, backs: &[], merge: None },
        }
    }

    /// The pixel box and corner depths of bin entry `entry`'s triangle (what the coarse
    /// depth test needs), set up or not.
    #[inline(always)]
    pub(super) fn bounds(&self, entry: u32) -> ([i32; 4], [f32; 3]) {
        let i = (entry & INDEX) as usize;
        if entry & PENDING != 0 {
            (self.pending[i].bbox, self.pending[i].z)
        } else {
            (self.setups[i].edges.bbox, self.setups[i].z)
        }
    }

    /// The set-up triangle of bin entry `entry`: the chunk's record, or a waiting back face
    /// set up now, into `slot`; `None` where setup drops it.
    #[inline(always)]
    pub(super) fn triangle<'a>(
        &'a self,
        entry: u32,
        shader: &S,
        ctx: &SetupContext<S::Vertex>,
        slot: &'a mut Option<Setup<S>>,
    ) -> Option<&'a Setup<S>> {
        let i = (entry & INDEX) as usize;
        if entry & PENDING == 0 {
            return Some(&self.setups[i]);
        }
        Some(slot.insert(self.pending[i].set_up(shader, ctx)?))
    }

    /// The submission order in the chunk of the triangle of bin entry `entry`.
    #[inline(always)]
    pub(super) fn order(&self, entry: u32) -> u32 {
        order_of(&self.orders, &self.pending, entry)
    }
}

#[inline(always)]
fn order_of<F>(orders: &[u32], pending: &[Pending<F>], entry: u32) -> u32 {
    let i = (entry & INDEX) as usize;
    if entry & PENDING != 0 {
        pending[i].order
    } else {
        orders[i]
    }
}

/// A tile's bin entries in submission order: one run of them, or the front and back faces
/// merged by submission order (read from the chunk's orders and pending back faces).
pub(super) struct Entries<'a, F> {
    fronts: &'a [u32],
    backs: &'a [u32],
    merge: Option<(&'a [u32], &'a [Pending<F>])>,
}

impl<F> Iterator for Entries<'_, F> {
    type Item = u32;
    #[inline(always)]
    fn next(&mut self) -> Option<u32> {
        let take_back = match (self.fronts.first(), self.backs.first()) {
            (Some(&f), Some(&b)) => match self.merge {
                // A triangle is one side or the other, so the two orders differ.
                Some((orders, pending)) => order_of(orders, pending, b) < order_of(orders, pending, f),
                None => false,
            },
            (Some(_), None) => false,
            (None, Some(_)) => true,
            (None, None) => return None,
        };
        let run = if take_back { &mut self.backs } else { &mut self.fronts };
        let (&first, rest) = run.split_first()?;
        *run = rest;
        Some(first)
    }
}

/// Binning: a counting sort of the chunk's (tile, triangle) pairs by tile, and within each
/// tile by side; stable, so each side keeps submission order.
pub(super) fn bin<S: Shader>(tile_count: usize, u: Unbinned<S>) -> Chunk<S> {
    let Unbinned { setups, orders, pending, pairs, triangles } = u;
    let mut offsets = vec![0u32; tile_count + 1];
    let mut fronts = vec![0u32; tile_count];
    for &(t, i) in &pairs {
        offsets[t as usize + 1] += 1;
        fronts[t as usize] += u32::from(i & BACK == 0);
    }
    for i in 0..tile_count {
        offsets[i + 1] += offsets[i];
    }
    let backs: Vec<u32> = (0..tile_count).map(|t| offsets[t] + fronts[t]).collect();
    let mut items = vec![0u32; pairs.len()];
    // Per tile: the next front face's place, and the next back face's.
    let mut front_at: Vec<u32> = offsets[..tile_count].to_vec();
    let mut back_at = backs.clone();
    for &(t, i) in &pairs {
        let c = if i & BACK == 0 { &mut front_at[t as usize] } else { &mut back_at[t as usize] };
        items[*c as usize] = i;
        *c += 1;
    }
    Chunk { setups, orders, pending, triangles, offsets, backs, items }
}
/// Setup and binning of one chunk of triangles.
pub(super) fn setup_chunk<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    tris: &[[u32; 3]],
) -> Chunk<S> {
    bin(ctx.target.tile_count, setup_triangles(shader, ctx, tris))
}

/// [`setup_chunk`] with the set-up triangles in `setups` (its capacity reused).
pub(super) fn setup_chunk_into<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    tris: &[[u32; 3]],
    setups: Vec<Setup<S>>,
) -> Chunk<S> {
    bin(ctx.target.tile_count, setup_triangles_into(shader, ctx, tris, setups))
}
