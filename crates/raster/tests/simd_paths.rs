//! The same image, bit for bit, on every instruction set the pixel loops run on
//! ([`Simd`]): the portable lanes and, where the CPU has it, AVX2. The scenes cover each
//! shading model, textures (a base colour per pixel, vertex and face), alpha masks and
//! blending, shadow maps, the environment models and triangles large enough for the exact
//! 64-bit loop.
//!
//! The instruction set is chosen per process, so this file is a test binary of its own with
//! one test, which switches it between renders.

use illume_lighting::environment::Environment;
use illume_lighting::texture::{Maps, Mask, Sampler, Texture};
use illume_lighting::{PhongIllumination, Reflection, RefractOptions, Rgb};
use illume_raster::simd::Simd;
use illume_raster::{render, RenderSettings};
use illume_scene::{Background, Scene, ShadingModel};
use std::sync::Arc;

fn scenes() -> Vec<(&'static str, Scene, RenderSettings)> {
    let small = RenderSettings { width: 120, height: 90, samples: 4, ..RenderSettings::default() };
    // Large enough that the floor's triangles take the exact 64-bit loop.
    let large = RenderSettings { width: 640, height: 480, samples: 1, ..RenderSettings::default() };
    let mut out =
        vec![("showcase", Scene::showcase(), large), ("showcase 4 samples", Scene::showcase(), small)];
    for shading in ShadingModel::ALL {
        let mut scene = Scene::showcase();
        for o in &mut scene.objects {
            o.shading = shading;
        }
        out.push(("each shading model", scene, small));
    }
    let texels = (0..32 * 32)
        .map(|i| [(i % 32) as f32 / 31.0, (i / 32) as f32 / 31.0, 0.5, (i % 7) as f32 / 6.0])
        .collect();
    let texture = Arc::new(Texture::new(32, 32, texels, Sampler::default()).unwrap());
    let mut textured = Scene::showcase();
    for (k, o) in textured.objects.iter_mut().enumerate() {
        o.maps = Maps { base_color: Some(texture.clone()), metal: Rgb::splat(0.1), ..Maps::default() };
        o.shading = ShadingModel::ALL[k % 3];
    }
    out.push(("textured", textured.clone(), small));
    // The texture's alpha blended per fragment.
    let mut blended = textured;
    for o in &mut blended.objects {
        o.maps.blend = true;
    }
    out.push(("blended per fragment", blended.clone(), small));
    // And cut out where it is below one half (glTF's alphaMode MASK).
    let mut masked = blended;
    for o in &mut masked.objects {
        o.maps.blend = false;
        o.maps.mask = Some(Mask { cutoff: 0.5, alpha: 1.0 });
    }
    out.push(("alpha mask", masked, small));
    let mut environment = Scene::showcase();
    environment.environment = Some(Arc::new(Environment::procedural(32)));
    environment.background = Some(Background::Environment);
    environment.objects[0].reflection = Reflection::Glossy(PhongIllumination::default());
    environment.objects[1].reflection =
        Reflection::Refract(RefractOptions { fresnel: true, dispersion: 0.03, ..Default::default() });
    environment.objects[1].material.opacity = 0.6;
    out.push(("environment and transparency", environment, small));
    out
}

#[test]
fn every_instruction_set_gives_the_same_bits() {
    let available: Vec<Simd> = Simd::ALL.into_iter().filter(|s| s.available()).collect();
    if available.len() < 2 {
        eprintln!("this CPU has only the portable lanes: nothing to compare");
        return;
    }
    for (name, scene, settings) in scenes() {
        let bits = |simd: Simd| {
            simd.set().unwrap();
            let image = render(&scene, &settings).unwrap();
            image.pixels.iter().flat_map(|c| [c.r, c.g, c.b].map(f32::to_bits)).collect::<Vec<u32>>()
        };
        let portable = bits(Simd::Portable);
        for &simd in &available[1..] {
            let other = bits(simd);
            let differ = portable.iter().zip(&other).filter(|(a, b)| a != b).count();
            assert!(differ == 0, "{name}: {differ} channels differ between portable and {}", simd.name());
        }
    }
    Simd::best().set().unwrap();
}

#[test]
fn an_instruction_set_the_cpu_lacks_is_refused() {
    // The portable lanes run everywhere; whatever is not available is refused (and so
    // changes nothing: the other test of this file switches between the available ones).
    assert!(Simd::Portable.available());
    assert!(Simd::best().available());
    for simd in Simd::ALL {
        if !simd.available() {
            assert_eq!(simd.set(), Err(simd));
        }
    }
    assert_eq!(Simd::from_name("avx2"), Some(Simd::Avx2));
    assert_eq!(Simd::from_name("portable"), Some(Simd::Portable));
    assert_eq!(Simd::from_name("sse9"), None);
}
