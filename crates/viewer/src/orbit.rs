//! The orbit camera: the eye on a sphere around a target point.
//!
//! The eye is `target + distance · (cos φ sin θ, sin φ, cos φ cos θ)` with yaw θ about the
//! world's y axis (θ = 0 looks down −z, as the default camera) and pitch φ above the
//! horizon, clamped to ±89° so the view direction is never parallel to up = +y. Orbiting
//! changes θ and φ, panning moves the target in the view plane, zooming scales the distance
//! (and the near and far planes with it, so the depth range keeps its shape).

use glam::Vec3;
use illume_scene::mesh::Aabb;
use illume_scene::Camera;

/// Largest pitch above or below the horizon, in degrees.
pub const MAX_PITCH_DEG: f32 = 89.0;

/// A camera that orbits, pans and zooms around a target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// The point looked at and orbited around, world space.
    pub target: Vec3,
    /// Distance from the eye to the target, > 0.
    pub distance: f32,
    /// θ, rotation about +y in degrees; 0 puts the eye on the +z side of the target.
    pub yaw_deg: f32,
    /// φ, elevation above the horizon in degrees, in [−89, 89].
    pub pitch_deg: f32,
    /// Vertical field of view in degrees.
    pub fov_y_deg: f32,
    /// Near plane as a fraction of the distance.
    near_ratio: f32,
    /// Far plane as a fraction of the distance.
    far_ratio: f32,
    /// An orthographic camera's view height as a fraction of the distance (zooming scales
    /// it with the distance); `None` for perspective.
    ortho_ratio: Option<f32>,
}

impl Orbit {
    /// The orbit that reproduces `camera`'s eye, target, field of view and depth range
    /// (with +y up: a camera looking straight down gets the steepest allowed pitch).
    pub fn from_camera(camera: &Camera) -> Orbit {
        let offset = camera.eye - camera.target;
        let distance = offset.length().max(1e-6);
        let dir = offset / distance;
        Orbit {
            target: camera.target,
            distance,
            yaw_deg: dir.x.atan2(dir.z).to_degrees(),
            pitch_deg: dir.y.clamp(-1.0, 1.0).asin().to_degrees().clamp(-MAX_PITCH_DEG, MAX_PITCH_DEG),
            fov_y_deg: camera.fov_y_deg,
            near_ratio: camera.near / distance,
            far_ratio: camera.far / distance,
            ortho_ratio: camera.orthographic.map(|h| h / distance),
        }
    }

    /// The unit vector from the target to the eye.
    pub fn direction(&self) -> Vec3 {
        let (yaw, pitch) = (self.yaw_deg.to_radians(), self.pitch_deg.to_radians());
        Vec3::new(pitch.cos() * yaw.sin(), pitch.sin(), pitch.cos() * yaw.cos())
    }

    /// The camera this orbit describes.
    pub fn camera(&self) -> Camera {
        Camera {
            eye: self.target + self.direction() * self.distance,
            target: self.target,
            up: Vec3::Y,
            fov_y_deg: self.fov_y_deg,
            orthographic: self.ortho_ratio.map(|r| r * self.distance),
            near: self.near_ratio * self.distance,
            far: self.far_ratio * self.distance,
        }
    }

    /// Turns the eye by `yaw_deg` about +y and raises it by `pitch_deg` (clamped).
    pub fn orbit(&mut self, yaw_deg: f32, pitch_deg: f32) {
        self.yaw_deg = (self.yaw_deg + yaw_deg).rem_euclid(360.0);
        self.pitch_deg = (self.pitch_deg + pitch_deg).clamp(-MAX_PITCH_DEG, MAX_PITCH_DEG);
    }

    /// Moves the target (and the eye with it) by `right` and `up` in units of the view's
    /// half height at the target: `pan(1, 0)` shifts the scene by half the image height.
    pub fn pan(&mut self, right: f32, up: f32) {
        let forward = -self.direction();
        let r = forward.cross(Vec3::Y).normalize_or(Vec3::X);
        let u = r.cross(forward);
        let half_height = match self.ortho_ratio {
            Some(r) => 0.5 * r * self.distance,
            None => self.distance * (self.fov_y_deg.to_radians() * 0.5).tan(),
        };
        self.target += (r * right + u * up) * half_height;
    }

