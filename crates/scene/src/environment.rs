//! Loading environments: six face images, a horizontal or vertical cross, an equirectangular
//! Radiance `.hdr` or OpenEXR panorama, or the built-in procedural environment.
//!
//! | source | layout | face size |
//! |---|---|---|
//! | `procedural` | [`illume_lighting::environment::procedural`], baked | `size` |
//! | a path with `{face}` | six files, `{face}` replaced by `px nx py ny pz nz` | the images' (square, all equal) |
//! | a directory | six files `px.* nx.* py.* ny.* pz.* nz.*` (png, hdr or exr) | the images' |
//! | an image `w = 2h` | equirectangular panorama, converted | `size` |
//! | an image `w:h = 4:3` | horizontal cross | `w/4` |
//! | an image `w:h = 3:4` | vertical cross | `w/3` |
//!
//! Faces are in the OpenGL orientation (see [`illume_lighting::environment::cubemap`]). The
//! horizontal cross is laid out as
//!
//! ```text
//!        +Y
//!   −X   +Z   +X   −Z
//!        −Y
//! ```
//!
//! each face as OpenGL stores it; the vertical cross has +Y, (−X +Z +X), −Y, −Z down its
//! middle column, with −Z turned by 180° (its top row is at y = −1), as it unfolds.
//!
//! The panorama's column u ∈ [0, 1] is the longitude, u = 0.5 + atan2(x, −z)/2π (its centre
//! looks along −z, +x to the right), its row v ∈ [0, 1] the polar angle from +y,
//! v = acos(y)/π; each cube texel is the mean of 2×2 bilinear lookups.
//!
//! Colours are linear: float images (hdr, exr) are taken as they are; 8- and 16-bit images
//! are decoded from sRGB. Values are clamped to [0, 10⁶] ([`crate::limits::MAX_COLOR`]); a
//! non-finite value is an error.

use crate::InputError;
use glam::Vec3;
use illume_lighting::environment::{CubeMap, Environment, Face};
use illume_lighting::Rgb;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// The face size of panoramas and of the procedural environment unless told otherwise.
pub const DEFAULT_SIZE: usize = 256;
/// The largest face size a conversion may ask for.
pub const MAX_SIZE: usize = 2048;

/// The built-in procedural environment at [`DEFAULT_SIZE`], made once per process and shared
/// (so its pre-filtered levels are computed once too).
pub fn procedural() -> Arc<Environment> {
    static PROCEDURAL: OnceLock<Arc<Environment>> = OnceLock::new();
    PROCEDURAL.get_or_init(|| Arc::new(Environment::procedural(DEFAULT_SIZE))).clone()
}

/// The environment `spec` names: `procedural` or a file (see the module), panoramas and the
/// procedural environment at `size` texels per face. Errors name the file.
pub fn load(spec: &str, size: usize) -> Result<Arc<Environment>, InputError> {
    if !(1..=MAX_SIZE).contains(&size) {
        return Err(InputError::at_key(
            "environment-size",
            format!("must be between 1 and {MAX_SIZE} texels, not {size}"),
        ));
    }
    if spec == "procedural" {
        if size == DEFAULT_SIZE {
            return Ok(procedural());
        }
        return Ok(Arc::new(Environment::procedural(size)));
    }
    Ok(Arc::new(Environment::new(load_cube(spec, size)?)))
}

/// The environment a scene file in folder `base` names: [`load`] with `spec` relative to
/// `base` and every file it reads confined to `base` ([`crate::confine`]).
pub fn load_in(spec: &str, size: usize, base: &Path) -> Result<Arc<Environment>, InputError> {
    // The procedural environment and a size out of range are what `load` says.
    if spec == "procedural" || !(1..=MAX_SIZE).contains(&size) {
        return load(spec, size);
    }
    Ok(Arc::new(Environment::new(cube(spec, size, Some(base))?)))
}

/// The cube map in the file(s) `spec` names (see the module).
pub fn load_cube(spec: &str, size: usize) -> Result<CubeMap, InputError> {
    cube(spec, size, None)
}

/// The file `rel` names: as it is, or in `base` and confined to it.
fn locate(rel: &str, base: Option<&Path>) -> Result<PathBuf, InputError> {
    match base {
        None => Ok(PathBuf::from(rel)),
        Some(b) => {
            crate::confine::resolve(b, rel).map_err(InputError::new)?;
            Ok(b.join(rel))
        }
    }
}

