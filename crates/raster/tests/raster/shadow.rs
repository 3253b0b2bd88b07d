//! Shadows against geometry: the shadow of a sphere is the analytic ellipse, a spot's shadow
//! of a square has the projected corners, a point light in a closed box shadows nothing
//! inside and everything outside, no acne at a grazing 80°, no light leaking under a cube
//! resting on the floor, and the same bytes at any thread count.

use super::*;
use illume_lighting::{Directional, Point, Shadow, Spot};
use illume_raster::output;
use illume_raster::shadow::{ShadowMap, ShadowMaps};
use illume_scene::builtin;

fn at(translate: Vec3, scale: Vec3) -> Transform {
    Transform::new(Mat4::from_scale_rotation_translation(scale, glam::Quat::IDENTITY, translate))
        .expect("invertible")
}

/// A diffuse-only object of colour `c`.
fn diffuse(mesh: Mesh, transform: Transform, c: Rgb) -> Object {
    let m = Material { ambient: Rgb::BLACK, diffuse: c, specular: Rgb::BLACK, ..Material::default() };
    object(mesh, transform, m, ShadingModel::Phong, Specular::Phong, Terms::ALL)
}

/// A red sphere that is never black (an ambient term, under a scene ambient of 0.1), so its
/// unlit side is not taken for a shadow on the floor.
fn red_sphere(segments: u32, center: Vec3, r: f32) -> Object {
    let mut o = diffuse(
        builtin::uv_sphere(segments, segments / 2),
        at(center, Vec3::splat(r)),
        Rgb::new(1.0, 0.0, 0.0),
    );
    o.material.ambient = Rgb::new(1.0, 0.0, 0.0);
    o
}

fn hard() -> Option<Shadow> {
    Some(Shadow { softness: 0.0, ..Shadow::default() })
}

/// The world size of one texel of an orthographic or perspective map at `p`: the distance
/// between the points whose projections are one texel apart.
fn texel_at(map: &ShadowMap, p: Vec3, along: Vec3) -> f32 {
    let (_, x0, y0, _) = map.project(p).unwrap();
    let (_, x1, y1, _) = map.project(p + along * 1e-3).unwrap();
    1e-3 / ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt()
}

#[test]
fn a_spheres_shadow_on_a_plane_is_the_analytic_ellipse() {
    // A sphere of radius r at height h under a light tilted by β: the shadow is an ellipse
    // with semi-axes r (across) and r / cos β (along the tilt), centred at (h·tan β, 0, 0).
    let (r, h, beta) = (0.5f32, 1.5f32, 45f32.to_radians());
    let direction = Vec3::new(beta.sin(), -beta.cos(), 0.0);
    let sun = Light::from(Directional::new(direction, Rgb::WHITE)).with_shadow(hard());
    let sphere = red_sphere(256, Vec3::new(0.0, h, 0.0), r);
    let floor = diffuse(builtin::plane(4), at(Vec3::ZERO, Vec3::splat(4.0)), Rgb::new(0.0, 1.0, 0.0));
    let center = h * beta.tan();
    let (dist, fov) = (10.0f32, 14.0f32);
    let cam = Camera {
        eye: Vec3::new(center, dist, 0.0),
        target: Vec3::new(center, 0.0, 0.0),
        up: Vec3::NEG_Z,
        fov_y_deg: fov,
        orthographic: None,
        near: 1.0,
        far: 20.0,
    };
    let size = 256;
    let img = draw(&scene(vec![sphere, floor], vec![sun], Rgb::splat(0.1), cam), size, size);
    let lit = beta.cos();
    let mut shadowed = 0;
    for p in &img.pixels {
        if p.r == 0.0 && p.g < 0.5 * lit {
            shadowed += 1;
        }
    }
    // The floor is parallel to the image plane: every pixel covers the same area.
    let pixel = 2.0 * dist * (fov.to_radians() / 2.0).tan() / size as f32;
    let ellipse = std::f32::consts::PI * r * (r / beta.cos()) / (pixel * pixel);
    let error = (shadowed as f32 - ellipse).abs() / ellipse;
    assert!(
        error < 0.01,
        "{shadowed} shadowed pixels, the ellipse covers {ellipse:.0}: {:.2} %",
        error * 100.0
    );
}

