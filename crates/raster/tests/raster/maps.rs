//! Vertex colours, metallic-roughness, normal, emission and occlusion textures and alpha
//! masks on scenes the tests build: a 2×2 quad in z = 0 facing the camera at (0, 0, 3),
//! whose pixels are known from the formulas (texture coordinates (0, 0) at (−1, −1), v up).

use super::*;
use glam::{Vec2, Vec4};
use illume_lighting::texture::{
    Filter, Maps, Mask, MetallicRoughness, NormalMap, Occlusion, Sampler, Texture, Wrap,
};
use illume_lighting::Directional;
use std::sync::Arc;

const SIZE: u32 = 64;

fn camera() -> Camera {
    Camera { eye: Vec3::new(0.0, 0.0, 3.0), fov_y_deg: 40.0, ..Camera::default() }
}

/// The quad at depth `z`, half-size `half`, with tangent +x (w = 1) where `tangents`.
fn quad(z: f32, half: f32, tangents: bool) -> Mesh {
    let p = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    Mesh {
        positions: p.iter().map(|&(x, y)| Vec3::new(x * half, y * half, z)).collect(),
        normals: Some(vec![Vec3::Z; 4]),
        uvs: Some(p.iter().map(|&(x, y)| Vec2::new((x + 1.0) / 2.0, (y + 1.0) / 2.0)).collect()),
        uvs1: None,
        colors: None,
        tangents: tangents.then(|| vec![Vec4::new(1.0, 0.0, 0.0, 1.0); 4]),
        indices: vec![[0, 1, 2], [0, 2, 3]],
    }
}

/// A diffuse-and-ambient material (no specular) of colour `c`.
fn matte(c: f32) -> Material {
    Material { ambient: Rgb::splat(c), diffuse: Rgb::splat(c), specular: Rgb::BLACK, ..Material::default() }
}

fn nearest() -> Sampler {
    Sampler { mag: Filter::Nearest, min: Filter::Nearest, mip: None, ..Sampler::default() }
}

fn texture(w: usize, h: usize, texels: Vec<[f32; 4]>) -> Arc<Texture> {
    Arc::new(Texture::new(w, h, texels, nearest()).expect("a texture"))
}

/// The scene of `objects` lit by one directional light of colour 1 towards −`to_light`,
/// ambient 0.1.
fn lit(objects: Vec<Object>, to_light: Vec3) -> Scene {
    let light = Directional::new(-to_light.normalize(), Rgb::WHITE).into();
    scene(objects, vec![light], Rgb::splat(0.1), camera())
}

/// Calls `f(x, y, q)` for each pixel whose ray hits the plane z = `z` at `q` inside
/// |x|, |y| < `inside`.
fn each_hit(z: f32, inside: f32, mut f: impl FnMut(u32, u32, Vec3)) -> usize {
    let mut n = 0;
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (o, d) = pixel_ray(&camera(), SIZE, SIZE, x, y);
            let q = o + d * ((z - o.z) / d.z);
            if q.x.abs() < inside && q.y.abs() < inside {
                f(x, y, q);
                n += 1;
            }
        }
    }
    n
}

