//! Pixel values against the lecture's formulas.

use super::*;
use illume_lighting::{Directional, Point, ReflectionModel, Spot, Surface};
use illume_scene::builtin;

fn mat() -> Material {
    Material {
        ambient: Rgb::new(0.2, 0.1, 0.05),
        diffuse: Rgb::new(0.5, 0.4, 0.3),
        specular: Rgb::new(0.25, 0.25, 0.2),
        shininess: 30.0,
        ..Material::default()
    }
}

/// The built-in plane turned to face +z (towards a camera on the +z axis).
fn wall(scale: f32) -> Transform {
    Transform::from_trs(Vec3::ZERO, Vec3::new(90.0, 0.0, 0.0), Vec3::splat(scale)).unwrap()
}

fn front_camera(distance: f32) -> Camera {
    Camera {
        eye: Vec3::new(0.0, 0.0, distance),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 40.0,
        orthographic: None,
        near: 0.1,
        far: 100.0,
    }
}

#[test]
fn head_on_plane_is_ka_sa_plus_kd_s_plus_ks_s() {
    let m = mat();
    let s = Rgb::new(0.9, 0.8, 0.7);
    let sa = Rgb::new(0.3, 0.3, 0.4);
    for specular in [Specular::Phong, Specular::BlinnPhong] {
        for shading in ShadingModel::ALL {
            let o = object(builtin::plane(1), wall(2.0), m, shading, specular, Terms::ALL);
            let sc = scene(vec![o], vec![Directional::new(Vec3::NEG_Z, s).into()], sa, front_camera(3.0));
            // An odd size puts a pixel centre exactly on the axis, where v = n = l.
            let img = draw(&sc, 65, 65);
            let expect = m.ambient * sa + m.diffuse * s + m.specular * s;
            let got = img.get(32, 32);
            match shading {
                // Per pixel: exact at the centre.
                ShadingModel::Phong => {
                    assert!(diff(got, expect) < 1.0 / 255.0, "{specular:?} {got:?} {expect:?}")
                }
                // Flat evaluates at the centroid of each half of the quad, Gouraud at the
                // corners: the diffuse and ambient parts are exact, the highlight is not.
                _ => {
                    let no_spec = m.ambient * sa + m.diffuse * s;
                    assert!(
                        got.r >= no_spec.r - 1.0 / 255.0 && got.r <= expect.r + 1.0 / 255.0,
                        "{shading:?} {got:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn phong_shading_matches_the_formula_at_every_pixel() {
    // A floor under a point and a spot light, seen obliquely; each pixel is compared with
    // the lecture's formula at the point where that pixel's ray meets the floor.
    let m = mat();
    let lights: Vec<Light> = vec![
        Point::new(Vec3::new(0.5, 1.0, 0.5), Rgb::new(0.6, 0.5, 0.4)).into(),
        Spot::new(Vec3::new(-0.5, 2.0, 0.0), Vec3::NEG_Y, 30f32.to_radians(), Rgb::new(0.3, 0.4, 0.5)).into(),
    ];
    let floor = Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::splat(3.0)).unwrap();
    let cam = Camera {
        eye: Vec3::new(0.0, 2.5, 3.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 45.0,
        orthographic: None,
        near: 0.1,
        far: 50.0,
    };
    let sa = Rgb::splat(0.1);
    let o = object(builtin::plane(4), floor, m, ShadingModel::Phong, Specular::Phong, Terms::ALL);
    let sc = scene(vec![o], lights.clone(), sa, cam);
    let (w, h) = (96, 72);
    let img = draw(&sc, w, h);
    let model = PhongIllumination::default();
    let spot_axis = Vec3::NEG_Y;
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            if d.y >= 0.0 {
                continue;
            }
            let p = o + d * (-o.y / d.y);
            if p.x.abs() > 2.9 || p.z.abs() > 2.9 {
                continue;
            }
            // Pixels on the spot's edge may fall either side; the boundary test is below.
            let to_spot = (Vec3::new(-0.5, 2.0, 0.0) - p).normalize();
            let angle = to_spot.dot(-spot_axis).acos().to_degrees();
            if (angle - 30.0).abs() < 1.0 {
                continue;
            }
            let expect = model.shade(&m, &Surface::new(p, Vec3::Y, cam.eye), &lights, sa);
            let got = img.get(x, y);
            assert!(diff(got, expect) < 2e-3, "pixel ({x},{y}) at {p:?}: {got:?} vs {expect:?}");
            checked += 1;
        }
    }
    assert!(checked > 3000, "checked {checked}");
}

#[test]
fn spot_lit_region_ends_at_theta() {
    // Camera straight above a floor, spot straight down from height 1 with θ = 25°: the
    // lit disc has radius tan 25°.
    let theta = 25f32;
    let m = Material {
        ambient: Rgb::splat(0.1),
        diffuse: Rgb::splat(0.8),
        specular: Rgb::BLACK,
        shininess: 1.0,
        ..Material::default()
    };
    let floor = Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::splat(2.0)).unwrap();
    let cam = Camera {
        eye: Vec3::new(0.0, 3.0, 0.0),
        target: Vec3::ZERO,
        up: Vec3::NEG_Z,
        fov_y_deg: 30.0,
        orthographic: None,
        near: 0.1,
        far: 10.0,
    };
    let spot = Spot::new(Vec3::new(0.0, 1.0, 0.0), Vec3::NEG_Y, theta.to_radians(), Rgb::WHITE);
    let sa = Rgb::WHITE;
    for shading in [ShadingModel::Phong] {
        let o = object(builtin::plane(2), floor, m, shading, Specular::Phong, Terms::ALL);
        let sc = scene(vec![o], vec![spot.into()], sa, cam);
        let (w, h) = (121, 121);
        let img = draw(&sc, w, h);
        let ambient_only = m.ambient * sa;
        let (mut inside, mut outside) = (0, 0);
        for y in 0..h {
            for x in 0..w {
                let (o, d) = pixel_ray(&cam, w, h, x, y);
                let p = o + d * (-o.y / d.y);
                let angle = p.length().atan2(1.0).to_degrees();
                let got = img.get(x, y);
                if angle < theta - 0.3 {
                    assert!(got.r > ambient_only.r + 0.1, "({x},{y}) at {angle}° should be lit: {got:?}");
                    inside += 1;
                } else if angle > theta + 0.3 {
                    assert!(
                        diff(got, ambient_only) < 1e-6,
                        "({x},{y}) at {angle}° should be ambient only: {got:?}"
                    );
                    outside += 1;
                }
            }
        }
        assert!(inside > 1000 && outside > 1000, "{inside} {outside}");
    }
}

/// Pixel coordinates of the brightest pixel.
fn argmax(img: &Image) -> (u32, u32) {
    let mut best = (0, 0, f32::MIN);
    for y in 0..img.height {
        for x in 0..img.width {
            let v = img.get(x, y).r;
            if v > best.2 {
                best = (x, y, v);
            }
        }
    }
    (best.0, best.1)
}

#[test]
fn highlights_peak_where_the_formulas_predict() {
    let light_pos = Vec3::new(2.0, 3.0, 4.0);
    let cam = front_camera(4.0);
    let (w, h) = (160, 160);
    let m = Material {
        ambient: Rgb::BLACK,
        diffuse: Rgb::BLACK,
        specular: Rgb::WHITE,
        shininess: 200.0,
        ..Material::default()
    };
    for specular in [Specular::Phong, Specular::BlinnPhong] {
        let o = object(
            builtin::uv_sphere(256, 128),
            Transform::IDENTITY,
            m,
            ShadingModel::Phong,
            specular,
            Terms::ALL,
        );
        let sc = scene(vec![o], vec![Point::new(light_pos, Rgb::WHITE).into()], Rgb::BLACK, cam);
        let img = draw(&sc, w, h);
        // Brute force over the unit sphere's visible pixels: intersect each pixel's ray with
        // the analytic sphere and evaluate the lobe there.
        let mut best = (0, 0, f32::MIN);
        for y in 0..h {
            for x in 0..w {
                let (o, d) = pixel_ray(&cam, w, h, x, y);
                let b = o.dot(d);
                let disc = b * b - (o.length_squared() - 1.0);
                if disc < 0.0 {
                    continue;
                }
                let p = o + d * (-b - disc.sqrt());
                let n = p.normalize();
                let l = (light_pos - p).normalize();
                let v = (cam.eye - p).normalize();
                let lobe = match specular {
                    Specular::Phong => v.dot(2.0 * n.dot(l) * n - l),
                    Specular::BlinnPhong => n.dot((l + v).normalize()),
                };
                if lobe > best.2 {
                    best = (x, y, lobe);
                }
            }
        }
        let got = argmax(&img);
        let dist = ((got.0 as f32 - best.0 as f32).powi(2) + (got.1 as f32 - best.1 as f32).powi(2)).sqrt();
        assert!(dist <= 1.5, "{specular:?}: peak at {got:?}, formula says ({}, {})", best.0, best.1);
    }
}

#[test]
fn flat_shading_is_one_colour_per_triangle_from_the_centroid() {
    let tri = Mesh {
        positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -0.8, -0.5), Vec3::new(0.0, 1.0, 0.3)],
        normals: Some(vec![Vec3::X, Vec3::Y, Vec3::Z]),
        uvs: None,
        uvs1: None,
        colors: None,
        tangents: None,
        indices: vec![[0, 1, 2]],
    };
    let light = Point::new(Vec3::new(0.5, 0.5, 2.0), Rgb::WHITE);
    let m = mat();
    let sa = Rgb::splat(0.2);
    let cam = front_camera(3.0);
    let o = object(tri.clone(), Transform::IDENTITY, m, ShadingModel::Flat, Specular::Phong, Terms::ALL);
    let sc = scene(vec![o], vec![light.into()], sa, cam);
    let img = draw(&sc, 100, 100);
    let [a, b, c] = tri.triangle(0);
    let centroid = (a + b + c) / 3.0;
    let n = (b - a).cross(c - a);
    let expect =
        PhongIllumination::default().shade(&m, &Surface::new(centroid, n, cam.eye), &[light.into()], sa);
    let mut covered = 0;
    for p in &img.pixels {
        if *p != Rgb::BLACK {
            assert!(diff(*p, expect) < 1e-6, "{p:?} vs {expect:?}");
            covered += 1;
        }
    }
    assert!(covered > 1000);
}

