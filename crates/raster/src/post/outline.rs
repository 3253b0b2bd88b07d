//! Outlines: the edges of the image, found in the G-buffer and drawn in one colour.
//!
//! **Edges** lie between two neighbouring samples p and q (left/right or above/below) of the
//! supersampled target when at least one of their objects is outlined and
//!
//! ```text
//! silhouette  one of them is background; or they are one object, one side sees its front and
//!             the other its back; or there is a depth jump:
//!                 min(|n_p·(Q − P)|, |n_q·(P − Q)|) > 2 px · min(d_p, d_q)
//! border      they are two different objects
//! crease      one object, same side, n_p·n_q < cos θ_crease
//! ```
//!
//! with P, Q the view-space points (from the linear depth d and the sample's ray), n the face
//! normals and "px" the size of one output pixel at unit depth, `2 / (P₁₁ · height)`. The
//! depth-jump test measures how far each point lies from the other's plane, so a plane seen at
//! a grazing angle (whose depth changes fast but smoothly) has no edge, while a surface in
//! front of another does. Every kind can be switched off ([`OutlineEdges`]).
//!
//! **Width.** The line is centred on the edges and `w = width · s` samples wide (`s×s`
//! samples per pixel), so it is `width` output pixels wide whatever the supersampling, and
//! the resolve anti-aliases it. Each edge has an owner, the nearer of p and q (the occluder;
//! ties go to the sample that comes first). A sample is on the line when, with `r = (w − 1)/2`,
//!
//! ```text
//! D_own ≤ max(r, 0)   or   D_other < r
//! ```
//!
//! where `D_own` is its distance to the nearest owner sample and `D_other` to the nearest
//! non-owner sample (exact Euclidean distances, [`super::distance`]). Across a
//! horizontal or vertical edge this covers exactly `w` samples for an integer `w`: `w/2` on
//! each side, or for an odd `w` the extra one on the owner's side (so a 1-pixel line at one
//! sample per pixel lies on the occluder). A line is never thinner than one sample.
//!
//! **How** (the cost is a small part of a frame's): one pass over bands of [`TILE`] rows, in
//! parallel, decodes the G-buffer straight from its tiles, evaluates each neighbour pair once
//! (right and down; a band also evaluates the pairs to the row above it, so bands are
//! independent) and marks owner and non-owner samples (bits [`OWN`] and [`OTHER`]). Samples
//! are decoded only between the first and the last covered tile of a row, and a pair with no
//! outlined sample is rejected before any arithmetic. A second parallel pass over the same
//! bands tests `D² ≤ T` directly with integer thresholds `T_own = ⌊max(r, 0)²⌋` and
//! `T_other = ⌈r²⌉ − 1` (`D²` is an integer), never computing `D` itself
//! ([`super::distance`]: column distances capped at `⌊√T⌋ + 1` over the band and a halo of
//! `⌊√T⌋` rows, then spans per row), and writes the outline colour into the band's own tiles.
//! The G-buffer target and the marks are kept between frames in the framebuffer.

use super::distance::{add_spans, ColumnDistances, Disc, Spans};
use super::gbuffer::{decode, GBufferTarget};
use crate::framebuffer::{Framebuffer, Tile, TILE};
use glam::{Mat4, Vec3};
use illume_lighting::Rgb;
use illume_scene::{Outline, OutlineEdges};
use rayon::prelude::*;
use std::sync::Mutex;

/// The smallest depth jump that is a silhouette, in output pixels at the nearer depth.
pub const DEPTH_JUMP_PIXELS: f32 = 2.0;

/// The mark of a sample that owns an edge next to it.
pub const OWN: u8 = 1;
/// The mark of a sample on the other side of an edge.
pub const OTHER: u8 = 2;

