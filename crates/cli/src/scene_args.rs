//! From flags to a scene: INPUT or `--mesh`, the overrides of its objects, and the render
//! settings (flags over the scene file's `[render]` over the defaults). Shared by every
//! command that renders (`render`, `view`, `bench`).

use crate::args::{ImageArgs, NormalsArg, SceneArgs};
use illume_lighting::Rgb;
use illume_raster::RenderSettings;
use illume_scene::builtin::{self, Detail};
use illume_scene::names::{union_edges, union_terms};
use illume_scene::normals::{self, NormalOptions};
use illume_scene::overrides::ToonBands;
use illume_scene::{Background, InputError, Key, Mesh, Overrides, Scene};
use std::path::Path;
use std::sync::Arc;

/// Image defaults when neither a flag nor the scene file gives a value.
pub const DEFAULT_WIDTH: u32 = 960;
/// See [`DEFAULT_WIDTH`].
pub const DEFAULT_HEIGHT: u32 = 720;
/// See [`DEFAULT_WIDTH`].
pub const DEFAULT_SAMPLES: u32 = 4;

/// The scene the arguments describe: INPUT (a scene file, a mesh file or a built-in mesh),
/// `--mesh` alone, or the showcase; with the flags' overrides and camera applied (`image`
/// gives the aspect ratio a framing camera is fitted for). A scene file's `[render]`
/// settings travel in [`Scene::render`]; [`render_settings`] merges them.
pub fn build_scene(a: &SceneArgs, image: &ImageArgs) -> Result<Scene, InputError> {
    let mut scene = match (&a.input, &a.mesh) {
        (Some(_), Some(_)) => {
            return Err(InputError::at_key("--mesh", "give either INPUT or --mesh, not both"));
        }
        (Some(input), None) => illume_scene::open(input, a.detail)?,
        (None, Some(m)) if builtin::NAMES.contains(&m.as_str()) => Scene::single(m, load_mesh(m, a.detail)?),
        (None, Some(m)) => {
            use illume_scene::load::FileKind;
            match FileKind::of(Path::new(m)) {
                Some(FileKind::Scene) => {
                    return Err(InputError::at_key(
                        "--mesh",
                        format!("'{m}' is a scene file: give it as INPUT"),
                    ));
                }
                None => {
                    return Err(InputError::at_key(
                        "--mesh",
                        format!(
                            "'{m}' is neither a built-in mesh ({}) nor a .obj, .gltf or .glb file",
                            builtin::NAMES.join(", ")
                        ),
                    ))
                }
                Some(_) => {}
            }
            // The file's objects and materials alone: its lights and cameras are dropped.
            let imported = illume_scene::load::load_file(Path::new(m))?;
            Scene { warnings: imported.warnings, ..Scene::around(imported.objects) }
        }
        (None, None) => Scene::showcase(),
    };
    apply_overrides(&mut scene, a)?;
    let hints = &scene.render;
    let (w, h) = (
        image.width.or(hints.width).unwrap_or(DEFAULT_WIDTH),
        image.height.or(hints.height).unwrap_or(DEFAULT_HEIGHT),
    );
    // A zero size is refused by the render settings; any aspect does until then.
    let aspect = if w > 0 && h > 0 { w as f32 / h as f32 } else { 1.0 };
    apply_camera(&mut scene, a, aspect)?;
    for w in &scene.warnings {
        warn(a, w.clone())?;
    }
    Ok(scene)
}

/// One warning line on stderr, or with `--strict` the error it becomes.
pub fn warn(a: &SceneArgs, w: InputError) -> Result<(), InputError> {
    if a.strict {
        return Err(InputError { message: format!("{} (an error under --strict)", w.message), ..w });
    }
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "illume: warning: {w}");
    Ok(())
}

/// The warnings about what the camera and the lights reach ([`Scene::view_warnings`]),
/// each through [`warn`]; whether any says that no object is in view.
pub fn warn_view(scene: &Scene, a: &SceneArgs, settings: &RenderSettings) -> Result<bool, InputError> {
    let aspect = settings.width as f32 / settings.height as f32;
    let mut unseen = false;
    for w in scene.view_warnings(aspect) {
        unseen |= w.starts_with("no object");
        warn(a, InputError::new(w))?;
    }
    Ok(unseen)
}

