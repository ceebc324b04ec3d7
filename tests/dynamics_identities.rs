//! Identities of the dynamics and derivatives by automatic differentiation:
//! `M(q) q̈ + C(q, q̇) q̇ + g(q) = RNEA(q, q̇, q̈)` with `M` from the CRBA, and forward-mode AD
//! (num-dual) through forward kinematics and RNEA against central finite differences.

mod common;

use common::{project_panda, rel_err, Rng};
use nalgebra::DVector;
use num_dual::{Dual64, DualStruct};
use proptest::prelude::*;
use toppath::algorithm::{
    frame_jacobian, frame_pose, mass_matrix, rnea, rnea_without_gravity, AlgorithmError,
    AttachedFrame, RobotData,
};
use toppath::robot::RobotModel;
use toppath::spatial::Pose;

fn models() -> Vec<RobotModel> {
    vec![
        project_panda(),
        RobotModel::from_urdf_file(
            common::repo_path("../shared/robots/ur5_robot.urdf"),
            &toppath::robot::UrdfOptions::new("base_link", "wrist_3_link"),
        )
        .unwrap(),
    ]
}

#[test]
fn mass_matrix_plus_bias_equals_rnea() {
    let mut rng = Rng(42);
    let mut worst = 0.0f64;
    for model in models() {
        let n = model.dof();
        let mut data = RobotData::new(&model);
        for _ in 0..50 {
            let q = rng.config(&model);
            let v = rng.vec(n, -2.0, 2.0);
            let a = rng.vec(n, -3.0, 3.0);
            let m = mass_matrix(&model, &mut data, &q).unwrap().clone();
            assert!((&m - m.transpose()).amax() == 0.0);
            assert!(
                m.clone().cholesky().is_some(),
                "M must be positive definite"
            );
            let cqd = rnea_without_gravity(&model, &mut data, &q, &v, &vec![0.0; n])
                .unwrap()
                .clone();
            let g = rnea(&model, &mut data, &q, &vec![0.0; n], &vec![0.0; n])
                .unwrap()
                .clone();
            let lhs = &m * DVector::from_column_slice(&a) + cqd + g;
            let tau = rnea(&model, &mut data, &q, &v, &a).unwrap();
            worst = worst.max(rel_err(lhs.as_slice(), tau.as_slice()));
        }
    }
    println!("M qdd + C qd + g vs RNEA: max relative error {worst:.2e}");
    assert!(worst < 1e-12, "{worst:e}");
}

#[test]
fn wrong_sizes_are_rejected() {
    let model = project_panda();
    let mut data = RobotData::<f64>::new(&model);
    let err = rnea(&model, &mut data, &[0.0; 6], &[0.0; 7], &[0.0; 7]).unwrap_err();
    assert_eq!(
        err,
        AlgorithmError::Dimension {
            argument: "q",
            expected: 7,
            got: 6
        }
    );
    let err = rnea(&model, &mut data, &[0.0; 7], &[0.0; 7], &[0.0; 8]).unwrap_err();
    assert!(matches!(
        err,
        AlgorithmError::Dimension { argument: "a", .. }
    ));
    let err = frame_pose(&model, &mut data, &[0.0; 7], toppath::robot::FrameId(99)).unwrap_err();
    assert!(matches!(err, AlgorithmError::UnknownFrame { id: 99, .. }));
    let other = &models()[1];
    let mut foreign = RobotData::<f64>::new(other);
    let err = mass_matrix(&model, &mut foreign, &[0.0; 7]).unwrap_err();
    assert!(matches!(err, AlgorithmError::WorkspaceMismatch { .. }));
}

fn lift(q: &[f64], dir: &[f64]) -> Vec<Dual64> {
    q.iter()
        .zip(dir)
        .map(|(&x, &d)| Dual64::new(x, d))
        .collect()
}

fn plus(q: &[f64], dir: &[f64], h: f64) -> Vec<f64> {
    q.iter().zip(dir).map(|(x, d)| x + h * d).collect()
}

