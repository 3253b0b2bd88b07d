//! One code, two widths: every reflection model under every shading model gives the same
//! bits whether it is evaluated for one point (`f32`) or for eight (`F32x8`), and the
//! renderer's fast path runs the model's own `ReflectionModel` code, custom models included,
//! with and without shadow maps. Each check runs untextured and with a textured material (a
//! checker base colour with a metal part, trilinear, sampled per pixel, vertex or face as the
//! shading model says).

use super::*;
use glam::Vec2;
use illume_lighting::environment::Environment;
use illume_lighting::texture::{
    Coords, Maps, Mask, MetallicRoughness, NormalMap, Occlusion, Sampler, TexCoord, Texture,
};
use illume_lighting::Shadow;
use illume_lighting::{
    Attenuation, Directional, Glossy, Gooch, Incident, Lane, Mirror, Point, ReflectionModel, RefractOptions,
    Refraction, Spot, Surface, Toon, ToonSpecular, Vector,
};
use illume_raster::pipeline::{self, DrawParams, Progress};
use illume_raster::shading::{
    Flat, FlatPlain, Gouraud, LaneShader, PhongMapped, PhongShading, PhongTextured, PhongTwoSets,
    PositionNormal, ShadeContext, Shader, TexturedVertex, VertexInput,
};
use illume_raster::shadow::ShadowMaps;
use illume_raster::simd::{F32x8, LANES};
use illume_raster::Framebuffer;
use illume_scene::builtin;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::sync::OnceLock;

/// A small deterministic generator (xorshift64*), so that failures reproduce.
struct Random(u64);

impl Random {
    fn unit(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32 / (1u64 << 24) as f32
    }

    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }

    fn vec3(&mut self, r: f32) -> Vec3 {
        Vec3::new(self.range(-r, r), self.range(-r, r), self.range(-r, r))
    }

    /// Mostly ordinary normals, and now and then the degenerate ones `Surface::seen_from`
    /// falls back on (zero, tiny, huge).
    fn normal(&mut self) -> Vec3 {
        match (self.unit() * 16.0) as u32 {
            0 => Vec3::ZERO,
            1 => self.vec3(1.0) * 1e-30,
            2 => self.vec3(1.0) * 1e30,
            _ => self.vec3(1.0),
        }
    }
}

/// Every kind of light, with spots and a range window so that lanes of one batch differ in
/// whether the light reaches.
fn lights() -> Vec<Light> {
    vec![
        Directional::new(Vec3::new(-0.4, -1.0, -0.6), Rgb::new(0.6, 0.6, 0.5)).into(),
        Point::new(Vec3::new(1.5, 1.0, 2.0), Rgb::new(0.3, 0.3, 0.5)).into(),
        Point {
            attenuation: Attenuation::InverseSquare { range: Some(2.5) },
            ..Point::new(Vec3::new(-1.5, 0.5, 1.0), Rgb::new(0.4, 0.2, 0.1))
        }
        .into(),
        Point {
            attenuation: Attenuation::Polynomial { constant: 1.0, linear: 0.3, quadratic: 0.1 },
            ..Point::new(Vec3::new(0.5, -1.0, 1.5), Rgb::new(0.2, 0.4, 0.2))
        }
        .into(),
        Spot::new(Vec3::new(0.0, 3.0, 0.5), Vec3::NEG_Y, 25f32.to_radians(), Rgb::splat(0.5))
            .with_inner_angle(15f32.to_radians())
            .into(),
        Spot::new(Vec3::new(2.0, 0.0, 0.0), Vec3::NEG_X, 40f32.to_radians(), Rgb::splat(0.3)).into(),
    ]
}

fn bits(c: Rgb) -> [u32; 3] {
    c.to_array().map(f32::to_bits)
}

/// Flat: eight triangles at once against one at a time, either side, either winding.
fn flat_faces<R: ReflectionModel>(name: &str, ctx: ShadeContext<R>, rng: &mut Random) {
    for mirroring in [false, true] {
        let shader = Flat { ctx: ShadeContext { mirroring, ..ctx } };
        for _ in 0..64 {
            let tris: [[(Vec3, VertexInput); 3]; LANES] = std::array::from_fn(|_| {
                let c = rng.vec3(1.5);
                [c, c + rng.vec3(0.3), c + rng.vec3(0.3)].map(|p| (p, random_input(rng)))
            });
            let front: [bool; LANES] = std::array::from_fn(|_| rng.unit() < 0.7);
            let corners = std::array::from_fn(|k| [&tris[k][0], &tris[k][1], &tris[k][2]]);
            let eight = shader.faces::<F32x8>(corners, front);
            for k in 0..LANES {
                let one = shader.face(corners[k], front[k]);
                assert_eq!(bits(eight[k].color), bits(one.color), "{name}, flat: triangle {k} of eight");
                assert_eq!(eight[k].kept, one.kept, "{name}, flat: the mask of triangle {k} of eight");
            }
        }
    }
}

