//! The fast pixel loop over one tile: SIMD edge functions, a SIMD depth test before any
//! shading (and, for a masked material, [`Shader::kept_lanes`] before the depth write; for a
//! material that blends per fragment, [`Shader::alpha_lanes`]), and the pixels that pass
//! shaded one by one ([`PerPixel`]), packed into full lanes ([`Packed`]), each written
//! with its alpha, or, in an opaque draw of a [`LaneShader`], kept for one shading per
//! sample after the tile's last triangle ([`Deferred`]).

use super::bin::Chunk;
use super::edges::Edges;
use super::order::{Order, OrderScratch, Pass};
use super::reference::{depth_and_weights, fragment_alpha, write};
use super::setup::{Setup, SetupContext};
use crate::framebuffer::{Samples, Tile};
use crate::shading::{Attributes, LaneShader, Shader};
use crate::simd::{Int8, Kernel, Lane, Simd8, LANES};
use illume_lighting::Rgb;

/// Where the fast pixel loop sends the pixels of a triangle that passed the depth test.
pub(super) trait Sink<S: Shader, W: Simd8> {
    /// The pixels of the bits `k` of `bits`, of triangle `s` (lane k's sample: `at + k` for
    /// k < 4, `at_hi + k − 4` for the others, `at + 4 ≤ at_hi`), with perspective-correct
    /// barycentrics `b` and alpha `alpha` per lane; `opaque`: the draw is opaque (every
    /// alpha is 1, and the fragments replace the samples).
    #[allow(clippy::too_many_arguments)]
    fn span(
        &mut self,
        shader: &S,
        s: &Setup<S>,
        at: usize,
        at_hi: usize,
        bits: u32,
        b: [W; 3],
        alpha: W,
        opaque: bool,
        color: &mut [Rgb],
    );
    /// One pixel `at` (the 64-bit fallback loop).
    fn one(&mut self, shader: &S, s: &Setup<S>, at: usize, b: [f32; 3], alpha: f32, color: &mut [Rgb]);
    /// Shades and writes whatever is still waiting.
    fn flush(&mut self, shader: &S, color: &mut [Rgb]);
}

/// Shades each pixel as it comes, with [`Shader::fragment`].
pub(super) struct PerPixel;

impl<S: Shader, W: Simd8> Sink<S, W> for PerPixel {
    #[inline(always)]
    fn span(
        &mut self,
        shader: &S,
        s: &Setup<S>,
        at: usize,
        at_hi: usize,
        bits: u32,
        b: [W; 3],
        alpha: W,
        opaque: bool,
        color: &mut [Rgb],
    ) {
        // The eight fragments at once (per lane what Shader::fragment gives); an opaque
        // draw's written in one store of the lanes, a blended one's one by one.
        let c = shader.fragment_lanes(&s.face, &s.vary, b);
        if opaque {
            store_lanes(color, at, at_hi, bits, c);
            return;
        }
        let c = [c[0].array(), c[1].array(), c[2].array()];
        let alpha = alpha.array();
        let mut bits = bits;
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            write(color, lane_at(at, at_hi, k), Rgb::new(c[0][k], c[1][k], c[2][k]), alpha[k]);
        }
    }

    #[inline(always)]
    fn one(&mut self, shader: &S, s: &Setup<S>, at: usize, b: [f32; 3], alpha: f32, color: &mut [Rgb]) {
        write(color, at, shader.fragment(&s.face, &s.vary, b), alpha);
    }

    #[inline(always)]
    fn flush(&mut self, _shader: &S, _color: &mut [Rgb]) {}
}

/// For [`LaneShader`]s: the attributes are interpolated eight pixels at a time, the pixels
/// that passed are packed (from any number of triangles) into full lanes, and shaded
/// [`LANES`] at a time; colours are written (with each pixel's alpha) in the order the
/// pixels arrived.
pub(super) struct Packed<A: Attributes> {
    pub(super) attrs: A,
    pub(super) at: [usize; LANES],
    pub(super) alpha: [f32; LANES],
    pub(super) len: usize,
}

impl<A: Attributes> Packed<A> {
    /// An empty sink.
    pub(super) fn new() -> Packed<A> {
        Packed { attrs: A::empty(), at: [0; LANES], alpha: [1.0; LANES], len: 0 }
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn push_lane<S: LaneShader<Attributes<A::Lane> = A>>(
        &mut self,
        shader: &S,
        a: &A,
        k: usize,
        at: usize,
        alpha: f32,
        color: &mut [Rgb],
    ) {
        self.attrs.copy_lane(self.len, a, k);
        self.at[self.len] = at;
        self.alpha[self.len] = alpha;
        self.len += 1;
        if self.len == LANES {
            self.shade(shader, color);
        }
    }

    #[inline(always)]
    fn shade<S: LaneShader<Attributes<A::Lane> = A>>(&mut self, shader: &S, color: &mut [Rgb]) {
        // The lighting is the largest stage: one copy of it, out of line, serves every
        // place the loop sends full lanes from.
        A::Lane::call(Shade { packed: self, shader, color });
    }
}

/// [`Packed`]'s full (or last) lanes shaded and written, as a [`Kernel`].
struct Shade<'p, 's, 'c, A: Attributes, S> {
    packed: &'p mut Packed<A>,
    shader: &'s S,
    color: &'c mut [Rgb],
}