#[test]
fn vertex_colours_multiply_the_diffuse_and_ambient_colours_where_each_model_evaluates() {
    // Left corners one colour, right corners another: head on, the colour is linear in x.
    let (left, right) = (Vec4::new(1.0, 0.2, 0.0, 1.0), Vec4::new(0.0, 0.5, 1.0, 1.0));
    let mut mesh = quad(0.0, 1.0, false);
    mesh.colors = Some(mesh.positions.iter().map(|p| if p.x < 0.0 { left } else { right }).collect());
    let rgb = |c: Vec4| Rgb::new(c.x, c.y, c.z);
    // M_a = M_d = 0.8, n·l = 1: 0.1·0.8·c + 0.8·c.
    let want = |c: Rgb| c * (0.08 + 0.8);
    for shading in ShadingModel::ALL {
        let o = object(mesh.clone(), Transform::IDENTITY, matte(0.8), shading, Specular::Phong, Terms::ALL);
        let img = draw(&lit(vec![o], Vec3::Z), SIZE, SIZE);
        let n = each_hit(0.0, 0.95, |x, y, q| {
            let c = match shading {
                // Per pixel and per vertex (the lighting is the same at every vertex): linear.
                ShadingModel::Phong | ShadingModel::Gouraud => {
                    let f = (q.x + 1.0) / 2.0;
                    rgb(left) + (rgb(right) - rgb(left)) * f
                }
                // The centroid's mean of the corners: triangle 0 has two right corners, 1 two left.
                ShadingModel::Flat => {
                    if (q.x - q.y).abs() < 0.05 {
                        return;
                    }
                    if q.x > q.y {
                        (rgb(left) + rgb(right) * 2.0) * (1.0 / 3.0)
                    } else {
                        (rgb(left) * 2.0 + rgb(right)) * (1.0 / 3.0)
                    }
                }
            };
            let got = img.get(x, y);
            assert!(diff(got, want(c)) < 2e-3, "{shading:?} ({x}, {y}) at {q:?}: {got:?} vs {:?}", want(c));
        });
        assert!(n > 1000, "{n}");
    }
}

#[test]
fn a_metallic_roughness_texture_maps_each_texel_through_the_gltf_mapping() {
    // Two texels: left (roughness 0.8, metallic 0.25), right (0.5, 1), times factors 1, 0.8.
    let mr = texture(2, 1, vec![[0.0, 0.8, 0.25, 1.0], [0.0, 0.5, 1.0, 1.0]]);
    let base = Rgb::new(0.9, 0.6, 0.3);
    let (mf, rf) = (0.8, 1.0);
    let mut o = object(
        quad(0.0, 1.0, false),
        Transform::IDENTITY,
        Material { normalized: true, ..matte(0.5) },
        ShadingModel::Phong,
        Specular::BlinnPhong,
        Terms::ALL,
    );
    o.maps = Maps {
        metallic_roughness: Some(MetallicRoughness { texture: mr, base, metallic: mf, roughness: rf }),
        ..Maps::default()
    };
    let l = Vec3::new(0.3, 0.2, 1.0).normalize();
    let img = draw(&lit(vec![o], l), SIZE, SIZE);
    let n = each_hit(0.0, 0.95, |x, y, q| {
        if q.x.abs() < 0.05 {
            return;
        }
        let (g, b) = if q.x < 0.0 { (0.8, 0.25) } else { (0.5, 1.0) };
        let (m, r): (f32, f32) = (mf * b, rf * g);
        let alpha = (r * r).max(0.01);
        let p = 2.0 / (alpha * alpha) - 2.0;
        let v = (camera().eye - q).normalize();
        let h = (l + v).normalize();
        let lobe = h.z.max(0.0).powf(p) * (p + 8.0) / 8.0;
        let m_s = Rgb::splat(0.04 * (1.0 - m)) + base * m;
        // The normalised lobe is weighted by n·l = l.z, as the diffuse term is.
        let want = base * 0.1 + base * (1.0 - m) * l.z + m_s * lobe * l.z;
        let got = img.get(x, y);
        assert!(diff(got, want) < 2e-3, "({x}, {y}) at {q:?}: {got:?} vs {want:?}");
    });
    assert!(n > 1000, "{n}");
}

/// A normal map of one texel encoding the tangent-space normal `t` ((t + 1)/2, exact in
/// floats) with scale `scale`.
fn normal_map(t: Vec3, scale: f32) -> NormalMap {
    let c = (t * 0.5 + Vec3::splat(0.5)).extend(1.0);
    NormalMap { texture: texture(1, 1, vec![c.to_array()]), scale }
}

