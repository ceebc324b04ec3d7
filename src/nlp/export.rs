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
//! written with Rust's shortest round-trip formatting, so they read back bit for bit. In JSON,
//! a missing bound (±∞) is `null`.
//!
//! The coordinate format is written here rather than with sprs: sprs 0.11 writes the upper
//! triangle of symmetric matrices (Matrix Market stores the lower one) and needs a path, not a
//! writer. sprs's reader is used in the tests as an independent check of the files.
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

/// Matrix Market symmetry of a written matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Symmetry {
    /// Every entry is written.
    General,
    /// Only the lower triangle (`row ≥ column`) is written; the reader mirrors it.
    Symmetric,
}

/// Writes a sparse matrix in Matrix Market coordinate format: `shape = (rows, columns)`,
/// 0-based `rows`/`cols` of the entries, `values` (`None` writes a `pattern` file). For
/// [`Symmetry::Symmetric`] every entry must be in the lower triangle.
pub fn write_matrix_market(
    out: &mut dyn Write,
    shape: (usize, usize),
    rows: &[usize],
    cols: &[usize],
    values: Option<&[f64]>,
    symmetry: Symmetry,
) -> std::io::Result<()> {
    debug_assert_eq!(rows.len(), cols.len());
    debug_assert!(values.is_none_or(|v| v.len() == rows.len()));
    debug_assert!(symmetry == Symmetry::General || rows.iter().zip(cols).all(|(r, c)| r >= c));
    let field = if values.is_some() { "real" } else { "pattern" };
    let sym = match symmetry {
        Symmetry::General => "general",
        Symmetry::Symmetric => "symmetric",
    };
    writeln!(out, "%%MatrixMarket matrix coordinate {field} {sym}")?;
    writeln!(out, "% written by toppath (src/nlp/export.rs)")?;
    writeln!(out, "{} {} {}", shape.0, shape.1, rows.len())?;
    for (k, (&r, &c)) in rows.iter().zip(cols).enumerate() {
        match values {
            Some(v) => writeln!(out, "{} {} {:?}", r + 1, c + 1, v[k])?,
            None => writeln!(out, "{} {}", r + 1, c + 1)?,
        }
    }
    Ok(())
}

/// Evaluates `nlp` at `point` and writes the files of the module documentation into `dir`
/// (created if missing).
pub fn export_nlp(
    nlp: &Nlp,
    point: &ExportPoint,
    dir: &Path,
) -> Result<ExportedFiles, ExportError> {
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

    let mut ws = nlp.workspace();
    let x = &point.x;
    let objective = nlp.objective(x, &mut ws)?;
    let mut gradient = vec![0.0; n];
    nlp.gradient(x, &mut gradient, &mut ws)?;
    let mut g = vec![0.0; m];
    nlp.constraints(x, &mut g, &mut ws)?;
    let mut jac = vec![0.0; nlp.jacobian_nnz()];
    nlp.jacobian_values(x, &mut jac, &mut ws)?;
    let mut hess = vec![0.0; nlp.hessian_nnz()];
    nlp.hessian_values(x, point.sigma, &point.lambda, &mut hess, &mut ws)?;

    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ExportError::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let files = ExportedFiles {
        jacobian: dir.join("jacobian.mtx"),
        jacobian_pattern: dir.join("jacobian_pattern.mtx"),
        hessian: dir.join("hessian.mtx"),
        hessian_pattern: dir.join("hessian_pattern.mtx"),
        problem: dir.join("problem.json"),
    };
    let write_mm =
        |path: &Path, shape, rows: &[usize], cols: &[usize], values: Option<&[f64]>, symmetry| {
            let file = std::fs::File::create(path).map_err(io(path))?;
            let mut out = std::io::BufWriter::new(file);
            write_matrix_market(&mut out, shape, rows, cols, values, symmetry)
                .and_then(|_| out.flush())
                .map_err(io(path))
        };
    let (jr, jc) = (nlp.jacobian_rows(), nlp.jacobian_cols());
    let (hr, hc) = (nlp.hessian_rows(), nlp.hessian_cols());
    write_mm(
        &files.jacobian,
        (m, n),
        jr,
        jc,
        Some(&jac),
        Symmetry::General,
    )?;
    write_mm(
        &files.jacobian_pattern,
        (m, n),
        jr,
        jc,
        None,
        Symmetry::General,
    )?;
    write_mm(
        &files.hessian,
        (n, n),
        hr,
        hc,
        Some(&hess),
        Symmetry::Symmetric,
    )?;
    write_mm(
        &files.hessian_pattern,
        (n, n),
        hr,
        hc,
        None,
        Symmetry::Symmetric,
    )?;

    let file_name = |p: &Path| {
        p.file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let json = serde_json::json!({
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
            "x": x,
            "sigma": point.sigma,
            "lambda": point.lambda,
            "objective": objective,
            "gradient": gradient,
            "constraints": g,
        },
        "jacobian": {
            "values": file_name(&files.jacobian),
            "pattern": file_name(&files.jacobian_pattern),
            "shape": [m, n],
            "nnz": jr.len(),
        },
        "hessian": {
            "of": "sigma * f + sum_i lambda_i g_i at point",
            "triangle": "lower",
            "values": file_name(&files.hessian),
            "pattern": file_name(&files.hessian_pattern),
            "shape": [n, n],
            "nnz": hr.len(),
        },
    });
    let text = serde_json::to_string_pretty(&json).expect("JSON of numbers and strings");
    std::fs::write(&files.problem, text + "\n").map_err(io(&files.problem))?;
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinate_format_is_one_based_with_a_size_line() {
        let mut out = Vec::new();
        write_matrix_market(
            &mut out,
            (3, 2),
            &[0, 2],
            &[1, 0],
            Some(&[0.1, -2.0]),
            Symmetry::General,
        )
        .unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "%%MatrixMarket matrix coordinate real general");
        assert_eq!(lines[2], "3 2 2");
        assert_eq!(lines[3], "1 2 0.1");
        assert_eq!(lines[4], "3 1 -2.0");
        let mut out = Vec::new();
        write_matrix_market(&mut out, (2, 2), &[1], &[0], None, Symmetry::Symmetric).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("%%MatrixMarket matrix coordinate pattern symmetric\n"));
        assert!(text.ends_with("2 2 1\n2 1\n"));
    }
}
