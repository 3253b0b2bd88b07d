//! Triangle setup: fixed-point edge functions and the fill rule.
//!
//! Screen positions are snapped to 1/256 pixel ([`SUBPIXEL_BITS`]). For the triangle
//! (v0, v1, v2), ordered so that its signed area is positive, the edge function of the
//! edge opposite v_i is
//!
//! ```text
//! E_i(p) = (x_k − x_j)(p_y − y_j) − (y_k − y_j)(p_x − x_j),   (j, k) = (i+1, i+2) mod 3
//! ```
//!
//! exact in 64-bit integers. A pixel centre p is inside iff every `E_i(p) > 0`, or `= 0` on
//! a top or left edge (the top-left rule, as Direct3D and OpenGL implementations use): two
//! triangles that share an edge then cover every pixel along it exactly once, with no crack
//! and no double hit. `E_i / (E_0 + E_1 + E_2)` are the screen-space barycentric coordinates.
//!
//! The fill rule is folded into the stored edge values as a bias (`E_i − 1` on an edge that
//! is neither top nor left, so that inside is `≥ 0` for every edge). The bias decides
//! coverage only: [`Edges::weights`] adds it back before dividing by `2·area`, so the
//! weights that interpolate depth and every attribute are the true barycentrics, which sum
//! to one. (Weighting with the biased values would sum to `1 − k/(2·area)` for `k` such
//! edges and pull depth towards the eye by `z·k/(2·area)`: for sub-pixel triangles enough to
//! let thin hidden faces win the depth test.)

/// Bits of sub-pixel precision.
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed point.
pub const ONE: i64 = 1 << SUBPIXEL_BITS;
/// Half a pixel: pixel centres are at `x·ONE + HALF`.
pub const HALF: i64 = ONE / 2;

/// The screen-space geometry of one triangle, ready to rasterize.
#[derive(Clone, Copy, Debug)]
pub struct Edges {
    /// ∂E_i/∂x for one pixel step (fixed point).
    pub step_x: [i64; 3],
    /// ∂E_i/∂y for one pixel step.
    pub step_y: [i64; 3],
    /// E_i at the centre of pixel (0, 0), with the fill-rule bias folded in: inside is
    /// `E_i ≥ 0` for every i.
    pub origin: [i64; 3],
    /// The fill-rule bias of each edge: 1 for an edge that is neither top nor left, else 0.
    /// `origin[i] + bias[i]` (and likewise at any pixel) is the true edge value E_i.
    pub bias: [i32; 3],
    /// `1 / (2·area)` in fixed-point units: turns E_i into barycentric coordinates.
    pub inv_area2: f32,
    /// Inclusive pixel bounding box, clamped to the viewport: (x0, y0, x1, y1).
    pub bbox: [i32; 4],
    /// Whether v1 and v2 were swapped to make the signed area positive.
    pub swapped: bool,
    /// Whether the corners span at most [`SMALL_SPAN`] each way. Then every edge value over
    /// the bounding box, widened by the seven pixels a row of lanes reaches past it, is
    /// below 2^30 in magnitude (|E_i| ≤ 2·w·h + 7·ONE·h for spans w, h in fixed point), so
    /// the pixel loop's 32-bit lanes need no range check for the triangle
    /// (`fits_i32` in the tile loop).
    pub small: bool,
}

/// The span, in fixed point, up to which a triangle is [`Edges::small`]: 64 pixels.
pub const SMALL_SPAN: i64 = 64 * ONE;

/// Snaps a screen coordinate (pixels) to fixed point: `(v·ONE).round() as i64`, rounding
/// half away from zero, without the call to `roundf` that `f32::round` is on baseline
/// x86-64 (SSE2 has no rounding instruction; two calls per vertex showed in profiles).
#[inline]
pub fn to_fixed(v: f32) -> i64 {
    let s = v * ONE as f32;
    // Truncated towards zero (NaN gives 0, ±∞ saturate, as `round() as i64` does). Below
    // 2^23 in magnitude `s − t` is exact; above it `s` is a whole number and the difference
    // is 0 (or, past i64's range, pushes a saturated value no further).
    let t = s as i64;
    let d = s - t as f32;
    t.saturating_add((d >= 0.5) as i64 - (d <= -0.5) as i64)
}

