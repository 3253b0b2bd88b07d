//! Criterion benches of the pipeline's hot parts, on the scene of `illume bench`'s standard
//! case: the teapot at about 70,000 triangles covering about 20% of a 1920×1080 frame, a
//! directional and a point light, Blinn-Phong highlights, one sample per pixel.
//!
//! | group | what one iteration does | threads |
//! |---|---|---|
//! | `vertex` | the vertex stage of every mesh vertex, per shading model | all |
//! | `setup` | triangle setup (reject, cull, clip, edge functions, face stage, tile lists) of every triangle, chunk after chunk | one |
//! | `bin` | binning (the counting sort by tile) of every set-up chunk | one |
//! | `raster` | the tile raster of every set-up triangle into a cleared frame, per shading model | all |
//! | `fragment` | the per-pixel shading of 4096 fragments: Phong shading of Blinn-Phong from packed attribute lanes (what the renderer does) and one at a time; Gouraud's colour interpolation | one |
//! | `frame` | a whole frame, as `illume bench` times it (clear, draw, resolve) | all |
//! | `shadow` | the shadow-map lookup (`V`, default settings: 2048 texels, softness 1) at every vertex of the teapot, eight at a time where n·l > 0 (as the Phong illumination model asks for it), under the directional key and under the point fill (a cube map) | one |
//!
//! Run with `cargo bench -p illume-raster`; throughputs are per triangle or per fragment.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use illume_lighting::Shadow;
use illume_lighting::{Directional, Light, PhongIllumination, Point, Reflection, Rgb, Specular, Terms};
use illume_raster::pipeline::{Chunk, DrawParams, Stages, CHUNK};
use illume_raster::shading::{
    Flat, Gouraud, GouraudColor, LaneShader, PhongShading, PositionNormal, ShadeContext, Shader, ATTRIBUTES,
};
use illume_raster::shadow::ShadowMaps;
use illume_raster::simd::{F32x8, Lane, Vec3x8, Vector};
use illume_raster::{render_into, render_samples, Canvas, Framebuffer, Image, RenderSettings};
use illume_scene::builtin::{self, Detail};
use illume_scene::{Camera, Scene, ShadingModel};
use std::hint::black_box;

const WIDTH: u32 = 1920;
const HEIGHT: u32 = 1080;

/// The standard scene, its camera moved until the teapot covers about 20% of the frame.
fn scene() -> Scene {
    let mesh = builtin::by_name("teapot", Detail::Triangles(70_000)).expect("the teapot is built in");
    let mut scene = Scene::single("teapot", mesh);
    scene.lights = vec![
        Light::from(Directional::new(glam::Vec3::new(0.5, -0.8, -0.6), Rgb::new(0.7, 0.68, 0.62))),
        Light::from(Point::new(glam::Vec3::new(3.0, 1.0, 2.5), Rgb::new(0.25, 0.3, 0.4))),
    ];
    for o in &mut scene.objects {
        o.reflection =
            Reflection::Phong(PhongIllumination { specular: Specular::BlinnPhong, terms: Terms::ALL });
    }
    let aspect = WIDTH as f32 / HEIGHT as f32;
    let mut camera = scene.camera_or_framing(aspect);
    let probe = RenderSettings { width: 480, height: 270, ..RenderSettings::default() };
    for _ in 0..4 {
        scene.camera = Some(camera);
        let fb = render_samples(&scene, &probe, None).expect("the bench scene renders");
        let (hit, all) = fb.tiles().iter().fold((0usize, 0usize), |(h, a), t| {
            (h + t.depth().iter().filter(|d| d.is_finite()).count(), a + t.depth().len())
        });
        let coverage = hit as f32 / all as f32;
        if coverage <= 0.0 || (coverage - 0.2).abs() < 0.005 {
            break;
        }
        let scale = (coverage / 0.2).sqrt();
        let offset = camera.eye - camera.target;
        let d = offset.length() * scale;
        let radius = scene.bounds().radius();
        camera = Camera {
            eye: camera.target + offset * scale,
            near: (d - 1.5 * radius).max(d * 1e-3),
            far: d + 1.5 * radius,
            ..camera
        };
    }
    scene.camera = Some(camera);
    scene
}

struct Fixture {
    scene: Scene,
    clip_from_world: glam::Mat4,
    eye: glam::Vec3,
    model: PhongIllumination,
}

impl Fixture {
    fn new() -> Fixture {
        let scene = scene();
        let camera = scene.camera.expect("set by scene()");
        let model = *scene.objects[0].reflection.phong().expect("Blinn-Phong");
        Fixture {
            clip_from_world: camera.clip_from_world(WIDTH as f32 / HEIGHT as f32),
            eye: camera.eye,
            scene,
            model,
        }
    }