#[test]
fn a_normal_mapped_plane_shades_like_the_analytic_tilted_normal() {
    // Tangent +x, bitangent n × t = +y: the tangent-space (0.3, −0.2, 1) with scale 1.5 is
    // the world normal normalize(0.45, −0.3, 1) (x, y scaled, then normalized).
    let t = Vec3::new(0.3, -0.2, 1.0).normalize();
    let scale = 1.5;
    let tilted = Vec3::new(t.x * scale, t.y * scale, t.z).normalize();
    let l = Vec3::new(-0.6, 0.5, 0.8).normalize();
    for shading in ShadingModel::ALL {
        let mut o = object(
            quad(0.0, 1.0, true),
            Transform::IDENTITY,
            matte(0.8),
            shading,
            Specular::Phong,
            Terms::ALL,
        );
        o.maps = Maps { normal: Some(normal_map(t, scale)), ..Maps::default() };
        let sc = lit(vec![o], l);
        let img = draw(&sc, SIZE, SIZE);
        let want = Rgb::splat(0.08 + 0.8 * tilted.dot(l).max(0.0));
        // Without the map, the flat normal's n·l.
        assert!((tilted.dot(l) - l.z).abs() > 0.1, "the tilt changes the shading");
        let n = each_hit(0.0, 0.95, |x, y, q| {
            let got = img.get(x, y);
            assert!(diff(got, want) < 1e-3, "{shading:?} ({x}, {y}) at {q:?}: {got:?} vs {want:?}");
        });
        assert!(n > 1000, "{n}");
        // The shading-normal AOV shows the tilted normal, (n + 1)/2.
        let settings = RenderSettings {
            width: SIZE,
            height: SIZE,
            samples: 1,
            background: Rgb::BLACK,
            cull_back_faces: false,
        };
        let aov =
            illume_raster::aov::render_aov(&sc, &settings, illume_raster::aov::Aov::ShadingNormal, None)
                .unwrap();
        let want = Rgb::new(tilted.x * 0.5 + 0.5, tilted.y * 0.5 + 0.5, tilted.z * 0.5 + 0.5);
        each_hit(0.0, 0.95, |x, y, _| {
            assert!(diff(aov.get(x, y), want) < 1e-4, "{shading:?} AOV ({x}, {y}): {:?}", aov.get(x, y));
        });
    }
}

#[test]
fn emission_is_added_after_lighting_and_occlusion_scales_the_ambient_term_only() {
    let e = Rgb::new(0.3, 0.1, 0.05);
    // Emission alone (no texture): 0.08 + 0.8·n·l + E.
    let mut o = object(
        quad(0.0, 1.0, false),
        Transform::IDENTITY,
        Material { emission: e, ..matte(0.8) },
        ShadingModel::Phong,
        Specular::Phong,
        Terms::ALL,
    );
    let l = Vec3::new(0.0, 0.6, 0.8);
    let plain = Rgb::splat(0.08 + 0.8 * 0.8);
    for (maps, want) in [
        (Maps::default(), plain + e),
        // An emissive texel t multiplies E.
        (
            Maps { emissive: Some(texture(1, 1, vec![[0.5, 1.0, 0.0, 1.0]])), ..Maps::default() },
            plain + e * Rgb::new(0.5, 1.0, 0.0),
        ),
        // Occlusion R = 0.25 at strength 0.8: M_a·(1 + 0.8·(0.25 − 1)) = 0.4·M_a; diffuse kept.
        (
            Maps {
                occlusion: Some(Occlusion {
                    texture: texture(1, 1, vec![[0.25, 0.9, 0.9, 1.0]]),
                    strength: 0.8,
                }),
                ..Maps::default()
            },
            Rgb::splat(0.08 * 0.4 + 0.8 * 0.8) + e,
        ),
    ] {
        o.maps = maps;
        for shading in ShadingModel::ALL {
            o.shading = shading;
            let img = draw(&lit(vec![o.clone()], l), SIZE, SIZE);
            let n = each_hit(0.0, 0.95, |x, y, _| {
                let got = img.get(x, y);
                assert!(diff(got, want) < 1e-4, "{shading:?} ({x}, {y}): {got:?} vs {want:?}");
            });
            assert!(n > 1000);
        }
    }
}

