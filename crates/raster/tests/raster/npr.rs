//! The stylised models in images: toon bands on a sphere against n·l, outlines on a sphere's
//! silhouette, on a cube's creases and not across a plane, and golden teapots.

use super::golden;
use super::*;
use illume_lighting::{Directional, Gooch, Toon};
use illume_scene::builtin::{self, Detail};
use illume_scene::{Outline, OutlineEdges};

const GREEN: Rgb = Rgb::new(0.0, 1.0, 0.0);
const BACKGROUND: Rgb = Rgb::new(0.0, 0.0, 0.5);

fn camera_at(eye: Vec3, target: Vec3) -> Camera {
    Camera { eye, target, up: Vec3::Y, fov_y_deg: 40.0, orthographic: None, near: 0.5, far: 50.0 }
}

/// A red-only material: nothing on the object has a green channel but the outline.
fn red() -> Material {
    Material {
        ambient: Rgb::new(0.2, 0.0, 0.0),
        diffuse: Rgb::new(0.8, 0.0, 0.0),
        specular: Rgb::new(0.5, 0.0, 0.0),
        shininess: 20.0,
        ..Material::default()
    }
}

fn npr_object(mesh: Mesh, transform: Transform, reflection: Reflection) -> Object {
    let mut o = Object::new("npr", mesh, transform);
    o.material = red();
    o.reflection = reflection;
    o
}

fn render_with(scene: &Scene, width: u32, height: u32, samples: u32) -> Image {
    let settings =
        RenderSettings { width, height, samples, background: BACKGROUND, ..RenderSettings::default() };
    render(scene, &settings).unwrap()
}

fn outline(width: f32, edges: OutlineEdges) -> Outline {
    Outline { color: GREEN, width, crease_angle_deg: 40.0, edges }
}

/// Projects a world point to pixel coordinates (x right, y down).
fn to_pixel(camera: &Camera, width: u32, height: u32, p: Vec3) -> (f32, f32) {
    let ndc = camera.clip_from_world(width as f32 / height as f32).project_point3(p);
    ((ndc.x * 0.5 + 0.5) * width as f32, (0.5 - ndc.y * 0.5) * height as f32)
}

#[test]
fn toon_sphere_has_exactly_n_levels_with_edges_where_n_dot_l_crosses_thresholds() {
    let l = Vec3::new(-1.0, 1.0, 1.0).normalize();
    let camera = camera_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO);
    let sphere = builtin::by_name("sphere", Detail::Level(96)).unwrap();
    for bands in [2usize, 3, 5] {
        let mut toon = Toon::bands(bands).unwrap();
        toon.specular = None;
        let mut o = npr_object(sphere.clone(), Transform::IDENTITY, Reflection::Toon(toon));
        o.material.diffuse = Rgb::WHITE;
        let sc = Scene {
            objects: vec![o],
            lights: vec![Directional::new(-l, Rgb::WHITE).into()],
            camera: Some(camera),
            ..Scene::default()
        };
        let (w, h) = (96, 96);
        let img = render_with(&sc, w, h, 1);
        let mut levels: Vec<f32> = Vec::new();
        let mut near_threshold = 0;
        for y in 0..h {
            for x in 0..w {
                let (eye, dir) = pixel_ray(&camera, w, h, x, y);
                // The unit sphere: |eye + t·dir| = 1. Skip the rim, where the mesh (inscribed)
                // and the sphere disagree about coverage.
                let b = eye.dot(dir);
                let disc = b * b - (eye.length_squared() - 1.0);
                if disc < 0.05 {
                    continue;
                }
                let n = eye + dir * (-b - disc.sqrt());
                let n_dot_l = n.dot(l);
                let expect = toon.level(n_dot_l);
                let got = img.get(x, y).g;
                if !levels.iter().any(|v| (v - got).abs() < 1e-6) {
                    levels.push(got);
                }
                if (got - expect).abs() > 1e-6 {
                    // The tessellation moves normals by less than a degree: only pixels this
                    // close to a band edge may fall on the other side of it.
                    let gap = toon.thresholds().iter().map(|t| (t - n_dot_l).abs()).fold(1.0, f32::min);
                    assert!(gap < 0.01, "{bands} bands at ({x}, {y}): n·l = {n_dot_l}, {got} vs {expect}");
                    near_threshold += 1;
                }
            }
        }
        levels.sort_by(f32::total_cmp);
        let expect: Vec<f32> = toon.levels().to_vec();
        assert_eq!(levels.len(), bands, "{levels:?}");
        for (got, want) in levels.iter().zip(&expect) {
            assert!((got - want).abs() < 1e-6, "{levels:?} vs {expect:?}");
        }
        assert!(near_threshold < 2 * w as usize, "{near_threshold} pixels off their band");
    }
}

