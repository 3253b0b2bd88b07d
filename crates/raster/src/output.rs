//! Writing images: PNG (8- or 16-bit, sRGB or linear) and 32-bit float OpenEXR.
//!
//! Lighting is computed in linear light. For PNG the default is the sRGB transfer function
//! (IEC 61966-2-1), applied once, here:
//!
//! ```text
//! c ≤ 0.0031308:  12.92·c
//! otherwise:      1.055·c^(1/2.4) − 0.055
//! ```
//!
//! after clamping to [0, 1]. [`Encoding::Linear`] writes the clamped linear values as they
//! are, which is what classic fixed-function OpenGL output looks like. OpenEXR keeps the
//! unclamped linear floats. Files are written to a temporary file beside the target and
//! renamed over it, so a failed or interrupted write never leaves half a file.

use crate::Image;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// The transfer function applied before quantizing to PNG.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// The sRGB curve.
    #[default]
    Srgb,
    /// None: linear values.
    Linear,
}

/// The file format written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// 8 bits per channel PNG.
    Png8,
    /// 16 bits per channel PNG.
    Png16,
    /// 32-bit float RGB OpenEXR (always linear, unclamped).
    Exr,
}

impl Format {
    /// The format for a file name: `.exr` is OpenEXR, anything else PNG with `bit_depth`
    /// (8 or 16) bits. `None` for an extension that is neither.
    pub fn for_path(path: &Path, bit_depth: u8) -> Option<Format> {
        let ext = path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase());
        match (ext.as_deref(), bit_depth) {
            (Some("exr"), _) => Some(Format::Exr),
            (Some("png"), 16) => Some(Format::Png16),
            (Some("png"), _) => Some(Format::Png8),
            _ => None,
        }
    }
}

/// The sRGB transfer function of a linear value in [0, 1].
#[inline]
pub fn srgb_encode(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The inverse of [`srgb_encode`].
#[inline]
pub fn srgb_decode(c: f32) -> f32 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[inline]
fn transfer(c: f32, encoding: Encoding) -> f32 {
    let c = if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) };
    match encoding {
        Encoding::Srgb => srgb_encode(c),
        Encoding::Linear => c,
    }
}

/// The image quantized to 8 bits per channel, RGB interleaved.
pub fn to_rgb8(image: &Image, encoding: Encoding) -> Vec<u8> {
    image
        .pixels
        .iter()
        .flat_map(|p| p.to_array())
        .map(|c| (transfer(c, encoding) * 255.0 + 0.5) as u8)
        .collect()
}

/// The image quantized to 16 bits per channel, RGB interleaved.
pub fn to_rgb16(image: &Image, encoding: Encoding) -> Vec<u16> {
    image
        .pixels
        .iter()
        .flat_map(|p| p.to_array())
        .map(|c| (transfer(c, encoding) * 65535.0 + 0.5) as u16)
        .collect()
}

/// Why an image could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The file system refused.
    #[error("{path}: cannot write: {source}")]
    Io {
        /// The target file.
        path: PathBuf,
        /// What the system said.
        source: io::Error,
    },
    /// The encoder failed.
    #[error("{path}: cannot encode: {message}")]
    Encode {
        /// The target file.
        path: PathBuf,
        /// What the encoder said.
        message: String,
    },
}

/// Writes `image` to `path` in `format`, through a temporary file renamed into place.
pub fn write_image(image: &Image, path: &Path, format: Format, encoding: Encoding) -> Result<(), WriteError> {
    let bytes = encode(image, format, encoding)
        .map_err(|message| WriteError::Encode { path: path.into(), message })?;
    write_atomically(path, &bytes)
}

/// The encoded file contents.
pub fn encode(image: &Image, format: Format, encoding: Encoding) -> Result<Vec<u8>, String> {
    use image::{ImageBuffer, ImageFormat, Rgb as Px};
    let (w, h) = (image.width, image.height);
    let mut out = io::Cursor::new(Vec::new());
    let result = match format {
        Format::Png8 => ImageBuffer::<Px<u8>, _>::from_raw(w, h, to_rgb8(image, encoding))
            .expect("buffer matches size")
            .write_to(&mut out, ImageFormat::Png),
        Format::Png16 => ImageBuffer::<Px<u16>, _>::from_raw(w, h, to_rgb16(image, encoding))
            .expect("buffer matches size")
            .write_to(&mut out, ImageFormat::Png),
        Format::Exr => {
            let data: Vec<f32> = image.pixels.iter().flat_map(|p| p.to_array()).collect();
            ImageBuffer::<Px<f32>, _>::from_raw(w, h, data)
                .expect("buffer matches size")
                .write_to(&mut out, ImageFormat::OpenExr)
        }
    };
    result.map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}

/// Writes `bytes` to a temporary file next to `path`, then renames it over `path`.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let io_err = |source| WriteError::Io { path: path.into(), source };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "output".into());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = BufWriter::new(fs::File::create(&tmp)?);
        f.write_all(bytes)?;
        f.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(io_err)
}

#[cfg(test)]
mod tests {
    use super::*;
    use illume_lighting::Rgb;

    #[test]
    fn srgb_curve_known_values() {
        assert_eq!(srgb_encode(0.0), 0.0);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-6);
        // Linear 0.5 is sRGB 0.7354 (188 of 255).
        assert!((srgb_encode(0.5) - 0.735_356_7).abs() < 1e-5);
        for i in 0..=100 {
            let c = i as f32 / 100.0;
            assert!((srgb_decode(srgb_encode(c)) - c).abs() < 1e-5);
        }
    }

    #[test]
    fn quantization_clamps_and_rounds() {
        let img =
            Image { width: 3, height: 1, pixels: vec![Rgb::splat(-1.0), Rgb::splat(0.5), Rgb::splat(7.0)] };
        assert_eq!(to_rgb8(&img, Encoding::Linear), vec![0, 0, 0, 128, 128, 128, 255, 255, 255]);
        assert_eq!(to_rgb8(&img, Encoding::Srgb)[3], 188);
        assert_eq!(to_rgb16(&img, Encoding::Linear)[8], 65535);
    }

    #[test]
    fn png_and_exr_round_trip() {
        let dir = std::env::temp_dir().join(format!("illume-out-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let img =
            Image { width: 2, height: 1, pixels: vec![Rgb::new(0.25, 0.5, 1.0), Rgb::new(2.0, 0.0, 0.125)] };
        let png = dir.join("a.png");
        write_image(&img, &png, Format::Png16, Encoding::Linear).unwrap();
        let back = image::open(&png).unwrap().into_rgb16();
        assert_eq!(back.get_pixel(0, 0).0, [16384, 32768, 65535]);
        let exr = dir.join("a.exr");
        write_image(&img, &exr, Format::Exr, Encoding::Srgb).unwrap();
        let back = image::open(&exr).unwrap().into_rgb32f();
        assert_eq!(back.get_pixel(1, 0).0, [2.0, 0.0, 0.125], "EXR keeps unclamped linear floats");
        // No temporary file left behind.
        let leftovers: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }
}