#[test]
fn a_mask_discards_below_the_cutoff_before_the_depth_write() {
    // The front quad (z = 0.5) is drawn first; its left texel's alpha is just below the
    // cutoff, its right texel's exactly at it. The back quad (z = 0, larger, colour 0.3)
    // drawn after shows through the discarded half only: had the discarded fragments
    // written depth, it would be hidden there.
    let cutoff = 0.5;
    let clamp = Sampler { wrap_u: Wrap::Clamp, wrap_v: Wrap::Clamp, ..nearest() };
    let two = |a: f32, b: f32| {
        Arc::new(Texture::new(2, 1, vec![[1.0, 1.0, 1.0, a], [1.0, 1.0, 1.0, b]], clamp).expect("a texture"))
    };
    for shading in ShadingModel::ALL {
        // Gouraud takes alpha at the vertices (u = 0: the left texel, u = 1: the right) and
        // interpolates it: with alphas 0 and 1 it reaches the cutoff at u = ½, as per pixel.
        let base = if shading == ShadingModel::Gouraud { two(0.0, 1.0) } else { two(0.49, 0.5) };
        let mut front = object(
            quad(0.5, 0.6, false),
            Transform::IDENTITY,
            matte(0.8),
            shading,
            Specular::Phong,
            Terms::ALL,
        );
        front.maps =
            Maps { base_color: Some(base), mask: Some(Mask { cutoff, alpha: 1.0 }), ..Maps::default() };
        let back = object(
            quad(0.0, 1.0, false),
            Transform::IDENTITY,
            matte(0.3),
            ShadingModel::Phong,
            Specular::Phong,
            Terms::ALL,
        );
        let img = draw(&lit(vec![front, back], Vec3::Z), SIZE, SIZE);
        let (near, far) = (Rgb::splat(0.88), Rgb::splat(0.33));
        let (mut kept, mut discarded) = (0, 0);
        each_hit(0.5, 0.55, |x, y, q| {
            // Flat: each triangle by the alpha at its centroid, u = 2/3 (kept) below the
            // diagonal, u = 1/3 above.
            let (edge, keep) =
                if shading == ShadingModel::Flat { (q.x - q.y, q.x > q.y) } else { (q.x, q.x > 0.0) };
            if edge.abs() < 0.03 {
                return;
            }
            let want = if keep { near } else { far };
            let got = img.get(x, y);
            assert!(diff(got, want) < 1e-4, "{shading:?} ({x}, {y}) at {q:?}: {got:?} vs {want:?}");
            if keep {
                kept += 1
            } else {
                discarded += 1
            }
        });
        assert!(kept > 100 && discarded > 100, "{shading:?}: {kept} kept, {discarded} discarded");
    }
}

