//! Textured glTF files that the tests write themselves, whose pixels are known from the
//! formulas: a checkerboard quad head on (nearest filtering: each pixel one texel, the
//! image's top-left texel at the quad's top-left corner), and the same quad far away
//! (trilinear: a one-texel checker minified is its mean, where without mipmaps it would
//! alias).

use super::*;
use illume_scene::load;
use std::path::{Path, PathBuf};

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-textures-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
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

const A: [u8; 3] = [230, 40, 10];
const B: [u8; 3] = [20, 128, 255];
const CORNER: [u8; 3] = [0, 255, 0];

/// Texel (x, y) of an `n × n` one-texel checker, row 0 at the top; with `corner`, texel
/// (0, 0) is green.
fn texel(x: u32, y: u32, corner: bool) -> [u8; 3] {
    if corner && x == 0 && y == 0 {
        CORNER
    } else if (x + y).is_multiple_of(2) {
        A
    } else {
        B
    }
}

/// The `buffers`, `bufferViews` and `accessors` (glTF JSON, no trailing comma) of a glTF over
/// [`quad_bin`] of `len` bytes in `quad.bin`: accessors 0 positions, 1 normals, 2
/// `TEXCOORD_0`, 3 indices, and with `second_set` 4, the `TEXCOORD_1` appended at byte 140.
pub fn quad_layout(len: usize, second_set: bool) -> String {
    let (view, accessor) = if second_set {
        (
            ",\n    { \"buffer\": 0, \"byteOffset\": 140, \"byteLength\": 32 }",
            ",\n    { \"bufferView\": 4, \"componentType\": 5126, \"count\": 4, \"type\": \"VEC2\" }",
        )
    } else {
        ("", "")
    };
    format!(
        r#"  "buffers": [ {{ "byteLength": {len}, "uri": "quad.bin" }} ],
  "bufferViews": [
    {{ "buffer": 0, "byteOffset": 0, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 48, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 96, "byteLength": 32 }},
    {{ "buffer": 0, "byteOffset": 128, "byteLength": 12 }}{view}
  ],
  "accessors": [
    {{ "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0] }},
    {{ "bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3" }},
    {{ "bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2" }},
    {{ "bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR" }}{accessor}
  ]"#
    )
}

/// The buffer of the test quads: a 2×2 quad in z = 0 facing +z, positions (48 bytes),
/// normals (48), glTF texture coordinates (32: v down, (0, 0) at the top-left corner
/// (−1, 1)) and 16-bit indices (12).
pub fn quad_bin() -> Vec<u8> {
    let mut bin = Vec::new();
    let corners = [
        ([-1.0f32, -1.0], [0.0f32, 1.0]),
        ([1.0, -1.0], [1.0, 1.0]),
        ([1.0, 1.0], [1.0, 0.0]),
        ([-1.0, 1.0], [0.0, 0.0]),
    ];
    for (p, _) in corners {
        for c in [p[0], p[1], 0.0] {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    for _ in corners {
        for c in [0.0f32, 0.0, 1.0] {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    for (_, uv) in corners {
        for c in uv {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in [0u16, 1, 2, 0, 2, 3] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    bin
}

/// Writes `quad.gltf`, `quad.bin` and `checker.png` into `dir`: a 2×2 quad in z = 0 facing
/// +z, glTF texture coordinates (0, 0) at its top-left corner (−1, 1) and (1, 1) at its
/// bottom-right, white base colour, metallic 0, roughness 1, the `n × n` checker with
/// `sampler` (JSON), and a directional light of π lux along −z (S = 1).
fn write_quad(dir: &Path, n: u32, corner: bool, sampler: &str) {
    write_quad_with(dir, n, corner, sampler, r#"{ "index": 0 }"#);
}

/// [`write_quad`] with the base colour's texture info `info` (JSON).
fn write_quad_with(dir: &Path, n: u32, corner: bool, sampler: &str, info: &str) {
    let img = image::RgbImage::from_fn(n, n, |x, y| image::Rgb(texel(x, y, corner)));
    img.save(dir.join("checker.png")).unwrap();
    let bin = quad_bin();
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
  "materials": [ {{ "pbrMetallicRoughness": {{ "baseColorTexture": {info}, "metallicFactor": 0, "roughnessFactor": 1 }} }} ],
  "textures": [ {{ "source": 0, "sampler": 0 }} ],
  "samplers": [ {sampler} ],
  "images": [ {{ "uri": "checker.png" }} ],
{layout}
}}"#,
        layout = quad_layout(bin.len(), false)
    );
    std::fs::write(dir.join("quad.gltf"), gltf).unwrap();
}

/// The quad's colour for a base-colour texel `t` (linear): M_a = M_d = t, M_s = 0.04, p = 0,
/// S = 1 head on and S_ambient = 0.1 (a glTF with lights): `0.1·t + t + 0.04`.
fn expected(t: Rgb) -> Rgb {
    t * 0.1 + t + Rgb::splat(0.04)
}

fn rgb(c: [u8; 3]) -> Rgb {
    Rgb::new(linear(c[0]), linear(c[1]), linear(c[2]))
}

fn render_quad(dir: &Path, distance: f32, shading: ShadingModel, size: u32) -> (Image, Camera) {
    let mut scene = load::scene_of(load::load_file(&dir.join("quad.gltf")).unwrap());
    assert!(scene.objects[0].maps.base_color.is_some(), "the texture is read");
    scene.objects[0].shading = shading;
    let cam = Camera { eye: Vec3::new(0.0, 0.0, distance), fov_y_deg: 40.0, ..Camera::default() };
    scene.camera = Some(cam);
    (draw(&scene, size, size), cam)
}

#[test]
fn a_checkerboard_quad_shows_each_texel_where_the_formulas_put_it() {
    let dir = tempdir("nearest");
    let n = 4;
    write_quad(&dir, n, true, r#"{ "magFilter": 9728, "minFilter": 9728 }"#);
    let (w, h) = (64, 64);
    let (img, cam) = render_quad(&dir, 3.0, ShadingModel::Phong, w);
    let mut seen = [0; 3];
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            let q = o + d * (-o.z / d.z);
            // glTF texture coordinates of the hit, in texels.
            let (s, t) = ((q.x + 1.0) / 2.0 * n as f32, (1.0 - q.y) / 2.0 * n as f32);
            let near_edge = |c: f32| (c - c.round()).abs() < 0.05;
            if !(0.0..n as f32).contains(&s) || !(0.0..n as f32).contains(&t) || near_edge(s) || near_edge(t)
            {
                continue;
            }
            let c = texel(s as u32, t as u32, true);
            let want = expected(rgb(c));
            let got = img.get(x, y);
            assert!(diff(got, want) < 1e-4, "({x}, {y}) texel ({s}, {t}): {got:?} vs {want:?}");
            seen[if c == CORNER {
                2
            } else if c == A {
                0
            } else {
                1
            }] += 1;
        }
    }
    assert!(seen.iter().all(|&k| k > 20), "each colour seen on many pixels: {seen:?}");
}

#[test]
fn a_minified_checker_is_its_mean_with_mipmaps_and_aliases_without() {
    let dir = tempdir("trilinear");
    let n = 64;
    let mean = (rgb(A) + rgb(B)) * 0.5;
    // The default sampler (trilinear): 64 texels over about 18 pixels (the quad at distance 10), λ > 1 everywhere,
    // and from level 1 on every texel is the mean of two A and two B.
    write_quad(&dir, n, false, "{}");
    let (img, _) = render_quad(&dir, 10.0, ShadingModel::Phong, 64);
    let covered: Vec<Rgb> = img.pixels.iter().copied().filter(|c| c.max_channel() > 0.0).collect();
    assert!(covered.len() > 200, "{} pixels", covered.len());
    for c in &covered {
        assert!(diff(*c, expected(mean)) < 1e-4, "{c:?} vs the mean {:?}", expected(mean));
    }
    // Without mipmaps (minFilter NEAREST) each pixel is one texel: A or B, never the mean.
    write_quad(&dir, n, false, r#"{ "magFilter": 9728, "minFilter": 9728 }"#);
    let (img, _) = render_quad(&dir, 10.0, ShadingModel::Phong, 64);
    for c in img.pixels.iter().filter(|c| c.max_channel() > 0.0) {
        let one = diff(*c, expected(rgb(A))).min(diff(*c, expected(rgb(B))));
        assert!(one < 1e-4, "{c:?} is one texel");
    }
}

#[test]
fn flat_and_gouraud_sample_at_the_centroid_and_the_vertices() {
    // A one-colour texture (every texel A): each model shows A's colour on the whole quad,
    // sampled wherever it evaluates the model.
    let dir = tempdir("plain");
    let img = image::RgbImage::from_pixel(2, 2, image::Rgb(A));
    write_quad(&dir, 2, false, "{}");
    img.save(dir.join("checker.png")).unwrap();
    for shading in ShadingModel::ALL {
        let (out, _) = render_quad(&dir, 3.0, shading, 32);
        let c = out.get(16, 16);
        assert!(diff(c, expected(rgb(A))) < 1e-4, "{shading:?}: {c:?}");
    }
}

#[test]
fn an_obj_with_a_clamped_map_kd_is_the_bilinear_blend_of_its_two_texels() {
    // A 2×1 image, A on the left and B on the right, on a head-on quad whose OBJ texture
    // coordinates run from (0, 0) at (−1, −1) to (1, 1) at (1, 1); `-clamp on`. Bilinear:
    // x = u·2 − ½, A where x ≤ 0, B where x ≥ 1, `A + (B − A)·x` between.
    let dir = tempdir("obj");
    let img = image::RgbImage::from_fn(2, 1, |x, _| image::Rgb(if x == 0 { A } else { B }));
    img.save(dir.join("two.png")).unwrap();
    std::fs::write(
        dir.join("quad.mtl"),
        "newmtl tex\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nmap_Kd -clamp on two.png\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("quad.obj"),
        "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n\
         usemtl tex\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n",
    )
    .unwrap();
    let imported = load::load_file(&dir.join("quad.obj")).unwrap();
    assert!(imported.objects[0].maps.base_color.is_some(), "map_Kd is read");
    let cam = Camera { eye: Vec3::new(0.0, 0.0, 3.0), fov_y_deg: 40.0, ..Camera::default() };
    let light = illume_lighting::Directional::new(Vec3::NEG_Z, Rgb::WHITE).into();
    let sc = scene(imported.objects, vec![light], Rgb::splat(0.1), cam);
    let (w, h) = (64, 64);
    let img = draw(&sc, w, h);
    let (a, b) = (rgb(A), rgb(B));
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            let q = o + d * (-o.z / d.z);
            if q.x.abs() > 0.98 || q.y.abs() > 0.98 {
                continue;
            }
            let f = ((q.x + 1.0) / 2.0 * 2.0 - 0.5).clamp(0.0, 1.0);
            let t = a + (b - a) * f;
            // M_a = M_d = t, M_s = 0: 0.1·t + t.
            let want = t * 1.1;
            let got = img.get(x, y);
            assert!(diff(got, want) < 2e-3, "({x}, {y}) at {q:?}: {got:?} vs {want:?}");
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked}");
    // A map that cannot be read leaves the object untextured, and the file loads.
    std::fs::write(dir.join("quad.mtl"), "newmtl tex\nKd 1 1 1\nmap_Kd missing.png\n").unwrap();
    let imported = load::load_file(&dir.join("quad.obj")).unwrap();
    assert!(imported.objects[0].maps.base_color.is_none());
}

#[test]
fn the_base_colour_aov_is_the_texel_unlit() {
    use illume_raster::aov::{render_aov, Aov};
    let dir = tempdir("aov");
    let n = 4;
    write_quad(&dir, n, true, r#"{ "magFilter": 9728, "minFilter": 9728 }"#);
    let mut scene = load::scene_of(load::load_file(&dir.join("quad.gltf")).unwrap());
    let cam = Camera { eye: Vec3::new(0.0, 0.0, 3.0), fov_y_deg: 40.0, ..Camera::default() };
    scene.camera = Some(cam);
    let (w, h) = (48, 48);
    let settings =
        RenderSettings { width: w, height: h, samples: 1, background: Rgb::BLACK, cull_back_faces: false };
    let img = render_aov(&scene, &settings, Aov::BaseColor, None).unwrap();
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            let q = o + d * (-o.z / d.z);
            let (s, t) = ((q.x + 1.0) / 2.0 * n as f32, (1.0 - q.y) / 2.0 * n as f32);
            let near_edge = |c: f32| (c - c.round()).abs() < 0.05;
            if !(0.0..n as f32).contains(&s) || !(0.0..n as f32).contains(&t) || near_edge(s) || near_edge(t)
            {
                continue;
            }
            let want = rgb(texel(s as u32, t as u32, true));
            assert!(diff(img.get(x, y), want) < 1e-5, "({x}, {y}): {:?} vs {want:?}", img.get(x, y));
            checked += 1;
        }
    }
    assert!(checked > 500, "{checked}");
}

#[test]
fn a_texture_transform_moves_the_texture_as_the_extension_says() {
    // offset (0.5, 0), scale (0.5, 1): u' = 0.5·u + 0.5, v' = v: the quad shows the right
    // half of the checker, columns 2 and 3, stretched over its width.
    let dir = tempdir("transform");
    let n = 4;
    let info = r#"{ "index": 0, "extensions": { "KHR_texture_transform": { "offset": [0.5, 0], "scale": [0.5, 1] } } }"#;
    write_quad_with(&dir, n, true, r#"{ "magFilter": 9728, "minFilter": 9728 }"#, info);
    let (img, cam) = render_quad(&dir, 3.0, ShadingModel::Phong, 64);
    let (w, h) = (64, 64);
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            let q = o + d * (-o.z / d.z);
            let (u, v) = ((q.x + 1.0) / 2.0, (1.0 - q.y) / 2.0);
            let (s, t) = ((0.5 * u + 0.5) * n as f32, v * n as f32);
            let near_edge = |c: f32| (c - c.round()).abs() < 0.05;
            if !(0.0..1.0).contains(&u) || !(0.0..1.0).contains(&v) || near_edge(s) || near_edge(t) {
                continue;
            }
            let want = expected(rgb(texel(s as u32, t as u32, true)));
            let got = img.get(x, y);
            assert!(diff(got, want) < 1e-4, "({x}, {y}) texel ({s}, {t}): {got:?} vs {want:?}");
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked}");
}

/// glTF `TEXCOORD_1` of the test quads, appended to [`quad_bin`] at byte 140 (32 bytes):
/// TEXCOORD_0 mirrored in u, `(1 − s, t)`, so that the two sets differ everywhere off the
/// quad's vertical midline, at the vertices and at the triangles' centroids.
fn second_set(s: f32, t: f32) -> (f32, f32) {
    (1.0 - s, t)
}

/// Writes `two.gltf` (with `quad.bin` extended by TEXCOORD_1, and `checker.png`, the `n × n`
/// one-texel checker with its green corner, nearest filtering) into `dir`: the quad of
/// [`write_quad`] whose base colour reads the checker as `base` says (a texture info,
/// JSON; `None`: no base-colour texture), and
/// whose emissive texture (factor 1) reads the checker on TEXCOORD_1 through
/// `emissive_transform` (a `KHR_texture_transform` object, JSON); `extra` is added to the
/// material (JSON members, with a leading comma) and `attributes` to the primitive's.
fn write_two_sets(
    dir: &Path,
    n: u32,
    base: Option<&str>,
    emissive_transform: &str,
    extra: &str,
    attributes: &str,
) {
    let img = image::RgbImage::from_fn(n, n, |x, y| image::Rgb(texel(x, y, true)));
    img.save(dir.join("checker.png")).unwrap();
    let mut bin = quad_bin();
    for (s, t) in [(0.0f32, 1.0f32), (1.0, 1.0), (1.0, 0.0), (0.0, 0.0)] {
        let (s1, t1) = second_set(s, t);
        bin.extend_from_slice(&s1.to_le_bytes());
        bin.extend_from_slice(&t1.to_le_bytes());
    }
    std::fs::write(dir.join("quad.bin"), &bin).unwrap();
    let pi = std::f32::consts::PI;
    let base = base.map_or(String::new(), |info| format!(r#""baseColorTexture": {info},"#));
    let gltf = format!(
        r#"{{
  "asset": {{ "version": "2.0" }},
  "extensionsUsed": ["KHR_lights_punctual", "KHR_texture_transform"],
  "extensions": {{ "KHR_lights_punctual": {{ "lights": [ {{ "type": "directional", "intensity": {pi} }} ] }} }},
  "scene": 0,
  "scenes": [ {{ "nodes": [0, 1] }} ],
  "nodes": [ {{ "mesh": 0 }}, {{ "extensions": {{ "KHR_lights_punctual": {{ "light": 0 }} }} }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "TEXCOORD_1": 4 {attributes} }}, "indices": 3, "material": 0 }} ] }} ],
  "materials": [ {{
    "pbrMetallicRoughness": {{ {base} "metallicFactor": 0, "roughnessFactor": 1 }},
    "emissiveFactor": [1, 1, 1],
    "emissiveTexture": {{ "index": 0, "texCoord": 1, "extensions": {{ "KHR_texture_transform": {emissive_transform} }} }}
    {extra}
  }} ],
  "textures": [ {{ "source": 0, "sampler": 0 }} ],
  "samplers": [ {{ "magFilter": 9728, "minFilter": 9728 }} ],
  "images": [ {{ "uri": "checker.png" }} ],
{layout}
}}"#,
        layout = quad_layout(bin.len(), true)
    );
    std::fs::write(dir.join("two.gltf"), gltf).unwrap();
}