/// What stays between frames: the G-buffer target and the edge marks.
pub struct OutlineScratch {
    /// The G-buffer target.
    pub gbuffer: GBufferTarget,
    /// [`OWN`] and [`OTHER`] per sample, row-major.
    marks: Vec<u8>,
    /// Per row, the union of its marks.
    rows: Vec<u8>,
    /// Per-band scratch, one per band being worked on (so no more than there are threads):
    /// kept so that no frame allocates it again.
    decoded: Pool<(Row, Row)>,
    distances: Pool<([ColumnDistances; 2], Spans)>,
}

/// Scratch space that parallel tasks take and give back.
struct Pool<T>(Mutex<Vec<T>>);

impl<T> Pool<T> {
    /// Runs `f` with an item of the pool (or a new one from `new` when none fits `fits`).
    fn with<R>(&self, fits: impl Fn(&T) -> bool, new: impl FnOnce() -> T, f: impl FnOnce(&mut T) -> R) -> R {
        let taken = {
            let mut items = self.0.lock().expect("pool");
            items.retain(&fits);
            items.pop()
        };
        let mut item = taken.unwrap_or_else(new);
        let r = f(&mut item);
        self.0.lock().expect("pool").push(item);
        r
    }
}

impl OutlineScratch {
    /// Empty scratch for `width × height` samples.
    pub fn new(width: i32, height: i32) -> OutlineScratch {
        OutlineScratch {
            gbuffer: GBufferTarget::new(width, height),
            marks: Vec::new(),
            rows: Vec::new(),
            decoded: Pool(Mutex::new(Vec::new())),
            distances: Pool(Mutex::new(Vec::new())),
        }
    }
}

/// Draws the outlines into `fb` (before the resolve) from the G-buffer in `scratch`.
/// `outlined[id]` says whether object `id` is outlined (`outlined[0]`, the background, is
/// false); `grid` is `s`.
pub fn draw_outlines(
    fb: &mut Framebuffer,
    scratch: &mut OutlineScratch,
    outlined: &[bool],
    style: &Outline,
    clip_from_view: Mat4,
    grid: u32,
) {
    let g = &scratch.gbuffer.target;
    assert!(g.width == fb.width && g.height == fb.height);
    let (w, h) = (g.width as usize, g.height as usize);
    scratch.marks.resize(w * h, 0);
    scratch.rows.resize(h, 0);
    let test = EdgeTest::new(g, outlined, style, clip_from_view, grid);
    mark_edges(g, &test, &mut scratch.marks, &mut scratch.rows, &scratch.decoded);
    let r = (style.width * grid as f32 - 1.0) * 0.5;
    let r_own2 = r.max(0.0).powi(2);
    let r_other2 = if r > 0.0 { r * r } else { -1.0 };
    // D² ≤ r_own² and D² < r_other² for an integer D².
    let own = Disc::new(r_own2.floor() as i64);
    let other = Disc::new(r_other2.ceil() as i64 - 1);
    let discs = [(OWN, &own), (OTHER, &other)];
    paint(fb, &scratch.marks, &scratch.rows, discs, style.color, &scratch.distances);
}

/// A decoded G-buffer sample.
#[derive(Clone, Copy)]
struct Texel {
    /// View-space unit face normal out of the front side.
    n: Vec3,
    /// The view-space point seen.
    p: Vec3,
    /// Linear view depth; `+∞` on the background.
    d: f32,
    /// `id << 2 | outlined << 1 | front`; 0 on the background.
    key: u32,
}

const OUTLINED: u32 = 2;

impl Texel {
    const BACKGROUND: Texel = Texel { n: Vec3::ZERO, p: Vec3::ZERO, d: f32::INFINITY, key: 0 };
}

/// One decoded row and the range of it that holds valid texels (the rest is stale).
struct Row {
    texels: Vec<Texel>,
    /// `valid.0..valid.1` holds this row's texels.
    valid: (usize, usize),
    /// `covered.0..covered.1`: from the first to the last covered tile (empty: none).
    covered: (usize, usize),
}

