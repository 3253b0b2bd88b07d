//! Alpha per fragment: glTF `BLEND` with the base-colour texture's and COLOR_0's alpha, MTL
//! `map_d`, and masked materials in the other passes (shadow maps, the outline pass's
//! G-buffer). Scenes the tests build, whose pixels are known from the formulas:
//! `α·C + (1 − α)·C_bg` for a blended fragment of colour C over C_bg.

use super::*;
use glam::{Vec2, Vec4};
use illume_lighting::texture::{Filter, Maps, Mask, Sampler, Texture};
use illume_lighting::Directional;
use illume_raster::{render, RenderSettings};
use illume_scene::load;
use std::path::{Path, PathBuf};
use std::sync::Arc;

const SIZE: u32 = 64;

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-alpha-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn camera() -> Camera {
    Camera { eye: Vec3::new(0.0, 0.0, 3.0), fov_y_deg: 40.0, ..Camera::default() }
}

/// Renders one sample per pixel over the background `bg`.
fn draw_over(scene: &Scene, bg: Rgb) -> Image {
    let settings =
        RenderSettings { width: SIZE, height: SIZE, samples: 1, background: bg, cull_back_faces: false };
    render(scene, &settings).unwrap()
}

/// Calls `f(x, y, q)` for each pixel whose ray hits the plane z = 0 at `q` inside
/// |x|, |y| < `inside`.
fn each_hit(inside: f32, mut f: impl FnMut(u32, u32, Vec3)) -> usize {
    let mut n = 0;
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (o, d) = pixel_ray(&camera(), SIZE, SIZE, x, y);
            let q = o + d * (-o.z / d.z);
            if q.x.abs() < inside && q.y.abs() < inside {
                f(x, y, q);
                n += 1;
            }
        }
    }
    n
}

/// The sRGB transfer function's inverse, for one 8-bit value.
fn linear(byte: u8) -> f32 {
    let c = byte as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Texel (x, y) of the 4×4 RGBA checker: colour (200, 120, 40) everywhere, alpha 64 (≈ 0.25)
/// on even texels and 255 on odd ones, and alpha 0 at the top-left texel (0, 0).
fn checker_alpha(x: u32, y: u32) -> u8 {
    if x == 0 && y == 0 {
        0
    } else if (x + y).is_multiple_of(2) {
        64
    } else {
        255
    }
}

const COLOUR: [u8; 3] = [200, 120, 40];

/// A glTF quad (the raster tests' `quad_bin`: 2×2 in z = 0 facing +z, texture (0, 0) at
/// its top-left corner) with `alphaMode: BLEND`, base colour factor alpha `factor`, the
/// RGBA checker (nearest), white, metallic 0, roughness 1, and a directional light of
/// π lux along −z (S = 1).
fn write_blend_quad(dir: &Path, factor: f32) {
    let img = image::RgbaImage::from_fn(4, 4, |x, y| {
        image::Rgba([COLOUR[0], COLOUR[1], COLOUR[2], checker_alpha(x, y)])
    });
    img.save(dir.join("checker.png")).unwrap();
    let bin = super::textures::quad_bin();
    std::fs::write(dir.join("quad.bin"), &bin).unwrap();
    let pi = std::f32::consts::PI;
    let gltf = format!(
        r#"{{
  "asset": {{ "version": "2.0" }},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{ "KHR_lights_punctual": {{ "lights": [ {{ "type": "directional", "intensity": {pi} }} ] }} }},
  "scene": 0,
  "scenes": [ {{ "nodes": [0, 1] }} ],
  "nodes": [ {{ "mesh": 0 }}, {{ "extensions": {{ "KHR_lights_punctual": {{ "light": 0 }} }} }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 }}, "indices": 3, "material": 0 }} ] }} ],
  "materials": [ {{ "alphaMode": "BLEND", "doubleSided": true,
    "pbrMetallicRoughness": {{ "baseColorTexture": {{ "index": 0 }}, "baseColorFactor": [1, 1, 1, {factor}], "metallicFactor": 0, "roughnessFactor": 1 }} }} ],
  "textures": [ {{ "source": 0, "sampler": 0 }} ],
  "samplers": [ {{ "magFilter": 9728, "minFilter": 9728 }} ],
  "images": [ {{ "uri": "checker.png" }} ],
{layout}
}}"#,
        layout = super::textures::quad_layout(bin.len(), false)
    );
    std::fs::write(dir.join("quad.gltf"), gltf).unwrap();
}

