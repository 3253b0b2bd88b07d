//! `illume render`: build the scene from INPUT and the flags, render it, write the image.

use crate::args::{
    AovArg, EdgeArg, EncodingArg, ImageArgs, NormalsArg, ReflectionArg, RenderArgs, SceneArgs, ShadingArg,
    SpecularArg, TermArg,
};
use crate::progress::Bar;
use crate::Failure;
use illume_lighting::reflection::MAX_BANDS;
use illume_lighting::{Gooch, PhongIllumination, Reflection, RefractOptions, Rgb, Specular, Terms, Toon};
use illume_raster::aov::{self, Aov};
use illume_raster::{output, Encoding, Format, RenderSettings};
use illume_scene::builtin::{self, Detail};
use illume_scene::normals::{self, NormalOptions};
use illume_scene::{Background, InputError, Mesh, OutlineEdges, OutputEncoding, Scene, ShadingModel};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Image defaults when neither a flag nor the scene file gives a value.
pub const DEFAULT_WIDTH: u32 = 960;
/// See [`DEFAULT_WIDTH`].
pub const DEFAULT_HEIGHT: u32 = 720;
/// See [`DEFAULT_WIDTH`].
pub const DEFAULT_SAMPLES: u32 = 4;

/// Runs `illume render`.
pub fn run(a: &RenderArgs) -> Result<(), Failure> {
    check_output_path(a)?;
    let scene = build_scene(&a.scene)?;
    let format = output_format(a, &scene)?;
    let settings = render_settings(&a.image, &a.scene, &scene)?;

    let bar = Bar::new("rendering", a.quiet);
    let report = |done: u64, total: u64| bar.update(done, total);
    let image = with_threads(a.image.threads, || {
        illume_raster::render_with_progress(&scene, &settings, Some(&report))
    })?
    .map_err(flag_names)?;
    bar.finish();
    warn_if_blank(&image, &scene, &settings);
    let encoding = match a.encoding {
        Some(EncodingArg::Srgb) => Encoding::Srgb,
        Some(EncodingArg::Linear) => Encoding::Linear,
        None => match scene.render.encoding {
            Some(OutputEncoding::Linear) => Encoding::Linear,
            Some(OutputEncoding::Srgb) | None => Encoding::Srgb,
        },
    };
    // Every output goes to a temporary file first; all are renamed into place only when all
    // were written, so a failure leaves every old output as it was.
    let mut staged = vec![stage(&image, &a.out, format, encoding, a.force)?];
    let size = (image.width, image.height);
    drop(image);
    let terms = a
        .aov
        .iter()
        .any(|x| matches!(x, AovArg::Ambient | AovArg::Diffuse | AovArg::Specular | AovArg::Environment));
    if terms && !a.quiet {
        let stylised =
            |r: &Reflection| matches!(r, Reflection::Gooch(_) | Reflection::Toon(_) | Reflection::Cel(_));
        for o in scene.objects.iter().filter(|o| stylised(&o.reflection)) {
            eprintln!(
                "note: '{}' uses the {} model, which has no Phong or environment terms: it is black in the term images",
                o.name,
                o.reflection.name()
            );
        }
    }
    let mut done = Vec::new();
    for aov in a.aov.iter().map(|&x| aov_of(x)) {
        if done.contains(&aov) {
            continue;
        }
        done.push(aov);
        let bar = Bar::new(aov.name(), a.quiet);
        let report = |d: u64, t: u64| bar.update(d, t);
        let image = with_threads(a.image.threads, || aov::render_aov(&scene, &settings, aov, Some(&report)))?
            .map_err(flag_names)?;
        bar.finish();
        let path = aov_path(&a.out, aov);
        let enc = if aov.is_data() { Encoding::Linear } else { encoding };
        staged.push(stage(&image, &path, format, enc, a.force)?);
    }
    let written: Vec<PathBuf> = staged.iter().map(|s| s.target().to_path_buf()).collect();
    output::commit_all(staged).map_err(|e| Failure::Other(e.to_string()))?;
    if !a.quiet {
        eprintln!("wrote {} ({}×{})", a.out.display(), size.0, size.1);
        for p in &written[1..] {
            eprintln!("wrote {}", p.display());
        }
    }
    Ok(())
}

