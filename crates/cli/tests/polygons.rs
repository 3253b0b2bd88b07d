//! OBJ polygons: a concave face is ear-clipped, so a flat-shaded render covers exactly its
//! area in pixels; an OBJ without `vn` is flat unless `--normals average`.

use std::collections::HashSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn illume(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illume")).args(args).current_dir(dir).output().expect("runs")
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-polygons-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

/// A scene: `mesh` seen head on by an orthographic camera 64 units tall at 64×64 pixels (one
/// unit is one pixel, the origin a pixel corner), lit from the front, flat-shaded, one
/// sample per pixel.
fn scene(mesh: &str) -> String {
    format!(
        "[camera]\neye = [0, 0, 10]\ntarget = [0, 0, 0]\northographic = 64\n\
         [render]\nwidth = 64\nheight = 64\nsamples = 1\n\
         [[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\ncolor = [1, 1, 1]\n\
         [[object]]\nmesh = \"{mesh}\"\nshading = \"flat\"\n"
    )
}

fn obj(corners: &[(f32, f32)]) -> String {
    let mut s: String = corners.iter().map(|(x, y)| format!("v {x} {y} 0\n")).collect();
    s += "f";
    for i in 1..=corners.len() {
        s += &format!(" {i}");
    }
    s + "\n"
}

fn covered(path: &Path) -> usize {
    let img = image::open(path).unwrap().into_rgb8();
    let bg = *img.get_pixel(0, 0);
    img.pixels().filter(|p| **p != bg).count()
}

fn shoelace(p: &[(f32, f32)]) -> f32 {
    (0..p.len()).map(|i| p[i].0 * p[(i + 1) % p.len()].1 - p[(i + 1) % p.len()].0 * p[i].1).sum::<f32>() * 0.5
}

#[test]
fn a_concave_polygon_covers_exactly_its_area() {
    let d = tempdir("area");
    // A U, 40 × 40 with a 20 × 30 notch from the top: 1000 pixels, its edges on pixel
    // boundaries, so the count is exact (the top-left rule gives each pixel to one triangle).
    // Fanned from its first corner, triangles would cross the notch.
    let u = [
        (-20.0, -20.0),
        (20.0, -20.0),
        (20.0, 20.0),
        (10.0, 20.0),
        (10.0, -10.0),
        (-10.0, -10.0),
        (-10.0, 20.0),
        (-20.0, 20.0),
    ];
    fs::write(d.join("u.obj"), obj(&u)).unwrap();
    fs::write(d.join("u.toml"), scene("u.obj")).unwrap();
    let o = illume(&["render", "-q", "u.toml", "--out", "u.png"], &d);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(shoelace(&u), 1000.0);
    assert_eq!(covered(&d.join("u.png")), 1000);
    // A five-pointed star with slanted edges: the count is the area to within the pixels its
    // boundary crosses (at most the perimeter, one pixel per unit of length).
    let star: Vec<(f32, f32)> = (0..10)
        .map(|i| {
            let a = i as f32 * std::f32::consts::PI / 5.0 + 0.1;
            let r = if i % 2 == 0 { 28.0 } else { 11.0 };
            (r * a.cos(), r * a.sin())
        })
        .collect();
    fs::write(d.join("star.obj"), obj(&star)).unwrap();
    fs::write(d.join("star.toml"), scene("star.obj")).unwrap();
    let o = illume(&["render", "-q", "star.toml", "--out", "star.png"], &d);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let area = shoelace(&star);
    let perimeter: f32 = (0..10)
        .map(|i| {
            let (a, b) = (star[i], star[(i + 1) % 10]);
            ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()
        })
        .sum();
    let n = covered(&d.join("star.png")) as f32;
    assert!(
        (n - area).abs() <= perimeter * 0.5,
        "{n} pixels against an area of {area} (perimeter {perimeter})"
    );
    // The fan around corner 0 of the star covers far more than its area (the hull of the
    // points it spans): what the old triangulation drew is not what is drawn now.
    let fan: f32 = (1..9).map(|i| shoelace(&[star[0], star[i], star[i + 1]]).abs()).sum();
    assert!(fan - area > perimeter, "the test tells the fan apart: {fan} vs {area}");
}

#[test]
fn an_obj_without_normals_is_flat_unless_averaged() {
    let d = tempdir("flat");
    // A roof: two triangles meeting at a ridge, no `vn`.
    let roof = "v -20 -20 -8\nv 20 -20 -8\nv 20 0 4\nv -20 0 4\nv 20 20 -8\nv -20 20 -8\n\
                f 1 2 3 4\nf 4 3 5 6\n";
    fs::write(d.join("roof.obj"), roof).unwrap();
    // Lit from below the ridge's line, so the two faces differ.
    let phong = scene("roof.obj")
        .replace("shading = \"flat\"", "shading = \"phong\"")
        .replace("direction = [0, 0, -1]", "direction = [0.2, 0.6, -1]");
    fs::write(d.join("roof.toml"), phong).unwrap();
    let colours = |out: &str| {
        let img = image::open(d.join(out)).unwrap().into_rgb8();
        let bg = *img.get_pixel(0, 0);
        img.pixels().filter(|p| **p != bg).map(|p| p.0).collect::<HashSet<_>>().len()
    };
    let o = illume(&["render", "-q", "roof.toml", "--terms", "ambient,diffuse", "--out", "flat.png"], &d);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Per-pixel Phong shading with face normals: one colour per face.
    assert_eq!(colours("flat.png"), 2);
    let o = illume(
        &[
            "render",
            "-q",
            "roof.toml",
            "--terms",
            "ambient,diffuse",
            "--normals",
            "average",
            "--out",
            "smooth.png",
        ],
        &d,
    );
    assert!(o.status.success());
    assert!(colours("smooth.png") > 10, "averaged normals shade across the ridge");
}