#[test]
fn a_spots_shadow_of_a_square_has_the_projected_corners_within_a_texel() {
    // A spot 4 above the floor, a square of half-size 0.5 at height 2: its shadow is the
    // square of half-size 1 on the floor.
    let spot = Light::from(Spot::new(Vec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 35f32.to_radians(), Rgb::WHITE))
        .with_shadow(hard());
    let square = Object::new("square", builtin::plane(1), at(Vec3::new(0.0, 2.0, 0.0), Vec3::splat(0.5)));
    let floor = Object::new("floor", builtin::plane(4), at(Vec3::ZERO, Vec3::splat(4.0)));
    let s = scene(vec![square, floor], vec![spot], Rgb::BLACK, Camera::default());
    let maps = ShadowMaps::build(&s);
    let map = maps.map(0).expect("the spot's map");
    let v = |p: Vec3| map.visibility_at(p, Vec3::Y, (Vec3::new(0.0, 4.0, 0.0) - p).normalize());
    // Where the shadow ends along the ray from `at` in direction `out`: it must be dark 3
    // texels inside and lit 3 texels outside; bisected to 1/1000 of a texel.
    let boundary = |at: Vec3, out: Vec3, t: f32| {
        let (mut dark, mut lit) = (-3.0 * t, 3.0 * t);
        assert_eq!(v(at + out * dark), 0.0, "3 texels inside {at}");
        assert_eq!(v(at + out * lit), 1.0, "3 texels outside {at}");
        while lit - dark > t * 1e-3 {
            let mid = 0.5 * (dark + lit);
            if v(at + out * mid) == 0.0 {
                dark = mid;
            } else {
                lit = mid;
            }
        }
        0.5 * (dark + lit)
    };
    // Each corner: the shadow's corner, found along the diagonal through it, is within one
    // texel (of the map, on the floor) of the projected corner.
    for corner in [
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(-1.0, 0.0, 1.0),
        Vec3::new(1.0, 0.0, -1.0),
        Vec3::new(-1.0, 0.0, -1.0),
    ] {
        let t = texel_at(map, corner, Vec3::X);
        let off = boundary(corner, Vec3::new(corner.x, 0.0, corner.z).normalize(), t);
        assert!(off.abs() <= t, "the corner {corner} is {:.2} texels off", off / t);
    }
    // The middle of each edge: within one texel too.
    for edge in [Vec3::X, Vec3::NEG_X, Vec3::Z, Vec3::NEG_Z] {
        let t = texel_at(map, edge, Vec3::X);
        let off = boundary(edge, edge, t);
        assert!(off.abs() <= t, "the edge at {edge} is {:.2} texels off", off / t);
    }
}

#[test]
fn a_point_light_in_a_closed_box_shadows_nothing_inside_and_everything_outside() {
    let light = Vec3::new(0.3, 0.2, -0.1);
    let lamp = Light::from(Point::new(light, Rgb::WHITE)).with_shadow(Some(Shadow::default()));
    let bx = Object::new("box", builtin::cube(), at(Vec3::ZERO, Vec3::splat(2.0)));
    let s = scene(vec![bx], vec![lamp], Rgb::BLACK, Camera::default());
    let maps = ShadowMaps::build(&s);
    let map = maps.map(0).expect("the point light's map");
    let mut state = 0x2545_f491_u64;
    let mut unit = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    for _ in 0..2000 {
        // A point on one of the box's inner walls, facing in.
        let axis = (unit() * 3.0) as usize % 3;
        let side = if unit() < 0.5 { -2.0 } else { 2.0 };
        let mut p = Vec3::new(unit() * 3.98 - 1.99, unit() * 3.98 - 1.99, unit() * 3.98 - 1.99);
        p[axis] = side;
        let mut n = Vec3::ZERO;
        n[axis] = -side.signum();
        let l = (light - p).normalize();
        assert_eq!(map.visibility_at(p, n, l), 1.0, "inside at {p}");
        // A point outside the box, on a sphere of radius 6 around the light (its depth along
        // its major axis, at least 6/√3, is beyond any wall's, at most 2.3).
        let d = Vec3::new(unit() - 0.5, unit() - 0.5, unit() - 0.5).try_normalize().unwrap_or(Vec3::X);
        let q = light + d * 6.0;
        assert_eq!(map.visibility_at(q, -d, -d), 0.0, "outside at {q}");
    }
}