proptest! {
    // A fixed seed, so that a run is reproducible and CI cannot draw a new case; no
    // regression files are written into the source tree.
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20130506),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// d/dε RNEA(q + ε δq, v + ε δv, a + ε δa) by dual numbers vs central differences.
    #[test]
    fn rnea_directional_derivative_matches_finite_differences(
        seed in any::<u64>(), which in 0usize..2,
    ) {
        let model = &models()[which];
        let n = model.dof();
        let mut rng = Rng(seed);
        let (q, v, a) = (rng.config(model), rng.vec(n, -2.0, 2.0), rng.vec(n, -2.0, 2.0));
        let (dq, dv, da) = (rng.vec(n, -1.0, 1.0), rng.vec(n, -1.0, 1.0), rng.vec(n, -1.0, 1.0));
        let mut dd = RobotData::<Dual64>::new(model);
        let tau = rnea(model, &mut dd, &lift(&q, &dq), &lift(&v, &dv), &lift(&a, &da)).unwrap();
        let ad: Vec<f64> = tau.iter().map(|x| x.eps).collect();
        let value: Vec<f64> = tau.iter().map(|x| x.re()).collect();
        let mut df = RobotData::<f64>::new(model);
        let h = 1e-6;
        let tp = rnea(model, &mut df, &plus(&q, &dq, h), &plus(&v, &dv, h), &plus(&a, &da, h)).unwrap().clone();
        let tm = rnea(model, &mut df, &plus(&q, &dq, -h), &plus(&v, &dv, -h), &plus(&a, &da, -h)).unwrap().clone();
        let fd: Vec<f64> = tp.iter().zip(tm.iter()).map(|(p, m)| (p - m) / (2.0 * h)).collect();
        let t0 = rnea(model, &mut df, &q, &v, &a).unwrap();
        prop_assert!(rel_err(&value, t0.as_slice()) < 1e-14);
        prop_assert!(rel_err(&ad, &fd) < 1e-6, "AD {:?} FD {:?}", ad, fd);
    }

    /// d/dε FK(q + ε δq) of a frame at an offset by dual numbers vs central differences, and
    /// its translation part vs the frame Jacobian.
    #[test]
    fn fk_directional_derivative_matches_finite_differences(
        seed in any::<u64>(), which in 0usize..2,
    ) {
        let model = &models()[which];
        let n = model.dof();
        let mut rng = Rng(seed);
        let (q, dq) = (rng.config(model), rng.vec(n, -1.0, 1.0));
        let frame = AttachedFrame::with_offset(
            model.tip_frame(),
            Pose::from_xyz_rpy([0.05, -0.02, 0.2], [0.3, -0.2, 0.1]),
        );
        let mut dd = RobotData::<Dual64>::new(model);
        let p = toppath::algorithm::attached_frame_pose(model, &mut dd, &lift(&q, &dq), &frame).unwrap();
        let mut ad: Vec<f64> = p.translation.iter().map(|x| x.eps).collect();
        ad.extend(p.rotation.iter().map(|x| x.eps));
        let mut df = RobotData::<f64>::new(model);
        let h = 1e-6;
        let pp = toppath::algorithm::attached_frame_pose(model, &mut df, &plus(&q, &dq, h), &frame).unwrap();
        let pm = toppath::algorithm::attached_frame_pose(model, &mut df, &plus(&q, &dq, -h), &frame).unwrap();
        let mut fd: Vec<f64> = (pp.translation - pm.translation).iter().map(|x| x / (2.0 * h)).collect();
        fd.extend((pp.rotation - pm.rotation).iter().map(|x| x / (2.0 * h)));
        prop_assert!(rel_err(&ad, &fd) < 1e-6, "AD {:?} FD {:?}", ad, fd);
        let j = frame_jacobian(model, &mut df, &q, &frame).unwrap().clone();
        let jv = j * DVector::from_column_slice(&dq);
        prop_assert!(rel_err(&jv.as_slice()[..3], &ad[..3]) < 1e-12);
        // Angular rows: ω× = Ṙ Rᵀ.
        let r = frame_pose(model, &mut df, &q, model.tip_frame()).unwrap().rotation
            * frame.offset.rotation;
        let rdot = nalgebra::Matrix3::from_iterator(ad[3..].iter().copied());
        let w = rdot * r.transpose();
        let omega = [w[(2, 1)], w[(0, 2)], w[(1, 0)]];
        prop_assert!(rel_err(&omega, &jv.as_slice()[3..]) < 1e-10);
    }
}