/// The first camera or light flag given, if any (for commands that place their own camera
/// and lights, such as `illume bench`).
pub fn camera_flag(a: &SceneArgs) -> Option<&'static str> {
    [
        ("--eye", a.eye.is_some()),
        ("--target", a.target.is_some()),
        ("--up", a.up.is_some()),
        ("--fov", a.fov.is_some()),
        ("--orthographic", a.orthographic.is_some()),
        ("--near", a.near.is_some()),
        ("--far", a.far.is_some()),
        ("--camera", a.camera.is_some()),
        ("--frame", a.frame),
        ("--no-file-lights", a.no_file_lights),
        ("--no-file-camera", a.no_file_camera),
    ]
    .into_iter()
    .find_map(|(flag, given)| given.then_some(flag))
}

/// Three finite numbers from a flag such as `--eye`.
fn vec3(flag: &str, v: &Option<Vec<f32>>) -> Result<Option<glam::Vec3>, InputError> {
    let Some(v) = v else { return Ok(None) };
    match <[f32; 3]>::try_from(v.as_slice()) {
        Ok(p) if p.iter().all(|c| c.is_finite()) => Ok(Some(glam::Vec3::from(p))),
        Ok(_) => Err(InputError::at_key(flag, "the values must be finite")),
        Err(_) => Err(InputError::at_key(flag, format!("needs three values X,Y,Z, not {}", v.len()))),
    }
}

/// The lights and camera flags: `--no-file-lights`, `--no-file-camera`, `--camera`, then
/// `--fov` / `--orthographic` / `--up` / `--target` / `--eye` over the chosen camera (or the
/// framing one), `--frame`, and the near and far planes (given, else fitted to the scene's
/// bounds whenever a flag changed the camera).
pub fn apply_camera(scene: &mut Scene, a: &SceneArgs, aspect: f32) -> Result<(), InputError> {
    if a.no_file_lights {
        scene.lights = scene.rig_around();
    }
    if a.no_file_camera {
        scene.camera = None;
    }
    if let Some(pick) = &a.camera {
        if scene.cameras.is_empty() {
            return Err(InputError::at_key(
                "--camera",
                "INPUT has no cameras (only a glTF file's are named)",
            ));
        }
        let by_index = pick.parse::<usize>().ok().and_then(|i| scene.cameras.get(i));
        let found = by_index.or_else(|| scene.cameras.iter().find(|(n, _)| n == pick));
        match found {
            Some((_, c)) => scene.camera = Some(*c),
            None => {
                let names: Vec<String> =
                    scene.cameras.iter().enumerate().map(|(i, (n, _))| format!("{i} '{n}'")).collect();
                return Err(InputError::at_key(
                    "--camera",
                    format!("'{pick}' is none of INPUT's cameras: {}", names.join(", ")),
                ));
            }
        }
    }
    let (eye, target, up) = (vec3("--eye", &a.eye)?, vec3("--target", &a.target)?, vec3("--up", &a.up)?);
    let shaped = a.fov.is_some() || a.orthographic.is_some();
    let moved = eye.is_some() || target.is_some() || up.is_some() || shaped || a.frame;
    if !moved && a.near.is_none() && a.far.is_none() {
        return Ok(());
    }
    let framed = scene.camera.is_none();
    let mut c = scene.camera_or_framing(aspect);
    if let Some(fov) = a.fov {
        c.fov_y_deg = fov;
        c.orthographic = None;
    }
    if let Some(h) = a.orthographic {
        c.orthographic = Some(h);
    }
    if let Some(u) = up {
        c.up = u;
    }
    if let Some(t) = target {
        // A framing camera keeps its offset from the target.
        if eye.is_none() && framed {
            c.eye = t + (c.eye - c.target);
        }
        c.target = t;
    }
    if let Some(e) = eye {
        c.eye = e;
    }
    let bounds = scene.bounds();
    // A framing camera given another field of view is framed again with it.
    if a.frame || (framed && eye.is_none() && target.is_none() && shaped) {
        let up = c.up;
        let direction = c.eye - c.target;
        let ortho = c.orthographic;
        // The given height only asks for an orthographic camera: framing fits it.
        c = illume_scene::Camera::framing_with(&bounds, direction, c.fov_y_deg, ortho, aspect);
        if a.orthographic.is_some() && !a.frame {
            c.orthographic = a.orthographic;
        }
        if up.cross(direction).length_squared() > 1e-12 * up.length_squared() * direction.length_squared() {
            c.up = up;
        }
    }
    let c = if moved {
        c.with_planes(&bounds, a.near, a.far)
    } else {
        c.with_planes(&bounds, a.near.or(Some(c.near)), a.far.or(Some(c.far)))
    };
    c.validate().map_err(|e| {
        let flag = match &e.location {
            Some(illume_scene::Location::Key(k)) => match k.as_str() {
                "camera.fov" => "--fov",
                "camera.orthographic" => "--orthographic",
                "camera.near" => "--near",
                "camera.far" if a.far.is_some() => "--far",
                "camera.far" => "--near",
                "camera.up" => "--up",
                "camera.target" if eye.is_some() => "--eye",
                "camera.target" => "--target",
                _ => "--eye",
            },
            _ => "--eye",
        };
        InputError::at_key(flag, e.message)
    })?;
    scene.camera = Some(c);
    Ok(())
}

