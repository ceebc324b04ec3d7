//! Solver backends. NLP backends implement [`crate::nlp::NlpSolver`]: [`ipopt`] (Debian's
//! libipopt, MUMPS or [`kkt`]'s LDLᵀ as its linear solver through MA27's slot),
//! [`interior_point`] (native), and [`fallback`] (one, then another); the conic backend
//! ([`clarabel`]) takes a [`clarabel::ConicProblem`]. [`kkt`] factors Newton systems for both
//! interior-point methods. Problem code never sees their own types.

pub mod clarabel;
pub mod fallback;
pub mod interior_point;
pub mod ipopt;
pub mod kkt;
mod ldl;
