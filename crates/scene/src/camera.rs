//! The perspective camera: look-at, vertical field of view, near and far planes.
//!
//! OpenGL conventions: right-handed, the camera looks down −z in view space, clip space
//! has `−w ≤ z ≤ w` between the near and far planes.

use crate::mesh::Aabb;
use crate::InputError;
use glam::{Mat4, Vec3};

/// A perspective camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position, world space.
    pub eye: Vec3,
    /// The point looked at, world space.
    pub target: Vec3,
    /// Approximate up direction (need not be perpendicular to the view direction).
    pub up: Vec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y_deg: f32,
    /// Distance to the near plane, > 0.
    pub near: f32,
    /// Distance to the far plane, > near.
    pub far: f32,
}

impl Default for Camera {
    fn default() -> Camera {
        Camera {
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.1,
            far: 100.0,
        }
    }
}

impl Camera {
    /// Checks the camera's values; the error names the key (e.g. `camera.fov`).
    pub fn validate(&self) -> Result<(), InputError> {
        let finite = self.eye.is_finite() && self.target.is_finite() && self.up.is_finite();
        if !finite {
            return Err(InputError::at_key("camera", "eye, target and up must be finite"));
        }
        if !(self.fov_y_deg > 0.0 && self.fov_y_deg < 180.0) {
            return Err(InputError::at_key(
                "camera.fov",
                format!("the vertical field of view must be in (0, 180) degrees, not {}", self.fov_y_deg),
            ));
        }
        if !(self.near > 0.0 && self.near.is_finite()) {
            return Err(InputError::at_key("camera.near", format!("must be > 0, not {}", self.near)));
        }
        if !(self.far > self.near && self.far.is_finite()) {
            return Err(InputError::at_key(
                "camera.far",
                format!("must be finite and > near ({}), not {}", self.near, self.far),
            ));
        }
        let forward = self.target - self.eye;
        if forward.length_squared() == 0.0 {
            return Err(InputError::at_key("camera.target", "must differ from camera.eye"));
        }
        if forward.cross(self.up).length_squared()
            <= 1e-12 * forward.length_squared() * self.up.length_squared()
        {
            return Err(InputError::at_key("camera.up", "must not be parallel to the view direction"));
        }
        Ok(())
    }

    /// The view matrix.
    pub fn view_from_world(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.target, self.up)
    }

    /// The OpenGL perspective projection for `aspect` = width / height.
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh_gl(self.fov_y_deg.to_radians(), aspect, self.near, self.far)
    }

    /// `clip_from_view · view_from_world`.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// A camera looking at `bounds` from `direction` (from the target towards the eye), far
    /// enough that the box's bounding sphere fits the narrower field of view, with near and
    /// far planes around it.
    pub fn framing(bounds: &Aabb, direction: Vec3, fov_y_deg: f32, aspect: f32) -> Camera {
        let center = if bounds.is_empty() { Vec3::ZERO } else { bounds.center() };
        // A point (radius 0) still needs a distance; a tiny scene is framed as it is.
        let radius = if bounds.is_empty() {
            1.0
        } else {
            bounds.radius().max(center.abs().max_element() * 1e-6).max(1e-12)
        };
        let half_y = (fov_y_deg.to_radians() * 0.5).tan();
        let half = half_y.min(half_y * aspect).atan();
        let distance = radius / half.sin() * 1.05;
        let dir = direction.try_normalize().unwrap_or(Vec3::Z);
        let up = if dir.cross(Vec3::Y).length_squared() < 1e-6 { Vec3::Z } else { Vec3::Y };
        Camera {
            eye: center + dir * distance,
            target: center,
            up,
            fov_y_deg,
            near: (distance - radius * 1.5).max(distance * 1e-3),
            far: distance + radius * 1.5,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_centre_and_depth_range() {
        let c = Camera::default();
        let m = c.clip_from_world(1.5);
        let p = m * c.target.extend(1.0);
        assert!(p.x.abs() < 1e-6 && p.y.abs() < 1e-6);
        let near = m * Vec3::new(0.0, 0.0, c.eye.z - c.near).extend(1.0);
        assert!((near.z / near.w + 1.0).abs() < 1e-5);
        let far = m * Vec3::new(0.0, 0.0, c.eye.z - c.far).extend(1.0);
        assert!((far.z / far.w - 1.0).abs() < 1e-4);
    }

    #[test]
    fn validation_names_keys() {
        let mut c = Camera { fov_y_deg: 0.0, ..Camera::default() };
        assert!(c.validate().unwrap_err().to_string().contains("camera.fov"));
        c.fov_y_deg = 180.0;
        assert!(c.validate().is_err());
        c = Camera { target: Camera::default().eye, ..Camera::default() };
        assert!(c.validate().is_err());
        c = Camera { up: Vec3::Z, ..Camera::default() };
        assert!(c.validate().unwrap_err().to_string().contains("camera.up"));
        assert!(Camera::default().validate().is_ok());
    }

    #[test]
    fn framing_contains_the_box() {
        let b = Aabb { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) };
        let c = Camera::framing(&b, Vec3::new(1.0, 1.0, 1.0), 40.0, 2.0);
        let m = c.clip_from_world(2.0);
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 1.0 },
                if i & 4 == 0 { -1.0 } else { 1.0 },
            );
            let p = m * corner.extend(1.0);
            let ndc = p.truncate() / p.w;
            assert!(ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0 && ndc.z.abs() <= 1.0, "{ndc:?}");
        }
    }
}