/// The render settings: each value from its flag, else the scene file's `[render]`, else
/// the default; validated, with errors naming the flag, or the scene file and its key.
pub fn render_settings(
    image: &ImageArgs,
    a: &SceneArgs,
    scene: &Scene,
) -> Result<RenderSettings, InputError> {
    let hints = &scene.render;
    let settings = RenderSettings {
        width: image.width.or(hints.width).unwrap_or(DEFAULT_WIDTH),
        height: image.height.or(hints.height).unwrap_or(DEFAULT_HEIGHT),
        samples: image.samples.or(hints.samples).unwrap_or(DEFAULT_SAMPLES),
        cull_back_faces: a.cull_back_faces || hints.cull_back_faces.unwrap_or(false),
        ..RenderSettings::default()
    };
    // Per setting of SETTING_FLAGS: whether its value came from the scene file (no flag).
    let from_file = [
        image.width.is_none() && hints.width.is_some(),
        image.height.is_none() && hints.height.is_some(),
        image.samples.is_none() && hints.samples.is_some(),
    ];
    settings.validate().map_err(|e| {
        let row = setting_row(&e);
        match (&hints.source, row) {
            (Some(path), Some(i)) if from_file[i] => e.with_path(path),
            _ => flag_names(e),
        }
    })?;
    Ok(settings)
}

/// The render settings' keys (as `RenderSettings::validate` and the scene file's `[render]`
/// name them) and the flags that set them.
const SETTING_FLAGS: [(&str, &str); 3] =
    [("render.width", "--width"), ("render.height", "--height"), ("render.samples", "--samples")];

/// The row of [`SETTING_FLAGS`] an error's key names.
fn setting_row(e: &InputError) -> Option<usize> {
    match &e.location {
        Some(illume_scene::Location::Key(k)) => SETTING_FLAGS.iter().position(|(key, _)| key == k),
        _ => None,
    }
}

/// An error about a render setting given by its flag: the key named as the flag
/// ([`SETTING_FLAGS`]); any other error as it is.
pub fn flag_names(mut e: InputError) -> InputError {
    if let Some(i) = setting_row(&e) {
        e.location = Some(illume_scene::Location::Key(SETTING_FLAGS[i].1.into()));
    }
    e
}

/// A built-in mesh by name, or an OBJ file as one mesh (its materials ignored).
pub fn load_mesh(spec: &str, detail: Option<u32>) -> Result<Mesh, InputError> {
    let detail = detail.map_or(Detail::Default, Detail::Level);
    if let Some(mesh) = builtin::by_name(spec, detail) {
        return Ok(mesh);
    }
    let path = Path::new(spec);
    let ext = path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase());
    match ext.as_deref() {
        Some("obj") => illume_scene::obj::load_obj(path),
        _ => Err(InputError::at_key(
            "--mesh",
            format!("'{spec}' is neither a built-in mesh ({}) nor a .obj file", builtin::NAMES.join(", ")),
        )),
    }
}

