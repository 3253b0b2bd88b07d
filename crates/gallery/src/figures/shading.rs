//! Shading models and normals: flat, Gouraud and Phong shading (whole and close up on the
//! highlight), face against averaged vertex normals, and transforming normals by M against
//! `(M^T)^-1`.
//!
//! ```text
//! flat      the reflection model once per triangle (face normal)
//! Gouraud   once per vertex (n_v), colours interpolated along edges and scanlines
//! Phong     normals interpolated, the reflection model once per pixel
//! n_v = Σ n_k / |Σ n_k|  over the faces k sharing the vertex
//! if M transforms points, (M^T)^-1 transforms normals
//! ```

use super::{beauty, camera, material, panel};
use crate::lines::{draw_segments, Segment};
use crate::{FigureSpec, Options, Panel};
use glam::{Mat3, Mat4, Vec3};
use illume_lighting::{Directional, Light, Rgb};
use illume_raster::Image;
use illume_scene::normals::{self, NormalOptions};
use illume_scene::{builtin, Camera, InputError, Mesh, Object, Scene, ShadingModel, Transform};

/// The shading-models figure.
pub const SHADING_MODELS: FigureSpec = FigureSpec {
    id: "shading-models",
    title: "Flat, Gouraud and Phong shading",
    caption: "When is the reflection model evaluated? Flat: once per triangle, one colour per facet. \
              Gouraud: once per vertex, colours interpolated along edges and scanlines; the \
              highlight is smeared and its shape follows the mesh. Phong shading: normals \
              interpolated, lighting per pixel. Top: the whole low-polygon sphere; bottom: a \
              close-up of the highlight.",
    columns: 3,
    panel_count: 6,
    build: build_shading,
};

/// The vertex-normals figure.
pub const VERTEX_NORMALS: FigureSpec = FigureSpec {
    id: "vertex-normals",
    title: "Vertex normals",
    caption: "Left: the face normals n_k (flat shading). Right: vertex normals approximated by \
              averaging the normals of the faces that share the vertex, n_v = normalize(sum n_k), \
              with Gouraud shading. Normals are drawn as short lines over the mesh.",
    columns: 2,
    panel_count: 2,
    build: build_vertex_normals,
};

/// The transforming-normals figure.
pub const TRANSFORMING_NORMALS: FigureSpec = FigureSpec {
    id: "transforming-normals",
    title: "Transforming normals",
    caption: "A sphere under differential scaling M (a squashed, tilted ellipsoid). Normals \
              transformed by M itself (left) are no longer perpendicular to the surface and light it \
              wrongly; transformed by (M^T)^-1 (right) they are. The lines are the normals used.",
    columns: 2,
    panel_count: 2,
    build: build_transforming,
};

/// The low-polygon sphere of the shading figure: 16 segments, 8 rings.
pub fn low_poly_sphere() -> Mesh {
    builtin::uv_sphere(16, 8)
}

const KEY: Vec3 = Vec3::new(0.5, -0.5, -0.7);
const EYE: Vec3 = Vec3::new(0.0, 0.0, 3.6);

/// The sphere of the shading figure with `shading`, seen through `cam`.
pub fn shading_scene(shading: ShadingModel, cam: Camera) -> Scene {
    let mut o = Object::new("sphere", low_poly_sphere(), Transform::IDENTITY);
    o.material = material(Rgb::new(0.25, 0.55, 0.3), 0.9, 12.0);
    o.shading = shading;
    Scene {
        objects: vec![o],
        lights: vec![Directional::new(KEY, Rgb::splat(0.9)).into()],
        ambient: Rgb::splat(0.08),
        camera: Some(cam),
        ..Scene::default()
    }
}

fn build_shading(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let whole = camera(EYE, Vec3::ZERO, 40.0);
    // The highlight of a unit sphere faces the halfway vector of l and v.
    let h = (-KEY.normalize() + EYE.normalize()).normalize();
    let close = camera(EYE, h, 16.0);
    let mut panels = Vec::new();
    for (cam, what) in [(whole, ""), (close, ", close-up")] {
        for s in ShadingModel::ALL {
            let name = match s {
                ShadingModel::Flat => "flat",
                ShadingModel::Gouraud => "Gouraud",
                ShadingModel::Phong => "Phong",
            };
            panels.push(panel(format!("{name}{what}"), beauty(&shading_scene(s, cam), opts)?, tick));
        }
    }
    Ok(panels)
}

/// The mesh of the vertex-normals figure: an icosahedron split once (80 faces).
pub fn faceted_mesh() -> Mesh {
    builtin::icosphere(1)
}

fn normals_camera() -> Camera {
    camera(Vec3::new(0.0, 0.9, 3.3), Vec3::ZERO, 40.0)
}

fn single(mesh: Mesh, shading: ShadingModel, transform: Transform, cam: Camera, lights: Vec<Light>) -> Scene {
    let mut o = Object::new("mesh", mesh, transform);
    o.material = material(Rgb::new(0.3, 0.45, 0.75), 0.5, 30.0);
    o.shading = shading;
    Scene { objects: vec![o], lights, ambient: Rgb::splat(0.1), camera: Some(cam), ..Scene::default() }
}

fn key_light() -> Vec<Light> {
    vec![Directional::new(KEY, Rgb::splat(0.9)).into()]
}

/// Lines of length `len` from each `(base, normal)` whose base faces `eye`.
fn normal_lines(bases: &[(Vec3, Vec3)], eye: Vec3, len: f32, color: Rgb) -> Vec<Segment> {
    bases
        .iter()
        .filter(|(p, n)| n.dot(eye - *p) > 0.0)
        .map(|&(p, n)| Segment { a: p, b: p + n.normalize_or_zero() * len, color })
        .collect()
}

