//! `illume gallery` and `illume render --aov` end to end.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn illume(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illume")).args(args).current_dir(dir).output().expect("runs")
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-figures-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn gallery_writes_every_sheet_and_an_index_in_order() {
    let d = tempdir("gallery");
    let o = illume(&["gallery", "-q", "--out", "g", "--width", "40", "--height", "30", "--samples", "1"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let index = fs::read_to_string(d.join("g/index.html")).unwrap();
    let mut sheets: Vec<String> = fs::read_dir(d.join("g"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png"))
        .collect();
    sheets.sort();
    assert_eq!(sheets.len(), illume_gallery::FIGURES.len(), "{sheets:?}");
    let mut last = 0;
    for name in &sheets {
        let img = image::open(d.join("g").join(name)).unwrap();
        assert!(img.width() >= 2 * 40 && img.height() > 30, "{name}");
        let at = index.find(&format!("src=\"{name}\"")).unwrap_or_else(|| panic!("{name} not in index"));
        assert!(at > last, "{name} out of order");
        last = at;
    }
    for title in ["Colour multiplication", "Light from behind", "Environment mapping", "Transforming normals"]
    {
        assert!(index.contains(title), "{title}");
    }
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn gallery_is_the_same_at_any_thread_count() {
    let d = tempdir("gallery-threads");
    for (threads, dir) in [("1", "one"), ("3", "three")] {
        let o = illume(
            &[
                "gallery",
                "-q",
                "--out",
                dir,
                "--width",
                "32",
                "--height",
                "24",
                "--samples",
                "4",
                "--threads",
                threads,
            ],
            &d,
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    for e in fs::read_dir(d.join("one")).unwrap() {
        let name = e.unwrap().file_name();
        assert_eq!(
            fs::read(d.join("one").join(&name)).unwrap(),
            fs::read(d.join("three").join(&name)).unwrap(),
            "{name:?}"
        );
    }
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn gallery_refuses_bad_input() {
    let d = tempdir("gallery-bad");
    fs::write(d.join("file"), b"x").unwrap();
    for (args, needle) in [
        (vec!["gallery", "-q", "--out", "file"], "--out"),
        (vec!["gallery", "-q", "--samples", "3"], "--samples"),
        (vec!["gallery", "-q", "--width", "8"], "--width"),
    ] {
        let o = illume(&args, &d);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn aov_writes_each_term_beside_the_image() {
    let d = tempdir("aov");
    let o = illume(
        &[
            "render",
            "-q",
            "--width",
            "64",
            "--height",
            "48",
            "--samples",
            "1",
            "--out",
            "r.png",
            "--aov",
            "ambient,diffuse,specular,normal,depth,n_dot_l",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let beauty = image::open(d.join("r.png")).unwrap().into_rgb8();
    for name in ["ambient", "diffuse", "specular", "normal", "depth", "n_dot_l"] {
        let img = image::open(d.join(format!("r.{name}.png"))).unwrap().into_rgb8();
        assert_eq!(img.dimensions(), beauty.dimensions(), "{name}");
        assert!(img.pixels().any(|p| p.0 != [0, 0, 0]), "{name} is empty");
        assert_ne!(img, beauty, "{name}");
    }
    // Linear data: the background of the normal image is exactly 0.
    let normal = image::open(d.join("r.normal.png")).unwrap().into_rgb8();
    assert_eq!(normal.get_pixel(0, 0).0, [0, 0, 0]);
    // The environment term of a mirror; none of the showcase's own Phong-lit objects.
    let o = illume(
        &[
            "render",
            "-q",
            "--width",
            "48",
            "--height",
            "36",
            "--samples",
            "1",
            "--reflection",
            "mirror",
            "--out",
            "m.png",
            "--aov",
            "environment",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let env = image::open(d.join("m.environment.png")).unwrap().into_rgb8();
    assert!(env.pixels().filter(|p| p.0.iter().any(|&c| c > 10)).count() > 100);
    let o = illume(&["render", "-q", "--aov", "albedo"], &d);
    assert_eq!(o.status.code(), Some(2));
    fs::remove_dir_all(&d).unwrap();
}
