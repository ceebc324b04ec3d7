//! Kinematics and dynamics against Pinocchio 4.1.0 (fixtures written by
//! tools/pinocchio_fixtures.py): body frame placements, RNEA with and without gravity, the mass
//! matrix and a world-aligned frame Jacobian, at 25 random states per robot, to 1e-9 relative.

mod common;

use common::{rel_err, repo_path};
use serde::Deserialize;
use std::collections::BTreeMap;
use toppath::algorithm::{
    frame_jacobian, frame_poses, mass_matrix, rnea, rnea_without_gravity, AttachedFrame, RobotData,
};
use toppath::robot::{RobotModel, UrdfOptions};

#[derive(Deserialize)]
struct Placement {
    translation: Vec<f64>,
    rotation: Vec<Vec<f64>>,
}

#[derive(Deserialize)]
struct Sample {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    tau_without_gravity: Vec<f64>,
    mass_matrix: Vec<Vec<f64>>,
    frames: BTreeMap<String, Placement>,
    jacobian: Vec<Vec<f64>>,
}

#[derive(Deserialize)]
struct Fixture {
    urdf: String,
    base: String,
    tip: String,
    locked: BTreeMap<String, f64>,
    gravity: Vec<f64>,
    joint_names: Vec<String>,
    jacobian_frame: String,
    samples: Vec<Sample>,
}

const TOL: f64 = 1e-9;

fn check(fixture_file: &str) {
    let text = std::fs::read_to_string(repo_path(fixture_file)).expect("fixture present");
    let fx: Fixture = serde_json::from_str(&text).expect("fixture parses");
    assert!(fx.samples.len() >= 20);
    let mut options = UrdfOptions::new(fx.base.clone(), fx.tip.clone());
    for (j, v) in &fx.locked {
        options = options.lock(j.clone(), *v);
    }
    let model = RobotModel::from_urdf_file(repo_path(&fx.urdf), &options).expect("loads");
    assert_eq!(model.joint_names(), fx.joint_names);
    assert_eq!(model.gravity().as_slice(), fx.gravity.as_slice());
    let jac_frame = AttachedFrame::at(model.frame_id(&fx.jacobian_frame).expect("frame"));
    let mut data = RobotData::<f64>::new(&model);
    let (mut e_pose, mut e_tau, mut e_tau0, mut e_m, mut e_j) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut n_frames = 0;
    for s in &fx.samples {
        let tau = rnea(&model, &mut data, &s.q, &s.v, &s.a).unwrap().clone();
        e_tau = e_tau.max(rel_err(tau.as_slice(), &s.tau));
        let tau0 = rnea_without_gravity(&model, &mut data, &s.q, &s.v, &s.a)
            .unwrap()
            .clone();
        e_tau0 = e_tau0.max(rel_err(tau0.as_slice(), &s.tau_without_gravity));
        let m = mass_matrix(&model, &mut data, &s.q).unwrap().clone();
        let m_ref: Vec<f64> = s.mass_matrix.iter().flatten().copied().collect();
        let m_ours: Vec<f64> = m.transpose().as_slice().to_vec(); // row-major
        e_m = e_m.max(rel_err(&m_ours, &m_ref));
        let j = frame_jacobian(&model, &mut data, &s.q, &jac_frame)
            .unwrap()
            .clone();
        let j_ref: Vec<f64> = s.jacobian.iter().flatten().copied().collect();
        e_j = e_j.max(rel_err(j.transpose().as_slice(), &j_ref));
        let poses = frame_poses(&model, &mut data, &s.q).unwrap().to_vec();
        n_frames = 0;
        for (name, p) in &s.frames {
            let Some(id) = model.frame_id(name) else {
                continue; // frames above the base link (e.g. "world") are not in the model
            };
            n_frames += 1;
            let ours = &poses[id.0];
            let mut a: Vec<f64> = ours.translation.as_slice().to_vec();
            a.extend(ours.rotation.transpose().as_slice());
            let mut b = p.translation.clone();
            b.extend(p.rotation.iter().flatten());
            e_pose = e_pose.max(rel_err(&a, &b));
        }
    }
    println!(
        "{fixture_file}: {} samples, {n_frames} frames; max relative errors: poses {e_pose:.2e}, \
         tau {e_tau:.2e}, tau without gravity {e_tau0:.2e}, mass matrix {e_m:.2e}, jacobian \
         {e_j:.2e}",
        fx.samples.len()
    );
    assert!(n_frames > model.dof(), "too few frames compared");
    for (what, e) in [
        ("poses", e_pose),
        ("tau", e_tau),
        ("tau without gravity", e_tau0),
        ("mass matrix", e_m),
        ("jacobian", e_j),
    ] {
        assert!(
            e < TOL,
            "{fixture_file}: {what} relative error {e:e} >= {TOL:e}"
        );
    }
}

#[test]
fn project_panda_matches_pinocchio() {
    check("tests/fixtures/pinocchio_panda.json");
}

#[test]
fn shared_ur5_matches_pinocchio() {
    check("tests/fixtures/pinocchio_ur5_shared.json");
}

#[test]
fn project_ur5_matches_pinocchio() {
    check("tests/fixtures/pinocchio_ur5_dh.json");
}
