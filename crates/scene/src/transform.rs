//! Object transforms and the normal matrix.
//!
//! Points transform with `world_from_object` (M). Normals do not: under differential
//! (non-uniform) scaling, M would tilt them off the surface. The lecture's rule is that if M
//! transforms points, `(M^T)^-1` transforms normals; [`Transform`] computes that matrix once,
//! from the upper 3×3 of M, when the object is built, never per vertex or per pixel.
//! Mirroring transforms (negative determinant) flip the winding of every triangle;
//! [`Transform::is_mirroring`] lets the renderer keep front faces front.

use glam::{Mat3, Mat4, Quat, Vec3};

/// An object's placement in the world: its matrix and the matching normal matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    world_from_object: Mat4,
    normal_from_object: Mat3,
    mirroring: bool,
}

impl Default for Transform {
    fn default() -> Transform {
        Transform::IDENTITY
    }
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform =
        Transform { world_from_object: Mat4::IDENTITY, normal_from_object: Mat3::IDENTITY, mirroring: false };

    /// A transform from its matrix. `None` if the matrix has non-finite entries, a singular
    /// upper 3×3 (it would flatten the object and has no normal matrix), or a projective
    /// bottom row (object transforms are affine).
    pub fn new(world_from_object: Mat4) -> Option<Transform> {
        if !world_from_object.is_finite() {
            return None;
        }
        let r = world_from_object.row(3);
        if r != glam::Vec4::new(0.0, 0.0, 0.0, 1.0) {
            return None;
        }
        let m3 = Mat3::from_mat4(world_from_object);
        let det = m3.determinant();
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let normal_from_object = m3.transpose().inverse();
        if !normal_from_object.is_finite() {
            return None;
        }
        Some(Transform { world_from_object, normal_from_object, mirroring: det < 0.0 })
    }

    /// Translation, then rotation (Euler angles in degrees about x, then y, then z, applied
    /// in that order), then scale, composed as `T · R · S` (scale happens first).
    pub fn from_trs(translate: Vec3, rotate_deg: Vec3, scale: Vec3) -> Option<Transform> {
        let r = Quat::from_euler(
            glam::EulerRot::ZYX,
            rotate_deg.z.to_radians(),
            rotate_deg.y.to_radians(),
            rotate_deg.x.to_radians(),
        );
        Transform::new(Mat4::from_scale_rotation_translation(scale, r, translate))
    }

    /// M, the matrix that takes object-space points to world space.
    #[inline]
    pub fn world_from_object(&self) -> Mat4 {
        self.world_from_object
    }

    /// `(M^T)^-1` of M's upper 3×3: the matrix for normals.
    #[inline]
    pub fn normal_from_object(&self) -> Mat3 {
        self.normal_from_object
    }

    /// Whether M mirrors (negative determinant), which reverses triangle winding.
    #[inline]
    pub fn is_mirroring(&self) -> bool {
        self.mirroring
    }

    /// `M·p` for a point.
    #[inline]
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.world_from_object.transform_point3(p)
    }

    /// `M·v` for a direction (a tangent: it follows the surface as positions do), not
    /// normalized.
    #[inline]
    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.world_from_object.transform_vector3(v)
    }

    /// `(M^T)^-1·n` for a normal, not normalized (the caller normalizes once, after any
    /// interpolation).
    #[inline]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        self.normal_from_object * n
    }

    /// This transform followed by `outer`: the matrix `outer.M · self.M`. `None` if the
    /// product is singular.
    pub fn then(&self, outer: &Transform) -> Option<Transform> {
        Transform::new(outer.world_from_object * self.world_from_object)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normals_stay_perpendicular_under_non_uniform_scale() {
        let t = Transform::from_trs(Vec3::ZERO, Vec3::new(0.0, 0.0, 30.0), Vec3::new(3.0, 0.5, 1.0)).unwrap();
        // A tangent plane of the unit sphere at a point, and its normal.
        let p = Vec3::new(1.0, 1.0, 1.0).normalize();
        let tangent_a = p.cross(Vec3::Z).normalize();
        let tangent_b = p.cross(tangent_a);
        let n = t.normal(p);
        let m = Mat3::from_mat4(t.world_from_object());
        assert!(n.dot(m * tangent_a).abs() < 1e-5);
        assert!(n.dot(m * tangent_b).abs() < 1e-5);
        // M itself would not keep the normal perpendicular.
        assert!((m * p).dot(m * tangent_a).abs() > 0.1);
    }

    #[test]
    fn ellipsoid_normal_is_analytic() {
        // Sphere scaled by (a, b, c): the ellipsoid x²/a² + y²/b² + z²/c² = 1 has normal
        // ∝ (x/a², y/b², z/c²) at (x, y, z).
        let s = Vec3::new(2.0, 1.0, 0.5);
        let t = Transform::from_trs(Vec3::ZERO, Vec3::ZERO, s).unwrap();
        let p = Vec3::new(0.3, 0.8, 0.52).normalize();
        let world = t.point(p);
        let analytic = (world / (s * s)).normalize();
        assert!((t.normal(p).normalize() - analytic).length() < 1e-5);
    }

    #[test]
    fn mirroring_and_singular() {
        assert!(Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::new(-1.0, 1.0, 1.0))
            .unwrap()
            .is_mirroring());
        assert!(!Transform::IDENTITY.is_mirroring());
        assert!(Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::new(0.0, 1.0, 1.0)).is_none());
        assert!(Transform::new(Mat4::from_cols_array(&[f32::NAN; 16])).is_none());
    }

    #[test]
    fn trs_order_scale_then_rotate_then_translate() {
        let t = Transform::from_trs(Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 90.0, 0.0), Vec3::splat(2.0))
            .unwrap();
        // x → scaled (2,0,0) → rotated 90° about y: (0,0,-2) → translated (1,0,-2).
        assert!((t.point(Vec3::X) - Vec3::new(1.0, 0.0, -2.0)).length() < 1e-5);
    }
}
