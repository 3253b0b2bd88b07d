//! Viewer scripts: a list of actions, one per line, that drive a session without a person
//! (for tests and for recording). The format is documented in `docs/viewer.md`.
//!
//! Each action runs once the view shows the finished (full-quality) image of the state
//! before it, so a script sees every state it sets, as a person would.

use illume_lighting::{Reflection, Specular, Terms};
use illume_scene::{names, InputError, Named, Overrides, ShadingModel};
use std::path::{Path, PathBuf};

/// One step of a script.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// `shading flat|gouraud|phong|scene`: the shading model of every object (`scene`: each
    /// object's own).
    Shading(Option<ShadingModel>),
    /// `reflection NAME|scene`: the reflection model of every object.
    Reflection(Option<Reflection>),
    /// `specular phong|blinn-phong`: the specular lobe.
    Specular(Specular),
    /// `shininess P`: the specular exponent p of every material.
    Shininess(f32),
    /// `terms ambient,diffuse,specular` (any subset, or `none`).
    Terms(Terms),
    /// `light N on|off`: switch the N-th light (from 1).
    Light(usize, bool),
    /// `samples N`: anti-aliasing, samples per pixel (a square, 1 to 64).
    Samples(u32),
    /// `exposure EV`: the display step's exposure in stops (colours × 2^EV), ±64 at most.
    Exposure(f32),
    /// `tonemap NAME`: the display step's tone curve (none, reinhard, aces, ...).
    ToneMap(illume_lighting::ToneMap),
    /// `orbit YAW PITCH`: turn the camera by these angles in degrees.
    Orbit(f32, f32),
    /// `pan RIGHT UP`: move the camera in the view plane, in half image heights.
    Pan(f32, f32),
    /// `zoom FACTOR`: multiply the distance to the target (< 1 is closer).
    Zoom(f32),
    /// `frame`: fit the scene in the view from the current direction.
    Frame,
    /// `reset`: back to the starting camera.
    Reset,
    /// `wait N`: draw N more frames.
    Wait(u32),
    /// `reload`: wait until the scene's files change on disk and are read again (a bad
    /// edit counts too: its error is shown and the last good scene kept).
    Reload,
    /// `screenshot FILE.png`: save the view as `illume render` would draw it.
    Screenshot(PathBuf),
    /// `quit`: close the window (the script also quits after its last line).
    Quit,
}

/// A parsed script: each action with the line it came from.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Script {
    /// Where it was read from, for messages.
    pub path: PathBuf,
    /// The actions and their 1-based line numbers.
    pub actions: Vec<(usize, Action)>,
}

impl Script {
    /// Reads and parses a script file; errors name the file and line.
    pub fn load(path: &Path) -> Result<Script, InputError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| InputError::in_file(path, format!("cannot read: {e}")))?;
        Script::parse(&text, path)
    }

    /// Parses script text; `path` names it in errors. Relative screenshot paths stay
    /// relative to the working directory.
    pub fn parse(text: &str, path: &Path) -> Result<Script, InputError> {
        let mut actions = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let action = parse_action(line).map_err(|m| InputError::at_line(path, i + 1, m))?;
            actions.push((i + 1, action));
        }
        Ok(Script { path: path.to_path_buf(), actions })
    }

    /// The script `--screenshot FILE --frames N` stands for: draw N frames, save, quit.
    pub fn screenshot_after(frames: u32, file: PathBuf) -> Script {
        Script {
            path: PathBuf::from("--screenshot"),
            actions: vec![(0, Action::Wait(frames)), (0, Action::Screenshot(file)), (0, Action::Quit)],
        }
    }
}

/// The member of `T` called `name`, or `unknown shading model 'x' (flat, gouraud, phong, scene)`.
fn by_name<T: Named>(name: &str) -> Result<T, String> {
    T::by_name(name).ok_or_else(|| format!("unknown {} '{name}' ({}, scene)", T::WHAT, T::names().join(", ")))
}

