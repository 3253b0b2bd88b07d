//! The SIMD pixel loop against the scalar reference loop: the same image, bit for bit.

use super::*;
use illume_lighting::{Attenuation, Directional, Point, Spot};
use illume_raster::pipeline::{self, DrawParams, Progress};
use illume_raster::shading::{
    Flat, FlatLanes, Gouraud, GouraudLanes, PhongLanes, PhongShading, ShadeContext, Shader,
};
use illume_raster::simd::LANES;
use illume_raster::Framebuffer;
use illume_scene::builtin;

/// Draws `object` with `shader` through both pixel loops and returns the two framebuffers'
/// colour and depth bits.
fn both<S: Shader>(shader: &S, object: &Object, clip_from_world: Mat4, w: i32, h: i32) -> [Vec<u32>; 2] {
    both_with_opacity(shader, object, clip_from_world, w, h, 1.0)
}

fn both_with_opacity<S: Shader>(
    shader: &S,
    object: &Object,
    clip_from_world: Mat4,
    w: i32,
    h: i32,
    opacity: f32,
) -> [Vec<u32>; 2] {
    let params = DrawParams {
        mesh: &object.mesh,
        transform: &object.transform,
        clip_from_world,
        cull_back_faces: false,
        opacity,
    };
    let bits = |simd: bool| {
        let mut fb = Framebuffer::new(w, h, Rgb::BLACK);
        let progress = Progress::new(0, None);
        if simd {
            pipeline::draw(&mut fb, shader, &params, &progress);
        } else {
            pipeline::draw_scalar(&mut fb, shader, &params, &progress);
        }
        let mut out = vec![];
        for y in 0..h {
            for x in 0..w {
                let c = fb.sample(x, y);
                out.extend([c.r.to_bits(), c.g.to_bits(), c.b.to_bits(), fb.depth(x, y).to_bits()]);
            }
        }
        out
    };
    [bits(true), bits(false)]
}

/// [`pipeline::draw_lanes`]'s colour and depth bits.
fn packed_bits<S: illume_raster::shading::LaneShader>(
    shader: &S,
    object: &Object,
    clip_from_world: Mat4,
    w: i32,
    h: i32,
    opacity: f32,
) -> Vec<u32> {
    let params = DrawParams {
        mesh: &object.mesh,
        transform: &object.transform,
        clip_from_world,
        cull_back_faces: false,
        opacity,
    };
    let mut fb = Framebuffer::new(w, h, Rgb::BLACK);
    pipeline::draw_lanes(&mut fb, shader, &params, &Progress::new(0, None));
    let mut out = vec![];
    for y in 0..h {
        for x in 0..w {
            let c = fb.sample(x, y);
            out.extend([c.r.to_bits(), c.g.to_bits(), c.b.to_bits(), fb.depth(x, y).to_bits()]);
        }
    }
    out
}

