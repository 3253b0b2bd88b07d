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
//! renamed over it, so a failed or interrupted write never leaves half a file; see
//! [`Staged`] for how that file is made so that nothing planted can redirect it.

use crate::Image;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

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
    /// What stands at the target is not a file illume replaces ([`check_target`]).
    #[error("{path}: {message}")]
    Target {
        /// The target file.
        path: PathBuf,
        /// What is there, in words.
        message: String,
    },
}

/// Writes `image` to `path` in `format`, through a temporary file renamed into place
/// ([`Staged`]); refuses a link or a special file at `path` ([`check_target`]).
pub fn write_image(image: &Image, path: &Path, format: Format, encoding: Encoding) -> Result<(), WriteError> {
    let bytes = encode(image, format, encoding)
        .map_err(|message| WriteError::Encode { path: path.into(), message })?;
    write_atomically(path, &bytes)
}

/// The encoded file contents. An image with a NaN or infinite value is refused, whatever
/// the format: it is a bug (validated input keeps every value finite), never written.
pub fn encode(image: &Image, format: Format, encoding: Encoding) -> Result<Vec<u8>, String> {
    use image::{ImageBuffer, ImageFormat, Rgb as Px};
    let (w, h) = (image.width, image.height);
    if let Some(i) = image.pixels.iter().position(|p| !p.is_finite()) {
        let (x, y) = (i % w.max(1) as usize, i / w.max(1) as usize);
        return Err(format!(
            "pixel ({x}, {y}) is {:?}, not finite: the image is not written",
            image.pixels[i].to_array()
        ));
    }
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

/// Writes `bytes` to a temporary file next to `path`, then renames it over `path`
/// ([`Staged`]); refuses a link or a special file at `path` ([`check_target`]).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    Staged::new(path, bytes, false)?.commit()
}

/// Checks what stands at an output path before anything is rendered: nothing, or a regular
/// file, is fine; a folder never is; a symbolic link or a special file (a device, a FIFO, a
/// socket) only with `force`, and then the entry itself is replaced by the new file (a link
/// is never written through).
pub fn check_target(path: &Path, force: bool) -> Result<(), String> {
    let meta = match fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(format!("cannot be checked: {e}")),
    };
    let t = meta.file_type();
    if t.is_file() {
        Ok(())
    } else if t.is_dir() {
        Err("is a folder, not a file that can be replaced".into())
    } else if force {
        Ok(())
    } else if t.is_symlink() {
        Err("is a symbolic link: illume does not write through links (--force replaces the link \
             itself with the image)"
            .into())
    } else {
        Err("is not a regular file (a device, a FIFO or a socket): --force replaces it with the image".into())
    }
}

/// The temporary files written but not yet renamed into place, for [`remove_pending`].
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes every temporary file that is written but not yet renamed into place: for a
/// signal handler that ends the process (a normal exit removes them on its own).
pub fn remove_pending() {
    let list = PENDING.lock().unwrap_or_else(|p| p.into_inner());
    for p in list.iter() {
        let _ = fs::remove_file(p);
    }
}

fn forget_pending(path: &Path) {
    let mut list = PENDING.lock().unwrap_or_else(|p| p.into_inner());
    list.retain(|p| p != path);
}

/// The suffix of every temporary output file, after `.` + the name + `.` + 6 random
/// characters.
const TEMP_SUFFIX: &str = ".tmp";
/// Random characters in a temporary file's name.
const TEMP_RANDOM: usize = 6;
/// The longest file name most file systems allow, in bytes.
const NAME_MAX: usize = 255;

/// `.NAME.` for a temporary file beside `NAME`, NAME shortened (at a character boundary)
/// so that the whole temporary name stays within [`NAME_MAX`] bytes.
fn temp_prefix(name: &str) -> String {
    let room = NAME_MAX - 2 - TEMP_RANDOM - TEMP_SUFFIX.len();
    let mut end = name.len().min(room);
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    format!(".{}.", &name[..end])
}

/// One output written to a temporary file beside its target, not yet renamed into place:
/// [`Staged::commit`] renames it, dropping it removes it. Several outputs of one run are
/// staged first and committed only when all were written ([`commit_all`]), so a failure
/// leaves every old output as it was.
///
/// The temporary file is created exclusively (`O_CREAT | O_EXCL`) with a random name
/// (`.NAME.XXXXXX.tmp`) in the target's folder, so nothing planted there can redirect the
/// write; it gets the mode (and, where allowed, the owner) of the file it replaces, or the
/// usual mode of a new file (0666 less the umask). Until it is committed its path is
/// registered for [`remove_pending`].
#[derive(Debug)]
pub struct Staged {
    target: PathBuf,
    temp: Option<tempfile::TempPath>,
}

