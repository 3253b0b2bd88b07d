//! # illume-gallery
//!
//! The lecture in pictures: every figure of the lighting lecture rendered as a labelled
//! contact sheet, in the lecture's order, plus an HTML page that shows them with captions.
//!
//! - [`FIGURES`]: the figures, each a [`FigureSpec`] (id, title, caption, how to render);
//! - [`figures`]: the scenes and parameter sweeps behind each figure;
//! - [`models`] and [`lines`]: what only the figures need (an unclamped Lambert term, normals
//!   drawn as short lines), kept out of the core crates;
//! - [`sheet`]: panels and labels composed into one image; [`font`]: the embedded bitmap font;
//! - [`html`]: the `index.html` page.
//!
//! ```
//! use illume_gallery::{Options, FIGURES};
//!
//! let opts = Options { panel_width: 48, panel_height: 36, samples: 1 };
//! let figure = FIGURES[0].render(&opts, &|| {}).unwrap();
//! assert_eq!(figure.panels.len(), FIGURES[0].panel_count);
//! let sheet = illume_gallery::sheet::compose(&figure, &opts);
//! assert!(sheet.width >= 3 * 48);
//! ```

#![forbid(unsafe_code)]

pub mod figures;
pub mod font;
pub mod html;
pub mod lines;
pub mod models;
pub mod sheet;

use illume_raster::Image;
use illume_scene::InputError;

/// Size and quality of the panels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Panel width in pixels (≥ 16).
    pub panel_width: u32,
    /// Panel height in pixels (≥ 16).
    pub panel_height: u32,
    /// Supersampling per panel: a square number, 1 to 64.
    pub samples: u32,
}

impl Default for Options {
    /// 320 × 240 panels with 4 samples per pixel.
    fn default() -> Options {
        Options { panel_width: 320, panel_height: 240, samples: 4 }
    }
}

/// One image of a figure, with its label (the parameter values).
#[derive(Clone, Debug)]
pub struct Panel {
    /// What is shown, e.g. `p = 20`.
    pub label: String,
    /// The rendered panel, linear light.
    pub image: Image,
}

/// A rendered figure.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Its description.
    pub spec: &'static FigureSpec,
    /// Its panels, row by row.
    pub panels: Vec<Panel>,
}

/// Renders a figure's panels, calling the second argument after each panel.
pub type BuildFn = fn(&Options, &dyn Fn()) -> Result<Vec<Panel>, InputError>;

/// A figure of the lecture: what it shows and how it is rendered.
pub struct FigureSpec {
    /// File-name stem, e.g. `specular-exponent`.
    pub id: &'static str,
    /// The title drawn on the sheet.
    pub title: &'static str,
    /// The caption in `index.html`.
    pub caption: &'static str,
    /// Panels per row on the sheet.
    pub columns: usize,
    /// How many panels it has.
    pub panel_count: usize,
    /// Renders the panels, calling `tick` after each.
    pub build: BuildFn,
}

impl FigureSpec {
    /// Renders this figure's panels, calling `tick` after each.
    pub fn render(&'static self, opts: &Options, tick: &dyn Fn()) -> Result<Figure, InputError> {
        let panels = (self.build)(opts, tick)?;
        debug_assert_eq!(panels.len(), self.panel_count, "{}", self.id);
        Ok(Figure { spec: self, panels })
    }
}

impl std::fmt::Debug for FigureSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FigureSpec").field("id", &self.id).field("panels", &self.panel_count).finish()
    }
}

/// Every figure, in the lecture's order.
pub static FIGURES: &[FigureSpec] = &figures::ALL;

/// Checks the options; the error names the flag.
pub fn validate(opts: &Options) -> Result<(), InputError> {
    for (flag, v) in [("--width", opts.panel_width), ("--height", opts.panel_height)] {
        if !(16..=4096).contains(&v) {
            return Err(InputError::at_key(flag, format!("a panel must be 16 to 4096 pixels, not {v}")));
        }
    }
    let s = (opts.samples as f64).sqrt().round() as u32;
    if opts.samples == 0 || s * s != opts.samples || s > 8 {
        return Err(InputError::at_key(
            "--samples",
            format!("must be a square number of samples per pixel (1, 4, 9, ..., 64), not {}", opts.samples),
        ));
    }
    Ok(())
}
