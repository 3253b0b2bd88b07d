//! Image tests of the rasterizer: expectations from the lecture's formulas and from the
//! rasterization rules, not from the renderer's own output.

mod alpha;
mod analytic;
mod aov;
mod assets;
mod depth;
mod determinism;
mod environment;
mod gltf_files;
mod golden;
mod maps;
mod materials;
mod npr;
mod robustness;
mod rules;
mod shadow;
mod simd;
mod textures;
mod transparency;

use glam::{Mat4, Vec3};
use illume_lighting::{Light, Material, PhongIllumination, Reflection, Rgb, Specular, Terms};
use illume_raster::{render, Image, RenderSettings};
use illume_scene::{Camera, Mesh, Object, Scene, ShadingModel, Transform};

/// An object with the given mesh, transform, material and models.
pub fn object(
    mesh: Mesh,
    transform: Transform,
    material: Material,
    shading: ShadingModel,
    specular: Specular,
    terms: Terms,
) -> Object {
    let mut o = Object::new("test", mesh, transform);
    o.material = material;
    o.shading = shading;
    o.reflection = Reflection::Phong(PhongIllumination { specular, terms });
    o
}

/// A scene of `objects` under `lights`.
pub fn scene(objects: Vec<Object>, lights: Vec<Light>, ambient: Rgb, camera: Camera) -> Scene {
    Scene { objects, lights, ambient, camera: Some(camera), ..Scene::default() }
}

/// Renders with one sample per pixel on a black background.
pub fn draw(scene: &Scene, width: u32, height: u32) -> Image {
    let settings =
        RenderSettings { width, height, samples: 1, background: Rgb::BLACK, cull_back_faces: false };
    render(scene, &settings).unwrap()
}

/// The world-space ray through the centre of pixel (x, y): origin and unit direction.
pub fn pixel_ray(camera: &Camera, width: u32, height: u32, x: u32, y: u32) -> (Vec3, Vec3) {
    let aspect = width as f32 / height as f32;
    let inv: Mat4 = camera.clip_from_world(aspect).inverse();
    let ndc_x = (x as f32 + 0.5) / width as f32 * 2.0 - 1.0;
    let ndc_y = 1.0 - (y as f32 + 0.5) / height as f32 * 2.0;
    let far = inv.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
    (camera.eye, (far - camera.eye).normalize())
}

/// The largest channel difference between two colours.
pub fn diff(a: Rgb, b: Rgb) -> f32 {
    (a - b).to_array().iter().fold(0.0f32, |m, c| m.max(c.abs()))
}