impl Staged {
    /// Writes `bytes` (flushed to disk) to a new temporary file beside `target`, after
    /// [`check_target`]`(target, force)`.
    pub fn new(target: &Path, bytes: &[u8], force: bool) -> Result<Staged, WriteError> {
        check_target(target, force).map_err(|message| WriteError::Target { path: target.into(), message })?;
        let io_err = |source| WriteError::Io { path: target.into(), source };
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name =
            target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "output".into());
        let prefix = temp_prefix(&name);
        let old = fs::symlink_metadata(target).ok().filter(|m| m.file_type().is_file());
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(TEMP_SUFFIX).rand_bytes(TEMP_RANDOM);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(fs::Permissions::from_mode(0o666));
        }
        // Registered before the file exists, so a signal in between finds it.
        let mut list = PENDING.lock().unwrap_or_else(|p| p.into_inner());
        let file = builder.tempfile_in(&dir).map_err(io_err)?;
        list.push(file.path().to_path_buf());
        drop(list);
        // Stale temporaries are the ones this user owns: the owner of the file just created.
        #[cfg(unix)]
        let me = {
            use std::os::unix::fs::MetadataExt;
            file.as_file().metadata().ok().map(|m| m.uid())
        };
        #[cfg(not(unix))]
        let me = None;
        remove_stale(&dir, &prefix, me);
        let (mut file, temp) = file.into_parts();
        let staged = Staged { target: target.into(), temp: Some(temp) };
        let written = (|| {
            #[cfg(unix)]
            if let Some(m) = &old {
                use std::os::unix::fs::{MetadataExt, PermissionsExt};
                file.set_permissions(fs::Permissions::from_mode(m.mode() & 0o777))?;
                // Only root (or a member of the group) may give the file away: best effort.
                let _ = std::os::unix::fs::fchown(&file, Some(m.uid()), Some(m.gid()));
                let _ = std::os::unix::fs::fchown(&file, None, Some(m.gid()));
            }
            #[cfg(not(unix))]
            let _ = &old;
            let mut w = BufWriter::new(&mut file);
            w.write_all(bytes)?;
            w.flush()?;
            drop(w);
            file.sync_all()
        })();
        written.map_err(io_err)?;
        Ok(staged)
    }

    /// The file this will become.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Renames the temporary file over the target.
    pub fn commit(self) -> Result<(), WriteError> {
        commit_all(vec![self])
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let Some(temp) = self.temp.take() {
            let path = temp.to_path_buf();
            drop(temp);
            forget_pending(&path);
        }
    }
}

/// Renames every staged output into place, in order; after a failure the rest are removed.
/// A signal handler calling [`remove_pending`] waits while the renames run, so an
/// interrupted run has renamed either none of its outputs or all of them.
pub fn commit_all(staged: Vec<Staged>) -> Result<(), WriteError> {
    let mut list = PENDING.lock().unwrap_or_else(|p| p.into_inner());
    let mut result = Ok(());
    for mut s in staged {
        let Some(temp) = s.temp.take() else { continue };
        let path = temp.to_path_buf();
        list.retain(|p| *p != path);
        if result.is_ok() {
            if let Err(e) = temp.persist(&s.target) {
                result = Err(WriteError::Io { path: s.target.clone(), source: e.error });
            }
        }
    }
    result
}

/// Removes temporary files of this output left by a process that was killed outright
/// (`kill -9`, a power cut): regular files named `PREFIX` + 6 characters + `.tmp` in `dir`,
/// owned by this user, last written more than a minute ago (a live write takes far less).
fn remove_stale(dir: &Path, prefix: &str, me: Option<u32>) {
    let Ok(entries) = fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(name) = name.to_str() else { continue };
        let stale_name = name.len() == prefix.len() + TEMP_RANDOM + TEMP_SUFFIX.len()
            && name.starts_with(prefix)
            && name.ends_with(TEMP_SUFFIX);
        if !stale_name {
            continue;
        }
        let Ok(m) = fs::symlink_metadata(e.path()) else { continue };
        let old = m.modified().ok().and_then(|t| t.elapsed().ok()).is_some_and(|a| a.as_secs() > 60);
        #[cfg(unix)]
        let mine = {
            use std::os::unix::fs::MetadataExt;
            Some(m.uid()) == me
        };
        #[cfg(not(unix))]
        let mine = me.is_none();
        if m.file_type().is_file() && old && mine {
            let _ = fs::remove_file(e.path());
        }
    }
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
    fn the_encoder_refuses_nan_and_infinity() {
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let img = Image {
                width: 2,
                height: 2,
                pixels: vec![Rgb::splat(0.5), Rgb::splat(0.5), Rgb::new(0.0, bad, 0.0), Rgb::BLACK],
            };
            for format in [Format::Png8, Format::Png16, Format::Exr] {
                let e = encode(&img, format, Encoding::Linear).unwrap_err();
                assert!(e.contains("pixel (0, 1)") && e.contains("not finite"), "{e}");
            }
        }
    }

    #[test]
    fn long_names_keep_their_temporary_name_within_the_limit() {
        let long = "é".repeat(127);
        let p = temp_prefix(&long);
        assert!(p.len() + TEMP_RANDOM + TEMP_SUFFIX.len() <= NAME_MAX, "{}", p.len());
        assert!(p.starts_with(".é") && p.ends_with("é."), "cut at a character boundary");
        assert_eq!(temp_prefix("x.png"), ".x.png.");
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
