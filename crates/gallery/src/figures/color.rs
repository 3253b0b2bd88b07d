//! Colour multiplication: the lecture's `*` operator, channel by channel, as swatches.
//!
//! `(S_R, S_G, S_B) * (M_R, M_G, M_B) = (S_R·M_R, S_G·M_G, S_B·M_B)`: a warm white light on
//! a blue material, and a red light on a green material (which reflects almost nothing).

use super::panel;
use crate::{FigureSpec, Options, Panel};
use illume_lighting::Rgb;
use illume_raster::Image;
use illume_scene::InputError;

/// The figure.
pub const COLOR_MULTIPLICATION: FigureSpec = FigureSpec {
    id: "colour-multiplication",
    title: "Colour multiplication: S * M",
    caption: "The lecture's * operator multiplies light colour S and material colour M channel by \
              channel. Top: a warm white light on a blue material. Bottom: a red light on a green \
              material reflects almost nothing, since the channels are independent. (Values are linear.)",
    columns: 3,
    panel_count: 6,
    build,
};

/// The two (S, M) pairs shown.
pub const PAIRS: [(Rgb, Rgb); 2] = [
    (Rgb::new(1.0, 0.85, 0.6), Rgb::new(0.2, 0.45, 0.9)),
    (Rgb::new(1.0, 0.1, 0.1), Rgb::new(0.1, 0.8, 0.2)),
];

fn swatch(opts: &Options, c: Rgb) -> Image {
    Image {
        width: opts.panel_width,
        height: opts.panel_height,
        pixels: vec![c; (opts.panel_width * opts.panel_height) as usize],
    }
}

fn rgb(c: Rgb) -> String {
    format!("({:.2}, {:.2}, {:.2})", c.r, c.g, c.b)
}

fn build(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let mut panels = Vec::new();
    for (s, m) in PAIRS {
        panels.push(panel(format!("S = {}", rgb(s)), swatch(opts, s), tick));
        panels.push(panel(format!("M = {}", rgb(m)), swatch(opts, m), tick));
        panels.push(panel(format!("S * M = {}", rgb(s * m)), swatch(opts, s * m), tick));
    }
    Ok(panels)
}