#[test]
fn a_gltf_material_s_maps_are_read_and_its_normal_map_gets_mikktspace_tangents() {
    use illume_scene::load;
    let dir = std::env::temp_dir().join(format!("illume-maps-{}-gltf", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let one = |name: &str, c: [u8; 3]| {
        image::RgbImage::from_pixel(1, 1, image::Rgb(c)).save(dir.join(name)).unwrap()
    };
    let (normal, occlusion) = ([166u8, 100, 230], [128u8, 0, 0]);
    one("normal.png", normal);
    one("mr.png", [0, 255, 0]);
    one("ao.png", occlusion);
    let bin = crate::textures::quad_bin();
    std::fs::write(dir.join("quad.bin"), &bin).unwrap();
    let pi = std::f32::consts::PI;
    let gltf = format!(
        r#"{{
  "asset": {{ "version": "2.0" }},
  "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength"],
  "extensions": {{ "KHR_lights_punctual": {{ "lights": [ {{ "type": "directional", "intensity": {pi} }} ] }} }},
  "scene": 0,
  "scenes": [ {{ "nodes": [0, 1] }} ],
  "nodes": [ {{ "mesh": 0 }}, {{ "extensions": {{ "KHR_lights_punctual": {{ "light": 0 }} }} }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 }}, "indices": 3, "material": 0 }} ] }} ],
  "materials": [ {{
    "pbrMetallicRoughness": {{ "metallicFactor": 0, "roughnessFactor": 1, "metallicRoughnessTexture": {{ "index": 1 }} }},
    "normalTexture": {{ "index": 0, "scale": 1.0 }},
    "occlusionTexture": {{ "index": 2, "strength": 0.5 }},
    "emissiveFactor": [0.2, 0.1, 0.0],
    "extensions": {{ "KHR_materials_emissive_strength": {{ "emissiveStrength": 2.0 }} }},
    "alphaMode": "MASK", "alphaCutoff": 0.3
  }} ],
  "textures": [ {{ "source": 0 }}, {{ "source": 1 }}, {{ "source": 2 }} ],
  "images": [ {{ "uri": "normal.png" }}, {{ "uri": "mr.png" }}, {{ "uri": "ao.png" }} ],
{layout}
}}"#,
        layout = crate::textures::quad_layout(bin.len(), false)
    );
    std::fs::write(dir.join("quad.gltf"), &gltf).unwrap();
    let imported = load::load_file(&dir.join("quad.gltf")).unwrap();
    assert!(imported.warnings.is_empty(), "{:?}", imported.warnings);
    // An occlusion texture on a set the primitive does not have reads TEXCOORD_0, and the
    // one texture warning says so.
    let other_set = gltf.replace(r#""strength": 0.5 }"#, r#""strength": 0.5, "texCoord": 1 }"#);
    std::fs::write(dir.join("other-set.gltf"), other_set).unwrap();
    let warned = load::load_file(&dir.join("other-set.gltf")).unwrap().warnings;
    assert_eq!(warned.len(), 1, "{warned:?}");
    assert!(
        warned[0]
            .to_string()
            .contains("occlusion texture's TEXCOORD_1 (its primitive has none; it reads TEXCOORD_0)"),
        "{}",
        warned[0]
    );
    let mut scene = load::scene_of(imported);
    let o = &scene.objects[0];
    assert!(o.maps.metallic_roughness.is_some(), "metallicRoughnessTexture");
    assert_eq!(o.maps.normal.as_ref().map(|n| n.scale), Some(1.0));
    assert_eq!(o.maps.occlusion.as_ref().map(|n| n.strength), Some(0.5));
    assert_eq!(o.maps.mask, Some(Mask { cutoff: 0.3, alpha: 1.0 }));
    assert_eq!(o.material.emission, Rgb::new(0.4, 0.2, 0.0), "factor × strength");
    // MikkTSpace: the tangent along +u (+x), the bitangent w·(n × t) along +v (up, +y).
    let tangents = o.mesh.tangents.as_ref().expect("tangents generated");
    for t in tangents {
        assert!((t.truncate() - Vec3::X).length() < 1e-4 && t.w == 1.0, "{t:?}");
    }
    // The pixels: the map's normal (x, y, z) = 2·rgb − 1 in the frame (x, y, z), C = 1,
    // m = 0, r = 1 (p = 0: the normalised highlight is 0.04·n·l), S = 1 along −z,
    // S_ambient = 0.1 with the occlusion 1 + 0.5·(R − 1), plus the emission.
    let f = |b: u8| 2.0 * (b as f32 / 255.0) - 1.0;
    let n = Vec3::new(f(normal[0]), f(normal[1]), f(normal[2])).normalize();
    let ao = 1.0 + 0.5 * (occlusion[0] as f32 / 255.0 - 1.0);
    let want = Rgb::splat(0.1 * ao + n.z + 0.04 * n.z) + Rgb::new(0.4, 0.2, 0.0);
    scene.camera = Some(camera());
    let img = draw(&scene, SIZE, SIZE);
    let hits = each_hit(0.0, 0.95, |x, y, _| {
        let got = img.get(x, y);
        assert!(diff(got, want) < 1e-3, "({x}, {y}): {got:?} vs {want:?}");
    });
    assert!(hits > 1000);
}
