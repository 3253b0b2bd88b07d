//! Non-photorealistic models: the teapot under the Phong illumination model, Gooch's
//! cool-to-warm tones, toon bands, and cel shading (toon bands and outlines).
//!
//! ```text
//! Gooch  Color = w·k_warm + (1 − w)·k_cool,  w = (1 + n·l)/2,
//!        k_cool = (0, 0, b) + α·M_d,  k_warm = (y, y, 0) + β·M_d   (b = y = 0.4, α = 0.2, β = 0.6)
//! toon   diffuse in discrete steps: band k of n·l, level k/(N − 1)
//! cel    toon, and the detected edges coloured (the renderer's outline pass)
//! ```

use super::{beauty, material, panel};
use crate::{FigureSpec, Options, Panel};
use glam::Vec3;
use illume_lighting::{Directional, Gooch, PhongIllumination, Reflection, Rgb, Toon};
use illume_scene::builtin::{self, Detail};
use illume_scene::{InputError, Scene};

/// The figure.
pub const NPR: FigureSpec = FigureSpec {
    id: "gooch-toon-cel",
    title: "Gooch, toon and cel shading",
    caption: "Non-photorealistic reflection models on the teapot, one light. Phong illumination for \
              reference; Gooch blends between a cool and a warm colour, warm facing the light \
              (w = (1 + n.l)/2, the paper's b = y = 0.4, alpha = 0.2, beta = 0.6); toon shading \
              draws diffuse light in discrete steps (3 bands) with a hard specular band; cel \
              shading is toon shading with its edges detected and coloured: silhouettes, creases \
              and borders.",
    columns: 4,
    panel_count: 4,
    build,
};

/// The teapot under one key light, lit by `reflection`.
pub fn teapot(reflection: Reflection) -> Scene {
    let mesh = builtin::by_name("teapot", Detail::Default).expect("built in");
    let mut scene = Scene::single("teapot", mesh);
    scene.lights = vec![Directional::new(Vec3::new(0.85, -0.45, -0.25), Rgb::splat(0.9)).into()];
    scene.ambient = Rgb::splat(0.12);
    for o in &mut scene.objects {
        o.material = material(Rgb::new(0.75, 0.35, 0.2), 0.6, 40.0);
        o.reflection = reflection;
    }
    scene
}

fn build(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let toon = |n| Reflection::Toon(Toon::bands(n).expect("a valid band count"));
    let cel = Reflection::Cel(Toon::bands(3).expect("a valid band count"));
    Ok(vec![
        panel(
            "Phong illumination",
            beauty(&teapot(Reflection::Phong(PhongIllumination::default())), opts)?,
            tick,
        ),
        panel("Gooch, w = (1 + n.l)/2", beauty(&teapot(Reflection::Gooch(Gooch::default())), opts)?, tick),
        panel("toon, 3 bands", beauty(&teapot(toon(3)), opts)?, tick),
        panel("cel: toon + outlines", beauty(&teapot(cel), opts)?, tick),
    ])
}
