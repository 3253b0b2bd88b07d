//! Scene files and mesh files end to end: every example scene renders, and a glTF's lights
//! land where the file puts them (checked per pixel against the lecture's formulas).

use super::draw;
use glam::{Vec3, Vec4};
use illume_lighting::Rgb;
use illume_scene::{load, Scene};
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes")
}

/// Whether a pixel is not the (black) background.
fn covered(p: Rgb) -> bool {
    p.r > 0.0 || p.g > 0.0 || p.b > 0.0
}

#[test]
fn every_example_scene_renders() {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(examples()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let scene = illume_scene::file::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
            let (w, h) = (scene.render.width.unwrap(), scene.render.height.unwrap());
            // Small, keeping the file's aspect ratio.
            let image = draw(&scene, 128, 128 * h / w);
            let share =
                image.pixels.iter().filter(|p| covered(**p)).count() as f32 / image.pixels.len() as f32;
            assert!(share > 0.05, "{}: only {share} of the image is drawn", path.display());
            names.push(path.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    names.sort();
    assert_eq!(
        names,
        ["gltf.toml", "lights.toml", "models.toml", "npr.toml", "obj-mtl.toml", "shading-models.toml"]
    );
}

#[test]
fn shading_models_side_by_side_differ_as_the_lecture_says() {
    let scene = illume_scene::file::load_scene(&examples().join("shading-models.toml")).unwrap();
    let models: Vec<_> = scene.objects.iter().map(|o| o.shading.name()).collect();
    assert_eq!(models, ["flat", "gouraud", "phong"]);
    let (w, h) = (240, 90);
    let image = draw(&scene, w, h);
    // The same sphere, material and light in each third: the three must differ (flat is
    // constant per face, Gouraud interpolates colours, Phong normals), and flat shows few
    // distinct colours along a row through the middle compared with Phong.
    let row = h / 2;
    let distinct = |third: u32| {
        let mut v: Vec<[u32; 3]> = (third * w / 3..(third + 1) * w / 3)
            .map(|x| image.pixels[(row * w + x) as usize])
            .filter(|p| covered(*p))
            .map(|p| [p.r.to_bits(), p.g.to_bits(), p.b.to_bits()])
            .collect();
        v.sort();
        v.dedup();
        v.len()
    };
    let (flat, gouraud, phong) = (distinct(0), distinct(1), distinct(2));
    assert!(flat >= 4 && flat * 3 < phong, "flat {flat}, Phong {phong} distinct colours");
    assert!(gouraud > flat, "Gouraud {gouraud}, flat {flat}");
}

/// The expected colour of the glTF's floor at world point `q` seen from `eye`: its
/// material (base colour 0.8, metallic 0, roughness 1) maps to M_a = M_d = 0.8, M_s = 0.04,
/// p = 0, so the specular term is M_s * S wherever n·l > 0. Lights as the file says, in
/// photometric units: S = colour · intensity / π (the file's intensities are π times the
/// S values below).
fn floor_colour(q: Vec3) -> Rgb {
    let (ma, md, ms) = (0.8, 0.8, 0.04);
    let mut c = Rgb::splat(ma * 0.1); // S_ambient = 0.1 for a glTF with lights
                                      // The sun: straight down, S = 0.15.
    c += Rgb::splat((md + ms) * 0.15);
    // The spot at (-1, 2, 0) pointing down, S = (1, 0.9, 0.7)·4/d², θ = 0.35, θ_i = 0.3.
    let to = Vec3::new(-1.0, 2.0, 0.0) - q;
    let d = to.length();
    let cos = to.y / d;
    let (cos_outer, cos_inner) = (0.35f32.cos(), 0.3f32.cos());
    if cos > cos_outer {
        let t = ((cos - cos_outer) / (cos_inner - cos_outer)).min(1.0);
        let s = Rgb::new(1.0, 0.9, 0.7) * (4.0 / (d * d) * t * t);
        c += s * (md * cos + ms);
    }
    // The point light at (1.5, 0.6, 1.2), S = (0.3, 0.5, 1)·0.5/d², range 1.5.
    let to = Vec3::new(1.5, 0.6, 1.2) - q;
    let d = to.length();
    if d < 1.5 {
        let window = (1.0 - (d / 1.5).powi(4)).clamp(0.0, 1.0);
        let s = Rgb::new(0.3, 0.5, 1.0) * (0.5 / (d * d) * window);
        c += s * (md * to.y / d + ms);
    }
    c
}

#[test]
fn gltf_lights_land_where_the_file_puts_them() {
    let imported = load::load_file(&examples().join("assets/lit-floor.gltf")).unwrap();
    assert_eq!(imported.lights.len(), 3);
    assert!(imported.camera.is_some());
    let scene: Scene = load::scene_of(imported);
    let (w, h) = (160u32, 120u32);
    let image = draw(&scene, w, h);
    let cam = scene.camera.unwrap();
    let m = cam.clip_from_world(w as f32 / h as f32);
    let inv = m.inverse();
    // World points of interest on the floor: the spot's centre, inside its inner cone,
    // just outside its outer cone (radius 2·tan 0.35 = 0.73), at the point light's foot,
    // and far from both.
    let spot_r_inner = 2.0 * 0.3f32.tan();
    let spot_r_outer = 2.0 * 0.35f32.tan();
    let probes = [
        (Vec3::new(-1.0, 0.0, 0.0), "spot centre"),
        (Vec3::new(-1.0 + spot_r_inner - 0.08, 0.0, 0.0), "inside the inner cone"),
        (Vec3::new(-1.0 + spot_r_outer + 0.08, 0.0, 0.0), "just outside the cone"),
        (Vec3::new(-1.0, 0.0, -spot_r_outer - 0.08), "behind, outside the cone"),
        (Vec3::new(1.5, 0.0, 1.2), "under the point light"),
        (Vec3::new(-1.6, 0.0, -1.6), "far from both"),
    ];
    let mut lit = 0;
    for (p, what) in probes {
        let clip = m * p.extend(1.0);
        let ndc = clip.truncate() / clip.w;
        let px = (((ndc.x + 1.0) * 0.5 * w as f32) as u32).min(w - 1);
        let py = (((1.0 - ndc.y) * 0.5 * h as f32) as u32).min(h - 1);
        // The floor point the pixel centre sees: unproject and meet y = 0.
        let nx = (px as f32 + 0.5) / w as f32 * 2.0 - 1.0;
        let ny = 1.0 - (py as f32 + 0.5) / h as f32 * 2.0;
        let far = inv * Vec4::new(nx, ny, 1.0, 1.0);
        let far = far.truncate() / far.w;
        let dir = far - cam.eye;
        let q = cam.eye + dir * (-cam.eye.y / dir.y);
        let expected = floor_colour(q);
        let got = image.pixels[(py * w + px) as usize];
        let err = (got.r - expected.r).abs().max((got.g - expected.g).abs()).max((got.b - expected.b).abs());
        assert!(err < 2e-3, "{what} at {q:?}: got {got:?}, expected {expected:?}");
        if expected.r > 0.25 {
            lit += 1;
        }
    }
    assert_eq!(lit, 3, "the spot's centre and inner cone and the point light's foot are lit beyond the sun");
}
