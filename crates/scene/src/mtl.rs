//! Wavefront MTL material libraries, mapped to the Phong illumination model.
//!
//! | MTL | meaning | becomes |
//! |---|---|---|
//! | `newmtl NAME` | starts a material | |
//! | `Ka r [g b]` | ambient reflectance | M_a (default: M_d) |
//! | `Kd r [g b]` | diffuse reflectance | M_d (default 0.8 grey) |
//! | `Ks r [g b]` | specular reflectance | M_s (default 0.5 grey) |
//! | `Ns p` | specular exponent | p, ≥ 0 (default 32) |
//! | `d x` / `Tr x` | dissolve / transparency (`d = 1 − Tr`) | opacity α in [0, 1] (default 1); below 1 the object is blended |
//! | `map_d [-clamp on] FILE` | dissolve texture (a scalar: the image's alpha where it has an alpha channel, as Blender's OBJ importer links it, else its first channel; linear) | alpha per point `d·A_d` ([`Maps::dissolve`]): the object is blended per pixel ([`Maps::blend`]) |
//! | `Ni n` | optical density | index of refraction, > 0 (default 1.5) |
//! | `map_Kd [-clamp on] FILE` | diffuse texture t (PNG, sRGB) | multiplies M_d and M_a ([`Maps`]); `-clamp on` clamps to the edge, else it repeats; its alpha is not read (Blender links its colour only; `map_d` gives alpha) |
//! | `map_Ks [-clamp on] FILE` | specular texture (sRGB) | multiplies M_s |
//! | `Ke r [g b]` | emission | the material's emission, added after lighting (default black; white where only `map_Ke` is given) |
//! | `map_Ke [-clamp on] FILE` | emission texture (sRGB) | multiplies the emission |
//! | `norm`, `map_Bump`, `bump` `[-bm s] [-clamp on] FILE` | a tangent-space normal map (linear), as Blender and three.js read `map_Bump` | the shading normal, x and y times `-bm` (default 1); tangents generated (MikkTSpace) |
//!
//! A colour with one number is a grey (`g` and `b` default to `r`, as the format says).
//! Out-of-range but harmless values, as exporters write them, are read with a warning (one
//! line each, with the line): `Ni` ≤ 0 (many write `Ni 0` for "not set") gets the default
//! 1.5, `Ns` < 0 becomes 0, `d` or `Tr` outside [0, 1] is clamped into it, a reflectance
//! `Ka`/`Kd`/`Ks` below 0 (or beyond [`crate::limits::MAX_COLOR`]) is clamped; a name that is
//! not UTF-8 is read as Latin-1 ([`crate::text`]); a statement before any `newmtl` is read
//! past. What cannot be read (a word that is not
//! a number, a colour with two numbers) stays an error. [`parse_mtl`] is the strict form:
//! the first warning is its error.
//! A map's image is read relative to the MTL file's folder, confined to it
//! ([`crate::confine`]); one that cannot be used (another format, missing, other options
//! than `-clamp`) is left out, and one warning line on stderr names each such map of the
//! file. Other statements (`illum`, `map_Ka`, ...) are read past. Parsed by
//! hand rather than by `tobj`, so that every problem is reported with its line, and no input
//! panics.

use crate::error::InputError;
use crate::texture::Encoding;
use illume_lighting::texture::{Maps, NormalMap, Sampler, Texture, Wrap};
use illume_lighting::{Material, Rgb};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// One material of a library.
#[derive(Clone, Debug, PartialEq)]
pub struct MtlMaterial {
    /// Its `newmtl` name.
    pub name: String,
    /// The material: colours and exponent, opacity from `d` / `Tr` and index of refraction
    /// from `Ni` where given (otherwise [`Material::default`]'s).
    pub material: Material,
    /// Its textures: `map_Kd` as the base colour (none by default).
    pub maps: Maps,
}

/// Reads the MTL file at `path`, strictly ([`parse_mtl`]).
pub fn load_mtl(path: &Path) -> Result<Vec<MtlMaterial>, InputError> {
    let bytes = crate::confine::read_named(path).map_err(|m| InputError::in_file(path, m))?;
    let mut warnings = Vec::new();
    let materials = parse_mtl_bytes(&bytes, path, &mut warnings)?;
    strict(materials, warnings)
}