#[test]
fn a_blended_quad_mixes_each_texel_by_its_alpha_over_the_background() {
    // Lit head on (S = 1, S_ambient = 0.1 for a glTF with lights, M_s = 0.04, p = 0): the
    // quad's colour is C = 0.1·t + t + 0.04 for the texel t, and each pixel
    // α·C + (1 − α)·C_bg with α = factor · A_t (A_t = byte / 255).
    let dir = tempdir("blend");
    let bg = Rgb::new(0.2, 0.5, 0.9);
    let t = Rgb::new(linear(COLOUR[0]), linear(COLOUR[1]), linear(COLOUR[2]));
    let c = t * 0.1 + t + Rgb::splat(0.04);
    for factor in [1.0f32, 0.6] {
        write_blend_quad(&dir, factor);
        let mut scene = load::scene_of(load::load_file(&dir.join("quad.gltf")).unwrap());
        let o = &scene.objects[0];
        assert!(o.maps.blend && o.is_transparent(), "BLEND blends per pixel, whatever the factor");
        assert_eq!(o.material.opacity, factor);
        scene.camera = Some(camera());
        let img = draw_over(&scene, bg);
        let mut seen = [0; 3];
        each_hit(1.0, |x, y, q| {
            let (s, t) = ((q.x + 1.0) / 2.0 * 4.0, (1.0 - q.y) / 2.0 * 4.0);
            let near_edge = |c: f32| (c - c.round()).abs() < 0.05;
            if near_edge(s) || near_edge(t) {
                return;
            }
            let byte = checker_alpha(s as u32, t as u32);
            let alpha = factor * (byte as f32 / 255.0);
            let want = c * alpha + bg * (1.0 - alpha);
            let got = img.get(x, y);
            if byte == 0 {
                // α = 0 leaves the background as it was, bit for bit.
                assert_eq!(got, bg, "({x}, {y}): the alpha-0 texel");
            } else {
                assert!(diff(got, want) < 1e-5, "({x}, {y}) α {alpha}: {got:?} vs {want:?}");
            }
            seen[match byte {
                0 => 0,
                64 => 1,
                _ => 2,
            }] += 1;
        });
        assert!(seen.iter().all(|&k| k > 20), "each alpha seen on many pixels: {seen:?}");
    }
}

/// A 2×2 quad in z = 0 facing +z with vertex colours: white, alpha 0 on the left (x = −1)
/// and 1 on the right, texture coordinates (0, 0) at (−1, −1).
fn vertex_alpha_quad() -> Mesh {
    let p = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    Mesh {
        positions: p.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect(),
        normals: Some(vec![Vec3::Z; 4]),
        uvs: Some(p.iter().map(|&(x, y)| Vec2::new((x + 1.0) / 2.0, (y + 1.0) / 2.0)).collect()),
        uvs1: None,
        colors: Some(p.iter().map(|&(x, _)| Vec4::new(1.0, 1.0, 1.0, (x + 1.0) / 2.0)).collect()),
        tangents: None,
        indices: vec![[0, 1, 2], [0, 2, 3]],
    }
}

#[test]
fn vertex_alpha_blends_per_pixel_per_vertex_and_per_face_as_the_shading_model_says() {
    // An ambient-only quad of colour 0.8 (S_ambient = 1): C = 0.8. Phong and Gouraud
    // interpolate the vertex alpha, linear across the head-on quad: α = (x + 1)/2 at the hit
    // (x, y). Flat takes it at each triangle's centroid: 2/3 below the diagonal y = x (corners
    // 0, 1, 1), 1/3 above it (0, 1, 0). Times the opacity 0.9.
    let bg = Rgb::new(0.1, 0.3, 0.05);
    for shading in ShadingModel::ALL {
        let mut quad = object(
            vertex_alpha_quad(),
            Transform::IDENTITY,
            Material {
                ambient: Rgb::splat(0.8),
                diffuse: Rgb::BLACK,
                specular: Rgb::BLACK,
                opacity: 0.9,
                ..Material::default()
            },
            shading,
            Specular::Phong,
            Terms::ALL,
        );
        quad.maps = Maps { blend: true, ..Maps::default() };
        let img = draw_over(&scene(vec![quad], vec![], Rgb::WHITE, camera()), bg);
        let n = each_hit(0.97, |x, y, q| {
            let alpha = match shading {
                ShadingModel::Flat if (q.x - q.y).abs() < 0.03 => return,
                ShadingModel::Flat if q.x > q.y => 2.0 / 3.0,
                ShadingModel::Flat => 1.0 / 3.0,
                _ => (q.x + 1.0) / 2.0,
            } * 0.9;
            let want = Rgb::splat(0.8) * alpha + bg * (1.0 - alpha);
            let got = img.get(x, y);
            // The hit is the pixel centre's; the interpolated alpha is within a fraction of a
            // pixel of it: 2/64 of the quad's width at most.
            let tolerance = if shading == ShadingModel::Flat { 1e-5 } else { 0.02 };
            assert!(diff(got, want) < tolerance, "{shading:?} ({x}, {y}) at {q:?}: {got:?} vs {want:?}");
        });
        assert!(n > 1000, "{n}");
    }
}

