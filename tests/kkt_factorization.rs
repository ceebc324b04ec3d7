//! The KKT factorisation (src/solvers/kkt.rs) against dense linear algebra: on random sparse
//! KKT matrices `[H Jᵀ; J −δI]` (H symmetric indefinite, J sparse, δ = 0 or small) the inertia
//! equals the signs of nalgebra's symmetric eigenvalues, and solutions have a relative residual
//! below 1e-12; singular matrices are reported, values are checked.

use nalgebra::{DMatrix, DVector};
use toppath::solvers::kkt::{KktError, KktFactorization};

/// A small xorshift generator: reproducible matrices without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A random KKT matrix of `nx` variables and `nc` constraints: its entries (lower triangle,
/// some duplicated to be summed) and the dense matrix.
fn random_kkt(
    rng: &mut Rng,
    nx: usize,
    nc: usize,
    delta: f64,
    definite: bool,
) -> (Vec<(usize, usize, f64)>, DMatrix<f64>) {
    let n = nx + nc;
    let mut entries = Vec::new();
    // H: banded (stage-like); diagonally dominant (positive definite) or with random signs
    for i in 0..nx {
        let d = if definite {
            rng.uniform(4.0, 8.0)
        } else {
            rng.uniform(-2.0, 4.0)
        };
        entries.push((i, i, d));
        for j in i.saturating_sub(3)..i {
            if rng.below(2) == 0 {
                entries.push((i, j, rng.uniform(-1.0, 1.0)));
            }
        }
    }
    // J: each constraint couples 1-4 variables near its stage
    for c in 0..nc {
        let centre = c * nx / nc.max(1);
        let width = 1 + rng.below(4);
        for k in 0..width {
            let j = (centre + k).min(nx - 1);
            entries.push((nx + c, j, rng.uniform(-2.0, 2.0)));
        }
        if delta != 0.0 {
            entries.push((nx + c, nx + c, -delta));
        }
    }
    // a few duplicates (summed, as Ipopt's triplets may be)
    for _ in 0..3 {
        let e = entries[rng.below(entries.len())];
        entries.push((e.1, e.0, 0.25 * e.2));
    }
    let mut dense = DMatrix::zeros(n, n);
    for &(i, j, v) in &entries {
        dense[(i, j)] += v;
        if i != j {
            dense[(j, i)] += v;
        }
    }
    (entries, dense)
}

/// Factors 200 random KKT matrices; returns (nonsingular cases, factored cases). Every
/// factored case has the dense inertia and a relative residual below 1e-12.
fn check_random(definite: bool) -> (usize, usize) {
    let mut rng = Rng(0x2013_0506);
    let (mut nonsingular, mut factored) = (0, 0);
    for case in 0..200 {
        let nx = 4 + rng.below(40);
        let nc = 1 + rng.below(nx / 2 + 1);
        let delta = if case % 3 == 0 { 1e-8 } else { 0.0 };
        let (entries, dense) = random_kkt(&mut rng, nx, nc, delta, definite);
        let n = nx + nc;
        let eig = dense.clone().symmetric_eigen().eigenvalues;
        let smallest = eig.iter().fold(f64::INFINITY, |m, e| m.min(e.abs()));
        let largest = eig.iter().fold(0.0f64, |m, e| m.max(e.abs()));
        if smallest < 1e-8 * largest {
            continue; // (nearly) singular: the inertia is not well defined
        }
        let pattern: Vec<(usize, usize)> = entries.iter().map(|e| (e.0, e.1)).collect();
        let values: Vec<f64> = entries.iter().map(|e| e.2).collect();
        let mut kkt = KktFactorization::analyse(n, &pattern).unwrap();
        nonsingular += 1;
        let inertia = match kkt.factor(&values) {
            Ok(inertia) => inertia,
            Err(KktError::Singular) => continue, // a zero pivot in this order (no pivoting)
            Err(e) => panic!("case {case}: {e}"),
        };
        let negative = eig.iter().filter(|e| **e < 0.0).count();
        assert_eq!(inertia.negative, negative, "case {case}: n = {n}");
        assert_eq!(inertia.positive, n - negative, "case {case}");
        let b = DVector::from_fn(n, |_, _| rng.uniform(-1.0, 1.0));
        let mut x = b.as_slice().to_vec();
        kkt.solve(&mut x).unwrap();
        let residual = (&dense * DVector::from_vec(x.clone()) - &b).amax();
        let scale = dense.amax() * x.iter().fold(0.0f64, |m, v| m.max(v.abs())) + b.amax();
        assert!(
            residual <= 1e-12 * scale,
            "case {case}: residual {residual:e}, scale {scale:e}"
        );
        // the same pattern refactored with new values
        let shifted: Vec<f64> = values
            .iter()
            .zip(&pattern)
            .map(|(v, (i, j))| if i == j && *i < nx { v + 0.5 } else { *v })
            .collect();
        if let Ok(again) = kkt.factor(&shifted) {
            assert_eq!(again.positive + again.negative, n);
        }
        factored += 1;
    }
    (nonsingular, factored)
}

