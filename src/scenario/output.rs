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

    /// The output files and their contents, without writing anything. A robot's motion is
    /// `ROBOT.csv` only when it is certified; an uncertified one (not certified, solver failed)
    /// is left out, or written as `ROBOT.uncertified.csv` with
    /// [`UncertifiedMotions::WriteMarked`]. Its plots and `result.json` (status and diagnosis)
    /// are written either way.
    ///
    /// # Errors
    /// [`ScenarioError::Output`] when a trajectory cannot be evaluated.
    pub fn render_outputs(
        &self,
        uncertified: UncertifiedMotions,
    ) -> Result<Vec<(String, Vec<u8>)>, ScenarioError> {
        let o = &self.output;
        let mut files = Vec::new();
        for r in self.robots.iter().filter(|r| r.has_motion()) {
            let fail = |e: String| ScenarioError::Output {
                path: format!("{}.csv", r.name),
                reason: e,
            };
            let csv_name = match (r.is_certified(), uncertified) {
                (true, _) => Some(motion_file_name(&r.name)),
                (false, UncertifiedMotions::WriteMarked) => {
                    Some(uncertified_motion_file_name(&r.name))
                }
                (false, UncertifiedMotions::Omit) => None,
            };
            if let (true, Some(csv_name)) = (o.trajectory_csv, csv_name) {
                let mut buf = Vec::new();
                let path: &ScenarioPath = &r.path;
                let mut evaluator = MotionEvaluator::new(&r.model, path);
                write_csv(&mut buf, &r.timing, &mut evaluator, o.rate_hz)
                    .map_err(|e| fail(e.to_string()))?;
                files.push((csv_name, buf));
            }
            if o.plots {
                files.push((format!("{}_sdot.svg", r.name), sdot_plot(r).into_bytes()));
                files.push((
                    format!("{}_torques.svg", r.name),
                    torque_plots(r, o.rate_hz).map_err(fail)?.into_bytes(),
                ));
                if !r.scene.pairs().is_empty() {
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
    /// missing):
    /// - `ROBOT.csv`: the motion at the controller rate (`t`, `s`, `ṡ`, then per joint `q`,
    ///   `q̇`, `q̈`, `τ`, units in the header; [`crate::topp::write_csv`]), for a certified robot
    ///   only; an uncertified motion only as `ROBOT.uncertified.csv`, and only with
    ///   [`UncertifiedMotions::WriteMarked`];
    /// - `ROBOT_sdot.svg` (`ṡ(s)` with the free-space one), `ROBOT_torques.svg` (per joint
    ///   `τ(s)` with its limits), `ROBOT_clearance.svg` (per pair distance vs `s` with `ε`);
    /// - `scene.svg`: bodies and obstacles in a top and a side view at several instants;
    /// - `result.json` ([`ScenarioResult::to_json`]).
    ///
    /// Robots without a motion (cannot be avoided, skipped) get no CSV and no plots. A
    /// `ROBOT.csv` left in `dir` by an earlier run for a robot whose motion is not certified
    /// now is removed, so that the folder never offers a motion under the certified name that
    /// this result does not certify. Every file is rendered first and written under a
    /// temporary name, then renamed: on an error nothing new is left in `dir`. Every name is
    /// one plain file name inside `dir` (robot names are validated when the scenario is read).
    ///
    /// # Errors
    /// [`ScenarioError::Output`] naming the file or folder.
    pub fn write_outputs(
        &self,
        dir: &Path,
        uncertified: UncertifiedMotions,
    ) -> Result<WrittenOutputs, ScenarioError> {
        let files = self.render_outputs(uncertified)?;
        let io = |path: &Path, e: std::io::Error| ScenarioError::Output {
            path: path.display().to_string(),
            reason: e.to_string(),
        };
        for (name, _) in &files {
            if !is_plain_file_name(name) {
                return Err(ScenarioError::Output {
                    path: dir.join(name).display().to_string(),
                    reason: "internal: an output name is not one plain file name".to_string(),
                });
            }
        }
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
        let mut out = WrittenOutputs::default();
        for (k, (tmp, target)) in staged.iter().enumerate() {
            if let Err(e) = std::fs::rename(tmp, target) {
                cleanup(&staged[k..]);
                return Err(io(target, e));
            }
            out.written.push(target.clone());
        }
        for r in self.robots.iter().filter(|r| !r.is_certified()) {
            let stale = dir.join(motion_file_name(&r.name));
            match std::fs::symlink_metadata(&stale) {
                Ok(meta) if meta.is_file() || meta.file_type().is_symlink() => {
                    std::fs::remove_file(&stale).map_err(|e| io(&stale, e))?;
                    out.removed.push(stale);
                }
                _ => {}
            }
        }
        Ok(out)
    }
}

/// Whether [`ScenarioResult::write_outputs`] writes uncertified motions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UncertifiedMotions {
    /// Not at all (the default): only certified motions are written, as `ROBOT.csv`.
    #[default]
    Omit,
    /// As `ROBOT.uncertified.csv` (the CLI's `--keep-uncertified`), to inspect a motion that
    /// failed its certification; never under the certified name.
    WriteMarked,
}

/// What [`ScenarioResult::write_outputs`] did in the output folder.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct WrittenOutputs {
    /// The files written, in order.
    pub written: Vec<PathBuf>,
    /// Motions `ROBOT.csv` of an earlier run that were removed because this run does not
    /// certify that robot's motion.
    pub removed: Vec<PathBuf>,
}

/// The file of a certified motion: `ROBOT.csv`.
pub fn motion_file_name(robot: &str) -> String {
    format!("{robot}.csv")
}

/// The file of an uncertified motion kept on request: `ROBOT.uncertified.csv`.
pub fn uncertified_motion_file_name(robot: &str) -> String {
    format!("{robot}.uncertified.csv")
}

/// `true` for a name that is one normal path component (no separator, not `.`/`..`, no NUL).
fn is_plain_file_name(name: &str) -> bool {
    let mut parts = Path::new(name).components();
    matches!(parts.next(), Some(std::path::Component::Normal(_)))
        && parts.next().is_none()
        && !name.contains(['/', '\\', '\0'])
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
    let states = r.sample_uncertified(rate_hz).map_err(|e| e.to_string())?;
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
    let mut curves = vec![Vec::new(); r.scene.pairs().len()];
    let mut distances = Vec::new();
    for t in controller_times(r.timing.duration(), rate_hz) {
        let state = evaluator
            .distances_at(&r.timing, t, &mut distances)
            .map_err(|e| e.to_string())?;
        for (k, d) in distances.iter().enumerate() {
            curves[k].push((state.s, *d));
        }
    }
    let title = match r.scene.pairs() {
        [only] => format!("{}: clearance {}", r.name, only.name),
        _ => format!("{}: clearance per pair", r.name),
    };
    let mut plot = LinePlot::new(&title, "s [-]", "distance [m]");
    let eps: BTreeSet<u64> = r.scene.pairs().iter().map(|p| p.eps.to_bits()).collect();
    for e in eps {
        let e = f64::from_bits(e);
        plot = plot.with_reference(e, &format!("eps = {e} m"));
    }
    for (p, curve) in r.scene.pairs().iter().zip(curves) {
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
        for o in r.scene.obstacles() {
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
            for body in r.scene.bodies() {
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