impl Row {
    fn new(width: usize) -> Row {
        Row { texels: vec![Texel::BACKGROUND; width], valid: (0, 0), covered: (0, 0) }
    }

    /// Makes `want` valid (filling background where it was not), keeping what was.
    #[inline]
    fn ensure(&mut self, want: (usize, usize)) {
        if want.0 >= want.1 {
            return;
        }
        if self.valid.0 >= self.valid.1 {
            self.texels[want.0..want.1].fill(Texel::BACKGROUND);
            self.valid = want;
            return;
        }
        if want.0 < self.valid.0 {
            self.texels[want.0..self.valid.0].fill(Texel::BACKGROUND);
            self.valid.0 = want.0;
        }
        if want.1 > self.valid.1 {
            self.texels[self.valid.1..want.1].fill(Texel::BACKGROUND);
            self.valid.1 = want.1;
        }
    }
}

/// The edge test between two samples; everything per render precomputed.
struct EdgeTest<'a> {
    outlined: &'a [bool],
    edges: OutlineEdges,
    cos_crease: f32,
    /// Per column, the sample centre's NDC x.
    ndc_x: Vec<f32>,
    /// Per row, the NDC y.
    ndc_y: Vec<f32>,
    /// View-space x and y per unit depth at NDC ±1: `1/P₀₀`, `1/P₁₁`.
    half_extent: [f32; 2],
    /// The depth-jump threshold per unit depth.
    jump_per_depth: f32,
}