#[test]
fn quasi_definite_kkt_matrices_factor_with_exact_inertia() {
    // H positive definite, J of full rank or regularised: what an interior-point method's
    // inertia correction produces; every such matrix must factor.
    let (nonsingular, factored) = check_random(true);
    assert!(nonsingular >= 150, "{nonsingular} nonsingular cases");
    assert_eq!(factored, nonsingular, "every quasi-definite matrix factors");
}

#[test]
fn indefinite_kkt_matrices_factor_with_exact_inertia_or_are_reported() {
    // H indefinite: without pivoting some orders meet a zero pivot; those are reported
    // singular (the interior-point method then regularises), never given a wrong inertia.
    let (nonsingular, factored) = check_random(false);
    println!("indefinite H: {factored} of {nonsingular} nonsingular matrices factored");
    assert!(nonsingular >= 150, "{nonsingular} nonsingular cases");
    assert!(
        factored * 2 >= nonsingular,
        "{factored} of {nonsingular} factored"
    );
}

#[test]
fn zero_diagonal_rows_are_eliminated_after_their_variables() {
    // [[1, 1], [1, 0]] in the order (constraint, variable) as AMD could choose it
    let mut kkt = KktFactorization::analyse(2, &[(1, 1), (0, 1), (0, 0)]).unwrap();
    let inertia = kkt.factor(&[1.0, 1.0, 0.0]).unwrap();
    assert_eq!((inertia.positive, inertia.negative), (1, 1));
    let mut x = vec![1.0, 2.0];
    kkt.solve(&mut x).unwrap();
    // x0 + x1 = 1 (row 0: 0*x0 + 1*x1 = 1), x0 + x1 = 2 (row 1: 1*x0 + 1*x1 = 2)
    assert!(
        (x[1] - 1.0).abs() < 1e-15 && (x[0] - 1.0).abs() < 1e-15,
        "{x:?}"
    );
}

#[test]
fn singular_matrices_and_bad_values_are_reported() {
    let mut kkt = KktFactorization::analyse(2, &[(0, 0), (1, 0), (1, 1)]).unwrap();
    assert_eq!(kkt.factor(&[1.0, 1.0, 1.0]), Err(KktError::Singular));
    let mut x = vec![0.0; 2];
    assert_eq!(kkt.solve(&mut x), Err(KktError::NotFactored));
    assert!(matches!(
        kkt.factor(&[1.0, f64::NAN, 0.0]),
        Err(KktError::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        kkt.factor(&[1.0]),
        Err(KktError::ValueCount {
            got: 1,
            expected: 3
        })
    ));
    assert!(matches!(
        KktFactorization::analyse(2, &[(0, 2)]),
        Err(KktError::OutOfRange { .. })
    ));
    // an empty row: singular, not a panic
    let mut empty = KktFactorization::analyse(3, &[(0, 0), (1, 1)]).unwrap();
    assert_eq!(empty.factor(&[1.0, 1.0]), Err(KktError::Singular));
}
