//! The environment-mapped models and the skybox, rendered: expectations from the lookup
//! directions the lecture's formulas give, not from the renderer's output.

use super::*;
use illume_lighting::environment::{CubeMap, Environment};
use illume_lighting::reflection::reflect;
use illume_lighting::RefractOptions;
use illume_scene::{builtin, Background};
use std::sync::Arc;

fn no_terms() -> PhongIllumination {
    PhongIllumination {
        terms: Terms { ambient: false, diffuse: false, specular: false },
        ..Default::default()
    }
}

/// A smooth environment, L(d) = d + 1.5 (d a unit vector), so any lookup direction can be
/// read back from the colour.
fn smooth() -> Arc<Environment> {
    Arc::new(Environment::new(CubeMap::from_fn(32, |d| Rgb::new(d.x + 1.5, d.y + 1.5, d.z + 1.5))))
}

/// Each face a constant: +X 1, −X 2, +Y 3, −Y 4, +Z 5, −Z 6.
fn faces() -> Arc<Environment> {
    let faces: [Vec<Rgb>; 6] = std::array::from_fn(|f| vec![Rgb::splat(f as f32 + 1.0); 16]);
    Arc::new(Environment::new(CubeMap::from_faces(4, faces)))
}

/// A quad at the origin facing `towards`, `material` with M_s = 1, the given model.
fn quad_facing(towards: Vec3, reflection: Reflection, shading: ShadingModel) -> Object {
    let rot = glam::Quat::from_rotation_arc(Vec3::Y, towards.normalize());
    let t = Transform::new(Mat4::from_quat(rot)).unwrap();
    let mut o = Object::new("quad", builtin::plane(1), t);
    o.material = Material { specular: Rgb::WHITE, ior: 1.0, ..Material::default() };
    o.reflection = reflection;
    o.shading = shading;
    o
}

fn env_scene(objects: Vec<Object>, env: Arc<Environment>, eye: Vec3) -> Scene {
    Scene {
        objects,
        camera: Some(Camera {
            eye,
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_deg: 30.0,
            orthographic: None,
            near: 0.1,
            far: 100.0,
        }),
        environment: Some(env),
        ..Scene::default()
    }
}

#[test]
fn a_mirror_facing_the_camera_shows_what_is_behind_the_camera() {
    for shading in ShadingModel::ALL {
        // Head on from +z: the +Z face, behind the camera.
        let o = quad_facing(Vec3::Z, Reflection::Mirror(no_terms()), shading);
        let img = draw(&env_scene(vec![o], faces(), Vec3::new(0.0, 0.0, 4.0)), 33, 33);
        assert!(diff(img.get(16, 16), Rgb::splat(5.0)) < 1e-5, "{shading:?}: {:?}", img.get(16, 16));
    }
    // From an oblique eye, the quad turned to face it: R = −V, the direction of the eye.
    let eye = Vec3::new(1.5, 1.0, 3.0);
    let o = quad_facing(eye, Reflection::Mirror(no_terms()), ShadingModel::Phong);
    let img = draw(&env_scene(vec![o], smooth(), eye), 33, 33);
    let d = eye.normalize();
    let expect = Rgb::new(d.x + 1.5, d.y + 1.5, d.z + 1.5);
    assert!(diff(img.get(16, 16), expect) < 0.01, "{:?} vs {expect:?}", img.get(16, 16));
}

#[test]
fn a_mirror_at_an_angle_reflects_about_its_normal() {
    // Eye on +z, the mirror's normal turned 20° towards +x: R = reflect(−z, n).
    let n = Vec3::new(20f32.to_radians().sin(), 0.0, 20f32.to_radians().cos());
    let o = quad_facing(n, Reflection::Mirror(no_terms()), ShadingModel::Phong);
    let eye = Vec3::new(0.0, 0.0, 4.0);
    let img = draw(&env_scene(vec![o], smooth(), eye), 33, 33);
    let r = reflect(Vec3::NEG_Z, n);
    let expect = Rgb::new(r.x + 1.5, r.y + 1.5, r.z + 1.5);
    assert!(diff(img.get(16, 16), expect) < 0.01, "{:?} vs {expect:?}", img.get(16, 16));
}

#[test]
fn refraction_with_ratio_one_shows_what_is_behind_the_object() {
    let options = RefractOptions { phong: no_terms(), fresnel: false, dispersion: 0.0 };
    let o = quad_facing(Vec3::new(0.2, 0.1, 1.0), Reflection::Refract(options), ShadingModel::Phong);
    let eye = Vec3::new(0.0, 0.0, 4.0);
    let sc = env_scene(vec![o], smooth(), eye);
    let img = draw(&sc, 33, 33);
    // Through the quad, each pixel shows the environment along its own viewing ray.
    for (x, y) in [(16, 16), (12, 20), (20, 11)] {
        let (_, d) = pixel_ray(sc.camera.as_ref().unwrap(), 33, 33, x, y);
        let expect = Rgb::new(d.x + 1.5, d.y + 1.5, d.z + 1.5);
        assert!(diff(img.get(x, y), expect) < 0.01, "({x}, {y}): {:?} vs {expect:?}", img.get(x, y));
    }
}

