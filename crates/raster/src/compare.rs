//! Comparing two images: the numbers a regression test needs, and an error heat map.
//!
//! Both images are compared as stored (8-bit PNG values / 255, 16-bit / 65535, OpenEXR as
//! is), channel by channel, over all `N = width · height · 3` values:
//!
//! ```text
//! e_i        = a_i − b_i
//! max error  = max |e_i|
//! mean error = Σ |e_i| / N
//! MSE        = Σ e_i² / N
//! PSNR       = 10 · log10(1 / MSE)   dB, peak value 1; +∞ for identical images
//! ```
//!
//! The perceptual metric is SSIM (Wang, Bovik, Sheikh and Simoncelli 2004) on the luma
//! `Y = 0.299 R + 0.587 G + 0.114 B` of the stored values, with an 11×11 Gaussian window
//! (σ = 1.5, cut at the image border and renormalized there), `C1 = (0.01)²`, `C2 = (0.03)²`,
//! and the mean over all pixels:
//!
//! ```text
//! SSIM(x, y) = (2 μx μy + C1)(2 σxy + C2) / ((μx² + μy² + C1)(σx² + σy² + C2))
//! ```
//!
//! 1 means identical; it falls towards 0 as structure is lost. A pixel with a NaN or infinite
//! channel in either image is counted apart and left out of the numbers (as black for
//! SSIM); `illume diff` fails every threshold when there is any. The heat map shows each
//! pixel's largest channel error on a black → purple → red → yellow → white ramp.

use crate::Image;
use illume_lighting::Rgb;
use illume_scene::InputError;
use std::path::Path;

/// The differences between two images of the same size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Difference {
    /// Peak signal-to-noise ratio in dB for a peak value of 1; `f64::INFINITY` if identical.
    pub psnr: f64,
    /// Mean squared error over all channels.
    pub mse: f64,
    /// Largest absolute channel difference.
    pub max_error: f64,
    /// Where the largest difference is (column, row); (0, 0) if identical.
    pub max_at: (u32, u32),
    /// Mean absolute channel difference.
    pub mean_error: f64,
    /// Mean structural similarity of the luma, in [−1, 1]; 1 if identical.
    pub ssim: f64,
    /// Pixels with any channel different.
    pub differing_pixels: u64,
    /// Pixels with a NaN or infinite channel in either image. They are left out of every
    /// number above (so those describe the rest); a comparison with any must fail every
    /// threshold (`illume diff` does).
    pub non_finite_pixels: u64,
    /// The first such pixel (column, row).
    pub non_finite_at: Option<(u32, u32)>,
}

/// Two images of different sizes, which cannot be compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SizeMismatch {
    /// The first image's width and height.
    pub a: (u32, u32),
    /// The second image's.
    pub b: (u32, u32),
}

impl SizeMismatch {
    /// `Ok` if `a` and `b` have the same size.
    pub fn check(a: &Image, b: &Image) -> Result<(), SizeMismatch> {
        let (sa, sb) = ((a.width, a.height), (b.width, b.height));
        if sa == sb {
            Ok(())
        } else {
            Err(SizeMismatch { a: sa, b: sb })
        }
    }

    /// The input error for the two files the images came from (it names `path_b`).
    pub fn between(self, path_a: &Path, path_b: &Path) -> InputError {
        InputError::in_file(
            path_b,
            format!(
                "is {}×{} but {} is {}×{}: only images of the same size can be compared",
                self.b.0,
                self.b.1,
                path_a.display(),
                self.a.0,
                self.a.1
            ),
        )
    }
}

impl std::fmt::Display for SizeMismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the images are {}×{} and {}×{}: only images of the same size can be compared",
            self.a.0, self.a.1, self.b.0, self.b.1
        )
    }
}

impl std::error::Error for SizeMismatch {}

