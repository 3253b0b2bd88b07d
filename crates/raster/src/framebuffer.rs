//! The framebuffer: colour and depth in square tiles, resolved to an [`Image`].
//!
//! The render target is cut into [`TILE`]×[`TILE`] tiles, each owning its colour and depth
//! samples, so that tiles are rasterized in parallel with no sharing and no locks. With
//! supersampling (`samples = s²`) the tiles hold `s×s` samples per output pixel on an
//! ordered grid, and [`Framebuffer::resolve`] averages them in linear space.

use crate::pipeline::buffers::Buffers;
use illume_lighting::Rgb;
use rayon::prelude::*;

/// Tile edge length in samples.
pub const TILE: i32 = 64;

/// One tile's samples.
pub struct Tile {
    /// Left edge, in samples.
    pub x0: i32,
    /// Top edge, in samples.
    pub y0: i32,
    /// Width in samples (≤ TILE at the right border).
    pub width: i32,
    /// Height in samples.
    pub height: i32,
    /// Linear colour, row-major.
    color: Vec<Rgb>,
    /// Depth in [0, 1] (0 at the near plane); `+inf` where nothing was drawn.
    depth: Vec<f32>,
    /// `Some(c)` while every sample is known to hold colour `c` at infinite depth: cleared,
    /// and nothing drawn into it since. [`Framebuffer::clear`] skips such a tile when it is
    /// asked for the same colour, so frame after frame only the tiles that were drawn into
    /// are cleared again. Kept by the type: the samples are written only through
    /// [`Tile::samples_mut`], which clears it.
    blank: Option<Rgb>,
    /// Whether the samples are still to be written with `blank`'s colour and infinite
    /// depth: a tile cleared by [`Framebuffer::clear_lazily`] and not written since. The
    /// thread that first writes the tile fills it ([`Tile::samples_mut`]), right before it
    /// draws, so the samples are in that core's cache when the pixel loop reads them;
    /// [`Framebuffer::settle`] fills the tiles that nothing wrote. Only a frame in progress
    /// has such tiles ([`render_samples_into`](crate::render_samples_into) settles before it
    /// returns), so no caller of this crate sees one.
    unfilled: bool,
}

/// A tile's samples, open for writing (see [`Tile::samples_mut`]).
pub struct Samples<'a> {
    /// Depth, row-major.
    pub depth: &'a mut [f32],
    /// Linear colour, row-major.
    pub color: &'a mut [Rgb],
}

impl Tile {
    /// Linear colour, row-major.
    #[inline]
    pub fn color(&self) -> &[Rgb] {
        debug_assert!(!self.unfilled, "a lazily cleared tile read before Framebuffer::settle");
        &self.color
    }

    /// Depth, row-major: in [0, 1] (0 at the near plane), `+inf` where nothing was drawn.
    #[inline]
    pub fn depth(&self) -> &[f32] {
        debug_assert!(!self.unfilled, "a lazily cleared tile read before Framebuffer::settle");
        &self.depth
    }

    /// Whether the tile is known to hold only the background at infinite depth: cleared
    /// and not written since.
    #[inline]
    pub fn is_blank(&self) -> bool {
        self.blank.is_some()
    }

    /// The samples, for writing (filled first where they are still to be, see
    /// [`Framebuffer::clear_lazily`]): the tile is no longer known to be blank.
    #[inline]
    pub(crate) fn samples_mut(&mut self) -> Samples<'_> {
        self.fill();
        self.blank = None;
        Samples { depth: &mut self.depth, color: &mut self.color }
    }

    /// Writes the background and infinite depth where a lazy clear left that to do.
    #[inline]
    fn fill(&mut self) {
        if self.unfilled {
            let background = self.blank.expect("an unfilled tile is blank");
            self.color.fill(background);
            self.depth.fill(f32::INFINITY);
            self.unfilled = false;
        }
    }
}

/// Whether two colours are the same bit for bit (so that −0 and +0 differ, as they do in
/// the image).
#[inline]
fn same_bits(a: Rgb, b: Rgb) -> bool {
    a.r.to_bits() == b.r.to_bits() && a.g.to_bits() == b.g.to_bits() && a.b.to_bits() == b.b.to_bits()
}

/// A linear-light RGB image, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height` linear colours, unclamped.
    pub pixels: Vec<Rgb>,
}

impl Image {
    /// The pixel at column `x`, row `y` (0 at the top).
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> Rgb {
        self.pixels[(y * self.width + x) as usize]
    }
}