fn nearest() -> Sampler {
    Sampler { mag: Filter::Nearest, min: Filter::Nearest, mip: None, ..Sampler::default() }
}

#[test]
fn an_obj_with_map_d_blends_by_the_dissolve_texture_times_d() {
    // A 2×1 dissolve image without alpha (grey 51 ≈ 0.2 on the left, 255 on the right): its
    // first channel, read linear, times d = 0.5. The quad's colour: ambient Ka = 1 under
    // S_ambient = 1 and Kd = Ks = 0 (no light): C = 1, so a pixel is α + (1 − α)·C_bg.
    let dir = tempdir("map_d");
    let img = image::GrayImage::from_fn(2, 1, |x, _| image::Luma([if x == 0 { 51 } else { 255 }]));
    img.save(dir.join("dissolve.png")).unwrap();
    std::fs::write(
        dir.join("quad.mtl"),
        "newmtl see\nKa 1 1 1\nKd 0 0 0\nKs 0 0 0\nd 0.5\nmap_d -clamp on dissolve.png\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("quad.obj"),
        "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n\
         usemtl see\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n",
    )
    .unwrap();
    let imported = load::load_file(&dir.join("quad.obj")).unwrap();
    let o = &imported.objects[0];
    assert!(o.maps.dissolve.is_some() && o.maps.blend, "map_d is read and blends");
    let bg = Rgb::new(0.3, 0.1, 0.6);
    let sc = scene(imported.objects, vec![], Rgb::WHITE, camera());
    let img = draw_over(&sc, bg);
    // Bilinear over the two texels, clamped: x = u·2 − ½; 0.2 where x ≤ 0, 1 where x ≥ 1.
    let n = each_hit(0.98, |x, y, q| {
        let f = ((q.x + 1.0) / 2.0 * 2.0 - 0.5).clamp(0.0, 1.0);
        let alpha = 0.5 * (51.0 / 255.0 + (1.0 - 51.0 / 255.0) * f);
        let want = Rgb::WHITE * alpha + bg * (1.0 - alpha);
        let got = img.get(x, y);
        assert!(diff(got, want) < 2e-3, "({x}, {y}) at {q:?}: {got:?} vs {want:?}");
    });
    assert!(n > 1000, "{n}");
}

/// A masked square of half-size 1 at height `h` above the floor y = 0, facing up, with a
/// square hole (alpha 0) of half-size 0.5 in its middle, through a 4×4 nearest texture.
fn masked_square(h: f32, shading: ShadingModel) -> Object {
    let p = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let mesh = Mesh {
        positions: p.iter().map(|&(x, z)| Vec3::new(x, h, -z)).collect(),
        normals: Some(vec![Vec3::Y; 4]),
        uvs: Some(p.iter().map(|&(x, z)| Vec2::new((x + 1.0) / 2.0, (z + 1.0) / 2.0)).collect()),
        uvs1: None,
        colors: None,
        tangents: None,
        indices: vec![[0, 1, 2], [0, 2, 3]],
    };
    let texels = (0..16).map(|i| {
        let (x, y) = (i % 4, i / 4);
        let hole = (1..3).contains(&x) && (1..3).contains(&y);
        [1.0, 1.0, 1.0, if hole { 0.0 } else { 1.0 }]
    });
    let texture = Arc::new(Texture::new(4, 4, texels.collect(), nearest()).unwrap());
    let mut o = object(mesh, Transform::IDENTITY, Material::default(), shading, Specular::Phong, Terms::ALL);
    o.maps =
        Maps { base_color: Some(texture), mask: Some(Mask { cutoff: 0.5, alpha: 1.0 }), ..Maps::default() };
    o
}