#[test]
fn gouraud_interpolates_vertex_colours_linearly() {
    // A triangle at constant depth, so perspective-correct and screen-linear agree.
    let normals = [Vec3::new(0.6, 0.0, 0.8), Vec3::new(-0.6, 0.0, 0.8), Vec3::new(0.0, 0.6, 0.8)];
    let pos = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
    let tri = Mesh {
        positions: pos.to_vec(),
        normals: Some(normals.to_vec()),
        uvs: None,
        uvs1: None,
        colors: None,
        tangents: None,
        indices: vec![[0, 1, 2]],
    };
    let light = Directional::new(Vec3::new(-0.3, -0.2, -1.0), Rgb::WHITE);
    let m = mat();
    let sa = Rgb::splat(0.2);
    let cam = front_camera(3.0);
    let o = object(tri, Transform::IDENTITY, m, ShadingModel::Gouraud, Specular::Phong, Terms::ALL);
    let sc = scene(vec![o], vec![light.into()], sa, cam);
    let (w, h) = (90, 90);
    let img = draw(&sc, w, h);
    let model = PhongIllumination::default();
    let vc: Vec<Rgb> = (0..3)
        .map(|i| model.shade(&m, &Surface::new(pos[i], normals[i], cam.eye), &[light.into()], sa))
        .collect();
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            let p = o + d * (-o.z / d.z);
            // Barycentric coordinates of p in the triangle.
            let area = |a: Vec3, b: Vec3, c: Vec3| (b - a).cross(c - a).z;
            let total = area(pos[0], pos[1], pos[2]);
            let l = [
                area(p, pos[1], pos[2]) / total,
                area(pos[0], p, pos[2]) / total,
                area(pos[0], pos[1], p) / total,
            ];
            if l.iter().any(|&v| v < 0.02) {
                continue;
            }
            let expect = vc[0] * l[0] + vc[1] * l[1] + vc[2] * l[2];
            assert!(diff(img.get(x, y), expect) < 1e-4, "({x},{y})");
            checked += 1;
        }
    }
    assert!(checked > 1000);
}