    fn ctx(&self) -> ShadeContext<'_, PhongIllumination> {
        let o = &self.scene.objects[0];
        ShadeContext::plain(&self.model, &o.material, &self.scene.lights, self.scene.ambient, self.eye)
    }

    fn params(&self) -> DrawParams<'_> {
        let o = &self.scene.objects[0];
        DrawParams {
            mesh: &o.mesh,
            transform: &o.transform,
            clip_from_world: self.clip_from_world,
            cull_back_faces: false,
            opacity: 1.0,
        }
    }

    fn framebuffer(&self) -> Framebuffer {
        Framebuffer::new(WIDTH as i32, HEIGHT as i32, Rgb::BLACK)
    }
}

/// The vertex stage and the tile raster of one shading model.
fn per_shader<S: Shader>(
    c: &mut Criterion,
    f: &Fixture,
    name: &str,
    shader: &S,
    raster: impl Fn(&Stages<S>, &mut Framebuffer, &[Chunk<S>]),
) {
    let params = f.params();
    let fb = f.framebuffer();
    let vertices = params.mesh.positions.len() as u64;
    let triangles = params.mesh.indices.len() as u64;

    let mut g = c.benchmark_group("vertex");
    g.throughput(Throughput::Elements(vertices));
    g.bench_function(name, |b| b.iter(|| black_box(Stages::vertex(&fb, shader, &params))));
    g.finish();

    let stages = Stages::vertex(&fb, shader, &params);
    let batches: Vec<_> = illume_raster::pipeline::batches(&params.mesh.indices).collect();
    let chunks: Vec<Vec<_>> = batches.iter().map(|t| stages.setup_batch(t)).collect();
    let mut g = c.benchmark_group("raster");
    g.throughput(Throughput::Elements(triangles));
    g.bench_function(name, |b| {
        b.iter_batched_ref(
            || f.framebuffer(),
            |fb| {
                for c in &chunks {
                    raster(&stages, fb, c);
                }
            },
            BatchSize::PerIteration,
        )
    });
    g.finish();
}

fn stages(c: &mut Criterion) {
    let f = Fixture::new();
    let ctx = f.ctx();
    // The shaders `illume render` uses for the Phong illumination model.
    per_shader(c, &f, "flat", &Flat { ctx }, |s, fb, c| s.raster(fb, c, 1.0));
    per_shader(c, &f, "gouraud", &Gouraud { ctx, two_sided: true }, |s, fb, c| s.raster(fb, c, 1.0));
    per_shader(c, &f, "phong", &PhongShading { ctx }, |s, fb, c| s.raster_packed(fb, c, 1.0));

    // Setup and binning of every triangle, one thread, with the Phong shader's varyings.
    let params = f.params();
    let fb = f.framebuffer();
    let shader = PhongShading { ctx };
    let stages = Stages::vertex(&fb, &shader, &params);
    let tris = &params.mesh.indices;
    let mut g = c.benchmark_group("setup");
    g.throughput(Throughput::Elements(tris.len() as u64));
    g.bench_function("phong", |b| {
        b.iter(|| tris.chunks(CHUNK).map(|t| black_box(stages.setup(t)).len()).sum::<usize>())
    });
    g.finish();
    let mut g = c.benchmark_group("bin");
    g.throughput(Throughput::Elements(tris.len() as u64));
    g.bench_function("phong", |b| {
        b.iter_batched(
            || tris.chunks(CHUNK).map(|t| stages.setup(t)).collect::<Vec<_>>(),
            |unbinned| unbinned.into_iter().map(|u| stages.bin(u)).collect::<Vec<_>>(),
            BatchSize::LargeInput,
        )
    });
    g.finish();
}