#[test]
fn sphere_silhouette_is_a_ring_of_the_set_width_at_any_supersampling() {
    let camera = camera_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO);
    let sphere = builtin::by_name("sphere", Detail::Level(64)).unwrap();
    let lights = vec![Directional::new(Vec3::new(0.0, 0.0, -1.0), Rgb::WHITE).into()];
    let (w, h) = (101, 101);
    for width in [1.0f32, 2.0, 3.0] {
        let sc = Scene {
            objects: vec![npr_object(sphere.clone(), Transform::IDENTITY, Reflection::Cel(Toon::default()))],
            lights: lights.clone(),
            camera: Some(camera),
            outline: outline(width, OutlineEdges::ALL),
            ..Scene::default()
        };
        // The silhouette's radius in pixels: the tangent cone from the eye, half-angle asin(1/4).
        let half = (1.0f32 / 4.0).asin().tan() / 20f32.to_radians().tan();
        let radius = half * h as f32 / 2.0;
        let (cx, cy) = (w as f32 / 2.0, h as f32 / 2.0);
        for samples in [1, 4, 9] {
            let img = render_with(&sc, w, h, samples);
            // Across the ring on the centre row and column the green coverage adds up to
            // the width: whole pixels without supersampling, partial ones with.
            let row = |x: u32| img.get(x, h / 2).g;
            let col = |y: u32| img.get(w / 2, y).g;
            let crossings = [
                (0..w / 2).map(row).sum::<f32>(),
                (w / 2..w).map(row).sum::<f32>(),
                (0..h / 2).map(col).sum::<f32>(),
                (h / 2..h).map(col).sum::<f32>(),
            ];
            for c in crossings {
                let tolerance = if samples == 1 { 1e-6 } else { 0.35 };
                assert!((c - width).abs() <= tolerance, "width {width}, {samples} samples: {crossings:?}");
            }
            // Nothing green away from the ring; everything on the ring's middle green.
            for y in 0..h {
                for x in 0..w {
                    let r = ((x as f32 + 0.5 - cx).powi(2) + (y as f32 + 0.5 - cy).powi(2)).sqrt();
                    let g = img.get(x, y).g;
                    if (r - radius).abs() > width / 2.0 + 1.5 {
                        assert_eq!(g, 0.0, "green at ({x}, {y}), r = {r}, width {width}, {samples} samples");
                    }
                }
            }
            if samples == 1 {
                let without = render_with(
                    &Scene {
                        outline: outline(width, OutlineEdges { silhouettes: false, ..OutlineEdges::ALL }),
                        ..sc.clone()
                    },
                    w,
                    h,
                    1,
                );
                assert!(without.pixels.iter().all(|c| c.g == 0.0), "a sphere has no crease or border");
            }
        }
    }
}

