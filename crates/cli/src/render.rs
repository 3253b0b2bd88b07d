//! `illume render`: build the scene from INPUT and the flags, render it, write the image.

use crate::args::RenderArgs;
use crate::pool::with_threads;
use crate::progress::Bar;
use crate::scene_args::{build_scene, flag_names, render_settings, warn_view};
use crate::Failure;
use illume_lighting::Reflection;
use illume_raster::aov::{self, Aov};
use illume_raster::{output, Encoding, Format, RenderSettings};
use illume_scene::{Background, InputError, Named, OutputEncoding, Scene};
use std::path::{Path, PathBuf};

/// Runs `illume render`.
pub fn run(a: &RenderArgs) -> Result<(), Failure> {
    check_output_path(a)?;
    let scene = build_scene(&a.scene, &a.image)?;
    let format = output_format(a, &scene)?;
    let settings = render_settings(&a.image, &a.scene, &scene)?;
    let display = crate::display::display_of(a.exposure, a.tonemap, &scene)?;
    let unseen = warn_view(&scene, &a.scene, &settings)?;

    let bar = Bar::new("rendering", a.quiet);
    let report = |done: u64, total: u64| bar.update(done, total);
    // The canvas keeps the frame's shadow maps for the AOVs below.
    let mut canvas = illume_raster::Canvas::new();
    with_threads(a.image.threads, || {
        illume_raster::render_samples_into(&scene, &settings, &mut canvas, Some(&report))
    })?
    .map_err(flag_names)?;
    let image = canvas.framebuffer().resolve(settings.grid());
    bar.finish();
    if !unseen {
        warn_if_blank(&image, &scene, &settings);
    }
    let encoding = match a.encoding.or(scene.render.encoding) {
        Some(OutputEncoding::Linear) => Encoding::Linear,
        Some(OutputEncoding::Srgb) | None => Encoding::Srgb,
    };
    let image = crate::display::displayed(image, display, format, a.tonemap_exr);
    // Every output goes to a temporary file first; all are renamed into place only when all
    // were written, so a failure leaves every old output as it was.
    let mut staged = vec![stage(&image, &a.out, format, encoding, a.force)?];
    let size = (image.width, image.height);
    drop(image);
    let terms =
        a.aov.iter().any(|x| matches!(x, Aov::Ambient | Aov::Diffuse | Aov::Specular | Aov::Environment));
    if terms && !a.quiet {
        let stylised =
            |r: &Reflection| matches!(r, Reflection::Gooch(_) | Reflection::Toon(_) | Reflection::Cel(_));
        for o in scene.objects.iter().filter(|o| stylised(&o.reflection)) {
            say!(
                "note: '{}' uses the {} model, which has no Phong or environment terms: it is black in the term images",
                o.name,
                o.reflection.name()
            );
        }
    }
    let mut done = Vec::new();
    for &aov in &a.aov {
        if done.contains(&aov) {
            continue;
        }
        done.push(aov);
        let bar = Bar::new(aov.name(), a.quiet);
        let report = |d: u64, t: u64| bar.update(d, t);
        let image = with_threads(a.image.threads, || {
            aov::render_aov_cached(&scene, &settings, aov, canvas.shadow_cache_mut(), Some(&report))
        })?
        .map_err(flag_names)?;
        bar.finish();
        let path = aov_path(&a.out, aov);
        let (enc, image) = if aov.is_data() {
            (Encoding::Linear, image)
        } else {
            // Colour terms are shown as the image is: same exposure and tone curve (they add
            // up to the image only in linear output, e.g. EXR).
            (encoding, crate::display::displayed(image, display, format, a.tonemap_exr))
        };
        staged.push(stage(&image, &path, format, enc, a.force)?);
    }
    let written: Vec<PathBuf> = staged.iter().map(|s| s.target().to_path_buf()).collect();
    output::commit_all(staged).map_err(|e| Failure::Other(e.to_string()))?;
    if !a.quiet {
        say!("wrote {} ({}×{})", a.out.display(), size.0, size.1);
        for p in &written[1..] {
            say!("wrote {}", p.display());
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
        say!(
            "illume: warning: nothing of the scene is visible: every pixel is the background \
             (is the camera looking at the objects? are they inside its near and far planes?)"
        );
    }
}

/// `dir/name.png` → `dir/name.<aov>.png`.
fn aov_path(out: &Path, aov: Aov) -> PathBuf {
    let stem = out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let ext = out.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default();
    out.with_file_name(format!("{stem}.{}.{ext}", aov.name()))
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
    let aovs = a.aov.iter().map(|&x| ("--aov", aov_path(&a.out, x)));
    for (flag, path) in std::iter::once(("--out", a.out.clone())).chain(aovs) {
        output::check_target(&path, a.force)
            .map_err(|m| InputError::at_key(flag, format!("{}: {m}", path.display())))?;
    }
    Ok(())
}