#[test]
fn no_acne_on_a_plane_lit_at_80_degrees() {
    // A tilted plane under a light 80° from its normal: with shadows on, every pixel is the
    // same as without (nothing in the scene shadows it), hard and soft, for each light type.
    let tilt = Mat4::from_rotation_z(0.3) * Mat4::from_rotation_x(-0.2) * Mat4::from_scale(Vec3::splat(3.0));
    let normal = (Mat4::from_rotation_z(0.3) * Mat4::from_rotation_x(-0.2)).transform_vector3(Vec3::Y);
    let plane = diffuse(builtin::plane(8), Transform::new(tilt).unwrap(), Rgb::splat(0.8));
    // A direction 80° from the normal.
    let across = normal.cross(Vec3::Z).normalize();
    let to_light = normal * 80f32.to_radians().cos() + across * 80f32.to_radians().sin();
    let lights = [
        Light::from(Directional::new(-to_light, Rgb::WHITE)),
        Light::from(Point::new(to_light * 30.0, Rgb::WHITE)),
        Light::from(Spot::new(to_light * 30.0, -to_light, 12f32.to_radians(), Rgb::WHITE)),
    ];
    let cam =
        Camera { eye: normal * 6.0 + Vec3::new(0.5, 0.0, 0.5), target: Vec3::ZERO, ..Camera::default() };
    for light in lights {
        let plain = draw(&scene(vec![plane.clone()], vec![light], Rgb::BLACK, cam), 160, 120);
        assert!(
            plain.pixels.iter().filter(|p| p.g > 0.0).count() > 10_000,
            "{} lights the plane",
            light.kind()
        );
        for softness in [0.0, 1.0, 3.0] {
            let shadowed = light.with_shadow(Some(Shadow { softness, ..Shadow::default() }));
            let img = draw(&scene(vec![plane.clone()], vec![shadowed], Rgb::BLACK, cam), 160, 120);
            let acne = img.pixels.iter().zip(&plain.pixels).filter(|(a, b)| a != b).count();
            assert_eq!(acne, 0, "{} light, softness {softness}: {acne} mis-shadowed pixels", light.kind());
        }
    }
}

#[test]
fn no_light_leaks_under_a_cube_resting_on_the_floor() {
    // A cube [−1, 1]³ resting on the floor under a light 45° from vertical, travelling
    // towards +x: the floor beyond the cube's +x face is in its shadow right from the face.
    // The lit gap at the face is at most one shadow texel wide (its footprint on the floor).
    let beta = 45f32.to_radians();
    let direction = Vec3::new(beta.sin(), -beta.cos(), 0.0);
    let cube = Object::new("cube", builtin::cube(), at(Vec3::new(0.0, 1.0, 0.0), Vec3::ONE));
    let floor = Object::new("floor", builtin::plane(4), at(Vec3::ZERO, Vec3::splat(4.0)));
    for softness in [0.0, 1.0] {
        let sun = Light::from(Directional::new(direction, Rgb::WHITE))
            .with_shadow(Some(Shadow { softness, ..Shadow::default() }));
        let s = scene(vec![cube.clone(), floor.clone()], vec![sun], Rgb::BLACK, Camera::default());
        let maps = ShadowMaps::build(&s);
        let map = maps.map(0).expect("the sun's map");
        let t = texel_at(map, Vec3::new(1.0, 0.0, 0.0), Vec3::X);
        let v = |x: f32, z: f32| map.visibility_at(Vec3::new(x, 0.0, z), Vec3::Y, -direction);
        for z in [-0.7, 0.0, 0.45] {
            // The first x beyond the face where the floor is fully in shadow.
            let first = (0..4000).map(|k| 1.0 + k as f32 * t / 64.0).find(|&x| v(x, z) == 0.0).unwrap();
            let gap = first - 1.0;
            // Softness widens the penumbra by its radius on either side of the edge.
            let allowed = t * (1.0 + 2.0 * (softness + 1.0) * (softness > 0.0) as u8 as f32);
            assert!(gap <= allowed, "softness {softness}, z {z}: lit gap {gap} beyond one texel {t}");
            // And the shadow is the cube's: it ends 2·tan β beyond the face.
            assert_eq!(v(1.0 + 2.0 * beta.tan() - 4.0 * t - softness * 2.0 * t, z), 0.0);
            assert_eq!(v(1.0 + 2.0 * beta.tan() + 4.0 * t + softness * 2.0 * t, z), 1.0);
        }
    }
}

