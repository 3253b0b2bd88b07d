//! The window: the render in the middle, controls in a side panel, a status line below.
//!
//! The UI thread only handles input, lays out the controls and uploads finished images; the
//! render runs on the [`Worker`]. While the user drags (or just changed something) and a
//! full render takes longer than a frame should, the view is rendered at reduced resolution
//! without anti-aliasing and shown scaled up; once input rests, the full image replaces it.

use crate::controls::{LightControl, LightKind, Overrides};
use crate::orbit::Orbit;
use crate::script::{Action, Script};
use crate::watch::{Source, Watcher};
use crate::worker::{Job, Quality, Rendered, Worker};
use crate::ViewError;
use eframe::egui;
use illume_lighting::{Display, Reflection, Specular, Terms, ToneMap};
use illume_raster::aov::{Aov, AOVS};
use illume_raster::output::{self, Encoding, Format};
use illume_raster::{Image, RenderSettings};
use illume_scene::names;
use illume_scene::overrides::ToonBands;
use illume_scene::{Background, InputError, Named, Scene, ShadingModel};
use std::path::PathBuf;
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Width of the side panel, in points.
pub const PANEL_WIDTH: f32 = 300.0;
/// Height of the status line, in points.
pub const STATUS_HEIGHT: f32 = 26.0;
/// How long after the last change the view counts as still moving.
const SETTLE: Duration = Duration::from_millis(150);
/// A full render faster than this needs no preview.
const PREVIEW_ABOVE_MS: f64 = 50.0;
/// What a preview render should cost.
const PREVIEW_TARGET_MS: f64 = 30.0;
/// Orbit degrees per point dragged.
const ORBIT_DEG_PER_POINT: f32 = 0.4;
/// Zoom factor per point of wheel scroll.
const ZOOM_PER_POINT: f32 = 0.998;
/// Stops per press of `E` (`Shift+E` down).
const EXPOSURE_STEP: f32 = 0.5;
/// Shininess choices for the `[` and `]` keys.
const SHININESS_STEP: f32 = 1.25;
/// Anti-aliasing choices, samples per pixel.
const SAMPLES: [u32; 5] = [1, 4, 9, 16, 64];
/// The keys that switch each term of [`names::TERMS`], in its order (each term's initial).
const TERM_KEYS: [egui::Key; 3] = [egui::Key::A, egui::Key::D, egui::Key::S];
/// The keys of the shading models of [`names::SHADING`], in its order (0 is each object's own).
const SHADING_KEYS: [egui::Key; 3] = [egui::Key::Num1, egui::Key::Num2, egui::Key::Num3];

/// Everything the window starts from.
pub struct Options {
    /// The window title.
    pub title: String,
    /// The scene as loaded (with the command line's overrides applied).
    pub scene: Scene,
    /// Its files and how to load them again; `None` for a built-in scene.
    pub source: Option<Source>,
    /// The starting render settings; width and height are the image area's size.
    pub settings: RenderSettings,
    /// Render threads (`None`: one per core).
    pub threads: Option<usize>,
    /// A script to run, or `None` for an interactive session.
    pub script: Option<Script>,
    /// The starting display step: exposure and tone curve (the `E`, `Shift+E` and `T` keys
    /// change it).
    pub display: Display,
}

