//! Every figure of the lecture gives the same bits on every instruction set the pixel loops
//! run on (`illume_raster::simd::Simd`): the portable lanes and, where the CPU has it, AVX2.
//!
//! The instruction set is chosen per process, so this file is a test binary of its own with
//! one test, which switches it between renders.

use illume_gallery::{Options, FIGURES};
use illume_raster::simd::Simd;

#[test]
fn every_figure_is_the_same_bits_on_every_instruction_set() {
    let available: Vec<Simd> = Simd::ALL.into_iter().filter(|s| s.available()).collect();
    if available.len() < 2 {
        eprintln!("this CPU has only the portable lanes: nothing to compare");
        return;
    }
    let opts = Options { panel_width: 64, panel_height: 48, samples: 4 };
    for spec in FIGURES {
        let renders: Vec<_> = available
            .iter()
            .map(|simd| {
                simd.set().unwrap();
                spec.render(&opts, &|| {}).unwrap()
            })
            .collect();
        for (simd, other) in available.iter().zip(&renders).skip(1) {
            for (a, b) in renders[0].panels.iter().zip(&other.panels) {
                let bits = |p: &illume_gallery::Panel| {
                    p.image.pixels.iter().flat_map(|c| [c.r, c.g, c.b].map(f32::to_bits)).collect::<Vec<_>>()
                };
                assert!(
                    bits(a) == bits(b),
                    "{} panel '{}': {} differs from portable",
                    spec.id,
                    a.label,
                    simd.name()
                );
            }
        }
    }
    Simd::best().set().unwrap();
}