/// `--background`: `environment`, `#rrggbb` (sRGB), `r,g,b` (linear) or one linear grey.
fn parse_background(s: &str) -> Result<Background, InputError> {
    let bad = || {
        InputError::at_key(
            "--background",
            format!(
                "'{s}' is not `environment`, #rrggbb, r,g,b or a grey value (finite, ≥ 0, ≤ {:e})",
                illume_scene::limits::MAX_COLOR
            ),
        )
    };
    if s == "environment" {
        return Ok(Background::Environment);
    }
    let color = if let Some(hex) = s.strip_prefix('#') {
        if hex.len() != 6 || !hex.is_ascii() {
            return Err(bad());
        }
        let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).map_err(|_| bad());
        let srgb = |v: u8| {
            let c = v as f32 / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        Rgb::new(srgb(byte(0)?), srgb(byte(2)?), srgb(byte(4)?))
    } else {
        let v: Vec<f32> =
            s.split(',').map(|p| p.trim().parse::<f32>().map_err(|_| bad())).collect::<Result<_, _>>()?;
        match v[..] {
            [g] => Rgb::splat(g),
            [r, g, b] => Rgb::new(r, g, b),
            _ => return Err(bad()),
        }
    };
    if !color.to_array().iter().all(|c| (0.0..=illume_scene::limits::MAX_COLOR).contains(c)) {
        return Err(bad());
    }
    Ok(Background::Color(color))
}

/// How the command line names each override: the flag that sets it.
fn flag(a: &SceneArgs, key: Key) -> &'static str {
    match key {
        Key::Shading => "--shading",
        Key::Reflection => "--reflection",
        Key::Specular => "--specular",
        Key::Terms => "--terms",
        Key::Highlight => "--no-highlight",
        Key::Shininess => "--shininess",
        Key::Glossiness => "--glossiness",
        Key::Ior if a.ior.is_none() && a.eta.is_some() => "--eta",
        Key::Ior => "--ior",
        Key::Opacity => "--opacity",
        Key::Gooch(_) => "--gooch",
        Key::ToonBands | Key::ToonThresholds => "--toon-bands",
        Key::ToonSoftness => "--toon-softness",
        Key::HighlightThreshold => "--no-highlight",
        Key::Fresnel => "--fresnel",
        Key::Dispersion => "--dispersion",
        Key::Outline => "--outline",
        Key::OutlineWidth => "--outline-width",
        Key::OutlineColor => "--outline-color",
        Key::OutlineCrease => "--outline-crease",
        Key::OutlineEdges => "--outline-edges",
    }
}

/// The overrides the flags give (values are checked when they are applied). Only the
/// command line's own spellings are read here: `--eta` for `1/ior`, four numbers in
/// `--gooch`, three in `--outline-color`.
pub fn overrides(a: &SceneArgs) -> Result<Overrides, InputError> {
    if let Some(eta) = a.eta {
        if !(eta > 0.0 && eta.is_finite()) {
            return Err(InputError::at_key("--eta", format!("must be finite and > 0, not {eta}")));
        }
    }
    let gooch = match &a.gooch {
        None => [None; 4],
        Some(v) => match <[f32; 4]>::try_from(v.as_slice()) {
            Ok(p) => p.map(Some),
            Err(_) => {
                return Err(InputError::at_key(
                    "--gooch",
                    format!("needs four values b,y,alpha,beta, not {}", v.len()),
                ))
            }
        },
    };
    let outline_color = match &a.outline_color {
        None => None,
        Some(c) => match <[f32; 3]>::try_from(c.as_slice()) {
            Ok([r, g, b]) => Some(Rgb::new(r, g, b)),
            Err(_) => {
                return Err(InputError::at_key(
                    "--outline-color",
                    format!("needs three values R,G,B, not {}", c.len()),
                ))
            }
        },
    };
    Ok(Overrides {
        shading: a.shading,
        reflection: a.reflection,
        specular: a.specular,
        terms: a.terms.as_deref().map(union_terms),
        highlight: a.no_highlight.then_some(false),
        shininess: a.shininess,
        glossiness: a.glossiness,
        ior: a.ior.or(a.eta.map(|eta| 1.0 / eta)),
        opacity: a.opacity,
        gooch,
        toon_bands: a.toon_bands.map(ToonBands::Even),
        toon_softness: a.toon_softness,
        highlight_threshold: None,
        fresnel: a.fresnel.then_some(true),
        dispersion: a.dispersion,
        outline: a.outline.then_some(true),
        outline_width: a.outline_width,
        outline_color,
        outline_crease: a.outline_crease,
        outline_edges: a.outline_edges.as_deref().map(union_edges),
    })
}