#[test]
fn shadows_are_the_same_bytes_at_any_thread_count() {
    let mut s = Scene::showcase();
    s.lights[1].set_shadow(Some(Shadow { map_size: 256, softness: 2.0, ..Shadow::default() }));
    s.lights.push(
        Light::from(Spot::new(Vec3::new(0.0, 3.0, 0.0), Vec3::NEG_Y, 85f32.to_radians(), Rgb::splat(0.2)))
            .with_shadow(hard()),
    );
    let settings = RenderSettings { width: 160, height: 120, samples: 4, ..RenderSettings::default() };
    let bytes = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let img = pool.install(|| render(&s, &settings).unwrap());
        output::encode(&img, output::Format::Png8, output::Encoding::Srgb).unwrap()
    };
    let one = bytes(1);
    for n in [2, 3, 8] {
        assert!(one == bytes(n), "{n} threads differ from 1");
    }
}

#[test]
fn objects_opt_out_of_casting_and_receiving() {
    let sun = Light::from(Directional::new(Vec3::new(0.8, -1.0, 0.0), Rgb::WHITE)).with_shadow(hard());
    let cam = Camera { eye: Vec3::new(0.0, 8.0, 0.01), target: Vec3::ZERO, ..Camera::default() };
    let sphere = diffuse(
        builtin::uv_sphere(32, 16),
        at(Vec3::new(0.0, 1.5, 0.0), Vec3::splat(0.5)),
        Rgb::new(1.0, 0.0, 0.0),
    );
    let floor = diffuse(builtin::plane(4), at(Vec3::ZERO, Vec3::splat(4.0)), Rgb::new(0.0, 1.0, 0.0));
    // Seen from above, the floor beyond the sphere's image is the same in each; count the
    // shadowed floor pixels.
    let count = |cast: bool, receive: bool| {
        let mut sp = sphere.clone();
        sp.cast_shadows = cast;
        let mut fl = floor.clone();
        fl.receive_shadows = receive;
        // Ambient green: the floor in shadow is 0.1, the background 0.
        fl.material.ambient = Rgb::new(0.0, 1.0, 0.0);
        let img = draw(&scene(vec![sp, fl], vec![sun], Rgb::splat(0.1), cam), 64, 64);
        img.pixels.iter().filter(|p| p.r == 0.0 && p.g > 0.0 && p.g < 0.5).count()
    };
    // The shadow falls beside the sphere's image; without casting or receiving there is none.
    assert!(count(true, true) > 0);
    assert_eq!(count(false, true), 0);
    assert_eq!(count(true, false), 0);
}

