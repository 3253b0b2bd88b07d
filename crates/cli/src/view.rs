//! `illume view`: the scene and image flags become the window's starting state.

use crate::args::{SceneArgs, ViewArgs};
use crate::render::{build_scene, render_settings};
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
    let scene = build_scene(&a.scene)?;
    let settings = render_settings(&a.image, &a.scene)?;
    let source = watched_files(&a.scene).map(|files| {
        let args = a.scene.clone();
        Source { files, loader: Box::new(move || build_scene(&args)) }
    });
    let title = match &a.scene.mesh {
        Some(m) => format!("illume view: {m}"),
        None => "illume view: showcase".into(),
    };
    let options = Options { title, scene, source, settings, threads: a.image.threads, script };
    illume_viewer::run(options).map_err(|e| match e {
        ViewError::Input(e) => Failure::Input(e),
        ViewError::Other(m) => Failure::Other(m),
    })
}

/// The files the scene is read from, if any: these are reloaded when they change.
fn watched_files(a: &SceneArgs) -> Option<Vec<PathBuf>> {
    let m = a.mesh.as_ref()?;
    if builtin::NAMES.contains(&m.as_str()) {
        return None;
    }
    Some(vec![PathBuf::from(m)])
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