impl<A: Attributes, S: LaneShader<Attributes<A::Lane> = A>> Kernel<A::Lane> for Shade<'_, '_, '_, A, S> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let p = self.packed;
        // Spare lanes repeat the last pixel.
        let n = p.len;
        p.attrs.repeat_last(n);
        let c = self.shader.shade_lanes::<A::Lane>(p.attrs);
        let c = [c[0].array(), c[1].array(), c[2].array()];
        for (k, &at) in p.at[..n].iter().enumerate() {
            write(self.color, at, Rgb::new(c[0][k], c[1][k], c[2][k]), p.alpha[k]);
        }
        p.len = 0;
    }
}

impl<S: LaneShader, W: Simd8> Sink<S, W> for Packed<S::Attributes<W>> {
    #[inline(always)]
    fn span(
        &mut self,
        shader: &S,
        s: &Setup<S>,
        at: usize,
        at_hi: usize,
        bits: u32,
        b: [W; 3],
        alpha: W,
        _opaque: bool,
        color: &mut [Rgb],
    ) {
        let a = shader.attributes(&s.face, &s.vary, b);
        let alpha = alpha.array();
        let mut bits = bits;
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            self.push_lane(shader, &a, k, lane_at(at, at_hi, k), alpha[k], color);
        }
    }

    #[inline(always)]
    fn one(&mut self, shader: &S, s: &Setup<S>, at: usize, b: [f32; 3], alpha: f32, color: &mut [Rgb]) {
        let a = shader.attributes(&s.face, &s.vary, [W::splat(b[0]), W::splat(b[1]), W::splat(b[2])]);
        self.push_lane(shader, &a, 0, at, alpha, color);
    }

    #[inline(always)]
    fn flush(&mut self, shader: &S, color: &mut [Rgb]) {
        if self.len > 0 {
            self.shade(shader, color);
        }
    }
}

/// Samples per attribute plane of [`Deferred`]: a whole tile, and the seven more that the
/// last group's load of eight reads past it.
pub(super) const PLANE: usize = (crate::framebuffer::TILE * crate::framebuffer::TILE) as usize + LANES - 1;

/// A thread's buffers for [`Deferred`], kept from tile to tile.
#[derive(Default)]
pub(super) struct DeferredScratch {
    planes: Vec<f32>,
    covered: Vec<u8>,
}

/// For opaque draws of [`LaneShader`]s: each pixel that passes the depth test leaves its
/// attributes in tile-sized planes, over those of the fragment it hides; when the tile's
/// triangles are all drawn ([`Sink::flush`]) each covered sample is shaded once, eight
/// consecutive samples at a time. The colour is that of the last fragment that passed, as
/// when every fragment is shaded as it comes ([`Packed`]; the lanes are independent, so
/// which pixels share them does not change a bit), and a hidden fragment costs no lighting.
pub(super) struct Deferred<'b, A: Attributes> {
    /// `A::FLOATS` planes of [`PLANE`] floats: float j of sample i at `j·PLANE + i`.
    planes: &'b mut [f32],
    /// Bit k of byte g: sample `8g + k` holds a fragment's attributes; the tile's groups
    /// (`groups` bytes), then zeros that a run of lanes reaching past the tile's last
    /// sample (by up to a row and a group) can add nothing to.
    covered: &'b mut [u8],
    /// Groups of eight samples in the tile.
    groups: usize,
    attributes: std::marker::PhantomData<A>,
}