#[test]
fn the_shadow_aov_is_the_first_lights_visibility() {
    use illume_raster::aov::{render_aov, Aov};
    let beta = 40f32.to_radians();
    let sun = Light::from(Directional::new(Vec3::new(beta.sin(), -beta.cos(), 0.0), Rgb::WHITE))
        .with_shadow(hard());
    let sphere = red_sphere(48, Vec3::new(0.0, 1.2, 0.0), 0.5);
    let mut floor = diffuse(builtin::plane(4), at(Vec3::ZERO, Vec3::splat(4.0)), Rgb::new(0.0, 1.0, 0.0));
    floor.material.ambient = Rgb::new(0.0, 1.0, 0.0);
    let cam = Camera { eye: Vec3::new(0.5, 6.0, 3.0), target: Vec3::new(0.5, 0.0, 0.0), ..Camera::default() };
    let s = scene(vec![sphere, floor], vec![sun], Rgb::splat(0.1), cam);
    let (w, h) = (96, 72);
    let beauty = draw(&s, w, h);
    let settings =
        RenderSettings { width: w, height: h, samples: 1, background: Rgb::BLACK, cull_back_faces: false };
    let v = render_aov(&s, &settings, Aov::Shadow, None).unwrap();
    let lit = beta.cos();
    let mut floor_pixels = [0, 0];
    for (b, v) in beauty.pixels.iter().zip(&v.pixels) {
        if b.r == 0.0 && b.g > 0.0 {
            // The floor: the beauty is M_a · S_a + V · M_d · S · cos β (ambient unshadowed).
            assert!((b.g - (0.1 + v.r * lit)).abs() < 1e-5, "beauty {b:?}, V {v:?}");
            floor_pixels[(v.r == 0.0) as usize] += 1;
        }
    }
    assert!(
        floor_pixels[0] > 1000 && floor_pixels[1] > 100,
        "lit and shadowed floor pixels: {floor_pixels:?}"
    );
}

#[test]
fn a_canvas_keeps_its_shadow_maps_while_lights_and_geometry_stay() {
    use illume_raster::{render_into, Canvas, Image};
    let mut s = Scene::showcase();
    let settings = RenderSettings { width: 80, height: 60, samples: 1, ..RenderSettings::default() };
    let mut canvas = Canvas::new();
    let mut image = Image { width: 0, height: 0, pixels: vec![] };
    render_into(&s, &settings, &mut canvas, &mut image).unwrap();
    assert!(canvas.shadow_cache().is_current(&s));
    let first = image.clone();
    // A new camera keeps the maps; the image is what a fresh render gives.
    s.camera = s.camera.map(|c| Camera { eye: c.eye + Vec3::new(0.5, 0.0, 0.0), ..c });
    assert!(canvas.shadow_cache().is_current(&s));
    render_into(&s, &settings, &mut canvas, &mut image).unwrap();
    assert_eq!(image.pixels, render(&s, &settings).unwrap().pixels);
    assert_ne!(image.pixels, first.pixels);
    // A moved light or object does not.
    let mut moved = s.clone();
    let Light::Spot(spot) = &mut moved.lights[2] else { panic!("the showcase's third light is a spot") };
    spot.position += Vec3::new(0.3, 0.0, 0.0);
    assert!(!canvas.shadow_cache().is_current(&moved));
    render_into(&moved, &settings, &mut canvas, &mut image).unwrap();
    assert_eq!(image.pixels, render(&moved, &settings).unwrap().pixels);
    let mut lifted = s.clone();
    lifted.objects[1].transform = at(Vec3::new(0.0, 0.2, 0.0), Vec3::ONE);
    assert!(!canvas.shadow_cache().is_current(&lifted));
    render_into(&lifted, &settings, &mut canvas, &mut image).unwrap();
    assert_eq!(image.pixels, render(&lifted, &settings).unwrap().pixels);
}