/// Parses the raw contents of an MTL file read from `path` (for messages), leniently: what
/// is read with a default is added to `warnings`.
pub fn parse_mtl_bytes(
    bytes: &[u8],
    path: &Path,
    warnings: &mut Vec<InputError>,
) -> Result<Vec<MtlMaterial>, InputError> {
    let text = crate::text::decode(bytes, path, "an MTL file", &["newmtl"], warnings)?;
    parse_mtl_lenient(&text, path, warnings)
}

/// `materials`, or the first warning as an error.
fn strict(materials: Vec<MtlMaterial>, warnings: Vec<InputError>) -> Result<Vec<MtlMaterial>, InputError> {
    match warnings.into_iter().next() {
        Some(w) => Err(w),
        None => Ok(materials),
    }
}

/// A material being read: colours not yet given stay `None` until the end.
#[derive(Default)]
struct Partial {
    name: String,
    ka: Option<Rgb>,
    kd: Option<Rgb>,
    ks: Option<Rgb>,
    ns: Option<f32>,
    opacity: Option<f32>,
    ior: Option<f32>,
    diffuse_map: Option<Arc<Texture>>,
    specular_map: Option<Arc<Texture>>,
    ke: Option<Rgb>,
    emissive_map: Option<Arc<Texture>>,
    normal_map: Option<(Arc<Texture>, f32)>,
    dissolve_map: Option<Arc<Texture>>,
}

impl Partial {
    fn finish(self) -> MtlMaterial {
        let d = Material::default();
        let diffuse = self.kd.unwrap_or(d.diffuse);
        MtlMaterial {
            name: self.name,
            material: Material {
                ambient: self.ka.unwrap_or(diffuse),
                diffuse,
                specular: self.ks.unwrap_or(d.specular),
                shininess: self.ns.unwrap_or(d.shininess),
                ior: self.ior.unwrap_or(d.ior),
                opacity: self.opacity.unwrap_or(d.opacity),
                emission: self.ke.unwrap_or(if self.emissive_map.is_some() {
                    Rgb::WHITE
                } else {
                    Rgb::BLACK
                }),
                ..d
            },
            maps: Maps {
                base_color: self.diffuse_map,
                specular: self.specular_map,
                emissive: self.emissive_map,
                normal: self.normal_map.map(|(texture, scale)| NormalMap { texture, scale }),
                // A dissolve texture blends per point, as Blender sets the material's blend
                // mode for `map_d`.
                blend: self.dissolve_map.is_some(),
                dissolve: self.dissolve_map,
                ..Maps::default()
            },
        }
    }
}

/// Parses MTL `text` as if read from `path` (for messages), strictly: a value the lenient
/// form reads with a warning is an error here.
pub fn parse_mtl(text: &str, path: &Path) -> Result<Vec<MtlMaterial>, InputError> {
    let mut warnings = Vec::new();
    let materials = parse_mtl_lenient(text, path, &mut warnings)?;
    strict(materials, warnings)
}