/// Twice the signed area of the fixed-point triangle `p` (positive: clockwise on screen,
/// y down).
#[inline(always)]
fn signed_area2(p: [[i64; 2]; 3]) -> i64 {
    (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1])
}

/// The fixed-point extent of the corners `p`: (min x, min y, max x, max y).
#[inline(always)]
pub(super) fn extent(p: [[i64; 2]; 3]) -> [i64; 4] {
    [
        p[0][0].min(p[1][0]).min(p[2][0]),
        p[0][1].min(p[1][1]).min(p[2][1]),
        p[0][0].max(p[1][0]).max(p[2][0]),
        p[0][1].max(p[1][1]).max(p[2][1]),
    ]
}

/// The first and last pixel (each way) whose centre lies in the fixed-point extent `e`,
/// clamped to a `width × height` viewport; `None` if there is none.
#[inline(always)]
pub(super) fn pixel_box(e: [i64; 4], width: i32, height: i32) -> Option<[i32; 4]> {
    let x0 = ((e[0] - HALF + ONE - 1) >> SUBPIXEL_BITS).max(0);
    let x1 = ((e[2] - HALF) >> SUBPIXEL_BITS).min(width as i64 - 1);
    let y0 = ((e[1] - HALF + ONE - 1) >> SUBPIXEL_BITS).max(0);
    let y1 = ((e[3] - HALF) >> SUBPIXEL_BITS).min(height as i64 - 1);
    if x0 > x1 || y0 > y1 {
        return None;
    }
    Some([x0 as i32, y0 as i32, x1 as i32, y1 as i32])
}

impl Edges {
    /// Sets up the triangle with fixed-point screen corners `p` (x right, y down) in a
    /// viewport of `width × height` pixels. `None` if it has zero area or covers no pixel
    /// centre. Always inlined: returned through memory, the 112-byte `Option` stalled the
    /// setup loop on reading it back (a store-forwarding miss) more than its computation cost.
    #[inline(always)]
    pub fn new(p: [[i64; 2]; 3], width: i32, height: i32) -> Option<Edges> {
        let area2 = signed_area2(p);
        if area2 == 0 {
            return None;
        }
        let swapped = area2 < 0;
        let area2 = area2.abs();
        // (The corners' extent and the box do not depend on their order.)
        let [min_x, min_y, max_x, max_y] = extent(p);
        let [x0, y0, x1, y1] = pixel_box([min_x, min_y, max_x, max_y], width, height)?;
        let p = if swapped { [p[0], p[2], p[1]] } else { p };

        let mut step_x = [0; 3];
        let mut step_y = [0; 3];
        let mut origin = [0; 3];
        let mut bias = [0; 3];
        for i in 0..3 {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let dx = p[k][0] - p[j][0];
            let dy = p[k][1] - p[j][1];
            // E(q) = dx·(q_y − y_j) − dy·(q_x − x_j), evaluated at the centre of pixel (0, 0).
            let e0 = dx * (HALF - p[j][1]) - dy * (HALF - p[j][0]);
            // Positive area with y down is clockwise on screen: a top edge runs right
            // (dy = 0, dx > 0), a left edge runs up (dy < 0).
            let top_left = (dy == 0 && dx > 0) || dy < 0;
            bias[i] = i32::from(!top_left);
            origin[i] = e0 - bias[i] as i64;
            step_x[i] = -dy * ONE;
            step_y[i] = dx * ONE;
        }
        Some(Edges {
            step_x,
            step_y,
            origin,
            bias,
            inv_area2: 1.0 / area2 as f32,
            bbox: [x0, y0, x1, y1],
            swapped,
            small: max_x - min_x <= SMALL_SPAN && max_y - min_y <= SMALL_SPAN,
        })
    }

    /// The bounding box [`Edges::new`] gives the triangle `p` (its `bbox`), or `None` where
    /// it gives `None`, without the edge functions: what binning needs of a triangle whose
    /// setup waits for its tile (`setup::Pending`).
    #[inline(always)]
    pub fn bounds(p: [[i64; 2]; 3], width: i32, height: i32) -> Option<[i32; 4]> {
        if signed_area2(p) == 0 {
            return None;
        }
        pixel_box(extent(p), width, height)
    }

