//! Output files of a solved scenario: trajectory CSV, `result.json`, SVG plots and the scene.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde_json::json;

use super::error::ScenarioError;
use super::result::{RobotResult, ScenarioResult};
use super::ScenarioPath;
use crate::algorithm::{forward_kinematics, frame_pose, RobotData};
use crate::collision::ClearanceEvaluator;
use crate::path::{GeometricPath, PathPoint};
use crate::plot::{polyhedron_edges, LinePlot, SceneInstant, ScenePicture, Series, Wireframe};
use crate::topp::{controller_times, write_csv, MotionEvaluator};

/// Colours of the robots in the scene picture (bodies), by robot index.
const ROBOT_COLORS: [&str; 4] = ["#1f77b4", "#2ca02c", "#9467bd", "#17becf"];
const OBSTACLE_COLOR: &str = "#d62728";

impl ScenarioResult {
    /// The content of `result.json`: per robot the status, `T`, energy, iterations, timings,
    /// clearances per pair, worst limit excess, the limit check, solver rounds and the grid
    /// values. Non-finite numbers are `null`.
    pub fn to_json(&self) -> serde_json::Value {
        let names: Vec<&str> = self.robots.iter().map(|r| r.name.as_str()).collect();
        json!({
            "scenario": self.name,
            "file": self.file,
            "format_version": super::file::VERSION,
            "certified": self.is_certified(),
            "exit_code": self.exit_code(),
            "total_seconds": self.total_seconds,
            "eps": self.eps,
            "solve_order": self.solve_order.iter().map(|&i| names[i]).collect::<Vec<_>>(),
            "robots": self.robots.iter().map(robot_json).collect::<Vec<_>>(),
        })
    }

    /// The output files and their contents, without writing anything.
    ///
    /// # Errors
    /// [`ScenarioError::Output`] when a trajectory cannot be evaluated.
    pub fn render_outputs(&self) -> Result<Vec<(String, Vec<u8>)>, ScenarioError> {
        let o = &self.output;
        let mut files = Vec::new();
        for r in self.robots.iter().filter(|r| r.has_motion()) {
            let fail = |e: String| ScenarioError::Output {
                path: format!("{}.csv", r.name),
                reason: e,
            };
            if o.trajectory_csv {
                let mut buf = Vec::new();
                let path: &ScenarioPath = &r.path;
                let mut evaluator = MotionEvaluator::new(&r.model, path);
                write_csv(&mut buf, &r.timing, &mut evaluator, o.rate_hz)
                    .map_err(|e| fail(e.to_string()))?;
                files.push((format!("{}.csv", r.name), buf));
            }
            if o.plots {
                files.push((format!("{}_sdot.svg", r.name), sdot_plot(r).into_bytes()));
                files.push((
                    format!("{}_torques.svg", r.name),
                    torque_plots(r, o.rate_hz).map_err(fail)?.into_bytes(),
                ));
                if !r.scene.pairs.is_empty() {
                    files.push((
                        format!("{}_clearance.svg", r.name),
                        clearance_plot(r, o.rate_hz).map_err(fail)?.into_bytes(),
                    ));
                }
            }
        }
        if o.scene {
            let svg = scene_picture(self).map_err(|e| ScenarioError::Output {
                path: "scene.svg".to_string(),
                reason: e,
            })?;
            files.push(("scene.svg".to_string(), svg.into_bytes()));
        }
        if o.result_json {
            let text = serde_json::to_string_pretty(&self.to_json()).map_err(|e| {
                ScenarioError::Output {
                    path: "result.json".to_string(),
                    reason: e.to_string(),
                }
            })? + "\n";
            files.push(("result.json".to_string(), text.into_bytes()));
        }
        Ok(files)
    }

    /// Writes the outputs selected by the scenario's `[output]` table into `dir` (created if
    /// missing) and returns their paths:
    /// - `ROBOT.csv`: the motion at the controller rate (`t`, `s`, `ṡ`, then per joint `q`,
    ///   `q̇`, `q̈`, `τ`, units in the header; [`crate::topp::write_csv`]);
    /// - `ROBOT_sdot.svg` (`ṡ(s)` with the free-space one), `ROBOT_torques.svg` (per joint
    ///   `τ(s)` with its limits), `ROBOT_clearance.svg` (per pair distance vs `s` with `ε`);
    /// - `scene.svg`: bodies and obstacles in a top and a side view at several instants;
    /// - `result.json` ([`ScenarioResult::to_json`]).
    ///
    /// Robots without a motion (cannot be avoided, skipped) get no CSV and no plots. Every file
    /// is rendered first and written under a temporary name, then renamed: on an error nothing
    /// new is left in `dir`.
    ///
    /// # Errors
    /// [`ScenarioError::Output`] naming the file or folder.
    pub fn write_outputs(&self, dir: &Path) -> Result<Vec<PathBuf>, ScenarioError> {
        let files = self.render_outputs()?;
        let io = |path: &Path, e: std::io::Error| ScenarioError::Output {
            path: path.display().to_string(),
            reason: e.to_string(),
        };
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        let pid = std::process::id();
        let mut staged: Vec<(PathBuf, PathBuf)> = Vec::new();
        let cleanup = |staged: &[(PathBuf, PathBuf)]| {
            for (tmp, _) in staged {
                let _ = std::fs::remove_file(tmp);
            }
        };
        for (name, bytes) in &files {
            let tmp = dir.join(format!(".{name}.tmp-{pid}"));
            if let Err(e) = std::fs::write(&tmp, bytes) {
                cleanup(&staged);
                let _ = std::fs::remove_file(&tmp);
                return Err(io(&tmp, e));
            }
            staged.push((tmp, dir.join(name)));
        }
        let mut written = Vec::new();
        for (k, (tmp, target)) in staged.iter().enumerate() {
            if let Err(e) = std::fs::rename(tmp, target) {
                cleanup(&staged[k..]);
                return Err(io(target, e));
            }
            written.push(target.clone());
        }
        Ok(written)
    }
}

