//! The scene file: a TOML description of camera, render settings, ambient light, lights and
//! objects. Every key, its unit, default and valid range is in `docs/scene-format.md`.
//!
//! ```toml
//! ambient = 0.08                     # S_ambient: [r, g, b] or one number
//!
//! [camera]
//! eye = [0, 2, 5]
//! target = [0, 0.5, 0]
//! fov = 40                           # vertical, degrees
//!
//! [[light]]
//! type = "spot"
//! position = [0, 4, 0]
//! direction = [0, -1, 0]             # where the cone points
//! angle = 25                         # θ, degrees from the axis to the edge
//!
//! [[object]]
//! mesh = "teapot"                    # built-in, or a .obj / .gltf / .glb path
//! shading = "gouraud"
//! transform = { translate = [0, 0, 0], rotate = [0, 30, 0], scale = 1 }
//! material = { model = "phong", color = [0.7, 0.1, 0.1], shininess = 60 }
//! ```
//!
//! Parsing is two steps: serde reads the text into [`schema`]'s structs (syntax errors,
//! unknown keys and wrong types are reported there, with toml's byte span turned into a
//! line), then [`build`] checks every value and makes the [`Scene`], reporting problems as
//! `file:line: 'key': message`. Mesh and environment paths are relative to the scene file and
//! confined to its folder ([`crate::confine`]).

mod build;
pub mod schema;

use crate::error::InputError;
use crate::scene::Scene;
use std::path::Path;

/// Reads and checks the scene file at `path`, loading the meshes it refers to.
pub fn load_scene(path: &Path) -> Result<Scene, InputError> {
    let bytes = crate::confine::read_named(path).map_err(|m| InputError::in_file(path, m))?;
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count() + 1;
        InputError::at_line(path, line, "this is not text (invalid UTF-8); is it really a scene file?")
    })?;
    parse_scene(text, path)
}

/// Parses scene-file `text` as if read from `path` (mesh paths are relative to its folder).
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, InputError> {
    let def: schema::SceneDef = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| line_of(text, s.start));
        let mut message = e.message().trim_end().to_string();
        // The parser names no key in a type error: find it in the text.
        if let Some(key) = e.span().and_then(|s| key_at(text, s.start)) {
            message = format!("'{key}': {message}");
        }
        match line {
            Some(l) => InputError::at_line(path, l, message),
            None => InputError::in_file(path, message),
        }
    })?;
    build::scene(def, &build::Ctx { text, path, warnings: Default::default() })
}

/// The dotted key whose value starts at byte `offset` (`render.width`, `light[1].color`,
/// `object[0].material.bands` inside an inline table), from the table headers above it and
/// the `key =` before it on its line; `None` where no `=` precedes it (a key itself).
fn key_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let mut table = String::new();
    let mut counts: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for line in text[..line_start].lines() {
        let t = line.split('#').next().unwrap_or("").trim();
        if let Some(name) = t.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
            let n = counts.entry(name.trim().to_string()).or_insert(0);
            table = format!("{}[{}]", name.trim(), *n);
            *n += 1;
        } else if let Some(name) = t.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            // `[object.material]` below `[[object]]` belongs to the last object.
            let name = name.trim();
            let (head, rest) = name.split_once('.').unwrap_or((name, ""));
            table = match counts.get(head) {
                Some(n) if !rest.is_empty() => format!("{head}[{}].{rest}", n - 1),
                _ => name.to_string(),
            };
        }
    }
    let before = text.get(line_start..offset)?;
    let key_before = |s: &str| -> Option<String> {
        let s = s.trim_end().strip_suffix('=')?.trim_end();
        let start = s
            .rfind(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '"')))
            .map_or(0, |i| i + s[i..].chars().next().map_or(1, char::len_utf8));
        let k = s[start..].trim_matches('"');
        (!k.is_empty()).then(|| k.to_string())
    };
    let inner = key_before(&before[..before.rfind('=')? + 1])?;
    let mut parts: Vec<String> = Vec::new();
    if !table.is_empty() {
        parts.push(table);
    }
    // Inside an inline table: its own key first.
    if let Some(brace) = before.find('{') {
        if let Some(outer) = key_before(&before[..before[..brace].rfind('=').map_or(0, |i| i + 1)]) {
            parts.push(outer);
        }
    }
    parts.push(inner);
    Some(parts.join("."))
}