    /// Screen-space barycentric coordinates from the biased edge values `ev` of a pixel
    /// ([`Edges::at`]): the bias added back, so they sum to one (up to rounding) whatever
    /// the fill rule did, and are ≥ 0 at every covered pixel.
    #[inline(always)]
    pub fn weights(&self, ev: [i64; 3]) -> [f32; 3] {
        [
            (ev[0] + self.bias[0] as i64) as f32 * self.inv_area2,
            (ev[1] + self.bias[1] as i64) as f32 * self.inv_area2,
            (ev[2] + self.bias[2] as i64) as f32 * self.inv_area2,
        ]
    }

    /// The (biased) edge values at the centre of pixel (x, y).
    #[inline]
    pub fn at(&self, x: i32, y: i32) -> [i64; 3] {
        let (x, y) = (x as i64, y as i64);
        [
            self.origin[0] + self.step_x[0] * x + self.step_y[0] * y,
            self.origin[1] + self.step_x[1] * x + self.step_y[1] * y,
            self.origin[2] + self.step_x[2] * x + self.step_y[2] * y,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixed(p: [[f32; 2]; 3]) -> [[i64; 2]; 3] {
        p.map(|q| [to_fixed(q[0]), to_fixed(q[1])])
    }

    fn covered(e: &Edges) -> Vec<(i32, i32)> {
        let mut v = vec![];
        for y in e.bbox[1]..=e.bbox[3] {
            for x in e.bbox[0]..=e.bbox[2] {
                let ev = e.at(x, y);
                if ev.iter().all(|&v| v >= 0) {
                    v.push((x, y));
                }
            }
        }
        v
    }

    #[test]
    fn shared_edge_through_pixel_centres_is_drawn_once() {
        // A square split along its diagonal, which passes exactly through pixel centres.
        let a = Edges::new(fixed([[0.5, 0.5], [8.5, 0.5], [8.5, 8.5]]), 16, 16).unwrap();
        let b = Edges::new(fixed([[0.5, 0.5], [8.5, 8.5], [0.5, 8.5]]), 16, 16).unwrap();
        let mut count = [[0u8; 16]; 16];
        for (x, y) in covered(&a).into_iter().chain(covered(&b)) {
            count[y as usize][x as usize] += 1;
        }
        for (y, row) in count.iter().enumerate() {
            for (x, &c) in row.iter().enumerate() {
                let inside = x < 8 && y < 8;
                assert_eq!(c, inside as u8, "pixel ({x},{y})");
            }
        }
    }

    #[test]
    fn winding_does_not_matter_and_degenerates_vanish() {
        let cw = Edges::new(fixed([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]), 8, 8).unwrap();
        let ccw = Edges::new(fixed([[0.0, 0.0], [0.0, 4.0], [4.0, 0.0]]), 8, 8).unwrap();
        assert_eq!(covered(&cw), covered(&ccw));
        assert!(ccw.swapped != cw.swapped);
        assert!(Edges::new(fixed([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]), 8, 8).is_none());
        // Between pixel centres: no pixel.
        assert!(Edges::new(fixed([[0.6, 0.6], [0.9, 0.6], [0.6, 0.9]]), 8, 8).is_none());
    }

    #[test]
    fn snapping_rounds_as_f32_round_does() {
        let check = |v: f32| {
            let want = (v * ONE as f32).round() as i64;
            assert_eq!(to_fixed(v), want, "{v:e} ({:#x})", v.to_bits());
        };
        // Halves (ties go away from zero), their neighbours, and where f32 stops having
        // fractions (2^23 in fixed point), the end of i64, NaN and the infinities.
        for base in [0.0f32, 1.0, 2.0, 3.0, 1000.0, 32767.0, 8_388_607.0, 8_388_608.0] {
            for sign in [1.0f32, -1.0] {
                for frac in [0.0f32, 0.25, 0.5, 0.75] {
                    let s = sign * (base + frac);
                    for bits in [s.to_bits().wrapping_sub(1), s.to_bits(), s.to_bits() + 1] {
                        check(f32::from_bits(bits) / ONE as f32);
                    }
                }
            }
        }
        for v in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, f32::MAX, f32::MIN, 3.6e16, -3.6e16, 1e-30] {
            check(v);
        }
        // And an even sweep of bit patterns over the guard band and beyond.
        let mut bits = 0u32;
        while bits < u32::MAX - 40_009 {
            check(f32::from_bits(bits));
            bits += 40_009;
        }
    }
}
