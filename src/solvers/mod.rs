//! Solver backends. Each implements [`crate::nlp::NlpSolver`]; problem code never sees them.

pub mod ipopt;
