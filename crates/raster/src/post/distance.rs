//! Which cells of a grid lie within a given distance of a marked cell: the thresholded
//! Euclidean distance transform the outline widths need.
//!
//! ```text
//! D²(x, y) = min over marked (x', y') of (x − x')² + (y − y')²,     is D² ≤ T ?
//! ```
//!
//! for an integer `T` (a radius `r` gives `T = ⌊r²⌋` for `D ≤ r` and `T = ⌈r²⌉ − 1` for
//! `D < r`: squared distances are integers). Only `T` matters, never `D²` itself, and `T` is
//! small (a few samples: `r` is half the line width), so the transform is cut short:
//!
//! 1. **Columns, capped.** With `K = ⌊√T⌋`, let `g(x', y)` be the distance from `(x', y)` to
//!    the nearest marked cell of column `x'`, capped at `K + 1` (two sweeps, down and up). A
//!    column whose `g > K` cannot bring any cell within `T` (`g² ≥ (K + 1)² > T`), so the cap
//!    changes no answer, and a band of rows needs only the marks of its rows and `K` rows
//!    above and below it: bands are independent ([`ColumnDistances`]).
//! 2. **Rows, as spans.** `(x, y)` is within `T` iff some column `x'` has
//!    `(x − x')² + g(x', y)² ≤ T`, that is `|x − x'| ≤ reach[g(x', y)]` with the integer
//!    `reach[g] = ⌊√(T − g²)⌋` ([`Disc`]). Each column with `g ≤ K` covers one span of the
//!    row; the union of the spans, counted in a difference array ([`add_spans`]), is the
//!    answer.
//!
//! Everything is integer arithmetic, so the answer is exact: the same as comparing the exact
//! transform with `T` (the tests check against brute force). The work is linear in the band
//! with its halo, and rows or bands without marks nearby are skipped.

/// The integer square root `⌊√t⌋` of `t ≥ 0`.
fn isqrt(t: i64) -> i64 {
    let mut s = (t as f64).sqrt() as i64;
    while s * s > t {
        s -= 1;
    }
    while (s + 1) * (s + 1) <= t {
        s += 1;
    }
    s
}

/// The cells within squared distance `T` of a cell: `reach[g]` for each column offset `g`.
#[derive(Clone, Debug)]
pub struct Disc {
    /// `reach[g] = ⌊√(T − g²)⌋` for `g` in `0..=K`; empty when `T < 0` (no cell is within).
    reach: Vec<i32>,
}

impl Disc {
    /// The largest supported `T`: `K` (and its cap `K + 1`) must fit the column distances.
    pub const MAX_T: i64 = 1 << 28;

    /// The disc `dx² + dy² ≤ t`; empty for `t < 0`.
    pub fn new(t: i64) -> Disc {
        assert!(t <= Disc::MAX_T, "threshold {t} too large");
        if t < 0 {
            return Disc { reach: Vec::new() };
        }
        let k = isqrt(t);
        Disc { reach: (0..=k).map(|g| isqrt(t - g * g) as i32).collect() }
    }

    /// `K = ⌊√T⌋`, the farthest row a mark reaches; `None` when the disc is empty.
    pub fn k(&self) -> Option<usize> {
        self.reach.len().checked_sub(1)
    }
}

/// One band's capped column distances `g` (see the module doc), with scratch space that is
/// kept from band to band.
#[derive(Default)]
pub struct ColumnDistances {
    /// `g`, row-major over the band's rows.
    g: Vec<i16>,
    /// The running distance of the sweeps, one per column.
    run: Vec<i16>,
    /// Per band row, whether any marked cell lies within `K` rows.
    active: Vec<bool>,
    width: usize,
}

