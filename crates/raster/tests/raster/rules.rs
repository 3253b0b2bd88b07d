//! Rasterization rules: watertight shared edges, no double hits, near-plane clipping.

use super::*;
use illume_lighting::Directional;
use illume_raster::pipeline::coverage_counts;
use illume_scene::builtin;
use proptest::prelude::*;

fn camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, 0.0, 2.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 60.0,
        orthographic: None,
        near: 0.1,
        far: 10.0,
    }
}

/// A fan of triangles around `centre` through the ring points `ring` (in the z = 0 plane),
/// closed, so it tiles the polygon exactly.
fn fan(centre: Vec3, ring: &[Vec3]) -> Mesh {
    let mut positions = vec![centre];
    positions.extend_from_slice(ring);
    let n = ring.len() as u32;
    let indices = (0..n).map(|i| [0, 1 + i, 1 + (i + 1) % n]).collect();
    Mesh { positions, normals: None, uvs: None, uvs1: None, colors: None, tangents: None, indices }
}

#[test]
fn a_mesh_covering_the_screen_writes_every_pixel_exactly_once() {
    // A finely subdivided plane, far larger than the view: every pixel centre is inside
    // exactly one of its triangles, including those on shared edges and vertices.
    let cam = camera();
    let t = Transform::from_trs(Vec3::ZERO, Vec3::new(90.0, 0.0, 0.0), Vec3::splat(3.0)).unwrap();
    for (w, h) in [(64, 64), (97, 53)] {
        let counts = coverage_counts(&builtin::plane(37), &t, cam.clip_from_world(w as f32 / h as f32), w, h);
        assert!(counts.iter().all(|&c| c == 1), "{:?}", counts.iter().filter(|&&c| c != 1).count());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn random_fans_leave_no_crack_and_no_double_hit(
        cx in -0.2f32..0.2, cy in -0.2f32..0.2,
        radii in proptest::collection::vec(0.3f32..1.2, 5..24),
        jitter in proptest::collection::vec(0.0f32..0.9, 24),
    ) {
        // A star-shaped polygon (vertices at increasing angles, random radii), fanned from
        // an interior point: pixels inside the polygon are covered once, outside never.
        let n = radii.len();
        let ring: Vec<Vec3> = (0..n).map(|i| {
            let a = (i as f32 + jitter[i]) / n as f32 * std::f32::consts::TAU;
            Vec3::new(cx + radii[i] * a.cos(), cy + radii[i] * a.sin(), 0.0)
        }).collect();
        let mesh = fan(Vec3::new(cx, cy, 0.0), &ring);
        let cam = camera();
        let counts = coverage_counts(&mesh, &Transform::IDENTITY, cam.clip_from_world(1.0), 80, 80);
        prop_assert!(counts.iter().all(|&c| c <= 1), "a pixel was drawn twice");
        // The same polygon drawn with its fan centred elsewhere covers the same pixels.
        let mut ring2 = ring.clone();
        ring2.rotate_left(n / 2);
        let centre2 = ring2[0] * 0.02 + Vec3::new(cx, cy, 0.0) * 0.98;
        // Only where the polygon is star-shaped from there too: every triangle of the new
        // fan turns the same way (near a spike, the shifted centre can see two corners in
        // the other order, and that fan folds over itself).
        prop_assume!((0..n).all(|i| {
            let (a, b) = (ring2[i] - centre2, ring2[(i + 1) % n] - centre2);
            a.x * b.y - a.y * b.x > 0.0
        }));
        let mesh2 = fan(centre2, &ring2);
        let counts2 = coverage_counts(&mesh2, &Transform::IDENTITY, cam.clip_from_world(1.0), 80, 80);
        prop_assert!(counts2.iter().all(|&c| c <= 1));
        prop_assert_eq!(counts.iter().sum::<u32>(), counts2.iter().sum::<u32>());
    }
}

#[test]
fn a_closed_mesh_covers_its_pixels_twice() {
    // Front and back of a closed, convex mesh: each covered pixel exactly twice.
    let cam = camera();
    let counts =
        coverage_counts(&builtin::icosphere(3), &Transform::IDENTITY, cam.clip_from_world(1.0), 64, 64);
    assert!(
        counts.iter().all(|&c| c == 0 || c == 2),
        "{:?}",
        counts.iter().filter(|&&c| c == 1 || c > 2).count()
    );
    assert!(counts.iter().filter(|&&c| c == 2).count() > 1000);
}

#[test]
fn a_triangle_crossing_the_near_plane_still_draws_its_visible_part() {
    // A floor that runs from in front of the camera to far behind it.
    let floor = Mesh {
        positions: vec![
            Vec3::new(-5.0, -1.0, -10.0),
            Vec3::new(5.0, -1.0, -10.0),
            Vec3::new(0.0, -1.0, 20.0),
        ],
        normals: Some(vec![Vec3::Y; 3]),
        uvs: None,
        uvs1: None,
        colors: None,
        tangents: None,
        indices: vec![[0, 2, 1]],
    };
    let cam = Camera { eye: Vec3::ZERO, target: Vec3::new(0.0, 0.0, -1.0), ..camera() };
    let m = Material {
        ambient: Rgb::WHITE,
        diffuse: Rgb::BLACK,
        specular: Rgb::BLACK,
        shininess: 1.0,
        ..Material::default()
    };
    let o = object(
        floor,
        Transform::IDENTITY,
        m,
        ShadingModel::Phong,
        illume_lighting::Specular::Phong,
        Terms::ALL,
    );
    let sc = scene(vec![o], vec![Directional::new(Vec3::NEG_Y, Rgb::WHITE).into()], Rgb::WHITE, cam);
    let img = draw(&sc, 64, 64);
    // The bottom row looks at the floor just in front of the camera: drawn.
    for x in 28..36 {
        assert_eq!(img.get(x, 63), Rgb::WHITE, "bottom row, x = {x}");
    }
    // Above the horizon: nothing.
    assert!((0..64).all(|x| img.get(x, 10) == Rgb::BLACK));
    // The near-plane clip happens: the unclipped triangle's back corner is behind the eye.
    let counts = coverage_counts(&sc.objects[0].mesh, &Transform::IDENTITY, cam.clip_from_world(1.0), 64, 64);
    assert!(counts[63 * 64 + 32] == 1);
}