/// `--shadows` (every light casts shadows, keeping a scene file's settings), then
/// `--shadow-map-size` and `--shadow-softness` on every shadowed light.
fn apply_shadows(scene: &mut Scene, a: &SceneArgs) -> Result<(), InputError> {
    if a.shadows {
        for l in &mut scene.lights {
            l.set_shadow(Some(l.shadow().unwrap_or_default()));
        }
    }
    let given = [
        ("--shadow-map-size", a.shadow_map_size.is_some()),
        ("--shadow-softness", a.shadow_softness.is_some()),
    ];
    if let Some((flag, _)) = given.iter().find(|(_, g)| *g) {
        if !scene.lights.iter().any(|l| l.shadow().is_some()) {
            return Err(InputError::at_key(*flag, "no light casts shadows: add --shadows"));
        }
    }
    for l in &mut scene.lights {
        let Some(mut shadow) = l.shadow() else { continue };
        shadow.map_size = a.shadow_map_size.unwrap_or(shadow.map_size);
        shadow.softness = a.shadow_softness.unwrap_or(shadow.softness);
        match shadow.check() {
            Err(("shadow_map_size", m)) => return Err(InputError::at_key("--shadow-map-size", m)),
            Err(("shadow_softness", m)) => return Err(InputError::at_key("--shadow-softness", m)),
            _ => l.set_shadow(Some(shadow)),
        }
    }
    Ok(())
}

/// Applies the flags that override the scene: the environment, the background, vertex
/// normals, and the [`overrides`] of its objects and outline style.
pub fn apply_overrides(scene: &mut Scene, a: &SceneArgs) -> Result<(), InputError> {
    let over = overrides(a)?;
    let keys = |key: Key, message: String| match key {
        // One flag holds Gooch's four values: say which one is wrong.
        Key::Gooch(i) => {
            let name = ["b", "y", "alpha", "beta"].get(i).copied().unwrap_or("each value");
            InputError::at_key("--gooch", format!("{name} {message}"))
        }
        _ => InputError::at_key(flag(a, key), message),
    };
    over.check(&keys)?;
    if let Some(c) = a.crease_angle {
        if !(0.0..=180.0).contains(&c) {
            return Err(InputError::at_key(
                "--crease-angle",
                format!("must be between 0 and 180 degrees, not {c}"),
            ));
        }
    }
    // --environment-size alone re-bakes the procedural environment at that size.
    let spec = a
        .environment
        .as_deref()
        .or((a.environment_size != illume_scene::environment::DEFAULT_SIZE).then_some("procedural"));
    if let Some(spec) = spec {
        let env = illume_scene::environment::load(spec, a.environment_size).map_err(|mut e| {
            if e.path.is_none() {
                e.location = Some(illume_scene::Location::Key("--environment-size".into()));
            }
            e
        })?;
        scene.environment = Some(env);
    }
    if let Some(b) = &a.background {
        scene.background = Some(parse_background(b)?);
    }
    if a.normals == NormalsArg::Average || a.weld || a.crease_angle.is_some() {
        let opts = NormalOptions { weld: a.weld, crease_angle_deg: a.crease_angle };
        for o in &mut scene.objects {
            o.mesh = Arc::new(normals::compute_vertex_normals(&o.mesh, &opts));
        }
    }
    over.apply(scene, &keys)?;
    // A model's parameters for no object of that model are a mistake worth saying.
    let uses = |key: Key| scene.objects.iter().any(|o| key.applies_to(&o.reflection));
    if a.gooch.is_some() && !uses(Key::Gooch(0)) {
        return Err(InputError::at_key("--gooch", "no object uses the Gooch model (add --reflection gooch)"));
    }
    for (key, given) in
        [(Key::ToonBands, a.toon_bands.is_some()), (Key::ToonSoftness, a.toon_softness.is_some())]
    {
        if given && !uses(key) {
            return Err(InputError::at_key(
                flag(a, key),
                "no object uses the toon or cel model (add --reflection toon or --reflection cel)",
            ));
        }
    }
    apply_shadows(scene, a)?;
    let style = [
        ("--outline-width", a.outline_width.is_some()),
        ("--outline-color", a.outline_color.is_some()),
        ("--outline-crease", a.outline_crease.is_some()),
        ("--outline-edges", a.outline_edges.is_some()),
    ];
    if let Some((flag, _)) = style.iter().find(|(_, g)| *g) {
        if !scene.objects.iter().any(|o| o.is_outlined()) {
            return Err(InputError::at_key(
                *flag,
                "no object is outlined: add --outline or --reflection cel",
            ));
        }
    }
    Ok(())
}
