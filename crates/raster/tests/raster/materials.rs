//! glTF's metallic-roughness materials as the lecture's model sees them
//! (`illume_scene::gltf::metallic_roughness`, the table in docs/scene-format.md): pixel
//! values from the formulas, and a grid from smooth to rough.

use super::*;
use illume_lighting::Directional;
use illume_scene::builtin;
use illume_scene::gltf::metallic_roughness;

fn blinn(material: Material, mesh: Mesh, transform: Transform) -> Object {
    object(mesh, transform, material, ShadingModel::Phong, Specular::BlinnPhong, Terms::ALL)
}

fn front_camera(distance: f32) -> Camera {
    Camera { eye: Vec3::new(0.0, 0.0, distance), fov_y_deg: 40.0, ..Camera::default() }
}

#[test]
fn a_metallic_roughness_quad_matches_the_mapped_formula_at_every_pixel() {
    // Base (0.8, 0.5, 0.2), metallic 0.5, roughness 0.5: M_a = C, M_d = C/2,
    // M_s = 0.02 + C/2, p = 2/α² − 2 = 30 (α = 0.25), N = (p + 8)/8 = 4.75.
    let base = Rgb::new(0.8, 0.5, 0.2);
    let m = metallic_roughness(base, 0.5, 0.5);
    assert_eq!(m.shininess, 30.0);
    let (ma, md, ms) = (base, base * 0.5, Rgb::splat(0.02) + base * 0.5);
    let s = Rgb::new(1.0, 0.9, 0.8);
    let sa = Rgb::splat(0.1);
    let wall = Transform::from_trs(Vec3::ZERO, Vec3::new(90.0, 0.0, 0.0), Vec3::splat(2.0)).unwrap();
    let cam = front_camera(3.0);
    let sc = scene(
        vec![blinn(m, builtin::plane(1), wall)],
        vec![Directional::new(Vec3::NEG_Z, s).into()],
        sa,
        cam,
    );
    let (w, h) = (48, 48);
    let img = draw(&sc, w, h);
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            let q = o + d * (-o.z / d.z);
            if q.x.abs() > 0.95 || q.y.abs() > 0.95 {
                continue;
            }
            // l = n = +z; v towards the eye; h the halfway vector.
            let v = (cam.eye - q).normalize();
            let n_dot_h = (Vec3::Z + v).normalize().z;
            let expect = ma * sa + md * s + ms * s * (4.75 * n_dot_h.powf(30.0));
            let got = img.get(x, y);
            assert!(diff(got, expect) < 1e-3, "({x}, {y}): {got:?} vs {expect:?}");
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked} pixels on the quad");
}

/// The brightest pixel of a unit sphere with `m` under a light from the camera's side.
fn peak(m: Material) -> f32 {
    let cam = front_camera(4.0);
    let light = Directional::new(Vec3::new(-0.3, -0.3, -1.0), Rgb::WHITE).into();
    let sphere = builtin::uv_sphere(48, 24);
    let sc = scene(vec![blinn(m, sphere, Transform::IDENTITY)], vec![light], Rgb::BLACK, cam);
    draw(&sc, 64, 64).pixels.iter().fold(0.0f32, |a, c| a.max(c.max_channel()))
}

#[test]
fn in_a_grid_from_smooth_to_rough_the_rough_ones_are_the_dull_ones() {
    let base = Rgb::new(0.9, 0.6, 0.3);
    for metallic in [0.0, 0.5, 1.0] {
        let peaks: Vec<f32> =
            [0.3, 0.5, 0.7, 1.0].iter().map(|&r| peak(metallic_roughness(base, metallic, r))).collect();
        for pair in peaks.windows(2) {
            assert!(pair[0] > pair[1], "metallic {metallic}: peaks {peaks:?} should fall with roughness");
        }
        // The roughest is no brighter than a white Lambertian facing the light (S = 1).
        assert!(peaks[3] <= 1.0 + 1e-3, "metallic {metallic}: {peaks:?}");
    }
}
