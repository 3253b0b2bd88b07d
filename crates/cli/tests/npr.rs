//! The stylised models from the command line: `--reflection gooch|toon|cel` and their flags.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn illume(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illume")).args(args).current_dir(dir).output().expect("runs")
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-cli-npr-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn render(d: &Path, extra: &[&str], out: &str) -> Vec<u8> {
    let mut args = vec!["render", "-q", "--width", "96", "--height", "72", "--samples", "1", "--out", out];
    args.extend_from_slice(extra);
    let o = illume(&args, d);
    assert!(o.status.success(), "{extra:?}: {}", String::from_utf8_lossy(&o.stderr));
    fs::read(d.join(out)).unwrap()
}

#[test]
fn each_model_and_its_flags_change_the_image() {
    let d = tempdir("models");
    let phong = render(&d, &[], "phong.png");
    let gooch = render(&d, &["--reflection", "gooch"], "gooch.png");
    let toon = render(&d, &["--reflection", "toon"], "toon.png");
    let cel = render(&d, &["--reflection", "cel"], "cel.png");
    assert!(phong != gooch && phong != toon && gooch != toon && toon != cel);
    let outlined = render(&d, &["--outline"], "outlined.png");
    assert!(outlined != phong);
    let o2 = render(&d, &["--reflection", "cel", "--outline-width", "3.5"], "o2.png");
    let o3 = render(&d, &["--reflection", "cel", "--outline-color", "1,0,0"], "o3.png");
    let o4 = render(&d, &["--reflection", "cel", "--outline-crease", "20"], "o4.png");
    let o5 = render(&d, &["--reflection", "cel", "--outline-edges", "silhouettes"], "o5.png");
    assert!(o2 != cel && o3 != cel && o4 != cel && o5 != cel);
    let g2 = render(&d, &["--reflection", "gooch", "--gooch", "0.6,0.3,0.1,0.5"], "g2.png");
    let g3 = render(&d, &["--reflection", "gooch", "--no-highlight"], "g3.png");
    assert!(g2 != gooch && g3 != gooch);
    let t2 = render(&d, &["--reflection", "toon", "--toon-bands", "5"], "t2.png");
    let t3 = render(&d, &["--reflection", "toon", "--toon-softness", "0.05"], "t3.png");
    let t4 = render(&d, &["--reflection", "toon", "--specular", "blinn-phong"], "t4.png");
    assert!(t2 != toon && t3 != toon && t4 != toon);
    for shading in ["flat", "gouraud"] {
        render(&d, &["--reflection", "cel", "--shading", shading], "s.png");
    }
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_model_flags_are_refused_with_exit_code_2() {
    let d = tempdir("bad");
    for (args, needle) in [
        (&["--reflection", "watercolour"][..], "watercolour"),
        (&["--reflection", "toon", "--toon-bands", "0"], "--toon-bands"),
        (&["--reflection", "toon", "--toon-bands", "17"], "--toon-bands"),
        (&["--toon-bands", "4"], "--toon-bands"),
        (&["--reflection", "toon", "--toon-softness", "-0.1"], "--toon-softness"),
        (&["--reflection", "toon", "--toon-softness", "0.5"], "--toon-softness"),
        (&["--reflection", "gooch", "--gooch", "0.4,0.4"], "--gooch"),
        (&["--reflection", "gooch", "--gooch", "0.4,0.4,0.2,2"], "--gooch"),
        (&["--gooch", "0.4,0.4,0.2,0.6"], "--gooch"),
        (&["--outline", "--outline-width", "0"], "--outline-width"),
        (&["--outline", "--outline-width", "100"], "--outline-width"),
        (&["--outline", "--outline-color", "1,0"], "--outline-color"),
        (&["--outline", "--outline-color", "1,-1,0"], "--outline-color"),
        (&["--outline", "--outline-crease", "180"], "--outline-crease"),
        (&["--outline", "--outline-edges", "hatching"], "hatching"),
        (&["--outline-color", "1,0,0"], "--outline-color"),
    ] {
        fs::write(d.join("keep.png"), b"previous").unwrap();
        let mut all = vec!["render", "-q", "--out", "keep.png"];
        all.extend_from_slice(args);
        let o = illume(&all, &d);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle) && !err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(fs::read(d.join("keep.png")).unwrap(), b"previous");
    }
    fs::remove_dir_all(&d).unwrap();
}
