//! The render worker: one thread that runs `illume_raster::render` off the UI thread.
//!
//! The UI submits jobs; the worker keeps only the latest one it has not started (a newer
//! job replaces an older waiting one), so a burst of camera moves costs one render, not a
//! queue of them. A running render is not interrupted: the UI keeps showing the previous
//! image and never waits.

use illume_raster::output::{self, Encoding};
use illume_raster::{Image, RenderSettings};
use illume_scene::{InputError, Scene};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Instant;

/// How much of the image a job renders.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quality {
    /// Reduced resolution, one sample per pixel: while the user drags.
    Preview,
    /// The window's size with the chosen anti-aliasing: what a screenshot saves.
    Full,
}

/// One render to do.
#[derive(Clone, Debug)]
pub struct Job {
    /// Increases with every change of the view; results carry it back.
    pub id: u64,
    /// What to draw.
    pub scene: Arc<Scene>,
    /// How to draw it (the size is the render's, not necessarily the window's).
    pub settings: RenderSettings,
    /// Preview or full.
    pub quality: Quality,
    /// The display step (exposure, tone curve) applied to the image before it is shown.
    pub display: illume_lighting::Display,
    /// One AOV to render instead of the image (`None`: the image). Colour terms get the
    /// display step as the image does; data AOVs are shown as their linear values, as
    /// `illume render --aov` writes them.
    pub aov: Option<illume_raster::aov::Aov>,
}

/// A finished render.
#[derive(Debug)]
pub struct Rendered {
    /// The job's id.
    pub id: u64,
    /// The job's quality.
    pub quality: Quality,
    /// The settings it was rendered with.
    pub settings: RenderSettings,
    /// The image after the job's display step (linear when that is the lecture's clamp,
    /// what `illume render` encodes to PNG), or why the scene could not be rendered.
    pub image: Result<Arc<Image>, InputError>,
    /// The image as the display shows it: sRGB, 8 bits, RGBA (empty on error).
    pub rgba: Vec<u8>,
    /// Wall-clock milliseconds the render took (without the conversion to RGBA).
    pub ms: f64,
}

#[derive(Default)]
struct Slot {
    job: Option<Job>,
    closed: bool,
}

/// The handle the UI holds; dropping it lets the thread finish after its current render.
pub struct Worker {
    slot: Arc<(Mutex<Slot>, Condvar)>,
    results: Receiver<Rendered>,
}

impl Worker {
    /// Starts the thread. `threads` sizes its own rayon pool (`None`: the global pool);
    /// `wake` is called after each result is sent, to wake the UI.
    pub fn start(threads: Option<usize>, wake: impl Fn() + Send + 'static) -> Result<Worker, String> {
        let pool = match threads {
            None => None,
            Some(n) => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .stack_size(illume_raster::THREAD_STACK)
                    .build()
                    .map_err(|e| format!("cannot start {n} threads: {e}"))?,
            ),
        };
        let slot = Arc::new((Mutex::new(Slot::default()), Condvar::new()));
        let (tx, results) = mpsc::channel();
        let shared = Arc::clone(&slot);
        std::thread::Builder::new()
            .name("illume-render".into())
            .stack_size(illume_raster::THREAD_STACK)
            .spawn(move || worker_loop(&shared, &tx, pool.as_ref(), &wake))
            .map_err(|e| format!("cannot start the render thread: {e}"))?;
        Ok(Worker { slot, results })
    }

    /// Queues `job`, replacing any job that has not started yet.
    pub fn submit(&self, job: Job) {
        let (lock, cv) = &*self.slot;
        lock.lock().unwrap_or_else(|e| e.into_inner()).job = Some(job);
        cv.notify_one();
    }

    /// The renders finished since the last call, oldest first.
    pub fn finished(&self) -> Vec<Rendered> {
        self.results.try_iter().collect()
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        let (lock, cv) = &*self.slot;
        lock.lock().unwrap_or_else(|e| e.into_inner()).closed = true;
        cv.notify_one();
    }
}