/// Compares `a` with `b`; an error if their sizes differ.
pub fn compare(a: &Image, b: &Image) -> Result<Difference, SizeMismatch> {
    SizeMismatch::check(a, b)?;
    let mut sum_abs = 0.0f64;
    let mut sum_sq = 0.0f64;
    let mut max_error = 0.0f64;
    let mut max_index = 0usize;
    let mut differing = 0u64;
    let mut non_finite = 0u64;
    let mut non_finite_index = None;
    for (i, (pa, pb)) in a.pixels.iter().zip(&b.pixels).enumerate() {
        if !(pa.is_finite() && pb.is_finite()) {
            non_finite += 1;
            non_finite_index.get_or_insert(i);
            continue;
        }
        let mut any = false;
        for (ca, cb) in pa.to_array().into_iter().zip(pb.to_array()) {
            let e = (ca as f64 - cb as f64).abs();
            sum_abs += e;
            sum_sq += e * e;
            if e > max_error {
                max_error = e;
                max_index = i;
            }
            any |= e != 0.0;
        }
        differing += any as u64;
    }
    let n = (a.pixels.len() * 3).max(1) as f64;
    let mse = sum_sq / n;
    let psnr = if mse == 0.0 { f64::INFINITY } else { 10.0 * (1.0 / mse).log10() };
    let w = a.width.max(1) as usize;
    Ok(Difference {
        psnr,
        mse,
        max_error,
        max_at: ((max_index % w) as u32, (max_index / w) as u32),
        mean_error: sum_abs / n,
        ssim: ssim(a, b)?,
        differing_pixels: differing,
        non_finite_pixels: non_finite,
        non_finite_at: non_finite_index.map(|i| ((i % w) as u32, (i / w) as u32)),
    })
}

/// An error naming `path_b` if the two images differ in size.
pub fn same_size(a: &Image, b: &Image, path_a: &Path, path_b: &Path) -> Result<(), InputError> {
    SizeMismatch::check(a, b).map_err(|e| e.between(path_a, path_b))
}

/// Reads a PNG or OpenEXR file as stored, without decoding the transfer function: 8-bit
/// values are divided by 255, 16-bit by 65535, floats kept. Alpha is dropped.
pub fn read_image(path: &Path) -> Result<Image, InputError> {
    let img = image::open(path).map_err(|e| InputError::in_file(path, format!("cannot read image: {e}")))?;
    let rgb = img.into_rgb32f();
    let (width, height) = rgb.dimensions();
    let pixels = rgb.pixels().map(|p| Rgb::from_array(p.0)).collect();
    Ok(Image { width, height, pixels })
}

/// Window radius and σ of the SSIM Gaussian.
const SSIM_RADIUS: usize = 5;
const SSIM_SIGMA: f64 = 1.5;

/// Mean SSIM of the luma of `a` and `b`; an error if their sizes differ.
pub fn ssim(a: &Image, b: &Image) -> Result<f64, SizeMismatch> {
    SizeMismatch::check(a, b)?;
    let (w, h) = (a.width as usize, a.height as usize);
    if w == 0 || h == 0 {
        return Ok(1.0);
    }
    // A pixel that is not finite in either image counts as black in both (see
    // `Difference::non_finite_pixels`), so it cannot spread over its neighbours' windows.
    let luma = |img: &Image, other: &Image| -> Vec<f64> {
        img.pixels
            .iter()
            .zip(&other.pixels)
            .map(|(p, q)| {
                if p.is_finite() && q.is_finite() {
                    0.299 * p.r as f64 + 0.587 * p.g as f64 + 0.114 * p.b as f64
                } else {
                    0.0
                }
            })
            .collect()
    };
    let (x, y) = (luma(a, b), luma(b, a));
    let xx: Vec<f64> = x.iter().map(|v| v * v).collect();
    let yy: Vec<f64> = y.iter().map(|v| v * v).collect();
    let xy: Vec<f64> = x.iter().zip(&y).map(|(p, q)| p * q).collect();
    let kernel: Vec<f64> = (0..=2 * SSIM_RADIUS)
        .map(|i| {
            let d = i as f64 - SSIM_RADIUS as f64;
            (-d * d / (2.0 * SSIM_SIGMA * SSIM_SIGMA)).exp()
        })
        .collect();
    let blur = |v: &[f64]| gaussian_blur(v, w, h, &kernel);
    let (mx, my, mxx, myy, mxy) = (blur(&x), blur(&y), blur(&xx), blur(&yy), blur(&xy));
    const C1: f64 = 0.01 * 0.01;
    const C2: f64 = 0.03 * 0.03;
    let mut sum = 0.0;
    for i in 0..w * h {
        let (ux, uy) = (mx[i], my[i]);
        let vx = mxx[i] - ux * ux;
        let vy = myy[i] - uy * uy;
        let cxy = mxy[i] - ux * uy;
        sum += ((2.0 * ux * uy + C1) * (2.0 * cxy + C2)) / ((ux * ux + uy * uy + C1) * (vx + vy + C2));
    }
    Ok(sum / (w * h) as f64)
}

