//! `illume gallery --out DIR`: every figure of the lecture as a labelled contact sheet,
//! plus `index.html` with a caption for each, in the lecture's order.

use crate::pool::with_threads;
use crate::progress::Bar;
use crate::Failure;
use clap::Args;
use illume_gallery::{html, sheet, Options, FIGURES};
use illume_raster::{output, Encoding, Format};
use illume_scene::InputError;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// `illume gallery`.
#[derive(Args, Debug)]
pub struct GalleryArgs {
    /// The folder to write the sheets and index.html into (created if missing).
    #[arg(long, short, default_value = "gallery", value_name = "DIR")]
    pub out: PathBuf,
    /// Width of each panel in pixels (16 to 4096).
    #[arg(long, default_value_t = 320)]
    pub width: u32,
    /// Height of each panel in pixels (16 to 4096).
    #[arg(long, default_value_t = 240)]
    pub height: u32,
    /// Supersampling per panel: a square number (1, 4, 9, ..., 64).
    #[arg(long, default_value_t = 4, value_name = "N")]
    pub samples: u32,
    /// Worker threads (default: one per core). The images do not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// No progress bar and no summary.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `illume gallery`.
pub fn run(a: &GalleryArgs) -> Result<(), Failure> {
    let opts = Options { panel_width: a.width, panel_height: a.height, samples: a.samples };
    illume_gallery::validate(&opts)?;
    if a.out.exists() && !a.out.is_dir() {
        return Err(InputError::at_key("--out", format!("{} is not a directory", a.out.display())).into());
    }
    std::fs::create_dir_all(&a.out)
        .map_err(|e| Failure::Other(format!("{}: cannot create the directory: {e}", a.out.display())))?;

    let start = Instant::now();
    let total: u64 = FIGURES.iter().map(|f| f.panel_count as u64).sum();
    let bar = Bar::new("gallery", a.quiet);
    let done = AtomicU64::new(0);
    let tick = || bar.update(done.fetch_add(1, Ordering::Relaxed) + 1, total);
    let written = with_threads(a.threads, || {
        let mut written = Vec::new();
        for (i, spec) in FIGURES.iter().enumerate() {
            let figure = spec.render(&opts, &tick)?;
            let image = sheet::compose(&figure, &opts);
            let name = format!("{:02}-{}.png", i + 1, spec.id);
            output::write_image(&image, &a.out.join(&name), Format::Png8, Encoding::Srgb)
                .map_err(|e| Failure::Other(e.to_string()))?;
            written.push((spec, name));
        }
        Ok::<_, Failure>(written)
    })??;
    bar.finish();
    let page = html::index(&written);
    let index = a.out.join("index.html");
    output::write_atomically(&index, page.as_bytes()).map_err(|e| Failure::Other(e.to_string()))?;
    if !a.quiet {
        say!(
            "wrote {} figures ({} panels of {}×{}) and {} in {:.1} s",
            written.len(),
            total,
            a.width,
            a.height,
            index.display(),
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
