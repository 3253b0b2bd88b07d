//! What the glTF loader reads from files the tests write themselves, checked against the
//! values glTF's own formulas give: quantized attributes (`KHR_mesh_quantization`) with
//! byteStride, sparse accessors, vertex colours and tangents, instancing, default morph
//! weights, `doubleSided`, and what is said about what is not read.

use base64::Engine as _;
use glam::{Quat, Vec2, Vec3, Vec4};
use illume_scene::{gltf, Imported, InputError, Location};
use std::path::Path;

/// A glTF file under construction: one buffer (a `data:` URI), its bufferViews and accessors.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

impl Builder {
    /// A bufferView of `bytes` (4-byte aligned in the buffer), with `byteStride` if given.
    fn view(&mut self, bytes: &[u8], stride: Option<usize>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let stride = stride.map_or(String::new(), |s| format!(r#", "byteStride": {s}"#));
        self.views.push(format!(
            r#"{{ "buffer": 0, "byteOffset": {}, "byteLength": {}{stride} }}"#,
            self.bin.len(),
            bytes.len()
        ));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    /// An accessor with these JSON members (without the braces).
    fn accessor(&mut self, members: String) -> usize {
        self.accessors.push(format!("{{ {members} }}"));
        self.accessors.len() - 1
    }

    /// A float accessor of `ty` (`"VEC3"`...) over `values`, with min and max for VEC3.
    fn floats(&mut self, values: &[f32], ty: &str) -> usize {
        let n = match ty {
            "SCALAR" => 1,
            "VEC2" => 2,
            "VEC3" => 3,
            _ => 4,
        };
        let view = self.view(&le(values), None);
        let mut bounds = String::new();
        if n == 3 {
            let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
            for v in values.chunks(3) {
                for c in 0..3 {
                    lo[c] = lo[c].min(v[c]);
                    hi[c] = hi[c].max(v[c]);
                }
            }
            bounds = format!(r#", "min": {lo:?}, "max": {hi:?}"#);
        }
        self.accessor(format!(
            r#""bufferView": {view}, "componentType": 5126, "count": {}, "type": "{ty}"{bounds}"#,
            values.len() / n
        ))
    }

    /// `u16` indices.
    fn indices(&mut self, indices: &[u16]) -> usize {
        let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.view(&bytes, None);
        self.accessor(format!(
            r#""bufferView": {view}, "componentType": 5123, "count": {}, "type": "SCALAR""#,
            indices.len()
        ))
    }

    /// The whole file: `members` (JSON members: meshes, nodes, scenes...) and the buffer.
    fn finish(&self, members: &str) -> String {
        let data = base64::engine::general_purpose::STANDARD.encode(&self.bin);
        format!(
            r#"{{ "asset": {{ "version": "2.0" }}, {members},
  "buffers": [ {{ "byteLength": {}, "uri": "data:application/octet-stream;base64,{data}" }} ],
  "bufferViews": [ {} ],
  "accessors": [ {} ] }}"#,
            self.bin.len(),
            self.views.join(",\n"),
            self.accessors.join(",\n")
        )
    }
}

fn le(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn parse(text: &str) -> Result<Imported, InputError> {
    gltf::parse_gltf(text.as_bytes(), Path::new("test.gltf"))
}

/// One node with mesh 0, whose one primitive has `attributes` (JSON) and `indices`.
fn one_mesh(attributes: &str, indices: usize, extra: &str) -> String {
    format!(
        r#""scene": 0, "scenes": [ {{ "nodes": [0] }} ], "nodes": [ {{ "mesh": 0 }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ {attributes} }}, "indices": {indices} }} ] }} ]{extra}"#
    )
}

fn key_of(e: &InputError) -> String {
    match &e.location {
        Some(Location::Key(k)) => k.clone(),
        other => panic!("no key in {e} ({other:?})"),
    }
}

/// glTF's decoding of normalized integers.
fn snorm16(c: i16) -> f32 {
    (c as f32 / 32767.0).max(-1.0)
}
fn snorm8(c: i8) -> f32 {
    (c as f32 / 127.0).max(-1.0)
}

#[test]
fn quantized_attributes_with_byte_stride_decode_as_gltf_says() {
    let mut b = Builder::default();
    // POSITION: normalized SHORT, VEC3 padded to 8 bytes (byteStride 8, as the extension requires).
    let pos: [[i16; 3]; 3] = [[0, 0, 0], [32767, 0, 0], [0, -32768, 16384]];
    let mut bytes = Vec::new();
    for p in pos {
        for c in p {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
        bytes.extend_from_slice(&[0xAB, 0xCD]); // padding, never read
    }
    let v = b.view(&bytes, Some(8));
    let positions = b.accessor(format!(
        r#""bufferView": {v}, "componentType": 5122, "normalized": true, "count": 3, "type": "VEC3", "min": [0, -32768, 0], "max": [32767, 0, 16384]"#
    ));
    // NORMAL: normalized BYTE, padded to 4 bytes.
    let normals_raw: [[i8; 3]; 3] = [[0, 0, 127], [0, 0, 127], [-128, 0, 0]];
    let bytes: Vec<u8> = normals_raw.iter().flat_map(|n| [n[0] as u8, n[1] as u8, n[2] as u8, 0]).collect();
    let v = b.view(&bytes, Some(4));
    let normals = b.accessor(format!(
        r#""bufferView": {v}, "componentType": 5120, "normalized": true, "count": 3, "type": "VEC3""#
    ));
    // TEXCOORD_0: plain (not normalized) UNSIGNED_BYTE, padded to 4 bytes.
    let uv_raw: [[u8; 2]; 3] = [[0, 0], [3, 1], [255, 7]];
    let bytes: Vec<u8> = uv_raw.iter().flat_map(|t| [t[0], t[1], 0, 0]).collect();
    let v = b.view(&bytes, Some(4));
    let uvs = b.accessor(format!(r#""bufferView": {v}, "componentType": 5121, "count": 3, "type": "VEC2""#));
    let indices = b.indices(&[0, 1, 2]);
    let text = b.finish(&one_mesh(
        &format!(r#""POSITION": {positions}, "NORMAL": {normals}, "TEXCOORD_0": {uvs}"#),
        indices,
        r#", "extensionsUsed": ["KHR_mesh_quantization"], "extensionsRequired": ["KHR_mesh_quantization"]"#,
    ));
    let out = parse(&text).unwrap();
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
    let mesh = &out.objects[0].mesh;
    let want: Vec<Vec3> =
        pos.iter().map(|p| Vec3::new(snorm16(p[0]), snorm16(p[1]), snorm16(p[2]))).collect();
    assert_eq!(mesh.positions, want);
    assert_eq!(mesh.positions[1], Vec3::new(1.0, 0.0, 0.0));
    assert_eq!(mesh.positions[2].y, -1.0, "−32768 clamps to −1");
    // Unit normals: 127/127 = 1; −128 → max(−128/127, −1) = −1.
    let normals = mesh.normals.as_ref().unwrap();
    assert_eq!(normals[0], Vec3::Z);
    assert_eq!(normals[2], Vec3::NEG_X);
    assert_eq!(snorm8(-128), -1.0);
    // Plain integers are their values, then flipped to v = 1 − v.
    let uvs = mesh.uvs.as_ref().unwrap();
    assert_eq!(uvs[1], Vec2::new(3.0, 0.0));
    assert_eq!(uvs[2], Vec2::new(255.0, -6.0));
}

#[test]
fn unnormalized_unsigned_short_positions_are_scaled_by_their_node() {
    // The usual quantized file: integer positions, the node's scale and translation dequantize.
    let mut b = Builder::default();
    let pos: [[u16; 3]; 4] = [[0, 0, 0], [1000, 0, 0], [1000, 1000, 0], [0, 1000, 0]];
    let bytes: Vec<u8> =
        pos.iter().flat_map(|p| p.iter().chain(&[0]).flat_map(|c| c.to_le_bytes())).collect();
    let v = b.view(&bytes, Some(8));
    let positions = b.accessor(format!(
        r#""bufferView": {v}, "componentType": 5123, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1000, 1000, 0]"#
    ));
    let indices = b.indices(&[0, 1, 2, 0, 2, 3]);
    let text = b.finish(
        &one_mesh(
            &format!(r#""POSITION": {positions}"#),
            indices,
            r#", "extensionsUsed": ["KHR_mesh_quantization"]"#,
        )
        .replace(
            r#"{ "mesh": 0 }"#,
            r#"{ "mesh": 0, "scale": [0.002, 0.002, 1], "translation": [-1, -1, 0] }"#,
        ),
    );
    let out = parse(&text).unwrap();
    let bounds = out.objects[0].world_bounds();
    assert!((bounds.min - Vec3::new(-1.0, -1.0, 0.0)).abs().max_element() < 1e-6, "{bounds:?}");
    assert!((bounds.max - Vec3::new(1.0, 1.0, 0.0)).abs().max_element() < 1e-6, "{bounds:?}");
}

#[test]
fn component_types_outside_the_extension_are_refused_with_the_attribute() {
    let mut b = Builder::default();
    let positions = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], "VEC3");
    // NORMAL as plain UNSIGNED_BYTE: not allowed (only float or normalized BYTE/SHORT).
    let v = b.view(&[0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0], Some(4));
    let normals =
        b.accessor(format!(r#""bufferView": {v}, "componentType": 5121, "count": 3, "type": "VEC3""#));
    let indices = b.indices(&[0, 1, 2]);
    let text = b.finish(&one_mesh(&format!(r#""POSITION": {positions}, "NORMAL": {normals}"#), indices, ""));
    let e = parse(&text).unwrap_err();
    assert_eq!(key_of(&e), "meshes[0].primitives[0].attributes.NORMAL");
    assert!(e.to_string().contains("normalized BYTE or SHORT"), "{e}");
}

#[test]
fn sparse_accessors_replace_the_elements_they_name() {
    let mut b = Builder::default();
    let base = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 5.0, 5.0, 5.0];
    let v = b.view(&le(&base), None);
    // Vertex 3 is moved to (1, 1, 0), vertex 0 to (−1, 0, 0) by u8 sparse indices.
    let si = b.view(&[0u8, 3], None);
    let sv = b.view(&le(&[-1.0, 0.0, 0.0, 1.0, 1.0, 0.0]), None);
    let positions = b.accessor(format!(
        r#""bufferView": {v}, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, 0, 0], "max": [1, 1, 0],
        "sparse": {{ "count": 2, "indices": {{ "bufferView": {si}, "componentType": 5121 }}, "values": {{ "bufferView": {sv} }} }}"#
    ));
    // Normals without a bufferView: zeros, but for all four set by sparse values (u16 indices).
    let ni = b.view(&[0u8, 0, 1, 0, 2, 0, 3, 0], None);
    let nv = b.view(&le(&[0.0, 0.0, 2.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 3.0, 4.0]), None);
    let normals = b.accessor(format!(
        r#""componentType": 5126, "count": 4, "type": "VEC3",
        "sparse": {{ "count": 4, "indices": {{ "bufferView": {ni}, "componentType": 5123 }}, "values": {{ "bufferView": {nv} }} }}"#
    ));
    // Indices [0, 1, 2, 0, 0, 0] with a sparse u32 substitution: [4] = 2, [5] = 3.
    let iv = b.view(&[0u8, 0, 1, 0, 2, 0, 0, 0, 0, 0, 0, 0], None);
    let ii = b.view(&[4u8, 0, 0, 0, 5, 0, 0, 0], None);
    let ij = b.view(&[2u8, 0, 3, 0], None);
    let indices = b.accessor(format!(
        r#""bufferView": {iv}, "componentType": 5123, "count": 6, "type": "SCALAR",
        "sparse": {{ "count": 2, "indices": {{ "bufferView": {ii}, "componentType": 5125 }}, "values": {{ "bufferView": {ij} }} }}"#
    ));
    let text = b.finish(&one_mesh(&format!(r#""POSITION": {positions}, "NORMAL": {normals}"#), indices, ""));
    let out = parse(&text).unwrap();
    let mesh = &out.objects[0].mesh;
    assert_eq!(mesh.positions, vec![Vec3::new(-1.0, 0.0, 0.0), Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)]);
    assert_eq!(mesh.indices, vec![[0, 1, 2], [0, 2, 3]]);
    // The sparse normals, normalized: (0, 0, 2) → +z, (0, 3, 4) → (0, 0.6, 0.8).
    let normals = mesh.normals.as_ref().unwrap();
    assert_eq!(normals[0], Vec3::Z);
    assert!((normals[3] - Vec3::new(0.0, 0.6, 0.8)).length() < 1e-6, "{:?}", normals[3]);
}

#[test]
fn broken_sparse_accessors_are_refused_without_reading_or_allocating_beyond_the_file() {
    let mut b = Builder::default();
    let positions = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], "VEC3");
    let si = b.view(&[7u8], None);
    let sv = b.view(&le(&[0.0, 0.0, 1.0]), None);
    let indices = b.indices(&[0, 1, 2]);
    // An index past the count.
    let normals = b.accessor(format!(
        r#""componentType": 5126, "count": 3, "type": "VEC3",
        "sparse": {{ "count": 1, "indices": {{ "bufferView": {si}, "componentType": 5121 }}, "values": {{ "bufferView": {sv} }} }}"#
    ));
    // Four billion elements declared without a bufferView: refused, not allocated.
    let huge = b.accessor(format!(
        r#""componentType": 5126, "count": 4000000000, "type": "VEC3",
        "sparse": {{ "count": 1, "indices": {{ "bufferView": {si}, "componentType": 5121 }}, "values": {{ "bufferView": {sv} }} }}"#
    ));
    // Sparse values that do not fit their bufferView (2 of 12 bytes in 12).
    let short = b.accessor(format!(
        r#""componentType": 5126, "count": 8, "type": "VEC3",
        "sparse": {{ "count": 2, "indices": {{ "bufferView": {si}, "componentType": 5121 }}, "values": {{ "bufferView": {sv} }} }}"#
    ));
    for (normals, message) in [
        (normals, "sparse.indices[0] = 7 is not below"),
        (huge, "more than the file's buffers"),
        (short, "sparse.indices: 2 elements"),
    ] {
        let text =
            b.finish(&one_mesh(&format!(r#""POSITION": {positions}, "NORMAL": {normals}"#), indices, ""));
        let e = parse(&text).unwrap_err();
        assert_eq!(key_of(&e), "meshes[0].primitives[0].attributes.NORMAL", "{e}");
        assert!(e.to_string().contains(message), "{e} (expected {message})");
    }
}

/// A triangle in z = 0 facing +z: positions, and `u16` indices.
fn triangle(b: &mut Builder) -> (usize, usize) {
    (b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], "VEC3"), b.indices(&[0, 1, 2]))
}

#[test]
fn vertex_colours_and_tangents_are_kept_linear_and_unit() {
    // COLOR_0 as normalized UNSIGNED_BYTE VEC4 (glTF colours are linear: no sRGB decoding)
    // and as float VEC3 (alpha 1); TANGENT as normalized SHORT with w = ±1.
    for vec3 in [false, true] {
        let mut b = Builder::default();
        let (positions, indices) = triangle(&mut b);
        let colors = if vec3 {
            b.floats(&[1.0, 0.5, 0.25, 0.0, 0.0, 0.0, 2.0, -1.0, 0.75], "VEC3")
        } else {
            let v = b.view(&[255, 128, 0, 51, 0, 0, 0, 255, 10, 20, 30, 40], None);
            b.accessor(format!(
                r#""bufferView": {v}, "componentType": 5121, "normalized": true, "count": 3, "type": "VEC4""#
            ))
        };
        let raw: [[i16; 4]; 3] = [[32767, 0, 0, 32767], [0, 16384, 0, -32767], [3, 4, 0, 32767]];
        let bytes: Vec<u8> = raw.iter().flatten().flat_map(|c| c.to_le_bytes()).collect();
        let v = b.view(&bytes, None);
        let tangents = b.accessor(format!(
            r#""bufferView": {v}, "componentType": 5122, "normalized": true, "count": 3, "type": "VEC4""#
        ));
        let text = b.finish(&one_mesh(
            &format!(r#""POSITION": {positions}, "COLOR_0": {colors}, "TANGENT": {tangents}"#),
            indices,
            "",
        ));
        let out = parse(&text).unwrap();
        let mesh = &out.objects[0].mesh;
        let c = mesh.colors.as_ref().unwrap();
        if vec3 {
            assert_eq!(c[0], Vec4::new(1.0, 0.5, 0.25, 1.0));
            assert_eq!(c[2], Vec4::new(1.0, 0.0, 0.75, 1.0), "clamped to [0, 1]");
        } else {
            assert_eq!(c[0], Vec4::new(1.0, 128.0 / 255.0, 0.0, 51.0 / 255.0));
            assert_eq!(c[2], Vec4::new(10.0, 20.0, 30.0, 40.0) / 255.0);
        }
        let t = mesh.tangents.as_ref().unwrap();
        assert_eq!(t[0], Vec4::new(1.0, 0.0, 0.0, 1.0));
        assert_eq!(t[1], Vec4::new(0.0, 1.0, 0.0, -1.0));
        assert!((t[2] - Vec4::new(0.6, 0.8, 0.0, 1.0)).abs().max_element() < 1e-6, "{:?}", t[2]);
    }
}

#[test]
fn obj_vertex_colours_are_srgb_decoded() {
    let text = "v 0 0 0 1 0.5 0\nv 1 0 0 0 0 0.04045\nv 0 1 0 0.2 0.2 0.2\nf 1 2 3\n";
    let mesh = illume_scene::obj::parse_obj(text, Path::new("c.obj")).unwrap();
    let c = mesh.colors.unwrap();
    let srgb = |x: f32| ((x + 0.055) / 1.055).powf(2.4);
    assert_eq!(c[0], Vec4::new(1.0, srgb(0.5), 0.0, 1.0));
    assert!((c[1].z - 0.04045 / 12.92).abs() < 1e-7, "the linear segment: {:?}", c[1]);
    assert!((c[2].x - srgb(0.2)).abs() < 1e-6 && (c[2].x - 0.0331).abs() < 1e-3, "{:?}", c[2]);
    // Colours on some vertices only: dropped, with one warning that says so.
    let text = "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let out = illume_scene::obj::parse_obj_objects(text, Path::new("some.obj")).unwrap();
    assert_eq!(out.objects[0].mesh.colors, None);
    assert_eq!(out.warnings.len(), 1, "{:?}", out.warnings);
    assert!(out.warnings[0].to_string().contains("1 of the 3 vertices"), "{}", out.warnings[0]);
    let text = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n";
    let out = illume_scene::obj::parse_obj_objects(text, Path::new("all.obj")).unwrap();
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
    assert_eq!(out.objects[0].mesh.colors.as_ref().map(Vec::len), Some(3));
    // Without colours, none.
    let mesh =
        illume_scene::obj::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", Path::new("p.obj")).unwrap();
    assert_eq!(mesh.colors, None);
}

/// A node with the triangle mesh and `EXT_mesh_gpu_instancing` over `attributes` (JSON).
fn instanced(b: &Builder, positions: usize, indices: usize, attributes: &str, required: bool) -> String {
    let req = if required { r#", "extensionsRequired": ["EXT_mesh_gpu_instancing"]"# } else { "" };
    b.finish(&format!(
        r#""scene": 0, "scenes": [ {{ "nodes": [0] }} ],
  "extensionsUsed": ["EXT_mesh_gpu_instancing"]{req},
  "nodes": [ {{ "mesh": 0, "translation": [0, 0, -10],
    "extensions": {{ "EXT_mesh_gpu_instancing": {{ "attributes": {{ {attributes} }} }} }} }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": {positions} }}, "indices": {indices} }} ] }} ]"#
    ))
}

#[test]
fn gpu_instancing_places_the_mesh_once_per_instance_sharing_it() {
    let mut b = Builder::default();
    let (positions, indices) = triangle(&mut b);
    // 27 instances, a 3×3×3 grid 2 apart; instance 13 (the centre) turned 90° about z and
    // doubled, the others unrotated at scale 1.
    let mut t = Vec::new();
    let (mut r, mut s) = (Vec::new(), Vec::new());
    let quarter = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
    for k in 0..27 {
        let (i, j, l) = (k % 3, k / 3 % 3, k / 9);
        t.extend([2.0 * i as f32, 2.0 * j as f32, 2.0 * l as f32]);
        r.extend(if k == 13 { quarter.to_array() } else { [0.0, 0.0, 0.0, 1.0] });
        s.extend(if k == 13 { [2.0; 3] } else { [1.0; 3] });
    }
    let (t, r, s) = (b.floats(&t, "VEC3"), b.floats(&r, "VEC4"), b.floats(&s, "VEC3"));
    for required in [false, true] {
        let text = instanced(
            &b,
            positions,
            indices,
            &format!(r#""TRANSLATION": {t}, "ROTATION": {r}, "SCALE": {s}"#),
            required,
        );
        let out = parse(&text).unwrap();
        assert!(out.warnings.is_empty(), "instancing is read, not named: {:?}", out.warnings);
        assert_eq!(out.objects.len(), 27);
        assert!(
            out.objects.iter().all(|o| std::sync::Arc::ptr_eq(&o.mesh, &out.objects[0].mesh)),
            "one mesh"
        );
        for (k, o) in out.objects.iter().enumerate() {
            let (i, j, l) = (k % 3, k / 3 % 3, k / 9);
            // The node's translation, then the instance's T·R·S.
            let origin = Vec3::new(2.0 * i as f32, 2.0 * j as f32, 2.0 * l as f32 - 10.0);
            assert!((o.transform.point(Vec3::ZERO) - origin).length() < 1e-5, "instance {k}");
            let x = o.transform.point(Vec3::X) - origin;
            let want = if k == 13 { Vec3::new(0.0, 2.0, 0.0) } else { Vec3::X };
            assert!((x - want).length() < 1e-5, "instance {k}: {x:?}");
        }
    }
    // Only TRANSLATION: rotation and scale default; counts must agree.
    let text = instanced(&b, positions, indices, &format!(r#""TRANSLATION": {t}"#), false);
    assert_eq!(parse(&text).unwrap().objects.len(), 27);
    let three = b.floats(&[0.0; 9], "VEC3");
    let text = instanced(&b, positions, indices, &format!(r#""TRANSLATION": {t}, "SCALE": {three}"#), false);
    let e = parse(&text).unwrap_err();
    assert_eq!(key_of(&e), "nodes[0].extensions.EXT_mesh_gpu_instancing.attributes", "{e}");
    let text = instanced(&b, positions, indices, r#""TRANSLATION": 99"#, false);
    let e = parse(&text).unwrap_err();
    assert_eq!(key_of(&e), "nodes[0].extensions.EXT_mesh_gpu_instancing.attributes.TRANSLATION", "{e}");
    // A zero scale cannot place a mesh.
    let zero = b.floats(&[0.0; 3 * 27], "VEC3");
    let text = instanced(&b, positions, indices, &format!(r#""TRANSLATION": {t}, "SCALE": {zero}"#), false);
    let e = parse(&text).unwrap_err();
    assert!(e.to_string().contains("(instance 0) is singular"), "{e}");
}

#[test]
fn instances_times_primitives_are_limited() {
    // 65 536 instances without a bufferView (zeros, one sparse value) of a mesh of 17
    // primitives: 1 114 112 objects from a file of a few hundred bytes, refused.
    let mut b = Builder::default();
    let (positions, indices) = triangle(&mut b);
    let si = b.view(&[0], None);
    let sv = b.view(&le(&[1.0, 2.0, 3.0]), None);
    let t = b.accessor(format!(
        r#""componentType": 5126, "count": 65536, "type": "VEC3",
        "sparse": {{ "count": 1, "indices": {{ "bufferView": {si}, "componentType": 5121 }}, "values": {{ "bufferView": {sv} }} }}"#
    ));
    let prim = format!(r#"{{ "attributes": {{ "POSITION": {positions} }}, "indices": {indices} }}"#);
    let many = vec![prim; 17].join(", ");
    let text = instanced(&b, positions, indices, &format!(r#""TRANSLATION": {t}"#), false).replace(
        &format!(r#"[ {{ "attributes": {{ "POSITION": {positions} }}, "indices": {indices} }} ]"#),
        &format!("[ {many} ]"),
    );
    assert!(text.len() < 4096, "a small file: {} bytes", text.len());
    let e = parse(&text).unwrap_err();
    assert_eq!(key_of(&e), "nodes[0]", "{e}");
    assert!(e.to_string().contains(&format!("{} objects", gltf::MAX_OBJECTS)), "{e}");
}

#[test]
fn default_morph_weights_move_positions_and_normals_once_at_load() {
    let mut b = Builder::default();
    let (positions, indices) = triangle(&mut b);
    let normals = b.floats(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0], "VEC3");
    // Target 0 lifts vertex 2 by 1 in z; target 1 moves vertex 1 by 1 in x and tilts normal 0.
    let d0 = b.floats(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], "VEC3");
    let d1 = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0], "VEC3");
    let n1 = b.floats(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "VEC3");
    let file = |mesh_weights: &str, node_weights: &str| {
        b.finish(&format!(
            r#""scene": 0, "scenes": [ {{ "nodes": [0, 1] }} ],
  "nodes": [ {{ "mesh": 0 }}, {{ "mesh": 0{node_weights} }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": {positions}, "NORMAL": {normals} }}, "indices": {indices},
    "targets": [ {{ "POSITION": {d0} }}, {{ "POSITION": {d1}, "NORMAL": {n1} }} ] }} ]{mesh_weights} }} ]"#
        ))
    };
    let out = parse(&file(r#", "weights": [0.5, 2.0]"#, r#", "weights": [1.0]"#)).unwrap();
    // Node 0: the mesh's weights, 0.5 and 2.
    let m = &out.objects[0].mesh;
    assert_eq!(m.positions, vec![Vec3::ZERO, Vec3::new(3.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.5)]);
    let n = m.normals.as_ref().unwrap();
    assert!((n[0] - Vec3::new(2.0, 0.0, 1.0).normalize()).length() < 1e-6, "{:?}", n[0]);
    assert_eq!(n[1], Vec3::Z);
    // Node 1: its own weights [1] (target 1's weight missing: 0).
    let m = &out.objects[1].mesh;
    assert_eq!(m.positions, vec![Vec3::ZERO, Vec3::X, Vec3::new(0.0, 1.0, 1.0)]);
    assert_eq!(m.normals.as_ref().unwrap()[0], Vec3::Z);
    // No weights: the base mesh.
    let out = parse(&file("", "")).unwrap();
    assert_eq!(out.objects[0].mesh.positions, vec![Vec3::ZERO, Vec3::X, Vec3::Y]);
}

#[test]
fn double_sided_comes_from_the_material_and_defaults_to_one_sided() {
    let mut b = Builder::default();
    let (positions, indices) = triangle(&mut b);
    let file = |materials: &str| {
        b.finish(&one_mesh(&format!(r#""POSITION": {positions}"#), indices, materials).replace(
            &format!(r#""indices": {indices} }}"#),
            &format!(r#""indices": {indices}, "material": 0 }}"#),
        ))
    };
    assert!(!parse(&file(r#", "materials": [ {} ]"#)).unwrap().objects[0].double_sided);
    assert!(parse(&file(r#", "materials": [ { "doubleSided": true } ]"#)).unwrap().objects[0].double_sided);
    // Without a material: glTF's default material, one-sided.
    let text = b.finish(&one_mesh(&format!(r#""POSITION": {positions}"#), indices, ""));
    assert!(!parse(&text).unwrap().objects[0].double_sided);
    // OBJ: two-sided, as before.
    let out =
        illume_scene::obj::parse_obj_objects("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", Path::new("t.obj"))
            .unwrap();
    assert!(out.objects[0].double_sided);
}

#[test]
fn what_is_not_read_is_said_once() {
    let mut b = Builder::default();
    let (positions, indices) = triangle(&mut b);
    // A required extension illume does not read: one error naming it (and only it).
    let text = b.finish(&one_mesh(
        &format!(r#""POSITION": {positions}"#),
        indices,
        r#", "extensionsUsed": ["KHR_mesh_quantization", "KHR_draco_mesh_compression"],
  "extensionsRequired": ["KHR_mesh_quantization", "KHR_draco_mesh_compression"]"#,
    ));
    let e = parse(&text).unwrap_err();
    assert_eq!(key_of(&e), "extensionsRequired[1]");
    let message = e.to_string();
    assert!(message.contains("KHR_draco_mesh_compression") && !message.contains("accessors["), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    // Optional ones, skins, animations and point primitives: drawn without, one line naming each.
    let text = b.finish(&format!(
        r#""scene": 0, "scenes": [ {{ "nodes": [0] }} ], "nodes": [ {{ "mesh": 0 }} ],
  "extensionsUsed": ["KHR_draco_mesh_compression", "KHR_materials_clearcoat"],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": {positions} }}, "indices": {indices} }},
                                {{ "attributes": {{ "POSITION": {positions} }}, "mode": 0 }} ] }} ],
  "animations": [ {{ "channels": [], "samplers": [] }} ]"#
    ));
    let out = parse(&text).unwrap();
    assert_eq!(out.warnings.len(), 1, "{:?}", out.warnings);
    let w = out.warnings[0].to_string();
    for what in [
        "KHR_draco_mesh_compression",
        "KHR_materials_clearcoat",
        "animations (1)",
        "points and lines (1 primitive)",
    ] {
        assert!(w.contains(what), "{w} names {what}");
    }
    assert_eq!(w.lines().count(), 1, "{w}");
}

#[test]
fn orthographic_cameras_are_read_with_their_height() {
    let mut b = Builder::default();
    let (positions, indices) = triangle(&mut b);
    let text = b.finish(&format!(
        r#""scene": 0, "scenes": [ {{ "nodes": [0, 1] }} ],
  "nodes": [ {{ "mesh": 0 }}, {{ "camera": 0, "translation": [0, 0, 5] }} ],
  "cameras": [ {{ "type": "orthographic", "orthographic": {{ "xmag": 3, "ymag": 1.5, "znear": 0, "zfar": 20 }} }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": {positions} }}, "indices": {indices} }} ] }} ]"#
    ));
    let out = parse(&text).unwrap();
    let cam = out.camera.unwrap();
    assert_eq!(cam.orthographic, Some(3.0), "twice ymag");
    assert_eq!(cam.eye, Vec3::new(0.0, 0.0, 5.0));
    assert_eq!(cam.far, 20.0);
    assert!(cam.near > 0.0 && cam.near <= 20.0 * 1e-6, "znear 0 kept just in front: {}", cam.near);
}
