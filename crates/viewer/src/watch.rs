//! Reloading the scene when its files change on disk.
//!
//! A thread polls the modification time and size of each watched file (a few times a
//! second: no platform notification API, nothing to install) and, when one changes, builds
//! the scene again with the loader it was given. The UI gets every result: a good scene
//! replaces the shown one, an error is shown in the window while the last good scene stays.

use illume_scene::{InputError, Scene};
use std::path::PathBuf;
use std::sync::mpsc::{self, Receiver};
use std::time::{Duration, SystemTime};

/// Builds the scene from its inputs (the same function `illume render` uses).
pub type Loader = Box<dyn Fn() -> Result<Scene, InputError> + Send>;

/// How often the files are looked at.
pub const POLL: Duration = Duration::from_millis(250);

/// Lists the files a scene is read from (asked again after each reload, since an edit may
/// name other files).
pub type Files = Box<dyn Fn() -> Vec<PathBuf> + Send>;

/// The files a scene is read from and how to read them again.
pub struct Source {
    /// Files whose change triggers a reload.
    pub files: Files,
    /// Reads the scene.
    pub loader: Loader,
}

/// The UI's end of the watcher thread; dropping it stops the thread at its next poll.
pub struct Watcher {
    results: Receiver<Result<Scene, InputError>>,
}

type Stamp = Option<(SystemTime, u64)>;

fn stamp(path: &PathBuf) -> Stamp {
    let m = std::fs::metadata(path).ok()?;
    Some((m.modified().ok()?, m.len()))
}

impl Watcher {
    /// Starts watching `source.files`; `wake` is called after each reload is sent.
    pub fn start(source: Source, wake: impl Fn() + Send + 'static) -> Result<Watcher, String> {
        let (tx, results) = mpsc::channel();
        std::thread::Builder::new()
            .name("illume-watch".into())
            .spawn(move || {
                let mut files = (source.files)();
                let mut stamps: Vec<Stamp> = files.iter().map(stamp).collect();
                loop {
                    std::thread::sleep(POLL);
                    let now: Vec<Stamp> = files.iter().map(stamp).collect();
                    if now == stamps {
                        continue;
                    }
                    // Let an editor finish writing before reading.
                    std::thread::sleep(POLL / 5);
                    let scene = (source.loader)();
                    files = (source.files)();
                    stamps = files.iter().map(stamp).collect();
                    if tx.send(scene).is_err() {
                        return;
                    }
                    wake();
                }
            })
            .map_err(|e| format!("cannot start the file watcher: {e}"))?;
        Ok(Watcher { results })
    }

    /// The reloads since the last call, newest last.
    pub fn reloaded(&self) -> Vec<Result<Scene, InputError>> {
        self.results.try_iter().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Instant;

    #[test]
    fn a_changed_file_is_loaded_again_and_errors_come_through() {
        let dir = std::env::temp_dir().join(format!("illume-watch-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("n.txt");
        std::fs::write(&file, "1").unwrap();
        let f = file.clone();
        let loader: Loader = Box::new(move || {
            let text = std::fs::read_to_string(&f).map_err(|e| InputError::in_file(&f, e.to_string()))?;
            let n: usize = text.trim().parse().map_err(|_| InputError::at_line(&f, 1, "not a number"))?;
            Ok(Scene { lights: Scene::light_rig().into_iter().cycle().take(n).collect(), ..Scene::default() })
        });
        let listed = file.clone();
        let files: Files = Box::new(move || vec![listed.clone()]);
        let w = Watcher::start(Source { files, loader }, || {}).unwrap();
        let wait = |w: &Watcher| {
            let deadline = Instant::now() + Duration::from_secs(20);
            loop {
                let r = w.reloaded();
                if !r.is_empty() || Instant::now() > deadline {
                    return r;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
        };
        std::thread::sleep(POLL * 2);
        assert!(w.reloaded().is_empty(), "no change, no reload");
        std::fs::write(&file, "2 ").unwrap();
        let r = wait(&w);
        assert_eq!(r.last().unwrap().as_ref().unwrap().lights.len(), 2);
        std::fs::write(&file, "two!").unwrap();
        let r = wait(&w);
        assert!(r.last().unwrap().as_ref().unwrap_err().to_string().contains("n.txt:1"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