/// Gouraud: eight vertices at once against one at a time, front and back colours.
fn gouraud_vertices<R: ReflectionModel>(name: &str, ctx: ShadeContext<R>, rng: &mut Random) {
    let shader = Gouraud { ctx, two_sided: true };
    for _ in 0..64 {
        let p: [Vec3; LANES] = std::array::from_fn(|_| rng.vec3(1.5));
        let n: [Vec3; LANES] = std::array::from_fn(|_| rng.normal());
        let input: [VertexInput; LANES] = std::array::from_fn(|_| random_input(rng));
        let eight = shader.vertices_uv::<F32x8>(p, n, input);
        for k in 0..LANES {
            let one = shader.vertex_uv(p[k], n[k], &input[k]);
            for front in [true, false] {
                let (a, b) = (shader.varying(&eight[k], front), shader.varying(&one, front));
                assert_eq!(
                    bits(a.color),
                    bits(b.color),
                    "{name}, Gouraud: vertex {k} of eight, front {front}"
                );
                assert_eq!(a.alpha.to_bits(), b.alpha.to_bits(), "{name}, Gouraud: alpha of vertex {k}");
            }
        }
    }
}

/// Phong: eight pixels from packed attribute lanes against one pixel's fragment.
fn phong_pixels<R: ReflectionModel>(name: &str, ctx: ShadeContext<R>, rng: &mut Random) {
    let shader = PhongShading { ctx };
    for _ in 0..64 {
        let corners: [PositionNormal; 3] =
            std::array::from_fn(|_| PositionNormal { position: rng.vec3(1.5), normal: rng.normal() });
        let b: [[f32; 3]; LANES] = std::array::from_fn(|_| {
            let (u, v) = (rng.unit(), rng.unit());
            let (u, v) = if u + v > 1.0 { (1.0 - u, 1.0 - v) } else { (u, v) };
            [1.0 - u - v, u, v]
        });
        let lanes = [0, 1, 2].map(|i| F32x8::new(std::array::from_fn(|k| b[k][i])));
        let eight = shader.shade_lanes(shader.attributes(&(), &corners, lanes)).map(|c| c.to_array());
        for (k, b) in b.iter().enumerate() {
            let one = shader.fragment(&(), &corners, *b);
            let got = Rgb::new(eight[0][k], eight[1][k], eight[2][k]);
            assert_eq!(bits(got), bits(one), "{name}, Phong: pixel {k} of eight");
        }
    }
}

/// Phong shading of a textured material: eight pixels against one, corners anywhere in
/// front of the camera and texture coordinates outside [0, 1] too.
fn textured_pixels<R: ReflectionModel>(name: &str, ctx: ShadeContext<R>, cam: &Camera, rng: &mut Random) {
    let (w, h) = IMAGE;
    let shader = PhongTextured::new(ctx, cam.clip_from_world(w as f32 / h as f32), w, h, Vec2::new(8.0, 8.0));
    for _ in 0..64 {
        let corners: [TexturedVertex; 3] = std::array::from_fn(|_| {
            let uv = rng.vec3(3.0).truncate();
            shader.vertex_uv(rng.vec3(1.5), rng.normal(), &VertexInput::from_uv(uv))
        });
        let face = shader.face([&corners[0], &corners[1], &corners[2]], true);
        let b: [[f32; 3]; LANES] = std::array::from_fn(|_| {
            let (u, v) = (rng.unit(), rng.unit());
            let (u, v) = if u + v > 1.0 { (1.0 - u, 1.0 - v) } else { (u, v) };
            [1.0 - u - v, u, v]
        });
        let lanes = [0, 1, 2].map(|i| F32x8::new(std::array::from_fn(|k| b[k][i])));
        let eight = shader.shade_lanes(shader.attributes(&face, &corners, lanes)).map(|c| c.to_array());
        for (k, b) in b.iter().enumerate() {
            let one = shader.fragment(&face, &corners, *b);
            let got = Rgb::new(eight[0][k], eight[1][k], eight[2][k]);
            assert_eq!(bits(got), bits(one), "{name}, textured Phong: pixel {k} of eight");
        }
    }
}

/// The size of the images the draws below compare.
const IMAGE: (i32, i32) = (128, 96);

/// A whole draw through the packed lanes against the reference pixel loop (one fragment
/// per pixel), opaque and blended, with the model's colours and depths compared bit for bit.
fn phong_image<S: LaneShader>(name: &str, shader: &S, object: &Object, cam: &Camera) {
    let (w, h) = IMAGE;
    let clip_from_world = cam.clip_from_world(w as f32 / h as f32);
    for opacity in [1.0, 0.4] {
        let params = DrawParams {
            mesh: &object.mesh,
            transform: &object.transform,
            clip_from_world,
            cull_back_faces: false,
            opacity,
        };
        let draw = |packed: bool| {
            let mut fb = Framebuffer::new(w, h, Rgb::BLACK);
            let progress = Progress::new(0, None);
            if packed {
                pipeline::draw_lanes(&mut fb, shader, &params, &progress);
            } else {
                pipeline::draw_scalar(&mut fb, shader, &params, &progress);
            }
            sample_bits(&fb)
        };
        let packed = draw(true);
        // Blended draws leave the depth alone: count the coloured samples.
        let drawn = packed.chunks(4).filter(|p| p[..3].iter().any(|&c| c != 0)).count();
        assert!(drawn > 1000, "{name}: {drawn} samples drawn");
        assert!(
            packed == draw(false),
            "{name}, Phong: packed lanes and the reference loop, opacity {opacity}"
        );
    }
}