fn robot_json(r: &RobotResult) -> serde_json::Value {
    let c = &r.check;
    json!({
        "name": r.name,
        "status": format!("{:?}", r.status),
        "certified": r.is_certified(),
        "exit_code": r.status.exit_code(),
        "message": r.message,
        "collision_problem": r.collision_problem,
        "dof": r.model.dof(),
        "joints": r.model.joint_names(),
        "T": r.duration,
        "energy": r.energy,
        "iterations": r.iterations,
        "free_space": {
            "T": r.free_space_duration,
            "iterations": r.free_space_iterations,
        },
        "timings": {
            "solve_seconds": r.solve_seconds,
            "total_seconds": r.total_seconds,
        },
        "min_clearance": if r.clearances.is_empty() { serde_json::Value::Null } else { json!(r.min_clearance()) },
        "clearances": r.clearances,
        "worst_limit_excess": r.worst_limit_excess(),
        "limit_violation": c.max_violation(),
        "limits": {
            "samples": c.samples,
            "torque": c.torque,
            "velocity": c.velocity,
            "acceleration": c.acceleration,
            "cartesian_speed": c.cartesian_speed,
        },
        "solver": {
            "rounds": r.rounds,
        },
        "grid": {
            "s": r.timing.s,
            "b": r.timing.b,
            "t": r.timing.t,
        },
    })
}

fn sdot_plot(r: &RobotResult) -> String {
    let curve = |t: &crate::topp::Timing| -> Vec<(f64, f64)> {
        t.s.iter().zip(&t.b).map(|(&s, &b)| (s, b.sqrt())).collect()
    };
    LinePlot::new(
        &format!("{}: path speed (T = {:.4} s)", r.name, r.timing.duration()),
        "s [-]",
        "sdot [1/s]",
    )
    .with(Series::line("solution", curve(&r.timing)))
    .with(Series::dashed(
        &format!("free space (T = {:.4} s)", r.free_space_duration),
        curve(&r.free_space_timing),
    ))
    .to_svg()
}

fn torque_plots(r: &RobotResult, rate_hz: f64) -> Result<String, String> {
    let states = r.sample(rate_hz).map_err(|e| e.to_string())?;
    let plots: Vec<String> = r
        .model
        .joints()
        .iter()
        .enumerate()
        .map(|(i, joint)| {
            let unit = match joint.kind() {
                crate::robot::JointKind::Prismatic => "N",
                _ => "N m",
            };
            let (lo, hi) = (r.limits.torque_lower[i], r.limits.torque_upper[i]);
            LinePlot::new(
                &format!("{}: torque of {}", r.name, joint.name()),
                "s [-]",
                &format!("tau [{unit}]"),
            )
            .with_reference(hi, "upper")
            .with_reference(lo, "lower")
            .with(Series::line(
                "tau",
                states.iter().map(|js| (js.path.s, js.tau[i])).collect(),
            ))
            .to_svg()
        })
        .collect();
    Ok(crate::plot::grid_of_svgs(&plots, 2, 0.6))
}

fn clearance_plot(r: &RobotResult, rate_hz: f64) -> Result<String, String> {
    let path: &ScenarioPath = &r.path;
    let mut evaluator = ClearanceEvaluator::new(&r.model, path, &r.scene);
    let mut curves = vec![Vec::new(); r.scene.pairs.len()];
    let mut distances = Vec::new();
    for t in controller_times(r.timing.duration(), rate_hz) {
        let state = evaluator
            .distances_at(&r.timing, t, &mut distances)
            .map_err(|e| e.to_string())?;
        for (k, d) in distances.iter().enumerate() {
            curves[k].push((state.s, *d));
        }
    }
    let title = match r.scene.pairs.as_slice() {
        [only] => format!("{}: clearance {}", r.name, only.name),
        _ => format!("{}: clearance per pair", r.name),
    };
    let mut plot = LinePlot::new(&title, "s [-]", "distance [m]");
    let eps: BTreeSet<u64> = r.scene.pairs.iter().map(|p| p.eps.to_bits()).collect();
    for e in eps {
        let e = f64::from_bits(e);
        plot = plot.with_reference(e, &format!("eps = {e} m"));
    }
    for (p, curve) in r.scene.pairs.iter().zip(curves) {
        plot = plot.with(Series::line(&legend_text(&p.name), curve));
    }
    Ok(plot.to_svg())
}