impl<'b, A: Attributes> Deferred<'b, A> {
    /// The sink for a tile of `samples` samples, in `scratch`.
    #[inline(always)]
    pub(super) fn new(scratch: &'b mut DeferredScratch, samples: usize) -> Deferred<'b, A> {
        let floats = A::FLOATS * PLANE;
        if scratch.planes.len() < floats {
            scratch.planes.resize(floats, 0.0);
        }
        let groups = samples.div_ceil(LANES);
        // Every sample a run of four that fits the planes starts at (`PLANE − 4` at most),
        // and the byte after it.
        let bytes = (PLANE - 4) / LANES + 2;
        if scratch.covered.len() < bytes {
            scratch.covered.resize(bytes, 0);
        }
        scratch.covered[..bytes].fill(0);
        Deferred {
            planes: &mut scratch.planes[..floats],
            covered: &mut scratch.covered[..bytes],
            groups,
            attributes: std::marker::PhantomData,
        }
    }

    #[inline(always)]
    fn keep(&mut self, a: &A, k: usize, at: usize) {
        a.store_lane(k, self.planes, PLANE, at);
        self.covered[at / LANES] |= 1 << (at % LANES);
    }

    /// Samples `at..at + 4` covered where bits 0–3 of `nibble` are set (`at + 4 ≤ PLANE`).
    #[inline(always)]
    fn cover(&mut self, nibble: u32, at: usize) {
        let g = at / LANES;
        let bits = (nibble & 0xf) << (at % LANES);
        self.covered[g] |= bits as u8;
        self.covered[g + 1] |= (bits >> LANES) as u8;
    }
}

impl<S: LaneShader, W: Simd8> Sink<S, W> for Deferred<'_, S::Attributes<W>> {
    #[inline(always)]
    fn span(
        &mut self,
        shader: &S,
        s: &Setup<S>,
        at: usize,
        at_hi: usize,
        bits: u32,
        b: [W; 3],
        _alpha: W,
        _opaque: bool,
        _color: &mut [Rgb],
    ) {
        let a = shader.attributes(&s.face, &s.vary, b);
        if at_hi + 4 <= PLANE {
            // Both runs of four lie in the planes: each plane's eight samples in one select
            // (the other lanes' samples written back as they were).
            a.store_lanes(mask_of::<W>(bits), self.planes, PLANE, at, at_hi);
            self.cover(bits, at);
            self.cover(bits >> 4, at_hi);
            return;
        }
        let mut bits = bits;
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            self.keep(&a, k, lane_at(at, at_hi, k));
        }
    }

    #[inline(always)]
    fn one(&mut self, shader: &S, s: &Setup<S>, at: usize, b: [f32; 3], _alpha: f32, _color: &mut [Rgb]) {
        let a = shader.attributes(&s.face, &s.vary, [W::splat(b[0]), W::splat(b[1]), W::splat(b[2])]);
        self.keep(&a, 0, at);
    }

    #[inline(always)]
    fn flush(&mut self, shader: &S, color: &mut [Rgb]) {
        W::call(ShadeTile { sink: self, shader, color });
    }
}

/// [`Deferred`]'s covered samples shaded and written, as a [`Kernel`] (the lighting, out of
/// line, once per tile).
struct ShadeTile<'d, 'b, 's, 'c, A: Attributes, S> {
    sink: &'d mut Deferred<'b, A>,
    shader: &'s S,
    color: &'c mut [Rgb],
}

impl<A: Attributes, S: LaneShader<Attributes<A::Lane> = A>> Kernel<A::Lane>
    for ShadeTile<'_, '_, '_, '_, A, S>
{
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let d = self.sink;
        for (g, &m) in d.covered[..d.groups].iter().enumerate() {
            if m == 0 {
                continue;
            }
            let at = g * LANES;
            let mut a = A::load(d.planes, PLANE, at);
            if m != 0xff {
                // The lanes of no fragment (and those past the tile's end) repeat a covered
                // one, as Packed's spare lanes repeat a pixel: every lane shades a real
                // fragment's attributes.
                let first = m.trailing_zeros() as usize;
                let src = a;
                for k in 0..LANES {
                    if m >> k & 1 == 0 {
                        a.copy_lane(k, &src, first);
                    }
                }
            }
            let c = self.shader.shade_lanes::<A::Lane>(a);
            // Bits past the tile's last sample are never set.
            store_lanes(self.color, at, at + 4, u32::from(m), c);
        }
    }
}