/// All tiles of the render target.
pub struct Framebuffer {
    /// Width in samples.
    pub width: i32,
    /// Height in samples.
    pub height: i32,
    /// Tiles per row.
    pub tiles_x: i32,
    /// Tiles per column.
    pub tiles_y: i32,
    /// Row-major tiles; written only inside this crate, so that which tiles are blank is
    /// known (see [`Framebuffer::tiles`]).
    pub(crate) tiles: Vec<Tile>,
    /// The draws' buffers, kept from one draw into this target to the next.
    pub(crate) buffers: Buffers,
}

impl Framebuffer {
    /// A `width × height`-sample target cleared to `background` and infinite depth.
    pub fn new(width: i32, height: i32, background: Rgb) -> Framebuffer {
        let tiles_x = (width + TILE - 1) / TILE;
        let tiles_y = (height + TILE - 1) / TILE;
        let mut tiles = Vec::with_capacity((tiles_x * tiles_y) as usize);
        for ty in 0..tiles_y {
            for tx in 0..tiles_x {
                let (x0, y0) = (tx * TILE, ty * TILE);
                let w = TILE.min(width - x0);
                let h = TILE.min(height - y0);
                let n = (w * h) as usize;
                tiles.push(Tile {
                    x0,
                    y0,
                    width: w,
                    height: h,
                    color: vec![background; n],
                    depth: vec![f32::INFINITY; n],
                    blank: Some(background),
                    unfilled: false,
                });
            }
        }
        Framebuffer { width, height, tiles_x, tiles_y, tiles, buffers: Buffers::default() }
    }

    /// The tiles, row-major (`ty · tiles_x + tx`), each with its samples row-major.
    pub fn tiles(&self) -> &[Tile] {
        &self.tiles
    }

    /// The tile holding sample (x, y).
    #[inline]
    fn tile_at(&self, x: i32, y: i32) -> &Tile {
        &self.tiles[((y / TILE) * self.tiles_x + x / TILE) as usize]
    }

    /// One sample's colour.
    #[inline]
    pub fn sample(&self, x: i32, y: i32) -> Rgb {
        let t = self.tile_at(x, y);
        t.color()[((y - t.y0) * t.width + (x - t.x0)) as usize]
    }

    /// One sample's depth.
    #[inline]
    pub fn depth(&self, x: i32, y: i32) -> f32 {
        let t = self.tile_at(x, y);
        t.depth()[((y - t.y0) * t.width + (x - t.x0)) as usize]
    }

    /// Every sample's colour, row-major (`y · width + x`).
    pub fn colors(&self) -> Vec<Rgb> {
        let mut out = vec![Rgb::BLACK; (self.width * self.height) as usize];
        out.par_chunks_mut(self.width as usize).enumerate().for_each(|(y, row)| {
            for (x, c) in row.iter_mut().enumerate() {
                *c = self.sample(x as i32, y as i32);
            }
        });
        out
    }

    /// Clears every sample to `background` and infinite depth, keeping the allocation (for
    /// rendering frame after frame). Tiles still blank in that colour are left as they are.
    pub fn clear(&mut self, background: Rgb) {
        self.clear_lazily(background);
        self.settle();
    }

    /// [`Framebuffer::clear`], leaving the samples of each tile to be written by the thread
    /// that next draws into it, right before it does (or by [`Framebuffer::settle`]): the
    /// drawing thread then finds them in its cache, where a clear ahead of the draw had
    /// them written back to memory and read again. Nothing may read the samples before
    /// [`Framebuffer::settle`].
    pub(crate) fn clear_lazily(&mut self, background: Rgb) {
        for t in &mut self.tiles {
            if !t.blank.is_some_and(|c| same_bits(c, background)) {
                t.blank = Some(background);
                t.unfilled = true;
            }
        }
    }

    /// Fills the tiles that a lazy clear left and nothing has written since.
    pub(crate) fn settle(&mut self) {
        if self.tiles.iter().any(|t| t.unfilled) {
            self.tiles.par_iter_mut().for_each(Tile::fill);
        }
    }