/// The texel of the `n × n` checker (with its corner) that glTF coordinates `(s, t)` (v
/// down) read with nearest filtering and repeat, or `None` within 0.05 texel of an edge.
fn texel_at(s: f32, t: f32, n: u32) -> Option<[u8; 3]> {
    let (x, y) = (s * n as f32, t * n as f32);
    let near_edge = |c: f32| (c - c.round()).abs() < 0.05;
    if near_edge(x) || near_edge(y) {
        return None;
    }
    let wrap = |c: f32| (c.floor() as i64).rem_euclid(n as i64) as u32;
    Some(texel(wrap(x), wrap(y), true))
}

#[test]
fn the_emissive_texture_reads_its_own_set_through_its_own_transform_per_pixel() {
    // Base colour on TEXCOORD_0 as it is; emission on TEXCOORD_1 through offset (0.2, −0.1),
    // rotation 0.4 and scale (1.5, 0.75): u' = 1.5·cos r·s + 0.75·sin r·t + 0.2,
    // v' = −1.5·sin r·s + 0.75·cos r·t − 0.1 (the extension's T·R·S, glTF coordinates).
    let dir = tempdir("two-sets");
    let n = 4;
    let (offset, rotation, scale) = ([0.2f32, -0.1], 0.4f32, [1.5f32, 0.75]);
    let transform = format!(
        r#"{{ "offset": [{}, {}], "rotation": {rotation}, "scale": [{}, {}] }}"#,
        offset[0], offset[1], scale[0], scale[1]
    );
    write_two_sets(&dir, n, Some(r#"{ "index": 0 }"#), &transform, "", "");
    let imported = load::load_file(&dir.join("two.gltf")).unwrap();
    assert!(imported.warnings.is_empty(), "{:?}", imported.warnings);
    let mut scene = load::scene_of(imported);
    let o = &scene.objects[0];
    assert!(o.mesh.uvs1.is_some(), "the mesh keeps TEXCOORD_1");
    assert_eq!(o.maps.coords.emissive.set(), 1);
    assert!(o.maps.coords.base_color.is_identity() && o.maps.coords.base_color.set() == 0);
    let cam = Camera { eye: Vec3::new(0.0, 0.0, 3.0), fov_y_deg: 40.0, ..Camera::default() };
    scene.camera = Some(cam);
    let (w, h) = (64, 64);
    let img = draw(&scene, w, h);
    let (sin, cos) = rotation.sin_cos();
    let mut checked = 0;
    let mut differ = 0;
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            let q = o + d * (-o.z / d.z);
            // TEXCOORD_0 of the hit (glTF, v down), and TEXCOORD_1 through the transform.
            let (s, t) = ((q.x + 1.0) / 2.0, (1.0 - q.y) / 2.0);
            if !(0.0..1.0).contains(&s) || !(0.0..1.0).contains(&t) {
                continue;
            }
            let (s1, t1) = second_set(s, t);
            let u = scale[0] * cos * s1 + scale[1] * sin * t1 + offset[0];
            let v = -scale[0] * sin * s1 + scale[1] * cos * t1 + offset[1];
            let (Some(base), Some(emitted)) = (texel_at(s, t, n), texel_at(u, v, n)) else { continue };
            // M_a = M_d = t, M_s = 0.04, n·l = 1, S_ambient = 0.1, plus the emission.
            let want = expected(rgb(base)) + rgb(emitted);
            let got = img.get(x, y);
            assert!(diff(got, want) < 1e-4, "({x}, {y}) at ({s}, {t}) / ({u}, {v}): {got:?} vs {want:?}");
            checked += 1;
            // Where TEXCOORD_0 untransformed would read another texel: the test can tell.
            if texel_at(s, t, n) != Some(emitted) {
                differ += 1;
            }
        }
    }
    assert!(checked > 1000 && differ > 500, "{checked} checked, {differ} telling");
}