impl ColumnDistances {
    /// Computes `g` for rows `y0..y1` of the `width × height` row-major grid whose marked
    /// cells are those with `marks[i] & bit != 0`, capped at `k + 1`. `rows[y] & bit` must be
    /// nonzero wherever row `y` has a marked cell (it may be set where it has none).
    #[allow(clippy::too_many_arguments)]
    pub fn compute(
        &mut self,
        marks: &[u8],
        rows: &[u8],
        bit: u8,
        width: usize,
        height: usize,
        (y0, y1): (usize, usize),
        k: usize,
    ) {
        debug_assert!(y0 <= y1 && y1 <= height && marks.len() == width * height && rows.len() == height);
        let n = y1 - y0;
        let cap = i16::try_from(k + 1).expect("K below 2^15");
        self.width = width;
        self.g.clear();
        self.g.resize(n * width, cap);
        self.run.clear();
        self.run.resize(width, cap);
        self.active.clear();
        self.active.resize(n, false);
        let top = y0.saturating_sub(k);
        let bottom = (y1 + k).min(height);
        for y in y0..y1 {
            let lo = y.saturating_sub(k).max(top);
            let hi = (y + k + 1).min(bottom);
            self.active[y - y0] = rows[lo..hi].iter().any(|&r| r & bit != 0);
        }
        if !self.active.iter().any(|&a| a) {
            return;
        }
        // Down: distance to the nearest mark at or above. `far` counts the rows since the
        // last mark: past `k`, every column is at the cap and markless rows change nothing.
        let mut far = usize::MAX;
        for y in top..y1 {
            let marked = rows[y] & bit != 0;
            if marked {
                sweep(&mut self.run, &marks[y * width..][..width], bit, cap);
                far = 0;
            } else if far <= k {
                saturate(&mut self.run, cap);
                far += 1;
            }
            if y >= y0 && far <= k {
                self.g[(y - y0) * width..][..width].copy_from_slice(&self.run);
            }
        }
        // Up: the nearest mark at or below; g is the smaller.
        self.run.fill(cap);
        let mut far = usize::MAX;
        for y in (y0..bottom).rev() {
            let marked = rows[y] & bit != 0;
            if marked {
                sweep(&mut self.run, &marks[y * width..][..width], bit, cap);
                far = 0;
            } else if far <= k {
                saturate(&mut self.run, cap);
                far += 1;
            }
            if y < y1 && far <= k {
                for (g, &r) in self.g[(y - y0) * width..][..width].iter_mut().zip(&self.run) {
                    *g = (*g).min(r);
                }
            }
        }
    }

    /// Row `y0 + j`'s `g`, or `None` when no mark lies within `K` rows of it.
    #[inline]
    pub fn row(&self, j: usize) -> Option<&[i16]> {
        self.active[j].then(|| &self.g[j * self.width..][..self.width])
    }
}

/// One sweep step over a row with marks: 0 on a mark, else one more (capped).
#[inline]
fn sweep(run: &mut [i16], marks: &[u8], bit: u8, cap: i16) {
    for (r, &m) in run.iter_mut().zip(marks) {
        *r = if m & bit != 0 { 0 } else { (*r + 1).min(cap) };
    }
}

/// One sweep step over a row without marks.
#[inline]
fn saturate(run: &mut [i16], cap: i16) {
    for r in run.iter_mut() {
        *r = (*r + 1).min(cap);
    }
}

/// A row's coverage being counted: `diff` has one entry more than the row; `lo..=hi` is the
/// span touched so far (`lo > hi`: none).
pub struct Spans {
    diff: Vec<i32>,
    lo: usize,
    hi: usize,
}

impl Spans {
    /// An empty count for rows of `width` cells.
    pub fn new(width: usize) -> Spans {
        Spans { diff: vec![0; width + 1], lo: usize::MAX, hi: 0 }
    }

    /// The row width.
    pub fn width(&self) -> usize {
        self.diff.len() - 1
    }

    /// Calls `covered(x0, x1)` for each maximal run `x0..x1` of covered cells, left to right,
    /// and empties the count for the next row.
    #[inline]
    pub fn drain(&mut self, mut covered: impl FnMut(usize, usize)) {
        if self.lo > self.hi {
            return;
        }
        let mut count = 0;
        let mut start = 0;
        for x in self.lo..=self.hi + 1 {
            let before = count;
            count += self.diff[x];
            self.diff[x] = 0;
            if before == 0 && count > 0 {
                start = x;
            } else if before > 0 && count == 0 {
                covered(start, x);
            }
        }
        debug_assert_eq!(count, 0);
        self.lo = usize::MAX;
        self.hi = 0;
    }
}

