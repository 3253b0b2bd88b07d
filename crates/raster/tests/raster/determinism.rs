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