/// Parses MTL `text` as if read from `path` (for messages); each harmless value out of
/// range is read with its default and one line in `warnings`.
pub fn parse_mtl_lenient(
    text: &str,
    path: &Path,
    warnings: &mut Vec<InputError>,
) -> Result<Vec<MtlMaterial>, InputError> {
    let mut done = Vec::new();
    let mut current: Option<Partial> = None;
    // Each map file read once; what could not be used, for the one warning line.
    let mut maps: TextureCache = HashMap::new();
    let mut problems: Vec<String> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let err = |m: String| InputError::at_line(path, i + 1, m);
        let line = line.split('#').next().unwrap_or("");
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else { continue };
        if keyword == "newmtl" {
            let name = line.trim_start().strip_prefix("newmtl").unwrap_or("").trim();
            if name.is_empty() {
                return Err(err("'newmtl' needs a material name".into()));
            }
            if let Some(m) = current.take() {
                done.push(m.finish());
            }
            current = Some(Partial { name: name.to_string(), ..Partial::default() });
            continue;
        }
        let map = matches!(keyword, "map_Kd" | "map_Ks" | "map_Ke" | "map_d" | "norm" | "map_Bump" | "bump");
        let known = map || matches!(keyword, "Ka" | "Kd" | "Ks" | "Ke" | "Ns" | "d" | "Tr" | "Ni");
        if !known {
            continue;
        }
        let Some(m) = current.as_mut() else {
            // Belongs to no material: read past, with a warning.
            warnings.push(err(format!("'{keyword}' before any 'newmtl': ignored")));
            continue;
        };
        if map {
            let args = line.trim_start().strip_prefix(keyword).unwrap_or("").trim();
            let normal = matches!(keyword, "norm" | "map_Bump" | "bump");
            let encoding = match keyword {
                _ if normal => Encoding::Linear,
                "map_d" => Encoding::Scalar,
                "map_Kd" => Encoding::SrgbOpaque,
                _ => Encoding::Srgb,
            };
            match texture_map(args, path, &mut maps, encoding, normal) {
                Ok((t, scale)) => match keyword {
                    "map_Kd" => m.diffuse_map = t,
                    "map_Ks" => m.specular_map = t,
                    "map_Ke" => m.emissive_map = t,
                    "map_d" => m.dissolve_map = t,
                    _ => m.normal_map = t.map(|t| (t, scale)),
                },
                Err(why) => problems.push(format!("line {}: {keyword} ({why})", i + 1)),
            }
            continue;
        }
        let numbers: Vec<&str> = words.collect();
        match keyword {
            "Ka" | "Kd" | "Ks" | "Ke" => {
                let c = color(&numbers).map_err(|e| err(format!("'{keyword}': {e}")))?;
                // A reflectance out of range (a negative one from a careless exporter):
                // clamped, with a warning.
                let max = crate::limits::MAX_COLOR;
                let fixed = Rgb::new(c.r.clamp(0.0, max), c.g.clamp(0.0, max), c.b.clamp(0.0, max));
                if fixed != c {
                    warnings.push(err(format!(
                        "'{keyword}': a reflectance must be ≥ 0 and ≤ {max:e}, not {:?}: clamped to {:?}",
                        c.to_array(),
                        fixed.to_array()
                    )));
                }
                let c = fixed;
                match keyword {
                    "Ka" => m.ka = Some(c),
                    "Kd" => m.kd = Some(c),
                    "Ke" => m.ke = Some(c),
                    _ => m.ks = Some(c),
                }
            }
            _ => {
                let x = single(&numbers).map_err(|e| err(format!("'{keyword}': {e}")))?;
                // Out of range: read as `fixed`, with a warning that says so.
                let mut range = |ok: bool, what: &str, fixed: f32, how: &str| {
                    if ok {
                        x
                    } else {
                        warnings.push(err(format!("'{keyword}' {what}, not {x}: {how}")));
                        fixed
                    }
                };
                match keyword {
                    "Ns" => {
                        m.ns = Some(range(x >= 0.0, "(the specular exponent) must be ≥ 0", 0.0, "read as 0"));
                    }
                    "d" => {
                        let ok = (0.0..=1.0).contains(&x);
                        let fixed = x.clamp(0.0, 1.0);
                        let how = format!("read as {fixed}");
                        m.opacity = Some(range(ok, "(dissolve, the opacity) must be in [0, 1]", fixed, &how));
                    }
                    "Tr" => {
                        let ok = (0.0..=1.0).contains(&x);
                        let fixed = x.clamp(0.0, 1.0);
                        let how = format!("read as {fixed}");
                        m.opacity = Some(1.0 - range(ok, "(transparency) must be in [0, 1]", fixed, &how));
                    }
                    _ => {
                        let d = Material::default().ior;
                        let how = format!("the default {d} is used");
                        m.ior = Some(range(x > 0.0, "(the index of refraction) must be > 0", d, &how));
                    }
                }
            }
        }
    }
    if let Some(m) = current.take() {
        done.push(m.finish());
    }
    if !problems.is_empty() {
        warnings.push(InputError::in_file(path, format!("drawn without {}", problems.join("; "))));
    }
    Ok(done)
}

/// Map files read once: by name, clamping and encoding.
type TextureCache = HashMap<(String, bool, Encoding), Option<Arc<Texture>>>;