/// The fast pixel loop: rows of [`LANES`] pixels with 32-bit SIMD edge functions where the
/// triangle's values fit (nearly always; else the 64-bit scalar loop), a SIMD depth test
/// before any shading, and the pixels that pass handed to `sink`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn raster_tile<S: Shader, W: Simd8, K: Sink<S, W>>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    tile: &mut Tile,
    index: usize,
    chunks: &[Chunk<S>],
    opacity: f32,
    sink: &mut K,
    scratch: &mut OrderScratch,
) {
    let rect = [tile.x0, tile.y0, tile.x0 + tile.width - 1, tile.y0 + tile.height - 1];
    let (tx0, ty0, tw) = (tile.x0, tile.y0, tile.width);
    let mut order = Order::new(scratch, tile.width, tile.height);
    let Samples { depth, color } = tile.samples_mut();
    // Blended (transparent) draws test depth but do not write it; those that blend per
    // fragment take each fragment's alpha from the shader.
    let per_fragment = shader.blends();
    let opaque = opacity >= 1.0 && !per_fragment;
    let masks = shader.masks();
    // Opaque draws with back faces in the tile take the front faces first, then the back
    // faces (the same image: see `order`); the others take every triangle in submission
    // order.
    let two = opaque && chunks.iter().any(|c| c.has_backs(index));
    let passes: &[Pass] = if two { &[Pass::Front, Pass::Back] } else { &[Pass::All] };
    for &pass in passes {
        if pass == Pass::Back {
            order.start_second_pass();
        }
        // The submission order of the chunk's first triangle.
        let mut first = 0u32;
        for chunk in chunks {
            let mut triangles = chunk.triangles(index, pass);
            let at = [tx0, ty0];
            while let Some((t, bbox, z)) =
                triangles.next(ctx, |b, z| skipped(&mut order, depth, pass, rect, at, b, z))
            {
                if skipped(&mut order, depth, pass, rect, at, bbox, z) {
                    continue;
                }
                let x0 = bbox[0].max(rect[0]);
                let x1 = bbox[2].min(rect[2]);
                let y0 = bbox[1].max(rect[1]);
                let y1 = bbox[3].min(rect[3]);
                // (A back face that waited for its tile, and is not hidden here: set up now.)
                let mut set_up = None;
                let Some(s) = chunk.triangle(t, shader, ctx, &mut set_up) else {
                    continue;
                };
                let e = &s.edges;
                let submitted = first + chunk.order(t);
                // The last lane the rows reach: x0 + 8k − 1 ≥ x1.
                let x_end = x0 + ((x1 - x0) / LANES as i32 + 1) * LANES as i32 - 1;
                if !e.small && !fits_i32(e, [x0, y0, x_end, y1]) {
                    // The exact 64-bit loop (`for_each_covered`'s walk, written out here: as a
                    // closure it was left out of line, and out of the AVX2 function).
                    let mut row = e.at(x0, y0);
                    for y in y0..=y1 {
                        let mut ev = row;
                        for x in x0..=x1 {
                            if (ev[0] | ev[1] | ev[2]) >= 0 {
                                let idx = ((y - ty0) * tw + (x - tx0)) as usize;
                                let (z, b) = depth_and_weights(s, e.weights(ev));
                                let nearer = z < depth[idx]
                                    || (pass == Pass::Back
                                        && z == depth[idx]
                                        && order.wins_tie(idx, z, submitted, |i, d| {
                                            first_owner(shader, ctx, chunks, index, [tx0, ty0, tw], i, d)
                                        }));
                                if nearer && (!masks || shader.kept(&s.face, &s.vary, b)) {
                                    let alpha = fragment_alpha(shader, s, b, opacity, per_fragment);
                                    if opaque {
                                        depth[idx] = z;
                                        match pass {
                                            Pass::Front => order.claim_one(idx),
                                            Pass::Back => order.release_one(idx),
                                            Pass::All => {}
                                        }
                                        sink.one(shader, s, idx, b, alpha, color);
                                    } else if alpha > 0.0 {
                                        // α = 0 (or NaN) leaves the sample as it was.
                                        sink.one(shader, s, idx, b, alpha, color);
                                    }
                                }
                            }
                            ev[0] += e.step_x[0];
                            ev[1] += e.step_x[1];
                            ev[2] += e.step_x[2];
                        }
                        row[0] += e.step_y[0];
                        row[1] += e.step_y[1];
                        row[2] += e.step_y[2];
                    }
                    continue;
                }
                let mut group = Group {
                    shader,
                    ctx,
                    chunks,
                    index,
                    tile: [tx0, ty0, tw],
                    s,
                    depth: &mut *depth,
                    color: &mut *color,
                    sink: &mut *sink,
                    order: &mut order,
                    pass,
                    submitted,
                    inv_area2: W::splat(e.inv_area2),
                    bias: [W::Int::splat(e.bias[0]), W::Int::splat(e.bias[1]), W::Int::splat(e.bias[2])],
                    sz: [W::splat(s.z[0]), W::splat(s.z[1]), W::splat(s.z[2])],
                    siw: [W::splat(s.inv_w[0]), W::splat(s.inv_w[1]), W::splat(s.inv_w[2])],
                    opacity,
                    opaque,
                    masks,
                    per_fragment,
                };
                let mut row = e.at(x0, y0);
                if x1 - x0 < 4 && y1 > y0 && tw >= 4 {
                    // The small-triangle path: at most four columns, taken two rows at a time, so
                    // that a triangle a few pixels across fills the lanes (a 3×3 box is two groups
                    // where rows of eight take three).
                    let (sx, sy) = (e.step_x.map(|v| v as i32), e.step_y.map(|v| v as i32));
                    let quad: [W::Int; 3] =
                        [quad_offsets(sx[0], sy[0]), quad_offsets(sx[1], sy[1]), quad_offsets(sx[2], sy[2])];
                    let cols = (1u32 << (x1 - x0 + 1)) - 1;
                    let mut y = y0;
                    while y <= y1 {
                        let lanes = if y < y1 { cols | cols << 4 } else { cols };
                        let ev = offset_by::<W::Int>(row, &quad);
                        let inside = inside_of::<W>(&ev) & lanes;
                        if inside != 0 {
                            let at = ((y - ty0) * tw + (x0 - tx0)) as usize;
                            group.run(ev, inside, at, at + tw as usize);
                        }
                        row[0] += 2 * e.step_y[0];
                        row[1] += 2 * e.step_y[1];
                        row[2] += 2 * e.step_y[2];
                        y += 2;
                    }
                    continue;
                }
                let lane_step: [W::Int; 3] = [
                    lane_multiples(e.step_x[0] as i32),
                    lane_multiples(e.step_x[1] as i32),
                    lane_multiples(e.step_x[2] as i32),
                ];
                for y in y0..=y1 {
                    let row_at = (y - ty0) * tw - tx0;
                    let mut ex = row;
                    let mut x = x0;
                    while x <= x1 {
                        let n = ((x1 - x + 1) as usize).min(LANES);
                        let ev = offset_by::<W::Int>(ex, &lane_step);
                        let inside = inside_of::<W>(&ev) & ((1u32 << n) - 1);
                        ex[0] += e.step_x[0] * LANES as i64;
                        ex[1] += e.step_x[1] * LANES as i64;
                        ex[2] += e.step_x[2] * LANES as i64;
                        let at = (row_at + x) as usize;
                        x += LANES as i32;
                        if inside != 0 {
                            // A row of eight: lanes 4–7 follow lanes 0–3, which the group's code,
                            // inlined here, can see (its two loads and stores of four depths are
                            // contiguous).
                            group.run(ev, inside, at, at + 4);
                        }
                    }
                    row[0] += e.step_y[0];
                    row[1] += e.step_y[1];
                    row[2] += e.step_y[2];
                }
            }
            first += chunk.triangles;
        }
    }
    sink.flush(shader, color);
}