fn overlay(image: &mut Image, cam: &Camera, opts: &Options, segments: &[Segment]) {
    let aspect = opts.panel_width as f32 / opts.panel_height as f32;
    let thickness = if opts.panel_width >= 200 { 2 } else { 1 };
    draw_segments(image, cam.clip_from_world(aspect), segments, thickness);
}

/// Line colour for normals that are right.
pub const RIGHT_INK: Rgb = Rgb::new(1.0, 0.85, 0.1);
/// Line colour for normals that are wrong.
pub const WRONG_INK: Rgb = Rgb::new(1.0, 0.2, 0.15);

fn build_vertex_normals(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let cam = normals_camera();
    let faceted = faceted_mesh();
    let averaged =
        normals::compute_vertex_normals(&faceted, &NormalOptions { weld: true, crease_angle_deg: None });

    let mut flat =
        beauty(&single(faceted.clone(), ShadingModel::Flat, Transform::IDENTITY, cam, key_light()), opts)?;
    let faces: Vec<(Vec3, Vec3)> = (0..faceted.triangle_count())
        .filter_map(|t| {
            let [a, b, c] = faceted.triangle(t);
            normals::face_normal(a, b, c).map(|n| ((a + b + c) / 3.0, n))
        })
        .collect();
    overlay(&mut flat, &cam, opts, &normal_lines(&faces, cam.eye, 0.3, RIGHT_INK));

    let mut smooth = beauty(
        &single(averaged.clone(), ShadingModel::Gouraud, Transform::IDENTITY, cam, key_light()),
        opts,
    )?;
    let vn = averaged.normals.as_deref().unwrap_or(&[]);
    let verts: Vec<(Vec3, Vec3)> = averaged.positions.iter().copied().zip(vn.iter().copied()).collect();
    overlay(&mut smooth, &cam, opts, &normal_lines(&verts, cam.eye, 0.3, RIGHT_INK));
    Ok(vec![
        panel("face normals n_k, flat", flat, tick),
        panel("n_v = normalize(sum n_k), Gouraud", smooth, tick),
    ])
}

/// How the ellipsoid's normals are transformed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalTransform {
    /// By M, as if normals were points: wrong.
    M,
    /// By `(M^T)^-1`: right.
    InverseTranspose,
}

/// M of the transforming-normals figure: scale by (1.7, 0.55, 1), then rotate 30° about z.
pub fn ellipsoid_matrix() -> Mat4 {
    Mat4::from_rotation_z(30f32.to_radians()) * Mat4::from_scale(Vec3::new(1.7, 0.55, 1.0))
}

/// `mesh` with M already applied: positions by M, normals by M or `(M^T)^-1`.
pub fn transformed(mesh: &Mesh, how: NormalTransform) -> Mesh {
    let m = ellipsoid_matrix();
    let m3 = Mat3::from_mat4(m);
    let nm = match how {
        NormalTransform::M => m3,
        NormalTransform::InverseTranspose => m3.transpose().inverse(),
    };
    Mesh {
        positions: mesh.positions.iter().map(|&p| m.transform_point3(p)).collect(),
        normals: mesh.normals.as_ref().map(|ns| ns.iter().map(|&n| (nm * n).normalize_or_zero()).collect()),
        ..mesh.clone()
    }
}

fn ellipsoid_camera() -> Camera {
    camera(Vec3::new(0.0, 0.0, 4.6), Vec3::ZERO, 40.0)
}

fn ellipsoid_lights() -> Vec<Light> {
    vec![Directional::new(Vec3::new(0.3, -0.8, -0.6), Rgb::splat(0.9)).into()]
}

/// The ellipsoid with its normals transformed `how`, as a scene (the transform already
/// applied to the mesh, so the object's own transform is the identity).
pub fn ellipsoid_scene(how: NormalTransform) -> Scene {
    let mesh = transformed(&builtin::uv_sphere(96, 48), how);
    single(mesh, ShadingModel::Phong, Transform::IDENTITY, ellipsoid_camera(), ellipsoid_lights())
}

/// The same ellipsoid as the core renders it: the sphere with M as its transform.
pub fn ellipsoid_reference() -> Scene {
    let t = Transform::new(ellipsoid_matrix()).expect("invertible");
    single(builtin::uv_sphere(96, 48), ShadingModel::Phong, t, ellipsoid_camera(), ellipsoid_lights())
}

fn build_transforming(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let cam = ellipsoid_camera();
    let coarse = builtin::uv_sphere(16, 8);
    let right = transformed(&coarse, NormalTransform::InverseTranspose);
    let mut panels = Vec::new();
    for (how, label, ink) in [
        (NormalTransform::M, "normals by M (wrong)", WRONG_INK),
        (NormalTransform::InverseTranspose, "normals by (M^T)^-1 (right)", RIGHT_INK),
    ] {
        let mut img = beauty(&ellipsoid_scene(how), opts)?;
        let lines = transformed(&coarse, how);
        let ns = lines.normals.as_deref().unwrap_or(&[]);
        let rn = right.normals.as_deref().unwrap_or(&[]);
        // Which lines show is decided by the true normal, so both panels show the same bases.
        let bases: Vec<(Vec3, Vec3)> = lines
            .positions
            .iter()
            .zip(ns.iter().zip(rn))
            .filter(|(p, (_, r))| r.dot(cam.eye - **p) > 0.0)
            .map(|(p, (n, _))| (*p, *n))
            .collect();
        let segs: Vec<Segment> =
            bases.iter().map(|&(p, n)| Segment { a: p, b: p + n * 0.3, color: ink }).collect();
        overlay(&mut img, &cam, opts, &segs);
        panels.push(panel(label, img, tick));
    }
    Ok(panels)
}