/// Opens the window and runs until it is closed or the script quits.
pub fn run(options: Options) -> Result<(), ViewError> {
    let size = [options.settings.width as f32 + PANEL_WIDTH, options.settings.height as f32 + STATUS_HEIGHT];
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_title(options.title.clone()).with_inner_size(size),
        ..eframe::NativeOptions::default()
    };
    let failure: Arc<Mutex<Option<ViewError>>> = Arc::new(Mutex::new(None));
    let report = Arc::clone(&failure);
    let title = options.title.clone();
    eframe::run_native(
        &title,
        native,
        Box::new(move |cc| {
            let viewer = Viewer::new(options, cc.egui_ctx.clone(), report).map_err(|e| e.to_string())?;
            Ok(Box::new(viewer))
        }),
    )
    .map_err(|e| ViewError::Other(format!("cannot open the window: {e}")))?;
    let failure = failure.lock().unwrap_or_else(|e| e.into_inner()).take();
    match failure {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// A screenshot written, or why it could not be.
type Saved = (PathBuf, Result<(), String>);

/// The image currently on screen.
struct Shown {
    texture: egui::TextureHandle,
    id: u64,
    quality: Quality,
}

/// A script being run.
struct Running {
    script: Script,
    next: usize,
    /// Frames still to draw for a `wait`.
    wait: u32,
    /// Waiting for a reload.
    awaiting_reload: bool,
    /// Reloads the script has waited for: `reload` waits for one more than these.
    reloads_seen: u64,
}

/// The viewer's state.
struct Viewer {
    ctx: egui::Context,
    /// The last good scene.
    base: Arc<Scene>,
    overrides: Overrides,
    /// Exposure and tone curve, applied to every render before it is shown or saved.
    display: Display,
    /// What the image area shows: the image (`None`) or one AOV of it, as `--aov` writes it.
    aov: Option<Aov>,
    lights: Vec<LightControl>,
    orbit: Option<Orbit>,
    settings: RenderSettings,
    worker: Worker,
    watcher: Option<Watcher>,
    reload_error: Option<String>,
    /// Reloads so far, good or bad.
    reloads: u64,
    render_error: Option<String>,
    /// Bumped on every change of what is drawn.
    generation: u64,
    last_change: Instant,
    submitted: Option<(u64, Quality)>,
    shown: Option<Shown>,
    /// The latest full-quality render and its generation: what a screenshot saves.
    full: Option<(u64, Arc<Image>)>,
    full_ms: Option<f64>,
    preview_ms: Option<f64>,
    preview_divisor: u32,
    /// Renders finished, and their total time, for the report at exit.
    stats: (u64, f64),
    /// Finished screenshots: where, and whether writing worked.
    saves: (Sender<Saved>, Receiver<Saved>),
    saves_pending: usize,
    /// A screenshot asked for before the full image was ready.
    screenshot_wanted: Option<PathBuf>,
    next_screenshot: u32,
    message: Option<String>,
    script: Option<Running>,
    failure: Arc<Mutex<Option<ViewError>>>,
    /// The image area's size the window was opened for; corrected once after the first frame.
    wanted_size: Option<[u32; 2]>,
}

impl Viewer {
    fn new(
        options: Options,
        ctx: egui::Context,
        failure: Arc<Mutex<Option<ViewError>>>,
    ) -> Result<Viewer, String> {
        let wake_ctx = ctx.clone();
        let worker = Worker::start(options.threads, move || wake_ctx.request_repaint())?;
        let watcher = match options.source {
            Some(source) => {
                let wake_ctx = ctx.clone();
                Some(Watcher::start(source, move || wake_ctx.request_repaint())?)
            }
            None => None,
        };
        let lights = LightControl::for_scene(&options.scene);
        Ok(Viewer {
            ctx,
            base: Arc::new(options.scene),
            overrides: Overrides::default(),
            display: options.display,
            aov: None,
            lights,
            orbit: None,
            wanted_size: Some([options.settings.width, options.settings.height]),
            settings: options.settings,
            worker,
            watcher,
            reload_error: None,
            reloads: 0,
            render_error: None,
            generation: 1,
            last_change: Instant::now() - SETTLE,
            submitted: None,
            shown: None,
            full: None,
            full_ms: None,
            preview_ms: None,
            preview_divisor: 2,
            stats: (0, 0.0),
            saves: mpsc::channel(),
            saves_pending: 0,
            screenshot_wanted: None,
            next_screenshot: 1,
            message: None,
            script: options.script.map(|script| Running {
                script,
                next: 0,
                wait: 0,
                awaiting_reload: false,
                reloads_seen: 0,
            }),
            failure,
        })
    }

    /// Something that is drawn changed: a new generation.
    fn changed(&mut self) {
        self.generation += 1;
        self.last_change = Instant::now();
    }

    fn aspect(&self) -> f32 {
        self.settings.width as f32 / self.settings.height as f32
    }

    /// The orbit camera, made from the scene's camera on first use.
    fn orbit_mut(&mut self) -> &mut Orbit {
        let aspect = self.aspect();
        let base = &self.base;
        self.orbit.get_or_insert_with(|| Orbit::from_camera(&base.camera_or_framing(aspect)))
    }

    fn camera_changed(&mut self) {
        self.overrides.camera = self.orbit.map(|o| o.camera());
        self.changed();
    }

    /// The scene as the controls set it.
    fn scene(&self) -> Scene {
        let mut scene = (*self.base).clone();
        if let Err(e) = self.overrides.apply(&mut scene) {
            // Not reached: the controls keep their values in range and a script's are
            // checked when it is read. Should one slip through, draw the scene as loaded.
            {
                use std::io::Write as _;
                let _ = writeln!(std::io::stderr(), "illume view: {e}");
            }
            scene = (*self.base).clone();
        }
        scene.lights = LightControl::lights(&self.lights);
        self.overrides.apply_shadows(&mut scene.lights);
        scene
    }

    fn full_image_is_current(&self) -> bool {
        self.full.as_ref().is_some_and(|(id, _)| *id == self.generation)
            && self.shown.as_ref().is_some_and(|s| s.id == self.generation && s.quality == Quality::Full)
    }

    fn take_results(&mut self) {
        if let Some(w) = &self.watcher {
            for result in w.reloaded() {
                self.reloads += 1;
                match result {
                    Ok(scene) => {
                        self.base = Arc::new(scene);
                        self.lights = LightControl::for_scene(&self.base);
                        self.reload_error = None;
                        self.message = Some("scene reloaded".into());
                        self.changed();
                    }
                    Err(e) => self.reload_error = Some(e.to_string()),
                }
            }
        }
        for r in self.worker.finished() {
            self.accept(r);
        }
        while let Ok((path, result)) = self.saves.1.try_recv() {
            self.saves_pending -= 1;
            match result {
                Ok(()) => {
                    self.message = Some(format!("saved {}", path.display()));
                }
                Err(e) => {
                    self.message = Some(e.clone());
                    if self.script.is_some() {
                        self.fail(ViewError::Other(e));
                    }
                }
            }
        }
    }

    fn accept(&mut self, r: Rendered) {
        self.stats.0 += 1;
        self.stats.1 += r.ms;
        let image = match r.image {
            Ok(image) => image,
            Err(e) => {
                self.render_error = Some(e.to_string());
                return;
            }
        };
        self.render_error = None;
        match r.quality {
            Quality::Full => {
                self.full_ms = Some(r.ms);
                // Cost per pixel-sample, to size the next preview.
                let work = (r.settings.width as f64) * (r.settings.height as f64) * r.settings.samples as f64;
                let per = r.ms / work.max(1.0);
                let pixels = self.settings.width as f64 * self.settings.height as f64;
                let d = (per * pixels / PREVIEW_TARGET_MS).sqrt().ceil();
                self.preview_divisor = d.clamp(1.0, 8.0) as u32;
                self.full = Some((r.id, Arc::clone(&image)));
            }
            Quality::Preview => self.preview_ms = Some(r.ms),
        }
        // Never replace a newer image with an older one, nor a full one with a preview of the same state.
        let newer = self.shown.as_ref().is_none_or(|s| {
            r.id > s.id || (r.id == s.id && r.quality == Quality::Full && s.quality == Quality::Preview)
        });
        if newer {
            let size = [image.width as usize, image.height as usize];
            let color = egui::ColorImage::from_rgba_unmultiplied(size, &r.rgba);
            let filter = match r.quality {
                Quality::Full => egui::TextureOptions::NEAREST,
                Quality::Preview => egui::TextureOptions::LINEAR,
            };
            let texture = self.ctx.load_texture("render", color, filter);
            self.shown = Some(Shown { texture, id: r.id, quality: r.quality });
        }
        if r.id == self.generation && r.quality == Quality::Full {
            if let Some(path) = self.screenshot_wanted.take() {
                self.save(path);
            }
        }
    }

    /// Submits the render the current state needs, if it is not already on its way.
    fn schedule(&mut self) {
        let moving = self.last_change.elapsed() < SETTLE;
        let previews_help = self.full_ms.is_none_or(|ms| ms > PREVIEW_ABOVE_MS) && self.full.is_some();
        let quality = if moving && previews_help { Quality::Preview } else { Quality::Full };
        if self.submitted == Some((self.generation, quality))
            || self.submitted == Some((self.generation, Quality::Full))
        {
            return;
        }
        let settings = match quality {
            Quality::Full => self.settings,
            Quality::Preview => {
                let d = self.preview_divisor.max(1);
                RenderSettings {
                    width: self.settings.width.div_ceil(d),
                    height: self.settings.height.div_ceil(d),
                    samples: 1,
                    ..self.settings
                }
            }
        };
        let scene = Arc::new(self.scene());
        self.worker.submit(Job {
            id: self.generation,
            scene,
            settings,
            quality,
            display: self.display,
            aov: self.aov,
        });
        self.submitted = Some((self.generation, quality));
        if quality == Quality::Preview {
            self.ctx.request_repaint_after(SETTLE);
        }
    }

    /// Saves the current full image (the render `illume render` makes with these settings,
    /// or the AOV shown, as `--aov` writes it).
    fn save(&mut self, path: PathBuf) {
        let Some((_, image)) = self.full.as_ref().filter(|(id, _)| *id == self.generation) else {
            self.screenshot_wanted = Some(path);
            return;
        };
        let image = Arc::clone(image);
        let (format, encoding) = output_of(&self.base);
        // Data AOVs (normals, depth, n·l, V) are written linear, as `--aov` writes them.
        let encoding = if self.aov.is_some_and(Aov::is_data) { Encoding::Linear } else { encoding };
        let tx = self.saves.0.clone();
        let wake = self.ctx.clone();
        self.saves_pending += 1;
        std::thread::spawn(move || {
            let result = output::write_image(&image, &path, format, encoding).map_err(|e| e.to_string());
            let _ = tx.send((path, result));
            wake.request_repaint();
        });
    }

    fn screenshot_name(&mut self) -> PathBuf {
        loop {
            let p = PathBuf::from(format!("illume-view-{}.png", self.next_screenshot));
            self.next_screenshot += 1;
            if !p.exists() {
                return p;
            }
        }
    }

    fn fail(&mut self, e: ViewError) {
        let mut f = self.failure.lock().unwrap_or_else(|e| e.into_inner());
        if f.is_none() {
            *f = Some(e);
        }
        drop(f);
        self.script = None;
        self.ctx.send_viewport_cmd(egui::ViewportCommand::Close);
    }

    /// Runs the script's next action once the view shows the finished image.
    fn step_script(&mut self) {
        if self.script.is_none() {
            return;
        }
        self.ctx.request_repaint();
        if self.screenshot_wanted.is_some() || self.saves_pending > 0 {
            return;
        }
        if let Some(e) = &self.render_error {
            let e = ViewError::Other(format!("the view cannot be rendered: {e}"));
            self.fail(e);
            return;
        }
        if !self.full_image_is_current() {
            return;
        }
        let Some(run) = &mut self.script else { return };
        if run.wait > 0 {
            run.wait -= 1;
            return;
        }
        if run.awaiting_reload {
            if self.reloads == run.reloads_seen {
                return;
            }
            run.awaiting_reload = false;
            run.reloads_seen = self.reloads;
        }
        let Some((line, action)) = run.script.actions.get(run.next).cloned() else {
            self.ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            self.script = None;
            return;
        };
        run.next += 1;
        let path = run.script.path.clone();
        if let Err(message) = self.apply(action) {
            self.fail(ViewError::Input(InputError::at_line(&path, line, message)));
        }
    }

    /// Applies one action (from a script or a key).
    fn apply(&mut self, action: Action) -> Result<(), String> {
        match action {
            Action::Shading(s) => self.overrides.objects.shading = s,
            Action::Reflection(r) => self.overrides.objects.reflection = r,
            Action::Specular(s) => self.overrides.objects.specular = Some(s),
            Action::Shininess(p) => self.overrides.objects.shininess = Some(p),
            Action::Terms(t) => self.overrides.objects.terms = Some(t),
            Action::Light(n, on) => {
                let count = self.lights.len();
                let light = self
                    .lights
                    .get_mut(n - 1)
                    .ok_or_else(|| format!("there is no light {n}: the scene has {count}"))?;
                light.enabled = on;
            }
            Action::Samples(n) => self.settings.samples = n,
            Action::Exposure(ev) => self.display.exposure = ev,
            Action::ToneMap(t) => self.display.tone_map = t,
            Action::Orbit(yaw, pitch) => {
                self.orbit_mut().orbit(yaw, pitch);
                self.camera_changed();
                return Ok(());
            }
            Action::Pan(right, up) => {
                self.orbit_mut().pan(right, up);
                self.camera_changed();
                return Ok(());
            }
            Action::Zoom(f) => {
                self.orbit_mut().zoom(f);
                self.camera_changed();
                return Ok(());
            }
            Action::Frame => {
                let (bounds, aspect) = (self.base.bounds(), self.aspect());
                self.orbit_mut().frame(&bounds, aspect);
                self.camera_changed();
                return Ok(());
            }
            Action::Reset => {
                self.orbit = None;
                self.camera_changed();
                return Ok(());
            }
            Action::Wait(n) => {
                if let Some(r) = &mut self.script {
                    r.wait = n;
                }
                return Ok(());
            }
            Action::Reload => {
                if self.watcher.is_none() {
                    return Err("the scene is not read from a file: there is nothing to reload".into());
                }
                if let Some(r) = &mut self.script {
                    r.awaiting_reload = true;
                }
                return Ok(());
            }
            Action::Screenshot(p) => {
                self.save(p);
                return Ok(());
            }
            Action::Quit => {
                self.script = None;
                self.ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                return Ok(());
            }
        }
        self.changed();
        Ok(())
    }

    /// The first object's value of something the overrides may replace.
    fn first_object<T>(&self, f: impl Fn(&illume_scene::Object) -> T) -> Option<T> {
        let mut scene_objects = self.base.objects.iter().map(|o| {
            let mut o = o.clone();
            if let Some(s) = self.overrides.objects.shading {
                o.shading = s;
            }
            if let Some(r) = self.overrides.objects.reflection {
                o.reflection = r;
            }
            o
        });
        scene_objects.next().map(|o| f(&o))
    }

    fn phong_settings(&self) -> (Specular, Terms) {
        let from_scene = self
            .first_object(|o| match (o.reflection.phong(), o.reflection) {
                (Some(m), _) => (m.specular, m.terms),
                (None, Reflection::Gooch(g)) => (g.highlight.unwrap_or_default(), Terms::ALL),
                (None, Reflection::Toon(t) | Reflection::Cel(t)) => {
                    (t.specular.map(|s| s.lobe).unwrap_or_default(), Terms::ALL)
                }
                (None, _) => (Specular::default(), Terms::ALL),
            })
            .unwrap_or((Specular::Phong, Terms::ALL));
        (
            self.overrides.objects.specular.unwrap_or(from_scene.0),
            self.overrides.objects.terms.unwrap_or(from_scene.1),
        )
    }

    fn shininess(&self) -> f32 {
        self.overrides
            .objects
            .shininess
            .or_else(|| self.first_object(|o| o.material.shininess))
            .unwrap_or(0.0)
    }

    fn keys(&mut self, ui: &egui::Ui) {
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let pressed = |k: egui::Key| ui.input(|i| i.key_pressed(k));
        let mut actions = Vec::new();
        let shading = SHADING_KEYS.into_iter().zip(ShadingModel::ALL.map(Some));
        for (key, model) in [(egui::Key::Num0, None)].into_iter().chain(shading) {
            if pressed(key) {
                actions.push(Action::Shading(model));
            }
        }
        if pressed(egui::Key::R) {
            let models = Reflection::choices();
            let current = self.overrides.objects.reflection;
            let next = match current.and_then(|r| models.iter().position(|c| r.is(&c.value))) {
                Some(i) if i + 1 < models.len() => Some(models[i + 1].value),
                Some(_) => None,
                None => Some(models[0].value),
            };
            actions.push(Action::Reflection(next));
        }
        let (specular, terms) = self.phong_settings();
        if pressed(egui::Key::B) {
            let lobes = Specular::choices();
            let i = lobes.iter().position(|c| c.value == specular).map_or(0, |i| i + 1);
            actions.push(Action::Specular(lobes[i % lobes.len()].value));
        }
        for (key, term) in TERM_KEYS.into_iter().zip(Terms::choices()) {
            if pressed(key) {
                actions.push(Action::Terms(names::toggle_terms(terms, term.value)));
            }
        }
        if pressed(egui::Key::OpenBracket) {
            actions.push(Action::Shininess(self.shininess() / SHININESS_STEP));
        }
        if pressed(egui::Key::CloseBracket) {
            actions.push(Action::Shininess((self.shininess() * SHININESS_STEP).max(1.0)));
        }
        let fkeys = [
            egui::Key::F1,
            egui::Key::F2,
            egui::Key::F3,
            egui::Key::F4,
            egui::Key::F5,
            egui::Key::F6,
            egui::Key::F7,
            egui::Key::F8,
            egui::Key::F9,
        ];
        for (i, key) in fkeys.into_iter().enumerate() {
            if pressed(key) {
                if let Some(l) = self.lights.get(i) {
                    actions.push(Action::Light(i + 1, !l.enabled));
                }
            }
        }
        if pressed(egui::Key::M) {
            let i = SAMPLES
                .iter()
                .position(|&s| s == self.settings.samples)
                .map_or(0, |i| (i + 1) % SAMPLES.len());
            actions.push(Action::Samples(SAMPLES[i]));
        }
        if pressed(egui::Key::E) {
            let down = ui.input(|i| i.modifiers.shift);
            let step = if down { -EXPOSURE_STEP } else { EXPOSURE_STEP };
            let most = Display::MAX_EXPOSURE;
            actions.push(Action::Exposure((self.display.exposure + step).clamp(-most, most)));
        }
        if pressed(egui::Key::T) {
            let ops = ToneMap::choices();
            let i = ops.iter().position(|c| c.value == self.display.tone_map).map_or(0, |i| i + 1);
            actions.push(Action::ToneMap(ops[i % ops.len()].value));
        }
        if pressed(egui::Key::F) {
            actions.push(Action::Frame);
        }
        if pressed(egui::Key::H) {
            actions.push(Action::Reset);
        }
        if pressed(egui::Key::P) || pressed(egui::Key::F12) {
            let p = self.screenshot_name();
            actions.push(Action::Screenshot(p));
        }
        if pressed(egui::Key::Q) || pressed(egui::Key::Escape) {
            actions.push(Action::Quit);
        }
        for a in actions {
            if let Err(m) = self.apply(a) {
                self.message = Some(m);
            }
        }
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.heading("illume");
            ui.separator();
            ui.label("Shading model (0–3)");
            let mut shading = self.overrides.objects.shading;
            ui.horizontal(|ui| {
                ui.selectable_value(&mut shading, None, "scene");
                for m in ShadingModel::ALL {
                    ui.selectable_value(&mut shading, Some(m), m.name());
                }
            });
            if shading != self.overrides.objects.shading {
                self.overrides.objects.shading = shading;
                self.changed();
            }

            ui.label("Reflection model (R)");
            let mut reflection = self.overrides.objects.reflection.map(|r| r.name());
            egui::ComboBox::from_id_salt("reflection").selected_text(reflection.unwrap_or("scene")).show_ui(
                ui,
                |ui| {
                    ui.selectable_value(&mut reflection, None, "scene");
                    for c in Reflection::choices() {
                        ui.selectable_value(&mut reflection, Some(c.name), c.name).on_hover_text(c.doc);
                    }
                },
            );
            if reflection != self.overrides.objects.reflection.map(|r| r.name()) {
                self.overrides.objects.reflection = reflection.and_then(Reflection::by_name);
                self.changed();
            }

            let (mut specular, mut terms) = self.phong_settings();
            let before = (specular, terms);
            ui.label("Specular lobe (B)");
            ui.horizontal(|ui| {
                for c in Specular::choices() {
                    ui.selectable_value(&mut specular, c.value, c.name).on_hover_text(c.doc);
                }
            });
            ui.horizontal(|ui| {
                for c in Terms::choices() {
                    let mut on = names::terms_in(terms).any(|t| t.name == c.name);
                    if ui
                        .checkbox(&mut on, format!("{} ({})", c.name, c.name[..1].to_uppercase()))
                        .on_hover_text(c.doc)
                        .changed()
                    {
                        terms = names::toggle_terms(terms, c.value);
                    }
                }
            });
            if specular != before.0 {
                self.overrides.objects.specular = Some(specular);
                self.changed();
            }
            if terms != before.1 {
                self.overrides.objects.terms = Some(terms);
                self.changed();
            }
            let current = self.first_object(|o| o.reflection);
            if let Some(Reflection::Gooch(_) | Reflection::Toon(_) | Reflection::Cel(_)) = current {
                let has = match current {
                    Some(Reflection::Gooch(g)) => g.highlight.is_some(),
                    Some(Reflection::Toon(t) | Reflection::Cel(t)) => t.specular.is_some(),
                    _ => false,
                };
                let mut h = self.overrides.objects.highlight.unwrap_or(has);
                if ui.checkbox(&mut h, "highlight (Gooch, toon)").changed() {
                    self.overrides.objects.highlight = Some(h);
                    self.changed();
                }
            }
            if let Some(Reflection::Toon(t) | Reflection::Cel(t)) = current {
                let mut n = match self.overrides.objects.toon_bands {
                    Some(ToonBands::Even(n)) => n,
                    _ => t.levels().len(),
                };
                if ui
                    .add(
                        egui::Slider::new(&mut n, 1..=illume_lighting::reflection::MAX_BANDS)
                            .text("toon bands"),
                    )
                    .changed()
                {
                    self.overrides.objects.toon_bands = Some(ToonBands::Even(n));
                    self.changed();
                }
            }
            if let Some(Reflection::Glossy(_)) = current {
                let g0 = self
                    .overrides
                    .objects
                    .glossiness
                    .or_else(|| self.first_object(|o| o.material.glossiness));
                let mut g = g0.unwrap_or(0.5);
                if ui.add(egui::Slider::new(&mut g, 0.0..=1.0).text("glossiness g")).changed() {
                    self.overrides.objects.glossiness = Some(g);
                    self.changed();
                }
            }
            if let Some(Reflection::Refract(_)) = current {
                let i0 = self.overrides.objects.ior.or_else(|| self.first_object(|o| o.material.ior));
                let mut ior = i0.unwrap_or(1.5);
                if ui.add(egui::Slider::new(&mut ior, 1.0..=3.0).text("index of refraction")).changed() {
                    self.overrides.objects.ior = Some(ior);
                    self.changed();
                }
            }
            let mut p = self.shininess();
            ui.add(egui::Slider::new(&mut p, 0.0..=1000.0).logarithmic(true).text("p ([ ])"));
            if p != self.shininess() {
                self.overrides.objects.shininess = Some(p.max(0.0));
                self.changed();
            }

            ui.separator();
            ui.label("Environment (mirror, glossy, refract)");
            ui.horizontal(|ui| {
                if ui.checkbox(&mut self.overrides.procedural_environment, "procedural sky").changed() {
                    self.changed();
                }
                let on =
                    self.overrides.skybox.unwrap_or(self.base.background == Some(Background::Environment));
                let mut sky = on;
                if ui.checkbox(&mut sky, "as background").changed() {
                    self.overrides.skybox = Some(sky);
                    self.changed();
                }
            });

            ui.separator();
            ui.label("Outlines (cel objects always)");
            ui.horizontal(|ui| {
                let all = self.base.objects.iter().all(|o| o.outline);
                let mut on = self.overrides.objects.outline.unwrap_or(all);
                if ui.checkbox(&mut on, "every object").changed() {
                    self.overrides.objects.outline = Some(on);
                    self.changed();
                }
                let mut w = self.overrides.objects.outline_width.unwrap_or(self.base.outline.width);
                let max = illume_scene::outline::MAX_OUTLINE_WIDTH;
                if ui.add(egui::Slider::new(&mut w, 0.5..=max.min(16.0)).text("width (px)")).changed() {
                    self.overrides.objects.outline_width = Some(w);
                    self.changed();
                }
                let c = self.overrides.objects.outline_color.unwrap_or(self.base.outline.color);
                let mut rgb = [c.r, c.g, c.b].map(|v| v.min(1.0));
                if ui.color_edit_button_rgb(&mut rgb).changed() {
                    self.overrides.objects.outline_color =
                        Some(illume_lighting::Rgb::new(rgb[0], rgb[1], rgb[2]));
                    self.changed();
                }
            });

            ui.separator();
            ui.label("Anti-aliasing (M)");
            let mut samples = self.settings.samples;
            ui.horizontal(|ui| {
                for s in SAMPLES {
                    ui.selectable_value(
                        &mut samples,
                        s,
                        if s == 1 { "off".to_string() } else { format!("{s}×") },
                    );
                }
            });
            let mut cull = self.settings.cull_back_faces;
            ui.checkbox(&mut cull, "cull back faces");
            if samples != self.settings.samples || cull != self.settings.cull_back_faces {
                self.settings.samples = samples;
                self.settings.cull_back_faces = cull;
                self.changed();
            }

            ui.separator();
            ui.label("Show: the image or one of its AOVs (as --aov writes them)");
            let mut aov = self.aov;
            egui::ComboBox::from_id_salt("aov").selected_text(aov.map_or("image", |a| a.name())).show_ui(
                ui,
                |ui| {
                    ui.selectable_value(&mut aov, None, "image");
                    for c in AOVS {
                        ui.selectable_value(&mut aov, Some(c.value), c.name).on_hover_text(c.doc);
                    }
                },
            );
            if aov != self.aov {
                self.aov = aov;
                self.changed();
            }

            ui.separator();
            ui.label("Display: exposure (E, Shift+E) and tone curve (T)");
            let mut display = self.display;
            let most = Display::MAX_EXPOSURE;
            ui.add(
                egui::Slider::new(&mut display.exposure, -most.min(16.0)..=most.min(16.0))
                    .step_by(EXPOSURE_STEP as f64 / 5.0)
                    .text("EV"),
            );
            egui::ComboBox::from_id_salt("tonemap").selected_text(display.tone_map.name()).show_ui(
                ui,
                |ui| {
                    for c in ToneMap::choices() {
                        ui.selectable_value(&mut display.tone_map, c.value, c.name).on_hover_text(c.doc);
                    }
                },
            );
            if display != self.display {
                self.display = display;
                self.changed();
            }

            ui.separator();
            ui.label("Camera: drag to orbit, right/middle drag to pan, wheel to zoom");
            ui.horizontal(|ui| {
                if ui.button("frame (F)").clicked() {
                    let _ = self.apply(Action::Frame);
                }
                if ui.button("reset (H)").clicked() {
                    let _ = self.apply(Action::Reset);
                }
                if ui.button("screenshot (P)").clicked() {
                    let p = self.screenshot_name();
                    let _ = self.apply(Action::Screenshot(p));
                }
            });

            ui.separator();
            ui.label(format!("Lights ({}; F1–F9 switch)", self.lights.len()));
            let all = self.lights.iter().all(|l| l.light.shadow().is_some());
            let mut shadows = self.overrides.shadows.unwrap_or(all);
            if ui.checkbox(&mut shadows, "shadows (every light)").changed() {
                self.overrides.shadows = Some(shadows);
                self.changed();
            }
            let mut edited = false;
            for (i, l) in self.lights.iter_mut().enumerate() {
                edited |= light_controls(ui, i, l);
            }
            if edited {
                self.changed();
            }
        });
    }

    fn status(&self) -> String {
        let scene = self.scene();
        let mut shading: Vec<&str> = scene.objects.iter().map(|o| o.shading.name()).collect();
        shading.dedup();
        let mut reflection: Vec<&str> = scene.objects.iter().map(|o| o.reflection.name()).collect();
        reflection.dedup();
        let (specular, terms) = self.phong_settings();
        let on = self.lights.iter().filter(|l| l.enabled).count();
        // Each term by its initial: a+d+s.
        let t: Vec<&str> = names::terms_in(terms).map(|c| &c.name[..1]).collect();
        let timing = match (self.full_ms, self.preview_ms) {
            (Some(f), Some(p)) => format!("{f:.0} ms/frame (preview 1/{}: {p:.0} ms)", self.preview_divisor),
            (Some(f), None) => format!("{f:.0} ms/frame"),
            _ => "rendering…".into(),
        };
        format!(
            "shading {} · reflection {}, {} lobe · p {} · terms {} · lights {on}/{} · {:+} EV, {} · {}×{} · {}× AA · {timing}{}",
            shading.join("/"),
            reflection.join("/"),
            specular.name(),
            (self.shininess() * 10.0).round() / 10.0,
            if t.is_empty() { "none".into() } else { t.join("+") },
            self.lights.len(),
            self.display.exposure,
            self.display.tone_map.name(),
            self.settings.width,
            self.settings.height,
            self.settings.samples,
            self.message.as_ref().map(|m| format!(" · {m}")).unwrap_or_default(),
        )
    }

    fn view(&mut self, ui: &mut egui::Ui) {
        let rect = ui.max_rect();
        let ppp = ui.ctx().pixels_per_point();
        let w = ((rect.width() * ppp).round() as u32).clamp(1, illume_raster::settings::MAX_SIZE);
        let h = ((rect.height() * ppp).round() as u32).clamp(1, illume_raster::settings::MAX_SIZE);
        if let Some(wanted) = self.wanted_size.take() {
            if [w, h] != wanted {
                // Grow or shrink the window so the image area has the size asked for.
                let inner = ui.ctx().content_rect().size();
                let dw = (wanted[0] as f32 - w as f32) / ppp;
                let dh = (wanted[1] as f32 - h as f32) / ppp;
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::InnerSize(inner + egui::vec2(dw, dh)));
            }
        }
        if [w, h] != [self.settings.width, self.settings.height] {
            self.settings.width = w;
            self.settings.height = h;
            self.changed();
        }
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        if let Some(shown) = &self.shown {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            ui.painter().image(shown.texture.id(), rect, uv, egui::Color32::WHITE);
        }
        let delta = response.drag_delta();
        if delta != egui::Vec2::ZERO {
            if response.dragged_by(egui::PointerButton::Primary) {
                self.orbit_mut().orbit(-delta.x * ORBIT_DEG_PER_POINT, delta.y * ORBIT_DEG_PER_POINT);
                self.camera_changed();
            } else if response.dragged_by(egui::PointerButton::Secondary)
                || response.dragged_by(egui::PointerButton::Middle)
            {
                let half_height = rect.height() * 0.5;
                self.orbit_mut().pan(-delta.x / half_height, delta.y / half_height);
                self.camera_changed();
            }
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.orbit_mut().zoom(ZOOM_PER_POINT.powf(scroll));
                self.camera_changed();
            }
        }
        let errors: Vec<&String> = self.reload_error.iter().chain(self.render_error.iter()).collect();
        if !errors.is_empty() {
            let text = errors.iter().map(|s| s.as_str()).collect::<Vec<_>>().join("\n");
            let text = if self.reload_error.is_some() {
                format!("{text}\n(showing the last good scene; fix the file to reload)")
            } else {
                text
            };
            let galley_rect = rect.shrink(8.0);
            ui.painter().rect_filled(
                egui::Rect::from_min_size(galley_rect.min, egui::vec2(galley_rect.width(), 60.0)),
                4.0,
                egui::Color32::from_rgba_unmultiplied(90, 0, 0, 220),
            );
            ui.painter().text(
                galley_rect.min + egui::vec2(6.0, 6.0),
                egui::Align2::LEFT_TOP,
                text,
                egui::FontId::monospace(13.0),
                egui::Color32::WHITE,
            );
        }
    }
}