/// Whether a triangle's pixel box `bbox` misses the tile's `rect` (whose first sample is at
/// `at`), or in the second pass the coarse depth test rejects every pixel of it for corner
/// depths `z`.
#[inline(always)]
fn skipped(
    order: &mut Order,
    depth: &[f32],
    pass: Pass,
    rect: [i32; 4],
    at: [i32; 2],
    bbox: [i32; 4],
    z: [f32; 3],
) -> bool {
    let (x0, x1) = (bbox[0].max(rect[0]), bbox[2].min(rect[2]));
    let (y0, y1) = (bbox[1].max(rect[1]), bbox[3].min(rect[3]));
    x0 > x1
        || y0 > y1
        || (pass == Pass::Back && order.hidden(depth, z, [x0 - at[0], y0 - at[1], x1 - at[0], y1 - at[1]]))
}

/// One triangle's pixel groups in one tile: what the pixel loop needs of the triangle and
/// the tile (a struct, not a closure, so that it is inlined, with the rest of the loop, into
/// each instruction set's instance of it; for the same reason the lane values here are
/// built element by element, not with `array::map`, whose closures LLVM may leave out of
/// line, and out of the AVX2 function).
struct Group<'t, 'a, 'o, S: Shader, W: Simd8, K> {
    shader: &'a S,
    /// What a tie's lookup of the first pass's writer reads ([`first_owner`]): the setup
    /// context, the tile's chunks, its index and (x0, y0, width).
    ctx: &'a SetupContext<'a, S::Vertex>,
    chunks: &'a [Chunk<S>],
    index: usize,
    tile: [i32; 3],
    s: &'a Setup<S>,
    depth: &'t mut [f32],
    color: &'t mut [Rgb],
    sink: &'t mut K,
    order: &'t mut Order<'o>,
    /// The pass drawing the triangle, and its submission order.
    pass: Pass,
    submitted: u32,
    inv_area2: W,
    bias: [W::Int; 3],
    sz: [W; 3],
    siw: [W; 3],
    opacity: f32,
    opaque: bool,
    masks: bool,
    per_fragment: bool,
}

