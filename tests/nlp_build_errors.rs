//! Problem definitions that cannot be built are rejected with errors that name the item.

use toppath::nlp::{Block, NlpBuildError, NlpBuilder};
use toppath::scalar::Scalar;

struct Pair;
impl Block for Pair {
    fn num_inputs(&self) -> usize {
        2
    }
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        out[0] = x[0] * x[1];
    }
}

#[test]
fn inverted_or_nan_bounds_name_the_variable() {
    let mut b = NlpBuilder::new();
    let err = b.add_variables("b", 3, 1.0, 0.0, 0.5).unwrap_err();
    assert!(err.to_string().contains("b[0]"), "{err}");
    let g = b.add_variables("a", 3, 0.0, 1.0, 0.5).unwrap();
    let err = b.set_variable_bounds(g.at(2), f64::NAN, 1.0).unwrap_err();
    assert!(matches!(&err, NlpBuildError::InvalidBounds { item, .. } if item.contains("a[2]")));
    let err = b.set_initial_value(g.at(1), f64::INFINITY).unwrap_err();
    assert!(err.to_string().contains("a[1]"), "{err}");
}

#[test]
fn block_size_and_index_errors() {
    let mut b = NlpBuilder::new();
    let x = b.add_variables("x", 2, -1.0, 1.0, 0.0).unwrap();
    let err = b
        .add_objective_block("short", Pair, &[x.at(0)])
        .unwrap_err();
    assert!(
        matches!(&err, NlpBuildError::SizeMismatch { owner, found: 1, expected: 2, .. } if owner == "short")
    );
    let err = b.add_objective_block("far", Pair, &[0, 7]).unwrap_err();
    assert!(matches!(
        err,
        NlpBuildError::UnknownVariable {
            index: 7,
            count: 2,
            ..
        }
    ));
    let err = b.add_objective_block("twice", Pair, &[1, 1]).unwrap_err();
    assert!(
        matches!(&err, NlpBuildError::DuplicateVariable { variable, .. } if variable == "x[1]")
    );
    let err = b
        .add_constraint_block("bounds", Pair, &[0, 1], &[0.0, 1.0], &[1.0])
        .unwrap_err();
    assert!(matches!(
        err,
        NlpBuildError::SizeMismatch {
            what: "lower bounds",
            ..
        }
    ));
    let err = b
        .add_linear_constraint("lin", &[(0, f64::NAN)], 0.0, 1.0)
        .unwrap_err();
    assert!(matches!(err, NlpBuildError::InvalidCoefficient { .. }));
}

#[test]
fn sparsity_merges_duplicates_and_keeps_the_lower_triangle() {
    let mut b = NlpBuilder::new();
    let x = b.add_variables("x", 3, -1.0, 1.0, 0.0).unwrap();
    // Two blocks on (x2, x0) and (x0, x2): one set of Hessian entries.
    b.add_objective_block("p", Pair, &[x.at(2), x.at(0)])
        .unwrap();
    b.add_constraint_block("q", Pair, &[x.at(0), x.at(2)], &[0.0], &[1.0])
        .unwrap();
    b.add_linear_constraint("l", &[(x.at(1), 2.0), (x.at(2), -1.0)], 0.0, 0.0)
        .unwrap();
    let nlp = b.build().unwrap();
    let hess: Vec<_> = nlp
        .hessian_rows()
        .iter()
        .zip(nlp.hessian_cols())
        .map(|(&r, &c)| (r, c))
        .collect();
    assert_eq!(hess, vec![(0, 0), (2, 0), (2, 2)]);
    let jac: Vec<_> = nlp
        .jacobian_rows()
        .iter()
        .zip(nlp.jacobian_cols())
        .map(|(&r, &c)| (r, c))
        .collect();
    assert_eq!(jac, vec![(0, 0), (0, 2), (1, 1), (1, 2)]);
    assert_eq!(nlp.constraint_label(1), "l");
    assert_eq!(nlp.variable_label(2), "x[2]");
    // Values: Hessian of σ·x0x2 + λ0·x0x2 at σ = 2, λ0 = 3 is 5 off the diagonal.
    let mut ws = nlp.workspace();
    let mut h = vec![0.0; nlp.hessian_nnz()];
    nlp.hessian_values(&[0.1, 0.2, 0.3], 2.0, &[3.0, 7.0], &mut h, &mut ws)
        .unwrap();
    assert_eq!(h, vec![0.0, 5.0, 0.0]);
    let mut j = vec![0.0; nlp.jacobian_nnz()];
    nlp.jacobian_values(&[0.1, 0.2, 0.3], &mut j, &mut ws)
        .unwrap();
    assert_eq!(j, vec![0.3, 0.1, 2.0, -1.0]);
}