/// The texture of a map statement's `ARGS` in the MTL file `path` (options, then the file
/// name) decoded as `encoding`, from `cache` if read before, and its `-bm` scale (1 unless
/// given; only where `bump_scale` allows the option).
fn texture_map(
    args: &str,
    path: &Path,
    cache: &mut TextureCache,
    encoding: Encoding,
    bump_scale: bool,
) -> Result<(Option<Arc<Texture>>, f32), String> {
    let mut rest = args;
    let mut clamp = false;
    let mut scale = 1.0;
    while rest.starts_with('-') {
        let (option, after) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
        let (value, after) = after.trim_start().split_once(char::is_whitespace).unwrap_or((after.trim(), ""));
        match (option, value) {
            ("-clamp", "on") => clamp = true,
            ("-clamp", "off") => clamp = false,
            ("-bm", v) if bump_scale => scale = number(v)?,
            _ => return Err(format!("the option '{option}' is not supported")),
        }
        rest = after.trim_start();
    }
    let name = rest.trim();
    if name.is_empty() {
        return Err("it needs a file name".into());
    }
    let key = (name.to_string(), clamp, encoding);
    if let Some(done) = cache.get(&key) {
        return Ok((done.clone(), scale));
    }
    let wrap = if clamp { Wrap::Clamp } else { Wrap::Repeat };
    let sampler = Sampler { wrap_u: wrap, wrap_v: wrap, ..Sampler::default() };
    let read =
        crate::confine::read_referenced(crate::confine::folder_of(path), name).and_then(|(_, bytes)| {
            crate::texture::decode(&bytes, encoding, sampler).map_err(|m| format!("'{name}' {m}"))
        });
    let texture = read.map(Arc::new);
    cache.insert(key, texture.as_ref().ok().cloned());
    texture.map(|t| (Some(t), scale))
}

fn number(word: &str) -> Result<f32, String> {
    match word.parse::<f32>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("'{word}' is not a finite number")),
        Err(_) => Err(format!("'{word}' is not a number")),
    }
}

fn single(words: &[&str]) -> Result<f32, String> {
    match words {
        [w] => number(w),
        _ => Err(format!("needs one number, found {} value(s)", words.len())),
    }
}

