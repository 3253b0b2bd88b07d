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
