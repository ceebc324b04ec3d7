//! Failures are reported, never hidden: infeasibility is a status; panics, non-finite values
//! and rejected options are errors that say where; the process lives.

use std::sync::atomic::{AtomicUsize, Ordering};

use toppath::nlp::test_problems::hs071;
use toppath::nlp::{
    Block, CancelToken, Control, IterationRecord, NlpBuilder, NlpSolver, SolveError, SolveStatus,
    StartPoint,
};
use toppath::scalar::Scalar;
use toppath::solvers::ipopt::{IpoptOptions, IpoptSolver, OptionValue};

fn default_solver() -> IpoptSolver {
    IpoptSolver::new(IpoptOptions::default()).unwrap()
}

struct SquaredDistance {
    target: f64,
}
impl Block for SquaredDistance {
    fn num_inputs(&self) -> usize {
        2
    }
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        out[0] = (x[0] - self.target).powi(2) + (x[1] - self.target).powi(2);
    }
}

#[test]
fn infeasible_problem_is_a_status_not_an_error() {
    // x² + y² ≤ 1 and x + y ≥ 3 have no common point.
    struct Disc;
    impl Block for Disc {
        fn num_inputs(&self) -> usize {
            2
        }
        fn num_outputs(&self) -> usize {
            1
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            out[0] = x[0] * x[0] + x[1] * x[1];
        }
    }
    let mut b = NlpBuilder::new();
    let x = b.add_variables("x", 2, -10.0, 10.0, 0.0).unwrap();
    b.add_objective_block(
        "distance",
        SquaredDistance { target: 0.0 },
        &[x.at(0), x.at(1)],
    )
    .unwrap();
    b.add_constraint_block(
        "disc",
        Disc,
        &[x.at(0), x.at(1)],
        &[f64::NEG_INFINITY],
        &[1.0],
    )
    .unwrap();
    b.add_linear_constraint("sum", &[(x.at(0), 1.0), (x.at(1), 1.0)], 3.0, f64::INFINITY)
        .unwrap();
    let sol = default_solver().solve(&b.build().unwrap()).unwrap();
    assert_eq!(sol.status, SolveStatus::Infeasible);
    assert!(!sol.status.is_success());
}

#[test]
fn monitor_panicking_on_iteration_5_is_an_error_and_the_process_lives() {
    let mut monitor = |r: &IterationRecord| {
        if r.iteration == 5 {
            panic!("monitor refuses iteration 5");
        }
        Control::Continue
    };
    let err = default_solver()
        .solve_monitored(&hs071(), &StartPoint::default(), &mut monitor)
        .unwrap_err();
    match err {
        SolveError::CallbackFailed {
            callback,
            reason,
            iterations,
        } => {
            assert!(callback.contains("intermediate"), "{callback}");
            assert!(reason.contains("monitor refuses iteration 5"), "{reason}");
            assert_eq!(iterations, 5);
        }
        other => panic!("unexpected error {other:?}"),
    }
    // The process lives and Ipopt still works.
    assert_eq!(
        default_solver().solve(&hs071()).unwrap().status,
        SolveStatus::Optimal
    );
}

/// Panics on its `after`-th evaluation in any scalar type.
struct PanicsAfter {
    calls: AtomicUsize,
    after: usize,
}
impl Block for PanicsAfter {
    fn num_inputs(&self) -> usize {
        2
    }
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        if self.calls.fetch_add(1, Ordering::SeqCst) + 1 == self.after {
            panic!("block gave up");
        }
        out[0] = (x[0] - 3.0).powi(2) + (x[1] + 1.0).powi(4);
    }
}

#[test]
fn block_panicking_in_a_callback_is_an_error_naming_the_callback() {
    let mut b = NlpBuilder::new();
    let x = b.add_variables("x", 2, -10.0, 10.0, 0.0).unwrap();
    let block = PanicsAfter {
        calls: AtomicUsize::new(0),
        after: 40,
    };
    b.add_objective_block("fragile", block, &[x.at(0), x.at(1)])
        .unwrap();
    let err = default_solver().solve(&b.build().unwrap()).unwrap_err();
    let SolveError::CallbackFailed {
        callback, reason, ..
    } = &err
    else {
        panic!("unexpected error {err:?}");
    };
    assert!(reason.contains("block gave up"), "{reason}");
    assert!(
        [
            "objective",
            "objective gradient",
            "Hessian of the Lagrangian"
        ]
        .contains(&callback.as_str()),
        "{callback}"
    );
    assert!(err.to_string().contains(callback.as_str()));
}

/// `sqrt` of its input: NaN once the iterate crosses 0.
struct RootOf;
impl Block for RootOf {
    fn num_inputs(&self) -> usize {
        1
    }
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        out[0] = x[0].sqrt();
    }
}

#[test]
fn nan_in_a_block_is_reported_with_the_block_name() {
    // min -sqrt(x) subject to nothing: the start x = -1 gives NaN at once.
    let mut b = NlpBuilder::new();
    let x = b.add_variables("x", 1, -5.0, 5.0, -1.0).unwrap();
    b.add_objective_block("square_root", RootOf, &[x.at(0)])
        .unwrap();
    let err = default_solver().solve(&b.build().unwrap()).unwrap_err();
    let SolveError::CallbackFailed {
        callback, reason, ..
    } = &err
    else {
        panic!("unexpected error {err:?}");
    };
    assert!(callback.starts_with("objective"), "{callback}");
    assert!(
        reason.contains("square_root") && reason.contains("NaN"),
        "{reason}"
    );
}

