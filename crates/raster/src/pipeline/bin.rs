//! Binning: each chunk's set-up triangles sorted into per-tile lists: per tile the triangles
//! whose front the camera sees, then those whose back it sees, each in submission order.

use super::order::{Pass, BACK, INDEX, PENDING};
use super::setup::{setup_triangles, setup_triangles_into, Pending, Run, Setup, SetupContext, Unbinned};
use crate::shading::Shader;

/// One chunk's set-up triangles and, per tile, which of them touch it: tile `t`'s bin is
/// `items[offsets[t]..offsets[t + 1]]`, its front faces first (up to `backs[t]`), then its
/// back faces, each in submission order. An entry is the triangle's index in `setups`, or
/// with [`PENDING`] set a [`Run`]'s in `runs` (of faces in `pending`), with [`BACK`] set on
/// a back face.
pub struct Chunk<S: Shader> {
    pub(super) setups: Vec<Setup<S>>,
    /// The submission order in the chunk of each of `setups`.
    pub(super) orders: Vec<u32>,
    /// The back faces whose setup waits for the tiles.
    pub(super) pending: Vec<Pending<S::Face>>,
    /// Runs of consecutive `pending` faces, each binned as one.
    pub(super) runs: Vec<Run>,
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

    /// How many runs the waiting back faces were gathered into (each binned as one).
    pub fn runs_len(&self) -> usize {
        self.runs.len()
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

    /// The triangles of tile `tile` that `pass` draws, in submission order.
    #[inline(always)]
    pub(super) fn triangles(&self, tile: usize, pass: Pass) -> Triangles<'_, S> {
        let (start, split, end) =
            (self.offsets[tile] as usize, self.backs[tile] as usize, self.offsets[tile + 1] as usize);
        let (fronts, backs) = (&self.items[start..split], &self.items[split..end]);
        let entries = match pass {
            Pass::All => Entries {
                fronts,
                backs,
                merge: Some(Orders { orders: &self.orders, runs: &self.runs, pending: &self.pending }),
            },
            Pass::Front => Entries { fronts, backs: &[], merge: None },
            Pass::Back => Entries { fronts: backs, backs: &[], merge: None },
        };
        Triangles { chunk: self, entries, members: 0..0 }
    }

    /// The set-up triangle `t`: the chunk's record, or a waiting back face set up now, into
    /// `slot`; `None` where setup drops it.
    #[inline(always)]
    pub(super) fn triangle<'a>(
        &'a self,
        t: Item,
        shader: &S,
        ctx: &SetupContext<S::Vertex>,
        slot: &'a mut Option<Setup<S>>,
    ) -> Option<&'a Setup<S>> {
        match t {
            Item::SetUp(i) => Some(&self.setups[i as usize]),
            Item::Waiting(i) => Some(slot.insert(self.pending[i as usize].set_up(shader, ctx)?)),
        }
    }

    /// The submission order in the chunk of triangle `t`.
    #[inline(always)]
    pub(super) fn order(&self, t: Item) -> u32 {
        match t {
            Item::SetUp(i) => self.orders[i as usize],
            Item::Waiting(i) => self.pending[i as usize].order,
        }
    }
}

/// A triangle of a chunk's bins: a set-up one (its index in the chunk's setups), or a back
/// face waiting for its tile (its index in the chunk's pending faces).
#[derive(Clone, Copy, Debug)]
pub(super) enum Item {
    SetUp(u32),
    Waiting(u32),
}

/// A tile's triangles in submission order, from its bin entries: runs of waiting back faces
/// taken face by face, unless the caller's test skips the run whole.
pub(super) struct Triangles<'a, S: Shader> {
    chunk: &'a Chunk<S>,
    entries: Entries<'a, S::Face>,
    /// The faces of the run being taken that are still to come.
    members: std::ops::Range<u32>,
}