#[test]
fn a_soft_shadow_continues_across_a_cube_faces_seam() {
    // A point light at the origin, the floor at y = −1 and a plate at y = −0.5 over x ≥ 0.5:
    // the plate's shadow edge on the floor is the line x = 1, under the seam between the
    // cube map's −y and +x faces (both see it at 45°). A filter clamped at the faces' edges
    // would cut the penumbra there (lit on one side, dark on the other); with the faces'
    // borders it is one continuous ramp across the seam.
    let lamp = Light::from(Point::new(Vec3::ZERO, Rgb::WHITE))
        .with_shadow(Some(Shadow { map_size: 256, ..Shadow::default() }));
    let plate =
        Object::new("plate", builtin::plane(1), at(Vec3::new(1.5, -0.5, 0.0), Vec3::new(1.0, 1.0, 1.5)));
    let floor = Object::new("floor", builtin::plane(4), at(Vec3::new(0.0, -1.0, 0.0), Vec3::splat(4.0)));
    let s = scene(vec![plate, floor], vec![lamp], Rgb::BLACK, Camera::default());
    let maps = ShadowMaps::build(&s);
    let map = maps.map(0).expect("the point light's map");
    // One texel of the −y face on the floor (depth 1).
    let t = 2.0 / map.size() as f32;
    for z in [0.0, 0.4, -0.7] {
        let v = |x: f32| {
            let p = Vec3::new(x, -1.0, z);
            map.visibility_at(p, Vec3::Y, -p.normalize())
        };
        let profile: Vec<f32> = (-128..=128).map(|k| v(1.0 + k as f32 * t / 16.0)).collect();
        assert_eq!(profile[0], 1.0, "lit 8 texels before the edge, z {z}");
        assert_eq!(profile[256], 0.0, "dark 8 texels beyond it, z {z}");
        let mut penumbra = 0;
        for (k, pair) in profile.windows(2).enumerate() {
            // Darker and darker towards +x, by small steps (a filter cut at the seam would
            // jump by about 1/2).
            assert!(pair[1] <= pair[0] + 1e-6, "z {z}: brighter at step {k}: {pair:?}");
            assert!(pair[0] - pair[1] <= 0.08, "z {z}: a jump at step {k}: {pair:?}");
            penumbra += (pair[0] > 0.05 && pair[0] < 0.95) as usize;
        }
        // The ramp is some texels wide (16 samples a texel).
        assert!(penumbra > 32, "z {z}: {penumbra} samples in the penumbra");
    }
}

#[test]
fn a_floor_under_a_low_point_light_shows_no_seam() {
    // A light 1 above a wide floor: the floor is seen by the −y face and the four side
    // faces. Nothing shadows it, so with shadows on (hard and soft) every pixel is the one
    // without: no line along the faces' seams.
    let floor = diffuse(builtin::plane(16), at(Vec3::ZERO, Vec3::splat(6.0)), Rgb::splat(0.8));
    let light = Light::from(Point::new(Vec3::new(0.2, 1.0, -0.1), Rgb::WHITE));
    let cam = Camera { eye: Vec3::new(0.0, 7.0, 0.01), target: Vec3::ZERO, ..Camera::default() };
    let plain = draw(&scene(vec![floor.clone()], vec![light], Rgb::BLACK, cam), 160, 160);
    for softness in [0.0, 1.0, 2.5] {
        let lamp = light.with_shadow(Some(Shadow { map_size: 128, softness, ..Shadow::default() }));
        let img = draw(&scene(vec![floor.clone()], vec![lamp], Rgb::BLACK, cam), 160, 160);
        let wrong = img.pixels.iter().zip(&plain.pixels).filter(|(a, b)| a != b).count();
        assert_eq!(wrong, 0, "softness {softness}: {wrong} pixels differ");
    }
}

#[test]
fn the_aovs_of_a_render_use_its_shadow_maps() {
    use illume_raster::aov::{render_aov, render_aov_cached, Aov};
    use illume_raster::{render_into, Canvas, Image};
    let s = Scene::showcase();
    let settings = RenderSettings { width: 64, height: 48, samples: 1, ..RenderSettings::default() };
    let mut canvas = Canvas::new();
    let mut image = Image { width: 0, height: 0, pixels: vec![] };
    render_into(&s, &settings, &mut canvas, &mut image).unwrap();
    let maps = canvas.shadow_cache_mut().maps(&s);
    for aov in [Aov::Shadow, Aov::Diffuse, Aov::Specular] {
        let cached = render_aov_cached(&s, &settings, aov, canvas.shadow_cache_mut(), None).unwrap();
        // The same image as drawing its own maps, from the very maps of the render.
        assert_eq!(cached.pixels, render_aov(&s, &settings, aov, None).unwrap().pixels, "{aov:?}");
        assert!(std::sync::Arc::ptr_eq(&maps, &canvas.shadow_cache_mut().maps(&s)), "{aov:?}");
    }
}