impl<S: Shader, W: Simd8, K: Sink<S, W>> Group<'_, '_, '_, S, W, K> {
    /// One group of eight pixels: lanes 0–3 at `at + k`, lanes 4–7 at `at_hi + k − 4` (a
    /// row of eight: at_hi = at + 4; two rows of four: the next row's), with the biased
    /// edge values `ev` and the lanes inside the triangle, `inside` (≠ 0).
    #[inline(always)]
    fn run(&mut self, ev: [W::Int; 3], inside: u32, at: usize, at_hi: usize) {
        let s = self.s;
        // The fill-rule bias added back: weights that sum to one (Edges::weights).
        let l: [W; 3] = [
            (ev[0] + self.bias[0]).to_float() * self.inv_area2,
            (ev[1] + self.bias[1]).to_float() * self.inv_area2,
            (ev[2] + self.bias[2]).to_float() * self.inv_area2,
        ];
        let z = l[0] * self.sz[0] + l[1] * self.sz[1] + l[2] * self.sz[2];
        // The eight depths, two loads of four; where one would pass the tile's end,
        // the lanes inside one by one (and zeros).
        let lo = self.depth.get(at..at + 4);
        let hi = self.depth.get(at_hi..at_hi + 4);
        let whole = lo.is_some() && hi.is_some();
        let d = match (lo, hi) {
            (Some(lo), Some(hi)) => W::new([lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]]),
            _ => W::new(std::array::from_fn(|k| {
                if inside >> k & 1 == 1 {
                    self.depth[lane_at(at, at_hi, k)]
                } else {
                    0.0
                }
            })),
        };
        let nearer = z.lt(d).bitmask();
        let mut pass = inside & nearer;
        if self.pass == Pass::Back {
            // A fragment at the sample's own depth replaces it where, in submission order,
            // it would have come first (rare: an exact tie).
            let tie = inside & !nearer & W::and(z.ge(d), d.ge(z)).bitmask();
            if tie != 0 {
                let (shader, ctx, chunks, index, tile) =
                    (self.shader, self.ctx, self.chunks, self.index, self.tile);
                pass |= self.order.ties_won(tie, at, at_hi, d.array(), self.submitted, |i, d| {
                    first_owner(shader, ctx, chunks, index, tile, i, d)
                });
            }
        }
        if pass == 0 {
            return;
        }
        let q = [l[0] * self.siw[0], l[1] * self.siw[1], l[2] * self.siw[2]];
        let inv_sum = W::splat(1.0) / (q[0] + q[1] + q[2]);
        let b = [q[0] * inv_sum, q[1] * inv_sum, q[2] * inv_sum];
        // Discarded fragments (alpha masks) leave depth as it was.
        let pass = if self.masks { pass & self.shader.kept_lanes(&s.face, &s.vary, b) } else { pass };
        if pass == 0 {
            return;
        }
        let alpha = if self.per_fragment {
            W::splat(self.opacity) * self.shader.alpha_lanes(&s.face, &s.vary, b)
        } else {
            W::splat(self.opacity)
        };
        // α = 0 leaves the sample as it was.
        let pass = if self.opaque { pass } else { pass & alpha.gt(W::splat(0.0)).bitmask() };
        if pass == 0 {
            return;
        }
        if self.opaque && whole {
            // Two stores of four: the passing lanes' z, the others' depth as it was
            // read (lanes past the row's end are the next row's samples, written back
            // unchanged; the tile is this thread's alone).
            let mask = mask_of::<W>(pass);
            let new = W::select(mask, z, d).array();
            self.depth[at..at + 4].copy_from_slice(&new[..4]);
            self.depth[at_hi..at_hi + 4].copy_from_slice(&new[4..]);
            match self.pass {
                Pass::Front => self.order.claim(pass, at, at_hi),
                Pass::Back => self.order.release(pass, at, at_hi),
                Pass::All => {}
            }
        } else if self.opaque {
            let z = z.array();
            let mut bits = pass;
            while bits != 0 {
                let k = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let i = lane_at(at, at_hi, k);
                self.depth[i] = z[k];
                match self.pass {
                    Pass::Front => self.order.claim_one(i),
                    Pass::Back => self.order.release_one(i),
                    Pass::All => {}
                }
            }
        }
        self.sink.span(self.shader, s, at, at_hi, pass, b, alpha, self.opaque, self.color);
    }
}

/// The submission order of the first-pass triangle whose fragment at sample `at` of tile
/// `index` (at `tile` = x0, y0, width) has depth `d`: the first front face in submission
/// order that covers the sample at that depth (and keeps it, for a masked material), which
/// is the one the strict depth test let write it. Looked up only where a second-pass
/// fragment ties a first-pass one; the same edge values and the same arithmetic as the
/// pixel loops (which the reference loop's comparisons hold to it), so the same depth.
#[cold]
#[inline(never)]
fn first_owner<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    chunks: &[Chunk<S>],
    index: usize,
    tile: [i32; 3],
    at: usize,
    d: f32,
) -> u32 {
    let (x, y) = (tile[0] + at as i32 % tile[2], tile[1] + at as i32 / tile[2]);
    let masks = shader.masks();
    let mut first = 0u32;
    for chunk in chunks {
        let mut triangles = chunk.triangles(index, Pass::Front);
        while let Some((t, bbox, _)) = triangles.next(ctx, |_, _| false) {
            if x < bbox[0] || x > bbox[2] || y < bbox[1] || y > bbox[3] {
                continue;
            }
            let mut set_up = None;
            let Some(s) = chunk.triangle(t, shader, ctx, &mut set_up) else {
                continue;
            };
            let ev = s.edges.at(x, y);
            if (ev[0] | ev[1] | ev[2]) < 0 {
                continue;
            }
            let (z, b) = depth_and_weights(s, s.edges.weights(ev));
            if z == d && (!masks || shader.kept(&s.face, &s.vary, b)) {
                return first + chunk.order(t);
            }
        }
        first += chunk.triangles;
    }
    // (Not reached where the first pass wrote the sample; the tie is then not won.)
    0
}