fn worker_loop(
    slot: &(Mutex<Slot>, Condvar),
    tx: &Sender<Rendered>,
    pool: Option<&rayon::ThreadPool>,
    wake: &dyn Fn(),
) {
    let (lock, cv) = slot;
    // Kept from job to job: the framebuffer, and the shadow maps while the scene's lights
    // and geometry stay the same (an orbiting camera draws its maps once).
    let mut canvas = illume_raster::Canvas::new();
    loop {
        let job = {
            let mut s = lock.lock().unwrap_or_else(|e| e.into_inner());
            loop {
                if s.closed {
                    return;
                }
                if let Some(job) = s.job.take() {
                    break job;
                }
                s = cv.wait(s).unwrap_or_else(|e| e.into_inner());
            }
        };
        let start = Instant::now();
        let mut render = || match job.aov {
            None => illume_raster::render_samples_into(&job.scene, &job.settings, &mut canvas, None)
                .map(|()| canvas.framebuffer().resolve(job.settings.grid())),
            Some(aov) => illume_raster::aov::render_aov_cached(
                &job.scene,
                &job.settings,
                aov,
                canvas.shadow_cache_mut(),
                None,
            ),
        };
        let data = job.aov.is_some_and(|a| a.is_data());
        let image = match pool {
            Some(p) => p.install(render),
            None => render(),
        };
        let ms = start.elapsed().as_secs_f64() * 1e3;
        // As `illume render` does before encoding a PNG: mapped unless it is the clamp the
        // encoder applies anyway.
        let image = image.map(|mut img| {
            if !job.display.is_lecture() && !data {
                job.display.map_all(&mut img.pixels);
            }
            img
        });
        let rgba = match &image {
            Ok(img) if data => to_rgba8_linear(img),
            Ok(img) => to_rgba8(img),
            Err(_) => Vec::new(),
        };
        let done = Rendered {
            id: job.id,
            quality: job.quality,
            settings: job.settings,
            image: image.map(Arc::new),
            rgba,
            ms,
        };
        if tx.send(done).is_err() {
            return;
        }
        wake();
    }
}

/// The image as 8-bit sRGB RGBA, the same quantization `illume render` writes to PNG.
pub fn to_rgba8(image: &Image) -> Vec<u8> {
    rgba8(image, Encoding::Srgb)
}

/// The values as 8-bit RGBA without the sRGB curve: how a data AOV is written and shown.
pub fn to_rgba8_linear(image: &Image) -> Vec<u8> {
    rgba8(image, Encoding::Linear)
}