/// `image` encoded and written to a temporary file beside `path` (see [`output::Staged`]).
fn stage(
    image: &illume_raster::Image,
    path: &Path,
    format: Format,
    encoding: Encoding,
    force: bool,
) -> Result<output::Staged, Failure> {
    let bytes = output::encode(image, format, encoding)
        .map_err(|m| Failure::Other(format!("{}: cannot encode: {m}", path.display())))?;
    output::Staged::new(path, &bytes, force).map_err(|e| Failure::Other(e.to_string()))
}

/// Warns when every pixel is the background colour: nothing of the scene is in view.
fn warn_if_blank(image: &illume_raster::Image, scene: &Scene, settings: &RenderSettings) {
    let background = match scene.background {
        Some(Background::Color(c)) => c,
        Some(Background::Environment) => return,
        None => settings.background,
    };
    // Averaging equal samples may round in the last bit.
    let near = |x: f32, y: f32| (x - y).abs() <= 1e-6 * y.abs().max(1e-6);
    let blank = image
        .pixels
        .iter()
        .all(|p| near(p.r, background.r) && near(p.g, background.g) && near(p.b, background.b));
    if blank {
        eprintln!(
            "illume: warning: nothing of the scene is visible: every pixel is the background \
             (is the camera looking at the objects? are they inside its near and far planes?)"
        );
    }
}

fn aov_of(a: AovArg) -> Aov {
    match a {
        AovArg::Ambient => Aov::Ambient,
        AovArg::Diffuse => Aov::Diffuse,
        AovArg::Specular => Aov::Specular,
        AovArg::Environment => Aov::Environment,
        AovArg::Normal => Aov::Normal,
        AovArg::Depth => Aov::Depth,
        AovArg::NDotL => Aov::NDotL,
    }
}

/// `dir/name.png` → `dir/name.<aov>.png`.
fn aov_path(out: &Path, aov: Aov) -> PathBuf {
    let stem = out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let ext = out.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default();
    out.with_file_name(format!("{stem}.{}.{ext}", aov.name()))
}

/// The scene the arguments describe: INPUT (a scene file, a mesh file or a built-in mesh),
/// `--mesh` alone, or the showcase; with the flags' overrides applied. A scene file's
/// `[render]` settings travel in [`Scene::render`]; [`render_settings`] merges them.
pub fn build_scene(a: &SceneArgs) -> Result<Scene, InputError> {
    let mut scene = match (&a.input, &a.mesh) {
        (Some(_), Some(_)) => {
            return Err(InputError::at_key("--mesh", "give either INPUT or --mesh, not both"));
        }
        (Some(input), None) => illume_scene::open(input, a.detail)?,
        (None, Some(m)) if builtin::NAMES.contains(&m.as_str()) => Scene::single(m, load_mesh(m, a.detail)?),
        (None, Some(m)) => {
            if illume_scene::load::FileKind::of(Path::new(m)) == Some(illume_scene::load::FileKind::Scene) {
                return Err(InputError::at_key("--mesh", format!("'{m}' is a scene file: give it as INPUT")));
            }
            illume_scene::open(m, a.detail).map_err(|e| {
                if e.path.is_none() && e.location.is_none() {
                    InputError::at_key("--mesh", e.message)
                } else {
                    e
                }
            })?
        }
        (None, None) => Scene::showcase(),
    };
    apply_overrides(&mut scene, a)?;
    Ok(scene)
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
    settings.validate().map_err(|e| {
        let from_flag = match &e.location {
            Some(illume_scene::Location::Key(k)) => match k.as_str() {
                "render.width" => image.width.is_some() || hints.width.is_none(),
                "render.height" => image.height.is_some() || hints.height.is_none(),
                "render.samples" => image.samples.is_some() || hints.samples.is_none(),
                _ => true,
            },
            _ => true,
        };
        match (&hints.source, from_flag) {
            (Some(path), false) => e.with_path(path),
            _ => flag_names(e),
        }
    })?;
    Ok(settings)
}

