//! Short 3D line segments drawn over a rendered panel: the vertex and face normals of the
//! lecture's "vertex normals" and "transforming normals" figures.
//!
//! A segment from world point `a` to `b` is projected with the camera's `clip_from_world`
//! (`x_pixel = (x_ndc + 1)/2 · width`, `y_pixel = (1 − y_ndc)/2 · height`) and drawn with a
//! DDA of one step per pixel along its longer axis, `thickness` pixels wide. No depth test:
//! the figures draw only normals whose base faces the eye on convex meshes, so nothing that
//! is drawn is hidden.

use glam::{Mat4, Vec3};
use illume_lighting::Rgb;
use illume_raster::Image;

/// A line segment in world space with its colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start, world space.
    pub a: Vec3,
    /// End, world space.
    pub b: Vec3,
    /// Linear colour.
    pub color: Rgb,
}

/// The pixel position of a world point, or `None` behind the eye.
pub fn project(clip_from_world: Mat4, p: Vec3, width: u32, height: u32) -> Option<(f32, f32)> {
    let c = clip_from_world * p.extend(1.0);
    if c.w <= 1e-6 {
        return None;
    }
    let (x, y) = (c.x / c.w, c.y / c.w);
    Some(((x * 0.5 + 0.5) * width as f32, (0.5 - y * 0.5) * height as f32))
}

/// Draws each segment over `image`, seen through `clip_from_world`.
pub fn draw_segments(image: &mut Image, clip_from_world: Mat4, segments: &[Segment], thickness: u32) {
    let (w, h) = (image.width, image.height);
    for s in segments {
        let (Some(a), Some(b)) = (project(clip_from_world, s.a, w, h), project(clip_from_world, s.b, w, h))
        else {
            continue;
        };
        let steps = (b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil().max(1.0) as i32;
        let half = thickness as i32 / 2;
        for i in 0..=steps {
            let t = i as f32 / steps as f32;
            let (x, y) = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
            for dy in -half..=(thickness as i32 - 1 - half) {
                for dx in -half..=(thickness as i32 - 1 - half) {
                    let (px, py) = (x.floor() as i32 + dx, y.floor() as i32 + dy);
                    if px >= 0 && py >= 0 && (px as u32) < w && (py as u32) < h {
                        image.pixels[(py as u32 * w + px as u32) as usize] = s.color;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_segment_through_the_view_axis_crosses_the_centre() {
        let cam = illume_scene::Camera::default();
        let m = cam.clip_from_world(1.0);
        let (cx, cy) = project(m, Vec3::ZERO, 64, 64).unwrap();
        assert!((cx - 32.0).abs() < 1e-4 && (cy - 32.0).abs() < 1e-4);
        // Behind the eye: nothing.
        assert!(project(m, Vec3::new(0.0, 0.0, 10.0), 64, 64).is_none());
        let mut img = Image { width: 64, height: 64, pixels: vec![Rgb::BLACK; 64 * 64] };
        let seg = Segment { a: Vec3::new(-0.5, 0.0, 0.0), b: Vec3::new(0.5, 0.0, 0.0), color: Rgb::WHITE };
        draw_segments(&mut img, m, &[seg], 1);
        assert_eq!(img.get(32, 32), Rgb::WHITE);
        assert_eq!(img.get(32, 36), Rgb::BLACK);
        // The line is horizontal: its row is inked across its projected length.
        let inked = (0..64).filter(|&x| img.get(x, 32) == Rgb::WHITE).count();
        let (ax, _) = project(m, seg.a, 64, 64).unwrap();
        assert!((inked as f32 - (64.0 - 2.0 * ax)).abs() <= 2.0, "{inked}");
    }
}
