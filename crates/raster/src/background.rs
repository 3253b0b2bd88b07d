//! The skybox background: the environment behind the scene.
//!
//! Every sample of the target gets the environment in the direction of its viewing ray,
//! `L(p_far(x, y) − eye)`, before any object is drawn (depth stays infinite). The points
//! of the far plane are an affine function of the sample position, so the ray direction is
//! `d = d_00 + x·d_x + y·d_y` from three corners of the inverse view-projection: no
//! trigonometry and no matrix per sample. The cube-map lookup does not need a unit vector.

use crate::framebuffer::Framebuffer;
use glam::{Mat4, Vec3};
use illume_lighting::environment::CubeMap;
use rayon::prelude::*;

/// Fills every sample of `fb` with `env` seen along its viewing ray through the camera at
/// `eye` with `clip_from_world`.
pub fn fill_environment(fb: &mut Framebuffer, env: &CubeMap, clip_from_world: Mat4, eye: Vec3) {
    let inv = clip_from_world.inverse();
    let far = |ndc_x: f32, ndc_y: f32| inv.project_point3(Vec3::new(ndc_x, ndc_y, 1.0)) - eye;
    // Sample (x, y) has its centre at ndc ((x + 0.5)/w·2 − 1, 1 − (y + 0.5)/h·2).
    let top_left = far(-1.0, 1.0);
    let dx = (far(1.0, 1.0) - top_left) / fb.width as f32;
    let dy = (far(-1.0, -1.0) - top_left) / fb.height as f32;
    fb.tiles.par_iter_mut().for_each(|tile| {
        let (x0, y0, w, h) = (tile.x0, tile.y0, tile.width, tile.height);
        let color = tile.samples_mut().color;
        for j in 0..h {
            let y = (y0 + j) as f32 + 0.5;
            for i in 0..w {
                let x = (x0 + i) as f32 + 0.5;
                color[(j * w + i) as usize] = env.sample(top_left + dx * x + dy * y);
            }
        }
    });
}
