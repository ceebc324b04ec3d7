//! Output files of a solved scenario: trajectory CSV, `result.json`, SVG plots
//! ([`plots`]) and the scene picture ([`scene_picture`]); errors are [`OutputError`]s.

mod error;
mod plots;
mod scene_picture;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use serde_json::json;

pub use self::error::OutputError;
use super::result::{RobotResult, ScenarioResult};
use crate::topp::write_csv_states;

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
    /// [`OutputError`] naming the file whose motion, plot or JSON could not be made.
    pub fn render_outputs(
        &self,
        uncertified: UncertifiedMotions,
    ) -> Result<Vec<(String, Vec<u8>)>, OutputError> {
        let o = &self.output;
        // Per robot with outputs: its CSV's name (when written), and its motion at the
        // controller rate, sampled once for the CSV and the torque plot (the limit check's
        // states when it sampled the motion at this rate).
        let mut motions = Vec::new();
        for r in self.robots.iter().filter(|r| r.has_motion()) {
            let csv_name = match (r.is_certified(), uncertified) {
                (true, _) => Some(motion_file_name(&r.name)),
                (false, UncertifiedMotions::WriteMarked) => {
                    Some(uncertified_motion_file_name(&r.name))
                }
                (false, UncertifiedMotions::Omit) => None,
            };
            let csv_name = csv_name.filter(|_| o.trajectory_csv);
            if csv_name.is_none() && !o.plots {
                continue;
            }
            let file = csv_name
                .clone()
                .unwrap_or(format!("{}_torques.svg", r.name));
            let states = r
                .motion_states(o.rate_hz)
                .map_err(|source| OutputError::Sample { file, source })?;
            motions.push((r, csv_name, states));
        }
        let mut jobs: Vec<RenderJob<'_>> = Vec::new();
        for (r, csv_name, states) in &motions {
            let (r, states) = (*r, &states[..]);
            if let Some(name) = csv_name {
                jobs.push(Box::new(move || {
                    let mut buf = Vec::new();
                    write_csv_states(&mut buf, &r.model, states).map_err(|source| {
                        OutputError::Csv {
                            file: name.clone(),
                            source,
                        }
                    })?;
                    Ok(vec![(name.clone(), buf)])
                }));
            }
            if !o.plots {
                continue;
            }
            if !r.scene.pairs().is_empty() {
                let rate_hz = o.rate_hz;
                jobs.push(svg_job(format!("{}_clearance.svg", r.name), move |name| {
                    plots::clearance_plot(r, rate_hz, name)
                }));
            }
            jobs.push(svg_job(format!("{}_torques.svg", r.name), move |name| {
                plots::torque_plots(r, states, name)
            }));
            jobs.push(svg_job(format!("{}_sdot.svg", r.name), move |name| {
                plots::sdot_plot(r, name)
            }));
        }
        if o.scene {
            jobs.push(svg_job(scene_picture::SCENE_FILE.to_string(), |_| {
                scene_picture::scene_picture(self)
            }));
        }
        let mut files = render_at_once(jobs)?;
        if o.result_json {
            let text = serde_json::to_string_pretty(&self.to_json())? + "\n";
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
    /// [`OutputError`] naming the file or folder.
    pub fn write_outputs(
        &self,
        dir: &Path,
        uncertified: UncertifiedMotions,
    ) -> Result<WrittenOutputs, OutputError> {
        let files = self.render_outputs(uncertified)?;
        if let Some((name, _)) = files.iter().find(|(name, _)| !is_plain_file_name(name)) {
            return Err(OutputError::InvalidFileName {
                path: dir.join(name),
            });
        }
        std::fs::create_dir_all(dir).map_err(|source| OutputError::CreateFolder {
            path: dir.to_path_buf(),
            source,
        })?;
        let pid = std::process::id();
        let mut staged: Vec<(PathBuf, PathBuf)> = Vec::new();
        let cleanup = |staged: &[(PathBuf, PathBuf)]| {
            for (tmp, _) in staged {
                let _ = std::fs::remove_file(tmp);
            }
        };
        for (name, bytes) in &files {
            let tmp = dir.join(format!(".{name}.tmp-{pid}"));
            if let Err(source) = std::fs::write(&tmp, bytes) {
                cleanup(&staged);
                let _ = std::fs::remove_file(&tmp);
                return Err(OutputError::Write { path: tmp, source });
            }
            staged.push((tmp, dir.join(name)));
        }
        let mut out = WrittenOutputs::default();
        for (k, (tmp, target)) in staged.iter().enumerate() {
            if let Err(source) = std::fs::rename(tmp, target) {
                cleanup(&staged[k..]);
                return Err(OutputError::Rename {
                    from: tmp.clone(),
                    path: target.clone(),
                    source,
                });
            }
            out.written.push(target.clone());
        }
        for r in self.robots.iter().filter(|r| !r.is_certified()) {
            let stale = dir.join(motion_file_name(&r.name));
            match std::fs::symlink_metadata(&stale) {
                Ok(meta) if meta.is_file() || meta.file_type().is_symlink() => {
                    if let Err(source) = std::fs::remove_file(&stale) {
                        return Err(OutputError::RemoveStale {
                            path: stale,
                            source,
                        });
                    }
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

impl RobotResult {
    /// This robot's entry of `result.json` ([`ScenarioResult::to_json`]).
    pub fn to_json(&self) -> serde_json::Value {
        robot_json(self)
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
            "strategies": r.strategies,
            "start_delay": r.start_delay,
        },
        "grid": {
            "s": r.timing.s,
            "b": r.timing.b,
            "t": r.timing.t,
        },
    })
}

/// Output files as the rendering jobs make them.
type Rendered = Result<Vec<(String, Vec<u8>)>, OutputError>;

/// One rendering job: the files of one part of the outputs.
type RenderJob<'a> = Box<dyn FnOnce() -> Rendered + Send + 'a>;

/// The job that renders the picture `name` by `render` (given the name, for its errors).
fn svg_job<'a>(
    name: String,
    render: impl FnOnce(&str) -> Result<String, OutputError> + Send + 'a,
) -> RenderJob<'a> {
    Box::new(move || {
        let svg = render(&name)?;
        Ok(vec![(name, svg.into_bytes())])
    })
}

/// Runs the rendering jobs on two threads, this one and a scoped second one, each taking the
/// next job not yet taken, and returns their files in the jobs' order (the first error in that
/// order, as one after the other would; a panic on the second thread is resumed here).
/// box_conveyor: the CSV 17 M instructions, the clearance plot 16 M, the torque plot 9.5 M, the
/// scene picture 6 M, the `ṡ` plot 1 M. One thread per job was slower than two threads (each
/// new thread's allocations start in a fresh malloc arena; BENCHMARKS.md §16).
fn render_at_once(jobs: Vec<RenderJob<'_>>) -> Rendered {
    let count = jobs.len();
    let jobs: Vec<Mutex<Option<RenderJob<'_>>>> =
        jobs.into_iter().map(|job| Mutex::new(Some(job))).collect();
    let next = AtomicUsize::new(0);
    let work = || {
        let mut done = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(slot) = jobs.get(i) else {
                return done;
            };
            let job = slot
                .lock()
                .unwrap_or_else(|poisoned| poisoned.into_inner())
                .take()
                .expect("each job is taken once");
            done.push((i, job()));
        }
    };
    let mut results: Vec<Option<Rendered>> = (0..count).map(|_| None).collect();
    std::thread::scope(|scope| {
        let other = scope.spawn(work);
        for (i, result) in work() {
            results[i] = Some(result);
        }
        let theirs = other
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        for (i, result) in theirs {
            results[i] = Some(result);
        }
    });
    let mut files = Vec::new();
    for result in results {
        files.extend(result.expect("every job ran")?);
    }
    Ok(files)
}
