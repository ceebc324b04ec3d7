//! The canonical form every limit lowers to (toppra's habit): rows
//! `lower ≤ α a_k + β_lo b_k + β_hi b_{k+1} + γ ≤ upper` on the intervals of a grid, and node
//! bounds on `b`. Every backend of problem (5) and the collision transcription read only these
//! types ([`super::lower_limits`] builds them).

/// What a canonical row limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum LimitKind {
    /// A joint torque.
    Torque,
    /// A joint velocity.
    Velocity,
    /// A joint acceleration.
    Acceleration,
    /// The Cartesian speed of a frame (index into [`super::Limits::cartesian_speed`]).
    CartesianSpeed,
}

impl std::fmt::Display for LimitKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LimitKind::Torque => "torque",
            LimitKind::Velocity => "velocity",
            LimitKind::Acceleration => "acceleration",
            LimitKind::CartesianSpeed => "Cartesian speed",
        })
    }
}

/// `lower ≤ α a_k + β_lo b_k + β_hi b_{k+1} + γ ≤ upper` on interval `k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntervalRow {
    /// Interval index `k`.
    pub interval: usize,
    /// Path parameter of the point the row is evaluated at.
    pub s: f64,
    /// What the row limits.
    pub kind: LimitKind,
    /// Joint index (or Cartesian limit index).
    pub index: usize,
    /// Coefficient of `a_k`.
    pub alpha: f64,
    /// Coefficient of `b_k`.
    pub beta_lo: f64,
    /// Coefficient of `b_{k+1}`.
    pub beta_hi: f64,
    /// Constant term.
    pub gamma: f64,
    /// Lower limit.
    pub lower: f64,
    /// Upper limit.
    pub upper: f64,
}

/// All limits lowered onto the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct LoweredLimits {
    /// Canonical rows (torque, acceleration, midpoint speed rows).
    pub rows: Vec<IntervalRow>,
    /// Upper bound on `b` at each node (from velocity and Cartesian speed limits), `N + 1`.
    pub b_max: Vec<f64>,
}