/// Every check above for one model.
fn check_model<R: ReflectionModel>(name: &str, model: &R, rng: &mut Random) {
    let lights = lights();
    let teapot = Object::new("teapot", builtin::teapot(6), Transform::IDENTITY);
    let sphere = Object::new("sphere", builtin::uv_sphere(32, 16), Transform::IDENTITY);
    let cam = Camera { eye: Vec3::new(0.4, 1.6, 3.2), target: Vec3::new(0.0, 0.5, 0.0), ..Camera::default() };
    let material = Material {
        shininess: 10.0 + 60.0 * rng.unit(),
        glossiness: rng.unit(),
        ior: 1.1 + rng.unit(),
        ..Material::default()
    };
    let (shadowed, shadow_maps) = shadowed_lights();
    for shadows in [None, Some(shadow_maps)] {
        let lit = if shadows.is_some() { shadowed } else { &lights };
        let ctx = || ShadeContext {
            shadows,
            ..ShadeContext::plain(model, &material, lit, Rgb::splat(0.1), cam.eye)
        };
        let name = &format!("{name}{}", if shadows.is_some() { ", shadowed" } else { "" });
        flat_faces(name, ctx(), rng);
        gouraud_vertices(name, ctx(), rng);
        phong_pixels(name, ctx(), rng);
        phong_image(name, &PhongShading { ctx: ctx() }, &teapot, &cam);
        // Textured: a checker with a metal part, trilinear and repeating.
        let texels = (0..64u32).map(|i| {
            if (i % 8 + i / 8).is_multiple_of(2) {
                [0.9, 0.7, 0.2, 1.0]
            } else {
                [0.1, 0.3, 0.6, 1.0]
            }
        });
        let checker = Texture::new(8, 8, texels.collect(), Sampler::default()).expect("a texture");
        let maps =
            Maps { base_color: Some(Arc::new(checker)), metal: Rgb::new(0.2, 0.1, 0.05), ..Maps::default() };
        let textured = || ShadeContext { maps: Some(&maps), ..ctx() };
        let name = &format!("{name}, textured");
        flat_faces(name, textured(), rng);
        gouraud_vertices(name, textured(), rng);
        textured_pixels(name, textured(), &cam, rng);
        let (w, h) = IMAGE;
        let shader = PhongTextured::new(
            textured(),
            cam.clip_from_world(w as f32 / h as f32),
            w,
            h,
            Vec2::new(8.0, 8.0),
        );
        phong_image(name, &shader, &sphere, &cam);
        // Every map, vertex colours and tangents, and an alpha mask.
        let maps = every_map();
        let mapped = || ShadeContext { maps: Some(&maps), vertex_colors: true, tangents: true, ..ctx() };
        let name = &format!("{name}, every map");
        flat_faces(name, mapped(), rng);
        gouraud_vertices(name, mapped(), rng);
        let shader = PhongMapped {
            textured: PhongTextured::new(
                mapped(),
                cam.clip_from_world(w as f32 / h as f32),
                w,
                h,
                Vec2::new(8.0, 8.0),
            ),
        };
        phong_image(name, &shader, &coloured(&sphere), &cam);
        // Every map on two sets of coordinates, each texture through its own transform.
        let maps = every_map_on_two_sets();
        let two = || ShadeContext {
            maps: Some(&maps),
            vertex_colors: true,
            tangents: true,
            second_set: true,
            ..ctx()
        };
        let name = &format!("{name}, two sets");
        flat_faces(name, two(), rng);
        gouraud_vertices(name, two(), rng);
        let shader = PhongTwoSets {
            mapped: PhongMapped {
                textured: PhongTextured::new(
                    two(),
                    cam.clip_from_world(w as f32 / h as f32),
                    w,
                    h,
                    Vec2::new(8.0, 8.0),
                ),
            },
        };
        let mut sphere2 = coloured(&sphere);
        let mesh = Arc::make_mut(&mut sphere2.mesh);
        mesh.uvs1 = mesh.uvs.as_ref().map(|uv| uv.iter().map(|t| Vec2::new(t.y * 2.0, 1.0 - t.x)).collect());
        phong_image(name, &shader, &sphere2, &cam);
        // Per-pixel blending: every map's alpha (base colour, vertex, and a dissolve texture)
        // blends each fragment, in the packed lanes as in the reference loop.
        let dissolve = (0..64).map(|i| [0.0, 0.0, 0.0, wave(i, 3)]).collect();
        let dissolve = Texture::new(8, 8, dissolve, Sampler::default()).map(Arc::new);
        let blended = Maps { mask: None, blend: true, dissolve, ..maps.clone() };
        let blending = || ShadeContext { maps: Some(&blended), vertex_colors: true, tangents: true, ..ctx() };
        let name = &format!("{name}, blended");
        let shader = PhongMapped {
            textured: PhongTextured::new(
                blending(),
                cam.clip_from_world(w as f32 / h as f32),
                w,
                h,
                Vec2::new(8.0, 8.0),
            ),
        };
        phong_image(name, &shader, &coloured(&sphere), &cam);
    }
}

