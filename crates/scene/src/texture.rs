//! Texture images as loaders read them: decoded with the `image` crate (PNG and JPEG, and
//! the other formats the build enables: Radiance HDR, OpenEXR), colour images converted from sRGB to linear light once, here, and the
//! mip chain built ([`illume_lighting::texture`]).
//!
//! An image is a stranger's file too: it is decoded with limits (at most
//! [`MAX_TEXTURE_SIZE`] texels across and [`MAX_TEXTURE_BYTES`] of decoder memory), so that
//! a small file declaring a huge image is refused rather than allocated.

use illume_lighting::texture::{srgb_to_linear_table, Sampler, Texture};

/// The largest width or height of a texture, in texels.
pub const MAX_TEXTURE_SIZE: u32 = 8192;

/// The most memory the decoder may allocate for one image.
pub const MAX_TEXTURE_BYTES: u64 = 512 << 20;

/// The linear value of the sRGB-encoded byte `b` (the decoder's table).
pub fn srgb_byte(b: u8) -> f32 {
    srgb_to_linear_table()[b as usize]
}

/// How a texture's channels are encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Encoding {
    /// Colour (base colour, emissive): sRGB-encoded RGB, linear alpha.
    Srgb,
    /// Colour whose alpha is not the material's (MTL `map_Kd`: Blender's OBJ importer links
    /// its colour only, `map_d` gives the alpha): sRGB-encoded RGB, alpha read as 1.
    SrgbOpaque,
    /// Data (metallic-roughness, normals, occlusion): the values as they are.
    Linear,
    /// A scalar in A (MTL `map_d`, dissolve): the image's alpha where it has an alpha
    /// channel (what Blender's OBJ importer links), else its first channel (a grey image's
    /// grey), read linear; the value in every channel.
    Scalar,
}

/// Decodes the image file `bytes` (its format guessed from its content) into a texture read
/// with `sampler`; the message says why not.
pub fn decode(bytes: &[u8], encoding: Encoding, sampler: Sampler) -> Result<Texture, String> {
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| format!("cannot be read: {e}"))?;
    if reader.format().is_none() {
        return Err("is not an image format illume reads (PNG, JPEG)".into());
    }
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIZE);
    limits.max_image_height = Some(MAX_TEXTURE_SIZE);
    limits.max_alloc = Some(MAX_TEXTURE_BYTES);
    reader.limits(limits);
    let img = reader.decode().map_err(|e| format!("is not a readable image: {e}"))?;
    let (width, height) = (img.width() as usize, img.height() as usize);
    let texels: Vec<[f32; 4]> = match encoding {
        Encoding::Srgb | Encoding::SrgbOpaque => {
            let table = srgb_to_linear_table();
            let opaque = encoding == Encoding::SrgbOpaque;
            img.into_rgba8()
                .pixels()
                .map(|p| {
                    let [r, g, b, a] = p.0;
                    let a = if opaque { 1.0 } else { a as f32 / 255.0 };
                    [table[r as usize], table[g as usize], table[b as usize], a]
                })
                .collect()
        }
        Encoding::Linear => img.into_rgba32f().pixels().map(|p| p.0).collect(),
        Encoding::Scalar => {
            let channel = if img.color().has_alpha() { 3 } else { 0 };
            img.into_rgba32f().pixels().map(|p| [p.0[channel]; 4]).collect()
        }
    };
    Texture::new(width, height, texels, sampler)
        .ok_or_else(|| "is empty or has values that are not finite".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png(width: u32, height: u32, rgba: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        image::RgbaImage::from_raw(width, height, rgba.to_vec())
            .unwrap()
            .write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png)
            .unwrap();
        out
    }

    #[test]
    fn colour_is_decoded_from_srgb_and_data_is_not() {
        let bytes = png(1, 1, &[128, 0, 255, 128]);
        let srgb = decode(&bytes, Encoding::Srgb, Sampler::default()).unwrap();
        let t = srgb.levels()[0].texel(0, 0);
        assert!((t[0] - 0.2158605).abs() < 1e-6 && t[1] == 0.0 && t[2] == 1.0, "{t:?}");
        assert!((t[3] - 128.0 / 255.0).abs() < 1e-6, "alpha stays linear");
        let linear = decode(&bytes, Encoding::Linear, Sampler::default()).unwrap();
        assert!((linear.levels()[0].texel(0, 0)[0] - 128.0 / 255.0).abs() < 1e-6);
    }

    #[test]
    fn a_scalar_map_is_the_alpha_where_there_is_one_else_the_first_channel() {
        let rgba = decode(&png(1, 1, &[10, 20, 30, 51]), Encoding::Scalar, Sampler::default()).unwrap();
        let near = |t: [f32; 4], v: f32| t.iter().all(|c| (c - v).abs() < 1e-6);
        assert!(near(rgba.levels()[0].texel(0, 0), 0.2), "{:?}", rgba.levels()[0].texel(0, 0));
        let mut grey = Vec::new();
        image::GrayImage::from_raw(1, 1, vec![102])
            .unwrap()
            .write_to(&mut std::io::Cursor::new(&mut grey), image::ImageFormat::Png)
            .unwrap();
        let grey = decode(&grey, Encoding::Scalar, Sampler::default()).unwrap();
        assert!(near(grey.levels()[0].texel(0, 0), 0.4), "{:?}", grey.levels()[0].texel(0, 0));
        // A colour map whose alpha is not the material's reads alpha 1.
        let opaque = decode(&png(1, 1, &[255, 0, 0, 51]), Encoding::SrgbOpaque, Sampler::default()).unwrap();
        assert_eq!(opaque.levels()[0].texel(0, 0), [1.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn jpeg_textures_decode() {
        // An 16×8 JPEG, left half one colour, right half another, at quality 100: each half
        // decodes to its colour within a few levels (JPEG is lossy), sRGB decoded.
        let (a, b) = ([200u8, 60, 20], [10u8, 100, 240]);
        let img = image::RgbImage::from_fn(16, 8, |x, _| image::Rgb(if x < 8 { a } else { b }));
        let mut bytes = Vec::new();
        image::codecs::jpeg::JpegEncoder::new_with_quality(&mut bytes, 100).encode_image(&img).unwrap();
        assert!(bytes.starts_with(&[0xFF, 0xD8]), "a JPEG");
        let t = decode(&bytes, Encoding::Srgb, Sampler::default()).unwrap();
        let table = srgb_to_linear_table();
        let level = &t.levels()[0];
        for (x, want) in [(2, a), (13, b)] {
            let got = level.texel(x, 4);
            for c in 0..3 {
                // Within ±3 of the 8-bit value, in linear terms.
                let (lo, hi) =
                    (table[want[c].saturating_sub(3) as usize], table[want[c].saturating_add(3) as usize]);
                assert!((lo..=hi).contains(&got[c]), "texel {x} channel {c}: {} not in [{lo}, {hi}]", got[c]);
            }
            assert_eq!(got[3], 1.0);
        }
    }

    #[test]
    fn what_is_not_an_image_is_refused_with_a_reason() {
        let e = decode(b"not an image at all", Encoding::Srgb, Sampler::default()).unwrap_err();
        assert!(e.contains("not an image format"), "{e}");
        // A PNG header that declares 100 000 × 100 000 texels: refused by the limits.
        let mut big = png(1, 1, &[0, 0, 0, 255]);
        big[16..20].copy_from_slice(&100_000u32.to_be_bytes());
        big[20..24].copy_from_slice(&100_000u32.to_be_bytes());
        assert!(decode(&big, Encoding::Srgb, Sampler::default()).is_err());
    }
}