impl<S: Shader> Triangles<'_, S> {
    /// The next triangle, with its pixel box and corner depths (what the coarse depth test
    /// needs); a run is skipped whole where `skip_run(its box, [least, greatest, greatest]
    /// depth)` says so, and a waiting face with no pixel centre is left out (setup would have
    /// dropped it).
    #[inline(always)]
    pub(super) fn next(
        &mut self,
        ctx: &SetupContext<S::Vertex>,
        mut skip_run: impl FnMut([i32; 4], [f32; 3]) -> bool,
    ) -> Option<(Item, [i32; 4], [f32; 3])> {
        let chunk = self.chunk;
        loop {
            if let Some(m) = self.members.next() {
                let Some((bbox, z)) = chunk.pending[m as usize].bounds(ctx) else {
                    continue;
                };
                return Some((Item::Waiting(m), bbox, z));
            }
            let entry = self.entries.next()?;
            let i = entry & INDEX;
            if entry & PENDING == 0 {
                // The record a few entries on is loaded while this one is drawn: a tile
                // reads its triangles' records in order, but sparsely, from chunks of
                // hundreds of kilobytes, so each would otherwise be a wait on memory.
                if let Some(&ahead) = self.entries.fronts.get(AHEAD - 1) {
                    if ahead & PENDING == 0 {
                        if let Some(s) = chunk.setups.get((ahead & INDEX) as usize) {
                            prefetch(s);
                        }
                    }
                }
                let s = &chunk.setups[i as usize];
                return Some((Item::SetUp(i), s.edges.bbox, s.z));
            }
            let run = &chunk.runs[i as usize];
            if !skip_run(run.bbox, [run.z[0], run.z[1], run.z[1]]) {
                self.members = run.first..run.first + run.len;
            }
        }
    }
}

/// How many entries ahead [`Triangles::next`] asks for a set-up triangle's record.
const AHEAD: usize = 2;

/// Asks the CPU to start loading `*r` into its caches: a hint, with no other effect.
#[inline(always)]
fn prefetch<T>(r: &T) {
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    // SAFETY: a prefetch neither reads into the program nor faults; each address is inside
    // `*r`, from a reference.
    unsafe {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let p = (r as *const T).cast::<i8>();
        // Every 64-byte line the record touches: one address in each, and its last byte.
        let size = std::mem::size_of::<T>();
        for line in (0..size).step_by(64) {
            _mm_prefetch::<_MM_HINT_T0>(p.add(line));
        }
        if size > 1 {
            _mm_prefetch::<_MM_HINT_T0>(p.add(size - 1));
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = r;
}

/// What a blended pass's merge reads to order a tile's entries: the set-up triangles'
/// submission orders, and the runs and their faces.
struct Orders<'a, F> {
    orders: &'a [u32],
    runs: &'a [Run],
    pending: &'a [Pending<F>],
}

impl<F> Orders<'_, F> {
    /// The submission order of entry `entry`'s triangle (a run's: its first face's).
    #[inline(always)]
    fn of(&self, entry: u32) -> u32 {
        let i = (entry & INDEX) as usize;
        if entry & PENDING != 0 {
            self.pending[self.runs[i].first as usize].order
        } else {
            self.orders[i]
        }
    }
}

/// A tile's bin entries in submission order: one run of them, or the front and back faces
/// merged by submission order (a run of waiting faces, consecutive in it, by its first's).
struct Entries<'a, F> {
    fronts: &'a [u32],
    backs: &'a [u32],
    merge: Option<Orders<'a, F>>,
}

impl<F> Iterator for Entries<'_, F> {
    type Item = u32;
    #[inline(always)]
    fn next(&mut self) -> Option<u32> {
        let take_back = match (self.fronts.first(), self.backs.first()) {
            (Some(&f), Some(&b)) => match &self.merge {
                // A triangle is one side or the other, so the two orders differ.
                Some(orders) => orders.of(b) < orders.of(f),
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
    let Unbinned { setups, orders, pending, runs, pairs, triangles } = u;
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
    Chunk { setups, orders, pending, runs, triangles, offsets, backs, items }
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