/// Texture coordinates, a colour and a tangent, at random.
fn random_input(rng: &mut Random) -> VertexInput {
    let c = rng.vec3(1.0);
    VertexInput {
        uv: rng.vec3(2.0).truncate(),
        uv1: rng.vec3(2.0).truncate(),
        color: (c * 0.5 + Vec3::splat(0.5)).extend(rng.unit()),
        tangent: rng.normal().extend(if rng.unit() < 0.5 { -1.0 } else { 1.0 }),
    }
}

/// A value in [0, 1] varying with texel `i` and channel `k`.
fn wave(i: u32, k: u32) -> f32 {
    ((i * (k + 3) % 11) as f32) / 10.0
}

/// Maps with every texture (8×8, values varying per texel) and a mask.
fn every_map() -> Maps {
    let tex = |f: fn(u32) -> [f32; 4]| {
        Some(Arc::new(Texture::new(8, 8, (0..64).map(f).collect(), Sampler::default()).expect("a texture")))
    };
    Maps {
        base_color: tex(|i| [wave(i, 0), wave(i, 1), wave(i, 2), wave(i, 5)]),
        metal: Rgb::new(0.2, 0.1, 0.05),
        metallic_roughness: Some(MetallicRoughness {
            texture: tex(|i| [0.0, ((i * 7 % 11) as f32) / 10.0, ((i * 5 % 11) as f32) / 10.0, 1.0])
                .expect("a texture"),
            base: Rgb::new(0.9, 0.8, 0.7),
            metallic: 0.8,
            roughness: 0.9,
        }),
        specular: None,
        normal: Some(NormalMap {
            texture: tex(|i| [((i * 3 % 11) as f32) / 10.0, ((i * 7 % 11) as f32) / 10.0, 0.9, 1.0])
                .expect("a texture"),
            scale: 0.8,
        }),
        emissive: tex(|i| [((i % 3) as f32) * 0.2, 0.1, 0.0, 1.0]),
        occlusion: Some(Occlusion {
            texture: tex(|i| [((i * 9 % 11) as f32) / 10.0, 0.0, 0.0, 1.0]).expect("a texture"),
            strength: 0.7,
        }),
        mask: Some(Mask { cutoff: 0.3, alpha: 0.9 }),
        blend: false,
        dissolve: None,
        coords: Coords::default(),
    }
}

/// [`every_map`] with the emission and occlusion on the second set and every texture but
/// the base colour through its own transform.
fn every_map_on_two_sets() -> Maps {
    let t = |set: usize, r: f32, s: [f32; 2]| TexCoord::from_gltf(set, [0.1, -0.3], r, s);
    Maps {
        coords: Coords {
            base_color: TexCoord::IDENTITY,
            metallic_roughness: t(0, 0.3, [2.0, 2.0]),
            specular: TexCoord::IDENTITY,
            normal: t(0, -1.0, [0.5, 1.5]),
            emissive: t(1, 2.0, [3.0, 3.0]),
            occlusion: t(1, 0.0, [1.0, 1.0]),
        },
        ..every_map()
    }
}

/// `object` with vertex colours and tangents made up from its positions.
fn coloured(object: &Object) -> Object {
    let mut o = object.clone();
    let mesh = Arc::make_mut(&mut o.mesh);
    let p = mesh.positions.clone();
    mesh.colors =
        Some(p.iter().map(|p| p.abs().min(Vec3::ONE).extend(0.5 + 0.5 * p.x.abs().min(1.0))).collect());
    let tangent =
        |p: &Vec3| Vec3::new(-p.z, 0.1, p.x).normalize_or(Vec3::X).extend(if p.y < 0.0 { -1.0 } else { 1.0 });
    mesh.tangents = Some(p.iter().map(tangent).collect());
    o
}

/// Every light of [`lights`] casting a shadow (hard and soft in turn), and their maps of the
/// teapot over a floor, built once.
fn shadowed_lights() -> (&'static [Light], &'static ShadowMaps) {
    static MAPS: OnceLock<(Vec<Light>, ShadowMaps)> = OnceLock::new();
    let (lights, maps) = MAPS.get_or_init(|| {
        let mut lights = lights();
        for (i, l) in lights.iter_mut().enumerate() {
            let softness = [0.0, 1.5, 0.6][i % 3];
            l.set_shadow(Some(Shadow { map_size: 64, softness, ..Shadow::default() }));
        }
        let floor_at = Transform::new(Mat4::from_scale(Vec3::splat(3.0))).expect("invertible");
        let floor = Object::new("floor", builtin::plane(4), floor_at);
        let teapot = Object::new("teapot", builtin::teapot(6), Transform::IDENTITY);
        let scene = Scene { objects: vec![floor, teapot], lights: lights.clone(), ..Scene::default() };
        let maps = ShadowMaps::build(&scene);
        (lights, maps)
    });
    // The maps shadow something and light something, so that lanes of one batch differ in V:
    // under the teapot in the sun's shadow, the floor's far corner lit.
    let sun = maps.map(0).expect("the first light's map");
    let l = -Vec3::new(-0.4, -1.0, -0.6).normalize();
    assert_eq!(sun.visibility_at(Vec3::new(0.1, 0.0, 0.1), Vec3::Y, l), 0.0);
    assert_eq!(sun.visibility_at(Vec3::new(-2.9, 0.0, 2.9), Vec3::Y, l), 1.0);
    (lights, maps)
}