#[test]
fn a_tiny_near_plane_draws_no_false_depth_jumps() {
    // A far sphere under a narrow field of view with the near plane 300 000 times nearer: the
    // depth buffer's z resolves its depth only to a few percent, the G-buffer's linear depth
    // to f32 precision, so the depth-jump test sees one smooth surface, lined only around.
    // (Back faces are culled: at that resolution they would fight the front ones in the
    // depth test itself.)
    let camera = Camera {
        eye: Vec3::new(0.0, 0.0, 30.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 5.0,
        orthographic: None,
        near: 1e-4,
        far: 100.0,
    };
    let sphere = builtin::by_name("sphere", Detail::Level(64)).unwrap();
    let lights = vec![Directional::new(Vec3::new(0.0, 0.0, -1.0), Rgb::WHITE).into()];
    let (w, h) = (128, 128);
    let sc = Scene {
        objects: vec![npr_object(sphere, Transform::IDENTITY, Reflection::Cel(Toon::default()))],
        lights,
        camera: Some(camera),
        outline: outline(2.0, OutlineEdges::ALL),
        ..Scene::default()
    };
    let mut settings = RenderSettings { width: w, height: h, samples: 1, ..RenderSettings::default() };
    settings.background = BACKGROUND;
    settings.cull_back_faces = true;
    let img = render(&sc, &settings).unwrap();
    let half = (1.0f32 / 30.0).asin().tan() / 2.5f32.to_radians().tan();
    let radius = half * h as f32 / 2.0;
    let mut ring = 0;
    for y in 0..h {
        for x in 0..w {
            let r = ((x as f32 + 0.5 - 64.0).powi(2) + (y as f32 + 0.5 - 64.0).powi(2)).sqrt();
            let g = img.get(x, y).g;
            if r < radius - 3.0 {
                assert_eq!(g, 0.0, "green inside the sphere at ({x}, {y}), r = {r} of {radius}");
            } else if g > 0.0 {
                ring += 1;
            }
        }
    }
    assert!(ring as f32 > 2.0 * std::f32::consts::PI * radius, "the silhouette is drawn: {ring} pixels");
}

#[test]
fn cube_creases_are_outlined_and_its_faces_are_not() {
    let camera = camera_at(Vec3::new(0.0, 0.0, 6.0), Vec3::ZERO);
    let transform = Transform::from_trs(Vec3::ZERO, Vec3::new(25.0, -35.0, 0.0), Vec3::ONE).unwrap();
    let lights = vec![Directional::new(Vec3::new(0.3, -0.5, -1.0), Rgb::WHITE).into()];
    let (w, h) = (128, 128);
    let scene = |edges| Scene {
        objects: vec![npr_object(
            builtin::cube(),
            transform,
            Reflection::Phong(PhongIllumination::default()),
        )],
        lights: lights.clone(),
        camera: Some(camera),
        outline: outline(2.0, edges),
        ..Scene::default()
    };
    let mut sc = scene(OutlineEdges::ALL);
    sc.objects[0].outline = true;
    let img = render_with(&sc, w, h, 1);
    let mut no_creases = scene(OutlineEdges { creases: false, ..OutlineEdges::ALL });
    no_creases.objects[0].outline = true;
    let plain = render_with(&no_creases, w, h, 1);
    // The corner nearest the eye and its three neighbours: the three edges between them are
    // the creases between the visible faces.
    let corners: Vec<Vec3> = (0..8)
        .map(|i| {
            Vec3::new(
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 1.0 },
                if i & 4 == 0 { -1.0 } else { 1.0 },
            )
        })
        .map(|p| transform.point(p))
        .collect();
    let nearest = *corners.iter().max_by(|a, b| a.z.total_cmp(&b.z)).unwrap();
    let mut neighbours: Vec<Vec3> =
        corners.iter().copied().filter(|c| ((*c - nearest).length() - 2.0).abs() < 1e-4).collect();
    assert_eq!(neighbours.len(), 3);
    for n in &neighbours {
        for t in [0.3f32, 0.5, 0.7] {
            let (x, y) = to_pixel(&camera, w, h, nearest.lerp(*n, t));
            let (x, y) = (x as u32, y as u32);
            assert_eq!(img.get(x, y), GREEN, "crease pixel ({x}, {y})");
            assert!(plain.get(x, y).g == 0.0, "crease at ({x}, {y}) drawn without creases");
        }
    }
    // The centres of the three visible faces: no line.
    neighbours.push(neighbours[0]);
    for pair in neighbours.windows(2) {
        let centre = (pair[0] + pair[1]) * 0.5;
        let (x, y) = to_pixel(&camera, w, h, centre);
        assert_eq!(img.get(x as u32, y as u32).g, 0.0, "face centre ({x}, {y})");
    }
}

#[test]
fn no_outline_across_a_plane_seen_at_a_grazing_angle() {
    // A big tessellated floor seen from just above: its depth changes fast along each
    // column, but it is one plane.
    let camera = camera_at(Vec3::new(0.0, 0.4, 0.0), Vec3::new(0.0, 0.0, -4.0));
    let transform = Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::new(20.0, 1.0, 20.0)).unwrap();
    let lights = vec![Directional::new(Vec3::new(0.0, -1.0, -0.3), Rgb::WHITE).into()];
    let (w, h) = (96, 64);
    let mut o = npr_object(builtin::plane(16), transform, Reflection::Cel(Toon::default()));
    o.outline = true;
    let sc = Scene {
        objects: vec![o],
        lights,
        camera: Some(camera),
        outline: outline(2.0, OutlineEdges::ALL),
        ..Scene::default()
    };
    for samples in [1, 4] {
        let img = render_with(&sc, w, h, samples);
        // The far edge (z = −20) is a silhouette against the background; below it, nothing.
        let (_, far_row) = to_pixel(&camera, w, h, Vec3::new(0.0, 0.0, -20.0));
        let mut green_rows = 0;
        for y in 0..h {
            let greens = (0..w).filter(|&x| img.get(x, y).g > 0.0).count();
            if (y as f32) > far_row + 3.0 {
                assert_eq!(greens, 0, "row {y} ({samples} samples), far edge at {far_row}");
            } else if greens > 0 {
                green_rows += 1;
            }
        }
        assert!(green_rows > 0, "the far edge is outlined");
    }
}