/// 4096 fragments spread over 64 triangles of the teapot's front, as the raster hands them
/// to the fragment stage.
fn fragments(c: &mut Criterion) {
    let f = Fixture::new();
    let ctx = f.ctx();
    let o = &f.scene.objects[0];
    let normals = o.mesh.normals.as_deref().expect("the teapot has normals");
    let corners: Vec<[PositionNormal; 3]> = o
        .mesh
        .indices
        .iter()
        .step_by(o.mesh.indices.len() / 64)
        .take(64)
        .map(|t| {
            t.map(|i| PositionNormal {
                position: o.transform.point(o.mesh.positions[i as usize]),
                normal: o.transform.normal(normals[i as usize]),
            })
        })
        .collect();
    let colors: Vec<[GouraudColor; 3]> = corners
        .iter()
        .map(|c| c.map(|v| GouraudColor { color: ctx.shade::<f32>(v.position, v.normal), alpha: 1.0 }))
        .collect();
    // Barycentric coordinates on a regular grid inside the triangle.
    let weights: Vec<[f32; 3]> = (0..64)
        .map(|k| {
            let (u, v) = ((k % 8) as f32 / 8.0 + 0.03, (k / 8) as f32 / 8.0 + 0.02);
            let (u, v) = if u + v > 1.0 { (1.0 - u, 1.0 - v) } else { (u, v) };
            [1.0 - u - v, u, v]
        })
        .collect();
    let lanes = PhongShading { ctx };
    let count = corners.len() * weights.len();
    let mut out = vec![Rgb::BLACK; count];

    let mut g = c.benchmark_group("fragment");
    g.throughput(Throughput::Elements(count as u64));
    // The packed path: attributes interpolated eight at a time, then shaded eight at a time.
    let attrs: Vec<[F32x8; ATTRIBUTES]> = corners
        .iter()
        .flat_map(|c| {
            weights.chunks(8).map(|w| {
                let b = [0, 1, 2].map(|i| F32x8::new(std::array::from_fn(|k| w[k][i])));
                lanes.attributes(&(), c, b)
            })
        })
        .collect();
    g.bench_function("phong packed lanes", |b| {
        b.iter(|| {
            for (a, o) in attrs.iter().zip(out.chunks_mut(8)) {
                let c = lanes.shade_lanes(*a).map(|v| v.to_array());
                for (k, o) in o.iter_mut().enumerate() {
                    *o = Rgb::new(c[0][k], c[1][k], c[2][k]);
                }
            }
            black_box(&out);
        })
    });
    let scalar = PhongShading { ctx };
    g.bench_function("phong scalar", |b| {
        b.iter(|| {
            let mut k = 0;
            for c in &corners {
                for &w in &weights {
                    out[k] = scalar.fragment(&(), c, w);
                    k += 1;
                }
            }
            black_box(&out);
        })
    });
    let gouraud = Gouraud { ctx, two_sided: true };
    g.bench_function("gouraud", |b| {
        b.iter(|| {
            let mut k = 0;
            for c in &colors {
                for &w in &weights {
                    out[k] = gouraud.fragment(&(), c, w);
                    k += 1;
                }
            }
            black_box(&out);
        })
    });
    g.finish();
}

/// Eight lanes of `(position, normal, direction to the light)` at every vertex of the
/// teapot (the last group padded with the first vertex).
fn lookup_points(scene: &Scene, light: &Light) -> Vec<(Vec3x8, Vec3x8, Vec3x8)> {
    let o = &scene.objects[0];
    let mesh = illume_scene::normals::ensure_normals((*o.mesh).clone());
    let normals = mesh.normals.expect("ensured");
    let n = o.mesh.positions.len();
    let lane = |g: usize, k: usize| (g * 8 + k) % n;
    (0..n.div_ceil(8))
        .map(|g| {
            let at = |f: &dyn Fn(usize) -> glam::Vec3| {
                Vec3x8::new(
                    F32x8::from_fn(|k| f(k).x),
                    F32x8::from_fn(|k| f(k).y),
                    F32x8::from_fn(|k| f(k).z),
                )
            };
            let p = |k: usize| o.transform.point(o.mesh.positions[lane(g, k)]);
            let nn = |k: usize| o.transform.normal(normals[lane(g, k)]).normalize();
            let l = |k: usize| light.incident(p(k)).map_or(glam::Vec3::Z, |i| i.to_light);
            (at(&p), at(&nn), at(&l))
        })
        .collect()
}

fn shadows(c: &mut Criterion) {
    let mut scene = Fixture::new().scene;
    for l in &mut scene.lights {
        l.set_shadow(Some(Shadow::default()));
    }
    let maps = ShadowMaps::build(&scene);
    let mut g = c.benchmark_group("shadow");
    for (index, name) in [(0, "directional"), (1, "point")] {
        let light = scene.lights[index];
        let points = lookup_points(&scene, &light);
        let map = maps.map(index).expect("every light casts");
        g.throughput(Throughput::Elements(points.len() as u64 * 8));
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut sum = F32x8::splat(0.0);
                for (p, n, l) in &points {
                    // As the Phong illumination model asks: where n·l > 0, and no lookup
                    // where no lane faces the light.
                    let wanted = n.dot(*l).gt(F32x8::splat(0.0));
                    if F32x8::any(wanted) {
                        sum += map.visibility::<F32x8>(*p, *n, *l, wanted);
                    }
                }
                black_box(sum)
            })
        });
    }
    g.finish();
}

fn frames(c: &mut Criterion) {
    let f = Fixture::new();
    let settings = RenderSettings { width: WIDTH, height: HEIGHT, samples: 1, ..RenderSettings::default() };
    let mut g = c.benchmark_group("frame");
    g.sample_size(20);
    for s in ShadingModel::ALL {
        let mut scene = f.scene.clone();
        scene.objects.iter_mut().for_each(|o| o.shading = s);
        let mut fb = Canvas::new();
        let mut image = Image { width: 0, height: 0, pixels: Vec::new() };
        g.bench_function(s.name(), |b| {
            b.iter(|| render_into(&scene, &settings, &mut fb, &mut image).expect("renders"))
        });
    }
    g.finish();
}

criterion_group!(benches, stages, fragments, shadows, frames);
criterion_main!(benches);
