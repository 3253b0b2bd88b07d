//! The same inputs give the same image at any thread count.

use illume_raster::{output, render, RenderSettings};
use illume_scene::Scene;

#[test]
fn same_png_bytes_with_one_and_several_threads() {
    let scene = Scene::showcase();
    let settings = RenderSettings { width: 200, height: 150, samples: 4, ..RenderSettings::default() };
    let bytes = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let img = pool.install(|| render(&scene, &settings).unwrap());
        output::encode(&img, output::Format::Png8, output::Encoding::Srgb).unwrap()
    };
    let one = bytes(1);
    for n in [2, 3, 8] {
        assert!(one == bytes(n), "{n} threads differ from 1");
    }
}

#[test]
fn environment_models_transparency_and_the_prefilter_do_not_depend_on_threads() {
    use illume_lighting::environment::Environment;
    use illume_lighting::{PhongIllumination, Reflection, RefractOptions};
    use illume_scene::Background;
    use std::sync::Arc;
    let settings = RenderSettings { width: 96, height: 72, samples: 4, ..RenderSettings::default() };
    let bytes = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            // A fresh environment per run, so the pre-filter runs on this pool too.
            let mut scene = Scene::showcase();
            scene.environment = Some(Arc::new(Environment::procedural(32)));
            scene.background = Some(Background::Environment);
            scene.objects[0].reflection = Reflection::Glossy(PhongIllumination::default());
            scene.objects[1].reflection =
                Reflection::Refract(RefractOptions { fresnel: true, dispersion: 0.03, ..Default::default() });
            scene.objects[1].material.opacity = 0.6;
            let img = render(&scene, &settings).unwrap();
            output::encode(&img, output::Format::Png8, output::Encoding::Srgb).unwrap()
        })
    };
    let one = bytes(1);
    for n in [2, 5] {
        assert!(one == bytes(n), "{n} threads differ from 1");
    }
}

#[test]
fn frame_after_frame_into_one_framebuffer_gives_what_a_fresh_render_gives() {
    // `render_into` reuses the framebuffer and clears only the tiles that were drawn into
    // (or filled) since their last clear: a frame must not show anything of the one before,
    // whether the camera, the background colour, the skybox or the outlines change.
    use illume_raster::{render_into, Canvas, Image};
    use illume_scene::{Background, Camera};
    let base = Scene::showcase();
    let settings = RenderSettings { width: 160, height: 96, samples: 1, ..RenderSettings::default() };
    let framing = base.camera_or_framing(160.0 / 96.0);
    let moved = Camera { eye: framing.eye + glam::Vec3::new(2.5, 0.8, 0.0), ..framing };
    let mut frames = vec![];
    for (camera, background, sky, cel) in [
        (framing, settings.background, false, false),
        (moved, settings.background, false, false),
        (moved, illume_lighting::Rgb::new(0.3, 0.1, 0.0), false, false),
        (framing, settings.background, true, false),
        (moved, settings.background, false, false),
        (framing, settings.background, false, true),
        (moved, settings.background, false, true),
        (framing, settings.background, false, false),
    ] {
        let mut scene = base.clone();
        scene.camera = Some(camera);
        scene.background = sky.then_some(Background::Environment);
        if cel {
            scene.objects[0].reflection = illume_lighting::Reflection::Cel(Default::default());
        }
        frames.push((scene, RenderSettings { background, ..settings }));
    }
    let mut fb = Canvas::new();
    let mut image = Image { width: 0, height: 0, pixels: Vec::new() };
    for (i, (scene, settings)) in frames.iter().enumerate() {
        render_into(scene, settings, &mut fb, &mut image).unwrap();
        let fresh = render(scene, settings).unwrap();
        assert!(image == fresh, "frame {i} differs from a fresh render");
    }
}

