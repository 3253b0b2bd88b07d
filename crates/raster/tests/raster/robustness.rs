//! Degenerate input never puts NaN in a pixel.

use super::*;
use illume_lighting::{Point, Spot};

#[test]
fn degenerate_triangles_and_zero_normals_give_finite_pixels() {
    let mesh = Mesh {
        positions: vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::new(0.5, 0.5, 0.0),
        ],
        normals: Some(vec![Vec3::ZERO, Vec3::ZERO, Vec3::Z, Vec3::ZERO, Vec3::X]),
        uvs: None,
        uvs1: None,
        colors: None,
        tangents: None,
        // A normal triangle with zero normals at two corners, a zero-area triangle and a
        // triangle with a repeated vertex.
        indices: vec![[0, 1, 2], [3, 4, 3], [0, 1, 1], [3, 4, 2]],
    };
    // A light exactly at a surface point, and a spot at the eye.
    let lights: Vec<Light> = vec![
        Point::new(Vec3::new(0.0, 0.0, 0.0), Rgb::WHITE).into(),
        Spot::new(Vec3::new(0.0, 0.0, 3.0), Vec3::NEG_Z, 0.5, Rgb::WHITE).into(),
    ];
    let cam = Camera {
        eye: Vec3::new(0.0, 0.0, 3.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 50.0,
        orthographic: None,
        near: 0.1,
        far: 10.0,
    };
    for shading in ShadingModel::ALL {
        for specular in [Specular::Phong, Specular::BlinnPhong] {
            let m = Material { shininess: 0.0, ..Material::default() };
            let o = object(mesh.clone(), Transform::IDENTITY, m, shading, specular, Terms::ALL);
            let sc = scene(vec![o], lights.clone(), Rgb::splat(0.1), cam);
            let img = draw(&sc, 50, 50);
            assert!(img.pixels.iter().all(|p| p.is_finite()), "{shading:?} {specular:?}");
            assert!(img.pixels.iter().any(|p| *p != Rgb::BLACK));
        }
    }
}