impl<'a> EdgeTest<'a> {
    fn new(
        g: &Framebuffer,
        outlined: &'a [bool],
        style: &Outline,
        clip_from_view: Mat4,
        grid: u32,
    ) -> EdgeTest<'a> {
        let (p00, p11) = (clip_from_view.x_axis.x, clip_from_view.y_axis.y);
        let height_px = g.height as f32 / grid as f32;
        let (w, h) = (g.width as f32, g.height as f32);
        EdgeTest {
            outlined,
            edges: style.edges,
            cos_crease: style.crease_angle_deg.to_radians().cos(),
            ndc_x: (0..g.width).map(|x| 2.0 * (x as f32 + 0.5) / w - 1.0).collect(),
            ndc_y: (0..g.height).map(|y| 1.0 - 2.0 * (y as f32 + 0.5) / h).collect(),
            half_extent: [1.0 / p00, 1.0 / p11],
            jump_per_depth: DEPTH_JUMP_PIXELS * 2.0 / (p11 * height_px),
        }
    }

    /// Decodes row `y` of the G-buffer into `row`.
    fn decode(&self, g: &Framebuffer, y: usize, row: &mut Row) {
        let ty = y / TILE as usize;
        let tiles = &g.tiles[ty * g.tiles_x as usize..][..g.tiles_x as usize];
        let j = y - ty * TILE as usize;
        // The first and last tiles with a covered sample on this row.
        // A tile still blank was never drawn into.
        let covered = |t: &Tile| {
            let tw = t.width as usize;
            !t.is_blank() && t.depth()[j * tw..][..tw].iter().fold(false, |any, &z| any | (z < f32::INFINITY))
        };
        let Some(first) = tiles.iter().position(covered) else {
            row.covered = (0, 0);
            row.valid = (0, 0);
            return;
        };
        let last = tiles.iter().rposition(covered).expect("a covered tile");
        let outlined = self.outlined;
        let ndc_y = self.ndc_y[y];
        let [hx, hy] = self.half_extent;
        for t in &tiles[first..=last] {
            let tw = t.width as usize;
            let colors = &t.color()[j * tw..][..tw];
            let depths = &t.depth()[j * tw..][..tw];
            let out = &mut row.texels[t.x0 as usize..][..tw];
            let ndc_x = &self.ndc_x[t.x0 as usize..][..tw];
            for (((o, c), &z), &ndc_x) in out.iter_mut().zip(colors).zip(depths).zip(ndc_x) {
                *o = if z < f32::INFINITY {
                    let (n, d, id, front) = decode(*c);
                    let key = id << 2 | (outlined[id as usize] as u32) << 1 | front as u32;
                    let p = Vec3::new(ndc_x * d * hx, ndc_y * d * hy, -d);
                    Texel { n, p, d, key }
                } else {
                    Texel::BACKGROUND
                };
            }
        }
        let x1 = tiles[last].x0 as usize + tiles[last].width as usize;
        row.covered = (tiles[first].x0 as usize, x1);
        row.valid = row.covered;
    }

    /// Whether each point lies farther than the threshold from the other's plane.
    #[inline]
    fn depth_jump(&self, a: &Texel, b: &Texel) -> bool {
        let (p, q) = (a.p, b.p);
        let gap = a.n.dot(q - p).abs().min(b.n.dot(p - q).abs());
        gap > self.jump_per_depth * a.d.min(b.d)
    }

    /// Whether there is an edge between `a` and `b`, whose rays are `ra` and `rb` (view-space
    /// points per unit depth); the caller has checked that one of them is outlined.
    #[inline]
    fn is_edge(&self, a: &Texel, b: &Texel) -> bool {
        let e = self.edges;
        if a.key == 0 || b.key == 0 {
            return e.silhouettes;
        }
        if a.key >> 2 != b.key >> 2 {
            return e.borders || (e.silhouettes && self.depth_jump(a, b));
        }
        if (a.key ^ b.key) & 1 != 0 {
            return e.silhouettes;
        }
        (e.silhouettes && self.depth_jump(a, b)) || (e.creases && a.n.dot(b.n) < self.cos_crease)
    }

    /// Marks the pair (`a` first): the nearer owns the edge, the first on a tie.
    #[inline]
    fn pair(&self, a: &Texel, b: &Texel) -> Option<(u8, u8)> {
        if (a.key | b.key) & OUTLINED == 0 || !self.is_edge(a, b) {
            return None;
        }
        Some(if a.d <= b.d { (OWN, OTHER) } else { (OTHER, OWN) })
    }

    /// The right-hand pairs of row `y`, marking `marks` (the row's).
    fn right_pairs(&self, row: &mut Row, marks: &mut [u8]) {
        let w = marks.len();
        let (c0, c1) = row.covered;
        if c0 >= c1 || w < 2 {
            return;
        }
        let (lo, hi) = (c0.saturating_sub(1), (c1 + 1).min(w));
        row.ensure((lo, hi));
        let t = &row.texels;
        for x in lo..hi - 1 {
            if let Some((ma, mb)) = self.pair(&t[x], &t[x + 1]) {
                marks[x] |= ma;
                marks[x + 1] |= mb;
            }
        }
    }

    /// The pairs between a row (`above`) and the next (`below`), marking whichever of
    /// their mark rows are given.
    fn down_pairs(
        &self,
        above: &mut Row,
        below: &mut Row,
        mut marks_above: Option<&mut [u8]>,
        mut marks_below: Option<&mut [u8]>,
    ) {
        let (a0, a1) = above.covered;
        let (b0, b1) = below.covered;
        let (lo, hi) = match (a0 < a1, b0 < b1) {
            (false, false) => return,
            (true, false) => (a0, a1),
            (false, true) => (b0, b1),
            (true, true) => (a0.min(b0), a1.max(b1)),
        };
        above.ensure((lo, hi));
        below.ensure((lo, hi));
        for x in lo..hi {
            if let Some((ma, mb)) = self.pair(&above.texels[x], &below.texels[x]) {
                if let Some(m) = marks_above.as_deref_mut() {
                    m[x] |= ma;
                }
                if let Some(m) = marks_below.as_deref_mut() {
                    m[x] |= mb;
                }
            }
        }
    }
}