#[test]
fn where_front_and_back_faces_meet_is_a_silhouette() {
    // A square of two coplanar triangles facing the camera; in the second mesh the lower
    // right triangle is wound the other way, so the camera sees its back. The diagonal is
    // then a front/back transition: no depth jump, and not a crease (creases are between
    // faces seen from the same side).
    let camera = camera_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO);
    let positions = vec![
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    let square = |indices: Vec<[u32; 3]>| Mesh {
        positions: positions.clone(),
        normals: None,
        uvs: None,
        uvs1: None,
        colors: None,
        tangents: None,
        indices,
    };
    let consistent = square(vec![[0, 1, 2], [0, 2, 3]]);
    let flipped = square(vec![[0, 2, 1], [0, 2, 3]]);
    let lights = vec![Directional::new(Vec3::NEG_Z, Rgb::WHITE).into()];
    let (w, h) = (64, 64);
    let draw = |mesh: &Mesh, edges| {
        let mut o = npr_object(mesh.clone(), Transform::IDENTITY, Reflection::Toon(Toon::default()));
        o.outline = true;
        let sc = Scene {
            objects: vec![o],
            lights: lights.clone(),
            camera: Some(camera),
            outline: outline(2.0, edges),
            ..Scene::default()
        };
        render_with(&sc, w, h, 1)
    };
    // Points on the diagonal from (−1, −1) to (1, 1), away from the square's corners.
    let diagonal: Vec<(u32, u32)> = [-0.5f32, -0.2, 0.2, 0.5]
        .iter()
        .map(|&t| {
            let (x, y) = to_pixel(&camera, w, h, Vec3::new(t, t, 0.0));
            (x as u32, y as u32)
        })
        .collect();
    let on = draw(&flipped, OutlineEdges::ALL);
    let off = draw(&flipped, OutlineEdges { silhouettes: false, ..OutlineEdges::ALL });
    let same_side = draw(&consistent, OutlineEdges::ALL);
    for &(x, y) in &diagonal {
        assert_eq!(on.get(x, y), GREEN, "front/back at ({x}, {y})");
        assert_eq!(same_side.get(x, y).g, 0.0, "one side only at ({x}, {y})");
    }
    assert!(off.pixels.iter().all(|c| c.g == 0.0), "silhouettes off: no line at all");
}

