//! A contact sheet: the figure's title, then its panels in a grid, each with its label
//! underneath, drawn with the embedded [`font`](crate::font).

use crate::font::{self, LINE_HEIGHT};
use crate::{Figure, Options};
use illume_lighting::Rgb;
use illume_raster::Image;

/// Sheet background, linear.
pub const PAPER: Rgb = Rgb::new(0.012, 0.012, 0.014);
/// Label colour, linear.
pub const INK: Rgb = Rgb::new(0.75, 0.75, 0.72);
/// Title colour, linear.
pub const TITLE_INK: Rgb = Rgb::new(1.0, 0.9, 0.6);

/// The font scale for panels `panel_width` pixels wide: 2 from 200 pixels, else 1.
pub fn label_scale(panel_width: u32) -> u32 {
    if panel_width >= 200 {
        2
    } else {
        1
    }
}

/// Composes `figure` into one image.
pub fn compose(figure: &Figure, opts: &Options) -> Image {
    let (pw, ph) = (opts.panel_width, opts.panel_height);
    let scale = label_scale(pw);
    let gap = 4 * scale;
    let columns = figure.spec.columns.clamp(1, figure.panels.len().max(1));
    let rows = figure.panels.len().div_ceil(columns).max(1);
    let max_chars = (pw / (font::ADVANCE * scale)).max(1) as usize;
    let labels: Vec<Vec<String>> = figure.panels.iter().map(|p| font::wrap(&p.label, max_chars)).collect();
    let label_lines = labels.iter().map(Vec::len).max().unwrap_or(1) as u32;
    let label_h = label_lines * LINE_HEIGHT * scale + gap;
    let title_scale = scale + 1;
    let title_h = LINE_HEIGHT * title_scale + 2 * gap;
    let width = columns as u32 * (pw + gap) + gap;
    let width = width.max(font::text_width(figure.spec.title, title_scale) + 2 * gap);
    let height = title_h + rows as u32 * (ph + label_h + gap);
    let mut sheet = Image { width, height, pixels: vec![PAPER; (width * height) as usize] };
    font::draw_text(&mut sheet, gap as i32, gap as i32, figure.spec.title, title_scale, TITLE_INK);
    for (i, (panel, lines)) in figure.panels.iter().zip(&labels).enumerate() {
        let (col, row) = ((i % columns) as u32, (i / columns) as u32);
        let x0 = gap + col * (pw + gap);
        let y0 = title_h + row * (ph + label_h + gap);
        blit(&mut sheet, &panel.image, x0, y0);
        for (k, line) in lines.iter().enumerate() {
            // Centred under the panel.
            let tx = x0 as i32 + (pw as i32 - font::text_width(line, scale) as i32) / 2;
            let ty = (y0 + ph + gap / 2 + k as u32 * LINE_HEIGHT * scale) as i32;
            font::draw_text(&mut sheet, tx, ty, line, scale, INK);
        }
    }
    sheet
}

/// Copies `src` into `dst` with its top-left corner at (x0, y0), cut at the edges.
pub fn blit(dst: &mut Image, src: &Image, x0: u32, y0: u32) {
    for y in 0..src.height.min(dst.height.saturating_sub(y0)) {
        for x in 0..src.width.min(dst.width.saturating_sub(x0)) {
            dst.pixels[((y0 + y) * dst.width + x0 + x) as usize] = src.get(x, y);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FigureSpec, Panel};

    static SPEC: FigureSpec = FigureSpec {
        id: "t",
        title: "T",
        caption: "",
        columns: 2,
        panel_count: 3,
        build: |_, _| Ok(Vec::new()),
    };

    #[test]
    fn panels_sit_in_a_grid_with_labels_below() {
        let opts = Options { panel_width: 20, panel_height: 10, samples: 1 };
        let colors = [Rgb::new(1.0, 0.0, 0.0), Rgb::new(0.0, 1.0, 0.0), Rgb::new(0.0, 0.0, 1.0)];
        let panels = colors
            .iter()
            .map(|&c| Panel {
                label: "ab".into(),
                image: Image { width: 20, height: 10, pixels: vec![c; 200] },
            })
            .collect();
        let sheet = compose(&Figure { spec: &SPEC, panels }, &opts);
        // Scale 1: gap 4; title at scale 2: 20 + 8; a label of one line: 10 + 4.
        let top = 28;
        assert_eq!((sheet.width, sheet.height), (2 * 24 + 4, top + 2 * (10 + 14 + 4)));
        assert_eq!(sheet.get(4, top), colors[0]);
        assert_eq!(sheet.get(28 + 19, top + 9), colors[1]);
        assert_eq!(sheet.get(4, top + 28), colors[2]);
        assert_eq!(sheet.get(28, top + 28), PAPER, "no fourth panel");
        // Some ink in the label row under the first panel.
        let label_ink = (0..20).any(|x| (0..10).any(|y| sheet.get(4 + x, top + 10 + 2 + y) == INK));
        assert!(label_ink);
    }
}