/// The colours `c` of the lanes set in `bits` written over samples `lane_at(at, at_hi, k)`
/// of `color` (`at + 4 ≤ at_hi`): in one interleaving store of the eight lanes
/// ([`Simd8::store_rgb`]) where both runs of four samples lie in the tile, which the other
/// lanes' samples leave as they were; else lane by lane.
#[inline(always)]
fn store_lanes<W: Simd8>(color: &mut [Rgb], at: usize, at_hi: usize, bits: u32, c: [W; 3]) {
    let [r, g, b] = c;
    let samples = triples(color);
    if at_hi + 4 <= samples.len() {
        let (first, second) = samples.split_at_mut(at_hi);
        if let (Some(lo), Some(hi)) = (first[at..].first_chunk_mut::<4>(), second.first_chunk_mut::<4>()) {
            W::store_rgb(r, g, b, bits, lo, hi);
            return;
        }
    }
    let (r, g, b) = (r.array(), g.array(), b.array());
    let mut bits = bits;
    while bits != 0 {
        let k = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        samples[lane_at(at, at_hi, k)] = [r[k], g[k], b[k]];
    }
}

/// The colours as triples of floats, `[r, g, b]`.
#[allow(unsafe_code)]
#[inline(always)]
fn triples(color: &mut [Rgb]) -> &mut [[f32; 3]] {
    const _: () = assert!(std::mem::size_of::<Rgb>() == 12 && std::mem::align_of::<Rgb>() == 4);
    // SAFETY: `Rgb<f32>` is `repr(C)` over three `f32` fields with no padding (its size
    // is checked above), which is the layout of `[f32; 3]`; the slice keeps the length
    // and the exclusive borrow of `color`.
    unsafe { std::slice::from_raw_parts_mut(color.as_mut_ptr().cast::<[f32; 3]>(), color.len()) }
}

/// The lanes where all three edge values are ≥ 0, as bits.
#[inline(always)]
fn inside_of<W: Simd8>(ev: &[W::Int; 3]) -> u32 {
    (ev[0] | ev[1] | ev[2]).gt(W::Int::splat(-1)).bits_to_float().bitmask()
}

/// Each edge's value splatted plus its lane offsets (32-bit: the loop checked they fit).
#[inline(always)]
fn offset_by<I: Int8>(e: [i64; 3], offsets: &[I; 3]) -> [I; 3] {
    [
        I::splat(e[0] as i32) + offsets[0],
        I::splat(e[1] as i32) + offsets[1],
        I::splat(e[2] as i32) + offsets[2],
    ]
}

/// The sample of lane `k` in a group whose lanes 0–3 start at `at` and 4–7 at `at_hi`.
#[inline(always)]
fn lane_at(at: usize, at_hi: usize, k: usize) -> usize {
    if k < 4 {
        at + k
    } else {
        at_hi + k - 4
    }
}

/// The edge-value offsets of two rows of four: lane k at column `k mod 4`, row `k / 4`,
/// `(k mod 4)·sx + (k / 4)·sy`, wrapping as i32 arithmetic does; from three masked splats
/// (SSE2 has no 32-bit lane multiply; the emulated one costs several shuffles).
#[inline(always)]
fn quad_offsets<I: Int8>(sx: i32, sy: i32) -> I {
    let col_bit0 = I::new([0, -1, 0, -1, 0, -1, 0, -1]);
    let col_bit1 = I::new([0, 0, -1, -1, 0, 0, -1, -1]);
    let row = I::new([0, 0, 0, 0, -1, -1, -1, -1]);
    (I::splat(sx) & col_bit0) + (I::splat(sx.wrapping_mul(2)) & col_bit1) + (I::splat(sy) & row)
}

/// `[0, s, 2s, …, 7s]`, wrapping as a 32-bit multiply would: a row of eight is two rows of
/// four whose second starts 4s further.
#[inline(always)]
fn lane_multiples<I: Int8>(s: i32) -> I {
    quad_offsets(s, s.wrapping_mul(4))
}

/// The lanes whose bit is set in `bits` (bit k: lane k), as a float mask.
#[inline(always)]
fn mask_of<W: Simd8>(bits: u32) -> W {
    let lane_bit = W::Int::new([1, 2, 4, 8, 16, 32, 64, 128]);
    (W::Int::splat(bits as i32) & lane_bit).eq(lane_bit).bits_to_float()
}

