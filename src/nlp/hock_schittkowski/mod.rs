//! A robustness suite of Hock–Schittkowski problems with literature optima.
//!
//! W. Hock and K. Schittkowski, "Test Examples for Nonlinear Programming Codes", Lecture Notes
//! in Economics and Mathematical Systems 187, Springer, 1981 ("H&S" below). Each constructor
//! builds one problem exactly as stated there, with its standard start point; its doc comment
//! gives the statement, the optimum `f*` and its source. [`problems`] lists them all (with
//! [`hs040`] and [`hs071`] of [`super::test_problems`]) for comparing backends.
//!
//! Variables are numbered `x1 … xn` as in H&S (`x[0] … x[n−1]` in the code). The statements and
//! start points were checked against two public transcriptions of the collection (the
//! CUTEst-derived models of OptimizationProblems.jl and CasADi's H&S test set); where a
//! transcription scales an objective by 1/2 (CUTEst does for HS6, HS14, HS22, HS23, HS42, HS48,
//! HS51–HS53), the unscaled form of H&S is kept, since the optima below are H&S's. Linear
//! constraints (and the linear objectives of HS10 and HS39) are linear rows; the rest are
//! blocks.
//!
//! Left out: HS2 (H&S give the global optimum 0.0504261879, but from the standard start local
//! methods converge to a different local minimum, 4.9412294) and HS13 (its optimum violates the
//! constraint qualification).
//!
//! Every optimum is given by H&S either in closed form or to at least 8 significant digits, so a
//! relative tolerance of `1e-6` is meaningful for all of them.

use std::f64::consts::PI;

use super::test_problems::{hs040, hs071, HS071_OPTIMUM};
use super::{Nlp, NlpBuilder};

pub(super) const INF: f64 = f64::INFINITY;

/// A Hock–Schittkowski problem of the suite: its name, the NLP and its literature optimum.
pub struct HsProblem {
    /// The problem's name, `hs` and its three-digit H&S number (e.g. `hs035`).
    pub name: &'static str,
    /// The problem, with H&S's bounds and standard start point.
    pub nlp: Nlp,
    /// The optimal objective value `f*` given by H&S (1981) for the problem.
    pub optimum: f64,
}

/// Every problem of the suite with its literature optimum, in H&S order: bound constrained
/// (HS1, HS3, HS4, HS5, HS38), equality constrained (HS6–HS9, HS26–HS28, HS39, HS40, HS42,
/// HS46–HS53, HS60, HS63, HS77–HS80) and inequality constrained (HS10–HS12, HS14, HS15,
/// HS21–HS24, HS35, HS43, HS65, HS71, HS76, HS100, HS113).
pub fn problems() -> Vec<HsProblem> {
    let p = |name, nlp, optimum| HsProblem { name, nlp, optimum };
    let r2 = 2f64.sqrt();
    let r3 = 3f64.sqrt();
    let mut list = vec![
        p("hs001", hs001(), 0.0),
        p("hs003", hs003(), 0.0),
        p("hs004", hs004(), 8.0 / 3.0),
        p("hs005", hs005(), -(r3 / 2.0 + PI / 3.0)),
        p("hs006", hs006(), 0.0),
        p("hs007", hs007(), -r3),
        p("hs008", hs008(), -1.0),
        p("hs009", hs009(), -0.5),
        p("hs010", hs010(), -1.0),
        p("hs011", hs011(), -8.498_464_223),
        p("hs012", hs012(), -30.0),
        p("hs014", hs014(), 9.0 - 2.875 * 7f64.sqrt()),
        p("hs015", hs015(), 306.5),
        p("hs021", hs021(), -99.96),
        p("hs022", hs022(), 1.0),
        p("hs023", hs023(), 2.0),
        p("hs024", hs024(), -1.0),
        p("hs026", hs026(), 0.0),
        p("hs027", hs027(), 0.04),
        p("hs028", hs028(), 0.0),
        p("hs035", hs035(), 1.0 / 9.0),
        p("hs038", hs038(), 0.0),
        p("hs039", hs039(), -1.0),
        p("hs040", hs040(), -0.25),
        p("hs042", hs042(), 28.0 - 10.0 * r2),
        p("hs043", hs043(), -44.0),
        p("hs046", hs046(), 0.0),
        p("hs047", hs047(), 0.0),
        p("hs048", hs048(), 0.0),
        p("hs049", hs049(), 0.0),
        p("hs050", hs050(), 0.0),
        p("hs051", hs051(), 0.0),
        p("hs052", hs052(), 1859.0 / 349.0),
        p("hs053", hs053(), 176.0 / 43.0),
        p("hs060", hs060(), 0.032_568_200_25),
        p("hs063", hs063(), 961.715_172_1),
        p("hs065", hs065(), 0.953_528_856_7),
        p("hs071", hs071(), HS071_OPTIMUM),
        p("hs076", hs076(), -4.681_818_181),
        p("hs077", hs077(), 0.241_505_13),
        p("hs078", hs078(), -2.919_700_41),
        p("hs079", hs079(), 0.078_776_820_9),
        p("hs080", hs080(), 0.053_949_847_8),
        p("hs100", hs100(), 680.630_057_3),
        p("hs113", hs113(), 24.306_209_1),
    ];
    list.sort_by_key(|problem| problem.name);
    list
}

/// Defines a unit struct `$name` implementing [`Block`] with `$n` inputs, `$m` outputs and the
/// body `$body` (inputs `$x`, outputs `$y`).
macro_rules! block {
    ($name:ident: $n:expr => $m:expr, |$x:ident, $y:ident| $body:block) => {
        struct $name;
        impl Block for $name {
            fn num_inputs(&self) -> usize {
                $n
            }
            fn num_outputs(&self) -> usize {
                $m
            }
            fn eval<S: Scalar>(&self, $x: &[S], $y: &mut [S]) $body
        }
    };
}

/// A builder with the variables `x` of H&S: start `x0`, bounds `lower`, `upper` (same length);
/// returns the builder and the variables' indices.
pub(super) fn variables(x0: &[f64], lower: &[f64], upper: &[f64]) -> (NlpBuilder, Vec<usize>) {
    let mut b = NlpBuilder::new();
    let x = b
        .add_variables("x", x0.len(), -INF, INF, 0.0)
        .expect("valid bounds");
    for (i, ((&start, &lo), &up)) in x0.iter().zip(lower).zip(upper).enumerate() {
        b.set_variable_bounds(x.at(i), lo, up)
            .expect("valid bounds");
        b.set_initial_value(x.at(i), start).expect("valid start");
    }
    (b, x.indices().collect())
}

/// Free variables `x` with start `x0`.
pub(super) fn free(x0: &[f64]) -> (NlpBuilder, Vec<usize>) {
    let n = x0.len();
    variables(x0, &vec![-INF; n], &vec![INF; n])
}

/// Adds the linear row `lower ≤ Σ_i coefs[i] x_i ≤ upper` (zero coefficients left out).
pub(super) fn linear(
    b: &mut NlpBuilder,
    label: &str,
    x: &[usize],
    coefs: &[f64],
    lower: f64,
    upper: f64,
) {
    let terms: Vec<(usize, f64)> = x
        .iter()
        .zip(coefs)
        .filter(|(_, &c)| c != 0.0)
        .map(|(&i, &c)| (i, c))
        .collect();
    b.add_linear_constraint(label, &terms, lower, upper)
        .expect("valid linear row");
}

mod hs001_028;
mod hs035_053;
mod hs060_113;

pub use hs001_028::*;
pub use hs035_053::*;
pub use hs060_113::*;