    /// Multiplies the distance by `factor` (> 0; < 1 moves closer).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(1e-4, 1e7);
        }
    }

    /// Looks at `bounds` from the current direction, at the distance that fits them, as
    /// [`Camera::framing`] does.
    pub fn frame(&mut self, bounds: &Aabb, aspect: f32) {
        let ortho = self.ortho_ratio.map(|r| r * self.distance);
        let framed = Camera::framing_with(bounds, self.direction(), self.fov_y_deg, ortho, aspect);
        let (yaw, pitch) = (self.yaw_deg, self.pitch_deg);
        *self = Orbit::from_camera(&framed);
        // Keep the exact angles: the direction did not change.
        self.yaw_deg = yaw;
        self.pitch_deg = pitch;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-4 * (1.0 + b.length())
    }

    #[test]
    fn reproduces_the_camera_it_was_made_from() {
        let c = Camera {
            eye: Vec3::new(0.6, 2.1, 4.6),
            target: Vec3::new(0.0, 0.5, 0.0),
            up: Vec3::Y,
            fov_y_deg: 40.0,
            orthographic: None,
            near: 0.1,
            far: 50.0,
        };
        let back = Orbit::from_camera(&c).camera();
        assert!(close(back.eye, c.eye), "{:?}", back.eye);
        assert_eq!(back.target, c.target);
        assert!((back.near - c.near).abs() < 1e-6 && (back.far - c.far).abs() < 1e-4);
    }

    #[test]
    fn orbit_keeps_distance_and_turns_by_the_angle() {
        let mut o = Orbit::from_camera(&Camera::default()); // eye on +z, distance 5
        assert!(close(o.direction(), Vec3::Z));
        o.orbit(90.0, 0.0);
        assert!(close(o.camera().eye, Vec3::new(5.0, 0.0, 0.0)), "{:?}", o.camera().eye);
        o.orbit(0.0, 30.0);
        let eye = o.camera().eye;
        assert!((eye.length() - 5.0).abs() < 1e-4);
        assert!((eye.y - 5.0 * 0.5).abs() < 1e-4, "sin 30° = 1/2");
    }

    #[test]
    fn pitch_is_clamped_so_up_never_aligns() {
        let mut o = Orbit::from_camera(&Camera::default());
        o.orbit(0.0, 500.0);
        assert_eq!(o.pitch_deg, MAX_PITCH_DEG);
        assert!(o.camera().validate().is_ok());
    }

    #[test]
    fn pan_moves_target_in_the_view_plane() {
        let mut o = Orbit::from_camera(&Camera::default()); // looks down −z; right is +x
        let half = 5.0 * (22.5_f32.to_radians()).tan();
        o.pan(1.0, 0.0);
        assert!(close(o.target, Vec3::new(half, 0.0, 0.0)), "{:?}", o.target);
        o.pan(0.0, 1.0);
        assert!(close(o.target, Vec3::new(half, half, 0.0)));
        assert!(close(o.camera().eye - o.target, Vec3::new(0.0, 0.0, 5.0)), "the eye moves with it");
    }

    #[test]
    fn zoom_scales_distance_and_depth_range() {
        let mut o = Orbit::from_camera(&Camera::default());
        o.zoom(0.5);
        let c = o.camera();
        assert!(close(c.eye, Vec3::new(0.0, 0.0, 2.5)));
        assert!((c.near - 0.05).abs() < 1e-6 && (c.far - 50.0).abs() < 1e-3);
        o.zoom(0.0);
        assert_eq!(o.distance, 2.5, "a non-positive factor is ignored");
    }

    #[test]
    fn frame_fits_the_box_from_the_current_direction() {
        let mut o = Orbit::from_camera(&Camera::default());
        o.orbit(45.0, 20.0);
        let dir = o.direction();
        let b = Aabb { min: Vec3::new(9.0, -1.0, -1.0), max: Vec3::new(11.0, 1.0, 1.0) };
        o.frame(&b, 1.5);
        assert!(close(o.direction(), dir));
        assert!(close(o.target, Vec3::new(10.0, 0.0, 0.0)));
        let m = o.camera().clip_from_world(1.5);
        for corner in [b.min, b.max] {
            let p = m * corner.extend(1.0);
            assert!((p.truncate() / p.w).abs().max_element() <= 1.0);
        }
    }

    #[test]
    fn orthographic_zoom_scales_the_view_height() {
        let c = Camera { orthographic: Some(4.0), ..Camera::default() };
        let mut o = Orbit::from_camera(&c);
        assert_eq!(o.camera().orthographic, Some(4.0));
        o.zoom(0.5);
        assert!((o.camera().orthographic.unwrap() - 2.0).abs() < 1e-6);
        // Panning by 1 moves the target by half the view height.
        o.pan(1.0, 0.0);
        assert!(close(o.target, Vec3::new(1.0, 0.0, 0.0)), "{:?}", o.target);
    }
}
