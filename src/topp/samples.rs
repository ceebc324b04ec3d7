//! The path quantities the transcription needs, sampled at the grid nodes and midpoints.

use nalgebra::DVector;

/// Path and projected-dynamics values at one path parameter `s` (vectors of length `n`).
///
/// Along the path, `τ(s) = m(s) s̈ + c(s) ṡ² + g(s)` and `q̈ = q'(s) s̈ + q''(s) ṡ²`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSample {
    /// Path parameter.
    pub s: f64,
    /// `q'(s)` (rad or m per unit of `s`).
    pub dq: DVector<f64>,
    /// `q''(s)`.
    pub ddq: DVector<f64>,
    /// `m(s) = M(q) q'` (N·m per unit of `s̈`).
    pub m: DVector<f64>,
    /// `c(s) = M(q) q'' + C(q, q') q'` (N·m per unit of `ṡ²`).
    pub c: DVector<f64>,
    /// `g(s)`, gravity torques (N·m).
    pub g: DVector<f64>,
    /// For each Cartesian speed limit: `‖J_v(q) q'‖`, the frame speed per unit of `ṡ` (m).
    pub frame_speed_gain: Vec<f64>,
}

/// Samples at the `N + 1` nodes and the `N` interval midpoints of a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct PathSamples {
    /// At `s_0 … s_N`.
    pub nodes: Vec<PointSample>,
    /// At `(s_k + s_{k+1}) / 2`, `k = 0 … N−1`.
    pub midpoints: Vec<PointSample>,
}
