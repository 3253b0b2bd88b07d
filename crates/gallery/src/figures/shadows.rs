//! Shading is not shadowing: the lecture's reflection models say how a lit point looks, not
//! whether the light reaches it. The same stage (a sphere over a floor) under a directional,
//! a spot and a point light, each with shading only, with a hard shadow and with a soft one:
//!
//! ```text
//! Color = ambient + Σ_lights V · direct,   V = 1 (shading only) or V from the light's shadow map
//! ```
//!
//! With shading only the floor under the sphere is lit as if the sphere were not there.

use super::{beauty, panel};
use crate::figures::lights::{stage, LIGHT_POSITION, POINT_POSITION};
use crate::{FigureSpec, Options, Panel};
use glam::Vec3;
use illume_lighting::{Directional, Light, Point, Rgb, Shadow, Spot};
use illume_scene::InputError;

/// The shadows figure.
pub const SHADOWS: FigureSpec = FigureSpec {
    id: "shading-is-not-shadowing",
    title: "Shading is not shadowing",
    caption: "A reflection model says how a lit point looks; whether the light reaches it is another \
              question. The same sphere over a floor under a directional, a spot and a point light: \
              shading only (V = 1, the floor under the sphere lit straight through it), a hard shadow \
              (V from the light's shadow map, nearest texel) and a soft one (percentage-closer \
              filtering over 4 texels).",
    columns: 3,
    panel_count: 9,
    build: build_panels,
};

fn build_panels(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let s = Rgb::splat(0.85);
    let to_ground = Vec3::ZERO - LIGHT_POSITION;
    let lights: [(&str, Light); 3] = [
        ("directional", Directional::new(Vec3::new(0.45, -1.0, -0.55), s).into()),
        ("spot", Spot::new(LIGHT_POSITION, to_ground, 35f32.to_radians(), s).into()),
        ("point", Point::new(POINT_POSITION, s).into()),
    ];
    let shadows: [(&str, Option<Shadow>); 3] = [
        ("shading only", None),
        ("hard shadow", Some(Shadow { softness: 0.0, map_size: 1024, ..Shadow::default() })),
        ("soft shadow", Some(Shadow { softness: 4.0, map_size: 1024, ..Shadow::default() })),
    ];
    let mut out = vec![];
    for (kind, light) in lights {
        for (what, shadow) in shadows {
            let image = beauty(&stage(vec![light.with_shadow(shadow)]), opts)?;
            out.push(panel(format!("{kind}: {what}"), image, tick));
        }
    }
    Ok(out)
}
