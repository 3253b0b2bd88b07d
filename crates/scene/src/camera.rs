//! The camera: look-at, a perspective (vertical field of view) or orthographic (view height)
//! projection, near and far planes.
//!
//! OpenGL conventions: right-handed, the camera looks down −z in view space, clip space
//! has `−w ≤ z ≤ w` between the near and far planes.

use crate::mesh::Aabb;
use crate::InputError;
use glam::{Mat4, Vec3};

/// A perspective or orthographic camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position, world space.
    pub eye: Vec3,
    /// The point looked at, world space.
    pub target: Vec3,
    /// Approximate up direction (need not be perpendicular to the view direction).
    pub up: Vec3,
    /// Vertical field of view in degrees, in (0, 180); unused by an orthographic camera.
    pub fov_y_deg: f32,
    /// `Some(h)`: an orthographic camera whose view volume is `h` world units tall (and
    /// `h · aspect` wide) around the line from the eye to the target; `None`: perspective.
    pub orthographic: Option<f32>,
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
            orthographic: None,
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
        if let Some(h) = self.orthographic {
            if !(h > 0.0 && h.is_finite()) {
                return Err(InputError::at_key(
                    "camera.orthographic",
                    format!("the view height must be finite and > 0, not {h}"),
                ));
            }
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

    /// The OpenGL projection for `aspect` = width / height: perspective, or orthographic
    /// with the view volume `h` tall and `h · aspect` wide (clip w = 1).
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        match self.orthographic {
            Some(h) => {
                let (x, y) = (0.5 * h * aspect, 0.5 * h);
                Mat4::orthographic_rh_gl(-x, x, -y, y, self.near, self.far)
            }
            None => Mat4::perspective_rh_gl(self.fov_y_deg.to_radians(), aspect, self.near, self.far),
        }
    }

    /// The unit direction the camera looks in (from the eye towards the target).
    pub fn forward(&self) -> Vec3 {
        (self.target - self.eye).normalize_or(Vec3::NEG_Z)
    }

    /// The point the lighting's view vector `V` points to: the eye of a perspective camera.
    /// An orthographic camera's viewing rays are parallel, so `V` is the same everywhere: the
    /// point returned lies so far back along the view axis (10⁷ times the eye's and the
    /// target's scale) that `normalize(point − p)` is `−forward` to within f32 rounding for
    /// every point `p` of the view volume.
    pub fn view_point(&self) -> Vec3 {
        match self.orthographic {
            None => self.eye,
            Some(h) => {
                let scale =
                    self.eye.abs().max_element().max(self.target.abs().max_element()).max(h).max(self.far);
                self.eye - self.forward() * (scale * 1e7)
            }
        }
    }

    /// This camera with its near and far planes around the bounding sphere of `bounds`
    /// (the sphere's extent along the view axis, with a 1% margin); the near plane stays
    /// at least 10⁻⁴ of the far plane, where the eye is inside the sphere. Nothing in front
    /// of the eye (or an empty box) leaves the planes as they are.
    pub fn fit_planes(&self, bounds: &Aabb) -> Camera {
        if bounds.is_empty() {
            return *self;
        }
        let radius = bounds.radius().max(bounds.center().abs().max_element() * 1e-6).max(1e-12);
        let depth = (bounds.center() - self.eye).dot(self.forward());
        let far = (depth + radius) * 1.01;
        if !(far > 0.0 && far.is_finite()) {
            return *self;
        }
        let near = ((depth - radius) * 0.99).max(far * 1e-4);
        Camera { near, far, ..*self }
    }

    /// This camera with only the near plane fitted to `bounds` as [`Camera::fit_planes`]
    /// does, the far plane kept (a near plane beyond it is brought to 10⁻⁴ of it).
    pub fn fit_near(&self, bounds: &Aabb) -> Camera {
        let near = self.fit_planes(bounds).near;
        Camera { near: if near < self.far { near } else { self.far * 1e-4 }, ..*self }
    }

    /// This camera with only the far plane fitted to `bounds` as [`Camera::fit_planes`]
    /// does, the near plane kept (a far plane before it is moved beyond it). With nothing in
    /// front of the eye the far plane is the default's 100, or 1000 × near if that is more.
    pub fn fit_far(&self, bounds: &Aabb) -> Camera {
        let fitted = self.fit_planes(bounds);
        let far = if fitted == *self { Camera::default().far.max(self.near * 1e3) } else { fitted.far };
        Camera { far: if far > self.near { far } else { self.near * 2.0 }, ..*self }
    }

    /// This camera with the near and far planes given (`Some`) set, and the others fitted to
    /// `bounds` ([`Camera::fit_planes`], [`Camera::fit_near`], [`Camera::fit_far`]).
    pub fn with_planes(&self, bounds: &Aabb, near: Option<f32>, far: Option<f32>) -> Camera {
        let mut c = *self;
        if let Some(n) = near {
            c.near = n;
        }
        if let Some(f) = far {
            c.far = f;
        }
        match (near, far) {
            // Nothing to fit to: the far plane as fit_far leaves it.
            (None, None) if c.fit_planes(bounds) == c => c.fit_far(bounds),
            (None, None) => c.fit_planes(bounds),
            (Some(_), None) => c.fit_far(bounds),
            (None, Some(_)) => c.fit_near(bounds),
            (Some(_), Some(_)) => c,
        }
    }

    /// Whether any part of `bounds` may be inside the view volume for `aspect`: false when
    /// all eight corners of the box are outside one of the six clip planes (conservative:
    /// true for a box that only touches the volume's corners' neighbourhood).
    pub fn may_see(&self, bounds: &Aabb, aspect: f32) -> bool {
        if bounds.is_empty() {
            return false;
        }
        let m = self.clip_from_world(aspect);
        let corners: Vec<glam::Vec4> = (0..8)
            .map(|i| {
                let pick = |bit: usize, lo: f32, hi: f32| if i & bit == 0 { lo } else { hi };
                let p = Vec3::new(
                    pick(1, bounds.min.x, bounds.max.x),
                    pick(2, bounds.min.y, bounds.max.y),
                    pick(4, bounds.min.z, bounds.max.z),
                );
                m * p.extend(1.0)
            })
            .collect();
        let outside = |f: &dyn Fn(&glam::Vec4) -> bool| corners.iter().all(f);
        !(outside(&|c| c.x > c.w)
            || outside(&|c| c.x < -c.w)
            || outside(&|c| c.y > c.w)
            || outside(&|c| c.y < -c.w)
            || outside(&|c| c.z > c.w)
            || outside(&|c| c.z < -c.w))
    }

    /// `clip_from_view · view_from_world`.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// A camera looking at `bounds` from `direction` (from the target towards the eye), far
    /// enough that the box's bounding sphere fits the narrower field of view, with near and
    /// far planes around it.
    pub fn framing(bounds: &Aabb, direction: Vec3, fov_y_deg: f32, aspect: f32) -> Camera {
        Camera::framing_with(bounds, direction, fov_y_deg, None, aspect)
    }

    /// [`Camera::framing`] with a perspective (`orthographic` `None`) or an orthographic
    /// projection: an orthographic camera is placed at the perspective camera's distance
    /// and its view height set so that the bounding sphere fits the narrower side (the
    /// height given in `orthographic` is replaced).
    pub fn framing_with(
        bounds: &Aabb,
        direction: Vec3,
        fov_y_deg: f32,
        orthographic: Option<f32>,
        aspect: f32,
    ) -> Camera {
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
            orthographic: orthographic.map(|_| 2.0 * radius * 1.05 / aspect.min(1.0)),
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

    #[test]
    fn orthographic_projection_is_parallel() {
        let c = Camera { orthographic: Some(4.0), near: 1.0, far: 20.0, ..Camera::default() };
        c.validate().unwrap();
        let m = c.clip_from_world(2.0);
        // The same view-space offset lands on the same NDC at any depth: x ∈ ±h·aspect/2, y ∈ ±h/2.
        for z in [4.0, 0.0, -10.0] {
            let p = m * Vec3::new(2.0, 1.0, z).extend(1.0);
            assert_eq!(p.w, 1.0);
            assert!((p.x - 0.5).abs() < 1e-6 && (p.y - 0.5).abs() < 1e-6, "{p:?}");
        }
        let near = m * Vec3::new(0.0, 0.0, c.eye.z - c.near).extend(1.0);
        let far = m * Vec3::new(0.0, 0.0, c.eye.z - c.far).extend(1.0);
        assert!((near.z + 1.0).abs() < 1e-6 && (far.z - 1.0).abs() < 1e-5);
        // V is the view direction reversed, to f32 rounding, across the view volume.
        for p in [Vec3::new(2.0, 1.0, 4.0), Vec3::new(-3.0, -1.0, -14.0)] {
            let v = (c.view_point() - p).normalize();
            assert!((v - Vec3::Z).length() < 1e-6, "{v:?}");
        }
        assert_eq!(Camera::default().view_point(), Camera::default().eye);
        let bad = Camera { orthographic: Some(0.0), ..c };
        assert!(bad.validate().unwrap_err().to_string().contains("camera.orthographic"));
    }

    #[test]
    fn fitted_planes_hold_a_far_model() {
        // A camera 800 units away from a unit box: the default far plane (100) misses it.
        let b = Aabb { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) };
        let c = Camera { eye: Vec3::new(0.0, 0.0, 800.0), ..Camera::default() };
        assert!(!c.may_see(&b, 1.0));
        let f = c.fit_planes(&b);
        f.validate().unwrap();
        let r = 3f32.sqrt();
        assert!((f.near - (800.0 - r) * 0.99).abs() < 1e-3 && (f.far - (800.0 + r) * 1.01).abs() < 1e-3);
        assert!(f.may_see(&b, 1.0));
        // The eye inside the box: near at 10⁻⁴ of far.
        let inside = Camera { eye: Vec3::new(0.0, 0.0, 0.5), target: Vec3::new(0.0, 0.0, -1.0), ..c };
        let g = inside.fit_planes(&b);
        assert!((g.near - g.far * 1e-4).abs() < 1e-9 && g.far > 0.5 + r);
        // Looking away: the planes are kept, and nothing is in view.
        let away = Camera { target: Vec3::new(0.0, 0.0, 900.0), ..c };
        assert_eq!(away.fit_planes(&b), away);
        assert!(!away.fit_planes(&b).may_see(&b, 1.0));
        // One plane given: the other fitted around it.
        let given = Camera { near: 700.0, far: 1000.0, ..c };
        assert_eq!(given.fit_far(&b).near, 700.0);
        assert!((given.fit_far(&b).far - f.far).abs() < 1e-3);
        assert!((given.fit_near(&b).near - f.near).abs() < 1e-3);
    }

    #[test]
    fn orthographic_framing_contains_the_box() {
        let b = Aabb { min: Vec3::new(-1.0, -2.0, -0.5), max: Vec3::new(3.0, 1.0, 0.5) };
        for aspect in [0.5, 1.0, 2.0] {
            let c = Camera::framing_with(&b, Vec3::new(0.3, 0.2, 1.0), 40.0, Some(1.0), aspect);
            assert!(c.orthographic.is_some());
            c.validate().unwrap();
            let m = c.clip_from_world(aspect);
            for i in 0..8 {
                let pick = |bit: usize, lo: f32, hi: f32| if i & bit == 0 { lo } else { hi };
                let p = Vec3::new(
                    pick(1, b.min.x, b.max.x),
                    pick(2, b.min.y, b.max.y),
                    pick(4, b.min.z, b.max.z),
                );
                let q = m * p.extend(1.0);
                assert!(q.x.abs() <= 1.0 && q.y.abs() <= 1.0 && q.z.abs() <= 1.0, "{q:?}");
            }
        }
    }
}