/// The 1-based line of byte `offset` in `text`.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Location;
    use glam::Vec3;
    use illume_lighting::{Attenuation, Light, Reflection, Rgb, Specular};

    fn parse(text: &str) -> Result<Scene, InputError> {
        parse_scene(text, Path::new("s.toml"))
    }

    fn line(e: &InputError) -> Option<usize> {
        match e.location {
            Some(Location::Line(l)) => Some(l),
            _ => None,
        }
    }

    #[test]
    fn material_maps_are_read_beside_the_file_and_a_missing_one_names_its_key() {
        let dir = std::env::temp_dir().join(format!("illume-scene-maps-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        image::RgbImage::from_pixel(2, 2, image::Rgb([255, 128, 0])).save(dir.join("c.png")).unwrap();
        image::RgbImage::from_pixel(1, 1, image::Rgb([128, 128, 255])).save(dir.join("n.png")).unwrap();
        let file = dir.join("s.toml");
        let text = "[[object]]\nmesh = \"plane\"\nmaterial = { diffuse_map = \"c.png\", normal_map = \"n.png\", \
                    normal_scale = 0.5, emission = [0.1, 0.2, 0.3], occlusion_map = \"c.png\", occlusion_strength = 0.25 }\n";
        std::fs::write(&file, text).unwrap();
        let scene = load_scene(&file).unwrap();
        let o = &scene.objects[0];
        let c = o.maps.base_color.as_ref().expect("diffuse_map");
        assert_eq!(c.size(), (2, 2));
        // sRGB decoded: 255 → 1, 0 → 0.
        assert_eq!(c.sample(0.5, 0.5, 0.0), Rgb::new(1.0, crate::texture::srgb_byte(128), 0.0));
        assert_eq!(o.maps.normal.as_ref().map(|n| n.scale), Some(0.5));
        assert!(o.mesh.tangents.is_some(), "MikkTSpace tangents for the normal map");
        assert_eq!(o.maps.occlusion.as_ref().map(|n| n.strength), Some(0.25));
        assert_eq!(o.material.emission, Rgb::new(0.1, 0.2, 0.3));
        // A missing file: an error on its line naming the key.
        std::fs::write(&file, "[[object]]\nmesh = \"plane\"\nmaterial = { specular_map = \"gone.png\" }\n")
            .unwrap();
        let e = load_scene(&file).unwrap_err();
        assert_eq!(line(&e), Some(3), "{e}");
        assert!(e.message.contains("object[0].material.specular_map"), "{e}");
        // Outside the folder: refused as every path a scene file names.
        std::fs::write(&file, "[[object]]\nmesh = \"plane\"\nmaterial = { normal_map = \"../n.png\" }\n")
            .unwrap();
        assert!(load_scene(&file).is_err());
        std::fs::write(&file, "[[object]]\nmesh = \"plane\"\nmaterial = { occlusion_strength = 2 }\n")
            .unwrap();
        assert!(load_scene(&file).unwrap_err().message.contains("occlusion_strength"));
    }

    const FULL: &str = r#"
ambient = [0.1, 0.2, 0.3]

[camera]
eye = [0, 2, 5]
target = [0, 0, 0]
up = [0, 1, 0]
fov = 30
near = 0.5
far = 20

[render]
width = 64
height = 32
samples = 9
background = 0.5
encoding = "linear"
bit_depth = 16
cull_back_faces = true
exposure = -1.5
tonemap = "khronos-neutral"

[[light]]
type = "directional"
direction = [0, -2, 0]
color = 0.5
intensity = 2

[[light]]
type = "point"
position = [1, 2, 3]
attenuation = { type = "polynomial", constant = 1, linear = 0.5, quadratic = 0.25 }

[[light]]
type = "spot"
position = [0, 4, 0]
direction = [0, -1, 0]
angle = 30
inner_angle = 20
attenuation = { type = "inverse-square", range = 10 }

[[object]]
name = "ball"
mesh = "icosphere"
detail = 1
shading = "gouraud"
transform = { translate = [1, 0, 0], scale = 2 }

[object.material]
model = "phong"
color = [0.5, 0.25, 0.125]
diffuse = [0.4, 0.4, 0.4]
specular = 0.75
shininess = 12
lobe = "blinn-phong"
terms = ["diffuse", "specular"]
ior = 1.5
opacity = 0.5
"#;

    #[test]
    fn shadow_keys_are_read() {
        let s = parse(
            "[[light]]\ntype = \"spot\"\nposition = [0, 3, 0]\ndirection = [0, -1, 0]\nangle = 30\nshadows = true\nshadow_map_size = 512\nshadow_softness = 2.5\nshadow_bias = 0.25\nshadow_normal_offset = 2\n\n[[light]]\ntype = \"directional\"\ndirection = [0, -1, 0]\nshadows = true\n\n[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\n\n[[object]]\nmesh = \"cube\"\ncast_shadows = false\nreceive_shadows = false\n\n[[object]]\nmesh = \"plane\"\n",
        )
        .unwrap();
        let shadow =
            illume_lighting::Shadow { map_size: 512, softness: 2.5, depth_bias: 0.25, normal_offset: 2.0 };
        assert_eq!(s.lights[0].shadow(), Some(shadow));
        assert_eq!(s.lights[1].shadow(), Some(illume_lighting::Shadow::default()));
        assert_eq!(s.lights[2].shadow(), None);
        assert!(!s.objects[0].cast_shadows && !s.objects[0].receive_shadows);
        assert!(s.objects[1].cast_shadows && s.objects[1].receive_shadows);
    }

    #[test]
    fn every_key_is_read() {
        let s = parse(FULL).unwrap();
        assert_eq!(s.ambient, Rgb::new(0.1, 0.2, 0.3));
        let c = s.camera.unwrap();
        assert_eq!((c.eye, c.fov_y_deg, c.near, c.far), (Vec3::new(0.0, 2.0, 5.0), 30.0, 0.5, 20.0));
        let r = &s.render;
        assert_eq!((r.width, r.height, r.samples), (Some(64), Some(32), Some(9)));
        assert_eq!(s.background, Some(crate::Background::Color(Rgb::splat(0.5))));
        assert_eq!(r.encoding, Some(crate::OutputEncoding::Linear));
        assert_eq!((r.bit_depth, r.cull_back_faces), (Some(16), Some(true)));
        assert_eq!((r.exposure, r.tone_map), (Some(-1.5), Some(illume_lighting::ToneMap::KhronosNeutral)));
        assert_eq!(r.source.as_deref(), Some(Path::new("s.toml")));
        assert_eq!(s.lights.len(), 3);
        match s.lights[0] {
            Light::Directional(d) => {
                assert_eq!(d.direction(), Vec3::NEG_Y, "normalized");
                assert_eq!(d.color, Rgb::splat(1.0), "colour × intensity");
            }
            _ => panic!("light 0 is directional"),
        }
        match s.lights[1] {
            Light::Point(p) => {
                assert_eq!(p.position, Vec3::new(1.0, 2.0, 3.0));
                assert_eq!(p.color, Rgb::WHITE, "white by default");
                assert_eq!(
                    p.attenuation,
                    Attenuation::Polynomial { constant: 1.0, linear: 0.5, quadratic: 0.25 }
                );
            }
            _ => panic!("light 1 is a point light"),
        }
        match s.lights[2] {
            Light::Spot(sp) => {
                assert!((sp.angle() - 30f32.to_radians()).abs() < 1e-6);
                assert!((sp.inner_angle().unwrap() - 20f32.to_radians()).abs() < 1e-6);
                assert_eq!(sp.attenuation, Attenuation::InverseSquare { range: Some(10.0) });
            }
            _ => panic!("light 2 is a spot"),
        }
        let o = &s.objects[0];
        assert_eq!(o.name, "ball");
        assert_eq!(o.mesh.triangle_count(), 80, "icosphere level 1");
        assert_eq!(o.shading, crate::ShadingModel::Gouraud);
        assert_eq!(o.transform.point(Vec3::X), Vec3::new(3.0, 0.0, 0.0), "scale 2, then translate");
        assert_eq!(o.material.ambient, Rgb::new(0.5, 0.25, 0.125), "color sets M_a");
        assert_eq!(o.material.diffuse, Rgb::splat(0.4), "diffuse wins over color");
        assert_eq!(o.material.specular, Rgb::splat(0.75));
        assert_eq!(o.material.shininess, 12.0);
        let Reflection::Phong(m) = o.reflection else { panic!("the Phong model") };
        assert_eq!(m.specular, Specular::BlinnPhong);
        assert!(!m.terms.ambient && m.terms.diffuse && m.terms.specular);
        assert_eq!((o.material.ior, o.material.opacity), (1.5, 0.5));
    }

    #[test]
    fn every_reflection_model_and_its_keys() {
        let s = parse(
            "[outline]\nwidth = 3\ncolor = [1, 0, 0]\ncrease_angle = 30\nedges = [\"silhouettes\"]\n\
             [[object]]\nmesh = \"cube\"\noutline = true\n\
             material = { model = \"gooch\", blue = 0.5, yellow = 0.3, alpha = 0.1, beta = 0.7, highlight = false }\n\
             [[object]]\nmesh = \"cube\"\nmaterial = { model = \"cel\", bands = 4, softness = 0.05 }\n\
             [[object]]\nmesh = \"cube\"\nmaterial = { model = \"refract\", ior = 1.33, fresnel = true, dispersion = 0.02 }\n\
             [[object]]\nmesh = \"cube\"\nmaterial = { model = \"glossy\", glossiness = 0.4 }\n",
        )
        .unwrap();
        assert_eq!((s.outline.width, s.outline.crease_angle_deg), (3.0, 30.0));
        assert!(s.outline.edges.silhouettes && !s.outline.edges.creases && !s.outline.edges.borders);
        assert!(s.objects[0].outline);
        let Reflection::Gooch(g) = s.objects[0].reflection else { panic!("gooch") };
        assert_eq!((g.blue, g.yellow, g.alpha, g.beta, g.highlight), (0.5, 0.3, 0.1, 0.7, None));
        let Reflection::Cel(t) = s.objects[1].reflection else { panic!("cel") };
        let mut four = illume_lighting::Toon::bands(4).unwrap();
        four.softness = 0.05;
        assert_eq!(t, four);
        let Reflection::Refract(r) = s.objects[2].reflection else { panic!("refract") };
        assert!(r.fresnel && r.dispersion == 0.02 && s.objects[2].material.ior == 1.33);
        assert!(matches!(s.objects[3].reflection, Reflection::Glossy(_)));
        assert_eq!(s.objects[3].material.glossiness, 0.4);
        // A parameter of another model is refused, with its key and line.
        let e = parse("[[object]]\nmesh = \"cube\"\n\n[object.material]\nmodel = \"phong\"\nbands = 3\n")
            .unwrap_err();
        assert_eq!(line(&e), Some(6), "{e}");
        assert!(e.message.contains("'object[0].material.bands'") && e.message.contains("phong"), "{e}");
        let e =
            parse("[[object]]\nmesh = \"cube\"\nmaterial = { model = \"toon\", bands = 99 }\n").unwrap_err();
        assert!(e.message.contains("bands"), "{e}");
        let e = parse("[outline]\nwidth = 0\n[[object]]\nmesh = \"cube\"\n").unwrap_err();
        assert_eq!(line(&e), Some(2), "{e}");
    }

    #[test]
    fn matrix_rows_as_written() {
        let s = parse(
            "[[object]]\nmesh = \"cube\"\ntransform = { matrix = [[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]] }\n",
        )
        .unwrap();
        assert_eq!(s.objects[0].transform.point(Vec3::ZERO), Vec3::new(5.0, 0.0, 0.0));
        assert!(s.camera.is_none(), "no [camera]: framing");
    }

    #[test]
    fn unknown_keys_are_named_with_their_line() {
        let e = parse("ambient = 0.1\n\n[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\ncolour = 1\n")
            .unwrap_err();
        assert_eq!(line(&e), Some(6), "{e}");
        assert!(e.message.contains("colour"), "{e}");
        let e = parse("[[object]]\nmesh = \"cube\"\n[object.material]\nshinyness = 3\n").unwrap_err();
        assert_eq!(line(&e), Some(4), "{e}");
        assert!(e.message.contains("shinyness"), "{e}");
    }

    #[test]
    fn values_out_of_range_name_key_and_line() {
        let obj = "[[object]]\nmesh = \"cube\"\n";
        for (text, at, key) in [
            (format!("[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nfov = 0\n{obj}"), 4, "camera.fov"),
            (format!("[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 5]\n{obj}"), 3, "camera.target"),
            (format!("[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\nangle = 180\n{obj}"), 5, "light[0].angle"),
            (format!("[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\nangle = 20\ninner_angle = 25\n{obj}"), 6, "light[0].inner_angle"),
            (format!("[[light]]\ntype = \"point\"\nposition = [0, nan, 0]\n{obj}"), 3, "light[0].position"),
            (format!("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\nangle = 3\n{obj}"), 4, "light[0].angle"),
            (format!("[[light]]\ntype = \"directional\"\ndirection = [0, 0, 0]\n{obj}"), 3, "light[0].direction"),
            (format!("[[light]]\ntype = \"directional\"\n{obj}"), 1, "light[0].direction"),
            (format!("{obj}material = {{ shininess = -1 }}\n"), 3, "object[0].material.shininess"),
            (format!("{obj}material = {{ color = [1, inf, 0] }}\n"), 3, "object[0].material.color"),
            (format!("{obj}transform = {{ scale = [1, 0, 1] }}\n"), 3, "object[0].transform.scale"),
            (format!("[render]\nwidth = 0\n{obj}"), 2, "render.width"),
            (format!("[render]\nbit_depth = 12\n{obj}"), 2, "render.bit_depth"),
            (format!("[render]\nexposure = 100\n{obj}"), 2, "render.exposure"),
            (format!("[render]\n\ntonemap = \"filmic\"\n{obj}"), 3, "render.tonemap"),
            (format!("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\nshadows = true\nshadow_map_size = 8\n{obj}"), 5, "light[0].shadow_map_size"),
            (format!("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\nshadows = true\nshadow_softness = -1\n{obj}"), 5, "light[0].shadow_softness"),
            (format!("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\nshadows = true\nshadow_bias = 20\n{obj}"), 5, "light[0].shadow_bias"),
            (format!("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\nshadow_softness = 2\n{obj}"), 4, "light[0].shadow_softness"),
            (format!("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\nshadows = false\nshadow_map_size = 512\n{obj}"), 5, "light[0].shadow_map_size"),
            ("[[object]]\nmesh = \"nothing.obj\"\n".to_string(), 2, "object[0].mesh"),
            ("[[object]]\nmesh = \"hexagon\"\n".to_string(), 2, "object[0].mesh"),
        ] {
            let e = parse(&text).unwrap_err();
            assert_eq!(line(&e), Some(at), "{text}\n{e}");
            assert!(e.message.contains(&format!("'{key}'")), "{text}\n{e}");
        }
    }

    #[test]
    fn wrong_types_name_their_key() {
        let obj = "[[object]]\nmesh = \"cube\"\n";
        for (text, key) in [
            ("ambient = \"dim\"\n[[object]]\nmesh = \"cube\"\n".to_string(), "'ambient'"),
            (format!("[render]\nwidth = \"four\"\n{obj}"), "'render.width'"),
            (format!("[render]\nsamples = 4\ncull_back_faces = 1\n{obj}"), "'render.cull_back_faces'"),
            (format!("[camera]\neye = [0, 1, 5]\ntarget = \"origin\"\n{obj}"), "'camera.target'"),
            (
                format!("{obj}[[light]]\ntype = \"point\"\n[[light]]\ntype = \"point\"\nposition = \"up\"\n"),
                "'light[1].position'",
            ),
            (
                format!(
                    "{obj}[[object]]\nmesh = \"cube\"\nmaterial = {{ model = \"toon\", bands = \"3\" }}\n"
                ),
                "'object[1].material.bands'",
            ),
            (format!("{obj}[object.material]\nshininess = \"high\"\n"), "'object[0].material.shininess'"),
        ] {
            let e = parse(&text).unwrap_err();
            assert!(e.message.starts_with(key) && e.message.contains("invalid type"), "{text}: {e}");
            assert!(matches!(e.location, Some(crate::Location::Line(_))), "{e}");
        }
        // Found by the fuzzer: a multi-byte character right before the key.
        assert!(parse("[[object]]\nmesh = \"s-1phg}inin\u{feff}ess = -5\n").is_err());
        assert_eq!(key_at("é= 1", 3).as_deref(), None);
    }

    #[test]
    fn syntax_errors_and_empty_scenes() {
        let e = parse("ambient = 0.1\n[camera\n").unwrap_err();
        assert_eq!(line(&e), Some(2), "{e}");
        let e = parse("ambient = 0.1\n").unwrap_err();
        assert!(e.message.contains("no [[object]]"), "{e}");
        let e = parse("[[object]]\nmesh = 3\n").unwrap_err();
        assert_eq!(line(&e), Some(2), "{e}");
        let e = parse("[[light]]\ntype = \"laser\"\n").unwrap_err();
        assert_eq!(line(&e), Some(2), "{e}");
        assert!(e.message.contains("laser"), "{e}");
    }
}