#[test]
fn every_model_gives_the_same_bits_in_lanes_and_one_at_a_time_under_every_shading_model() {
    let mut rng = Random(0x9e37_79b9_7f4a_7c15);
    let env = Environment::procedural(32);
    for specular in [Specular::Phong, Specular::BlinnPhong] {
        for terms in [Terms::ALL, Terms { ambient: false, diffuse: true, specular: false }] {
            let phong = PhongIllumination { specular, terms };
            check_model(&format!("Phong {specular:?} {terms:?}"), &phong, &mut rng);
            check_model("mirror", &Mirror { env: env.base(), phong }, &mut rng);
            check_model("glossy", &Glossy { env: env.prefiltered(), phong }, &mut rng);
            for (fresnel, dispersion) in [(false, 0.0), (true, 0.05)] {
                let options = RefractOptions { phong, fresnel, dispersion };
                check_model("refraction", &Refraction { env: env.base(), options }, &mut rng);
            }
        }
        check_model("Gooch", &Gooch { highlight: Some(specular), ..Gooch::default() }, &mut rng);
        let spec = ToonSpecular { lobe: specular, threshold: 0.4 };
        let mut toon = Toon::default();
        toon.specular = Some(spec);
        check_model("toon", &toon, &mut rng);
        let mut soft = Toon::bands(4).expect("4 bands");
        soft.softness = 0.1;
        check_model("soft toon", &soft, &mut rng);
    }
    check_model("Gooch without a highlight", &Gooch { highlight: None, ..Gooch::default() }, &mut rng);
    let (one, eight) = (AtomicU64::new(0), AtomicU64::new(0));
    check_model("custom", &Counted { one: &one, eight: &eight }, &mut rng);
}

/// A model written outside the lighting crate through the public trait: the unclamped
/// Lambert term plus the Phong illumination model's specular term, counting how many points
/// each call of its `direct` evaluates.
struct Counted<'a> {
    one: &'a AtomicU64,
    eight: &'a AtomicU64,
}

impl ReflectionModel for Counted<'_> {
    fn ambient<L: Lane>(&self, material: &Material<L>, s_ambient: Rgb) -> Rgb<L> {
        material.ambient * Rgb::uniform(s_ambient)
    }

    fn direct<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>, light: &Incident<L>) -> Rgb<L> {
        let counter = if L::N == LANES { self.eight } else { self.one };
        counter.fetch_add(1, Ordering::Relaxed);
        let n_dot_l = surface.normal.dot(light.to_light);
        let specular = PhongIllumination {
            terms: Terms { ambient: false, diffuse: false, specular: true },
            ..Default::default()
        };
        material.diffuse * light.color * n_dot_l + specular.direct(material, surface, light)
    }
}

#[test]
fn the_renderer_evaluates_a_custom_model_through_its_trait_code_in_lanes() {
    // A lit sphere, drawn by `render_with_model` with the custom model: the renderer's
    // shaders call the model's own `direct`, eight points a call, under all three shading
    // models; and the image is the model's colour, as one point at a time computes it.
    let sphere = builtin::by_name("sphere", builtin::Detail::Triangles(2000)).expect("a built-in sphere");
    let light = Light::from(Directional::new(Vec3::new(-0.3, -0.5, -1.0), Rgb::WHITE));
    let cam = Camera { eye: Vec3::new(0.0, 0.0, 4.0), target: Vec3::ZERO, ..Camera::default() };
    let settings = RenderSettings { width: 64, height: 64, ..RenderSettings::default() };
    for shading in ShadingModel::ALL {
        let o = object(
            sphere.clone(),
            Transform::IDENTITY,
            Material::default(),
            shading,
            Specular::Phong,
            Terms::ALL,
        );
        let s = scene(vec![o], vec![light], Rgb::splat(0.1), cam);
        let (one, eight) = (AtomicU64::new(0), AtomicU64::new(0));
        let model = Counted { one: &one, eight: &eight };
        let fb = illume_raster::passes::render_with_model(
            &s,
            &settings,
            |_| Counted { one: &one, eight: &eight },
            None,
        )
        .expect("renders");
        let (one, eight) = (one.load(Ordering::Relaxed), eight.load(Ordering::Relaxed));
        assert!(eight > 20, "{shading:?}: {eight} calls for eight points, {one} for one");
        assert!(eight > 4 * one, "{shading:?}: {eight} calls for eight points, {one} for one");
        if shading == ShadingModel::Phong {
            // The centre pixel is the sphere's point nearest the eye, (0, 0, 1), normal +z.
            let image = fb.resolve(settings.grid());
            let c = image.pixels[32 * 64 + 32];
            let at = Vec3::new(0.0, 0.0, 1.0);
            let want =
                model.shade(&Material::default(), &Surface::new(at, at, cam.eye), &[light], Rgb::splat(0.1));
            assert!((c - want).max_channel().abs() < 0.02, "{c:?} vs {want:?}");
            assert!(c.r > 0.3, "lit");
        }
    }
}