/// Separable convolution with `kernel` (odd length), cut at the borders and renormalized.
fn gaussian_blur(v: &[f64], w: usize, h: usize, kernel: &[f64]) -> Vec<f64> {
    let r = kernel.len() / 2;
    let pass = |src: &[f64], along_x: bool| -> Vec<f64> {
        let mut out = vec![0.0; w * h];
        for row in 0..h {
            for col in 0..w {
                let (pos, len) = if along_x { (col, w) } else { (row, h) };
                let lo = pos.saturating_sub(r);
                let hi = (pos + r).min(len - 1);
                let (mut acc, mut norm) = (0.0, 0.0);
                for q in lo..=hi {
                    let k = kernel[q + r - pos];
                    let s = if along_x { src[row * w + q] } else { src[q * w + col] };
                    acc += k * s;
                    norm += k;
                }
                out[row * w + col] = acc / norm;
            }
        }
        out
    };
    pass(&pass(v, true), false)
}

/// The heat-map ramp's stops, from no error to full scale.
const RAMP: [Rgb; 5] = [
    Rgb::new(0.0, 0.0, 0.0),
    Rgb::new(0.25, 0.0, 0.45),
    Rgb::new(0.9, 0.1, 0.1),
    Rgb::new(1.0, 0.85, 0.0),
    Rgb::new(1.0, 1.0, 1.0),
];

/// The ramp colour for `t` in [0, 1] (clamped).
fn ramp(t: f64) -> Rgb {
    let t = t.clamp(0.0, 1.0) as f32 * (RAMP.len() - 1) as f32;
    let i = (t.floor() as usize).min(RAMP.len() - 2);
    RAMP[i].lerp(RAMP[i + 1], t - i as f32)
}

