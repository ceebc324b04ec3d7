//! Inverse dynamics by the recursive Newton–Euler algorithm (RNEA).
//!
//! Spatial vectors are written as pairs of 3-vectors in body coordinates (Featherstone,
//! "Rigid Body Dynamics Algorithms", 2008, ch. 5): motion `(ω, v)` with `v` the velocity of the
//! point at the body origin, force `(n, f)` with `n` the moment about the body origin.
//! Forward pass, body `i` with parent `λ`, transform `X_i` and joint subspace `S_i`:
//! `v_i = X_i v_λ + S_i q̇_i`, `a_i = X_i a_λ + S_i q̈_i + v_i × S_i q̇_i`,
//! `f_i = I_i a_i + v_i ×* I_i v_i`; backward pass `τ_i = S_iᵀ f_i`, `f_λ += X_iᵀ f_i`.
//! Gravity enters as a base acceleration `a_0 = (0, -g)`.

use super::data::{check_inputs, AlgorithmError, RobotData};
use super::kinematics::update_placements;
use crate::robot::{JointKind, RobotModel};
use crate::scalar::Scalar;
use crate::spatial::lift3;
use nalgebra::{DVector, Vector3};

/// Whether the passes include the model's gravity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Gravity {
    /// The model's gravity vector.
    Model,
    /// No gravity.
    Zero,
}

/// The RNEA passes on the placements already in `data.local`/`data.world`; writes `data.tau`.
/// `v` and `a` may be `None` for zero vectors.
pub(crate) fn rnea_passes<S: Scalar>(
    model: &RobotModel,
    data: &mut RobotData<S>,
    v: Option<&[S]>,
    a: Option<&[S]>,
    gravity: Gravity,
) {
    let n = model.dof();
    // Base acceleration (0, -g) in base coordinates.
    let g_base: Vector3<S> = match gravity {
        Gravity::Model => lift3(&(model.base_pose().rotation.transpose() * model.gravity())),
        Gravity::Zero => Vector3::zeros(),
    };
    let mut omega_p = Vector3::<S>::zeros();
    let mut vel_p = Vector3::<S>::zeros();
    let mut accw_p = Vector3::<S>::zeros();
    let mut accv_p = -g_base;
    for (i, joint) in model.joints().iter().enumerate() {
        let x = &data.local[i];
        let rt = x.rotation.transpose();
        let p = &x.translation;
        let axis = lift3::<S>(joint.axis());
        let mut omega = rt * omega_p;
        let mut vel = rt * (vel_p + omega_p.cross(p));
        let mut accw = rt * accw_p;
        let mut accv = rt * (accv_p + accw_p.cross(p));
        let qd = v.map_or(S::zero(), |v| v[i]);
        let qdd = a.map_or(S::zero(), |a| a[i]);
        match joint.kind() {
            JointKind::Revolute | JointKind::Continuous => {
                let s_qd = axis * qd;
                omega += s_qd;
                accw += axis * qdd + omega.cross(&s_qd);
                accv += vel.cross(&s_qd);
            }
            JointKind::Prismatic => {
                let s_qd = axis * qd;
                vel += s_qd;
                accv += axis * qdd + omega.cross(&s_qd);
            }
        }
        let inertia = &data.inertias[i];
        let (n_a, f_a) = inertia.apply(&accw, &accv);
        let (n_v, f_v) = inertia.apply(&omega, &vel);
        data.f_n[i] = n_a + omega.cross(&n_v) + vel.cross(&f_v);
        data.f_f[i] = f_a + omega.cross(&f_v);
        data.omega[i] = omega;
        data.vel[i] = vel;
        data.acc_w[i] = accw;
        data.acc_v[i] = accv;
        omega_p = omega;
        vel_p = vel;
        accw_p = accw;
        accv_p = accv;
    }
    for i in (0..n).rev() {
        let joint = &model.joints()[i];
        let axis = lift3::<S>(joint.axis());
        data.tau[i] = match joint.kind() {
            JointKind::Revolute | JointKind::Continuous => axis.dot(&data.f_n[i]),
            JointKind::Prismatic => axis.dot(&data.f_f[i]),
        };
        if i > 0 {
            let x = &data.local[i];
            let f = x.rotation * data.f_f[i];
            let nn = x.rotation * data.f_n[i] + x.translation.cross(&f);
            data.f_f[i - 1] += f;
            data.f_n[i - 1] += nn;
        }
    }
}

/// Joint torques `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` (N m or N, size `n`) for configuration `q`,
/// velocity `v` and acceleration `a` (all size `n`), with the model's gravity.
///
/// # Errors
/// [`AlgorithmError`] if a vector has the wrong size or `data` belongs to another model.
pub fn rnea<'d, S: Scalar>(
    model: &RobotModel,
    data: &'d mut RobotData<S>,
    q: &[S],
    v: &[S],
    a: &[S],
) -> Result<&'d DVector<S>, AlgorithmError> {
    check_inputs(
        model,
        data,
        &[("q", q.len()), ("v", v.len()), ("a", a.len())],
    )?;
    update_placements(model, data, q);
    rnea_passes(model, data, Some(v), Some(a), Gravity::Model);
    Ok(&data.tau)
}

/// As [`rnea`] without gravity: `τ = M(q) q̈ + C(q, q̇) q̇`.
///
/// # Errors
/// [`AlgorithmError`] if a vector has the wrong size or `data` belongs to another model.
pub fn rnea_without_gravity<'d, S: Scalar>(
    model: &RobotModel,
    data: &'d mut RobotData<S>,
    q: &[S],
    v: &[S],
    a: &[S],
) -> Result<&'d DVector<S>, AlgorithmError> {
    check_inputs(
        model,
        data,
        &[("q", q.len()), ("v", v.len()), ("a", a.len())],
    )?;
    update_placements(model, data, q);
    rnea_passes(model, data, Some(v), Some(a), Gravity::Zero);
    Ok(&data.tau)
}
