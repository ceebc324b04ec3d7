//! Named Ipopt configurations (presets) over [`IpoptOptions`].

use super::options::{HessianMode, IpoptOptions, MuStrategy};
use crate::nlp::SolveError;

/// Named Ipopt configurations: the three choices that decide most of a solve's cost, exact
/// Hessian or limited-memory quasi-Newton, adaptive or monotone barrier update, warm start on or
/// off. [`IpoptPreset::options`] gives Ipopt's defaults with the preset's choices;
/// [`IpoptPreset::apply`] puts them onto a problem's tuned options (e.g.
/// [`crate::topp::FreeSpaceBackend::default_ipopt`] or
/// [`crate::collision::CollisionBackend::default_ipopt`]) and keeps everything else.
///
/// A warm-start preset needs the multipliers of a previous solution in the
/// [`crate::nlp::StartPoint`] (e.g. [`crate::topp::solve_free_space_warm`]); a solve without
/// them is rejected with [`SolveError::InvalidStart`].
///
/// ```
/// use toppath::solvers::ipopt::{HessianMode, IpoptPreset, MuStrategy};
///
/// let preset: IpoptPreset = "limited-memory-monotone".parse().unwrap();
/// assert_eq!(preset, IpoptPreset::LimitedMemoryMonotone);
/// let options = preset.options();
/// assert_eq!(options.hessian, HessianMode::LimitedMemory);
/// assert_eq!(options.mu_strategy, MuStrategy::Monotone);
/// assert!(!options.warm_start);
/// assert_eq!(IpoptPreset::ALL.len(), 8);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum IpoptPreset {
    /// Exact Hessian, adaptive barrier, cold start.
    ExactAdaptive,
    /// Exact Hessian, monotone (Fiacco–McCormick) barrier, cold start.
    ExactMonotone,
    /// L-BFGS Hessian, adaptive barrier, cold start.
    LimitedMemoryAdaptive,
    /// L-BFGS Hessian, monotone barrier, cold start.
    LimitedMemoryMonotone,
    /// Exact Hessian, adaptive barrier, warm start from given multipliers.
    ExactAdaptiveWarm,
    /// Exact Hessian, monotone barrier, warm start.
    ExactMonotoneWarm,
    /// L-BFGS Hessian, adaptive barrier, warm start.
    LimitedMemoryAdaptiveWarm,
    /// L-BFGS Hessian, monotone barrier, warm start.
    LimitedMemoryMonotoneWarm,
}

impl IpoptPreset {
    /// Every preset, cold starts first.
    pub const ALL: [IpoptPreset; 8] = [
        IpoptPreset::ExactAdaptive,
        IpoptPreset::ExactMonotone,
        IpoptPreset::LimitedMemoryAdaptive,
        IpoptPreset::LimitedMemoryMonotone,
        IpoptPreset::ExactAdaptiveWarm,
        IpoptPreset::ExactMonotoneWarm,
        IpoptPreset::LimitedMemoryAdaptiveWarm,
        IpoptPreset::LimitedMemoryMonotoneWarm,
    ];

    /// The Hessian choice.
    pub fn hessian(&self) -> HessianMode {
        use IpoptPreset::*;
        match self {
            ExactAdaptive | ExactMonotone | ExactAdaptiveWarm | ExactMonotoneWarm => {
                HessianMode::Exact
            }
            _ => HessianMode::LimitedMemory,
        }
    }

    /// The barrier update.
    pub fn mu_strategy(&self) -> MuStrategy {
        use IpoptPreset::*;
        match self {
            ExactAdaptive
            | LimitedMemoryAdaptive
            | ExactAdaptiveWarm
            | LimitedMemoryAdaptiveWarm => MuStrategy::Adaptive,
            _ => MuStrategy::Monotone,
        }
    }

    /// Whether the preset warm-starts from given multipliers.
    pub fn warm_start(&self) -> bool {
        use IpoptPreset::*;
        matches!(
            self,
            ExactAdaptiveWarm
                | ExactMonotoneWarm
                | LimitedMemoryAdaptiveWarm
                | LimitedMemoryMonotoneWarm
        )
    }

