//! Property tests: AD gradient, Jacobian and Hessian of random block compositions agree with
//! central finite differences at random points.

use proptest::prelude::*;
use toppath::nlp::{check_derivatives, Block, NlpBuilder};
use toppath::scalar::Scalar;

/// A random smooth expression over a block's inputs.
#[derive(Debug, Clone)]
enum Expr {
    Var(usize),
    Const(f64),
    Add(Box<Expr>, Box<Expr>),
    Mul(Box<Expr>, Box<Expr>),
    Sin(Box<Expr>),
    /// exp(sin(e)): smooth and bounded.
    ExpSin(Box<Expr>),
    /// sqrt(1 + e²).
    Hypot1(Box<Expr>),
    /// a / (1 + b²).
    Ratio(Box<Expr>, Box<Expr>),
    Cube(Box<Expr>),
}

impl Expr {
    fn eval<S: Scalar>(&self, x: &[S]) -> S {
        match self {
            Expr::Var(i) => x[*i],
            Expr::Const(c) => S::cst(*c),
            Expr::Add(a, b) => a.eval(x) + b.eval(x),
            Expr::Mul(a, b) => a.eval(x) * b.eval(x),
            Expr::Sin(a) => a.eval(x).sin(),
            Expr::ExpSin(a) => a.eval(x).sin().exp(),
            Expr::Hypot1(a) => (a.eval(x).powi(2) + 1.0).sqrt(),
            Expr::Ratio(a, b) => a.eval(x) / (b.eval(x).powi(2) + 1.0),
            Expr::Cube(a) => a.eval(x).powi(3),
        }
    }
}

fn expr(inputs: usize) -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        (0..inputs).prop_map(Expr::Var),
        (-2.0..2.0f64).prop_map(Expr::Const),
    ];
    leaf.prop_recursive(4, 24, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::Add(a.into(), b.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::Mul(a.into(), b.into())),
            inner.clone().prop_map(|a| Expr::Sin(a.into())),
            inner.clone().prop_map(|a| Expr::ExpSin(a.into())),
            inner.clone().prop_map(|a| Expr::Hypot1(a.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::Ratio(a.into(), b.into())),
            inner.prop_map(|a| Expr::Cube(a.into())),
        ]
    })
}

struct ExprBlock {
    inputs: usize,
    outputs: Vec<Expr>,
}

impl Block for ExprBlock {
    fn num_inputs(&self) -> usize {
        self.inputs
    }
    fn num_outputs(&self) -> usize {
        self.outputs.len()
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        for (o, e) in out.iter_mut().zip(&self.outputs) {
            *o = e.eval(x);
        }
    }
}

/// A block specification: its variables (distinct indices into the problem), its outputs and
/// whether it is an objective term.
#[derive(Debug, Clone)]
struct BlockSpec {
    vars: Vec<usize>,
    outputs: Vec<Expr>,
    objective: bool,
}

const N_VARS: usize = 20;

/// Blocks of 1 to `max_inputs` inputs (the AD paths differ by block width: 2, 4, 8, 16, wider).
fn block_spec(max_inputs: usize) -> impl Strategy<Value = BlockSpec> {
    proptest::sample::subsequence((0..N_VARS).collect::<Vec<_>>(), 1..=max_inputs)
        .prop_shuffle()
        .prop_flat_map(|vars| {
            let k = vars.len();
            (
                Just(vars),
                proptest::collection::vec(expr(k), 1..=3),
                any::<bool>(),
            )
        })
        .prop_map(|(vars, outputs, objective)| BlockSpec {
            vars,
            outputs,
            objective,
        })
}