#[test]
fn non_uniformly_scaled_sphere_has_ellipsoid_normals() {
    let s = Vec3::new(1.6, 0.7, 1.0);
    let t = Transform::from_trs(Vec3::ZERO, Vec3::ZERO, s).unwrap();
    let light = Directional::new(Vec3::new(-1.0, -1.0, -1.0), Rgb::WHITE);
    let m = Material {
        ambient: Rgb::BLACK,
        diffuse: Rgb::WHITE,
        specular: Rgb::BLACK,
        shininess: 1.0,
        ..Material::default()
    };
    let diffuse_only = Terms { ambient: false, diffuse: true, specular: false };
    let cam = front_camera(5.0);
    let o = object(builtin::uv_sphere(256, 128), t, m, ShadingModel::Phong, Specular::Phong, diffuse_only);
    let sc = scene(vec![o], vec![light.into()], Rgb::BLACK, cam);
    let (w, h) = (128, 128);
    let img = draw(&sc, w, h);
    let (mut checked, mut worst) = (0, 0.0f32);
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            // Ray against x²/a² + y²/b² + z²/c² = 1, in the unit-sphere frame.
            let (os, ds) = (o / s, d / s);
            let (qa, qb, qc) = (ds.dot(ds), 2.0 * os.dot(ds), os.dot(os) - 1.0);
            let disc = qb * qb - 4.0 * qa * qc;
            if disc < 0.0 {
                continue;
            }
            let tt = (-qb - disc.sqrt()) / (2.0 * qa);
            let p = o + d * tt;
            let n = (p / (s * s)).normalize();
            // Skip the silhouette, where the tessellated outline differs from the analytic.
            if n.dot(-d) < 0.3 {
                continue;
            }
            let expect = n.dot(Vec3::ONE.normalize()).max(0.0);
            let e = (img.get(x, y).r - expect).abs();
            worst = worst.max(e);
            checked += 1;
        }
    }
    assert!(checked > 3000);
    assert!(worst < 0.02, "worst error {worst}");
}