#[test]
fn glossy_reflection_of_a_constant_environment_is_that_constant() {
    let c = Rgb::new(0.25, 0.5, 2.0);
    let env = Arc::new(Environment::new(CubeMap::constant(16, c)));
    let mut o = Object::new("sphere", builtin::uv_sphere(24, 12), Transform::IDENTITY);
    o.material = Material { specular: Rgb::WHITE, glossiness: 0.6, ..Material::default() };
    o.reflection = Reflection::Glossy(no_terms());
    let img = draw(&env_scene(vec![o], env, Vec3::new(0.0, 0.0, 5.0)), 32, 32);
    // Every pixel the sphere covers is c; the corners are background (black).
    assert!(diff(img.get(16, 16), c) < 1e-5 && diff(img.get(10, 20), c) < 1e-5);
    assert_eq!(img.get(0, 0), Rgb::BLACK);
}

#[test]
fn the_skybox_shows_the_environment_along_each_viewing_ray() {
    let mut sc = env_scene(vec![], smooth(), Vec3::new(0.5, 0.3, 3.0));
    sc.background = Some(Background::Environment);
    let img = draw(&sc, 24, 16);
    for (x, y) in [(0, 0), (23, 15), (12, 8), (3, 12)] {
        let (_, d) = pixel_ray(sc.camera.as_ref().unwrap(), 24, 16, x, y);
        let expect = sc.environment.as_ref().unwrap().sample(d);
        assert!(diff(img.get(x, y), expect) < 1e-4, "({x}, {y}): {:?} vs {expect:?}", img.get(x, y));
    }
    // A colour background replaces the settings' colour.
    sc.background = Some(Background::Color(Rgb::new(0.1, 0.2, 0.3)));
    assert_eq!(draw(&sc, 4, 4).get(1, 2), Rgb::new(0.1, 0.2, 0.3));
}

#[test]
fn a_metallic_roughness_texture_picks_the_glossy_level_per_pixel() {
    // A glossy metal quad (base 1, metallic 1: M_s = 1; the Phong terms off) facing the camera,
    // its roughness from a 4 × 1 texture (G = 0.1, 0.4, 0.7, 1; nearest), in the smooth
    // environment. Each pixel is M_s·L_n(R) with R the view ray reflected about +z and the
    // pre-filtered level lod_for_glossiness(g), g = glossiness_from_shininess(p),
    // p = shininess_from_roughness(r) of its column's r: the library's levels, per pixel.
    use glam::Vec2;
    use illume_lighting::environment::prefilter::lod_for_glossiness;
    use illume_lighting::material::{glossiness_from_shininess, shininess_from_roughness};
    use illume_lighting::texture::{Filter, Maps, MetallicRoughness, Sampler, Texture};
    let roughness = [0.1f32, 0.4, 0.7, 1.0];
    let texels = roughness.iter().map(|&r| [0.0, r, 1.0, 1.0]).collect();
    let sampler = Sampler { mag: Filter::Nearest, min: Filter::Nearest, mip: None, ..Sampler::default() };
    let texture = Arc::new(Texture::new(4, 1, texels, sampler).unwrap());
    let p = [(-1.0f32, -1.0f32), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let mesh = Mesh {
        positions: p.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect(),
        normals: Some(vec![Vec3::Z; 4]),
        uvs: Some(p.iter().map(|&(x, y)| Vec2::new((x + 1.0) / 2.0, (y + 1.0) / 2.0)).collect()),
        uvs1: None,
        colors: None,
        tangents: None,
        indices: vec![[0, 1, 2], [0, 2, 3]],
    };
    let mut o = Object::new("quad", mesh, Transform::IDENTITY);
    o.material = Material { specular: Rgb::WHITE, ..Material::default() };
    o.reflection = Reflection::Glossy(no_terms());
    o.maps = Maps {
        metallic_roughness: Some(MetallicRoughness {
            texture,
            base: Rgb::WHITE,
            metallic: 1.0,
            roughness: 1.0,
        }),
        metal: Rgb::WHITE,
        ..Maps::default()
    };
    let env = smooth();
    let eye = Vec3::new(0.0, 0.0, 3.0);
    let sc = env_scene(vec![o], env.clone(), eye);
    let cam = sc.camera.unwrap();
    let (w, h) = (64, 64);
    let img = draw(&sc, w, h);
    let lods = roughness.map(|r| lod_for_glossiness(glossiness_from_shininess(shininess_from_roughness(r))));
    let mut seen = [0; 4];
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            let q = o + d * (-o.z / d.z);
            let column = (q.x + 1.0) / 2.0 * 4.0;
            if q.x.abs() > 0.98 || q.y.abs() > 0.98 || (column - column.round()).abs() < 0.05 {
                continue;
            }
            let i = column as usize;
            let r = reflect(-(eye - q).normalize(), Vec3::Z);
            let want = env.prefiltered().sample(r, lods[i]);
            let got = img.get(x, y);
            assert!(
                diff(got, want) < 1e-3,
                "({x}, {y}) r = {}: {got:?} vs {want:?} (lod {})",
                roughness[i],
                lods[i]
            );
            seen[i] += 1;
        }
    }
    assert!(seen.iter().all(|&n| n > 100), "{seen:?}");
    // The levels differ: the test sees the per-pixel choice, not one level for the object.
    let centre: Vec<Rgb> = lods.iter().map(|&l| env.prefiltered().sample(Vec3::Z, l)).collect();
    for i in 1..4 {
        assert!(diff(centre[i], centre[i - 1]) > 1e-3, "levels {} and {}: {centre:?}", i - 1, i);
    }
}