/// Marks every sample next to an edge, band by band in parallel; `rows[y]` gets the union of
/// row `y`'s marks.
fn mark_edges(g: &Framebuffer, test: &EdgeTest, marks: &mut [u8], rows: &mut [u8], pool: &Pool<(Row, Row)>) {
    let (w, h) = (g.width as usize, g.height as usize);
    let band = TILE as usize;
    marks.par_chunks_mut(band * w).zip(rows.par_chunks_mut(band)).enumerate().for_each(
        |(b, (marks, rows))| {
            let fits = |r: &(Row, Row)| r.0.texels.len() == w;
            pool.with(
                fits,
                || (Row::new(w), Row::new(w)),
                |(above, below)| {
                    marks.fill(0);
                    let (y0, y1) = (b * band, (b * band + band).min(h));
                    // Row y0 − 1 belongs to the band above: only its pairs with row y0 count here.
                    if y0 > 0 {
                        test.decode(g, y0 - 1, above);
                    }
                    for y in y0..y1 {
                        test.decode(g, y, below);
                        let (done, rest) = marks.split_at_mut((y - y0) * w);
                        let here = &mut rest[..w];
                        test.right_pairs(below, here);
                        if y > 0 {
                            let marks_above = (y > y0).then(|| &mut done[(y - 1 - y0) * w..]);
                            test.down_pairs(above, below, marks_above, Some(here));
                        }
                        std::mem::swap(above, below);
                    }
                    // The pairs with the band below mark this band's last row.
                    if y1 < h {
                        test.decode(g, y1, below);
                        let last = &mut marks[(y1 - 1 - y0) * w..];
                        test.down_pairs(above, below, Some(last), None);
                    }
                    for (r, m) in rows.iter_mut().zip(marks.chunks(w)) {
                        *r = m.iter().fold(0, |a, &b| a | b);
                    }
                },
            )
        },
    );
}

/// Paints `color` on every sample within the discs of its marks, band by band in parallel,
/// each band into its own row of tiles.
fn paint(
    fb: &mut Framebuffer,
    marks: &[u8],
    rows: &[u8],
    discs: [(u8, &Disc); 2],
    color: Rgb,
    pool: &Pool<([ColumnDistances; 2], Spans)>,
) {
    let (w, h) = (fb.width as usize, fb.height as usize);
    let band = TILE as usize;
    let tiles_x = fb.tiles_x as usize;
    let discs = discs.map(|(bit, d)| (bit, d, d.k()));
    if discs.iter().all(|d| d.2.is_none()) || !rows.iter().any(|&r| r != 0) {
        return;
    }
    fb.tiles.par_chunks_mut(tiles_x).enumerate().for_each(|(b, tiles)| {
        let fits = |s: &([ColumnDistances; 2], Spans)| s.1.width() == w;
        let new = || ([ColumnDistances::default(), ColumnDistances::default()], Spans::new(w));
        pool.with(fits, new, |(cols, spans)| {
            let (y0, y1) = (b * band, (b * band + band).min(h));
            for (c, &(bit, _, k)) in cols.iter_mut().zip(&discs) {
                if let Some(k) = k {
                    c.compute(marks, rows, bit, w, h, (y0, y1), k);
                }
            }
            for y in y0..y1 {
                for (c, &(_, disc, k)) in cols.iter().zip(&discs) {
                    if k.is_some() {
                        if let Some(g) = c.row(y - y0) {
                            add_spans(g, disc, spans);
                        }
                    }
                }
                let j = y - y0;
                spans.drain(|x0, x1| {
                    for t in &mut tiles[x0 / TILE as usize..=(x1 - 1) / TILE as usize] {
                        let (tx0, tw) = (t.x0 as usize, t.width as usize);
                        let (a, b) = (x0.max(tx0), x1.min(tx0 + tw));
                        t.samples_mut().color[j * tw + a - tx0..j * tw + b - tx0].fill(color);
                    }
                });
            }
        })
    });
}
