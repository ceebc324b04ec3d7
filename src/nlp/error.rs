//! Errors of the NLP layer: building a problem and evaluating it.

use thiserror::Error;

/// A problem definition that cannot be built. Each variant names the offending item.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NlpBuildError {
    /// A bound or initial value is NaN, or a lower bound exceeds its upper bound.
    #[error("{item}: invalid bounds [{lower}, {upper}] (need lower <= upper, no NaN)")]
    InvalidBounds {
        /// Label of the variable or constraint, e.g. `b[3]`.
        item: String,
        /// Lower bound given.
        lower: f64,
        /// Upper bound given.
        upper: f64,
    },
    /// An initial value is not finite.
    #[error("variable {variable}: initial value {value} is not finite")]
    InvalidInitialValue {
        /// Label of the variable.
        variable: String,
        /// Value given.
        value: f64,
    },
    /// A block or linear term refers to a variable index that does not exist.
    #[error("{owner}: variable index {index} out of range (the problem has {count} variables)")]
    UnknownVariable {
        /// Label of the block or linear row.
        owner: String,
        /// Index given.
        index: usize,
        /// Number of variables declared so far.
        count: usize,
    },
    /// A block is registered with a variable list whose length differs from its input count,
    /// or with bound lists whose lengths differ from its output count.
    #[error("{owner}: {what} has length {found}, expected {expected}")]
    SizeMismatch {
        /// Label of the block.
        owner: String,
        /// Which list (`variables`, `lower bounds`, `upper bounds`).
        what: &'static str,
        /// Length given.
        found: usize,
        /// Length required.
        expected: usize,
    },
    /// The same variable appears twice in one block or linear row.
    #[error("{owner}: variable {variable} appears twice; merge the terms or pass it once")]
    DuplicateVariable {
        /// Label of the block or linear row.
        owner: String,
        /// Label of the repeated variable.
        variable: String,
    },
    /// A block declares a Hessian pair outside its inputs.
    #[error("{owner}: Hessian pair {pair:?} is outside the block's {inputs} inputs")]
    InvalidHessianPattern {
        /// Label of the block.
        owner: String,
        /// The pair declared.
        pair: (usize, usize),
        /// Number of inputs of the block.
        inputs: usize,
    },
    /// A linear coefficient is not finite.
    #[error("{owner}: coefficient {value} of variable {variable} is not finite")]
    InvalidCoefficient {
        /// Label of the linear row or objective.
        owner: String,
        /// Label of the variable.
        variable: String,
        /// Coefficient given.
        value: f64,
    },
}

/// Which evaluation of the NLP failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum EvalKind {
    /// Objective value.
    Objective,
    /// Objective gradient.
    Gradient,
    /// Constraint values.
    Constraints,
    /// Constraint Jacobian values.
    Jacobian,
    /// Hessian of the Lagrangian values.
    Hessian,
}

impl std::fmt::Display for EvalKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            EvalKind::Objective => "objective",
            EvalKind::Gradient => "objective gradient",
            EvalKind::Constraints => "constraints",
            EvalKind::Jacobian => "constraint Jacobian",
            EvalKind::Hessian => "Hessian of the Lagrangian",
        })
    }
}

/// A block produced a value that is not finite (NaN or infinite).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{kind}: block '{block}' {location} is {value} at its inputs {inputs:?}")]
pub struct EvalError {
    /// The evaluation that found the value.
    pub kind: EvalKind,
    /// Label of the block.
    pub block: String,
    /// Where in the block: `output 2`, `d output 1 / d input 0`, `Hessian entry (3, 1)`.
    pub location: String,
    /// The offending value (or derivative entry).
    pub value: f64,
    /// The block's input values (`f64` parts), for diagnosis.
    pub inputs: Vec<f64>,
}
