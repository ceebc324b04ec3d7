//! A part of a path: `σ ∈ [0, 1]` ↦ `s = s₀ + σ (s₁ − s₀)`, a [`GeometricPath`] of its own, so
//! that every step of the planner (grid, limits, Algorithm I, the braking) runs on it unchanged.

use crate::path::{check_eval, GeometricPath, PathError, PathPoint};
use crate::topp::Timing;

/// The part `[s₀, s₁]` of a path, reparametrised by `σ = (s − s₀) / (s₁ − s₀)`:
/// `q̃(σ) = q(s)`, `q̃' = L q'`, `q̃'' = L² q''` with `L = s₁ − s₀`, so a path speed `σ̇` is
/// `ṡ / L` and `b̃ = b / L²`.
pub struct PathSegment<'a> {
    path: &'a dyn GeometricPath,
    start: f64,
    end: f64,
    length: f64,
}

impl<'a> PathSegment<'a> {
    /// The segment `[start, 1]` of `path`; `start` must lie in `[0, 1)` (the caller checks).
    pub(crate) fn new(path: &'a dyn GeometricPath, start: f64) -> Self {
        Self::between(path, start, 1.0)
    }

    /// The segment `[start, end]` of `path`, `0 ≤ start < end ≤ 1` (the caller checks).
    pub(crate) fn between(path: &'a dyn GeometricPath, start: f64, end: f64) -> Self {
        Self {
            path,
            start,
            end,
            length: end - start,
        }
    }

    /// `s` of the whole path at segment parameter `σ` (exactly `s₁` at `σ = 1`).
    pub fn s_of(&self, sigma: f64) -> f64 {
        if sigma >= 1.0 {
            self.end
        } else {
            (self.start + sigma * self.length).min(self.end)
        }
    }

    /// `σ` of the segment at path parameter `s` (`s ≥ s₀`).
    pub fn sigma_of(&self, s: f64) -> f64 {
        ((s - self.start) / self.length).clamp(0.0, 1.0)
    }

    /// `L = s₁ − s₀`.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// A timing of the segment (`σ` nodes) as a timing of the whole path (`s` nodes, the same
    /// times): `s = s₀ + σ L`, `b = L² b̃`, `a = L ã`.
    pub fn to_path_timing(&self, timing: &Timing) -> Timing {
        let l = self.length;
        Timing {
            s: timing.s.iter().map(|&sigma| self.s_of(sigma)).collect(),
            b: timing.b.iter().map(|b| b * l * l).collect(),
            a: timing.a.iter().map(|a| a * l).collect(),
            t: timing.t.clone(),
        }
    }

    /// The part `s ≥ s₀` of a timing of the whole path after local time `t_from` (s), as a
    /// timing of the segment that starts at time 0 (`None` when less than one interval is
    /// left, or an interval rests at both ends). `s₀` must be the path parameter the timing
    /// has at `t_from`.
    pub fn from_path_timing(&self, timing: &Timing, t_from: f64) -> Option<Timing> {
        let l = self.length;
        let first = timing.s.partition_point(|&s| s <= self.start + 1e-12);
        if first >= timing.s.len() {
            return None;
        }
        let state = timing.state_at(t_from);
        let delay = (timing.t[0] - t_from).max(0.0);
        let mut sigma = vec![0.0];
        let mut b = vec![state.sdot * state.sdot / (l * l)];
        for k in first..timing.s.len() {
            sigma.push(self.sigma_of(timing.s[k]));
            b.push(timing.b[k] / (l * l));
        }
        let timing = Timing::on_nodes(&sigma, &b).ok()?;
        if delay > 0.0 {
            timing.delayed(delay).ok()
        } else {
            Some(timing)
        }
    }
}

impl GeometricPath for PathSegment<'_> {
    fn dof(&self) -> usize {
        self.path.dof()
    }

    fn evaluate_into(&self, sigma: f64, out: &mut PathPoint<f64>) -> Result<(), PathError> {
        check_eval(sigma, self.dof(), out)?;
        self.path.evaluate_into(self.s_of(sigma), out)?;
        let l = self.length;
        out.dq *= l;
        out.ddq *= l * l;
        Ok(())
    }

    fn joint_travel(&self, sigma_a: f64, sigma_b: f64) -> Option<Vec<f64>> {
        self.path
            .joint_travel(self.s_of(sigma_a), self.s_of(sigma_b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::{EndCondition, JointSpline, Parametrisation};

    #[test]
    fn a_segment_is_the_path_reparametrised_and_its_timings_map_back() {
        let waypoints: Vec<nalgebra::DVector<f64>> =
            [[0.0, 0.3], [0.5, -0.2], [0.9, 0.4], [1.2, 0.0]]
                .iter()
                .map(|w| nalgebra::DVector::from_row_slice(w))
                .collect();
        let path =
            JointSpline::through(&waypoints, Parametrisation::Uniform, EndCondition::Natural)
                .unwrap();
        let part = PathSegment::between(&path, 0.3, 0.8);
        for sigma in [0.0, 0.25, 0.6, 1.0] {
            let s = 0.3 + 0.5 * sigma;
            let (a, b) = (part.evaluate(sigma).unwrap(), path.evaluate(s).unwrap());
            assert!((a.q - &b.q).norm() < 1e-15);
            assert!((a.dq - b.dq * 0.5).norm() < 1e-15);
            assert!((a.ddq - b.ddq * 0.25).norm() < 1e-14);
        }
        assert_eq!(part.s_of(1.0), 0.8);
        // A timing of the segment and the same timing of the path have the same states.
        let grid = crate::topp::Grid::uniform(4).unwrap();
        let on_part = Timing::new(&grid, &[0.4, 1.0, 2.0, 1.0, 0.0]).unwrap();
        let on_path = part.to_path_timing(&on_part);
        for t in [0.0, 0.3, 0.7, on_part.duration()] {
            let (a, b) = (on_part.state_at(t), on_path.state_at(t));
            assert!((part.s_of(a.s) - b.s).abs() < 1e-12);
            assert!((a.sdot * 0.5 - b.sdot).abs() < 1e-12);
        }
        // And back, from a time inside it: the rest starts where the path timing is then.
        let rest = PathSegment::new(&path, on_path.state_at(0.3).s);
        let back = rest.from_path_timing(&on_path, 0.3).unwrap();
        let start = on_path.state_at(0.3);
        assert!((back.b[0].sqrt() * rest.length() - start.sdot).abs() < 1e-12);
        let later = on_path.state_at(0.5);
        assert!((rest.s_of(back.state_at(0.2).s) - later.s).abs() < 1e-9);
    }
}