/// The most worker threads `--threads` may ask for: 4 × the cores (threads beyond the cores
/// only wait, and thousands of them exhaust the system).
pub fn max_threads() -> usize {
    4 * std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Runs `f` on a pool of `threads` workers (1 to [`max_threads`]), or on the global pool.
pub fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T, Failure> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(InputError::at_key("--threads", "must be at least 1").into()),
        Some(n) if n > max_threads() => Err(InputError::at_key(
            "--threads",
            format!("must be at most {} (4 × the {} cores), not {n}", max_threads(), max_threads() / 4),
        )
        .into()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Failure::Other(format!("cannot start {n} threads: {e}")))?;
            Ok(pool.install(f))
        }
    }
}

/// Renames settings keys to the flags that set them.
pub fn flag_names(mut e: InputError) -> InputError {
    if let Some(illume_scene::Location::Key(k)) = &e.location {
        let flag = match k.as_str() {
            "render.width" => Some("--width"),
            "render.height" => Some("--height"),
            "render.samples" => Some("--samples"),
            _ => None,
        };
        if let Some(f) = flag {
            e.location = Some(illume_scene::Location::Key(f.into()));
        }
    }
    e
}

/// The output format from `--out` and the bit depth (flag, else scene file, else 8).
fn output_format(a: &RenderArgs, scene: &Scene) -> Result<Format, InputError> {
    let bits = a.bit_depth.or(scene.render.bit_depth).unwrap_or(8);
    if bits != 8 && bits != 16 {
        return Err(InputError::at_key("--bit-depth", format!("must be 8 or 16, not {bits}")));
    }
    Format::for_path(&a.out, bits).ok_or_else(|| {
        InputError::at_key("--out", format!("{}: the file name must end in .png or .exr", a.out.display()))
    })
}

