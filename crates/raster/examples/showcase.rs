//! Renders illume's showcase scene with the library API and writes it as an sRGB PNG.
//!
//! ```text
//! cargo run --release -p illume-raster --example showcase [OUT.png]
//! ```

use illume_raster::output::{write_image, Encoding, Format};
use illume_raster::{render, RenderSettings};
use illume_scene::Scene;
use std::path::{Path, PathBuf};

/// Renders the showcase at 480×360 with 4 samples per pixel and writes it to `out`.
pub fn render_to(out: &Path) {
    let scene = Scene::showcase();
    let settings = RenderSettings { width: 480, height: 360, samples: 4, ..RenderSettings::default() };
    let image = render(&scene, &settings).expect("the showcase's settings are valid");
    write_image(&image, out, Format::Png8, Encoding::Srgb).expect("output is writable");
}

#[allow(dead_code)]
fn main() {
    let out = std::env::args().nth(1).map(PathBuf::from).unwrap_or_else(|| "showcase.png".into());
    render_to(&out);
    println!("wrote {}", out.display());
}