/// Colour and depth bits of every sample of `fb`.
fn sample_bits(fb: &Framebuffer) -> Vec<u32> {
    let mut out = vec![];
    for y in 0..fb.height {
        for x in 0..fb.width {
            out.extend(bits(fb.sample(x, y)));
            out.push(fb.depth(x, y).to_bits());
        }
    }
    out
}

/// Triangles of a few pixels take the small-triangle path (two rows of four lanes); larger
/// ones rows of eight. Both give what the reference loop gives, bit for bit, through the
/// per-pixel sink (flat, Gouraud) and the packed lanes (Phong), opaque and blended: a teapot
/// and a sphere at sizes from under a pixel per triangle to tens of pixels, placed so that
/// triangles straddle tile edges, in targets whose last tile row and column are narrow.
#[test]
fn small_triangles_give_the_reference_loops_bits() {
    let lights = lights();
    let material = Material { shininess: 30.0, ..Material::default() };
    let model = PhongIllumination::default();
    let ctx = || ShadeContext::plain(&model, &material, &lights, Rgb::splat(0.1), Vec3::new(0.0, 1.0, 3.0));
    let background = bits(Rgb::splat(0.25));
    let meshes = [builtin::teapot(8), builtin::uv_sphere(48, 24)];
    let mut small_boxes = 0;
    for (m, mesh) in meshes.iter().enumerate() {
        // Target sizes with a narrow last tile row and column (64-sample tiles).
        for (w, h) in [(67, 66), (130, 97), (203, 131)] {
            for (dx, eye_z) in [(0.0, 3.0), (0.37, 9.0), (-0.21, 30.0)] {
                let cam = Camera {
                    eye: Vec3::new(dx, 1.0, eye_z),
                    target: Vec3::new(dx * 0.5, 0.4, 0.0),
                    ..Camera::default()
                };
                let clip_from_world = cam.clip_from_world(w as f32 / h as f32);
                let transform = Transform::IDENTITY;
                let projected: Vec<Vec3> =
                    mesh.positions.iter().map(|&p| clip_from_world.project_point3(p)).collect();
                small_boxes += mesh
                    .indices
                    .iter()
                    .filter(|t| {
                        let xs = t.map(|i| (projected[i as usize].x + 1.0) * 0.5 * w as f32);
                        xs.iter().fold(f32::MIN, |a, &b| a.max(b))
                            - xs.iter().fold(f32::MAX, |a, &b| a.min(b))
                            < 3.0
                    })
                    .count();
                for opacity in [1.0, 0.4] {
                    let params = DrawParams {
                        mesh,
                        transform: &transform,
                        clip_from_world,
                        cull_back_faces: false,
                        opacity,
                    };
                    let progress = Progress::new(0, None);
                    let case = format!("mesh {m}, {w}×{h}, eye ({dx}, 1, {eye_z}), opacity {opacity}");
                    let run = |draw: &dyn Fn(&mut Framebuffer)| {
                        let mut fb = Framebuffer::new(w, h, Rgb::splat(0.25));
                        draw(&mut fb);
                        sample_bits(&fb)
                    };
                    let flat = Flat { ctx: ctx() };
                    let fast = run(&|fb| pipeline::draw(fb, &flat, &params, &progress));
                    assert!(
                        fast == run(&|fb| pipeline::draw_scalar(fb, &flat, &params, &progress)),
                        "flat, {case}"
                    );
                    let gouraud = Gouraud { ctx: ctx(), two_sided: true };
                    let fast = run(&|fb| pipeline::draw(fb, &gouraud, &params, &progress));
                    assert!(
                        fast == run(&|fb| pipeline::draw_scalar(fb, &gouraud, &params, &progress)),
                        "Gouraud, {case}"
                    );
                    let phong = PhongShading { ctx: ctx() };
                    let fast = run(&|fb| pipeline::draw_lanes(fb, &phong, &params, &progress));
                    let drawn = fast.chunks(4).filter(|p| p[..3] != background).count();
                    assert!(drawn >= 10, "{case}: {drawn} samples drawn");
                    assert!(
                        fast == run(&|fb| pipeline::draw_scalar(fb, &phong, &params, &progress)),
                        "Phong, {case}"
                    );
                }
            }
        }
    }
    // Most of the draws are of triangles under three pixels wide: the small-triangle path.
    assert!(small_boxes > 20_000, "{small_boxes} triangles under 3 pixels wide");
}