/// Where the ray through pixel (x, y) of an orthographic `camera` meets the floor y = 0.
fn floor_hit(camera: &Camera, size: u32, x: u32, y: u32) -> Vec3 {
    let inv = camera.clip_from_world(1.0).inverse();
    let ndc = |z: f32| {
        let (nx, ny) =
            ((x as f32 + 0.5) / size as f32 * 2.0 - 1.0, 1.0 - (y as f32 + 0.5) / size as f32 * 2.0);
        inv.project_point3(Vec3::new(nx, ny, z))
    };
    let (near, far) = (ndc(-1.0), ndc(1.0));
    near + (far - near) * (near.y / (near.y - far.y))
}

#[test]
fn a_masked_square_with_a_hole_casts_a_shadow_with_a_lit_hole() {
    // A square of half-size 1 at height 2.5 with a hole of half-size 0.5 (texels 1 and 2 of
    // 4, alpha 0) under a sun along (1, −1, 0)/√2: a point (x, h, z) falls on (x + h, 0, z).
    // The shadow covers [1.5, 3.5] × [−1, 1] on the floor but for the hole's image
    // [2, 3] × [−0.5, 0.5], lit. The floor is diffuse white: lit S·n·l = cos 45°, in shadow
    // 0 (no ambient). Seen from straight above through an orthographic camera, 4 units
    // across 128 pixels: the hole's image is 32 × 32 pixels. Gouraud shading takes alpha at
    // the corners (all 1): no hole; flat at the centroids, both in the hole: no square and
    // no shadow, as the image draws them.
    let size = 128;
    let camera = Camera {
        eye: Vec3::new(2.5, 10.0, 0.0),
        target: Vec3::new(2.5, 0.0, 0.0),
        up: Vec3::NEG_Z,
        fov_y_deg: 40.0,
        orthographic: Some(4.0),
        near: 1.0,
        far: 20.0,
    };
    let sun = Light::from(Directional::new(Vec3::new(1.0, -1.0, 0.0).normalize(), Rgb::WHITE))
        .with_shadow(Some(illume_lighting::Shadow { softness: 0.0, ..Default::default() }));
    let floor_material =
        Material { ambient: Rgb::BLACK, diffuse: Rgb::WHITE, specular: Rgb::BLACK, ..Material::default() };
    for shading in ShadingModel::ALL {
        let floor = object(
            illume_scene::builtin::plane(4),
            Transform::from_trs(Vec3::new(2.0, 0.0, 0.0), Vec3::ZERO, Vec3::splat(6.0)).unwrap(),
            floor_material,
            ShadingModel::Phong,
            Specular::Phong,
            Terms::ALL,
        );
        let sc = scene(vec![masked_square(2.5, shading), floor], vec![sun], Rgb::BLACK, camera);
        let img = draw(&sc, size, size);
        let lit_value = std::f32::consts::FRAC_1_SQRT_2;
        let inside = |q: Vec3, x0: f32, x1: f32, z: f32, margin: f32| {
            q.x > x0 + margin && q.x < x1 - margin && q.z.abs() < z - margin
        };
        let (mut lit_in_shadow, mut checked) = (0, 0);
        for y in 0..size {
            for x in 0..size {
                let q = floor_hit(&camera, size, x, y);
                if !inside(q, 1.5, 3.5, 1.0, -0.05) {
                    continue;
                }
                let got = img.get(x, y);
                let lit = got.r > 0.5 * lit_value;
                if lit && inside(q, 1.5, 3.5, 1.0, 0.0) {
                    lit_in_shadow += 1;
                }
                // Away from the edges (two pixels), lit exactly where the geometry says.
                let (in_footprint, in_hole) =
                    (inside(q, 1.5, 3.5, 1.0, 0.06), inside(q, 2.0, 3.0, 0.5, -0.06));
                let (in_hole_core, outside) =
                    (inside(q, 2.0, 3.0, 0.5, 0.06), !inside(q, 1.5, 3.5, 1.0, -0.06));
                let want = match shading {
                    ShadingModel::Phong if in_hole_core || outside => Some(true),
                    ShadingModel::Phong if in_footprint && !in_hole => Some(false),
                    ShadingModel::Gouraud if in_footprint => Some(false),
                    ShadingModel::Flat => Some(true),
                    _ => None,
                };
                if let Some(want) = want {
                    assert_eq!(lit, want, "{shading:?} ({x}, {y}) at {q:?}: {got:?}");
                    if want {
                        assert!((got.r - lit_value).abs() < 1e-4, "{shading:?} ({x}, {y}): {got:?}");
                    }
                    checked += 1;
                }
            }
        }
        assert!(checked > 3000, "{shading:?}: {checked}");
        // Pixels lit inside the shadow's outline [1.5, 3.5] × [−1, 1] (64 × 64 pixels): the
        // hole's 32² = 1024 for Phong, all 4096 for flat, none for Gouraud, each within the
        // pixels along the edges (a row of 32 per unit of edge).
        let want = match shading {
            ShadingModel::Phong => 1024.0,
            ShadingModel::Gouraud => 0.0,
            ShadingModel::Flat => 4096.0,
        };
        assert!(
            (lit_in_shadow as f32 - want).abs() <= 64.0,
            "{shading:?}: {lit_in_shadow} lit, {want} by the geometry"
        );
    }
}