#[test]
fn face_turned_away_from_the_light_gets_no_specular() {
    // The wall faces the camera; the light is behind it, mirrored so that v·r would peak.
    let m = Material {
        ambient: Rgb::BLACK,
        diffuse: Rgb::BLACK,
        specular: Rgb::WHITE,
        shininess: 1.0,
        ..Material::default()
    };
    let only_spec = Terms { ambient: false, diffuse: false, specular: true };
    for specular in [Specular::Phong, Specular::BlinnPhong] {
        for shading in ShadingModel::ALL {
            let o = object(builtin::plane(4), wall(2.0), m, shading, specular, only_spec);
            let light = Point::new(Vec3::new(0.0, 0.0, -0.2), Rgb::WHITE);
            let mut settings_scene = scene(vec![o], vec![light.into()], Rgb::BLACK, front_camera(3.0));
            settings_scene.ambient = Rgb::BLACK;
            let img = draw(&settings_scene, 48, 48);
            assert!(img.pixels.iter().all(|p| *p == Rgb::BLACK), "{specular:?} {shading:?}");
        }
    }
}

#[test]
fn back_faces_are_lit_with_the_flipped_normal() {
    // The wall seen from behind, with the light also behind: two-sided lighting lights it.
    let m = Material {
        ambient: Rgb::BLACK,
        diffuse: Rgb::WHITE,
        specular: Rgb::BLACK,
        shininess: 1.0,
        ..Material::default()
    };
    let cam = Camera { eye: Vec3::new(0.0, 0.0, -3.0), ..front_camera(3.0) };
    for shading in ShadingModel::ALL {
        let o = object(builtin::plane(1), wall(2.0), m, shading, Specular::Phong, Terms::ALL);
        let sc = scene(vec![o], vec![Directional::new(Vec3::Z, Rgb::WHITE).into()], Rgb::BLACK, cam);
        let img = draw(&sc, 33, 33);
        assert!(diff(img.get(16, 16), Rgb::WHITE) < 1e-5, "{shading:?}: {:?}", img.get(16, 16));
        let culled = illume_raster::render(
            &sc,
            &RenderSettings {
                width: 33,
                height: 33,
                samples: 1,
                background: Rgb::BLACK,
                cull_back_faces: true,
            },
        )
        .unwrap();
        assert!(culled.pixels.iter().all(|p| *p == Rgb::BLACK));
    }
}

#[test]
fn mirrored_objects_keep_their_front_faces() {
    let m = Material {
        ambient: Rgb::BLACK,
        diffuse: Rgb::WHITE,
        specular: Rgb::BLACK,
        shininess: 1.0,
        ..Material::default()
    };
    let light = Directional::new(Vec3::NEG_Z, Rgb::WHITE);
    let settings =
        RenderSettings { width: 40, height: 40, samples: 1, background: Rgb::BLACK, cull_back_faces: true };
    for shading in ShadingModel::ALL {
        let mut images = vec![];
        for sx in [1.0, -1.0] {
            let t = Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::new(sx, 1.0, 1.0)).unwrap();
            let o = object(builtin::icosphere(3), t, m, shading, Specular::Phong, Terms::ALL);
            let sc = scene(vec![o], vec![light.into()], Rgb::BLACK, front_camera(4.0));
            images.push(render(&sc, &settings).unwrap());
        }
        let centre = images[1].get(20, 20);
        assert!(centre.r > 0.9, "{shading:?}: mirrored sphere is lit from the front: {centre:?}");
        // Same silhouette: a mirrored sphere is still a sphere.
        let lit = |img: &Image| img.pixels.iter().filter(|p| p.r > 0.0).count() as i32;
        assert!((lit(&images[0]) - lit(&images[1])).abs() < 40);
    }
}
