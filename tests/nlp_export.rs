//! NLP export round trip on HS71: the Matrix Market files read back with sprs's reader (an
//! independent implementation) and the JSON with serde_json, compared with the derivatives of
//! HS71 worked out by hand.

use std::collections::HashMap;
use std::path::PathBuf;

use toppath::nlp::export::{export_nlp, ExportError, ExportPoint};
use toppath::nlp::test_problems::hs071;

fn temp_dir(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("toppath-{name}-{}", std::process::id()))
}

/// Entries of a read matrix, keyed by 0-based (row, column); duplicates would be an error.
fn entries(m: &sprs::TriMat<f64>) -> HashMap<(usize, usize), f64> {
    let mut out = HashMap::new();
    for (&v, (r, c)) in m.triplet_iter() {
        assert!(out.insert((r, c), v).is_none(), "({r}, {c}) twice");
    }
    out
}

#[test]
fn hs071_round_trips_with_the_hand_derived_values() {
    let nlp = hs071();
    let x = vec![1.5, 4.0, 3.5, 1.2];
    let (sigma, l1, l2) = (0.7, 0.3, -1.1);
    let point = ExportPoint {
        x: x.clone(),
        sigma,
        lambda: vec![l1, l2],
    };
    let dir = temp_dir("export-hs071");
    let files = export_nlp(&nlp, &point, &dir).unwrap();
    let [x0, x1, x2, x3] = [x[0], x[1], x[2], x[3]];

    // Jacobian of g1 = x0 x1 x2 x3 and g2 = Σ x².
    let jac: sprs::TriMat<f64> = sprs::io::read_matrix_market(&files.jacobian).unwrap();
    assert_eq!(jac.shape(), (2, 4));
    let expected_jac = [
        [x1 * x2 * x3, x0 * x2 * x3, x0 * x1 * x3, x0 * x1 * x2],
        [2.0 * x0, 2.0 * x1, 2.0 * x2, 2.0 * x3],
    ];
    let got = entries(&jac);
    assert_eq!(got.len(), 8);
    for (r, row) in expected_jac.iter().enumerate() {
        for (c, &v) in row.iter().enumerate() {
            let e = got[&(r, c)];
            assert!(
                (e - v).abs() <= 1e-13 * v.abs(),
                "J[{r}][{c}] = {e}, expected {v}"
            );
        }
    }

    // Hessian of σ f + λ1 g1 + λ2 g2, f = x0 x3 (x0 + x1 + x2) + x2; the symmetric file is
    // mirrored by the reader, so the full matrix comes back.
    let mut h = [[0.0; 4]; 4];
    let mut add = |i: usize, j: usize, v: f64| {
        h[i][j] += v;
        if i != j {
            h[j][i] += v;
        }
    };
    add(0, 0, sigma * 2.0 * x3);
    add(1, 0, sigma * x3);
    add(2, 0, sigma * x3);
    add(3, 0, sigma * (2.0 * x0 + x1 + x2));
    add(3, 1, sigma * x0);
    add(3, 2, sigma * x0);
    add(1, 0, l1 * x2 * x3);
    add(2, 0, l1 * x1 * x3);
    add(3, 0, l1 * x1 * x2);
    add(2, 1, l1 * x0 * x3);
    add(3, 1, l1 * x0 * x2);
    add(3, 2, l1 * x0 * x1);
    for i in 0..4 {
        add(i, i, l2 * 2.0);
    }
    let hess: sprs::TriMat<f64> = sprs::io::read_matrix_market(&files.hessian).unwrap();
    assert_eq!(hess.shape(), (4, 4));
    let got = entries(&hess);
    for (i, row) in h.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            let e = got.get(&(i, j)).copied().unwrap_or(0.0);
            assert!(
                (e - v).abs() <= 1e-13 * v.abs().max(1.0),
                "H[{i}][{j}] = {e}, expected {v}"
            );
        }
    }
    // The file itself holds the lower triangle only, as Matrix Market's symmetric format wants.
    let text = std::fs::read_to_string(&files.hessian).unwrap();
    assert!(text.starts_with("%%MatrixMarket matrix coordinate real symmetric\n"));
    for line in text.lines().skip(3) {
        let v: Vec<usize> = line
            .split_whitespace()
            .take(2)
            .map(|t| t.parse().unwrap())
            .collect();
        assert!(v[0] >= v[1], "upper-triangle entry {line}");
    }

    // Bit for bit: the files hold exactly the matrices the NLP gives at the point.
    let mut ws = nlp.workspace();
    let jac_at = nlp.jacobian_at(&x, &mut ws).unwrap();
    assert_eq!(jac.to_csc::<usize>(), jac_at);
    let hess_at = nlp.hessian_at(&x, sigma, &point.lambda, &mut ws).unwrap();
    for (&v, (r, c)) in hess_at.iter() {
        assert_eq!(got[&(r, c)].to_bits(), v.to_bits(), "H[{r}][{c}]");
    }

    // Patterns: the same positions as the value files.
    let jp: sprs::TriMat<sprs::num_kinds::Pattern> =
        sprs::io::read_matrix_market(&files.jacobian_pattern).unwrap();
    assert_eq!(jp.nnz(), 8);
    let hp: sprs::TriMat<sprs::num_kinds::Pattern> =
        sprs::io::read_matrix_market(&files.hessian_pattern).unwrap();
    assert_eq!(hp.nnz(), hess.nnz());
    assert_eq!(hp.shape(), (4, 4));

    // JSON: bounds (null where there is none), start, the point and the evaluated values.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&files.problem).unwrap()).unwrap();
    assert_eq!(json["num_variables"], 4);
    assert_eq!(json["num_constraints"], 2);
    assert_eq!(
        json["variable_lower"],
        serde_json::json!([1.0, 1.0, 1.0, 1.0])
    );
    assert_eq!(
        json["variable_upper"],
        serde_json::json!([5.0, 5.0, 5.0, 5.0])
    );
    assert_eq!(
        json["initial_point"],
        serde_json::json!([1.0, 5.0, 5.0, 1.0])
    );
    assert_eq!(json["constraint_lower"], serde_json::json!([25.0, 40.0]));
    assert_eq!(json["constraint_upper"], serde_json::json!([null, 40.0]));
    assert_eq!(json["variable_labels"][2], "x[2]");
    let p = &json["point"];
    assert_eq!(p["x"], serde_json::json!(x));
    assert_eq!(p["sigma"], sigma);
    let f = x0 * x3 * (x0 + x1 + x2) + x2;
    assert!((p["objective"].as_f64().unwrap() - f).abs() < 1e-13 * f);
    let grad = [
        x3 * (2.0 * x0 + x1 + x2),
        x0 * x3,
        x0 * x3 + 1.0,
        x0 * (x0 + x1 + x2),
    ];
    for (i, g) in grad.iter().enumerate() {
        assert!((p["gradient"][i].as_f64().unwrap() - g).abs() < 1e-13 * g.abs());
    }
    let g1 = x0 * x1 * x2 * x3;
    assert!((p["constraints"][0].as_f64().unwrap() - g1).abs() < 1e-13 * g1);
    assert_eq!(json["jacobian"]["nnz"], 8);
    assert_eq!(json["hessian"]["triangle"], "lower");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_point_of_the_wrong_size_or_with_nan_is_rejected() {
    let nlp = hs071();
    let dir = temp_dir("export-bad");
    let mut point = ExportPoint::initial(&nlp);
    point.lambda.push(1.0);
    let err = export_nlp(&nlp, &point, &dir).unwrap_err();
    assert!(
        matches!(
            err,
            ExportError::Size {
                what: "lambda",
                found: 3,
                expected: 2
            }
        ),
        "{err}"
    );
    let mut point = ExportPoint::initial(&nlp);
    point.x[1] = f64::NAN;
    let err = export_nlp(&nlp, &point, &dir).unwrap_err();
    assert!(err.to_string().contains("x[1]"), "{err}");
    assert!(!dir.exists(), "nothing is written for a rejected point");
}
