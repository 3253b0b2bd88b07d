//! # illume-viewer
//!
//! The interactive window over the CPU renderer: the scene rendered live by
//! `illume_raster::render` on a worker thread, with the lecture's choices — shading model,
//! reflection model, specular exponent p, the Phong terms, each light — switchable in a
//! side panel and on keys, an orbit camera, reloading of the scene's files, and screenshots
//! that are the image `illume render` writes with the same settings.
//!
//! - [`orbit`]: the orbit camera (orbit, pan, zoom, frame);
//! - [`controls`]: the overrides the controls apply to a copy of the loaded scene;
//! - [`worker`]: the render thread (latest job wins, previews at reduced resolution);
//! - [`watch`]: reloading the scene when its files change;
//! - [`script`]: scripted sessions for tests (`--script`, `--screenshot`);
//! - [`app`]: the window (eframe/egui with OpenGL through glow).

#![forbid(unsafe_code)]

pub mod app;
pub mod controls;
pub mod orbit;
pub mod script;
pub mod watch;
pub mod worker;

pub use app::{run, Options};
pub use script::{Action, Script};
pub use watch::{Files, Loader, Source};

use illume_scene::InputError;

/// Why a viewer session failed.
#[derive(Debug)]
pub enum ViewError {
    /// Bad input: a script line, a light that does not exist.
    Input(InputError),
    /// Anything else: no display, a screenshot that cannot be written.
    Other(String),
}

impl std::fmt::Display for ViewError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ViewError::Input(e) => e.fmt(f),
            ViewError::Other(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for ViewError {}
