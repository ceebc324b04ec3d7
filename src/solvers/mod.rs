//! Solver backends. NLP backends implement [`crate::nlp::NlpSolver`]; the conic backend
//! ([`clarabel`]) takes a [`clarabel::ConicProblem`]. Problem code never sees their own types.

pub mod clarabel;
pub mod fallback;
pub mod interior_point;
pub mod ipopt;
pub mod kkt;
