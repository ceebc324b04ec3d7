//! End to end with a real description: scenarios/panda_meshes.toml loads example-robot-data's
//! Panda as it is (its URDF by `package://`, the collision meshes of links 5, 6, 7 and the hand
//! as bodies) against the moving box of box_conveyor. The motion must be certified, and an
//! independent check with the meshes' own hulls (parry's hull of each mesh's vertices and
//! parry's distance, not our polyhedra or our distance code) confirms the clearance at 1 kHz.
//!
//! The description is third-party data installed by `make deps` (PyPI's example-robot-data,
//! linked as descriptions/example-robot-data); run `make deps` first.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use parry3d_f64::math::{Mat3, Pose as GPose, Rot3, Vector as GVec};
use parry3d_f64::shape::ConvexPolyhedron as ParryHull;
use toppath::algorithm::{frame_pose, RobotData};
use toppath::mesh::load_mesh;
use toppath::scenario::{MeshOwner, Scenario};
use toppath::spatial::Pose;

fn glam(v: &Vector3<f64>) -> GVec {
    GVec::new(v.x, v.y, v.z)
}

fn glam_pose(p: &Pose<f64>) -> GPose {
    let r: &Matrix3<f64> = &p.rotation;
    let cols = Mat3::from_cols(
        glam(&r.column(0).into_owned()),
        glam(&r.column(1).into_owned()),
        glam(&r.column(2).into_owned()),
    );
    GPose::from_parts(glam(&p.translation), Rot3::from_mat3(&cols).normalize())
}

fn scenario() -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    assert!(
        root.join("descriptions/example-robot-data/robots/panda_description/urdf/panda.urdf")
            .is_file(),
        "example-robot-data is not installed: run `make deps` (it installs PyPI's \
         example-robot-data into .venv and links descriptions/example-robot-data)"
    );
    Scenario::from_path(&root.join("scenarios/panda_meshes.toml")).unwrap()
}

#[test]
fn mesh_bodies_contain_their_meshes_within_the_budget() {
    let scenario = scenario();
    assert_eq!(scenario.meshes().len(), 4);
    let robot = &scenario.robots()[0];
    for (m, body) in scenario.meshes().iter().zip(robot.bodies()) {
        let MeshOwner::RobotBody { body: name, .. } = &m.owner else {
            panic!("a robot body");
        };
        assert_eq!(name, body.name());
        assert!(m.summary.faces <= 16 && m.summary.hull_faces >= 200, "{m}");
        assert!(
            m.summary.hausdorff > 0.0 && m.summary.hausdorff < 0.03,
            "{m}"
        );
        let mesh = load_mesh(&m.summary.file.path, &m.summary.scale).unwrap();
        let part = &body.parts()[0];
        for v in mesh.vertices() {
            let in_frame = m.origin.transform_point(v);
            let outside = part.halfspaces().max_violation(&in_frame);
            assert!(
                outside <= 1e-12,
                "{}: a vertex {outside} m outside",
                body.name()
            );
        }
    }
}

#[test]
fn panda_meshes_is_certified_and_the_mesh_hulls_keep_the_clearance() {
    let scenario = scenario();
    let result = scenario.solve(&mut |_| {}).unwrap();
    assert!(result.is_certified(), "{:?}", result.robots[0].status);
    let robot = &result.robots[0];
    assert!(
        robot.duration > 1.0 && robot.duration < 3.0,
        "T = {}",
        robot.duration
    );
    let model = robot.model();
    let scene = robot.scene();
    let box_obstacle = &scene.obstacles()[0];
    let box_points: Vec<GVec> = box_obstacle.parts()[0]
        .vertices()
        .iter()
        .map(glam)
        .collect();
    let box_hull = ParryHull::from_convex_hull(&box_points).unwrap();
    // each mesh's own hull in its link frame
    let hulls: Vec<(toppath::robot::FrameId, ParryHull)> = scenario
        .meshes()
        .iter()
        .map(|m| {
            let MeshOwner::RobotBody { frame, .. } = &m.owner else {
                panic!("robot bodies only");
            };
            let mesh = load_mesh(&m.summary.file.path, &m.summary.scale).unwrap();
            let points: Vec<GVec> = mesh
                .vertices()
                .iter()
                .map(|v| glam(&m.origin.transform_point(v)))
                .collect();
            (
                model.frame_id(frame).unwrap(),
                ParryHull::from_convex_hull(&points).unwrap(),
            )
        })
        .collect();
    let eps = scenario.eps();
    let mut data = RobotData::new(model);
    let ticks = (robot.duration * 1000.0).ceil() as usize;
    let mut smallest = f64::INFINITY;
    for j in 0..=ticks {
        let t = (j as f64 / 1000.0).min(robot.duration);
        let state = robot.joint_state_at(t).unwrap();
        let box_pose = glam_pose(&box_obstacle.pose_at(t));
        for (frame, hull) in &hulls {
            let pose = frame_pose(model, &mut data, state.q.as_slice(), *frame).unwrap();
            let d = parry3d_f64::query::distance(&glam_pose(&pose), hull, &box_pose, &box_hull)
                .unwrap()
                .distance;
            smallest = smallest.min(d);
        }
    }
    assert!(
        smallest >= eps - 1e-4,
        "the mesh hulls come within {smallest} m of the box (eps {eps} m)"
    );
}
