//! Per-term images: the terms add up to the beauty image; the geometric AOVs against the
//! geometry they show.

use super::*;
use illume_lighting::Directional;
use illume_raster::aov::{n_dot_l_color, render_aov, Aov};
use illume_scene::builtin;

fn settings(w: u32, h: u32) -> RenderSettings {
    RenderSettings { width: w, height: h, samples: 1, background: Rgb::BLACK, cull_back_faces: false }
}

#[test]
fn ambient_plus_diffuse_plus_specular_is_the_beauty_image() {
    for shading in ShadingModel::ALL {
        for specular in [Specular::Phong, Specular::BlinnPhong] {
            let mut sc = Scene::showcase();
            for o in &mut sc.objects {
                o.shading = shading;
                o.reflection = Reflection::Phong(PhongIllumination { specular, terms: Terms::ALL });
            }
            // Blending is linear too: a see-through teapot keeps the sum exact.
            if specular == Specular::BlinnPhong {
                sc.objects[1].material.opacity = 0.6;
            }
            let st = settings(64, 48);
            let beauty = render(&sc, &st).unwrap();
            let terms =
                [Aov::Ambient, Aov::Diffuse, Aov::Specular].map(|a| render_aov(&sc, &st, a, None).unwrap());
            let mut worst = 0.0f32;
            let mut nonzero = [0usize; 3];
            for i in 0..beauty.pixels.len() {
                let sum = terms[0].pixels[i] + terms[1].pixels[i] + terms[2].pixels[i];
                worst = worst.max(diff(sum, beauty.pixels[i]));
                for (k, t) in terms.iter().enumerate() {
                    nonzero[k] += (t.pixels[i].max_channel() > 0.0) as usize;
                }
            }
            assert!(worst < 1e-4, "{shading:?} {specular:?}: terms differ from beauty by {worst}");
            assert!(nonzero.iter().all(|&n| n > 100), "{shading:?}: a term image is empty: {nonzero:?}");
        }
    }
}

#[test]
fn with_an_environment_the_four_terms_are_the_beauty_image() {
    use illume_lighting::reflection::RefractOptions;
    let phong = PhongIllumination::default();
    for teapot in [
        Reflection::Mirror(phong),
        Reflection::Glossy(phong),
        Reflection::Refract(RefractOptions { fresnel: true, ..RefractOptions::default() }),
    ] {
        let mut sc = Scene::showcase();
        sc.objects[1].reflection = teapot;
        let st = settings(48, 36);
        let beauty = render(&sc, &st).unwrap();
        let terms = [Aov::Ambient, Aov::Diffuse, Aov::Specular, Aov::Environment]
            .map(|a| render_aov(&sc, &st, a, None).unwrap());
        let mut worst = 0.0f32;
        for i in 0..beauty.pixels.len() {
            let sum = terms.iter().fold(Rgb::BLACK, |acc, t| acc + t.pixels[i]);
            worst = worst.max(diff(sum, beauty.pixels[i]));
        }
        assert!(worst < 1e-4, "{}: terms differ from beauty by {worst}", teapot.name());
        let env = &terms[3];
        assert!(env.pixels.iter().filter(|p| p.max_channel() > 0.01).count() > 100, "{}", teapot.name());
        // The floor is lit by the Phong illumination model: no environment term. Its
        // corner pixel (bottom left) shows floor only.
        assert_eq!(env.get(0, 35), Rgb::BLACK, "{}", teapot.name());
    }
}

#[test]
fn terms_the_object_does_not_sum_stay_black() {
    let mut sc = Scene::showcase();
    for o in &mut sc.objects {
        o.reflection = Reflection::Phong(PhongIllumination {
            specular: Specular::Phong,
            terms: Terms { ambient: true, diffuse: true, specular: false },
        });
    }
    let spec = render_aov(&sc, &settings(32, 24), Aov::Specular, None).unwrap();
    assert!(spec.pixels.iter().all(|p| *p == Rgb::BLACK));
}

/// A unit sphere at the origin, seen from +z at distance 4, lit from the camera's side.
fn sphere_scene(light_from: Vec3) -> Scene {
    let o = object(
        builtin::uv_sphere(96, 48),
        Transform::IDENTITY,
        Material::default(),
        ShadingModel::Phong,
        Specular::Phong,
        Terms::ALL,
    );
    let cam = Camera {
        eye: Vec3::new(0.0, 0.0, 4.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 40.0,
        orthographic: None,
        near: 0.1,
        far: 10.0,
    };
    scene(vec![o], vec![Directional::new(-light_from, Rgb::WHITE).into()], Rgb::BLACK, cam)
}

#[test]
fn normal_and_n_dot_l_match_the_sphere() {
    // Light from +x: on the sphere n·l = n_x, so n_dot_l = n_x where positive, blue where
    // negative; the normal image encodes the same n.
    let sc = sphere_scene(Vec3::X);
    let (w, h) = (65, 65);
    let normal = render_aov(&sc, &settings(w, h), Aov::Normal, None).unwrap();
    let ndl = render_aov(&sc, &settings(w, h), Aov::NDotL, None).unwrap();
    let cam = sc.camera.unwrap();
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            // Ray–unit-sphere intersection.
            let b = o.dot(d);
            let disc = b * b - (o.length_squared() - 1.0);
            if disc < 0.05 {
                continue; // miss, or too close to the silhouette for a faceted mesh
            }
            let n = o + d * (-b - disc.sqrt());
            let got_n = normal.get(x, y);
            let expect_n = Rgb::new(n.x * 0.5 + 0.5, n.y * 0.5 + 0.5, n.z * 0.5 + 0.5);
            assert!(diff(got_n, expect_n) < 0.01, "normal at ({x},{y}): {got_n:?} vs {expect_n:?}");
            assert!(diff(ndl.get(x, y), n_dot_l_color(n.x)) < 0.01, "n·l at ({x},{y})");
            checked += 1;
        }
    }
    assert!(checked > 1500, "{checked}");
    // Background: no value.
    assert_eq!(normal.get(0, 0), Rgb::BLACK);
    assert_eq!(ndl.get(0, 0), Rgb::BLACK);
}

#[test]
fn depth_is_white_nearest_and_falls_off_with_distance() {
    let sc = sphere_scene(Vec3::Z);
    let d = render_aov(&sc, &settings(65, 65), Aov::Depth, None).unwrap();
    let centre = d.get(32, 32);
    assert!(centre.r > 0.99, "{centre:?}");
    // Farther from the centre of the sphere's disc, farther from the eye.
    let row: Vec<f32> = (32..60).map(|x| d.get(x, 32).r).take_while(|&v| v > 0.0).collect();
    assert!(row.len() > 10);
    assert!(row.windows(2).all(|p| p[1] <= p[0] + 1e-6), "{row:?}");
    assert!(*row.last().unwrap() < 0.2, "the silhouette is the farthest: {row:?}");
    assert_eq!(d.get(0, 0), Rgb::BLACK);
}