fn cube(spec: &str, size: usize, base: Option<&Path>) -> Result<CubeMap, InputError> {
    if spec.contains("{face}") {
        let mut paths = Vec::with_capacity(6);
        for f in Face::ALL {
            paths.push(locate(&spec.replace("{face}", f.name()), base)?);
        }
        let paths: [PathBuf; 6] = paths.try_into().expect("six faces");
        return six_faces(&paths);
    }
    let path = match base {
        Some(b) => b.join(spec),
        None => PathBuf::from(spec),
    };
    if path.is_dir() {
        locate(spec, base)?;
        let mut found = Vec::new();
        for f in Face::ALL {
            let p = find_face(&path, f.name())?;
            if let Some(b) = base {
                let rel = p.strip_prefix(b).unwrap_or(&p).to_string_lossy().into_owned();
                locate(&rel, Some(b))?;
            }
            found.push(p);
        }
        let paths: [PathBuf; 6] = found.try_into().expect("six faces");
        return six_faces(&paths);
    }
    locate(spec, base)?;
    let image = read_linear(&path)?;
    let (w, h) = (image.width, image.height);
    if w == 2 * h {
        Ok(from_equirect(&image, size))
    } else if w % 4 == 0 && h % 3 == 0 && w / 4 == h / 3 {
        Ok(from_cross(&image, w / 4, false))
    } else if w % 3 == 0 && h % 4 == 0 && w / 3 == h / 4 {
        Ok(from_cross(&image, w / 3, true))
    } else {
        Err(InputError::in_file(
            &path,
            format!(
                "a {w}×{h} image is neither an equirectangular panorama (width = 2 × height) nor a \
                 horizontal (4:3) or vertical (3:4) cube cross"
            ),
        ))
    }
}

/// A linear RGB image.
struct Linear {
    width: usize,
    height: usize,
    pixels: Vec<Rgb>,
}

impl Linear {
    #[inline]
    fn get(&self, x: usize, y: usize) -> Rgb {
        self.pixels[y * self.width + x]
    }
}