/// The controls of one light; true if something was edited.
fn light_controls(ui: &mut egui::Ui, i: usize, l: &mut LightControl) -> bool {
    let mut edited = false;
    let mut rebuild = false;
    egui::CollapsingHeader::new(format!("Light {} · {}", i + 1, l.kind.name())).id_salt(("light", i)).show(
        ui,
        |ui| {
            edited |= ui.checkbox(&mut l.enabled, format!("on (F{})", i + 1)).changed();
            let mut kind = l.kind;
            ui.horizontal(|ui| {
                for k in LightKind::all() {
                    ui.selectable_value(&mut kind, k, k.name());
                }
            });
            if kind != l.kind {
                l.kind = kind;
                rebuild = true;
            }
            ui.horizontal(|ui| {
                ui.label("colour S");
                for c in &mut l.color {
                    rebuild |= ui.add(egui::DragValue::new(c).speed(0.01).range(0.0..=100.0)).changed();
                }
                let mut shown = l.color.map(|c| c.min(1.0));
                if ui.color_edit_button_rgb(&mut shown).changed() {
                    l.color = shown;
                    rebuild = true;
                }
            });
            if l.kind != LightKind::Directional {
                ui.horizontal(|ui| {
                    ui.label("position");
                    for v in l.position.as_mut() {
                        rebuild |= ui.add(egui::DragValue::new(v).speed(0.05)).changed();
                    }
                });
            }
            if l.kind != LightKind::Point {
                ui.horizontal(|ui| {
                    ui.label("direction");
                    for v in l.direction.as_mut() {
                        rebuild |= ui.add(egui::DragValue::new(v).speed(0.02)).changed();
                    }
                });
            }
            if l.kind == LightKind::Spot {
                rebuild |=
                    ui.add(egui::Slider::new(&mut l.angle_deg, 0.1..=179.9).text("angle θ (°)")).changed();
            }
        },
    );
    if rebuild {
        l.rebuild();
    }
    edited || rebuild
}

