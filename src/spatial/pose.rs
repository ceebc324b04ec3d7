//! Rigid placements `(R, p)` as a rotation matrix and a translation.

use crate::scalar::Scalar;
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::ops::Mul;

/// A rigid placement: rotation matrix `R` (3×3, orthonormal) and translation `p` (m).
///
/// `Pose` of frame `{b}` in frame `{a}` maps coordinates in `{b}` to coordinates in `{a}`:
/// `x_a = R x_b + p`. The rotation is kept as a matrix (not a quaternion) because the collision
/// code transforms half-space normals with it (`A_w = A_p Rᵀ`), and because the recursive
/// algorithms multiply by it and by its transpose many times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose<S> {
    /// Rotation matrix `R` (3×3, orthonormal, determinant 1).
    pub rotation: Matrix3<S>,
    /// Translation `p` in metres.
    pub translation: Vector3<S>,
}

impl<S: Scalar> Default for Pose<S> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<S: Scalar> Pose<S> {
    /// The identity placement.
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// A placement from a rotation matrix (assumed orthonormal) and a translation (m).
    pub fn new(rotation: Matrix3<S>, translation: Vector3<S>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// A pure translation (m).
    pub fn from_translation(translation: Vector3<S>) -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation,
        }
    }

    /// Lifts an `f64` isometry into a placement of scalars (zero derivative parts).
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        Pose::<f64> {
            rotation: *iso.rotation.to_rotation_matrix().matrix(),
            translation: iso.translation.vector,
        }
        .cast()
    }

    /// The URDF placement `origin xyz="..." rpy="..."`: `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Pose::<f64> {
            rotation: rpy_matrix(rpy),
            translation: Vector3::from(xyz),
        }
        .cast()
    }

    /// `self * other`: the placement of `{c}` in `{a}` from `{b}` in `{a}` (self) and `{c}` in
    /// `{b}` (other).
    pub fn compose(&self, other: &Pose<S>) -> Pose<S> {
        Pose {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// The inverse placement `(Rᵀ, -Rᵀ p)`.
    pub fn inverse(&self) -> Pose<S> {
        let rt = self.rotation.transpose();
        Pose {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Maps a point given in the local frame to the outer frame: `R x + p`.
    pub fn transform_point(&self, x: &Vector3<S>) -> Vector3<S> {
        self.rotation * x + self.translation
    }

    /// The value part of every entry (drops derivative parts).
    pub fn value(&self) -> Pose<f64> {
        Pose {
            rotation: self.rotation.map(|x| x.value()),
            translation: self.translation.map(|x| x.value()),
        }
    }

    /// As a nalgebra isometry (rotation converted to a unit quaternion).
    pub fn to_isometry(&self) -> Isometry3<S> {
        let rot = Rotation3::from_matrix_unchecked(self.rotation);
        Isometry3::from_parts(
            Translation3::from(self.translation),
            UnitQuaternion::from_rotation_matrix(&rot),
        )
    }
}

impl Pose<f64> {
    /// Converts an `f64` placement into a placement of any scalar (zero derivative parts).
    pub fn cast<S: Scalar>(&self) -> Pose<S> {
        Pose {
            rotation: self.rotation.map(S::cst),
            translation: self.translation.map(S::cst),
        }
    }
}

impl<S: Scalar> Mul for Pose<S> {
    type Output = Pose<S>;
    fn mul(self, rhs: Pose<S>) -> Pose<S> {
        self.compose(&rhs)
    }
}

/// The URDF roll-pitch-yaw rotation `Rz(yaw) Ry(pitch) Rx(roll)` of `rpy = [roll, pitch, yaw]`
/// (rad), about the fixed axes x, then y, then z.
pub fn rpy_matrix(rpy: [f64; 3]) -> Matrix3<f64> {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// The rotation by `angle` (rad) about the unit `axis` (Rodrigues' formula).
///
/// `axis` must have unit length (the model normalises joint axes on load).
pub fn axis_rotation<S: Scalar>(axis: &Vector3<f64>, angle: S) -> Matrix3<S> {
    let (s, c) = angle.sin_cos();
    let t = S::one() - c;
    let (x, y, z) = (S::cst(axis.x), S::cst(axis.y), S::cst(axis.z));
    let (tx, ty, tz) = (t * x, t * y, t * z);
    let (sx, sy, sz) = (s * x, s * y, s * z);
    Matrix3::new(
        tx * x + c,
        tx * y - sz,
        tx * z + sy,
        tx * y + sz,
        ty * y + c,
        ty * z - sx,
        tx * z - sy,
        ty * z + sx,
        tz * z + c,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_matches_nalgebra_euler_angles() {
        let rpy = [0.3, -1.1, 2.5];
        let ours = rpy_matrix(rpy);
        let theirs = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        assert!((ours - theirs.matrix()).norm() < 1e-15);
    }

    #[test]
    fn axis_rotation_matches_nalgebra() {
        let axis = Vector3::new(1.0, -2.0, 0.5).normalize();
        let ours = axis_rotation(&axis, 0.7_f64);
        let theirs = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), 0.7);
        assert!((ours - theirs.matrix()).norm() < 1e-15);
    }

    #[test]
    fn compose_inverse_is_identity() {
        let a = Pose::<f64>::from_xyz_rpy([0.1, 0.2, -0.3], [0.4, 0.5, 0.6]);
        let i = a.compose(&a.inverse());
        assert!((i.rotation - Matrix3::identity()).norm() < 1e-15);
        assert!(i.translation.norm() < 1e-15);
        let iso = a.to_isometry();
        let p = Vector3::new(0.3, -0.2, 0.9);
        assert!((iso.transform_point(&p.into()).coords - a.transform_point(&p)).norm() < 1e-15);
    }
}