/// Whether the edge values over the rectangle `r` (inclusive) fit the 32-bit lanes: an
/// edge function is linear, so its extremes are at the corners; 2^30 leaves room for the
/// lane offsets `k·∂E/∂x`, differences of two such values.
#[inline(always)]
pub(super) fn fits_i32(e: &Edges, r: [i32; 4]) -> bool {
    const LIMIT: i64 = 1 << 30;
    // The corners from the first, by the steps across the width and height.
    let (w, h) = ((r[2] - r[0]) as i64, (r[3] - r[1]) as i64);
    let first = e.at(r[0], r[1]);
    (0..3).all(|i| {
        let (a, dx, dy) = (first[i], e.step_x[i] * w, e.step_y[i] * h);
        a.abs() < LIMIT && (a + dx).abs() < LIMIT && (a + dy).abs() < LIMIT && (a + dx + dy).abs() < LIMIT
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `check::<W>()` on the portable lanes and, where the CPU has them, the AVX2 lanes.
    fn on_every_lane_type(check: impl Fn(&dyn Fn() -> LaneCheck)) {
        check(&|| LaneCheck::of::<crate::simd::F32x8>());
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2::Avx2::detect().is_some() {
            check(&|| LaneCheck::of::<crate::simd::avx2::F32x8Avx2>());
        }
    }

    /// The lane functions under test, for one lane type, with integer lanes read back as arrays.
    struct LaneCheck {
        lane_multiples: fn(i32) -> [i32; 8],
        quad_offsets: fn(i32, i32) -> [i32; 8],
        mask_of: fn(u32) -> (u32, [f32; 8]),
    }

    impl LaneCheck {
        fn of<W: Simd8>() -> LaneCheck {
            fn ints<W: Simd8>(v: W::Int) -> [i32; 8] {
                v.bits_to_float().array().map(|f| f.to_bits() as i32)
            }
            LaneCheck {
                lane_multiples: |s| ints::<W>(lane_multiples::<W::Int>(s)),
                quad_offsets: |sx, sy| ints::<W>(quad_offsets::<W::Int>(sx, sy)),
                mask_of: |bits| {
                    let m = mask_of::<W>(bits);
                    (m.bitmask(), W::select(m, W::splat(1.0), W::splat(2.0)).array())
                },
            }
        }
    }

    #[test]
    fn lane_multiples_are_the_lane_index_times_the_step() {
        on_every_lane_type(|lanes| {
            for s in [0, 1, -1, 7, -256, 123_456, i32::MAX, i32::MIN, 1 << 29] {
                let want: [i32; 8] = std::array::from_fn(|k| (k as i32).wrapping_mul(s));
                assert_eq!((lanes().lane_multiples)(s), want, "step {s}");
            }
        });
    }

    #[test]
    fn quad_offsets_are_column_times_step_x_plus_row_times_step_y() {
        on_every_lane_type(|lanes| {
            for (sx, sy) in
                [(0, 0), (1, 256), (-7, 3), (123_456, -98_765), (i32::MAX, i32::MIN), (1 << 29, -(1 << 30))]
            {
                let want: [i32; 8] = std::array::from_fn(|k| {
                    ((k % 4) as i32).wrapping_mul(sx).wrapping_add(((k / 4) as i32).wrapping_mul(sy))
                });
                assert_eq!((lanes().quad_offsets)(sx, sy), want, "steps {sx}, {sy}");
            }
        });
    }

    /// A small triangle's edge values fit the lanes over its bounding box widened by a row
    /// of lanes, wherever it is (up to the guard band) and however it is oriented, up to the
    /// span bound: so the pixel loop may skip the check for it.
    #[test]
    fn small_triangles_fit_the_lanes_without_a_check() {
        use super::super::edges::{ONE, SMALL_SPAN};
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = |n: i64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % n as u64) as i64
        };
        let size = 1 << 16;
        let mut small = 0;
        for i in 0..200_000 {
            // Corners in a box of span up to SMALL_SPAN (the extremes every eighth time).
            let span = if i % 8 == 0 { SMALL_SPAN } else { 1 + next(SMALL_SPAN) };
            let (ox, oy) = (next((size as i64 - 65) * ONE), next((size as i64 - 65) * ONE));
            let corner = |next: &mut dyn FnMut(i64) -> i64| {
                if i % 8 == 0 {
                    [ox + [0, span][next(2) as usize], oy + [0, span][next(2) as usize]]
                } else {
                    [ox + next(span + 1), oy + next(span + 1)]
                }
            };
            let p = [corner(&mut next), corner(&mut next), corner(&mut next)];
            let Some(e) = Edges::new(p, size, size) else { continue };
            assert!(e.small, "{p:?}");
            small += 1;
            let [x0, y0, x1, y1] = e.bbox;
            assert!(fits_i32(&e, [x0, y0, x1 + LANES as i32 - 1, y1]), "{p:?}");
        }
        assert!(small > 100_000, "{small} triangles tested");
        // Past the span, not small.
        let wide = Edges::new([[0, 0], [SMALL_SPAN + 1, 0], [0, ONE * 4]], size, size).unwrap();
        assert!(!wide.small);
    }

    #[test]
    fn mask_of_sets_exactly_the_lanes_of_the_bits() {
        on_every_lane_type(|lanes| {
            for bits in 0..256u32 {
                let (bitmask, picked) = (lanes().mask_of)(bits);
                assert_eq!(bitmask, bits);
                for (k, v) in picked.iter().enumerate() {
                    assert_eq!(*v, if bits >> k & 1 == 1 { 1.0 } else { 2.0 });
                }
            }
        });
    }
}