/// The error heat map: each pixel's largest channel error divided by `scale` (the error
/// shown at full brightness; `scale ≤ 0` makes every differing pixel white), mapped
/// through the ramp; a pixel that is NaN or infinite in either image is white. Write it with
/// [`Encoding::Linear`](crate::Encoding::Linear): its colours are display values. An error
/// if the sizes differ.
pub fn heat_map(a: &Image, b: &Image, scale: f64) -> Result<Image, SizeMismatch> {
    SizeMismatch::check(a, b)?;
    let pixels = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .map(|(pa, pb)| {
            if !(pa.is_finite() && pb.is_finite()) {
                return Rgb::WHITE;
            }
            let e = (*pa - *pb).to_array().iter().fold(0.0f64, |m, c| m.max(c.abs() as f64));
            if e == 0.0 {
                Rgb::BLACK
            } else if scale <= 0.0 {
                Rgb::WHITE
            } else {
                ramp(e / scale)
            }
        })
        .collect();
    Ok(Image { width: a.width, height: a.height, pixels })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic test card: gradients and a checkerboard, 8-bit values.
    fn card(w: u32, h: u32) -> Image {
        let pixels = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let check = if (x / 4 + y / 4) % 2 == 0 { 40 } else { 200 };
                Rgb::new((x * 255 / w) as f32 / 255.0, check as f32 / 255.0, (y * 255 / h) as f32 / 255.0)
            })
            .collect();
        Image { width: w, height: h, pixels }
    }

    #[test]
    fn pixels_that_are_not_finite_are_counted_apart() {
        let a = card(20, 10);
        let mut b = a.clone();
        b.pixels[25] = Rgb::new(f32::NAN, 0.0, 0.0);
        b.pixels[40] = Rgb::splat(f32::INFINITY);
        let d = compare(&a, &b).unwrap();
        assert_eq!((d.non_finite_pixels, d.non_finite_at), (2, Some((5, 1))));
        // The rest is equal, and every number stays a number.
        assert_eq!((d.max_error, d.psnr), (0.0, f64::INFINITY));
        assert!(d.ssim.is_finite() && d.mean_error == 0.0);
        assert_eq!(compare(&a, &a).unwrap().non_finite_pixels, 0);
    }

    #[test]
    fn an_image_against_itself_is_exact() {
        let a = card(40, 30);
        let d = compare(&a, &a).unwrap();
        assert_eq!(d.psnr, f64::INFINITY);
        assert_eq!(d.max_error, 0.0);
        assert_eq!(d.mean_error, 0.0);
        assert_eq!(d.differing_pixels, 0);
        assert!((d.ssim - 1.0).abs() < 1e-12);
        assert!(heat_map(&a, &a, 1.0).unwrap().pixels.iter().all(|p| *p == Rgb::BLACK));
    }

    #[test]
    fn a_known_perturbation_gives_the_known_psnr() {
        // Red raised by 10/255 on every other pixel: MSE = (10/255)² · ½ · ⅓, so
        // PSNR = 10·log10(6·25.5²) = 35.912 dB, max error 10/255, mean error (10/255)/6.
        let a = card(40, 30);
        let mut b = a.clone();
        for p in b.pixels.iter_mut().step_by(2) {
            p.r = (p.r * 255.0 + 10.0).min(265.0) / 255.0;
        }
        let d = compare(&a, &b).unwrap();
        let expect = 10.0 * (6.0 * 25.5f64 * 25.5).log10();
        assert!((d.psnr - expect).abs() < 1e-4, "{} vs {expect}", d.psnr);
        assert!((d.max_error - 10.0 / 255.0).abs() < 1e-6);
        assert!((d.mean_error - 10.0 / 255.0 / 6.0).abs() < 1e-6);
        assert_eq!(d.differing_pixels, 600);
        assert!(d.ssim < 1.0 && d.ssim > 0.9, "{}", d.ssim);
        assert_eq!(d.max_at.1, 0);
    }

    #[test]
    fn ssim_ranks_noise_below_a_small_offset() {
        // On a smooth gradient, a constant offset keeps the structure (SSIM near 1) while
        // noise of the same MSE destroys it.
        let (w, h) = (48u32, 48u32);
        let a = Image {
            width: w,
            height: h,
            pixels: (0..w * h).map(|i| Rgb::splat(0.3 + 0.4 * (i % w) as f32 / w as f32)).collect(),
        };
        let offset = Image { pixels: a.pixels.iter().map(|p| *p + Rgb::splat(0.05)).collect(), ..a.clone() };
        let noise = Image {
            pixels: a
                .pixels
                .iter()
                .enumerate()
                .map(|(i, p)| *p + Rgb::splat(if (i * 7919) % 13 < 6 { 0.05 } else { -0.05 }))
                .collect(),
            ..a.clone()
        };
        let (o, n) = (compare(&a, &offset).unwrap(), compare(&a, &noise).unwrap());
        assert!((o.mse - n.mse).abs() < 1e-6);
        assert!(o.ssim > 0.97 && n.ssim < 0.5, "offset {} noise {}", o.ssim, n.ssim);
    }

    #[test]
    fn heat_map_scales_to_the_given_error() {
        let a = Image { width: 3, height: 1, pixels: vec![Rgb::BLACK; 3] };
        let b =
            Image { width: 3, height: 1, pixels: vec![Rgb::BLACK, Rgb::new(0.0, 0.1, 0.0), Rgb::splat(0.4)] };
        let h = heat_map(&a, &b, 0.4).unwrap();
        assert_eq!(h.pixels[0], Rgb::BLACK);
        assert_eq!(h.pixels[2], Rgb::WHITE);
        assert_eq!(h.pixels[1], RAMP[1]);
    }

    #[test]
    fn images_of_different_sizes_are_refused() {
        let (a, b) = (card(4, 4), card(4, 5));
        let e = same_size(&a, &b, Path::new("a.png"), Path::new("b.png")).unwrap_err();
        assert!(e.to_string().starts_with("b.png: is 4×5 but a.png is 4×4"), "{e}");
        // The metrics refuse them too, whatever the build (no debug_assert): the same
        // pixel count in another shape is still an error, not a comparison of unrelated pixels.
        let mismatch = SizeMismatch { a: (4, 4), b: (4, 5) };
        assert_eq!(compare(&a, &b), Err(mismatch));
        assert_eq!(ssim(&a, &b), Err(mismatch));
        assert_eq!(heat_map(&a, &b, 1.0).map(|_| ()), Err(mismatch));
        let (c, d) = (card(2, 8), card(8, 2));
        assert_eq!(compare(&c, &d), Err(SizeMismatch { a: (2, 8), b: (8, 2) }));
        assert_eq!(
            SizeMismatch { a: (2, 8), b: (8, 2) }.between(Path::new("c.png"), Path::new("d.png")),
            same_size(&c, &d, Path::new("c.png"), Path::new("d.png")).unwrap_err()
        );
    }
}
