//! Light sources: one stage (a sphere on a floor) under a directional, a point and a spot
//! light, and the spot's opening angle θ swept.
//!
//! ```text
//! directional  l = −dir
//! point        l = normalize(light_pos − pos)
//! spot         lit iff acos(dot(l, −light_dir)) < θ
//! ```

use super::{beauty, camera, material, panel};
use crate::{FigureSpec, Options, Panel};
use glam::Vec3;
use illume_lighting::{Directional, Light, Point, Rgb, Spot};
use illume_scene::{builtin, InputError, Object, Scene, Transform};

/// The light-sources figure.
pub const LIGHT_SOURCES: FigureSpec = FigureSpec {
    id: "light-sources",
    title: "Light sources",
    caption: "Where is the light coming from? The same stage under a directional light (parallel \
              rays, l = -dir), a point light (l = normalize(light_pos - pos): the direction varies \
              over the floor) and a spot light (a point light lit only inside its cone).",
    columns: 3,
    panel_count: 3,
    build: build_sources,
};

/// The spot-angle figure.
pub const SPOT_ANGLE: FigureSpec = FigureSpec {
    id: "spot-angle",
    title: "Spot light: opening angle",
    caption: "A spot light straight above the sphere; a point is lit iff acos(dot(l, -light_dir)) < theta. \
              The opening angle theta, from the central direction to the edge of the cone, is swept.",
    columns: 4,
    panel_count: 4,
    build: build_spot_angle,
};

/// The opening angles of the sweep, in degrees.
pub const SPOT_ANGLES: [f32; 4] = [10.0, 20.0, 30.0, 45.0];

/// Where the point and spot lights are.
pub const LIGHT_POSITION: Vec3 = Vec3::new(0.0, 3.2, 0.6);

/// Where the point light of the light-sources figure is: low, to the right and in front,
/// so the direction to it visibly changes over the floor and the sphere.
pub const POINT_POSITION: Vec3 = Vec3::new(1.5, 1.5, 1.4);

/// A sphere of radius 0.8 resting on a 6 × 6 floor, under `lights`.
pub fn stage(lights: Vec<Light>) -> Scene {
    let mut floor = Object::new(
        "floor",
        builtin::plane(24),
        Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::new(3.0, 1.0, 3.0)).expect("finite"),
    );
    floor.material = material(Rgb::new(0.4, 0.4, 0.42), 0.15, 16.0);
    let mut ball = Object::new(
        "sphere",
        builtin::uv_sphere(64, 32),
        Transform::from_trs(Vec3::new(0.0, 0.8, 0.0), Vec3::ZERO, Vec3::splat(0.8)).expect("finite"),
    );
    ball.material = material(Rgb::new(0.75, 0.3, 0.15), 0.6, 40.0);
    Scene {
        objects: vec![floor, ball],
        lights,
        ambient: Rgb::splat(0.06),
        camera: Some(camera(Vec3::new(0.0, 3.0, 4.6), Vec3::new(0.0, 0.4, 0.0), 45.0)),
        ..Scene::default()
    }
}

fn build_sources(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let s = Rgb::splat(0.85);
    let to_ground = Vec3::new(0.0, 0.0, 0.0) - LIGHT_POSITION;
    let lights: [(&str, Light); 3] = [
        ("directional: l = -dir", Directional::new(Vec3::new(0.45, -1.0, -0.55), s).into()),
        ("point: l = normalize(pos_L - p)", Point::new(POINT_POSITION, s).into()),
        ("spot: theta = 25 deg", Spot::new(LIGHT_POSITION, to_ground, 25f32.to_radians(), s).into()),
    ];
    lights
        .into_iter()
        .map(|(label, light)| Ok(panel(label, beauty(&stage(vec![light]), opts)?, tick)))
        .collect()
}

fn build_spot_angle(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    SPOT_ANGLES
        .iter()
        .map(|&deg| {
            let spot = Spot::new(LIGHT_POSITION, -LIGHT_POSITION, deg.to_radians(), Rgb::splat(0.95));
            Ok(panel(format!("theta = {deg} deg"), beauty(&stage(vec![spot.into()]), opts)?, tick))
        })
        .collect()
}
