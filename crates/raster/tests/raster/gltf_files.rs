//! glTF files the tests write themselves, drawn and counted: `EXT_mesh_gpu_instancing` draws
//! every instance where the node's transform times the instance's puts it, a quantized
//! (`KHR_mesh_quantization`) mesh covers what its float twin does, and `doubleSided` false
//! culls back faces as glTF specifies.

use super::*;
use base64::Engine as _;
use illume_scene::{gltf, load};
use std::path::Path;

/// A unit square (0, 0)–(1, 1) in z = 0 facing +z, drawn by one node with the column-major
/// `matrix` and 27 instances at (3i, 3j, k), i, j, k in 0..3; `material` (JSON) is its only
/// material; a directional light along −z (a file with a light keeps its coordinates).
fn grid_file(matrix: [f32; 16], material: &str) -> String {
    grid_file_with(matrix, material, false)
}

/// [`grid_file`]; with `quantized`, the square's positions are `UNSIGNED_BYTE` integers
/// padded to 4 bytes (byteStride 4), `KHR_mesh_quantization` required.
fn grid_file_with(matrix: [f32; 16], material: &str, quantized: bool) -> String {
    let mut bin: Vec<u8> = Vec::new();
    let mut push = |v: &[f32]| v.iter().for_each(|x| bin.extend_from_slice(&x.to_le_bytes()));
    push(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0]);
    push(&[0.0, 0.0, 1.0].repeat(4));
    let grid: Vec<f32> =
        (0..27).flat_map(|n| [3.0 * (n % 3) as f32, 3.0 * (n / 3 % 3) as f32, (n / 9) as f32]).collect();
    push(&grid);
    for i in [0u16, 1, 2, 0, 2, 3] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    // At 432: the quantized positions.
    bin.extend_from_slice(&[0, 0, 0, 0xEE, 1, 0, 0, 0xEE, 1, 1, 0, 0xEE, 0, 1, 0, 0xEE]);
    let (position_view, position_type, required) = if quantized {
        (4, 5121, r#""extensionsRequired": ["KHR_mesh_quantization"], "#)
    } else {
        (0, 5126, "")
    };
    let data = base64::engine::general_purpose::STANDARD.encode(&bin);
    format!(
        r#"{{ "asset": {{ "version": "2.0" }}, {required}
  "extensionsUsed": ["EXT_mesh_gpu_instancing", "KHR_lights_punctual", "KHR_mesh_quantization"],
  "extensions": {{ "KHR_lights_punctual": {{ "lights": [ {{ "type": "directional", "intensity": 1 }} ] }} }},
  "scene": 0, "scenes": [ {{ "nodes": [0, 1] }} ],
  "nodes": [ {{ "mesh": 0, "matrix": {matrix:?},
    "extensions": {{ "EXT_mesh_gpu_instancing": {{ "attributes": {{ "TRANSLATION": 2 }} }} }} }},
    {{ "extensions": {{ "KHR_lights_punctual": {{ "light": 0 }} }} }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0, "NORMAL": 1 }}, "indices": 3, "material": 0 }} ] }} ],
  "materials": [ {material} ],
  "buffers": [ {{ "byteLength": {len}, "uri": "data:application/octet-stream;base64,{data}" }} ],
  "bufferViews": [
    {{ "buffer": 0, "byteOffset": 0, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 48, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 96, "byteLength": 324 }},
    {{ "buffer": 0, "byteOffset": 420, "byteLength": 12 }},
    {{ "buffer": 0, "byteOffset": 432, "byteLength": 16, "byteStride": 4 }}
  ],
  "accessors": [
    {{ "bufferView": {position_view}, "componentType": {position_type}, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0] }},
    {{ "bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3" }},
    {{ "bufferView": 2, "componentType": 5126, "count": 27, "type": "VEC3" }},
    {{ "bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR" }}
  ] }}"#,
        len = bin.len()
    )
}

/// x' = x + 9z: the three layers k side by side, so no instance hides another.
const SHEAR: [f32; 16] = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 9.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0];

/// Pixels drawn (not the black background) in a 128 × 128 orthographic view 32 units tall
/// (4 pixels a unit: the squares' edges fall on pixel boundaries) of x in [−4, 28], y in
/// [−12, 20], from the front (+z) or from behind.
fn drawn(text: &str, from_behind: bool) -> usize {
    let mut scene = load::scene_of(gltf::parse_gltf(text.as_bytes(), Path::new("grid.gltf")).unwrap());
    let z = if from_behind { -50.0 } else { 50.0 };
    scene.camera = Some(Camera {
        eye: Vec3::new(12.0, 4.0, z),
        target: Vec3::new(12.0, 4.0, 0.0),
        orthographic: Some(32.0),
        near: 1.0,
        far: 100.0,
        ..Camera::default()
    });
    draw(&scene, 128, 128).pixels.iter().filter(|c| c.max_channel() > 0.0).count()
}

#[test]
fn twenty_seven_instances_cover_twenty_seven_squares() {
    // Each unit square is 4 × 4 pixels; the shear sets the layers apart: 27 · 16 pixels.
    let text = grid_file(SHEAR, r#"{ "doubleSided": true }"#);
    assert_eq!(drawn(&text, false), 27 * 16);
    // Without the shear the three layers coincide in the view: 9 squares.
    let identity = Mat4::IDENTITY.to_cols_array();
    assert_eq!(drawn(&grid_file(identity, r#"{ "doubleSided": true }"#), false), 9 * 16);
}

#[test]
fn a_quantized_square_covers_what_the_float_one_does() {
    // UNSIGNED_BYTE corners 0 and 1 are the float square's: 27 · 16 pixels again.
    let text = grid_file_with(SHEAR, r#"{ "doubleSided": true }"#, true);
    assert!(text.contains("5121"));
    assert_eq!(drawn(&text, false), 27 * 16);
}

#[test]
fn one_sided_materials_cull_back_faces_and_double_sided_ones_do_not() {
    let one = grid_file(SHEAR, "{}");
    let two = grid_file(SHEAR, r#"{ "doubleSided": true }"#);
    assert_eq!(drawn(&one, false), 27 * 16);
    assert_eq!(drawn(&one, true), 0, "glTF's default: back faces culled");
    assert_eq!(drawn(&two, true), 27 * 16, "doubleSided: both sides drawn");
}