#[test]
fn nan_reached_during_the_iterations_fails_even_if_ipopt_could_recover() {
    // The objective (x - 3)² is smooth; a constraint block is NaN for x > 2, which the first
    // full step from x = 0 crosses. Ipopt alone would backtrack; we report the NaN.
    struct NanAbove2;
    impl Block for NanAbove2 {
        fn num_inputs(&self) -> usize {
            1
        }
        fn num_outputs(&self) -> usize {
            1
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            out[0] = (-x[0] + 2.0).sqrt();
        }
    }
    let mut b = NlpBuilder::new();
    let x = b.add_variables("x", 1, -10.0, 10.0, 0.0).unwrap();
    b.add_objective_block("dist", SquaredDistanceOne, &[x.at(0)])
        .unwrap();
    b.add_constraint_block("root", NanAbove2, &[x.at(0)], &[0.0], &[f64::INFINITY])
        .unwrap();
    let err = default_solver().solve(&b.build().unwrap()).unwrap_err();
    assert!(
        matches!(&err, SolveError::CallbackFailed { reason, .. } if reason.contains("root")),
        "{err}"
    );
}

struct SquaredDistanceOne;
impl Block for SquaredDistanceOne {
    fn num_inputs(&self) -> usize {
        1
    }
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        out[0] = (x[0] - 3.0).powi(2);
    }
}

#[test]
fn invalid_option_value_is_an_error_naming_the_option() {
    let options = IpoptOptions::default().with_option(
        "fixed_variable_treatment",
        OptionValue::Str("no-such-method".into()),
    );
    let err = IpoptSolver::new(options)
        .unwrap()
        .solve(&hs071())
        .unwrap_err();
    match err {
        SolveError::InvalidOption { name, value, .. } => {
            assert_eq!(name, "fixed_variable_treatment");
            assert!(value.contains("no-such-method"));
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn unknown_option_and_out_of_range_value_are_errors() {
    let options = IpoptOptions::default().with_option("no_such_option", OptionValue::Int(1));
    let err = IpoptSolver::new(options)
        .unwrap()
        .solve(&hs071())
        .unwrap_err();
    assert!(matches!(&err, SolveError::InvalidOption { name, .. } if name == "no_such_option"));

    let options = IpoptOptions::default().with_option("acceptable_iter", OptionValue::Int(-4));
    let err = IpoptSolver::new(options)
        .unwrap()
        .solve(&hs071())
        .unwrap_err();
    assert!(matches!(&err, SolveError::InvalidOption { name, .. } if name == "acceptable_iter"));
}

#[test]
fn typed_options_are_validated_before_any_solve() {
    let err = IpoptSolver::new(IpoptOptions {
        tolerance: -1.0,
        ..Default::default()
    })
    .unwrap_err();
    assert!(
        matches!(&err, SolveError::InvalidOption { name, .. } if name == "tol"),
        "{err}"
    );
    let err = IpoptSolver::new(IpoptOptions {
        print_level: 13,
        ..Default::default()
    })
    .unwrap_err();
    assert!(matches!(&err, SolveError::InvalidOption { name, .. } if name == "print_level"));
    // An option that has a typed field cannot be set through the escape hatch.
    let options = IpoptOptions::default().with_option("tol", OptionValue::Num(1e-3));
    let err = IpoptSolver::new(options).unwrap_err();
    assert!(matches!(&err, SolveError::InvalidOption { name, .. } if name == "tol"));
}

#[test]
fn bad_start_points_are_rejected() {
    let solver = default_solver();
    let start = StartPoint {
        x: Some(vec![1.0; 3]),
        multipliers: None,
    };
    let err = solver
        .solve_monitored(&hs071(), &start, &mut toppath::nlp::NoMonitor)
        .unwrap_err();
    assert!(matches!(err, SolveError::InvalidStart(_)));
    let start = StartPoint {
        x: Some(vec![1.0, f64::NAN, 1.0, 1.0]),
        multipliers: None,
    };
    let err = solver
        .solve_monitored(&hs071(), &start, &mut toppath::nlp::NoMonitor)
        .unwrap_err();
    assert!(err.to_string().contains("x[1]"), "{err}");
    let warm = IpoptSolver::new(IpoptOptions {
        warm_start: true,
        ..Default::default()
    })
    .unwrap();
    let err = warm.solve(&hs071()).unwrap_err();
    assert!(err.to_string().contains("multipliers"), "{err}");
}

#[test]
fn cancel_token_stops_the_solve() {
    let token = CancelToken::new();
    token.cancel();
    let mut monitor = token.clone();
    let sol = default_solver()
        .solve_monitored(&hs071(), &StartPoint::default(), &mut monitor)
        .unwrap();
    assert_eq!(sol.status, SolveStatus::Cancelled);
    assert_eq!(sol.iterations, 0);
}