#[test]
fn gouraud_and_flat_read_the_second_set_at_the_vertices_and_the_centroid() {
    // A 2×2 checker emitted on TEXCOORD_1 through offset (0.25, 0.25) and scale 0.5: each
    // corner's (s, t) in {0, 1} lands at a texel's centre, (0.5·s + 0.25)·2. No base
    // texture: white, m = 0, r = 1, so every vertex is lit 0.1 + 1 + 0.04 (p = 0).
    let dir = tempdir("two-sets-vertex");
    let n = 2;
    write_two_sets(&dir, n, None, r#"{ "offset": [0.25, 0.25], "scale": [0.5, 0.5] }"#, "", "");
    let through = |s: f32, t: f32| {
        let (s1, t1) = second_set(s, t);
        rgb(texel_at(0.5 * s1 + 0.25, 0.5 * t1 + 0.25, n).expect("a texel centre"))
    };
    // The quad's corners (x, y) with their TEXCOORD_0 (glTF), in the buffer's order, and
    // its triangles.
    let corners = [
        (-1.0f32, -1.0f32, 0.0f32, 1.0f32),
        (1.0, -1.0, 1.0, 1.0),
        (1.0, 1.0, 1.0, 0.0),
        (-1.0, 1.0, 0.0, 0.0),
    ];
    let triangles = [[0usize, 1, 2], [0, 2, 3]];
    let lit = Rgb::splat(0.1 + 1.0 + 0.04);
    for shading in [ShadingModel::Gouraud, ShadingModel::Flat] {
        let mut scene = load::scene_of(load::load_file(&dir.join("two.gltf")).unwrap());
        scene.objects[0].shading = shading;
        let cam = Camera { eye: Vec3::new(0.0, 0.0, 3.0), fov_y_deg: 40.0, ..Camera::default() };
        scene.camera = Some(cam);
        let (w, h) = (64, 64);
        let img = draw(&scene, w, h);
        let mut checked = 0;
        for y in 0..h {
            for x in 0..w {
                let (o, d) = pixel_ray(&cam, w, h, x, y);
                let q = o + d * (-o.z / d.z);
                if q.x.abs() > 0.97 || q.y.abs() > 0.97 || (q.x - q.y).abs() < 0.05 {
                    continue;
                }
                // Triangle 0 lies below the diagonal y = x.
                let tri = triangles[usize::from(q.y > q.x)].map(|i| corners[i]);
                let want = match shading {
                    // Barycentric blend of the corners' colours (head on: affine).
                    ShadingModel::Gouraud => {
                        let [a, b, c] = tri.map(|(x, y, _, _)| glam::Vec2::new(x, y));
                        let p = glam::Vec2::new(q.x, q.y);
                        let area = (b - a).perp_dot(c - a);
                        let wb = (p - a).perp_dot(c - a) / area;
                        let wc = (b - a).perp_dot(p - a) / area;
                        let wa = 1.0 - wb - wc;
                        let e = tri.map(|(_, _, s, t)| through(s, t));
                        lit + e[0] * wa + e[1] * wb + e[2] * wc
                    }
                    // The centroid's mean TEXCOORD_1, through the transform.
                    _ => {
                        let s = tri.iter().map(|c| c.2).sum::<f32>() / 3.0;
                        let t = tri.iter().map(|c| c.3).sum::<f32>() / 3.0;
                        lit + through(s, t)
                    }
                };
                let got = img.get(x, y);
                assert!(diff(got, want) < 2e-3, "{shading:?} ({x}, {y}) at {q:?}: {got:?} vs {want:?}");
                checked += 1;
            }
        }
        assert!(checked > 1000, "{shading:?}: {checked}");
    }
}

#[test]
fn textures_that_share_a_set_and_transform_are_baked_and_a_third_set_is_named() {
    let dir = tempdir("two-sets-baked");
    // Base colour and emission both on TEXCOORD_1 with the same transform: baked into the
    // mesh's one set, every slot untransformed.
    let transform = r#"{ "offset": [0.5, 0], "scale": [0.5, 1] }"#;
    let base = format!(
        r#"{{ "index": 0, "texCoord": 1, "extensions": {{ "KHR_texture_transform": {transform} }} }}"#
    );
    write_two_sets(&dir, 4, Some(&base), transform, "", "");
    let imported = load::load_file(&dir.join("two.gltf")).unwrap();
    assert!(imported.warnings.is_empty(), "{:?}", imported.warnings);
    let o = &imported.objects[0];
    assert!(o.mesh.uvs1.is_none(), "one set kept");
    assert_eq!(o.maps.coords, illume_lighting::texture::Coords::default());
    // Corner (1, −1): TEXCOORD_1 (0, 1) through u' = 0.5·u + 0.5, v' = v: (0.5, 1), and
    // in illume's v up (0.5, 0).
    let uvs = o.mesh.uvs.as_ref().unwrap();
    assert_eq!(uvs[1], glam::Vec2::new(0.5, 0.0));
    // An occlusion texture on a third set reads the first, and the one warning says so.
    let extra = r#", "occlusionTexture": { "index": 0, "texCoord": 2 }"#;
    write_two_sets(&dir, 4, Some(r#"{ "index": 0 }"#), transform, extra, r#", "TEXCOORD_2": 2"#);
    let imported = load::load_file(&dir.join("two.gltf")).unwrap();
    assert_eq!(imported.warnings.len(), 1, "{:?}", imported.warnings);
    let warning = imported.warnings[0].to_string();
    assert!(
        warning.contains("occlusion texture's TEXCOORD_2 (a third set; it reads TEXCOORD_0)"),
        "{warning}"
    );
    assert_eq!(imported.objects[0].maps.coords.occlusion.set(), 0);
}

#[test]
fn normal_and_occlusion_textures_read_their_own_transform_and_set_and_tangents_follow_it() {
    // The normal map reads TEXCOORD_1 by its transform's own `texCoord` (overriding the
    // texture's 0), rotated by 0.5; the occlusion TEXCOORD_1 with offset and scale; the
    // emission TEXCOORD_1 untransformed. One glTF set, three transforms: the mesh keeps
    // TEXCOORD_1 as its set 0, and each slot its own transform.
    let dir = tempdir("two-sets-json");
    let extra = r#", "normalTexture": { "index": 0, "extensions": { "KHR_texture_transform": { "texCoord": 1, "rotation": 0.5 } } },
        "occlusionTexture": { "index": 0, "texCoord": 1, "extensions": { "KHR_texture_transform": { "offset": [0.1, 0.2], "scale": [2, 3] } } }"#;
    write_two_sets(&dir, 4, None, "{}", extra, "");
    let imported = load::load_file(&dir.join("two.gltf")).unwrap();
    assert!(imported.warnings.is_empty(), "{:?}", imported.warnings);
    let o = &imported.objects[0];
    use illume_lighting::texture::TexCoord;
    assert_eq!(o.maps.coords.normal, TexCoord::from_gltf(0, [0.0, 0.0], 0.5, [1.0, 1.0]));
    assert_eq!(o.maps.coords.occlusion, TexCoord::from_gltf(0, [0.1, 0.2], 0.0, [2.0, 3.0]));
    assert!(o.maps.coords.emissive.is_identity());
    assert!(o.mesh.uvs1.is_none(), "one glTF set");
    // The mesh's set is TEXCOORD_1, (1 − s, t): corner (1, −1) has (0, 1), v up (0, 0).
    assert_eq!(o.mesh.uvs.as_ref().unwrap()[1], glam::Vec2::new(0.0, 0.0));
    // MikkTSpace on that set: +u runs towards −x, so the tangents do too.
    let tangents = o.mesh.tangents.as_ref().expect("tangents generated");
    for t in tangents {
        assert!((t.truncate() + Vec3::X).length() < 1e-4, "{t:?}");
    }
}