#[test]
fn simd_and_scalar_loops_give_the_same_bits() {
    let lights: Vec<Light> = vec![
        Directional::new(Vec3::new(-0.4, -1.0, -0.6), Rgb::new(0.6, 0.6, 0.5)).into(),
        Point::new(Vec3::new(1.5, 1.0, 2.0), Rgb::new(0.3, 0.3, 0.5)).into(),
        Point {
            attenuation: Attenuation::InverseSquare { range: Some(4.0) },
            ..Point::new(Vec3::new(-1.5, 0.5, 1.0), Rgb::new(0.4, 0.2, 0.1))
        }
        .into(),
        Spot::new(Vec3::new(0.0, 3.0, 0.5), Vec3::NEG_Y, 25f32.to_radians(), Rgb::splat(0.5))
            .with_inner_angle(15f32.to_radians())
            .into(),
    ];
    // A teapot (small triangles: the 32-bit SIMD lanes) on a big floor that crosses the
    // near plane (clipped, with triangles too big for 32 bits: the 64-bit fallback).
    let teapot = Object::new("teapot", builtin::teapot(8), Transform::IDENTITY);
    let floor_t = Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::splat(40.0)).unwrap();
    let floor = Object::new("floor", builtin::plane(2), floor_t);
    let cam = Camera { eye: Vec3::new(0.4, 1.6, 3.2), target: Vec3::new(0.0, 0.5, 0.0), ..Camera::default() };
    let (w, h) = (173, 131);
    let clip_from_world = cam.clip_from_world(w as f32 / h as f32);
    let m = Material { shininess: 37.0, ..Material::default() };
    for object in [&teapot, &floor] {
        for specular in [Specular::Phong, Specular::BlinnPhong] {
            let model = PhongIllumination { specular, terms: Terms::ALL };
            let ctx = ShadeContext {
                model: &model,
                material: &m,
                lights: &lights,
                ambient: Rgb::splat(0.1),
                eye: cam.eye,
                mirroring: false,
            };
            let [a, b] = both(&PhongLanes::new(ctx), object, clip_from_world, w, h);
            assert!(a == b, "PhongLanes {specular:?} on {}", object.name);
            for opacity in [1.0, 0.4] {
                let packed = packed_bits(&PhongLanes::new(ctx), object, clip_from_world, w, h, opacity);
                let [_, b] = both_with_opacity(&PhongLanes::new(ctx), object, clip_from_world, w, h, opacity);
                assert!(packed == b, "PhongLanes packed, opacity {opacity}, {specular:?} on {}", object.name);
            }
            assert!(a.chunks(4).filter(|p| f32::from_bits(p[3]).is_finite()).count() > 2000);
            // Blended (transparent) draws: colours are blended in fragment order.
            let [a, b] = both_with_opacity(&PhongLanes::new(ctx), object, clip_from_world, w, h, 0.4);
            assert!(a == b, "PhongLanes, opacity 0.4, {specular:?} on {}", object.name);
            let [a, b] = both(&PhongShading { ctx }, object, clip_from_world, w, h);
            assert!(a == b, "PhongShading {specular:?} on {}", object.name);
            let [a, b] = both(&Gouraud { ctx, two_sided: true }, object, clip_from_world, w, h);
            assert!(a == b, "Gouraud on {}", object.name);
            let [a, b] = both(&GouraudLanes::new(ctx, true), object, clip_from_world, w, h);
            assert!(a == b, "GouraudLanes on {}", object.name);
            let [a, b] = both(&Flat { ctx }, object, clip_from_world, w, h);
            assert!(a == b, "Flat on {}", object.name);
            let [a, b] = both(&FlatLanes::new(ctx), object, clip_from_world, w, h);
            assert!(a == b, "FlatLanes on {}", object.name);
        }
    }
}

#[test]
fn lanes_match_the_lighting_crate_per_pixel() {
    // The specialised Phong-shading loop against the generic one, which calls the lighting
    // crate's `shade` (with `powf`): the same formula, so within float rounding.
    let lights: Vec<Light> = vec![
        Directional::new(Vec3::new(-0.4, -1.0, -0.6), Rgb::new(0.6, 0.6, 0.5)).into(),
        Point::new(Vec3::new(1.5, 1.0, 2.0), Rgb::new(0.3, 0.3, 0.5)).into(),
        Spot::new(Vec3::new(0.0, 3.0, 0.5), Vec3::NEG_Y, 25f32.to_radians(), Rgb::splat(0.5)).into(),
    ];
    let teapot = Object::new("teapot", builtin::teapot(8), Transform::IDENTITY);
    let cam = Camera { eye: Vec3::new(0.4, 1.6, 3.2), target: Vec3::new(0.0, 0.5, 0.0), ..Camera::default() };
    let (w, h) = (160, 120);
    let clip_from_world = cam.clip_from_world(w as f32 / h as f32);
    for (specular, shininess) in
        [(Specular::Phong, 12.0), (Specular::BlinnPhong, 80.0), (Specular::Phong, 0.0)]
    {
        let m = Material { shininess, ..Material::default() };
        let model = PhongIllumination { specular, terms: Terms::ALL };
        let ctx = ShadeContext {
            model: &model,
            material: &m,
            lights: &lights,
            ambient: Rgb::splat(0.1),
            eye: cam.eye,
            mirroring: false,
        };
        let worst = |fast: [Vec<u32>; 2], generic: [Vec<u32>; 2]| {
            let mut worst = 0.0f32;
            for (a, b) in fast[0].chunks(4).zip(generic[0].chunks(4)) {
                assert_eq!(a[3], b[3], "same coverage and depth");
                for i in 0..3 {
                    worst = worst.max((f32::from_bits(a[i]) - f32::from_bits(b[i])).abs());
                }
            }
            worst
        };
        let phong = worst(
            both(&PhongLanes::new(ctx), &teapot, clip_from_world, w, h),
            both(&PhongShading { ctx }, &teapot, clip_from_world, w, h),
        );
        assert!(phong < 1e-4, "Phong shading, {specular:?} p = {shininess}: worst {phong}");
        let gouraud = worst(
            both(&GouraudLanes::new(ctx, true), &teapot, clip_from_world, w, h),
            both(&Gouraud { ctx, two_sided: true }, &teapot, clip_from_world, w, h),
        );
        assert!(gouraud < 1e-4, "Gouraud shading, {specular:?} p = {shininess}: worst {gouraud}");
        let flat = worst(
            both(&FlatLanes::new(ctx), &teapot, clip_from_world, w, h),
            both(&Flat { ctx }, &teapot, clip_from_world, w, h),
        );
        assert!(flat < 1e-4, "flat shading, {specular:?} p = {shininess}: worst {flat}");
    }
}

