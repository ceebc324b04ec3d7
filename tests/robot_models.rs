//! The project's robot descriptions against the third-party ones and against closed forms:
//! same Panda dynamics as ../shared/robots/panda.urdf; UR5-class forward kinematics equal to
//! the DH product; lumping, locking, base pose, gravity and limit overrides.

mod common;

use common::{project_panda, rel_err, repo_path, shared_panda, Rng};
use nalgebra::{Matrix3, Matrix4, Vector3};
use toppath::algorithm::{frame_pose, frame_poses, mass_matrix, rnea, RobotData};
use toppath::robot::{FrameParent, LimitOverride, RobotModel, UrdfOptions};
use toppath::spatial::Pose;

#[test]
fn project_panda_has_the_same_dynamics_as_the_shared_panda() {
    let ours = project_panda();
    let theirs = shared_panda();
    assert_eq!(ours.dof(), 7);
    assert_eq!(theirs.dof(), 7);
    assert_eq!(ours.joint_names(), theirs.joint_names());
    for (a, b) in ours.joints().iter().zip(theirs.joints()) {
        assert_eq!(a.limits(), b.limits());
    }
    let (mut da, mut db) = (RobotData::new(&ours), RobotData::new(&theirs));
    let mut rng = Rng(7);
    let mut worst = 0.0f64;
    for _ in 0..50 {
        let q = rng.config(&ours);
        let v = rng.vec(7, -2.0, 2.0);
        let a = rng.vec(7, -2.0, 2.0);
        let ta = rnea(&ours, &mut da, &q, &v, &a).unwrap().clone();
        let tb = rnea(&theirs, &mut db, &q, &v, &a).unwrap().clone();
        worst = worst.max(rel_err(ta.as_slice(), tb.as_slice()));
        let ma = mass_matrix(&ours, &mut da, &q).unwrap().clone();
        let mb = mass_matrix(&theirs, &mut db, &q).unwrap().clone();
        worst = worst.max(rel_err(ma.as_slice(), mb.as_slice()));
        for name in ["panda_link7", "panda_hand", "panda_hand_tcp"] {
            let pa = frame_pose(&ours, &mut da, &q, ours.frame_id(name).unwrap()).unwrap();
            let pb = frame_pose(&theirs, &mut db, &q, theirs.frame_id(name).unwrap()).unwrap();
            worst = worst.max((pa.translation - pb.translation).amax());
            worst = worst.max((pa.rotation - pb.rotation).amax());
        }
    }
    println!("project vs shared Panda: max relative difference {worst:.2e}");
    assert!(worst < 1e-9, "{worst:e}");
}

#[test]
fn hand_and_fingers_are_lumped_into_link7() {
    let m = shared_panda();
    let link7 = &m.bodies()[6];
    assert_eq!(link7.link(), "panda_link7");
    for l in [
        "panda_link8",
        "panda_hand",
        "panda_leftfinger",
        "panda_rightfinger",
    ] {
        assert!(link7.lumped_links().iter().any(|x| x == l), "{l}");
    }
    let expected_mass = 0.735522 + 0.73 + 2.0 * 0.015;
    assert!((link7.inertia().mass - expected_mass).abs() < 1e-12);
    let tcp = m.frame(m.frame_id("panda_hand_tcp").unwrap()).unwrap();
    assert_eq!(tcp.parent(), FrameParent::Body(6));
    // 0.107 (flange) + 0.1034 (tcp) along z of link 7.
    assert!((tcp.placement().translation - Vector3::new(0.0, 0.0, 0.2104)).norm() < 1e-12);
}

#[test]
fn a_locked_finger_moves_the_lumped_mass() {
    let opts =
        |v: f64| UrdfOptions::new("panda_link0", "panda_link7").lock("panda_finger_joint1", v);
    let path = repo_path("robots/panda.urdf");
    let closed = RobotModel::from_urdf_file(&path, &opts(0.0)).unwrap();
    let open = RobotModel::from_urdf_file(&path, &opts(0.04)).unwrap();
    let (c0, c1) = (
        closed.bodies()[6].inertia().com,
        open.bodies()[6].inertia().com,
    );
    let m = closed.bodies()[6].inertia().mass;
    // The finger (0.015 kg) moves 0.04 m along y of the hand, which is rotated by -45° about z.
    // Hand y axis in link 7: Rz(-π/4) (0, 1, 0) = (sin π/4, cos π/4, 0).
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let shift = Vector3::new(0.04 * h, 0.04 * h, 0.0);
    assert!(
        ((c1 - c0) * m - shift * 0.015).norm() < 1e-12,
        "{:?}",
        c1 - c0
    );
}

/// The standard DH product for the UR5 table (rows d, a, alpha).
fn ur5_dh_tool(q: &[f64]) -> Matrix4<f64> {
    let d = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
    let a = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
    let pi2 = std::f64::consts::FRAC_PI_2;
    let alpha = [pi2, 0.0, 0.0, pi2, -pi2, 0.0];
    let mut t = Matrix4::identity();
    for i in 0..6 {
        let (st, ct) = q[i].sin_cos();
        let (sa, ca) = alpha[i].sin_cos();
        let row = Matrix4::new(
            ct,
            -st * ca,
            st * sa,
            a[i] * ct,
            st,
            ct * ca,
            -ct * sa,
            a[i] * st,
            0.0,
            sa,
            ca,
            d[i],
            0.0,
            0.0,
            0.0,
            1.0,
        );
        t *= row;
    }
    t
}

