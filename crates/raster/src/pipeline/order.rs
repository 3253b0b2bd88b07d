//! An opaque draw's tile in two passes: the triangles whose front the camera sees first,
//! then those whose back it sees, most of which the first pass has hidden. A mesh drawn
//! double-sided (as GL draws it unless told to cull) sends both sides of every surface, and
//! where the back faces come first in submission order they pass the depth test, are shaded
//! and are drawn over; drawn after the front faces, nearly all of them fail it, and a
//! coarse test rejects most of those before any of their pixels: each 8 × 8 block of the tile
//! keeps an upper bound of its depths ([`Order::hidden`]).
//!
//! **The image is that of one pass in submission order, bit for bit.** With the strict test
//! `z < depth`, one pass in submission order leaves at each sample the fragment of least
//! depth, and of those at that depth the first submitted: the least (depth, submission
//! order). Any order of drawing leaves the same fragment if a fragment that ties the one
//! in place also wins where it was submitted first. Within a pass triangles are drawn in
//! submission order, so only a second-pass fragment that ties a first-pass one needs the
//! rule: each sample remembers whether a first-pass triangle wrote it (until a second-pass
//! one does), and a tie with one goes to the earlier ([`Order::ties_won`]). Which triangle
//! that was is looked up only then (a tie is rare): the first front face in submission
//! order that covers the sample at its depth, which is the one the strict test let write it.
//! Which triangles go first does not matter to the image, only to the speed.

use super::tile::PLANE;
use crate::framebuffer::TILE;
use std::cmp::Ordering;

/// The flag of a bin entry (a set-up triangle's index) whose triangle shows the camera its back.
pub(super) const BACK: u32 = 1 << 31;
/// The flag of a bin entry that is the index of a [`Pending`](super::setup::Pending) back
/// face (set up in the tile, where it is not hidden), not of a set-up triangle.
pub(super) const PENDING: u32 = 1 << 30;
/// The index in a bin entry: the entry without its flags.
pub(super) const INDEX: u32 = PENDING - 1;

/// Which triangles of a tile's bins a pass draws.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Pass {
    /// Every triangle, in submission order: a blended draw's one pass.
    All,
    /// The first pass of an opaque draw: the triangles whose front the camera sees.
    Front,
    /// The second: those whose back it sees.
    Back,
}

/// Blocks of 8 × 8 samples along a tile's side.
const BLOCKS: usize = (TILE as usize).div_ceil(8);
/// Words of [`Order`]'s sample bits: every sample a group of lanes can start at (a row of
/// the tile past its last sample, see the tile loop), and the word after.
const WORDS: usize = (PLANE + TILE as usize) / 64 + 2;

/// A thread's buffers for [`Order`], kept from tile to tile.
pub(super) struct OrderScratch {
    marked: Vec<u64>,
    block_max: [f32; BLOCKS * BLOCKS],
}

impl Default for OrderScratch {
    fn default() -> OrderScratch {
        OrderScratch { marked: vec![0; WORDS], block_max: [f32::NAN; BLOCKS * BLOCKS] }
    }
}

/// What the two passes keep of one tile.
pub(super) struct Order<'a> {
    /// Bit `i % 64` of word `i / 64`: sample i was written in the first pass, and not since.
    marked: &'a mut [u64],
    /// Per block: an upper bound of its depths, or NaN until computed (in the second pass,
    /// which only lowers depths, so that a bound once computed stays one).
    block_max: &'a mut [f32; BLOCKS * BLOCKS],
    width: usize,
    height: usize,
}

