//! Depth interpolation: the fill rule decides coverage only, never depth.
//!
//! The edge values that the tile loops step are biased by the top-left rule (an edge that is
//! neither top nor left stores `E − 1`). Depth and attributes must be interpolated with the
//! true barycentrics, which sum to one; the biased values sum to `1 − k/(2·area)` and pull
//! a sub-pixel triangle towards the eye by about `z·k/(2·area)` in window depth, enough for
//! a thin hidden face to win over the surface in front of it.

use super::*;
use illume_raster::pipeline::{self, DrawParams, Progress};
use illume_raster::shading::{Flat, ShadeContext};
use illume_raster::Framebuffer;
use proptest::prelude::*;

/// The camera of the reproduction: eye (0, 0, 4), 32° field of view, near 0.1.
fn camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, 0.0, 4.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 32.0,
        orthographic: None,
        near: 0.1,
        far: 100.0,
    }
}

/// The world point at screen position (sx, sy) (pixels, y down) at world depth `z`, seen
/// by [`camera`] in a `w × h` image.
fn at_screen(w: u32, h: u32, sx: f32, sy: f32, z: f32) -> Vec3 {
    let cam = camera();
    let half = (cam.fov_y_deg.to_radians() * 0.5).tan();
    let d = cam.eye.z - z;
    let aspect = w as f32 / h as f32;
    Vec3::new((sx / w as f32 * 2.0 - 1.0) * half * aspect * d, (1.0 - sy / h as f32 * 2.0) * half * d, z)
}

fn triangle(corners: [Vec3; 3], normal: Vec3) -> Mesh {
    Mesh {
        positions: corners.to_vec(),
        normals: Some(vec![normal; 3]),
        uvs: None,
        uvs1: None,
        colors: None,
        tangents: None,
        indices: vec![[0, 1, 2]],
    }
}

#[test]
fn a_sub_pixel_face_behind_a_surface_stays_hidden() {
    // The reproduction: a large triangle at z = 0 facing +z (red), and 0.006 units
    // behind it a triangle of 0.25 pixels (green) whose normals face +x, over the centre
    // pixel (256, 256) of a 512² image. Seen from the eye, the red one is 0.006 nearer:
    // 3.8e-5 in window depth. The small one has two edges that are neither top nor left
    // (an apex above a horizontal bottom edge), so biased weights would pull its depth
    // 2·z/(2·area) = 6e-5 nearer and let it win. The front triangle must be seen, in every
    // shading model.
    let (w, h) = (512, 512);
    let front =
        triangle([Vec3::new(-2.0, -2.0, 0.0), Vec3::new(2.0, -2.0, 0.0), Vec3::new(0.0, 2.0, 0.0)], Vec3::Z);
    let z = -0.006;
    // Screen corners (pixels): apex at (256.5, 255.9), bottom edge at y = 256.525 from x =
    // 256.1 to 256.9; area ½ · 0.8 · 0.625 = 0.25 px², and the centre (256.5, 256.5) inside.
    let small = triangle(
        [
            at_screen(w, h, 256.5, 255.9, z),
            at_screen(w, h, 256.1, 256.525, z),
            at_screen(w, h, 256.9, 256.525, z),
        ],
        Vec3::X,
    );
    let light: Light = illume_lighting::Directional::new(Vec3::new(-1.0, 0.0, -1.0), Rgb::WHITE).into();
    for shading in ShadingModel::ALL {
        let red = Material {
            ambient: Rgb::new(1.0, 0.0, 0.0),
            specular: Rgb::BLACK,
            ..Material::new(Rgb::new(1.0, 0.0, 0.0))
        };
        let green = Material {
            ambient: Rgb::new(0.0, 1.0, 0.0),
            specular: Rgb::BLACK,
            ..Material::new(Rgb::new(0.0, 1.0, 0.0))
        };
        let objects = vec![
            object(front.clone(), Transform::IDENTITY, red, shading, Specular::BlinnPhong, Terms::ALL),
            object(small.clone(), Transform::IDENTITY, green, shading, Specular::BlinnPhong, Terms::ALL),
        ];
        // The small triangle drawn second: with the strict depth test it wins only if its
        // depth is (wrongly) nearer.
        let img = draw(&scene(objects, vec![light], Rgb::splat(0.2), camera()), w, h);
        let c = img.get(256, 256);
        assert!(c.r > 0.1 && c.g == 0.0, "{shading:?}: the hidden triangle shows at the centre: {c:?}");
    }
    // The small triangle alone does cover the centre pixel (so the test above can fail).
    let green = Material {
        ambient: Rgb::new(0.0, 1.0, 0.0),
        specular: Rgb::BLACK,
        ..Material::new(Rgb::new(0.0, 1.0, 0.0))
    };
    let alone =
        object(small, Transform::IDENTITY, green, ShadingModel::Flat, Specular::BlinnPhong, Terms::ALL);
    let img = draw(&scene(vec![alone], vec![light], Rgb::splat(0.2), camera()), w, h);
    assert!(
        img.get(256, 256).g > 0.1,
        "{:?} {:?} {:?}",
        img.get(256, 256),
        img.get(256, 255),
        img.get(255, 256)
    );
}