/// A legend entry short enough for the plot's legend column (18 characters).
fn legend_text(name: &str) -> String {
    if name.chars().count() <= 18 {
        name.to_string()
    } else {
        let head: String = name.chars().take(17).collect();
        format!("{head}…")
    }
}

/// The scene at `instants` times: bodies and obstacles of every robot.
fn scene_picture(result: &ScenarioResult) -> Result<String, String> {
    let robots: Vec<&RobotResult> = result.robots.iter().collect();
    let t_max = robots
        .iter()
        .map(|r| r.timing.duration())
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max);
    let n = result.output.scene_instants.max(2);
    let mut times: Vec<f64> = (0..n).map(|k| t_max * k as f64 / (n - 1) as f64).collect();
    // The closest approach (smallest margin) replaces the nearest instant.
    let closest = robots
        .iter()
        .flat_map(|r| r.clearances.iter())
        .min_by(|a, b| (a.min_distance - a.eps).total_cmp(&(b.min_distance - b.eps)));
    let mut closest_label = String::new();
    if let Some(c) = closest {
        if c.t.is_finite() {
            let k = (1..n - 1)
                .min_by(|&a, &b| (times[a] - c.t).abs().total_cmp(&(times[b] - c.t).abs()))
                .unwrap_or(0);
            times[k] = c.t;
            closest_label = format!(
                "; closest approach {} = {:.4} m at t = {:.3} s",
                c.name, c.min_distance, c.t
            );
        }
    }
    // Obstacles with a given motion, once each (robot obstacles are drawn as their robots).
    let mut obstacles = Vec::new();
    let mut names = BTreeSet::new();
    for r in &robots {
        for o in &r.scene.obstacles {
            if !o.name().contains('/') && names.insert(o.name().to_string()) {
                obstacles.push(o.clone());
            }
        }
    }
    // The tip's path of every robot, in the background.
    let mut background = Vec::new();
    for r in &robots {
        let mut data = RobotData::new(&r.model);
        let mut point = PathPoint::zeros(r.model.dof());
        let path: &ScenarioPath = &r.path;
        let mut trace = Vec::new();
        for k in 0..=100 {
            path.evaluate_into(k as f64 / 100.0, &mut point)
                .map_err(|e| e.to_string())?;
            trace.push(
                frame_pose(&r.model, &mut data, point.q.as_slice(), r.model.tip_frame())
                    .map_err(|e| e.to_string())?
                    .translation,
            );
        }
        background.push(
            Wireframe::polyline(&format!("{} tip path", r.name), "#bbbbbb", 1.0, &trace).dashed(),
        );
    }
    let mut instants = Vec::new();
    for &t in &times {
        let mut wires = Vec::new();
        for (i, r) in robots.iter().enumerate() {
            let color = ROBOT_COLORS[i % ROBOT_COLORS.len()];
            let state = r.timing.state_at(t);
            let mut data = RobotData::new(&r.model);
            let mut point = PathPoint::zeros(r.model.dof());
            let path: &ScenarioPath = &r.path;
            path.evaluate_into(state.s, &mut point)
                .map_err(|e| e.to_string())?;
            let q = point.q.as_slice();
            let mut joints = vec![r.model.base_pose().translation];
            joints.extend(
                forward_kinematics(&r.model, &mut data, q)
                    .map_err(|e| e.to_string())?
                    .iter()
                    .map(|p| p.translation),
            );
            joints.push(
                frame_pose(&r.model, &mut data, q, r.model.tip_frame())
                    .map_err(|e| e.to_string())?
                    .translation,
            );
            wires.push(Wireframe::polyline(
                &format!("{} links", r.name),
                "#555555",
                2.5,
                &joints,
            ));
            let mut segments: Vec<[Vector3<f64>; 2]> = Vec::new();
            for body in &r.scene.bodies {
                let pose = body
                    .pose(&r.model, &mut data, q)
                    .map_err(|e| e.to_string())?;
                for part in body.parts() {
                    segments.extend(polyhedron_edges(part, &pose));
                }
            }
            if !segments.is_empty() {
                wires.push(Wireframe::new(
                    &format!("{} bodies", r.name),
                    color,
                    1.2,
                    segments,
                ));
            }
        }
        for o in &obstacles {
            let pose = o.pose_at(t);
            let segments = o
                .parts()
                .iter()
                .flat_map(|p| polyhedron_edges(p, &pose))
                .collect();
            wires.push(Wireframe::new(
                &format!("obstacle {}", o.name()),
                OBSTACLE_COLOR,
                1.2,
                segments,
            ));
        }
        instants.push(SceneInstant {
            label: format!("t = {t:.3} s"),
            wires,
        });
    }
    Ok(ScenePicture {
        title: format!("{}: robots and obstacles{closest_label}", result.name),
        instants,
        background,
    }
    .to_svg())
}