#[test]
fn borders_between_objects_and_depth_jumps_in_front_of_a_wall() {
    // Two unit cubes side by side, touching, their front faces in one plane z = 1; a wall far
    // behind them at z = −3.
    let camera = camera_at(Vec3::new(0.0, 0.0, 7.0), Vec3::ZERO);
    let at = |x: f32| Transform::from_trs(Vec3::new(x, 0.0, 0.0), Vec3::ZERO, Vec3::ONE).unwrap();
    let wall =
        Transform::from_trs(Vec3::new(0.0, 0.0, -3.0), Vec3::new(90.0, 0.0, 0.0), Vec3::splat(6.0)).unwrap();
    let lights = vec![Directional::new(Vec3::new(0.2, -0.3, -1.0), Rgb::WHITE).into()];
    let (w, h) = (128, 96);
    let draw = |edges| {
        let mut objects = vec![
            npr_object(builtin::cube(), at(-1.0), Reflection::Cel(Toon::default())),
            npr_object(builtin::cube(), at(1.0), Reflection::Cel(Toon::default())),
            npr_object(builtin::plane(4), wall, Reflection::Phong(PhongIllumination::default())),
        ];
        objects[2].outline = false;
        let sc = Scene {
            objects,
            lights: lights.clone(),
            camera: Some(camera),
            outline: outline(2.0, edges),
            ..Scene::default()
        };
        render_with(&sc, w, h, 1)
    };
    let px = |p: Vec3| {
        let (x, y) = to_pixel(&camera, w, h, p);
        (x as u32, y as u32)
    };
    let all = draw(OutlineEdges::ALL);
    let no_borders = draw(OutlineEdges { borders: false, ..OutlineEdges::ALL });
    let only_borders = draw(OutlineEdges { silhouettes: false, creases: false, borders: true });
    // The seam between the cubes' front faces at x = 0: a border, nothing else.
    for y in [-0.6f32, 0.0, 0.6] {
        let (x, y) = px(Vec3::new(0.0, y, 1.0));
        assert_eq!(all.get(x, y), GREEN, "seam at ({x}, {y})");
        assert_eq!(only_borders.get(x, y), GREEN, "seam at ({x}, {y}), borders only");
        assert_eq!(no_borders.get(x, y).g, 0.0, "seam at ({x}, {y}) without borders");
    }
    // The cubes' outer sides over the wall: a depth jump, drawn with borders off too.
    for y in [-0.5f32, 0.5] {
        let (x, y) = px(Vec3::new(2.0, y, 1.0));
        assert_eq!(no_borders.get(x, y), GREEN, "silhouette over the wall at ({x}, {y})");
    }
    // The wall (not outlined) has no lines of its own: its centre between the cubes' tops
    // and the image's top stays clear.
    let (x, y) = px(Vec3::new(0.0, 2.2, -3.0));
    assert_eq!(all.get(x, y).g, 0.0);
}

/// One teapot, framed, under the default light rig, on a grey background.
fn teapot(reflection: Reflection) -> Scene {
    let mut sc = Scene::single("teapot", builtin::by_name("teapot", Detail::Level(8)).unwrap());
    sc.objects[0].reflection = reflection;
    sc
}

/// The teapot under one light from the upper left and a little behind: the warm side faces it,
/// the cool side (to the right, below) faces away.
fn teapot_one_light(reflection: Reflection) -> Scene {
    let mut sc = teapot(reflection);
    sc.lights = vec![Directional::new(Vec3::new(1.0, -0.6, 0.3), Rgb::WHITE).into()];
    sc
}

#[test]
fn golden_teapots() {
    let settings = RenderSettings {
        width: 128,
        height: 96,
        samples: 4,
        background: Rgb::splat(0.35),
        ..RenderSettings::default()
    };
    let cases = [
        ("gooch", teapot_one_light(Reflection::Gooch(Gooch::default()))),
        ("gooch-rig", teapot(Reflection::Gooch(Gooch::default()))),
        ("toon", teapot(Reflection::Toon(Toon::default()))),
        ("cel", teapot(Reflection::Cel(Toon::default()))),
        ("phong-outlined", {
            let mut sc = teapot(Reflection::Phong(PhongIllumination::default()));
            sc.objects[0].outline = true;
            sc.outline.width = 1.5;
            sc
        }),
    ];
    let mut failures = Vec::new();
    for (name, scene) in cases {
        let img = render(&scene, &settings).unwrap();
        if let Err(e) = golden::check("npr", name, &img) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn outlines_are_the_same_at_any_thread_count() {
    let mut scene = Scene::showcase();
    for o in &mut scene.objects {
        o.reflection = Reflection::Cel(Toon::default());
    }
    let settings = RenderSettings { width: 150, height: 110, samples: 4, ..RenderSettings::default() };
    let image = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| render(&scene, &settings).unwrap())
    };
    let one = image(1);
    for n in [2, 5] {
        assert!(one == image(n), "{n} threads differ from 1");
    }
}

#[test]
fn the_example_scene_file_sets_every_model_and_the_outline_style() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes/npr.toml");
    let scene = illume_scene::file::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<_> = scene.objects.iter().map(|o| o.reflection.name()).collect();
    assert_eq!(names, ["phong", "gooch", "toon", "cel"]);
    let outlined: Vec<_> = scene.objects.iter().map(|o| o.is_outlined()).collect();
    assert_eq!(outlined, [false, true, false, true]);
    assert_eq!(scene.outline.width, 2.0);
    assert_eq!(scene.outline.crease_angle_deg, 50.0);
    assert_eq!(scene.outline.color, Rgb::new(0.02, 0.02, 0.03));
    let Reflection::Toon(toon) = scene.objects[2].reflection else { panic!("toon") };
    assert_eq!(toon.levels().len(), 4);
}
