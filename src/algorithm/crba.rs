//! The joint-space mass matrix by the composite rigid body algorithm (CRBA).
//!
//! Composite inertia of body `i`: `I^c_i = I_i + Σ_children X_jᵀ I^c_j X_j`, accumulated tip to
//! base with the parallel-axis theorem. Then `M_ii = S_iᵀ I^c_i S_i` and, carrying the force
//! `F = I^c_i S_i` towards the base, `M_ij = M_ji = S_jᵀ F` for every ancestor `j` of `i`
//! (Featherstone 2008, §6.2). The result is independent of the RNEA, which makes
//! `M q̈ + C q̇ + g = RNEA(q, q̇, q̈)` a real test.

use super::data::{check_inputs, AlgorithmError, RobotData};
use super::kinematics::update_placements;
use crate::robot::{JointKind, RobotModel};
use crate::scalar::Scalar;
use crate::spatial::lift3;
use nalgebra::{DMatrix, Vector3};

/// The symmetric positive-definite mass matrix `M(q)` (n×n, kg m² / kg) at configuration `q`
/// (size `n`).
///
/// # Errors
/// [`AlgorithmError`] if `q` has the wrong size or `data` belongs to another model.
pub fn mass_matrix<'d, S: Scalar>(
    model: &RobotModel,
    data: &'d mut RobotData<S>,
    q: &[S],
) -> Result<&'d DMatrix<S>, AlgorithmError> {
    check_inputs(model, data, &[("q", q.len())])?;
    update_placements(model, data, q);
    let n = model.dof();
    let subspace = |i: usize| -> (Vector3<S>, Vector3<S>) {
        let joint = &model.joints()[i];
        let axis = lift3::<S>(joint.axis());
        match joint.kind() {
            JointKind::Revolute | JointKind::Continuous => (axis, Vector3::zeros()),
            JointKind::Prismatic => (Vector3::zeros(), axis),
        }
    };
    data.composite.copy_from_slice(&data.inertias);
    for i in (0..n).rev() {
        let (s_w, s_v) = subspace(i);
        let (mut f_n, mut f_f) = data.composite[i].apply(&s_w, &s_v);
        data.mass[(i, i)] = s_w.dot(&f_n) + s_v.dot(&f_f);
        for j in (0..i).rev() {
            // Carry F from body j + 1 to body j.
            let x = &data.local[j + 1];
            f_f = x.rotation * f_f;
            f_n = x.rotation * f_n + x.translation.cross(&f_f);
            let (s_w, s_v) = subspace(j);
            let m = s_w.dot(&f_n) + s_v.dot(&f_f);
            data.mass[(i, j)] = m;
            data.mass[(j, i)] = m;
        }
        if i > 0 {
            let moved = data.composite[i].transformed(&data.local[i]);
            data.composite[i - 1] = data.composite[i - 1].add(&moved);
        }
    }
    Ok(&data.mass)
}
