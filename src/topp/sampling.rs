//! Sampling the path and its projected dynamics at the grid nodes and midpoints.

use super::error::ToppError;
use super::grid::Grid;
use super::limits::Limits;
use super::samples::{PathSamples, PointSample};
use crate::algorithm::{frame_jacobian, AttachedFrame, RobotData};
use crate::path::{GeometricPath, PathPoint};
use crate::path_dynamics::{projected_dynamics_into, PathDynamics};
use crate::robot::RobotModel;

/// Evaluates `q'`, `q''`, `m`, `c`, `g` (and the frame speed gains of the Cartesian limits) at
/// every node and midpoint of `grid`.
pub fn sample_path(
    model: &RobotModel,
    path: &dyn GeometricPath,
    grid: &Grid,
    limits: &Limits,
) -> Result<PathSamples, ToppError> {
    crate::work_counts::count_path_sampling();
    let n = model.dof();
    if path.dof() != n {
        return Err(ToppError::InvalidSetting {
            field: "path".to_string(),
            reason: format!(
                "the path has {} joints, robot '{}' has {n}",
                path.dof(),
                model.name()
            ),
        });
    }
    let frames: Vec<AttachedFrame> = limits
        .cartesian_speed
        .iter()
        .enumerate()
        .map(|(k, c)| {
            model
                .frame_id(&c.frame)
                .map(AttachedFrame::at)
                .ok_or_else(|| ToppError::InvalidSetting {
                    field: format!("limits.cartesian_speed[{k}].frame"),
                    reason: format!("no frame named '{}' in robot '{}'", c.frame, model.name()),
                })
        })
        .collect::<Result<_, _>>()?;
    let mut data = RobotData::new(model);
    let mut point = PathPoint::zeros(n);
    let mut dynamics = PathDynamics::zeros(n);
    let mut sample = |s: f64| -> Result<PointSample, ToppError> {
        let fail = |reason: String| ToppError::Evaluation { s, reason };
        path.evaluate_into(s, &mut point)
            .map_err(|e| fail(e.to_string()))?;
        projected_dynamics_into(
            model,
            &mut data,
            point.q.as_slice(),
            point.dq.as_slice(),
            point.ddq.as_slice(),
            &mut dynamics,
        )
        .map_err(|e| fail(e.to_string()))?;
        let mut gains = Vec::with_capacity(frames.len());
        for frame in &frames {
            let jac = frame_jacobian(model, &mut data, point.q.as_slice(), frame)
                .map_err(|e| fail(e.to_string()))?;
            gains.push((jac.fixed_rows::<3>(0) * &point.dq).norm());
        }
        let values = [&point.dq, &point.ddq, &dynamics.m, &dynamics.c, &dynamics.g];
        if values.iter().any(|v| v.iter().any(|x| !x.is_finite())) {
            return Err(fail(
                "non-finite path derivative or dynamics value".to_string(),
            ));
        }
        Ok(PointSample {
            s,
            dq: point.dq.clone(),
            ddq: point.ddq.clone(),
            m: dynamics.m.clone(),
            c: dynamics.c.clone(),
            g: dynamics.g.clone(),
            frame_speed_gain: gains,
        })
    };
    let nodes = grid
        .nodes()
        .iter()
        .map(|&s| sample(s))
        .collect::<Result<Vec<_>, _>>()?;
    let midpoints = (0..grid.intervals())
        .map(|k| sample(grid.midpoint(k)))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(PathSamples { nodes, midpoints })
}
