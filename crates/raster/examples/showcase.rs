//! Renders illume's showcase scene with the library API and writes it as an sRGB PNG.
//!
//! ```text
//! cargo run --release -p illume-raster --example showcase [OUT.png]
//! ```

use illume_raster::output::{write_image, Encoding, Format};
use illume_raster::{render, RenderSettings};
use illume_scene::Scene;
use std::path::PathBuf;

/// Renders the showcase to the path given as the first argument (default `showcase.png`).
pub fn main() {
    let out = std::env::args().nth(1).map(PathBuf::from).unwrap_or_else(|| "showcase.png".into());
    let scene = Scene::showcase();
    let settings = RenderSettings { width: 480, height: 360, samples: 4, ..RenderSettings::default() };
    let image = render(&scene, &settings).expect("the showcase's settings are valid");
    write_image(&image, &out, Format::Png8, Encoding::Srgb).expect("output is writable");
    println!("wrote {}", out.display());
}