    /// The name [`IpoptPreset::from_str`](std::str::FromStr) reads, e.g. `exact-adaptive` or
    /// `limited-memory-monotone-warm`.
    pub fn name(&self) -> &'static str {
        use IpoptPreset::*;
        match self {
            ExactAdaptive => "exact-adaptive",
            ExactMonotone => "exact-monotone",
            LimitedMemoryAdaptive => "limited-memory-adaptive",
            LimitedMemoryMonotone => "limited-memory-monotone",
            ExactAdaptiveWarm => "exact-adaptive-warm",
            ExactMonotoneWarm => "exact-monotone-warm",
            LimitedMemoryAdaptiveWarm => "limited-memory-adaptive-warm",
            LimitedMemoryMonotoneWarm => "limited-memory-monotone-warm",
        }
    }

    /// Ipopt's defaults ([`IpoptOptions::default`]) with this preset's three choices.
    pub fn options(&self) -> IpoptOptions {
        self.apply(IpoptOptions::default())
    }

    /// `base` with this preset's Hessian, barrier update and warm start; every other field and
    /// option of `base` is kept, except that a monotone preset turns `mehrotra` off:
    /// Mehrotra's predictor-corrector (the free-space default) runs its own adaptive barrier
    /// update and would silently override the preset.
    pub fn apply(&self, base: IpoptOptions) -> IpoptOptions {
        let mut options = IpoptOptions {
            hessian: self.hessian(),
            mu_strategy: self.mu_strategy(),
            warm_start: self.warm_start(),
            ..base
        };
        if self.mu_strategy() == MuStrategy::Monotone {
            options.mehrotra = false;
        }
        options
    }
}

impl std::fmt::Display for IpoptPreset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for IpoptPreset {
    type Err = SolveError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        IpoptPreset::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| SolveError::InvalidOption {
                name: "preset".to_string(),
                value: s.to_string(),
                reason: format!(
                    "unknown Ipopt preset; known: {}",
                    IpoptPreset::ALL.map(|p| p.name()).join(", ")
                ),
            })
    }
}

#[cfg(test)]
mod preset_tests {
    use super::*;

    #[test]
    fn every_preset_round_trips_its_name_and_combination() {
        let mut seen = Vec::new();
        for p in IpoptPreset::ALL {
            assert_eq!(p.name().parse::<IpoptPreset>().unwrap(), p);
            let combination = (p.hessian(), p.mu_strategy(), p.warm_start());
            assert!(!seen.contains(&combination), "{p} repeats a combination");
            seen.push(combination);
            let o = p.options();
            assert_eq!(
                (o.hessian, o.mu_strategy, o.warm_start),
                (p.hessian(), p.mu_strategy(), p.warm_start())
            );
            o.validate().unwrap();
        }
        assert_eq!(seen.len(), 8);
        let err = "fast".parse::<IpoptPreset>().unwrap_err();
        assert!(err.to_string().contains("exact-adaptive"), "{err}");
    }

    #[test]
    fn apply_keeps_the_base_and_drops_mehrotra_for_monotone() {
        let base = IpoptOptions {
            tolerance: 1e-9,
            bound_relax_factor: 0.0,
            mehrotra: true,
            ..IpoptOptions::default()
        }
        .with_lean_mumps();
        let adaptive = IpoptPreset::ExactAdaptive.apply(base.clone());
        assert_eq!(adaptive.tolerance, 1e-9);
        assert_eq!(adaptive.bound_relax_factor, 0.0);
        assert!(adaptive.mehrotra && !adaptive.mumps.matrix_scaling);
        let monotone = IpoptPreset::LimitedMemoryMonotoneWarm.apply(base);
        assert!(!monotone.mehrotra && !monotone.mumps.matrix_scaling);
        assert!(monotone.warm_start);
    }
}
