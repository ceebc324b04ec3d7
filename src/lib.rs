#![warn(missing_docs)]
//! # toppath
//!
//! Time-optimal path following for robot arms that avoid moving obstacles.
//!
//! A robot with `n` joints follows a given geometric path `q(s)`, `s ∈ [0, 1]`. With
//! `b(s) = ṡ²` and `a(s) = s̈` the joint torques are linear in `(a, b)`:
//! `τ(s) = m(s) a + c(s) b + g(s)`, and the motion time `T = ∫₀¹ b^{-1/2} ds` is convex
//! (Verscheure et al., IEEE TAC 2009). Collision avoidance with moving convex obstacles adds the
//! dual (separating-hyperplane) constraints of Debrouwere et al. (RoMoCo 2013), which make the
//! problem a sparse nonconvex NLP.
//!
//! The crate is organised as data flows through it:
//! - [`nlp`]: a solver-agnostic sparse NLP made of small blocks, with exact derivatives by
//!   forward-mode automatic differentiation (num-dual);
//! - [`solvers`]: solver backends behind one trait ([`nlp::NlpSolver`]); Ipopt is the first.
//! - [`scalar`]: the scalar trait shared by every generic computation;
//! - [`spatial`]: placements and rigid-body inertias;
//! - [`robot`]: the immutable robot model and its URDF loader;
//! - [`algorithm`]: forward kinematics, frame Jacobians, RNEA and the mass matrix, generic over
//!   the scalar, on a model and a separate workspace;
//! - [`path`]: geometric paths `q(s)`, `s ∈ [0, 1]`, in joint space and in Cartesian space;
//! - [`path_dynamics`]: the projected dynamics `m(s)`, `c(s)`, `g(s)` of a robot on a path;
//! - [`topp`]: free-space time-optimal path following (problem 5): transcription, solve,
//!   trajectories and the independent checker;
//! - [`scenarios`]: the paper's reference scenarios, shared by examples, tests and benchmarks.

pub mod algorithm;
pub mod nlp;
pub mod path;
pub mod path_dynamics;
pub mod robot;
pub mod scalar;
pub mod scenarios;
pub mod solvers;
pub mod spatial;
pub mod topp;