impl eframe::App for Viewer {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.take_results();
        self.keys(ui);
        let status = self.status();
        egui::Panel::bottom("status").exact_size(STATUS_HEIGHT).show(ui, |ui| {
            ui.horizontal_centered(|ui| ui.label(status));
        });
        egui::Panel::left("controls").exact_size(PANEL_WIDTH).resizable(false).show(ui, |ui| {
            self.side_panel(ui);
        });
        egui::CentralPanel::no_frame().show(ui, |ui| self.view(ui));
        self.schedule();
        self.step_script();
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        // For measuring: ILLUME_VIEW_STATS=1 prints the renders' mean time at exit.
        let (n, ms) = self.stats;
        if n > 0 && std::env::var_os("ILLUME_VIEW_STATS").is_some() {
            {
                use std::io::Write as _;
                let _ = writeln!(std::io::stderr(), "illume view: {n} renders, {:.1} ms mean", ms / n as f64);
            }
        }
    }
}

/// The PNG format and transfer function `illume render` writes for `scene` without flags:
/// the scene file's `render.bit_depth` and `render.encoding`, else 8-bit sRGB.
pub fn output_of(scene: &Scene) -> (Format, Encoding) {
    let format = if scene.render.bit_depth == Some(16) { Format::Png16 } else { Format::Png8 };
    let encoding = match scene.render.encoding {
        Some(illume_scene::OutputEncoding::Linear) => Encoding::Linear,
        _ => Encoding::Srgb,
    };
    (format, encoding)
}