fn parse_action(line: &str) -> Result<Action, String> {
    let mut words = line.split_whitespace();
    let verb = words.next().unwrap_or_default();
    let args: Vec<&str> = words.collect();
    let want = |n: usize| -> Result<(), String> {
        if args.len() == n {
            Ok(())
        } else {
            Err(format!("'{verb}' takes {n} argument{}, found {}", if n == 1 { "" } else { "s" }, args.len()))
        }
    };
    let number = |s: &str| -> Result<f32, String> {
        s.parse::<f32>().ok().filter(|v| v.is_finite()).ok_or_else(|| format!("'{s}' is not a finite number"))
    };
    Ok(match verb {
        "shading" => {
            want(1)?;
            Action::Shading(match args[0] {
                "scene" => None,
                name => Some(by_name::<ShadingModel>(name)?),
            })
        }
        "reflection" => {
            want(1)?;
            Action::Reflection(match args[0] {
                "scene" => None,
                name => Some(by_name::<Reflection>(name)?),
            })
        }
        "specular" => {
            want(1)?;
            let s = args[0];
            Action::Specular(
                Specular::by_name(s).ok_or_else(|| {
                    format!("unknown specular lobe '{s}' ({})", Specular::names().join(", "))
                })?,
            )
        }
        "shininess" => {
            want(1)?;
            let p = number(args[0])?;
            // Checked as every front end's overrides are, named by this verb.
            let check = Overrides { shininess: Some(p), ..Overrides::default() };
            check
                .check(&|_key, m: String| InputError::new(format!("'{verb}': {m}")))
                .map_err(|e| e.message)?;
            Action::Shininess(p)
        }
        "terms" => {
            want(1)?;
            let mut list = Vec::new();
            if args[0] != "none" {
                for term in args[0].split(',') {
                    list.push(Terms::by_name(term).ok_or_else(|| {
                        format!("unknown term '{term}' ({}, or none)", Terms::names().join(", "))
                    })?);
                }
            }
            let t = names::union_terms(&list);
            Action::Terms(t)
        }
        "light" => {
            want(2)?;
            let n = args[0]
                .parse::<usize>()
                .ok()
                .filter(|&n| n >= 1)
                .ok_or_else(|| format!("'{}' is not a light number (1 is the first light)", args[0]))?;
            let on = match args[1] {
                "on" => true,
                "off" => false,
                s => return Err(format!("'{s}': expected on or off")),
            };
            Action::Light(n, on)
        }
        "samples" => {
            want(1)?;
            let n = args[0].parse::<u32>().map_err(|_| format!("'{}' is not a sample count", args[0]))?;
            let s = (n as f64).sqrt().round() as u32;
            if n == 0 || n > 64 || s * s != n {
                return Err(format!("samples must be a square from 1 to 64 (1, 4, 9, ...), not {n}"));
            }
            Action::Samples(n)
        }
        "exposure" => {
            want(1)?;
            let ev = number(args[0])?;
            let most = illume_lighting::Display::MAX_EXPOSURE;
            if ev.abs() > most {
                return Err(format!("the exposure must be in [-{most}, {most}] stops, not {ev}"));
            }
            Action::Exposure(ev)
        }
        "tonemap" => {
            want(1)?;
            let s = args[0];
            Action::ToneMap(illume_lighting::ToneMap::by_name(s).ok_or_else(|| {
                format!(
                    "unknown tone-mapping operator '{s}' ({})",
                    illume_lighting::ToneMap::names().join(", ")
                )
            })?)
        }
        "orbit" => {
            want(2)?;
            Action::Orbit(number(args[0])?, number(args[1])?)
        }
        "pan" => {
            want(2)?;
            Action::Pan(number(args[0])?, number(args[1])?)
        }
        "zoom" => {
            want(1)?;
            let f = number(args[0])?;
            if f <= 0.0 {
                return Err(format!("the zoom factor must be > 0, not {f}"));
            }
            Action::Zoom(f)
        }
        "frame" => {
            want(0)?;
            Action::Frame
        }
        "reset" => {
            want(0)?;
            Action::Reset
        }
        "wait" => {
            want(1)?;
            Action::Wait(args[0].parse::<u32>().map_err(|_| format!("'{}' is not a frame count", args[0]))?)
        }
        "reload" => {
            want(0)?;
            Action::Reload
        }
        "screenshot" => {
            want(1)?;
            let p = PathBuf::from(args[0]);
            if p.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("png")) != Some(true) {
                return Err(format!("{}: a screenshot is a .png file", args[0]));
            }
            Action::Screenshot(p)
        }
        "quit" => {
            want(0)?;
            Action::Quit
        }
        _ => {
            return Err(format!(
                "unknown action '{verb}' (shading, reflection, specular, shininess, terms, light, samples, \
                 orbit, pan, zoom, frame, reset, wait, reload, screenshot, quit)"
            ))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Vec<Action>, String> {
        Script::parse(text, Path::new("s.txt"))
            .map(|s| s.actions.into_iter().map(|(_, a)| a).collect())
            .map_err(|e| e.to_string())
    }

    #[test]
    fn parses_every_action() {
        let text = "# a session\nshading gouraud\nshading scene\nreflection phong\nspecular blinn-phong\n\
                    shininess 12.5\nterms ambient,specular\nterms none\nlight 2 off\nsamples 9\n\
                    exposure -1.5\ntonemap khronos-neutral\norbit 30 -10   # turn\npan 0.5 0\nzoom 0.8\nframe\nreset\nwait 3\nreload\nscreenshot out.png\nquit\n";
        let a = parse(text).unwrap();
        let none = Terms { ambient: false, diffuse: false, specular: false };
        assert_eq!(
            a,
            vec![
                Action::Shading(Some(ShadingModel::Gouraud)),
                Action::Shading(None),
                Action::Reflection(Some(Reflection::default())),
                Action::Specular(Specular::BlinnPhong),
                Action::Shininess(12.5),
                Action::Terms(Terms { ambient: true, diffuse: false, specular: true }),
                Action::Terms(none),
                Action::Light(2, false),
                Action::Samples(9),
                Action::Exposure(-1.5),
                Action::ToneMap(illume_lighting::ToneMap::KhronosNeutral),
                Action::Orbit(30.0, -10.0),
                Action::Pan(0.5, 0.0),
                Action::Zoom(0.8),
                Action::Frame,
                Action::Reset,
                Action::Wait(3),
                Action::Reload,
                Action::Screenshot("out.png".into()),
                Action::Quit,
            ]
        );
    }

    #[test]
    fn errors_name_file_and_line() {
        let e = parse("shading phong\n\nshading glossy\n").unwrap_err();
        assert!(e.contains("s.txt") && e.contains('3') && e.contains("glossy"), "{e}");
        for bad in [
            "samples 5",
            "samples 0",
            "orbit 10",
            "orbit a b",
            "shininess -1",
            "zoom 0",
            "light 0 on",
            "light 1 dim",
            "screenshot out.jpg",
            "terms ambient,glow",
            "dance",
            "frame now",
            "exposure 65",
            "exposure bright",
            "tonemap filmic",
        ] {
            let e = parse(bad).unwrap_err();
            assert!(e.contains("line 1") || e.contains(":1"), "{bad}: {e}");
        }
    }

    #[test]
    fn screenshot_flag_is_wait_save_quit() {
        let s = Script::screenshot_after(4, "a.png".into());
        let a: Vec<_> = s.actions.into_iter().map(|(_, a)| a).collect();
        assert_eq!(a, vec![Action::Wait(4), Action::Screenshot("a.png".into()), Action::Quit]);
    }
}