fn color(words: &[&str]) -> Result<Rgb, String> {
    if words.first().is_some_and(|w| *w == "spectral" || *w == "xyz") {
        return Err(format!("'{}' colours are not supported; give r g b", words[0]));
    }
    let c = match words {
        [r] => {
            let r = number(r)?;
            [r, r, r]
        }
        [r, g, b] => [number(r)?, number(g)?, number(b)?],
        _ => return Err(format!("needs r g b (or one number for a grey), found {} value(s)", words.len())),
    };
    // The range is the caller's (a warning); here only what is not a colour at all.
    Ok(Rgb::new(c[0], c[1], c[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Vec<MtlMaterial>, InputError> {
        parse_mtl(text, Path::new("t.mtl"))
    }

    #[test]
    fn maps_every_statement() {
        // The map names a file that is not there: read past with one warning (an error of
        // the strict form).
        let text =
            "# comment\nnewmtl red\nKa 0.1 0 0\nKd 0.8 0.1 0.1\nKs 0.5\nNs 96\nd 0.25\nNi 1.45\nillum 2\n\
             map_Kd red.png\nnewmtl plain\nKd 0.2 0.3 0.4\nTr 0.75\n";
        assert!(parse(text).unwrap_err().to_string().contains("map_Kd"));
        let mut warnings = Vec::new();
        let m = parse_mtl_bytes(text.as_bytes(), Path::new("t.mtl"), &mut warnings).unwrap();
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(warnings[0].to_string().contains("map_Kd ('red.png': no such file)"), "{}", warnings[0]);
        assert_eq!(m.len(), 2);
        assert_eq!(m[0].name, "red");
        assert_eq!(m[0].material.ambient, Rgb::new(0.1, 0.0, 0.0));
        assert_eq!(m[0].material.diffuse, Rgb::new(0.8, 0.1, 0.1));
        assert_eq!(m[0].material.specular, Rgb::splat(0.5), "one number is a grey");
        assert_eq!(m[0].material.shininess, 96.0);
        assert_eq!((m[0].material.opacity, m[0].material.ior), (0.25, 1.45));
        // Ka defaults to Kd; Tr is 1 − d.
        assert_eq!(m[1].material.ambient, Rgb::new(0.2, 0.3, 0.4));
        assert_eq!(m[1].material.opacity, 0.25);
        assert_eq!(m[1].material.ior, Material::default().ior);
    }

    #[test]
    fn harmless_values_out_of_range_load_with_one_warning_each() {
        let text = "newmtl a\nNi 0\nNs -4\nd 1.5\nnewmtl b\nTr -0.5\nKd -0.1 0.5 2\n";
        let mut w = Vec::new();
        let m = parse_mtl_lenient(text, Path::new("t.mtl"), &mut w).unwrap();
        assert_eq!(m[0].material.ior, Material::default().ior);
        assert_eq!((m[0].material.shininess, m[0].material.opacity), (0.0, 1.0));
        assert_eq!(m[1].material.opacity, 1.0);
        assert_eq!(m[1].material.diffuse, Rgb::new(0.0, 0.5, 2.0), "clamped below 0 only");
        let lines: Vec<_> = w.iter().map(|e| e.location.clone()).collect();
        assert_eq!(lines, [2, 3, 4, 6, 7].map(|l| Some(crate::Location::Line(l))));
        assert!(w[0].to_string().starts_with("t.mtl:2: 'Ni'"), "{}", w[0]);
        // A statement that belongs to no material is read past.
        let mut w = Vec::new();
        let m = parse_mtl_lenient("Kd 1 0 0\nnewmtl a\n", Path::new("t.mtl"), &mut w).unwrap();
        assert_eq!((m.len(), m[0].material.diffuse), (1, Material::default().diffuse));
        assert_eq!(w.len(), 1);
        assert!(w[0].to_string().starts_with("t.mtl:1: 'Kd' before any 'newmtl'"), "{}", w[0]);
        // Latin-1 names: one warning; the name decodes byte by byte.
        let mut w = Vec::new();
        let m = parse_mtl_bytes(b"newmtl caf\xe9\nKd 1 0 0\n", Path::new("t.mtl"), &mut w).unwrap();
        assert_eq!(m[0].name, "caf\u{e9}");
        assert_eq!(w.len(), 1);
    }

    #[test]
    fn map_d_is_the_dissolve_in_alpha_and_map_kd_gives_colour_only() {
        let dir = std::env::temp_dir().join(format!("illume-mtl-map-d-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("inner")).unwrap();
        // One RGBA image as both the colour and the dissolve (as exporters write it).
        image::RgbaImage::from_raw(1, 1, vec![255, 255, 255, 51])
            .unwrap()
            .save(dir.join("inner/leaf.png"))
            .unwrap();
        let path = dir.join("inner/t.mtl");
        let text = "newmtl leaf\nd 0.5\nmap_Kd leaf.png\nmap_d leaf.png\nnewmtl out\nmap_d ../leaf.png\n";
        let mut w = Vec::new();
        let m = parse_mtl_lenient(text, &path, &mut w).unwrap();
        let leaf = &m[0].maps;
        assert!(leaf.blend, "map_d blends");
        let d = leaf.dissolve.as_ref().expect("map_d is read");
        assert!((d.levels()[0].texel(0, 0)[3] - 0.2).abs() < 1e-6, "the image's alpha");
        assert_eq!(
            leaf.base_color.as_ref().unwrap().levels()[0].texel(0, 0)[3],
            1.0,
            "map_Kd's alpha is not read"
        );
        assert_eq!(m[0].material.opacity, 0.5, "d stays the factor");
        // A map_d outside the MTL file's folder is refused: drawn without, one warning.
        assert!(m[1].maps.dissolve.is_none() && !m[1].maps.blend);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].to_string().contains("line 6: map_d"), "{}", w[0]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn errors_have_lines() {
        for (text, line, needle) in [
            ("Kd 1 1 1\n", 1, "before any 'newmtl'"),
            ("newmtl a\nKd 1 1\n", 2, "r g b"),
            ("newmtl a\n\nNs -4\n", 3, "≥ 0"),
            ("newmtl a\nd 2\n", 2, "[0, 1]"),
            ("newmtl a\nNi 0\n", 2, "> 0"),
            ("newmtl a\nKd nan 0 0\n", 2, "finite"),
            ("newmtl a\nKs x y z\n", 2, "not a number"),
            ("newmtl\n", 1, "name"),
        ] {
            let e = parse(text).unwrap_err();
            assert_eq!(e.location, Some(crate::Location::Line(line)), "{text:?}: {e}");
            assert!(e.message.contains(needle), "{text:?}: {e}");
        }
    }
}
