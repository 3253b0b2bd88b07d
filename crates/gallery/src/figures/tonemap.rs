//! Exposure and tone mapping: one scene lit far beyond 1 (a sun of 3 and a warm point light
//! of 20 at inverse-square falloff, as a glTF in real units gives), encoded for the display by
//! each operator of [`illume_lighting::tonemap`].
//!
//! ```text
//! exposure   c' = c · 2^EV
//! none       clamp(c', 0, 1): the lecture's, which loses everything above 1
//! reinhard   c' / (1 + c')
//! aces, khronos-neutral, agx: film-like curves with a shoulder
//! ```
//!
//! Each panel is the same linear render, mapped by [`Display::map`] before the sheet
//! applies the sRGB curve.

use super::{beauty, panel};
use crate::figures::lights::stage;
use crate::{FigureSpec, Options, Panel};
use glam::Vec3;
use illume_lighting::{Attenuation, Directional, Display, Point, Rgb, ToneMap};
use illume_scene::InputError;

/// The tone-mapping figure.
pub const TONE_MAPPING: FigureSpec = FigureSpec {
    id: "tone-mapping",
    title: "Exposure and tone mapping",
    caption: "Shading is linear and unbounded; a display is not. The same scene, lit far beyond 1 \
              (a sun of 3 and a point light of 20 falling off as 1/d^2, as real light units give), \
              encoded by each operator: none (the lecture's clamp, at exposure 0 and -2 EV), \
              Reinhard c/(1+c), the ACES fit, Khronos PBR Neutral and AgX.",
    columns: 3,
    panel_count: 6,
    build: build_panels,
};

/// The panels: (label, exposure in EV, operator).
pub const PANELS: [(&str, f32, ToneMap); 6] = [
    ("none (clamp), 0 EV", 0.0, ToneMap::None),
    ("none (clamp), -2 EV", -2.0, ToneMap::None),
    ("reinhard", 0.0, ToneMap::Reinhard),
    ("aces", 0.0, ToneMap::Aces),
    ("khronos-neutral", 0.0, ToneMap::KhronosNeutral),
    ("agx", 0.0, ToneMap::Agx),
];

fn build_panels(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let sun = Directional::new(Vec3::new(0.45, -1.0, -0.55), Rgb::splat(3.0));
    let lamp = Point {
        attenuation: Attenuation::InverseSquare { range: None },
        ..Point::new(Vec3::new(1.5, 1.5, 1.4), Rgb::new(20.0, 14.0, 8.0))
    };
    let linear = beauty(&stage(vec![sun.into(), lamp.into()]), opts)?;
    Ok(PANELS
        .iter()
        .map(|&(label, ev, op)| {
            let mut image = linear.clone();
            Display::new(ev, op).map_all(&mut image.pixels);
            panel(label, image, tick)
        })
        .collect())
}