#[test]
fn batched_vertex_stage_matches_one_vertex_at_a_time() {
    // GouraudLanes shades vertices eight at a time in the pipeline; its one-vertex path must
    // give the same colours, bit for bit, front and back, whatever the group a vertex is in.
    let lights: Vec<Light> = vec![
        Directional::new(Vec3::new(-0.4, -1.0, -0.6), Rgb::new(0.6, 0.6, 0.5)).into(),
        Point::new(Vec3::new(1.5, 1.0, 2.0), Rgb::new(0.3, 0.3, 0.5)).into(),
        Spot::new(Vec3::new(0.0, 3.0, 0.5), Vec3::NEG_Y, 25f32.to_radians(), Rgb::splat(0.5)).into(),
    ];
    let mesh = builtin::teapot(6);
    let normals = mesh.normals.clone().expect("the teapot has normals");
    let m = Material { shininess: 23.0, ..Material::default() };
    for specular in [Specular::Phong, Specular::BlinnPhong] {
        let model = PhongIllumination { specular, terms: Terms::ALL };
        let ctx = ShadeContext {
            model: &model,
            material: &m,
            lights: &lights,
            ambient: Rgb::splat(0.1),
            eye: Vec3::new(0.4, 1.6, 3.2),
            mirroring: false,
        };
        let shader = GouraudLanes::new(ctx, true);
        let bits = |c: Rgb| [c.r.to_bits(), c.g.to_bits(), c.b.to_bits()];
        let mut lit = 0;
        for (p, n) in mesh.positions.chunks(LANES).zip(normals.chunks(LANES)) {
            let at = |k: usize| k.min(p.len() - 1);
            let group = shader.vertices(std::array::from_fn(|k| p[at(k)]), std::array::from_fn(|k| n[at(k)]));
            for k in 0..p.len() {
                let one = shader.vertex(p[k], n[k]);
                let (a, b) = (shader.varying(&group[k], true), shader.varying(&one, true));
                assert_eq!(bits(a), bits(b), "front colour of vertex {k} of a group");
                let (a, b) = (shader.varying(&group[k], false), shader.varying(&one, false));
                assert_eq!(bits(a), bits(b), "back colour of vertex {k} of a group");
                lit += (b.r > 0.2) as usize;
            }
        }
        assert!(lit > 10, "some vertices are lit");
    }
}

#[test]
fn batched_faces_match_one_face_at_a_time() {
    // FlatLanes shades triangles eight at a time in triangle setup; its one-triangle path
    // must give the same colour, bit for bit, for either side and a mirroring transform.
    let lights: Vec<Light> = vec![
        Directional::new(Vec3::new(-0.4, -1.0, -0.6), Rgb::new(0.6, 0.6, 0.5)).into(),
        Point::new(Vec3::new(1.5, 1.0, 2.0), Rgb::new(0.3, 0.3, 0.5)).into(),
        Spot::new(Vec3::new(0.0, 3.0, 0.5), Vec3::NEG_Y, 25f32.to_radians(), Rgb::splat(0.5)).into(),
    ];
    let mesh = builtin::teapot(6);
    let m = Material { shininess: 23.0, ..Material::default() };
    for (specular, mirroring) in [(Specular::Phong, false), (Specular::BlinnPhong, true)] {
        let model = PhongIllumination { specular, terms: Terms::ALL };
        let ctx = ShadeContext {
            model: &model,
            material: &m,
            lights: &lights,
            ambient: Rgb::splat(0.1),
            eye: Vec3::new(0.4, 1.6, 3.2),
            mirroring,
        };
        let shader = FlatLanes::new(ctx);
        let bits = |c: Rgb| [c.r.to_bits(), c.g.to_bits(), c.b.to_bits()];
        let corners: Vec<[&Vec3; 3]> =
            mesh.indices.iter().map(|t| t.map(|i| &mesh.positions[i as usize])).collect();
        let mut lit = 0;
        for (g, group) in corners.chunks(LANES).enumerate() {
            let at = |k: usize| group[k.min(group.len() - 1)];
            let front = std::array::from_fn(|k| (g + k) % 3 != 0);
            let faces = shader.faces(std::array::from_fn(at), front);
            for k in 0..group.len() {
                let one = shader.face(group[k], front[k]);
                assert_eq!(bits(faces[k]), bits(one), "face {k} of group {g}");
                lit += (one.r > 0.2) as usize;
            }
        }
        assert!(lit > 10, "some faces are lit");
    }
}

