//! The line plots of one robot's result: path speed, torques with their limits, clearances
//! with `ε`.

use std::collections::BTreeSet;

use super::error::OutputError;
use crate::collision::ClearanceEvaluator;
use crate::plot::{grid_of_plots, LinePlot, Series};
use crate::scenario::result::RobotResult;
use crate::scenario::ScenarioPath;
use crate::topp::{controller_times, JointState};

/// `ROBOT_sdot.svg`: `ṡ(s)` of the solution and of the free-space solution.
pub(super) fn sdot_plot(r: &RobotResult, file: &str) -> Result<String, OutputError> {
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
    .map_err(|source| plot_error(file, source))
}

/// `ROBOT_torques.svg`: per joint `τ(s)` of the motion samples `states` with its limits, two
/// plots a row.
pub(super) fn torque_plots(
    r: &RobotResult,
    states: &[JointState],
    file: &str,
) -> Result<String, OutputError> {
    let plots: Vec<LinePlot> = r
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
        })
        .collect();
    grid_of_plots(&plots, 2, 0.6).map_err(|source| plot_error(file, source))
}

/// `ROBOT_clearance.svg`: per pair the distance vs `s` at `rate_hz`, with each pair's `ε`.
pub(super) fn clearance_plot(
    r: &RobotResult,
    rate_hz: f64,
    file: &str,
) -> Result<String, OutputError> {
    let path: &ScenarioPath = &r.path;
    let mut evaluator = ClearanceEvaluator::new(&r.model, path, &r.scene);
    let mut curves = vec![Vec::new(); r.scene.pairs().len()];
    let mut distances = Vec::new();
    for t in controller_times(r.timing.duration(), rate_hz) {
        let state = evaluator
            .distances_at(&r.timing, t, &mut distances)
            .map_err(|source| OutputError::Clearance {
                file: file.to_string(),
                source,
            })?;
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
    plot.to_svg().map_err(|source| plot_error(file, source))
}

pub(super) fn plot_error(file: &str, source: crate::plot::PlotError) -> OutputError {
    OutputError::Plot {
        file: file.to_string(),
        source,
    }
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
