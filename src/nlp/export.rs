//! Export of an [`Nlp`] at a point, for experiments with other optimisation tools: the
//! constraint Jacobian and the Hessian of the Lagrangian as Matrix Market files (values and
//! sparsity patterns), bounds, initial point and the evaluated point as JSON.
//!
//! Files written by [`export_nlp`] into a directory:
//!
//! | file | content |
//! |---|---|
//! | `jacobian.mtx` | `∇g(x)`, `m × n`, `coordinate real general`, every structural entry |
//! | `jacobian_pattern.mtx` | its pattern, `coordinate pattern general` |
//! | `hessian.mtx` | `σ∇²f(x) + Σ λ_i ∇²g_i(x)`, `n × n`, `coordinate real symmetric`, lower triangle |
//! | `hessian_pattern.mtx` | its pattern, `coordinate pattern symmetric` |
//! | `problem.json` | sizes, labels, bounds, initial point, the point `(x, σ, λ)`, `f(x)`, `∇f(x)`, `g(x)` |
//!
//! Matrix Market indices are 1-based; every structural non-zero is written, also when its
//! value is 0 at this point, so that the value files carry the full pattern too. Values are
//! written with Rust's shortest round-trip formatting (`Display` by sprs in the general files:
//! `25`, `0.0000001`; `Debug` in the symmetric ones: `25.0`, `1e-7`), so they read back bit for
//! bit. In JSON, a missing bound (±∞) is `null`.
//!
//! The matrices are [`sprs`] matrices ([`Nlp::jacobian_at`], [`Nlp::hessian_at`]); the general
//! files are written by [`sprs::io`]. The symmetric files are written by
//! [`write_symmetric_lower`] here: sprs 0.11's symmetric writer keeps the upper triangle, while
//! Matrix Market's symmetric format stores the lower one (what Ipopt and this NLP hold). The
//! tests read every file back with sprs's reader.
//!
//! # Example
//! ```
//! use toppath::nlp::export::{export_nlp, ExportPoint};
//! use toppath::nlp::test_problems::hs071;
//!
//! let nlp = hs071();
//! let dir = std::env::temp_dir().join(format!("toppath-export-doc-{}", std::process::id()));
//! let files = export_nlp(&nlp, &ExportPoint::initial(&nlp), &dir).unwrap();
//! let text = std::fs::read_to_string(&files.jacobian).unwrap();
//! assert!(text.starts_with("%%MatrixMarket matrix coordinate real general"));
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```

use std::io::Write;
use std::path::{Path, PathBuf};

use sprs::num_kinds::Pattern;
use sprs::CsMat;

use super::error::EvalError;
use super::problem::Nlp;

/// The point at which the derivatives are evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportPoint {
    /// Primal point, length `n`.
    pub x: Vec<f64>,
    /// Objective factor `σ` of the Hessian of the Lagrangian.
    pub sigma: f64,
    /// Constraint multipliers `λ`, length `m`.
    pub lambda: Vec<f64>,
}

impl ExportPoint {
    /// The NLP's initial point with `σ = 1` and `λ = 0` (the Hessian is the objective's).
    pub fn initial(nlp: &Nlp) -> Self {
        Self {
            x: nlp.initial_point().to_vec(),
            sigma: 1.0,
            lambda: vec![0.0; nlp.num_constraints()],
        }
    }
}

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The point does not fit the problem.
    #[error("export: {what} has {found} entries, the problem needs {expected}")]
    Size {
        /// `x` or `lambda`.
        what: &'static str,
        /// Entries given.
        found: usize,
        /// Entries needed.
        expected: usize,
    },
    /// A value at the point is not finite (`σ`, an entry of `x` or `λ`).
    #[error("export: {what} is not finite ({value})")]
    NotFinite {
        /// Which value, e.g. `x[3]`.
        what: String,
        /// The value.
        value: f64,
    },
    /// The problem could not be evaluated at the point.
    #[error("export: evaluation failed at the point: {0}")]
    Eval(#[from] EvalError),
    /// A file could not be written.
    #[error("export: cannot write {path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// Where [`export_nlp`] wrote its files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportedFiles {
    /// Jacobian values.
    pub jacobian: PathBuf,
    /// Jacobian pattern.
    pub jacobian_pattern: PathBuf,
    /// Hessian values (lower triangle).
    pub hessian: PathBuf,
    /// Hessian pattern (lower triangle).
    pub hessian_pattern: PathBuf,
    /// Bounds, point and evaluated values.
    pub problem: PathBuf,
}

/// What a Matrix Market file holds at each entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MatrixField {
    /// The value (`real`).
    Real,
    /// Only the position (`pattern`).
    Pattern,
}

/// Writes the lower triangle `lower` of a symmetric matrix in Matrix Market coordinate format
/// (`coordinate real symmetric` or `coordinate pattern symmetric`, 1-based indices, every
/// stored entry in column order, values in Rust's shortest round-trip `Debug` formatting, e.g.
/// `-2.0`, `0.1`, `1e-7`).
///
/// # Errors
/// An entry above the diagonal ([`std::io::ErrorKind::InvalidInput`], naming it), or the
/// writer's error.
pub fn write_symmetric_lower(
    out: &mut dyn Write,
    lower: &CsMat<f64>,
    field: MatrixField,
) -> std::io::Result<()> {
    if let Some((_, (r, c))) = lower.iter().find(|&(_, (r, c))| r < c) {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("entry ({r}, {c}) is above the diagonal; pass the lower triangle only"),
        ));
    }
    let kind = match field {
        MatrixField::Real => "real",
        MatrixField::Pattern => "pattern",
    };
    writeln!(out, "%%MatrixMarket matrix coordinate {kind} symmetric")?;
    writeln!(out, "% written by toppath (src/nlp/export.rs)")?;
    writeln!(out, "{} {} {}", lower.rows(), lower.cols(), lower.nnz())?;
    for (v, (r, c)) in lower.iter() {
        match field {
            MatrixField::Real => writeln!(out, "{} {} {v:?}", r + 1, c + 1)?,
            MatrixField::Pattern => writeln!(out, "{} {}", r + 1, c + 1)?,
        }
    }
    Ok(())
}

/// The NLP evaluated at an [`ExportPoint`].
struct Evaluated {
    objective: f64,
    gradient: Vec<f64>,
    constraints: Vec<f64>,
    jacobian: CsMat<f64>,
    hessian: CsMat<f64>,
}

/// Evaluates `nlp` at `point` and writes the files of the module documentation into `dir`
/// (created if missing). Nothing is written when the point is rejected or the evaluation fails.
pub fn export_nlp(
    nlp: &Nlp,
    point: &ExportPoint,
    dir: &Path,
) -> Result<ExportedFiles, ExportError> {
    check_point(nlp, point)?;
    let evaluated = evaluate(nlp, point)?;
    std::fs::create_dir_all(dir).map_err(io_at(dir))?;
    let files = ExportedFiles {
        jacobian: dir.join("jacobian.mtx"),
        jacobian_pattern: dir.join("jacobian_pattern.mtx"),
        hessian: dir.join("hessian.mtx"),
        hessian_pattern: dir.join("hessian_pattern.mtx"),
        problem: dir.join("problem.json"),
    };
    let jacobian = &evaluated.jacobian;
    sprs::io::write_matrix_market(&files.jacobian, jacobian).map_err(io_at(&files.jacobian))?;
    sprs::io::write_matrix_market(&files.jacobian_pattern, &jacobian.map(|_| Pattern))
        .map_err(io_at(&files.jacobian_pattern))?;
    for (path, field) in [
        (&files.hessian, MatrixField::Real),
        (&files.hessian_pattern, MatrixField::Pattern),
    ] {
        let file = std::fs::File::create(path).map_err(io_at(path))?;
        let mut out = std::io::BufWriter::new(file);
        write_symmetric_lower(&mut out, &evaluated.hessian, field)
            .and_then(|_| out.flush())
            .map_err(io_at(path))?;
    }
    let text = serde_json::to_string_pretty(&problem_json(nlp, point, &evaluated, &files))
        .expect("JSON of numbers and strings");
    std::fs::write(&files.problem, text + "\n").map_err(io_at(&files.problem))?;
    Ok(files)
}

/// Sizes and finiteness of the point.
fn check_point(nlp: &Nlp, point: &ExportPoint) -> Result<(), ExportError> {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    if point.x.len() != n {
        return Err(ExportError::Size {
            what: "x",
            found: point.x.len(),
            expected: n,
        });
    }
    if point.lambda.len() != m {
        return Err(ExportError::Size {
            what: "lambda",
            found: point.lambda.len(),
            expected: m,
        });
    }
    let named = |name: &str, i: usize| format!("{name}[{i}]");
    for (what, v) in point
        .x
        .iter()
        .enumerate()
        .map(|(i, &v)| (named("x", i), v))
        .chain(
            point
                .lambda
                .iter()
                .enumerate()
                .map(|(i, &v)| (named("lambda", i), v)),
        )
        .chain(std::iter::once(("sigma".to_string(), point.sigma)))
    {
        if !v.is_finite() {
            return Err(ExportError::NotFinite { what, value: v });
        }
    }
    Ok(())
}

/// Values and derivatives at the (checked) point.
fn evaluate(nlp: &Nlp, point: &ExportPoint) -> Result<Evaluated, EvalError> {
    let mut ws = nlp.workspace();
    let x = &point.x;
    let objective = nlp.objective(x, &mut ws)?;
    let mut gradient = vec![0.0; nlp.num_variables()];
    nlp.gradient(x, &mut gradient, &mut ws)?;
    let mut constraints = vec![0.0; nlp.num_constraints()];
    nlp.constraints(x, &mut constraints, &mut ws)?;
    let jacobian = nlp.jacobian_at(x, &mut ws)?;
    let hessian = nlp.hessian_at(x, point.sigma, &point.lambda, &mut ws)?;
    Ok(Evaluated {
        objective,
        gradient,
        constraints,
        jacobian,
        hessian,
    })
}

/// The content of `problem.json`.
fn problem_json(
    nlp: &Nlp,
    point: &ExportPoint,
    evaluated: &Evaluated,
    files: &ExportedFiles,
) -> serde_json::Value {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let file_name = |p: &Path| {
        p.file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    serde_json::json!({
        "format": "toppath NLP export 1",
        "problem": "minimise f(x) subject to g_L <= g(x) <= g_U, x_L <= x <= x_U; null = no bound",
        "num_variables": n,
        "num_constraints": m,
        "variable_labels": (0..n).map(|i| nlp.variable_label(i)).collect::<Vec<_>>(),
        "variable_lower": nlp.variable_lower(),
        "variable_upper": nlp.variable_upper(),
        "initial_point": nlp.initial_point(),
        "constraint_labels": (0..m).map(|i| nlp.constraint_label(i)).collect::<Vec<_>>(),
        "constraint_lower": nlp.constraint_lower(),
        "constraint_upper": nlp.constraint_upper(),
        "point": {
            "x": point.x,
            "sigma": point.sigma,
            "lambda": point.lambda,
            "objective": evaluated.objective,
            "gradient": evaluated.gradient,
            "constraints": evaluated.constraints,
        },
        "jacobian": {
            "values": file_name(&files.jacobian),
            "pattern": file_name(&files.jacobian_pattern),
            "shape": [m, n],
            "nnz": evaluated.jacobian.nnz(),
        },
        "hessian": {
            "of": "sigma * f + sum_i lambda_i g_i at point",
            "triangle": "lower",
            "values": file_name(&files.hessian),
            "pattern": file_name(&files.hessian_pattern),
            "shape": [n, n],
            "nnz": evaluated.hessian.nnz(),
        },
    })
}

/// The [`ExportError::Io`] of an I/O error at `path`.
fn io_at(path: &Path) -> impl FnOnce(std::io::Error) -> ExportError {
    let path = path.to_path_buf();
    move |source| ExportError::Io { path, source }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetric_files_hold_the_lower_triangle_one_based_with_a_size_line() {
        // [[0.1, ·], [-2, 3]] (lower triangle) of a 2 × 2 symmetric matrix.
        let lower =
            sprs::TriMat::from_triplets((2, 2), vec![0, 1, 1], vec![0, 0, 1], vec![0.1, -2.0, 3.0])
                .to_csc();
        let mut out = Vec::new();
        write_symmetric_lower(&mut out, &lower, MatrixField::Real).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "%%MatrixMarket matrix coordinate real symmetric");
        assert_eq!(lines[2], "2 2 3");
        assert_eq!(&lines[3..], ["1 1 0.1", "2 1 -2.0", "2 2 3.0"]);
        let mut out = Vec::new();
        write_symmetric_lower(&mut out, &lower, MatrixField::Pattern).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("%%MatrixMarket matrix coordinate pattern symmetric\n"));
        assert!(text.ends_with("2 2 3\n1 1\n2 1\n2 2\n"));
        // An entry above the diagonal is refused, naming it.
        let upper = sprs::TriMat::from_triplets((2, 2), vec![0], vec![1], vec![1.0]).to_csc();
        let err = write_symmetric_lower(&mut Vec::new(), &upper, MatrixField::Real).unwrap_err();
        assert_eq!(err.kind(), std::io::ErrorKind::InvalidInput);
        assert!(err.to_string().contains("(0, 1)"), "{err}");
    }
}