#[test]
fn environment_models_in_lanes_match_their_scalar_twin_and_the_lighting_crate() {
    // EnvLanes: the packed lanes give what its one-pixel fragment gives, bit for bit, and
    // what the generic Phong shading of the same model (the lighting crate's `shade`, with
    // `powf`) gives, within float rounding.
    use illume_lighting::environment::Environment;
    use illume_lighting::{Glossy, Mirror, RefractOptions, Refraction};
    use illume_raster::shading::EnvLanes;
    let lights: Vec<Light> = vec![
        Directional::new(Vec3::new(-0.4, -1.0, -0.6), Rgb::new(0.6, 0.6, 0.5)).into(),
        Point::new(Vec3::new(1.5, 1.0, 2.0), Rgb::new(0.3, 0.3, 0.5)).into(),
    ];
    let env = Environment::procedural(32);
    let teapot = Object::new("teapot", builtin::teapot(8), Transform::IDENTITY);
    let cam = Camera { eye: Vec3::new(0.4, 1.6, 3.2), target: Vec3::new(0.0, 0.5, 0.0), ..Camera::default() };
    let (w, h) = (120, 90);
    let clip_from_world = cam.clip_from_world(w as f32 / h as f32);
    let m = Material { shininess: 30.0, glossiness: 0.6, ior: 1.5, ..Material::default() };
    let phong = PhongIllumination { specular: Specular::BlinnPhong, terms: Terms::ALL };
    fn context<'a, R>(model: &'a R, m: &'a Material, lights: &'a [Light], eye: Vec3) -> ShadeContext<'a, R> {
        ShadeContext { model, material: m, lights, ambient: Rgb::splat(0.1), eye, mirroring: false }
    }
    fn check<R: illume_lighting::ReflectionModel>(
        name: &str,
        lanes: &EnvLanes<R>,
        generic: &PhongShading<R>,
        object: &Object,
        clip_from_world: Mat4,
        w: i32,
        h: i32,
    ) {
        let packed = packed_bits(lanes, object, clip_from_world, w, h, 1.0);
        let [_, scalar] = both(lanes, object, clip_from_world, w, h);
        assert!(packed == scalar, "{name}: packed lanes and one pixel at a time differ");
        let [reference, _] = both(generic, object, clip_from_world, w, h);
        let mut worst = 0.0f32;
        let mut covered = 0;
        for (a, b) in packed.chunks(4).zip(reference.chunks(4)) {
            assert_eq!(a[3], b[3], "same coverage and depth");
            covered += f32::from_bits(a[3]).is_finite() as usize;
            for i in 0..3 {
                worst = worst.max((f32::from_bits(a[i]) - f32::from_bits(b[i])).abs());
            }
        }
        assert!(covered > 1000, "{name}: the teapot is drawn");
        assert!(worst < 1e-4, "{name}: worst {worst}");
    }
    let mirror = Mirror { env: env.base(), phong };
    check(
        "mirror",
        &EnvLanes::with_environment(context(&mirror, &m, &lights, cam.eye), &phong),
        &PhongShading { ctx: context(&mirror, &m, &lights, cam.eye) },
        &teapot,
        clip_from_world,
        w,
        h,
    );
    let glossy = Glossy { env: env.prefiltered(), phong };
    check(
        "glossy",
        &EnvLanes::with_environment(context(&glossy, &m, &lights, cam.eye), &phong),
        &PhongShading { ctx: context(&glossy, &m, &lights, cam.eye) },
        &teapot,
        clip_from_world,
        w,
        h,
    );
    let options = RefractOptions { phong, ..RefractOptions::default() };
    let refract = Refraction { env: env.base(), options };
    check(
        "refraction",
        &EnvLanes::with_environment(context(&refract, &m, &lights, cam.eye), &options.phong),
        &PhongShading { ctx: context(&refract, &m, &lights, cam.eye) },
        &teapot,
        clip_from_world,
        w,
        h,
    );
}
