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
//! # Quick start
//!
//! ```
//! use toppath::path::JointLine;
//! use toppath::robot::builtin;
//! use toppath::topp::{solve_free_space, FreeSpaceSettings, Limits};
//!
//! // 1. the robot (the project's Panda, chain panda_link0 -> panda_link7)
//! let model = builtin::panda().unwrap();
//! // 2. the path q(s), s in [0, 1]
//! let qa = [-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];
//! let qb = [0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];
//! let path = JointLine::new(&qa, &qb).unwrap();
//! // 3. the limits (URDF torques and velocities; override, scale or add acceleration limits)
//! let limits = Limits::from_model(&model);
//! // 4. solve on 200 intervals; the result carries the independent 1 kHz check
//! let settings = FreeSpaceSettings::with_intervals(200);
//! let solution = solve_free_space(&model, &path, &limits, &settings).unwrap();
//! assert!(solution.is_certified());
//! assert!((solution.duration - 0.8736).abs() < 1e-3);
//! ```
//!
//! # Avoiding a moving obstacle
//!
//! ```
//! use nalgebra::Vector3;
//! use toppath::collision::{solve_collision, CollisionScene, CollisionSettings};
//! use toppath::geometry::{ConvexPolyhedron, Motion, Obstacle, RobotBody};
//! use toppath::experiments::box_conveyor;
//! use toppath::spatial::Pose;
//!
//! let model = box_conveyor::robot().unwrap();
//! // A tube of radius 5 cm (8 faces) along the last link, and a box moving at 0.5 m/s.
//! let tube = ConvexPolyhedron::tube(Vector3::zeros(), Vector3::new(0.0, 0.0, 0.2), 0.05, 8)
//!     .unwrap();
//! let body = RobotBody::on_frame(&model, "tube", "panda_link7", Pose::identity(), vec![tube])
//!     .unwrap();
//! let start = Pose::from_translation(Vector3::new(0.2, 0.15, 0.3));
//! let motion = Motion::constant_velocity(start, Vector3::new(0.5, 0.0, 0.0), Vector3::zeros())
//!     .unwrap();
//! let cube = ConvexPolyhedron::cuboid(Vector3::repeat(0.1)).unwrap();
//! let obstacle = Obstacle::new("box", vec![cube], motion).unwrap();
//! // Keep them 1 cm apart; Algorithm I with collision intervals, N = 50.
//! let scene = CollisionScene::all_pairs(vec![body], vec![obstacle], 0.01).unwrap();
//! let limits = box_conveyor::limits(&model);
//! let settings = CollisionSettings::default();
//! let solution =
//!     solve_collision(&model, &box_conveyor::path(), &limits, &scene, &settings).unwrap();
//! // Certified: Ipopt converged and the 1 kHz check keeps 1 cm − 0.1 mm and every limit.
//! assert!(solution.is_certified());
//! assert!(solution.min_clearance() >= 0.01 - 1e-4);
//! assert!(solution.duration > solution.free_space_duration);
//! ```
//!
//! The crate is organised as data flows through it:
//! - [`nlp`]: a solver-agnostic sparse NLP made of small blocks, with exact derivatives by
//!   forward-mode automatic differentiation (num-dual);
//! - [`solvers`]: solver backends behind one trait ([`nlp::NlpSolver`]): Ipopt (with toppath's
//!   sparse LDLᵀ of [`solvers::kkt`] in its MA27 slot), the native interior-point method, and
//!   Clarabel for the conic form of problem (5);
//! - [`scalar`]: the scalar trait shared by every generic computation;
//! - [`spatial`]: placements and rigid-body inertias;
//! - [`robot`]: the immutable robot model and its URDF loader;
//! - [`algorithm`]: forward kinematics, frame Jacobians, RNEA and the mass matrix, generic over
//!   the scalar, on a model and a separate workspace;
//! - [`geometry`]: convex polyhedra in H-form, robot bodies and moving obstacles, GJK
//!   distances (parry) and the dual separation certificates of eq. (12);
//! - [`mesh`]: collision meshes (STL, OBJ, COLLADA), `package://` names resolved, and the
//!   conservative polyhedron of a mesh with at most a given number of faces;
//! - [`collision`]: collision avoidance with moving obstacles (problem 13) and Algorithm I, one
//!   step per file;
//! - [`path`]: geometric paths `q(s)`, `s ∈ [0, 1]`, in joint space and in Cartesian space;
//! - [`path_dynamics`]: the projected dynamics `m(s)`, `c(s)`, `g(s)` of a robot on a path;
//! - [`topp`]: free-space time-optimal path following (problem 5): the problem prepared once
//!   ([`topp::FreeSpaceProblem`]), its backends, trajectories and the independent checker;
//! - [`collision`] (above) builds on it: Algorithm I takes the prepared problem and its
//!   free-space solution;
//! - [`replan`]: online re-planning of the rest of the path from the executed state against
//!   updated obstacle estimates, under a time budget, with a certified stop as the fallback;
//! - [`plot`]: SVG line plots and scene pictures for reports (plotters);
//! - [`experiments`]: the paper's experiments (box on a conveyor, two robots), shared by examples,
//!   tests and benchmarks;
//! - [`scenario`]: scenario files (TOML): a whole problem validated with located errors, solved
//!   in priority order, with CSV, JSON and SVG outputs (the `toppath` command-line tool);
//! - [`capi`]: the C API over scenarios (`include/toppath.h`), for C and C++ programs that link
//!   the static or shared library.

pub mod algorithm;
pub mod capi;
pub mod collision;
pub mod experiments;
pub mod geometry;
pub mod mesh;
pub mod nlp;
pub mod path;
pub mod path_dynamics;
pub mod plot;
pub mod replan;
pub mod robot;
pub mod scalar;
pub mod scenario;
pub mod solvers;
pub mod spatial;
pub mod topp;
pub mod work_counts;