#[test]
fn the_vertex_stage_per_batch_gives_the_image_of_the_vertex_stage_of_the_whole_mesh() {
    // A mesh of more than one batch draws with the vertex stage run per batch, for the
    // vertices each batch uses (so nothing per vertex outlives its batch). The reference here
    // runs it once for the whole mesh, then sets up and rasterizes the same batches.
    use illume_lighting::{Light, Material, PhongIllumination, Rgb};
    use illume_raster::pipeline::{self, DrawParams, Progress, Stages};
    use illume_raster::shading::{Gouraud, PhongShading, ShadeContext};
    use illume_raster::Framebuffer;
    use illume_scene::{builtin, Camera, Transform};
    let mesh = builtin::uv_sphere(820, 410);
    let cam = Camera {
        eye: glam::Vec3::new(0.0, 0.3, 3.0),
        target: glam::Vec3::ZERO,
        fov_y_deg: 40.0,
        ..Camera::default()
    };
    let (w, h) = (160, 120);
    let params = DrawParams {
        mesh: &mesh,
        transform: &Transform::IDENTITY,
        clip_from_world: cam.clip_from_world(w as f32 / h as f32),
        cull_back_faces: true,
        opacity: 1.0,
    };
    let model = PhongIllumination::default();
    let material = Material::default();
    let lights =
        [Light::from(illume_lighting::Directional::new(glam::Vec3::new(-1.0, -1.0, -1.0), Rgb::WHITE))];
    let ctx = ShadeContext::plain(&model, &material, &lights, Rgb::splat(0.1), cam.eye);
    let progress = Progress::new(0, None);
    let batched = |f: &dyn Fn(&mut Framebuffer)| {
        let mut fb = Framebuffer::new(w, h, Rgb::BLACK);
        f(&mut fb);
        fb.colors()
    };
    let gouraud = Gouraud { ctx, two_sided: false };
    let phong = PhongShading { ctx };
    assert!(
        Stages::<Gouraud<PhongIllumination>>::per_batch(&mesh)
            && Stages::<PhongShading<PhongIllumination>>::per_batch(&mesh),
        "drawn per batch"
    );
    let whole_gouraud = batched(&|fb| {
        let stages = Stages::vertex(fb, &gouraud, &params);
        for batch in pipeline::batches(&mesh.indices) {
            let chunks = stages.setup_batch(batch);
            stages.raster(fb, &chunks, 1.0);
        }
    });
    let whole_phong = batched(&|fb| {
        let stages = Stages::vertex(fb, &phong, &params);
        for batch in pipeline::batches(&mesh.indices) {
            let chunks = stages.setup_batch(batch);
            stages.raster_packed(fb, &chunks, 1.0);
        }
    });
    assert!(whole_phong.iter().filter(|c| **c != Rgb::BLACK).count() > 5000, "the sphere is drawn");
    assert!(batched(&|fb| pipeline::draw(fb, &gouraud, &params, &progress)) == whole_gouraud, "Gouraud");
    assert!(batched(&|fb| pipeline::draw_lanes(fb, &phong, &params, &progress)) == whole_phong, "Phong");
}

#[test]
fn textured_objects_do_not_depend_on_threads() {
    use illume_lighting::texture::{Maps, Sampler, Texture};
    use illume_lighting::Rgb;
    use illume_scene::ShadingModel;
    use std::sync::Arc;
    let texels = (0..32 * 32).map(|i| [(i % 32) as f32 / 31.0, (i / 32) as f32 / 31.0, 0.5, 1.0]).collect();
    let texture = Arc::new(Texture::new(32, 32, texels, Sampler::default()).unwrap());
    let settings = RenderSettings { width: 120, height: 90, samples: 4, ..RenderSettings::default() };
    let bytes = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let mut scene = Scene::showcase();
        for (k, o) in scene.objects.iter_mut().enumerate() {
            o.maps = Maps { base_color: Some(texture.clone()), metal: Rgb::splat(0.1), ..Maps::default() };
            o.shading = ShadingModel::ALL[k % 3];
        }
        let img = pool.install(|| render(&scene, &settings).unwrap());
        output::encode(&img, output::Format::Png8, output::Encoding::Srgb).unwrap()
    };
    let one = bytes(1);
    for n in [2, 7] {
        assert!(one == bytes(n), "{n} threads differ from 1");
    }
}
