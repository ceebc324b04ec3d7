//! Benchmark of the dynamics on the 7-dof Panda (robots/panda.urdf, chain panda_link0 ->
//! panda_link7, fingers locked): prints a table of medians.
//!
//! Run with `cargo run --release --example bench_dynamics`. Each row times `REPS` calls per
//! batch over `BATCHES` batches and reports the median per call (and per batch for the grid).

use nalgebra::{DVector, Vector3};
use num_dual::Dual64;
use std::hint::black_box;
use std::time::Instant;
use toppath::algorithm::{frame_jacobian, frame_pose, mass_matrix, rnea, AttachedFrame, RobotData};
use toppath::path::{CartesianPath, CartesianSettings, JointLine, OrientationMode};
use toppath::path_dynamics::{path_dynamics_on_grid, projected_dynamics, PathDynamicsGrid};
use toppath::robot::{RobotModel, UrdfOptions};

const QA: [f64; 7] = [-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];
const QB: [f64; 7] = [0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];

/// Median time per call (s) of `f`, `reps` calls per batch, `batches` batches.
fn median<F: FnMut()>(batches: usize, reps: usize, mut f: F) -> f64 {
    for _ in 0..reps {
        f(); // warm up
    }
    let mut t: Vec<f64> = (0..batches)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..reps {
                f();
            }
            start.elapsed().as_secs_f64() / reps as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = env!("CARGO_MANIFEST_DIR");
    let model = RobotModel::from_urdf_file(
        format!("{root}/robots/panda.urdf"),
        &UrdfOptions::new("panda_link0", "panda_link7")
            .lock("panda_finger_joint1", 0.0)
            .lock("panda_finger_joint2", 0.0),
    )?;
    let mut data = RobotData::<f64>::new(&model);
    let mut dual = RobotData::<Dual64>::new(&model);
    let q = [0.3, -0.4, 0.2, -1.9, 0.1, 1.7, 0.6];
    let v = [0.5, -0.3, 0.8, 0.2, -0.6, 0.4, 1.0];
    let a = [1.0, 0.5, -0.7, 0.3, 0.9, -0.2, 0.4];
    let qd: Vec<Dual64> = q.iter().map(|&x| Dual64::new(x, 1.0)).collect();
    let vd: Vec<Dual64> = v.iter().map(|&x| Dual64::from(x)).collect();
    let ad: Vec<Dual64> = a.iter().map(|&x| Dual64::from(x)).collect();
    let tcp = AttachedFrame::at(model.frame_id("panda_hand_tcp").ok_or("no tcp frame")?);
    let line = JointLine::new(&QA, &QB)?;
    let mut grid = PathDynamicsGrid::midpoints(7, 1000);

    let rows: Vec<(&str, f64)> = vec![
        (
            "RNEA f64 (7 dof)",
            median(101, 2000, || {
                black_box(
                    rnea(&model, &mut data, black_box(&q), &v, &a)
                        .map(|t| t[0])
                        .ok(),
                );
            }),
        ),
        (
            "RNEA Dual64 (d/dq along a direction)",
            median(101, 1000, || {
                black_box(
                    rnea(&model, &mut dual, black_box(&qd), &vd, &ad)
                        .map(|t| t[0])
                        .ok(),
                );
            }),
        ),
        (
            "mass matrix (CRBA) f64",
            median(101, 1000, || {
                black_box(
                    mass_matrix(&model, &mut data, black_box(&q))
                        .map(|m| m[(0, 0)])
                        .ok(),
                );
            }),
        ),
        (
            "frame pose (tcp) f64",
            median(101, 2000, || {
                black_box(frame_pose(&model, &mut data, black_box(&q), tcp.frame).ok());
            }),
        ),
        (
            "frame Jacobian (tcp) f64",
            median(101, 2000, || {
                black_box(
                    frame_jacobian(&model, &mut data, black_box(&q), &tcp)
                        .map(|j| j[(0, 0)])
                        .ok(),
                );
            }),
        ),
        (
            "projected dynamics m, c, g at one s",
            median(101, 1000, || {
                black_box(projected_dynamics(&model, &mut data, black_box(&q), &v, &a).ok());
            }),
        ),
        (
            "projected dynamics on 1000 grid points",
            median(31, 5, || {
                black_box(path_dynamics_on_grid(&model, &mut data, &line, &mut grid).ok());
            }),
        ),
    ];
    let start_pose = frame_pose(&model, &mut data, &QA, tcp.frame)?;
    let mut end_pose = start_pose;
    end_pose.translation += Vector3::new(0.0, 0.3, -0.1);
    let t0 = Instant::now();
    let cart = CartesianPath::line(
        &model,
        &tcp,
        &start_pose,
        &end_pose,
        OrientationMode::Fixed,
        &QA,
        &CartesianSettings::default(),
    )?;
    let cart_time = t0.elapsed().as_secs_f64();

    println!("toppath dynamics benchmark (robots/panda.urdf, 7 dof), medians");
    println!("| operation | median |");
    println!("|---|---|");
    for (name, t) in &rows {
        if *t < 1e-3 {
            println!("| {name} | {:.3} µs |", t * 1e6);
        } else {
            println!("| {name} | {:.3} ms |", t * 1e3);
        }
    }
    println!(
        "| Cartesian line 0.32 m, IK + spline ({} intervals, one run) | {:.3} ms |",
        cart.intervals(),
        cart_time * 1e3
    );
    let g: DVector<f64> = grid.g().column(0).into_owned();
    println!(
        "(check: g(s = 0.0005) on the box-conveyor line, joint 2: {:.4} N m)",
        g[1]
    );
    Ok(())
}