/// An opaque draw's tile takes the triangles whose front the camera sees first, then those
/// whose back it sees. The image must still be one pass in submission order's, ties
/// included: here every triangle has a twin of the opposite winding at exactly the same
/// depths (the same corners), submitted before it or after it at random, in a grid of
/// quads across tiles and chunks (over 2,048 triangles). At every sample the first of the
/// two submitted must win, as in the reference loop: the front's colour where the front
/// came first, the back's (unlit by the key light) where it did.
#[test]
fn two_passes_keep_submission_order_at_exact_ties() {
    let mut rng = Random(0x005e_ed0f_0d3e);
    let n = 36u32;
    let (mut positions, mut normals) = (vec![], vec![]);
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f32 / n as f32 * 2.0 - 1.0, j as f32 / n as f32 * 2.0 - 1.0);
            // A gentle tilt and bumps, so that depths differ across the grid.
            positions.push(Vec3::new(x, y, 0.2 * x + 0.1 * (3.0 * y).sin()));
            normals.push(Vec3::new(-0.2, -0.3 * (3.0 * y).cos(), 1.0).normalize());
        }
    }
    let at = |i: u32, j: u32| j * (n + 1) + i;
    let mut indices = vec![];
    let mut back_first = 0;
    for j in 0..n {
        for i in 0..n {
            for tri in
                [[at(i, j), at(i + 1, j), at(i + 1, j + 1)], [at(i, j), at(i + 1, j + 1), at(i, j + 1)]]
            {
                let twin = [tri[0], tri[2], tri[1]];
                if rng.unit() < 0.5 {
                    indices.extend([twin, tri]);
                    back_first += 1;
                } else {
                    indices.extend([tri, twin]);
                }
            }
        }
    }
    assert!(indices.len() > 2 * 2048 && back_first > 500);
    let mesh = Mesh { positions, normals: Some(normals), indices, ..Mesh::default() };
    let lights = lights();
    let material = Material { shininess: 30.0, ..Material::default() };
    let model = PhongIllumination::default();
    let ctx = || ShadeContext::plain(&model, &material, &lights, Rgb::splat(0.1), Vec3::new(0.0, 0.0, 3.0));
    let (w, h) = (150, 131);
    let cam = Camera { eye: Vec3::new(0.0, 0.0, 3.0), target: Vec3::ZERO, ..Camera::default() };
    let clip_from_world = cam.clip_from_world(w as f32 / h as f32);
    let transform = Transform::IDENTITY;
    let params = DrawParams {
        mesh: &mesh,
        transform: &transform,
        clip_from_world,
        cull_back_faces: false,
        opacity: 1.0,
    };
    let progress = Progress::new(0, None);
    let run = |draw: &dyn Fn(&mut Framebuffer)| {
        let mut fb = Framebuffer::new(w, h, Rgb::splat(0.25));
        draw(&mut fb);
        sample_bits(&fb)
    };
    let flat = Flat { ctx: ctx() };
    let fast = run(&|fb| pipeline::draw(fb, &flat, &params, &progress));
    assert!(fast == run(&|fb| pipeline::draw_scalar(fb, &flat, &params, &progress)), "flat");
    let gouraud = Gouraud { ctx: ctx(), two_sided: true };
    let fast = run(&|fb| pipeline::draw(fb, &gouraud, &params, &progress));
    assert!(fast == run(&|fb| pipeline::draw_scalar(fb, &gouraud, &params, &progress)), "Gouraud");
    // Lit two-sided, a back face takes the vertex normals reversed, away from the lights in
    // front: the front faces alone (the twins culled) give other colours at the samples
    // where the back came first, so the test sees the tie rule. (Flat shading lights
    // either side with the face normal towards the camera: the same colour.)
    let culled = DrawParams { cull_back_faces: true, ..params };
    let fronts = run(&|fb| pipeline::draw(fb, &gouraud, &culled, &progress));
    let differ = fast.chunks(4).zip(fronts.chunks(4)).filter(|(a, b)| a[..3] != b[..3]).count();
    let drawn = fronts.chunks(4).filter(|p| p[3] != f32::INFINITY.to_bits()).count();
    assert!(differ > drawn / 4 && differ < drawn * 3 / 4, "{differ} of {drawn} samples show the back face");
    let phong = PhongShading { ctx: ctx() };
    let fast = run(&|fb| pipeline::draw_lanes(fb, &phong, &params, &progress));
    assert!(fast == run(&|fb| pipeline::draw_scalar(fb, &phong, &params, &progress)), "Phong");
}