/// The window depth of a world point, as the pipeline computes it: `z/w · ½ + ½`.
fn window_depth(clip_from_world: Mat4, p: Vec3) -> f32 {
    let c = clip_from_world * p.extend(1.0);
    let inv_w = 1.0 / c.w;
    c.z * inv_w * 0.5 + 0.5
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    #[test]
    fn interpolated_depth_stays_within_the_corners_depths(
        px in 3u32..93, py in 3u32..77,
        turn in 0.0f32..std::f32::consts::TAU,
        jitter in proptest::array::uniform2(-0.5f32..0.5),
        radii in proptest::array::uniform3(0.05f32..0.7),
        z in -2.0f32..2.0,
        dz in proptest::array::uniform3(-2e-4f32..2e-4),
    ) {
        // A sub-pixel triangle around the centre of pixel (px, py) (its corners at angles
        // about a third of a turn apart, so the centre is inside), nearly facing the eye:
        // its corners' window depths lie within ~1e-5, less than what biased weights
        // would move depth by (≥ z/(2·area) ≈ 1.1e-5 for areas up to 0.64 px²).
        let (w, h) = (96u32, 80u32);
        let angles = [turn, turn + 2.1 + jitter[0], turn + 4.2 + jitter[1]];
        let corners: [Vec3; 3] = std::array::from_fn(|i| {
            let (s, c) = angles[i].sin_cos();
            at_screen(w, h, px as f32 + 0.5 + radii[i] * c, py as f32 + 0.5 + radii[i] * s, z + dz[i])
        });
        let cam = camera();
        let clip_from_world = cam.clip_from_world(w as f32 / h as f32);
        let zs = corners.map(|p| window_depth(clip_from_world, p));
        let lo = zs[0].min(zs[1]).min(zs[2]);
        let hi = zs[0].max(zs[1]).max(zs[2]);
        // Rounding of the weights and of their products: a few ulps of 1.
        let tol = 4.0 * f32::EPSILON;
        let mesh = triangle(corners, Vec3::Z);
        let model = PhongIllumination { specular: Specular::BlinnPhong, terms: Terms::ALL };
        let m = Material::default();
        let ctx = ShadeContext::plain(&model, &m, &[], Rgb::splat(0.5), cam.eye);
        let params = DrawParams {
            mesh: &mesh,
            transform: &Transform::IDENTITY,
            clip_from_world,
            cull_back_faces: false,
            opacity: 1.0,
        };
        // Both pixel loops: the 8-wide SIMD one and the scalar 64-bit reference.
        for simd in [true, false] {
            let mut fb = Framebuffer::new(w as i32, h as i32, Rgb::BLACK);
            let progress = Progress::new(0, None);
            if simd {
                pipeline::draw(&mut fb, &Flat { ctx }, &params, &progress);
            } else {
                pipeline::draw_scalar(&mut fb, &Flat { ctx }, &params, &progress);
            }
            for y in 0..h as i32 {
                for x in 0..w as i32 {
                    let d = fb.depth(x, y);
                    if d.is_finite() {
                        prop_assert!(
                            d >= lo - tol && d <= hi + tol,
                            "simd {simd}: depth {d} at ({x}, {y}) outside [{lo}, {hi}]"
                        );
                    }
                }
            }
        }
    }
}
