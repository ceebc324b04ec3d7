//! Rigid-body inertia: mass, centre of mass and rotational inertia about the centre of mass.

use super::Pose;
use crate::scalar::Scalar;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Inertia of a rigid body, expressed in the coordinates of the frame it is attached to.
///
/// `mass` in kg, `com` (centre of mass) in m, `inertia` the 3×3 symmetric rotational inertia
/// about the centre of mass in kg m² (URDF's `<inertia>` after rotation by the `<inertial>`
/// origin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<S> {
    /// Mass (kg).
    pub mass: S,
    /// Centre of mass (m).
    pub com: Vector3<S>,
    /// Rotational inertia about the centre of mass (kg m², 3×3 symmetric).
    pub inertia: Matrix3<S>,
}

impl<S: Scalar> Inertia<S> {
    /// The inertia of nothing: zero mass and zero rotational inertia.
    pub fn zero() -> Self {
        Self {
            mass: S::zero(),
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// The same body expressed in the outer frame of `pose` (body frame placed at `pose`):
    /// `com' = R com + p`, `I' = R I Rᵀ`.
    pub fn transformed(&self, pose: &Pose<S>) -> Self {
        Self {
            mass: self.mass,
            com: pose.transform_point(&self.com),
            inertia: pose.rotation * self.inertia * pose.rotation.transpose(),
        }
    }

    /// The rigid union of two bodies expressed in the same frame (parallel-axis theorem):
    /// masses add, the centre of mass is the mass-weighted mean and each rotational inertia is
    /// shifted to the common centre of mass by `m (|d|² 1 - d dᵀ)`.
    pub fn add(&self, other: &Self) -> Self {
        let mass = self.mass + other.mass;
        if mass.value() <= 0.0 {
            return Self {
                mass,
                com: Vector3::zeros(),
                inertia: self.inertia + other.inertia,
            };
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |m: S, d: Vector3<S>| -> Matrix3<S> {
            (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
        };
        Self {
            mass,
            com,
            inertia: self.inertia
                + shift(self.mass, self.com - com)
                + other.inertia
                + shift(other.mass, other.com - com),
        }
    }

    /// The spatial force `(n, f)` (moment about the frame origin in N m, force in N) that equals
    /// this spatial inertia times the spatial motion `(ω, v)` (angular part first, `v` the
    /// velocity of the point at the frame origin): `f = m (v + ω × c)`, `n = I_c ω + c × f`.
    #[inline]
    pub fn apply(&self, omega: &Vector3<S>, v: &Vector3<S>) -> (Vector3<S>, Vector3<S>) {
        let f = (v + omega.cross(&self.com)) * self.mass;
        let n = self.inertia * omega + self.com.cross(&f);
        (n, f)
    }
}

impl Inertia<f64> {
    /// Converts to any scalar (zero derivative parts).
    pub fn cast<S: Scalar>(&self) -> Inertia<S> {
        Inertia {
            mass: S::cst(self.mass),
            com: self.com.map(S::cst),
            inertia: self.inertia.map(S::cst),
        }
    }

    /// The principal moments of inertia (kg m²), ascending.
    pub fn principal_moments(&self) -> [f64; 3] {
        let sym = (self.inertia + self.inertia.transpose()) * 0.5;
        let e = SymmetricEigen::new(sym).eigenvalues;
        let mut m = [e[0], e[1], e[2]];
        m.sort_by(f64::total_cmp);
        m
    }

    /// Checks that the inertia describes a physical body; returns the reason when it does not.
    ///
    /// `strict` requires a moving body: mass > 0 and a positive-definite rotational inertia.
    /// Otherwise mass ≥ 0 and a positive semi-definite inertia are enough (point masses, empty
    /// links). In both cases the principal moments must satisfy the triangle inequality
    /// `I1 + I2 ≥ I3` (up to a relative tolerance of 1e-9 of the trace).
    pub fn check_physical(&self, strict: bool) -> Result<(), String> {
        if !self.mass.is_finite()
            || self.com.iter().any(|x| !x.is_finite())
            || self.inertia.iter().any(|x| !x.is_finite())
        {
            return Err("it holds a non-finite number".into());
        }
        if strict && self.mass <= 0.0 {
            return Err(format!("mass {} kg is not positive", self.mass));
        }
        if self.mass < 0.0 {
            return Err(format!("mass {} kg is negative", self.mass));
        }
        let [i1, i2, i3] = self.principal_moments();
        let scale = (i1.abs() + i2.abs() + i3.abs()).max(f64::MIN_POSITIVE);
        let tol = 1e-9 * scale;
        if strict && i1 <= 0.0 {
            return Err(format!(
                "the rotational inertia is not positive definite (principal moments {i1:e}, \
                 {i2:e}, {i3:e} kg m²)"
            ));
        }
        if i1 < -tol {
            return Err(format!(
                "the rotational inertia has a negative principal moment ({i1:e}, {i2:e}, {i3:e} \
                 kg m²)"
            ));
        }
        if i1 + i2 < i3 - tol {
            return Err(format!(
                "the principal moments {i1:e}, {i2:e}, {i3:e} kg m² violate the triangle \
                 inequality I1 + I2 >= I3"
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_axis_of_two_point_masses() {
        let a = Inertia {
            mass: 1.0,
            com: Vector3::new(1.0, 0.0, 0.0),
            inertia: Matrix3::zeros(),
        };
        let b = Inertia {
            mass: 1.0,
            com: Vector3::new(-1.0, 0.0, 0.0),
            inertia: Matrix3::zeros(),
        };
        let u = a.add(&b);
        assert_eq!(u.mass, 2.0);
        assert!(u.com.norm() < 1e-15);
        // Two unit masses at distance 1 from the y and z axes.
        let expected = Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0));
        assert!((u.inertia - expected).norm() < 1e-15);
        assert!(u.check_physical(false).is_ok());
        assert!(u.check_physical(true).is_err());
    }

    #[test]
    fn triangle_inequality_is_checked() {
        let bad = Inertia {
            mass: 1.0,
            com: Vector3::zeros(),
            inertia: Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.3)),
        };
        assert!(bad.check_physical(true).unwrap_err().contains("triangle"));
    }
}