/// An opaque draw leaves the setup of back faces inside every clip plane to the tiles,
/// which set up only those the front faces do not hide. Seen from inside, every face of a
/// sphere is a back face: here the eye is inside one, near enough to its wall for the near
/// plane to cut the faces on one side (those are set up at once, clipped), with a small
/// sphere inside seen from outside (front faces), its triangles submitted in turn with the
/// big one's. Flat, Gouraud and Phong shading, opaque and blended, give the reference
/// loop's bits, whose setup sets up every triangle before any tile; so do the stages run one
/// by one with the opaque draw's setup and then drawn blended, whose tiles merge the waiting
/// back faces and the set-up triangles back into submission order.
#[test]
fn back_faces_set_up_in_their_tiles_give_the_bits_of_setup_before_the_tiles() {
    let big = builtin::uv_sphere(48, 24);
    let small = builtin::uv_sphere(24, 12);
    let offset = big.positions.len() as u32;
    let mut positions = big.positions.clone();
    positions.extend(small.positions.iter().map(|&p| p * 0.12 + Vec3::new(0.75, 0.0, 0.05)));
    let mut normals = big.normals.clone().expect("the sphere has normals");
    normals.extend(small.normals.clone().expect("the sphere has normals"));
    let mut indices = vec![];
    let mut smalls = small.indices.iter().map(|t| t.map(|i| i + offset));
    for (k, &t) in big.indices.iter().enumerate() {
        indices.push(t);
        if k % 3 == 0 {
            indices.extend(smalls.next());
        }
    }
    indices.extend(smalls);
    let mesh = Mesh { positions, normals: Some(normals), indices, ..Mesh::default() };
    let lights = lights();
    let material = Material { shininess: 30.0, ..Material::default() };
    let model = PhongIllumination::default();
    let eye = Vec3::new(0.0, 0.0, 0.3);
    let ctx = || ShadeContext::plain(&model, &material, &lights, Rgb::splat(0.1), eye);
    let (w, h) = (130, 97);
    let cam =
        Camera { eye, target: Vec3::new(1.0, 0.0, 0.3), fov_y_deg: 60.0, near: 0.7, ..Camera::default() };
    let clip_from_world = cam.clip_from_world(w as f32 / h as f32);
    let transform = Transform::IDENTITY;
    let params = |opacity| DrawParams {
        mesh: &mesh,
        transform: &transform,
        clip_from_world,
        cull_back_faces: false,
        opacity,
    };
    let progress = Progress::new(0, None);
    let background = bits(Rgb::splat(0.25));
    let run = |draw: &dyn Fn(&mut Framebuffer)| {
        let mut fb = Framebuffer::new(w, h, Rgb::splat(0.25));
        draw(&mut fb);
        sample_bits(&fb)
    };
    let (flat, gouraud, phong) =
        (Flat { ctx: ctx() }, Gouraud { ctx: ctx(), two_sided: true }, PhongShading { ctx: ctx() });

    // What the opaque draw's setup leaves to the tiles (gathered into runs: the big
    // sphere's consecutive back faces, broken by the small one's front faces), and sets up
    // at once.
    let fb = Framebuffer::new(w, h, Rgb::splat(0.25));
    let opaque = params(1.0);
    let stages = pipeline::Stages::vertex(&fb, &phong, &opaque);
    let chunks = stages.setup_batch(&mesh.indices);
    let pending: usize = chunks.iter().map(|c| c.pending_len()).sum();
    let set_up: usize = chunks.iter().map(|c| c.set_up_len()).sum();
    assert!(pending > 300, "{pending} back faces wait for their tiles");
    let runs: usize = chunks.iter().map(|c| c.runs_len()).sum();
    assert!(runs > 0 && runs * 2 < pending, "{pending} waiting back faces in {runs} runs");
    assert!(set_up > 100, "{set_up} triangles set up at once (fronts, and clipped backs)");
    let blended = run(&|fb| stages.raster_packed(fb, &chunks, 0.4));
    assert!(
        blended == run(&|fb| pipeline::draw_scalar(fb, &phong, &params(0.4), &progress)),
        "Phong, the opaque draw's setup drawn blended"
    );

    for opacity in [1.0, 0.4] {
        let p = params(opacity);
        let fast = run(&|fb| pipeline::draw(fb, &flat, &p, &progress));
        assert!(fast == run(&|fb| pipeline::draw_scalar(fb, &flat, &p, &progress)), "flat, {opacity}");
        // Without maps the draw takes the position-only vertices: the same samples.
        let plain = FlatPlain { ctx: ctx() };
        assert!(fast == run(&|fb| pipeline::draw(fb, &plain, &p, &progress)), "flat, plain, {opacity}");
        assert!(
            fast == run(&|fb| pipeline::draw_scalar(fb, &plain, &p, &progress)),
            "flat, plain, scalar, {opacity}"
        );
        let fast = run(&|fb| pipeline::draw(fb, &gouraud, &p, &progress));
        assert!(fast == run(&|fb| pipeline::draw_scalar(fb, &gouraud, &p, &progress)), "Gouraud, {opacity}");
        let fast = run(&|fb| pipeline::draw_lanes(fb, &phong, &p, &progress));
        let drawn = fast.chunks(4).filter(|s| s[..3] != background).count();
        assert!(drawn > (w * h) as usize * 3 / 4, "{drawn} samples drawn, opacity {opacity}");
        assert!(fast == run(&|fb| pipeline::draw_scalar(fb, &phong, &p, &progress)), "Phong, {opacity}");
    }
}