proptest! {
    // A fixed seed, so that a run is reproducible and CI cannot draw a new case; no
    // regression files are written into the source tree.
    #![proptest_config(ProptestConfig {
        cases: 96,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20130506),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn ad_derivatives_match_central_differences(
        specs in proptest::collection::vec(
            prop_oneof![4 => block_spec(4), 1 => block_spec(N_VARS)],
            1..6,
        ),
        linear in proptest::collection::vec((0..N_VARS, -3.0..3.0f64), 0..4),
        x in proptest::collection::vec(-1.5..1.5f64, N_VARS),
        sigma in 0.1..2.0f64,
        lambda_seed in proptest::collection::vec(-2.0..2.0f64, 40),
    ) {
        let mut b = NlpBuilder::new();
        b.add_variables("x", N_VARS, f64::NEG_INFINITY, f64::INFINITY, 0.0).unwrap();
        for (i, spec) in specs.iter().enumerate() {
            let block = ExprBlock { inputs: spec.vars.len(), outputs: spec.outputs.clone() };
            let label = format!("block{i}");
            if spec.objective {
                b.add_objective_block(&label, block, &spec.vars).unwrap();
            } else {
                let k = spec.outputs.len();
                b.add_constraint_block(&label, block, &spec.vars, &vec![-1.0; k], &vec![1.0; k]).unwrap();
            }
        }
        // Linear row and linear objective with distinct variables.
        let mut terms: Vec<(usize, f64)> = Vec::new();
        for (v, c) in linear {
            if !terms.iter().any(|t| t.0 == v) {
                terms.push((v, c));
            }
        }
        if !terms.is_empty() {
            b.add_linear_constraint("linear", &terms, -1.0, 1.0).unwrap();
            b.add_linear_objective("linear_objective", &terms).unwrap();
        }
        let nlp = b.build().unwrap();
        let lambda: Vec<f64> = lambda_seed.iter().copied().take(nlp.num_constraints()).collect();
        prop_assume!(lambda.len() == nlp.num_constraints());
        // Random compositions reach large third derivatives (e.g. exp(sin((2x)⁹))), where the
        // truncation error of a central difference at one step exceeds the tolerance: a wrong
        // derivative disagrees at every step, a right one agrees at the best.
        let reports: Vec<_> = [1e-5, 1e-6, 1e-7]
            .iter()
            .map(|&h| check_derivatives(&nlp, &x, sigma, &lambda, h).unwrap())
            .collect();
        // Where a derivative reaches 1e4 the composition is too steep for finite differences
        // in f64 to say anything (a Hessian entry is then a difference of gradients of 1e4 and
        // more); those draws do not test the AD.
        let steep = reports[0]
            .jacobian
            .iter()
            .chain(reports[0].gradient.iter())
            .chain(reports[0].hessian.iter())
            .any(|e| e.ad.abs() > 1e4 || e.fd.abs() > 1e4);
        // Likewise where a value reaches 1e4: its round-off swamps a central difference.
        let mut ws = nlp.workspace();
        let mut g = vec![0.0; nlp.num_constraints()];
        nlp.constraints(&x, &mut g, &mut ws).unwrap();
        let f = nlp.objective(&x, &mut ws).unwrap();
        let large = f.abs() > 1e4 || g.iter().any(|v| v.abs() > 1e4);
        prop_assume!(!steep && !large);
        let best = reports.iter().map(|r| r.max_error()).fold(f64::INFINITY, f64::min);
        prop_assert!(best < 1e-5, "reports {reports:?}");
    }
}

#[test]
fn checker_flags_a_wrong_derivative() {
    // A block whose f64 path differs from its dual path has inconsistent derivatives: the
    // checker must see it (this guards the checker itself against always passing).
    struct Inconsistent;
    impl Block for Inconsistent {
        fn num_inputs(&self) -> usize {
            2
        }
        fn num_outputs(&self) -> usize {
            1
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            // Same value, but the derivative part of x[1] is dropped: d/dx1 is wrong.
            out[0] = x[0] * x[0] + S::cst(x[1].value()).powi(2);
        }
    }
    let mut b = NlpBuilder::new();
    let v = b.add_variables("x", 2, -1.0, 1.0, 0.5).unwrap();
    b.add_objective_block("wrong", Inconsistent, &[v.at(0), v.at(1)])
        .unwrap();
    let nlp = b.build().unwrap();
    let report = check_derivatives(&nlp, &[0.3, 0.7], 1.0, &[], 1e-6).unwrap();
    let g = report.gradient.unwrap();
    assert_eq!(g.col, 1);
    assert!(g.error > 0.5, "{report:?}");
    assert!(report.max_error() > 0.5);
}

#[test]
fn checker_rejects_wrong_sizes() {
    let nlp = toppath::nlp::test_problems::hs071();
    assert!(check_derivatives(&nlp, &[1.0; 3], 1.0, &[0.0; 2], 1e-6).is_err());
    assert!(check_derivatives(&nlp, &[1.0; 4], 1.0, &[0.0; 3], 1e-6).is_err());
}

#[test]
fn declared_hessian_patterns_of_the_test_problems_are_right() {
    use toppath::nlp::test_problems::{double_integrator, pendulum_swing_up};
    for nlp in [pendulum_swing_up(12), double_integrator(9)] {
        let n = nlp.num_variables();
        let x: Vec<f64> = (0..n)
            .map(|i| 0.3 + 0.7 * ((i * 37 % 11) as f64 / 11.0))
            .collect();
        let lambda: Vec<f64> = (0..nlp.num_constraints())
            .map(|i| 1.0 - 0.1 * i as f64)
            .collect();
        let report = check_derivatives(&nlp, &x, 1.3, &lambda, 1e-5).unwrap();
        assert!(report.max_error() < 1e-6, "{report:?}");
    }
}

#[test]
fn a_wrong_hessian_declaration_is_flagged() {
    struct Declared;
    impl Block for Declared {
        fn num_inputs(&self) -> usize {
            2
        }
        fn num_outputs(&self) -> usize {
            1
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            out[0] = x[0] * x[1] + x[0] * x[0];
        }
        fn hessian_pairs(&self) -> Option<Vec<(usize, usize)>> {
            Some(vec![(0, 0)]) // leaves out the (1, 0) cross term
        }
    }
    let mut b = NlpBuilder::new();
    let v = b.add_variables("x", 2, -1.0, 1.0, 0.5).unwrap();
    b.add_objective_block("declared", Declared, &[v.at(0), v.at(1)])
        .unwrap();
    let nlp = b.build().unwrap();
    assert_eq!(nlp.hessian_nnz(), 1);
    let report = check_derivatives(&nlp, &[0.2, 0.4], 1.0, &[], 1e-6).unwrap();
    let h = report.hessian.unwrap();
    assert_eq!((h.row.max(h.col), h.row.min(h.col)), (1, 0));
    assert!(h.error > 0.4, "{report:?}");
}