fn rgba8(image: &Image, encoding: Encoding) -> Vec<u8> {
    let rgb = output::to_rgb8(image, encoding);
    let mut rgba = Vec::with_capacity(rgb.len() / 3 * 4);
    for px in rgb.chunks_exact(3) {
        rgba.extend_from_slice(&[px[0], px[1], px[2], 255]);
    }
    rgba
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    fn wait_for(w: &Worker, n: usize) -> Vec<Rendered> {
        let mut got = Vec::new();
        let deadline = Instant::now() + Duration::from_secs(60);
        while got.len() < n && Instant::now() < deadline {
            got.extend(w.finished());
            std::thread::sleep(Duration::from_millis(5));
        }
        got
    }

    #[test]
    fn the_display_step_is_applied_as_render_applies_it() {
        let scene = Arc::new(Scene::showcase());
        let settings = RenderSettings { width: 24, height: 16, samples: 1, ..RenderSettings::default() };
        let w = Worker::start(Some(1), || {}).unwrap();
        let display = illume_lighting::Display::new(1.5, illume_lighting::ToneMap::Aces);
        w.submit(Job {
            id: 1,
            scene: Arc::clone(&scene),
            settings,
            quality: Quality::Full,
            display,
            aov: None,
        });
        let got = wait_for(&w, 1);
        let mut direct = illume_raster::render(&scene, &settings).unwrap();
        display.map_all(&mut direct.pixels);
        assert_eq!(**got[0].image.as_ref().unwrap(), direct);
        assert_eq!(got[0].rgba, to_rgba8(&direct));
    }

    #[test]
    fn an_aov_job_shows_what_render_aov_gives_data_linear_and_colours_displayed() {
        use illume_raster::aov::{render_aov, Aov};
        let scene = Arc::new(Scene::showcase());
        let settings = RenderSettings { width: 24, height: 16, samples: 1, ..RenderSettings::default() };
        let w = Worker::start(Some(1), || {}).unwrap();
        let display = illume_lighting::Display::new(1.0, illume_lighting::ToneMap::Reinhard);
        for (id, aov) in [(1, Aov::Normal), (2, Aov::Diffuse)] {
            w.submit(Job {
                id,
                scene: Arc::clone(&scene),
                settings,
                quality: Quality::Full,
                display,
                aov: Some(aov),
            });
            let got = wait_for(&w, 1);
            let mut direct = render_aov(&scene, &settings, aov, None).unwrap();
            if aov.is_data() {
                // Normals are shown as their values: no exposure, no tone curve, no sRGB.
                assert_eq!(got[0].rgba, to_rgba8_linear(&direct));
            } else {
                display.map_all(&mut direct.pixels);
                assert_eq!(got[0].rgba, to_rgba8(&direct));
            }
            assert_eq!(**got[0].image.as_ref().unwrap(), direct, "{aov:?}");
        }
    }

    #[test]
    fn renders_off_thread_the_same_image_as_render() {
        let scene = Arc::new(Scene::showcase());
        let settings = RenderSettings { width: 48, height: 32, samples: 4, ..RenderSettings::default() };
        let w = Worker::start(Some(2), || {}).unwrap();
        let display = illume_lighting::Display::LECTURE;
        w.submit(Job {
            id: 7,
            scene: Arc::clone(&scene),
            settings,
            quality: Quality::Full,
            display,
            aov: None,
        });
        let got = wait_for(&w, 1);
        assert_eq!(got.len(), 1);
        let direct = illume_raster::render(&scene, &settings).unwrap();
        let image = got[0].image.as_ref().unwrap();
        assert_eq!(**image, direct);
        assert_eq!(got[0].id, 7);
        assert_eq!(got[0].rgba.len(), 48 * 32 * 4);
        let rgb = output::to_rgb8(&direct, Encoding::Srgb);
        assert_eq!(&got[0].rgba[..3], &rgb[..3]);
        assert_eq!(got[0].rgba[3], 255);
    }

    #[test]
    fn a_newer_job_replaces_a_waiting_one_and_errors_come_back() {
        let scene = Arc::new(Scene::showcase());
        let settings = RenderSettings { width: 16, height: 16, ..RenderSettings::default() };
        let w = Worker::start(Some(1), || {}).unwrap();
        let bad = RenderSettings { width: 0, ..settings };
        for id in 1..=20 {
            let s = if id == 20 { bad } else { settings };
            let display = illume_lighting::Display::LECTURE;
            w.submit(Job {
                id,
                scene: Arc::clone(&scene),
                settings: s,
                quality: Quality::Preview,
                display,
                aov: None,
            });
        }
        let mut got = wait_for(&w, 1);
        let deadline = Instant::now() + Duration::from_secs(60);
        while got.last().map(|r| r.id) != Some(20) && Instant::now() < deadline {
            got.extend(wait_for(&w, 1));
        }
        assert!(got.len() < 20, "waiting jobs were replaced, not queued ({} renders)", got.len());
        let last = got.last().unwrap();
        assert_eq!(last.id, 20);
        assert!(last.image.as_ref().unwrap_err().to_string().contains("render.width"));
    }
}