#[test]
fn project_ur5_kinematics_is_the_dh_product() {
    let m = RobotModel::from_urdf_file(
        repo_path("robots/ur5.urdf"),
        &UrdfOptions::new("base_link", "wrist_3_link"),
    )
    .unwrap();
    assert_eq!(m.dof(), 6);
    let tool = m.frame_id("tool0").unwrap();
    let mut data = RobotData::new(&m);
    let mut rng = Rng(11);
    for _ in 0..30 {
        let q = rng.config(&m);
        let p = frame_pose(&m, &mut data, &q, tool).unwrap();
        let t = ur5_dh_tool(&q);
        let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
        let x: Vector3<f64> = t.fixed_view::<3, 1>(0, 3).into();
        assert!((p.rotation - r).amax() < 1e-14);
        assert!((p.translation - x).amax() < 1e-14);
    }
    let total: f64 = m.bodies().iter().map(|b| b.inertia().mass).sum();
    assert!((total - (3.7 + 8.393 + 2.33 + 1.219 + 1.219 + 0.1879)).abs() < 1e-12);
}

#[test]
fn base_pose_and_gravity_are_applied() {
    let path = repo_path("robots/panda.urdf");
    let base = Pose::<f64>::from_xyz_rpy([0.5, -0.2, 0.8], [0.1, 0.2, 0.3]);
    let g = Vector3::new(0.0, 0.0, -9.81);
    let moved = RobotModel::from_urdf_file(
        &path,
        &UrdfOptions::new("panda_link0", "panda_link7")
            .base_pose(base)
            .gravity(base.rotation * g),
    )
    .unwrap();
    let plain = common::project_panda();
    let (mut dm, mut dp) = (RobotData::new(&moved), RobotData::new(&plain));
    let mut rng = Rng(3);
    let q = rng.config(&plain);
    let v = rng.vec(7, -1.0, 1.0);
    let a = rng.vec(7, -1.0, 1.0);
    // Rotating base and gravity together leaves the torques unchanged.
    let t1 = rnea(&moved, &mut dm, &q, &v, &a).unwrap().clone();
    let t2 = rnea(&plain, &mut dp, &q, &v, &a).unwrap().clone();
    assert!(rel_err(t1.as_slice(), t2.as_slice()) < 1e-12);
    // Frames are placed by the base pose.
    let f1 = frame_poses(&moved, &mut dm, &q).unwrap().to_vec();
    let f2 = frame_poses(&plain, &mut dp, &q).unwrap().to_vec();
    let k = moved.frame_id("panda_link7").unwrap().0;
    let expected = base.compose(&f2[k]);
    assert!((f1[k].translation - expected.translation).norm() < 1e-14);
    // Zero gravity: a static arm needs no torque.
    let weightless = RobotModel::from_urdf_file(
        &path,
        &UrdfOptions::new("panda_link0", "panda_link7").gravity(Vector3::zeros()),
    )
    .unwrap();
    let mut dw = RobotData::new(&weightless);
    let t = rnea(&weightless, &mut dw, &q, &[0.0; 7], &[0.0; 7]).unwrap();
    assert!(t.amax() == 0.0);
}

#[test]
fn limit_overrides_replace_the_description() {
    let m = RobotModel::from_urdf_file(
        repo_path("robots/panda.urdf"),
        &UrdfOptions::new("panda_link0", "panda_link7").limit_override(
            "panda_joint2",
            LimitOverride {
                lower: Some(-1.0),
                velocity: Some(1.5),
                ..LimitOverride::default()
            },
        ),
    )
    .unwrap();
    let l = m.joints()[1].limits();
    assert_eq!(
        (l.lower, l.upper, l.velocity, l.effort),
        (-1.0, 1.7628, 1.5, 87.0)
    );
    assert_eq!(
        m.effort_limits().as_slice(),
        &[87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]
    );
    assert_eq!(m.velocity_limits()[4], 2.61);
}

#[test]
fn a_chain_joint_can_be_locked() {
    let m = RobotModel::from_urdf_file(
        repo_path("robots/panda.urdf"),
        &UrdfOptions::new("panda_link0", "panda_link7").lock("panda_joint3", 0.3),
    )
    .unwrap();
    assert_eq!(m.dof(), 6);
    let full = project_panda();
    let (mut d6, mut d7) = (RobotData::new(&m), RobotData::new(&full));
    let q7 = [0.1, -0.4, 0.3, -1.5, 0.2, 1.4, 0.6];
    let q6 = [0.1, -0.4, -1.5, 0.2, 1.4, 0.6];
    let p6 = frame_pose(&m, &mut d6, &q6, m.tip_frame()).unwrap();
    let p7 = frame_pose(&full, &mut d7, &q7, full.tip_frame()).unwrap();
    assert!((p6.translation - p7.translation).norm() < 1e-14);
    let g6: nalgebra::DVector<f64> = rnea(&m, &mut d6, &q6, &[0.0; 6], &[0.0; 6])
        .unwrap()
        .clone();
    let g7 = rnea(&full, &mut d7, &q7, &[0.0; 7], &[0.0; 7])
        .unwrap()
        .clone();
    for (i, j) in [(0, 0), (1, 1), (2, 3), (3, 4), (4, 5), (5, 6)] {
        assert!((g6[i] - g7[j]).abs() < 1e-10);
    }
}

#[test]
fn the_shared_ur5_loads_with_world_above_the_base() {
    let m = RobotModel::from_urdf_file(
        repo_path("../shared/robots/ur5_robot.urdf"),
        &UrdfOptions::new("world", "tool0"),
    )
    .unwrap();
    assert_eq!(m.dof(), 6);
    assert!(m.frame_id("ee_link").is_some());
    assert!(m.frame_id("base").is_some());
}