impl<'a> Order<'a> {
    /// For a tile of `width × height` samples, in `scratch`.
    #[inline(always)]
    pub(super) fn new(scratch: &'a mut OrderScratch, width: i32, height: i32) -> Order<'a> {
        scratch.marked.fill(0);
        Order {
            marked: &mut scratch.marked,
            block_max: &mut scratch.block_max,
            width: width as usize,
            height: height as usize,
        }
    }

    /// Before the second pass: no block bound computed yet.
    #[inline(always)]
    pub(super) fn start_second_pass(&mut self) {
        self.block_max.fill(f32::NAN);
    }

    /// The first pass wrote lanes `bits` (lanes 0–3 at samples `at..`, 4–7 at `at_hi..`,
    /// both runs inside the tile).
    #[inline(always)]
    pub(super) fn claim(&mut self, bits: u32, at: usize, at_hi: usize) {
        self.mark(bits, at, true);
        self.mark(bits >> 4, at_hi, true);
    }

    /// The first pass wrote sample `at`.
    #[inline(always)]
    pub(super) fn claim_one(&mut self, at: usize) {
        self.mark(1, at, true);
    }

    /// The second pass wrote lanes `bits` (as for [`Order::claim`]; a run may reach past the
    /// tile where its lanes are not set).
    #[inline(always)]
    pub(super) fn release(&mut self, bits: u32, at: usize, at_hi: usize) {
        self.mark(bits, at, false);
        self.mark(bits >> 4, at_hi, false);
    }

    /// The second pass wrote sample `at`.
    #[inline(always)]
    pub(super) fn release_one(&mut self, at: usize) {
        self.mark(1, at, false);
    }

    /// Samples `at..at + 4` where bits 0–3 of `nibble` are set: marked, or not.
    #[inline(always)]
    fn mark(&mut self, nibble: u32, at: usize, set: bool) {
        let w = at / 64;
        let v = u128::from(nibble & 0xf) << (at % 64);
        let (v0, v1) = (v as u64, (v >> 64) as u64);
        if set {
            self.marked[w] |= v0;
            self.marked[w + 1] |= v1;
        } else {
            self.marked[w] &= !v0;
            self.marked[w + 1] &= !v1;
        }
    }

    /// Of the lanes `tie` (lane k's sample as in [`Order::claim`]), whose fragment of the
    /// second pass's triangle `order` has the depth `d[k]` of the sample's: those where the
    /// sample holds a first-pass fragment submitted after `order`, which in submission order
    /// it would not have replaced. `owner(i, d)`: the submission order of the first-pass
    /// triangle whose fragment at sample i has depth d (asked only where one wrote it).
    #[inline(never)]
    #[cold]
    pub(super) fn ties_won(
        &self,
        tie: u32,
        at: usize,
        at_hi: usize,
        d: [f32; 8],
        order: u32,
        mut owner: impl FnMut(usize, f32) -> u32,
    ) -> u32 {
        let mut won = 0;
        let mut bits = tie;
        while bits != 0 {
            let k = bits.trailing_zeros();
            bits &= bits - 1;
            let i = if k < 4 { at + k as usize } else { at_hi + k as usize - 4 };
            if self.wins_tie(i, d[k as usize], order, &mut owner) {
                won |= 1 << k;
            }
        }
        won
    }

    /// Whether a second-pass fragment of triangle `order` with depth `d`, that of sample
    /// `at`, replaces it (`owner` as for [`Order::ties_won`]).
    #[inline(always)]
    pub(super) fn wins_tie(
        &self,
        at: usize,
        d: f32,
        order: u32,
        owner: impl FnOnce(usize, f32) -> u32,
    ) -> bool {
        self.marked[at / 64] >> (at % 64) & 1 == 1 && owner(at, d) > order
    }

    /// Whether every pixel of a triangle with corner depths `z`, within the tile-local
    /// rectangle `r` (x0, y0, x1, y1, inclusive), fails the depth test against `depth`.
    ///
    /// A covered pixel's depth is `Σ l_i·z_i` with weights `l_i ≥ 0` that sum to one, computed
    /// in `f32` from the exact edge values: each weight within 5 units of rounding (2^-24
    /// relative) of the true one, the three products and two sums within 3 more; with every
    /// `z_i ≥ 0` the pixel's depth is then at least `min z_i · (1 − 2^-21)`. The bound used,
    /// `min z_i − max z_i · 2^-18 − 10^-30`, is below that (the last term covers underflow),
    /// so where it is at least every sample's depth in the rectangle's blocks no pixel passes.
    /// Where a block's bound is not low enough (it reaches past the surface, over samples
    /// the triangle's box does not touch: at a silhouette, the background), a small
    /// rectangle's own samples are compared instead.
    #[inline(always)]
    pub(super) fn hidden(&mut self, depth: &[f32], z: [f32; 3], r: [i32; 4]) -> bool {
        let zmin = z[0].min(z[1]).min(z[2]);
        let zmax = z[0].max(z[1]).max(z[2]);
        // Negative or NaN depths: no bound (a NaN depth passes no test; the pixels say so).
        if zmin.is_nan() || zmin < 0.0 {
            return false;
        }
        let bound = zmin - zmax * (1.0 / 262_144.0) - 1e-30;
        let (bx0, bx1) = (r[0] as usize / 8, r[2] as usize / 8);
        for by in r[1] as usize / 8..=r[3] as usize / 8 {
            for bx in bx0..=bx1 {
                let at_most = self.block(depth, bx, by).partial_cmp(&bound);
                if !matches!(at_most, Some(Ordering::Less | Ordering::Equal)) {
                    let area = (r[2] - r[0] + 1) * (r[3] - r[1] + 1);
                    return area <= RECT_SAMPLES && rect_at_most(depth, self.width, r, bound);
                }
            }
        }
        true
    }

    /// The greatest depth of block (bx, by), computed once in the second pass.
    #[inline(always)]
    fn block(&mut self, depth: &[f32], bx: usize, by: usize) -> f32 {
        let b = by * BLOCKS + bx;
        let known = self.block_max[b];
        if !known.is_nan() {
            return known;
        }
        let m = block_max(depth, self.width, self.height, bx, by);
        self.block_max[b] = m;
        m
    }
}

/// The most samples [`Order::hidden`] compares one by one, where the blocks do not settle it.
const RECT_SAMPLES: i32 = 96;

/// Whether every depth in the tile-local rectangle `r` (x0, y0, x1, y1, inclusive) of a tile
/// `width` samples wide is at most `bound` (never where `bound` is NaN). Each sample is
/// compared on its own (no chain of maxima through one register), row by row, and the first
/// row with a deeper sample ends it.
#[inline(never)]
fn rect_at_most(depth: &[f32], width: usize, r: [i32; 4], bound: f32) -> bool {
    let (x0, x1) = (r[0] as usize, r[2] as usize);
    for y in r[1] as usize..=r[3] as usize {
        let row = &depth[y * width + x0..=y * width + x1];
        if !row.iter().fold(true, |all, &d| all & (d <= bound)) {
            return false;
        }
    }
    true
}

/// The greatest of the depths of block (bx, by) of a `width × height` tile (`+∞` where
/// nothing was drawn; depths are never NaN). A whole block's rows of eight go through eight
/// running maxima, one per column (which the compiler keeps in vector registers), and
/// those are reduced at the end: a single running maximum made each sample wait for the
/// last.
#[inline(never)]
fn block_max(depth: &[f32], width: usize, height: usize, bx: usize, by: usize) -> f32 {
    let (x0, y0) = (bx * 8, by * 8);
    let (x1, y1) = ((x0 + 8).min(width), (y0 + 8).min(height));
    let max = |a: f32, b: f32| if b > a { b } else { a };
    if x1 - x0 == 8 {
        let mut m = [f32::NEG_INFINITY; 8];
        for y in y0..y1 {
            let row: &[f32; 8] = depth[y * width + x0..][..8].try_into().expect("eight samples");
            for k in 0..8 {
                m[k] = max(m[k], row[k]);
            }
        }
        return max(max(max(m[0], m[1]), max(m[2], m[3])), max(max(m[4], m[5]), max(m[6], m[7])));
    }
    let mut m = f32::NEG_INFINITY;
    for y in y0..y1 {
        for &d in &depth[y * width + x0..y * width + x1] {
            m = max(m, d);
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_bounds_are_the_greatest_depth_of_each_block() {
        let (w, h) = (20usize, 11usize);
        let mut depth: Vec<f32> = (0..w * h).map(|i| ((i * 37) % 101) as f32 / 101.0).collect();
        depth[3 * w + 17] = f32::INFINITY;
        for by in 0..h.div_ceil(8) {
            for bx in 0..w.div_ceil(8) {
                let mut want = f32::NEG_INFINITY;
                for y in by * 8..(by * 8 + 8).min(h) {
                    for x in bx * 8..(bx * 8 + 8).min(w) {
                        want = want.max(depth[y * w + x]);
                    }
                }
                assert_eq!(block_max(&depth, w, h, bx, by), want, "block ({bx}, {by})");
            }
        }
    }

    #[test]
    fn a_rectangle_is_at_most_a_bound_where_each_of_its_depths_is() {
        let (w, h) = (20usize, 11usize);
        let depth: Vec<f32> = (0..w * h).map(|i| ((i * 37) % 101) as f32 / 101.0).collect();
        for r in [[0, 0, 0, 0], [3, 2, 9, 4], [17, 5, 19, 10], [0, 0, 19, 10], [5, 7, 5, 9]] {
            let mut most = f32::NEG_INFINITY;
            for y in r[1] as usize..=r[3] as usize {
                for x in r[0] as usize..=r[2] as usize {
                    most = most.max(depth[y * w + x]);
                }
            }
            assert!(rect_at_most(&depth, w, r, most), "{r:?} at its greatest depth");
            assert!(!rect_at_most(&depth, w, r, most - 1e-6), "{r:?} just below it");
            assert!(!rect_at_most(&depth, w, r, f32::NAN), "{r:?} against NaN");
        }
    }

    #[test]
    fn marks_cover_exactly_the_lanes_claimed_and_not_released() {
        let mut scratch = OrderScratch::default();
        let mut order = Order::new(&mut scratch, 64, 64);
        // A row of eight across a word boundary, then a quad (two rows of four).
        let bits = 0b1011_0110u32;
        order.claim(bits, 60, 64);
        let claimed = [61, 62, 64, 65, 67];
        // Each sample's first-pass writer: triangle 7.
        let owner = |_: usize, _: f32| 7;
        for i in 0..200 {
            assert_eq!(order.wins_tie(i, 0.5, 6, owner), claimed.contains(&i), "sample {i}");
            assert!(!order.wins_tie(i, 0.5, 7, owner), "a tie with the same triangle is not won");
        }
        order.release(0b0010_0010, 60, 64);
        for i in 0..200 {
            let kept = claimed.contains(&i) && i != 61 && i != 65;
            assert_eq!(order.wins_tie(i, 0.5, 6, owner), kept, "sample {i} after the release");
        }
        assert_eq!(order.ties_won(0b1111_1111, 60, 64, [0.5; 8], 6, owner), 0b1001_0100);
        // The owner is asked with the lane's sample and depth.
        let depth_of = |i: usize| i as f32 / 100.0;
        let asked = |i: usize, d: f32| if d == depth_of(i) { 7 } else { 0 };
        let d = std::array::from_fn(|k| depth_of(if k < 4 { 60 + k } else { 64 + k - 4 }));
        assert_eq!(order.ties_won(0b1111_1111, 60, 64, d, 6, asked), 0b1001_0100);
    }
}
