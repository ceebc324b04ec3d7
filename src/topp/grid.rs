//! The path grid `0 = s_0 < s_1 < … < s_N = 1`.

use super::error::ToppError;

/// Nodes of the discretisation in the path parameter (`N + 1` values, `N ≥ 2` intervals).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Grid {
    nodes: Vec<f64>,
}

impl Grid {
    /// `N` equal intervals: `s_k = k / N`.
    pub fn uniform(intervals: usize) -> Result<Self, ToppError> {
        if intervals < 2 {
            return Err(ToppError::InvalidSetting {
                field: "intervals".to_string(),
                reason: format!("N = {intervals}; at least 2 intervals are needed"),
            });
        }
        Ok(Self {
            nodes: (0..=intervals)
                .map(|k| k as f64 / intervals as f64)
                .collect(),
        })
    }

    /// Given nodes; they must start at 0, end at 1 and increase strictly.
    pub fn from_nodes(nodes: Vec<f64>) -> Result<Self, ToppError> {
        let invalid = |reason: String| ToppError::InvalidSetting {
            field: "grid.nodes".to_string(),
            reason,
        };
        if nodes.len() < 3 {
            return Err(invalid(format!(
                "{} nodes given; at least 3 (2 intervals) are needed",
                nodes.len()
            )));
        }
        if nodes[0] != 0.0 || nodes[nodes.len() - 1] != 1.0 {
            return Err(invalid(format!(
                "the nodes must start at 0 and end at 1 (found {} .. {})",
                nodes[0],
                nodes[nodes.len() - 1]
            )));
        }
        if let Some(k) = nodes
            .windows(2)
            .position(|w| w[1].is_nan() || w[0].is_nan() || w[1] <= w[0])
        {
            return Err(invalid(format!(
                "nodes must increase strictly: s[{}] = {} is followed by s[{}] = {}",
                k,
                nodes[k],
                k + 1,
                nodes[k + 1]
            )));
        }
        Ok(Self { nodes })
    }

    /// Number of intervals `N`.
    pub fn intervals(&self) -> usize {
        self.nodes.len() - 1
    }

    /// The nodes `s_0 … s_N`.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// Length `Δs_k = s_{k+1} − s_k` of interval `k`.
    pub fn step(&self, k: usize) -> f64 {
        self.nodes[k + 1] - self.nodes[k]
    }

    /// Midpoint of interval `k`.
    pub fn midpoint(&self, k: usize) -> f64 {
        0.5 * (self.nodes[k] + self.nodes[k + 1])
    }

    /// The interval that contains `s` (the last one for `s = 1`).
    pub fn interval_of(&self, s: f64) -> usize {
        let n = self.intervals();
        match self.nodes.binary_search_by(|v| v.total_cmp(&s)) {
            Ok(k) => k.min(n - 1),
            Err(k) => k.saturating_sub(1).min(n - 1),
        }
    }
}