/// Adds to `spans` the cells that a row's columns cover: for each `x'` with `g[x'] ≤ K`, the
/// span `|x − x'| ≤ reach[g[x']]`.
#[inline]
pub fn add_spans(g: &[i16], disc: &Disc, spans: &mut Spans) {
    let Some(k) = disc.k() else { return };
    let (k, w) = (k as i16, g.len());
    debug_assert_eq!(spans.diff.len(), w + 1);
    const CHUNK: usize = 16;
    for (c, chunk) in g.chunks(CHUNK).enumerate() {
        // Most of a row is far from every mark: skip it sixteen cells at a time.
        if chunk.iter().fold(i16::MAX, |m, &v| m.min(v)) > k {
            continue;
        }
        for (i, &d) in chunk.iter().enumerate() {
            if d <= k {
                let x = c * CHUNK + i;
                let reach = disc.reach[d as usize] as usize;
                let a = x.saturating_sub(reach);
                let b = (x + reach).min(w - 1);
                spans.diff[a] += 1;
                spans.diff[b + 1] -= 1;
                spans.lo = spans.lo.min(a);
                spans.hi = spans.hi.max(b);
            }
        }
    }
}

/// Which cells of the `width × height` row-major grid `marked` lie within squared distance
/// `t` of a marked cell, computed in bands of `band` rows as the outline pass does: the
/// reference the tests compare with brute force.
pub fn within(marked: &[bool], width: usize, height: usize, t: i64, band: usize) -> Vec<bool> {
    assert_eq!(marked.len(), width * height);
    let marks: Vec<u8> = marked.iter().map(|&m| m as u8).collect();
    let rows: Vec<u8> =
        (0..height).map(|y| marks[y * width..][..width].iter().fold(0, |a, &m| a | m)).collect();
    let disc = Disc::new(t);
    let mut out = vec![false; width * height];
    let Some(k) = disc.k() else { return out };
    let mut cols = ColumnDistances::default();
    let mut spans = Spans::new(width);
    for y0 in (0..height).step_by(band.max(1)) {
        let y1 = (y0 + band.max(1)).min(height);
        cols.compute(&marks, &rows, 1, width, height, (y0, y1), k);
        for y in y0..y1 {
            if let Some(g) = cols.row(y - y0) {
                add_spans(g, &disc, &mut spans);
            }
            spans.drain(|a, b| out[y * width + a..y * width + b].fill(true));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(marked: &[bool], w: usize, h: usize, t: i64) -> Vec<bool> {
        (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as i64, (i / w) as i64);
                marked.iter().enumerate().filter(|(_, &m)| m).any(|(j, _)| {
                    let (a, b) = ((j % w) as i64, (j / w) as i64);
                    (x - a).pow(2) + (y - b).pow(2) <= t
                })
            })
            .collect()
    }

    #[test]
    fn integer_square_roots() {
        for t in 0..2000i64 {
            let s = isqrt(t);
            assert!(s * s <= t && (s + 1) * (s + 1) > t, "{t}: {s}");
        }
        assert_eq!(isqrt(Disc::MAX_T), 1 << 14);
        assert_eq!(Disc::new(-1).k(), None);
        assert_eq!(Disc::new(0).reach, [0]);
        assert_eq!(Disc::new(8).reach, [2, 2, 2]);
    }

    #[test]
    fn matches_brute_force_on_random_grids() {
        // A small linear congruential generator: deterministic, no dependency.
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 33) as u32
        };
        // The thresholds of radii 0, 0.5, 1, 1.5, 2, 2.5, 3.7 and 6, for D ≤ r and D < r.
        let radii = [0.0f64, 0.5, 1.0, 1.5, 2.0, 2.5, 3.7, 6.0];
        let thresholds: Vec<i64> =
            radii.iter().flat_map(|r| [(r * r).floor() as i64, (r * r).ceil() as i64 - 1]).collect();
        for (w, h) in [(1, 1), (7, 1), (1, 9), (13, 11), (40, 23), (70, 5)] {
            for density in [0, 1, 5, 30] {
                let marked: Vec<bool> = (0..w * h).map(|_| next() % 100 < density).collect();
                for &t in &thresholds {
                    let want = brute(&marked, w, h, t);
                    for band in [1, 3, 64] {
                        assert_eq!(
                            within(&marked, w, h, t, band),
                            want,
                            "{w}×{h}, {density}%, T = {t}, bands of {band}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn a_single_cell_covers_a_digital_disc() {
        let mut m = vec![false; 81];
        m[4 * 9 + 4] = true;
        // r = 1.5 (D ≤ 1.5, T = 2): the 3×3 block; D < 2 (T = 3): the same; T = 4 adds the
        // four cells at distance 2.
        let count = |t| within(&m, 9, 9, t, 2).iter().filter(|&&c| c).count();
        assert_eq!(count(-1), 0);
        assert_eq!(count(0), 1);
        assert_eq!(count(2), 9);
        assert_eq!(count(3), 9);
        assert_eq!(count(4), 13);
    }
}