    /// Sets each sample's depth to the next f32 above `other`'s (same size): redrawing the
    /// geometry that left `other`'s depth, in the same order, with the strict test `z < depth`,
    /// then passes exactly the first fragment at each sample's nearest depth, the one that
    /// ended up visible, and no hidden one (a depth pre-pass). Colours are unchanged.
    pub fn prime_depth(&mut self, other: &Framebuffer) {
        assert!(self.width == other.width && self.height == other.height);
        self.tiles.par_iter_mut().zip(&other.tiles).for_each(|(t, o)| {
            // Nothing drawn into `o`'s tile: `t`'s depth is +∞ already where it is blank.
            if o.depth().iter().all(|&z| z == f32::INFINITY) && t.is_blank() {
                return;
            }
            for (d, &z) in t.samples_mut().depth.iter_mut().zip(o.depth()) {
                *d = z.next_up();
            }
        });
    }

    /// Averages each `s×s` block of samples into one pixel (a box filter in linear light).
    pub fn resolve(&self, s: u32) -> Image {
        let mut image = Image { width: 0, height: 0, pixels: Vec::new() };
        self.resolve_into(s, &mut image);
        image
    }

    /// [`Framebuffer::resolve`] into `image`, reusing its allocation.
    pub fn resolve_into(&self, s: u32, image: &mut Image) {
        let s = s as i32;
        let (w, h) = (self.width / s, self.height / s);
        image.width = w as u32;
        image.height = h as u32;
        image.pixels.resize((w * h) as usize, Rgb::BLACK);
        if s == 1 {
            // One sample per pixel: copy the tiles' rows.
            image.pixels.par_chunks_mut((w * TILE) as usize).enumerate().for_each(|(ty, band)| {
                for tile in &self.tiles[ty * self.tiles_x as usize..(ty + 1) * self.tiles_x as usize] {
                    let tw = tile.width as usize;
                    let color = tile.color();
                    for (row, src) in color.chunks_exact(tw).enumerate() {
                        let at = row * w as usize + tile.x0 as usize;
                        // A blank tile's rows are all its first row, which stays in cache.
                        let src = if tile.is_blank() { &color[..tw] } else { src };
                        band[at..at + tw].copy_from_slice(src);
                    }
                }
            });
            return;
        }
        let inv = 1.0 / (s * s) as f32;
        image.pixels.par_chunks_mut(w as usize).enumerate().for_each(|(y, row)| {
            let y = y as i32;
            for (x, out) in row.iter_mut().enumerate() {
                let x = x as i32;
                let mut sum = Rgb::BLACK;
                for j in 0..s {
                    for i in 0..s {
                        sum += self.sample(x * s + i, y * s + j);
                    }
                }
                *out = sum * inv;
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Writes `c` at depth 0.5 into sample (x, y).
    fn write(fb: &mut Framebuffer, x: i32, y: i32, c: Rgb) {
        let t = &mut fb.tiles[((y / TILE) * fb.tiles_x + x / TILE) as usize];
        let i = ((y - t.y0) * t.width + (x - t.x0)) as usize;
        let s = t.samples_mut();
        s.color[i] = c;
        s.depth[i] = 0.5;
    }

    #[test]
    fn a_lazy_clear_reads_as_a_clear_once_written_or_settled() {
        let (red, blue, grey) = (Rgb::new(1.0, 0.0, 0.0), Rgb::new(0.0, 0.0, 1.0), Rgb::new(0.5, 0.5, 0.5));
        let mut fb = Framebuffer::new(150, 70, grey);
        // Something in three tiles.
        for (x, y) in [(3, 4), (70, 10), (149, 69)] {
            write(&mut fb, x, y, red);
        }
        fb.clear_lazily(blue);
        // The tile drawn into after the lazy clear holds the new background around what
        // was drawn; the others are filled by settle.
        write(&mut fb, 71, 11, red);
        fb.settle();
        for y in 0..70 {
            for x in 0..150 {
                let (c, z) = if (x, y) == (71, 11) { (red, 0.5) } else { (blue, f32::INFINITY) };
                assert_eq!((fb.sample(x, y), fb.depth(x, y)), (c, z), "sample ({x}, {y})");
            }
        }
        let blank: Vec<bool> = fb.tiles().iter().map(Tile::is_blank).collect();
        assert_eq!(blank.iter().filter(|b| !**b).count(), 1, "{blank:?}");
        // A clear to the same colour leaves blank tiles be, and clears the written one.
        fb.clear(blue);
        assert!(fb.colors().iter().all(|&c| c == blue));
        assert!(fb.tiles().iter().all(|t| t.is_blank() && t.depth().iter().all(|&z| z == f32::INFINITY)));
    }
}