#[test]
fn the_outline_pass_sees_through_a_masks_holes() {
    // A cel-shaded masked square (red, z = 0.5) with a hole, in front of a larger blue square
    // (z = 0, not outlined); ambient light only. Through the hole the blue square shows, in
    // its own colour: the G-buffer (the colour pass's depth pre-pass) discards the hole as the
    // colour pass does. The hole's edge is where the red square ends over the blue one: a
    // border, outlined; the red square's own solid part is not.
    use illume_scene::{Outline, OutlineEdges};
    let green = Rgb::new(0.0, 1.0, 0.0);
    let cam = camera();
    let mut front = masked_square(0.0, ShadingModel::Phong);
    // Turned to face the camera (+z) and moved to z = 0.5.
    front.transform =
        Transform::from_trs(Vec3::new(0.0, 0.0, 0.5), Vec3::new(90.0, 0.0, 0.0), Vec3::ONE).unwrap();
    front.material = Material {
        ambient: Rgb::new(0.6, 0.0, 0.0),
        diffuse: Rgb::BLACK,
        specular: Rgb::BLACK,
        ..Material::default()
    };
    front.reflection = Reflection::Cel(illume_lighting::Toon::default());
    let mut back = object(
        vertex_alpha_quad(),
        Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::splat(2.0)).unwrap(),
        Material {
            ambient: Rgb::new(0.0, 0.0, 0.7),
            diffuse: Rgb::BLACK,
            specular: Rgb::BLACK,
            ..Material::default()
        },
        ShadingModel::Phong,
        Specular::Phong,
        Terms::ALL,
    );
    Arc::make_mut(&mut back.mesh).colors = None;
    let blue = Rgb::new(0.0, 0.0, 0.7);
    let sc = Scene {
        objects: vec![front, back],
        ambient: Rgb::WHITE,
        camera: Some(cam),
        outline: Outline { color: green, width: 2.0, crease_angle_deg: 40.0, edges: OutlineEdges::ALL },
        ..Scene::default()
    };
    let img = draw_over(&sc, Rgb::new(0.3, 0.3, 0.3));
    let pixel = |p: Vec3| {
        let ndc = cam.clip_from_world(1.0).project_point3(p);
        (((ndc.x * 0.5 + 0.5) * SIZE as f32) as u32, ((0.5 - ndc.y * 0.5) * SIZE as f32) as u32)
    };
    // The hole's middle and around it, at z = 0.5: |x|, |y| < 0.5.
    for (x, y) in [(0.0, 0.0), (0.3, 0.2), (-0.3, -0.3)] {
        let (px, py) = pixel(Vec3::new(x, y, 0.5));
        assert_eq!(img.get(px, py), blue, "through the hole at ({x}, {y})");
    }
    // The red square's solid frame, away from its edges.
    for (x, y) in [(0.75, 0.0), (-0.75, 0.3), (0.0, -0.75)] {
        let (px, py) = pixel(Vec3::new(x, y, 0.5));
        let c = img.get(px, py);
        assert!(c.r > 0.0 && c.g == 0.0 && c.b == 0.0, "the frame at ({x}, {y}): {c:?}");
    }
    // The hole's edges: outlined.
    for (x, y) in [(0.5, 0.0), (-0.5, 0.1), (0.0, 0.5)] {
        let (px, py) = pixel(Vec3::new(x, y, 0.5));
        let near = (px.saturating_sub(1)..=px + 1)
            .any(|px| (py.saturating_sub(1)..=py + 1).any(|py| img.get(px, py) == green));
        assert!(near, "an outline at the hole's edge ({x}, {y})");
    }
}
