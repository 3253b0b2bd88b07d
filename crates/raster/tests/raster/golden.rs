//! Golden images: renders compared with reviewed references under `tests/images/<area>/`.
//!
//! Both are compared as 8-bit sRGB. A pixel matches when every channel is within
//! [`CHANNEL_TOLERANCE`] levels of the reference; at most [`MISMATCH_FRACTION`] of the pixels
//! may not match (the edges of lines and bands can flip with the last bit of a float). On a
//! failure the render and a diff image (mismatching pixels red, matching ones a dim copy of
//! the reference) are written next to the test binary's temporary directory and the message
//! says where. `ILLUME_BLESS=1 cargo test` writes the renders as the new references instead:
//! look at them before committing.

use illume_raster::output::{to_rgb8, write_atomically};
use illume_raster::{Encoding, Image};
use std::path::PathBuf;

/// Largest difference per 8-bit channel for a pixel to match.
pub const CHANNEL_TOLERANCE: u8 = 2;
/// Largest fraction of pixels that may not match.
pub const MISMATCH_FRACTION: f64 = 0.005;

fn png(width: u32, height: u32, rgb: Vec<u8>) -> Vec<u8> {
    let mut bytes = Vec::new();
    let img = image::RgbImage::from_raw(width, height, rgb).expect("sizes agree");
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).expect("encodes");
    bytes
}

/// Compares `image` with `tests/images/<area>/<name>.png`, or blesses it.
pub fn check(area: &str, name: &str, image: &Image) -> Result<(), String> {
    let reference =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/images").join(area).join(format!("{name}.png"));
    let got = to_rgb8(image, Encoding::Srgb);
    if std::env::var_os("ILLUME_BLESS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(reference.parent().unwrap()).unwrap();
        write_atomically(&reference, &png(image.width, image.height, got)).unwrap();
        return Ok(());
    }
    let want = match image::open(&reference) {
        Ok(img) => img.into_rgb8(),
        Err(e) => return Err(format!("{}: {e} (ILLUME_BLESS=1 writes it)", reference.display())),
    };
    if (want.width(), want.height()) != (image.width, image.height) {
        return Err(format!(
            "{name}: {}×{} render, {}×{} reference",
            image.width,
            image.height,
            want.width(),
            want.height()
        ));
    }
    let want = want.into_raw();
    let mut diff = Vec::with_capacity(got.len());
    let mut bad = 0usize;
    for (g, w) in got.chunks(3).zip(want.chunks(3)) {
        if g.iter().zip(w).all(|(a, b)| a.abs_diff(*b) <= CHANNEL_TOLERANCE) {
            diff.extend(w.iter().map(|c| c / 3));
        } else {
            bad += 1;
            diff.extend([255, 0, 0]);
        }
    }
    let pixels = (image.width * image.height) as usize;
    if bad as f64 <= MISMATCH_FRACTION * pixels as f64 {
        return Ok(());
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("golden").join(area);
    std::fs::create_dir_all(&dir).unwrap();
    let actual = dir.join(format!("{name}.actual.png"));
    let diff_path = dir.join(format!("{name}.diff.png"));
    write_atomically(&actual, &png(image.width, image.height, got)).unwrap();
    write_atomically(&diff_path, &png(image.width, image.height, diff)).unwrap();
    Err(format!(
        "{name}: {bad} of {pixels} pixels differ from {} by more than {CHANNEL_TOLERANCE}/255; render: {}, diff: {}",
        reference.display(),
        actual.display(),
        diff_path.display()
    ))
}
