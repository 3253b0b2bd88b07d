//! Transparency: blending `α·C + (1 − α)·C_behind`, transparent objects drawn after the
//! opaque ones, back to front, whatever the scene's order.

use super::*;
use illume_scene::builtin;

/// An ambient-only quad of colour `c` and opacity `alpha` facing +z at depth `z`: its colour
/// is exactly `M_a * S_ambient` = `c` under a white ambient light.
fn layer(c: Rgb, alpha: f32, z: f32) -> Object {
    let t = Transform::from_trs(Vec3::new(0.0, 0.0, z), Vec3::new(90.0, 0.0, 0.0), Vec3::splat(2.0)).unwrap();
    let m = Material {
        ambient: c,
        diffuse: Rgb::BLACK,
        specular: Rgb::BLACK,
        opacity: alpha,
        ..Material::default()
    };
    let terms = Terms { ambient: true, diffuse: false, specular: false };
    object(builtin::plane(2), t, m, ShadingModel::Phong, Specular::Phong, terms)
}

fn camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, 0.0, 4.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 40.0,
        orthographic: None,
        near: 0.1,
        far: 100.0,
    }
}

#[test]
fn layers_blend_back_to_front_in_any_scene_order() {
    let red = layer(Rgb::new(1.0, 0.0, 0.0), 1.0, -1.0);
    let green = layer(Rgb::new(0.0, 1.0, 0.0), 0.5, 0.0);
    let blue = layer(Rgb::new(0.0, 0.0, 1.0), 0.25, 1.0);
    // Over red: green with α = 0.5, then blue with α = 0.25 in front.
    let behind_blue = Rgb::new(0.5, 0.5, 0.0);
    let expect = Rgb::new(0.0, 0.0, 1.0) * 0.25 + behind_blue * 0.75;
    let orders = [
        vec![red.clone(), green.clone(), blue.clone()],
        vec![blue.clone(), green.clone(), red.clone()],
        vec![green.clone(), blue.clone(), red.clone()],
    ];
    let mut images = Vec::new();
    for objects in orders {
        let img = draw(&scene(objects, vec![], Rgb::WHITE, camera()), 33, 33);
        let got = img.get(16, 16);
        assert!(diff(got, expect) < 1e-5, "{got:?} vs {expect:?}");
        images.push(img);
    }
    assert!(images.iter().all(|i| i == &images[0]), "the scene's order changed the image");
}

#[test]
fn a_transparent_object_behind_an_opaque_one_is_hidden() {
    let front = layer(Rgb::new(1.0, 0.0, 0.0), 1.0, 1.0);
    let back = layer(Rgb::new(0.0, 1.0, 0.0), 0.5, 0.0);
    let img = draw(&scene(vec![back, front], vec![], Rgb::WHITE, camera()), 33, 33);
    assert!(diff(img.get(16, 16), Rgb::new(1.0, 0.0, 0.0)) < 1e-6);
}

#[test]
fn a_closed_transparent_mesh_shows_its_back_through_its_front() {
    // A cube of opacity α over a black background: the back face (drawn first) then the
    // front face, both lit with the ambient colour c: α·c + (1 − α)·α·c.
    let c = Rgb::new(0.2, 0.6, 1.0);
    let alpha = 0.4;
    let m = Material {
        ambient: c,
        diffuse: Rgb::BLACK,
        specular: Rgb::BLACK,
        opacity: alpha,
        ..Material::default()
    };
    let terms = Terms { ambient: true, diffuse: false, specular: false };
    let o = object(builtin::cube(), Transform::IDENTITY, m, ShadingModel::Flat, Specular::Phong, terms);
    let img = draw(&scene(vec![o], vec![], Rgb::WHITE, camera()), 33, 33);
    let expect = c * alpha + c * (alpha * (1.0 - alpha));
    assert!(diff(img.get(16, 16), expect) < 1e-5, "{:?} vs {expect:?}", img.get(16, 16));
}
