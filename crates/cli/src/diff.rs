//! `illume diff A B`: how far apart two images are, for people and for pipelines.
//!
//! Prints PSNR, the largest and mean absolute channel error, SSIM and the number of
//! differing pixels (see `illume_raster::compare` for the formulas), optionally writes an
//! error heat map, and checks the thresholds given:
//!
//! | exit code | meaning |
//! |---|---|
//! | 0 | every threshold given is met (or none given) |
//! | 1 | a threshold failed (or the heat map cannot be written); a NaN or infinite pixel in either image fails every threshold |
//! | 2 | bad input: a file missing or unreadable, sizes differ, a bad flag value |

use crate::Failure;
use clap::Args;
use illume_raster::{compare, output, Encoding, Format};
use illume_scene::InputError;
use std::path::PathBuf;

/// `illume diff`.
#[derive(Args, Debug)]
pub struct DiffArgs {
    /// The reference image (PNG or OpenEXR).
    #[arg(value_name = "A")]
    pub a: PathBuf,
    /// The image compared with it (same size).
    #[arg(value_name = "B")]
    pub b: PathBuf,
    /// Write an error heat map (PNG): each pixel's largest channel error, black (none)
    /// through purple, red and yellow to white (the --heat-scale error or more).
    #[arg(long, value_name = "FILE.png")]
    pub out: Option<PathBuf>,
    /// The error shown white in the heat map, in [0, 1] units (default: the largest error).
    #[arg(long, value_name = "E", allow_negative_numbers = true)]
    pub heat_scale: Option<f64>,
    /// Fail (exit code 1) if any channel differs by more than E (in [0, 1] units: 1/255 is
    /// one 8-bit level).
    #[arg(long, value_name = "E", allow_negative_numbers = true)]
    pub max_error: Option<f64>,
    /// Fail (exit code 1) if the PSNR is below DB decibels.
    #[arg(long, value_name = "DB", allow_negative_numbers = true)]
    pub min_psnr: Option<f64>,
    /// Fail (exit code 1) if the SSIM is below S (1 is identical).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub min_ssim: Option<f64>,
    /// Print nothing unless a threshold fails.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `illume diff`.
pub fn run(a: &DiffArgs) -> Result<(), Failure> {
    for (flag, v) in [
        ("--max-error", a.max_error),
        ("--min-psnr", a.min_psnr),
        ("--min-ssim", a.min_ssim),
        ("--heat-scale", a.heat_scale),
    ] {
        if let Some(v) = v {
            if v.is_nan() || (flag != "--min-psnr" && v < 0.0) {
                return Err(InputError::at_key(flag, format!("must be a number ≥ 0, not {v}")).into());
            }
        }
    }
    if let Some(out) = &a.out {
        if Format::for_path(out, 8) != Some(Format::Png8) {
            return Err(InputError::at_key(
                "--out",
                format!("{}: the heat map is a .png file", out.display()),
            )
            .into());
        }
    }
    let ia = compare::read_image(&a.a)?;
    let ib = compare::read_image(&a.b)?;
    compare::same_size(&ia, &ib, &a.a, &a.b)?;
    let d = compare::compare(&ia, &ib).map_err(|e| e.between(&a.a, &a.b))?;

    if !a.quiet {
        let mut r = vec![format!("{} vs {}: {}×{}", a.a.display(), a.b.display(), ia.width, ia.height)];
        if d.psnr.is_finite() {
            r.push(format!("PSNR        {:.3} dB", d.psnr));
        } else if d.non_finite_pixels == 0 {
            r.push("PSNR        inf (identical)".into());
        } else {
            r.push("PSNR        inf (equal where both are finite)".into());
        }
        r.push(format!(
            "max error   {:.6} ({:.1}/255) at ({}, {})",
            d.max_error,
            d.max_error * 255.0,
            d.max_at.0,
            d.max_at.1
        ));
        r.push(format!("mean error  {:.6} ({:.3}/255)", d.mean_error, d.mean_error * 255.0));
        r.push(format!("SSIM        {:.6}", d.ssim));
        if let Some((x, y)) = d.non_finite_at {
            r.push(format!(
                "not finite  {} pixels (NaN or infinity), the first at ({x}, {y}); left out above",
                d.non_finite_pixels
            ));
        }
        let total = ia.pixels.len().max(1) as f64;
        r.push(format!(
            "differing   {} pixels ({:.2} %)",
            d.differing_pixels,
            100.0 * d.differing_pixels as f64 / total
        ));
        crate::print_stdout(&(r.join("\n") + "\n"))?;
    }
    if let Some(out) = &a.out {
        let heat = compare::heat_map(&ia, &ib, a.heat_scale.unwrap_or(d.max_error))
            .map_err(|e| e.between(&a.a, &a.b))?;
        output::write_image(&heat, out, Format::Png8, Encoding::Linear)
            .map_err(|e| Failure::Other(e.to_string()))?;
        if !a.quiet {
            crate::print_stdout(&format!("wrote {}\n", out.display()))?;
        }
    }

    let mut failed = Vec::new();
    let given = a.max_error.is_some() || a.min_psnr.is_some() || a.min_ssim.is_some();
    if let Some((x, y)) = d.non_finite_at {
        let what = format!(
            "{} pixels are NaN or infinite (the first at ({x}, {y})) in {}",
            d.non_finite_pixels,
            if ia.pixels.iter().all(|p| p.is_finite()) { a.b.display() } else { a.a.display() }
        );
        if given {
            failed.push(format!("{what}: every threshold fails"));
        } else {
            say!("illume: warning: {what}");
        }
    }
    if let Some(e) = a.max_error {
        if d.max_error > e {
            failed.push(format!("max error {:.6} > --max-error {e}", d.max_error));
        }
    }
    if let Some(p) = a.min_psnr {
        if d.psnr < p {
            failed.push(format!("PSNR {:.3} dB < --min-psnr {p}", d.psnr));
        }
    }
    if let Some(s) = a.min_ssim {
        if d.ssim < s {
            failed.push(format!("SSIM {:.6} < --min-ssim {s}", d.ssim));
        }
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(Failure::Threshold(failed.join("; ")))
    }
}