fn find_face(dir: &Path, name: &str) -> Result<PathBuf, InputError> {
    for ext in ["png", "hdr", "exr"] {
        let p = dir.join(format!("{name}.{ext}"));
        if p.is_file() {
            return Ok(p);
        }
    }
    Err(InputError::in_file(
        dir,
        format!("no face image {name}.png, {name}.hdr or {name}.exr in this directory"),
    ))
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn read_linear(path: &Path) -> Result<Linear, InputError> {
    // A regular file only, opened without blocking (a FIFO or a device is refused).
    let file = crate::confine::open_regular(path, false).map_err(|m| InputError::in_file(path, m))?;
    let mut reader = image::ImageReader::new(std::io::BufReader::new(file));
    if let Ok(format) = image::ImageFormat::from_path(path) {
        reader.set_format(format);
    }
    let reader =
        reader.with_guessed_format().map_err(|e| InputError::in_file(path, format!("cannot read: {e}")))?;
    let img = reader.decode().map_err(|e| InputError::in_file(path, format!("not a readable image: {e}")))?;
    let float = matches!(img.color(), image::ColorType::Rgb32F | image::ColorType::Rgba32F);
    let (width, height) = (img.width() as usize, img.height() as usize);
    let rgb = img.into_rgb32f();
    let mut pixels = Vec::with_capacity(width * height);
    for (k, p) in rgb.pixels().enumerate() {
        let mut c = p.0;
        if !float {
            c = c.map(srgb_to_linear);
        }
        if !c.iter().all(|v| v.is_finite()) {
            return Err(InputError::in_file(
                path,
                format!("pixel ({}, {}) is not finite", k % width.max(1), k / width.max(1)),
            ));
        }
        let max = crate::limits::MAX_COLOR;
        pixels.push(Rgb::new(c[0].clamp(0.0, max), c[1].clamp(0.0, max), c[2].clamp(0.0, max)));
    }
    if width == 0 || height == 0 {
        return Err(InputError::in_file(path, "the image is empty"));
    }
    Ok(Linear { width, height, pixels })
}

fn six_faces(paths: &[PathBuf; 6]) -> Result<CubeMap, InputError> {
    let mut faces = Vec::with_capacity(6);
    let mut size = 0;
    for (k, p) in paths.iter().enumerate() {
        let img = read_linear(p)?;
        if img.width != img.height {
            return Err(InputError::in_file(
                p,
                format!("a cube face must be square, not {}×{}", img.width, img.height),
            ));
        }
        if k == 0 {
            size = img.width;
        } else if img.width != size {
            return Err(InputError::in_file(
                p,
                format!(
                    "all six faces must have the same size: {} is {}², {} is {size}²",
                    p.display(),
                    img.width,
                    paths[0].display()
                ),
            ));
        }
        faces.push(img.pixels);
    }
    Ok(CubeMap::from_faces(size, faces.try_into().expect("six faces")))
}

fn from_cross(img: &Linear, f: usize, vertical: bool) -> CubeMap {
    // (column, row) of each face's tile in the OpenGL order, and whether it is turned by 180°.
    let tiles: [(usize, usize, bool); 6] = if vertical {
        [(2, 1, false), (0, 1, false), (1, 0, false), (1, 2, false), (1, 1, false), (1, 3, true)]
    } else {
        [(2, 1, false), (0, 1, false), (1, 0, false), (1, 2, false), (1, 1, false), (3, 1, false)]
    };
    let faces = tiles.map(|(tx, ty, turned)| {
        let mut texels = Vec::with_capacity(f * f);
        for j in 0..f {
            for i in 0..f {
                let (x, y) = if turned { (f - 1 - i, f - 1 - j) } else { (i, j) };
                texels.push(img.get(tx * f + x, ty * f + y));
            }
        }
        texels
    });
    CubeMap::from_faces(f, faces)
}

/// Bilinear lookup in the panorama at (u, v) ∈ [0, 1]², wrapping in u.
fn equirect_at(img: &Linear, u: f32, v: f32) -> Rgb {
    let (w, h) = (img.width, img.height);
    let x = u * w as f32 - 0.5;
    let y = (v * h as f32 - 0.5).clamp(0.0, (h - 1) as f32);
    let x0 = x.floor();
    let fx = x - x0;
    let x0 = (x0 as i64).rem_euclid(w as i64) as usize;
    let x1 = (x0 + 1) % w;
    let y0 = y as usize;
    let y1 = (y0 + 1).min(h - 1);
    let fy = y - y0 as f32;
    let top = img.get(x0, y0).lerp(img.get(x1, y0), fx);
    let bottom = img.get(x0, y1).lerp(img.get(x1, y1), fx);
    top.lerp(bottom, fy)
}

/// The panorama's value in unit direction `d` (see the module for the mapping).
fn equirect_dir(img: &Linear, d: Vec3) -> Rgb {
    let u = 0.5 + d.x.atan2(-d.z) / std::f32::consts::TAU;
    let v = d.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI;
    equirect_at(img, u, v)
}

fn from_equirect(img: &Linear, size: usize) -> CubeMap {
    let n = size as f32;
    let faces = Face::ALL.map(|face| {
        let mut texels = Vec::with_capacity(size * size);
        for j in 0..size {
            for i in 0..size {
                let mut c = Rgb::BLACK;
                for (di, dj) in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)] {
                    let d = face.direction((i as f32 + di) / n, (j as f32 + dj) / n).normalize();
                    c += equirect_dir(img, d);
                }
                texels.push(c * 0.25);
            }
        }
        texels
    });
    CubeMap::from_faces(size, faces)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tempdir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("illume-env-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Distinct 8-bit sRGB values per face; the texel at (i, j) also encodes i and j.
    fn face_value(f: usize, i: usize, j: usize) -> [u8; 3] {
        [(40 * f + 10) as u8, (20 * i) as u8, (20 * j) as u8]
    }

    fn linear(c: [u8; 3]) -> Rgb {
        let l = c.map(|v| srgb_to_linear(v as f32 / 255.0));
        Rgb::new(l[0], l[1], l[2])
    }

    fn check(cube: &CubeMap, n: usize) {
        assert_eq!(cube.size(), n);
        for (f, face) in Face::ALL.iter().enumerate() {
            for (i, j) in [(0, 0), (n - 1, 0), (1, n - 1), (2, 1)] {
                let got = cube.texel(*face, i, j);
                assert!(
                    (got - linear(face_value(f, i, j))).max_channel().abs() < 1e-6,
                    "{face:?} ({i}, {j})"
                );
            }
        }
    }

    #[test]
    fn six_faces_and_both_crosses_give_the_same_cube() {
        let n = 4;
        let d = tempdir("faces");
        for (f, face) in Face::ALL.iter().enumerate() {
            let img = image::RgbImage::from_fn(n as u32, n as u32, |i, j| {
                image::Rgb(face_value(f, i as usize, j as usize))
            });
            img.save(d.join(format!("sky_{}.png", face.name()))).unwrap();
            img.save(d.join(format!("{}.png", face.name()))).unwrap();
        }
        check(&load_cube(d.join("sky_{face}.png").to_str().unwrap(), 1).unwrap(), n);
        check(&load_cube(d.to_str().unwrap(), 1).unwrap(), n);

        // Horizontal cross: tiles as in the module's table.
        let tiles = [(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (3, 1)];
        let mut h = image::RgbImage::new(4 * n as u32, 3 * n as u32);
        let mut v = image::RgbImage::new(3 * n as u32, 4 * n as u32);
        for (f, (tx, ty)) in tiles.iter().enumerate() {
            for j in 0..n {
                for i in 0..n {
                    let c = image::Rgb(face_value(f, i, j));
                    h.put_pixel((tx * n + i) as u32, (ty * n + j) as u32, c);
                    // The vertical cross: −Z below −Y, turned by 180°.
                    let (vx, vy) =
                        if f == 5 { (n + n - 1 - i, 3 * n + n - 1 - j) } else { (tx * n + i, ty * n + j) };
                    v.put_pixel(vx as u32, vy as u32, c);
                }
            }
        }
        h.save(d.join("h.png")).unwrap();
        v.save(d.join("v.png")).unwrap();
        check(&load_cube(d.join("h.png").to_str().unwrap(), 1).unwrap(), n);
        check(&load_cube(d.join("v.png").to_str().unwrap(), 1).unwrap(), n);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn an_exr_panorama_converts_to_the_same_directions() {
        // A smooth HDR panorama of the direction itself: L(d) = (d + 1)·2.
        let (w, h) = (128u32, 64u32);
        let img = image::Rgb32FImage::from_fn(w, h, |x, y| {
            let lon = ((x as f32 + 0.5) / w as f32 - 0.5) * std::f32::consts::TAU;
            let polar = (y as f32 + 0.5) / h as f32 * std::f32::consts::PI;
            let d = Vec3::new(polar.sin() * lon.sin(), polar.cos(), -polar.sin() * lon.cos());
            image::Rgb([(d.x + 1.0) * 2.0, (d.y + 1.0) * 2.0, (d.z + 1.0) * 2.0])
        });
        let dir = tempdir("exr");
        let path = dir.join("pano.exr");
        image::DynamicImage::ImageRgb32F(img).save(&path).unwrap();
        let cube = load_cube(path.to_str().unwrap(), 16).unwrap();
        assert_eq!(cube.size(), 16);
        for d in [Vec3::NEG_Z, Vec3::X, Vec3::new(0.3, 0.7, 0.2), Vec3::new(-0.5, -0.6, 0.4)] {
            let d = d.normalize();
            let got = cube.sample(d);
            let expect = Rgb::new((d.x + 1.0) * 2.0, (d.y + 1.0) * 2.0, (d.z + 1.0) * 2.0);
            assert!((got - expect).max_channel().abs() < 0.03, "{d}: {got:?} vs {expect:?}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bad_files_are_input_errors_naming_the_file() {
        let d = tempdir("bad");
        let missing = d.join("nope.hdr");
        let e = load(missing.to_str().unwrap(), 16).unwrap_err();
        assert!(e.to_string().contains("nope.hdr"), "{e}");
        let odd = d.join("odd.png");
        image::RgbImage::new(5, 7).save(&odd).unwrap();
        let e = load(odd.to_str().unwrap(), 16).unwrap_err();
        assert!(e.to_string().contains("odd.png") && e.to_string().contains("5×7"), "{e}");
        let junk = d.join("junk.exr");
        std::fs::write(&junk, b"not an image").unwrap();
        assert!(load(junk.to_str().unwrap(), 16).unwrap_err().to_string().contains("junk.exr"));
        let e = load(d.join("sky_{face}.png").to_str().unwrap(), 16).unwrap_err();
        assert!(e.to_string().contains("sky_px.png"), "{e}");
        assert!(load(d.to_str().unwrap(), 16).unwrap_err().to_string().contains("px.png"));
        assert!(load("procedural", 0).is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn procedural_is_shared() {
        let a = load("procedural", DEFAULT_SIZE).unwrap();
        assert!(Arc::ptr_eq(&a, &procedural()));
        assert_eq!(load("procedural", 8).unwrap().base().size(), 8);
    }
}