/// Checks the output flags before any work, so bad input never costs a render.
fn check_output_path(a: &RenderArgs) -> Result<(), InputError> {
    if let Some(b) = a.bit_depth {
        if b != 8 && b != 16 {
            return Err(InputError::at_key("--bit-depth", format!("must be 8 or 16, not {b}")));
        }
    }
    if Format::for_path(&a.out, 8).is_none() {
        return Err(InputError::at_key(
            "--out",
            format!("{}: the file name must end in .png or .exr", a.out.display()),
        ));
    }
    if let Some(dir) = a.out.parent() {
        if !dir.as_os_str().is_empty() && !dir.is_dir() {
            return Err(InputError::at_key("--out", format!("{}: no such directory", dir.display())));
        }
    }
    if a.out.is_dir() {
        return Err(InputError::at_key("--out", format!("{} is a directory", a.out.display())));
    }
    // Every file the run writes: what stands there must be replaceable.
    let aovs = a.aov.iter().map(|&x| ("--aov", aov_path(&a.out, aov_of(x))));
    for (flag, path) in std::iter::once(("--out", a.out.clone())).chain(aovs) {
        output::check_target(&path, a.force)
            .map_err(|m| InputError::at_key(flag, format!("{}: {m}", path.display())))?;
    }
    Ok(())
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

/// Applies the flags that override the scene's objects.
pub fn apply_overrides(scene: &mut Scene, a: &SceneArgs) -> Result<(), InputError> {
    if let Some(p) = a.shininess {
        if !(p.is_finite() && p >= 0.0) {
            return Err(InputError::at_key(
                "--shininess",
                format!("the exponent p must be finite and ≥ 0, not {p}"),
            ));
        }
    }
    if let Some(c) = a.crease_angle {
        if !(0.0..=180.0).contains(&c) {
            return Err(InputError::at_key(
                "--crease-angle",
                format!("must be between 0 and 180 degrees, not {c}"),
            ));
        }
    }
    let unit = |flag: &str, v: Option<f32>| match v {
        Some(x) if !(0.0..=1.0).contains(&x) => {
            Err(InputError::at_key(flag, format!("must be between 0 and 1, not {x}")))
        }
        _ => Ok(()),
    };
    unit("--glossiness", a.glossiness)?;
    unit("--opacity", a.opacity)?;
    let positive = |flag: &str, v: Option<f32>| match v {
        Some(x) if !(x > 0.0 && x.is_finite()) => {
            Err(InputError::at_key(flag, format!("must be finite and > 0, not {x}")))
        }
        _ => Ok(()),
    };
    positive("--ior", a.ior)?;
    positive("--eta", a.eta)?;
    let ior = a.ior.or(a.eta.map(|eta| 1.0 / eta));
    if let Some(d) = a.dispersion {
        if !(d >= 0.0 && d.is_finite()) {
            return Err(InputError::at_key("--dispersion", format!("must be finite and ≥ 0, not {d}")));
        }
        let least =
            ior.unwrap_or_else(|| scene.objects.iter().map(|o| o.material.ior).fold(f32::INFINITY, f32::min));
        if least - d <= 0.0 {
            return Err(InputError::at_key(
                "--dispersion",
                format!("the red channel's index ior − δ = {least} − {d} must stay > 0"),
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
    let recompute = a.normals == NormalsArg::Average || a.weld || a.crease_angle.is_some();
    let opts = NormalOptions { weld: a.weld, crease_angle_deg: a.crease_angle };
    let (mut gooch_seen, mut toon_seen) = (false, false);
    for o in &mut scene.objects {
        if recompute {
            o.mesh = Arc::new(normals::compute_vertex_normals(&o.mesh, &opts));
        }
        if let Some(s) = a.shading {
            o.shading = match s {
                ShadingArg::Flat => ShadingModel::Flat,
                ShadingArg::Gouraud => ShadingModel::Gouraud,
                ShadingArg::Phong => ShadingModel::Phong,
            };
        }
        match a.reflection {
            None => {}
            Some(ReflectionArg::Phong) => o.reflection = Reflection::Phong(PhongIllumination::default()),
            Some(ReflectionArg::Gooch) => o.reflection = Reflection::Gooch(Gooch::default()),
            Some(ReflectionArg::Toon) => o.reflection = Reflection::Toon(Toon::default()),
            Some(ReflectionArg::Cel) => o.reflection = Reflection::Cel(Toon::default()),
            Some(ReflectionArg::Mirror) => o.reflection = Reflection::Mirror(PhongIllumination::default()),
            Some(ReflectionArg::Glossy) => o.reflection = Reflection::Glossy(PhongIllumination::default()),
            Some(ReflectionArg::Refract) => o.reflection = Reflection::Refract(RefractOptions::default()),
        }
        if let Reflection::Refract(options) = &mut o.reflection {
            options.fresnel |= a.fresnel;
            if let Some(d) = a.dispersion {
                options.dispersion = d;
            }
        }
        if let Some(g) = a.glossiness {
            o.material.glossiness = g;
        }
        if let Some(ior) = ior {
            o.material.ior = ior;
        }
        if let Some(alpha) = a.opacity {
            o.material.opacity = alpha;
        }
        let lobe = a.specular.map(|s| match s {
            SpecularArg::Phong => Specular::Phong,
            SpecularArg::BlinnPhong => Specular::BlinnPhong,
        });
        match &mut o.reflection {
            Reflection::Phong(model)
            | Reflection::Mirror(model)
            | Reflection::Glossy(model)
            | Reflection::Refract(RefractOptions { phong: model, .. }) => {
                if let Some(l) = lobe {
                    model.specular = l;
                }
                if let Some(terms) = &a.terms {
                    model.terms = Terms {
                        ambient: terms.contains(&TermArg::Ambient),
                        diffuse: terms.contains(&TermArg::Diffuse),
                        specular: terms.contains(&TermArg::Specular),
                    };
                }
            }
            Reflection::Gooch(model) => {
                gooch_seen = true;
                if let Some(g) = &a.gooch {
                    let [blue, yellow, alpha, beta] = gooch_params(g)?;
                    *model = Gooch { blue, yellow, alpha, beta, ..*model };
                }
                if let (Some(l), Some(h)) = (lobe, &mut model.highlight) {
                    *h = l;
                }
                if a.no_highlight {
                    model.highlight = None;
                }
            }
            Reflection::Toon(model) | Reflection::Cel(model) => {
                toon_seen = true;
                if let Some(n) = a.toon_bands {
                    let mut bands = Toon::bands(n).ok_or_else(|| {
                        InputError::at_key(
                            "--toon-bands",
                            format!("must be between 1 and {MAX_BANDS}, not {n}"),
                        )
                    })?;
                    bands.softness = model.softness.min(bands.max_softness());
                    bands.specular = model.specular;
                    *model = bands;
                }
                if let Some(w) = a.toon_softness {
                    if !(w >= 0.0 && w <= model.max_softness()) {
                        return Err(InputError::at_key(
                            "--toon-softness",
                            format!(
                                "must be between 0 and the gap between two band edges ({}), not {w}",
                                model.max_softness()
                            ),
                        ));
                    }
                    model.softness = w;
                }
                if let (Some(l), Some(spec)) = (lobe, &mut model.specular) {
                    spec.lobe = l;
                }
                if a.no_highlight {
                    model.specular = None;
                }
            }
        }
        if let Some(p) = a.shininess {
            o.material.shininess = p;
        }
    }
    apply_outline(scene, a)?;
    if a.gooch.is_some() && !gooch_seen {
        return Err(InputError::at_key("--gooch", "no object uses the Gooch model (add --reflection gooch)"));
    }
    for (flag, given) in
        [("--toon-bands", a.toon_bands.is_some()), ("--toon-softness", a.toon_softness.is_some())]
    {
        if given && !toon_seen {
            return Err(InputError::at_key(
                flag,
                "no object uses the toon or cel model (add --reflection toon or --reflection cel)",
            ));
        }
    }
    Ok(())
}

/// The outline flags: `--outline` for every object, the style for all outlines.
fn apply_outline(scene: &mut Scene, a: &SceneArgs) -> Result<(), InputError> {
    if a.outline {
        for o in &mut scene.objects {
            o.outline = true;
        }
    }
    let style = &mut scene.outline;
    if let Some(w) = a.outline_width {
        style.width = w;
    }
    if let Some(c) = &a.outline_color {
        let Ok([r, g, b]) = <[f32; 3]>::try_from(c.as_slice()) else {
            return Err(InputError::at_key(
                "--outline-color",
                format!("needs three values R,G,B, not {}", c.len()),
            ));
        };
        style.color = Rgb::new(r, g, b);
    }
    if let Some(deg) = a.outline_crease {
        style.crease_angle_deg = deg;
    }
    if let Some(edges) = &a.outline_edges {
        style.edges = OutlineEdges {
            silhouettes: edges.contains(&EdgeArg::Silhouettes),
            creases: edges.contains(&EdgeArg::Creases),
            borders: edges.contains(&EdgeArg::Borders),
        };
    }
    style.validate().map_err(|mut e| {
        if let Some(illume_scene::Location::Key(k)) = &e.location {
            let flag = match k.as_str() {
                "outline.width" => "--outline-width",
                "outline.color" => "--outline-color",
                _ => "--outline-crease",
            };
            e.location = Some(illume_scene::Location::Key(flag.into()));
        }
        e
    })?;
    let given = [
        ("--outline-width", a.outline_width.is_some()),
        ("--outline-color", a.outline_color.is_some()),
        ("--outline-crease", a.outline_crease.is_some()),
        ("--outline-edges", a.outline_edges.is_some()),
    ];
    if let Some((flag, _)) = given.iter().find(|(_, g)| *g) {
        if !scene.objects.iter().any(|o| o.is_outlined()) {
            return Err(InputError::at_key(
                *flag,
                "no object is outlined: add --outline or --reflection cel",
            ));
        }
    }
    Ok(())
}

/// `--gooch b,y,α,β`: four values in [0, 1].
fn gooch_params(v: &[f32]) -> Result<[f32; 4], InputError> {
    let Ok(p) = <[f32; 4]>::try_from(v) else {
        return Err(InputError::at_key(
            "--gooch",
            format!("needs four values b,y,alpha,beta, not {}", v.len()),
        ));
    };
    if let Some(x) = p.iter().find(|x| !(0.0..=1.0).contains(*x)) {
        return Err(InputError::at_key(
            "--gooch",
            format!("each of b, y, alpha, beta must be in [0, 1], not {x}"),
        ));
    }
    Ok(p)
}
