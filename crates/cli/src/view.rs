//! `illume view`: the scene and image flags become the window's starting state.

use crate::args::{SceneArgs, ViewArgs};
use crate::scene_args::{build_scene, render_settings, warn_view};
use crate::Failure;
use illume_scene::{builtin, InputError};
use illume_viewer::{Options, Script, Source, ViewError};
use std::path::{Path, PathBuf};

/// Runs `illume view`.
pub fn run(a: &ViewArgs) -> Result<(), Failure> {
    if a.image.threads == Some(0) {
        return Err(InputError::at_key("--threads", "must be at least 1").into());
    }
    let script = match (&a.script, &a.screenshot) {
        (Some(path), _) => Some(Script::load(path)?),
        (None, Some(out)) => {
            check_png(out)?;
            Some(Script::screenshot_after(a.frames, out.clone()))
        }
        (None, None) => None,
    };
    let scene = build_scene(&a.scene, &a.image)?;
    let settings = render_settings(&a.image, &a.scene, &scene)?;
    warn_view(&scene, &a.scene, &settings)?;
    let display = crate::display::display_of(a.exposure, a.tonemap, &scene)?;
    let source = input_file(&a.scene).map(|file| {
        let (args, image) = (a.scene.clone(), a.image.clone());
        let files = Box::new(move || watched_files(&file));
        Source { files, loader: Box::new(move || build_scene(&args, &image)) }
    });
    let title = match a.scene.input.as_ref().or(a.scene.mesh.as_ref()) {
        Some(m) => format!("illume view: {m}"),
        None => "illume view: showcase".into(),
    };
    let options = Options { title, scene, source, settings, threads: a.image.threads, script, display };
    illume_viewer::run(options).map_err(|e| match e {
        ViewError::Input(e) => Failure::Input(e),
        ViewError::Other(m) => Failure::Other(m),
    })
}

/// The file the scene is read from (INPUT or `--mesh`), unless it is built in.
fn input_file(a: &SceneArgs) -> Option<PathBuf> {
    let m = a.input.as_ref().or(a.mesh.as_ref())?;
    if builtin::NAMES.contains(&m.as_str()) {
        return None;
    }
    Some(PathBuf::from(m))
}

/// `file` and the files it names that exist beside it: quoted strings in a scene file or a
/// glTF's JSON (meshes, buffers, images, environments), `mtllib` lines of an OBJ file. An
/// edit of any of them reloads the scene.
fn watched_files(file: &Path) -> Vec<PathBuf> {
    let mut files = vec![file.to_path_buf()];
    let dir = file.parent().unwrap_or(Path::new(""));
    let Ok(text) = std::fs::read_to_string(file) else { return files };
    let mut names: Vec<&str> = text.split('"').skip(1).step_by(2).collect();
    names.extend(text.lines().filter_map(|l| l.trim().strip_prefix("mtllib ")).map(str::trim));
    for name in names {
        if name.is_empty() || name.len() > 4096 || name.contains('\n') {
            continue;
        }
        let p = dir.join(name);
        if p.is_file() && !files.contains(&p) {
            files.push(p);
        }
    }
    files
}

/// A screenshot must be a PNG in a directory that exists.
fn check_png(out: &Path) -> Result<(), InputError> {
    if out.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("png")) != Some(true) {
        return Err(InputError::at_key(
            "--screenshot",
            format!("{}: a screenshot is a .png file", out.display()),
        ));
    }
    if let Some(dir) = out.parent() {
        if !dir.as_os_str().is_empty() && !dir.is_dir() {
            return Err(InputError::at_key("--screenshot", format!("{}: no such directory", dir.display())));
        }
    }
    Ok(())
}
