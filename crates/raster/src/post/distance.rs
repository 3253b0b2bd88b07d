//! The exact Euclidean distance transform: for every cell of a grid, the squared distance
//! to the nearest marked cell.
//!
//! ```text
//! D²(x, y) = min over marked (x', y') of (x − x')² + (y − y')²
//! ```
//!
//! in two separable passes (Felzenszwalb and Huttenlocher, "Distance Transforms of Sampled
//! Functions", 2012): first the distance to the nearest marked cell in the same column
//! (`g`, two sweeps), then along each row the lower envelope of the parabolas
//! `(x − x')² + g(x')²`. Linear time whatever the distances, and exact: every value is an
//! integer computed in f64.

use rayon::prelude::*;

/// Stands for "no marked cell": larger than any squared distance on a 32768² grid, small
/// enough that sums with squared distances stay exact in f64.
pub const FAR: f64 = 1e12;

/// `D²` for each cell of the `width × height` row-major grid `marked`; [`FAR`] (as f32)
/// where nothing is marked.
pub fn squared_distances(marked: &[bool], width: usize, height: usize) -> Vec<f32> {
    assert_eq!(marked.len(), width * height);
    if width == 0 || height == 0 {
        return Vec::new();
    }
    // Column pass: distance to the nearest marked cell above or below, in cells.
    const NONE: u32 = u32::MAX;
    let mut g = vec![NONE; width * height];
    for y in 0..height {
        for x in 0..width {
            let i = y * width + x;
            g[i] = if marked[i] {
                0
            } else if y > 0 && g[i - width] != NONE {
                g[i - width] + 1
            } else {
                NONE
            };
        }
    }
    for y in (0..height - 1).rev() {
        for x in 0..width {
            let i = y * width + x;
            let below = g[i + width];
            if below != NONE && below + 1 < g[i] {
                g[i] = below + 1;
            }
        }
    }
    // Row pass: the lower envelope of parabolas rooted at each cell.
    let mut out = vec![0.0f32; width * height];
    out.par_chunks_mut(width)
        .zip(g.par_chunks(width))
        .for_each_init(|| Envelope::new(width), |env, (row, g)| env.transform(g, row));
    out
}

/// Scratch space for one row of the envelope pass.
struct Envelope {
    f: Vec<f64>,
    /// Roots of the parabolas in the envelope.
    v: Vec<usize>,
    /// Where each envelope parabola takes over from the previous one.
    z: Vec<f64>,
}

impl Envelope {
    fn new(n: usize) -> Envelope {
        Envelope { f: vec![0.0; n], v: vec![0; n], z: vec![0.0; n + 1] }
    }

    /// `out[q] = min_p (q − p)² + g[p]²`.
    fn transform(&mut self, g: &[u32], out: &mut [f32]) {
        let n = g.len();
        for (f, &d) in self.f.iter_mut().zip(g) {
            *f = if d == u32::MAX { FAR } else { d as f64 * d as f64 };
        }
        let (f, v, z) = (&self.f, &mut self.v, &mut self.z);
        let mut k = 0;
        v[0] = 0;
        z[0] = f64::NEG_INFINITY;
        z[1] = f64::INFINITY;
        for q in 1..n {
            let fq = f[q] + (q * q) as f64;
            loop {
                let p = v[k];
                // Where the parabola rooted at q meets the one rooted at p; z[0] = −∞ stops
                // the loop at the first.
                let s = (fq - (f[p] + (p * p) as f64)) / (2.0 * (q - p) as f64);
                if s <= z[k] {
                    k -= 1;
                    continue;
                }
                k += 1;
                v[k] = q;
                z[k] = s;
                z[k + 1] = f64::INFINITY;
                break;
            }
        }
        let mut k = 0;
        for (q, o) in out.iter_mut().enumerate() {
            while z[k + 1] < q as f64 {
                k += 1;
            }
            let p = v[k];
            let d = q as f64 - p as f64;
            *o = (d * d + f[p]).min(FAR) as f32;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(marked: &[bool], w: usize, h: usize) -> Vec<f32> {
        (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as i64, (i / w) as i64);
                marked
                    .iter()
                    .enumerate()
                    .filter(|(_, &m)| m)
                    .map(|(j, _)| {
                        let (a, b) = ((j % w) as i64, (j / w) as i64);
                        ((x - a).pow(2) + (y - b).pow(2)) as f32
                    })
                    .fold(FAR as f32, f32::min)
            })
            .collect()
    }

    #[test]
    fn matches_brute_force_on_random_grids() {
        // A small linear congruential generator: deterministic, no dependency.
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 33) as u32
        };
        for (w, h) in [(1, 1), (7, 1), (1, 9), (13, 11), (40, 23)] {
            for density in [0, 1, 5, 30] {
                let marked: Vec<bool> = (0..w * h).map(|_| next() % 100 < density).collect();
                assert_eq!(squared_distances(&marked, w, h), brute(&marked, w, h), "{w}×{h}, {density}%");
            }
        }
    }

    #[test]
    fn distance_to_a_single_cell() {
        let mut m = vec![false; 25];
        m[2 * 5 + 2] = true;
        let d = squared_distances(&m, 5, 5);
        assert_eq!(d[0], 8.0);
        assert_eq!(d[2 * 5 + 4], 4.0);
        assert_eq!(d[12], 0.0);
    }
}
