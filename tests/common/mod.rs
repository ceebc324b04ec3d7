//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;
use toppath::robot::{RobotModel, UrdfOptions};

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A path relative to the repository root (`../shared/...` reaches the shared folder).
pub fn repo_path(relative: &str) -> PathBuf {
    repo().join(relative)
}

/// The project's Panda: chain panda_link0 -> panda_link7, fingers locked at 0.
pub fn project_panda() -> RobotModel {
    RobotModel::from_urdf_file(
        repo_path("robots/panda.urdf"),
        &UrdfOptions::new("panda_link0", "panda_link7")
            .lock("panda_finger_joint1", 0.0)
            .lock("panda_finger_joint2", 0.0),
    )
    .expect("robots/panda.urdf loads")
}

/// The shared (third-party) Panda, same chain.
pub fn shared_panda() -> RobotModel {
    RobotModel::from_urdf_file(
        repo_path("../shared/robots/panda.urdf"),
        &UrdfOptions::new("panda_link0", "panda_link7"),
    )
    .expect("../shared/robots/panda.urdf loads")
}

/// Infinity-norm relative error `|a - b|_inf / |b|_inf` (absolute when `b` is below 1e-12).
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let diff = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let scale = b.iter().map(|y| y.abs()).fold(0.0, f64::max);
    if scale < 1e-12 {
        diff
    } else {
        diff / scale
    }
}

/// A small deterministic generator (SplitMix64) for test inputs.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    /// A vector of `n` uniforms in [lo, hi).
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }
    /// A configuration uniform within the model's position limits (clamped to ±3 rad when
    /// unlimited).
    pub fn config(&mut self, model: &RobotModel) -> Vec<f64> {
        model
            .joints()
            .iter()
            .map(|j| {
                let l = j.limits();
                self.uniform(l.lower.max(-3.0), l.upper.min(3.0))
            })
            .collect()
    }
}
