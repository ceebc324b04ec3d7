//! libipopt is loaded when the first Ipopt solve runs (src/solvers/ipopt/ffi.rs): without it
//! the native backend still solves, and an Ipopt solve is a clear error that says what to do.

use std::path::Path;
use std::process::Command;

#[test]
fn without_libipopt_the_native_backend_solves_and_ipopt_is_a_clear_error() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = root.join("scenarios/box_conveyor.toml");
    let dir = tempfile::tempdir().unwrap();
    let run = |solver: &str, out: &Path| {
        Command::new(env!("CARGO_BIN_EXE_toppath"))
            .args(["solve", "--quiet", "--solver", solver, "-o"])
            .arg(out)
            .arg(&scenario)
            .env("TOPPATH_IPOPT_LIBRARY", "/nonexistent/libipopt.so")
            .output()
            .unwrap()
    };
    let native = run("native", &dir.path().join("native"));
    assert!(
        native.status.success(),
        "{}",
        String::from_utf8_lossy(&native.stderr)
    );
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("native/result.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(json["certified"], true, "{json}");

    let ipopt = run("ipopt", &dir.path().join("ipopt"));
    assert!(!ipopt.status.success());
    let stderr = String::from_utf8_lossy(&ipopt.stderr);
    for part in [
        "the Ipopt backend is not available",
        "/nonexistent/libipopt.so",
        "TOPPATH_IPOPT_LIBRARY",
        "native backend",
    ] {
        assert!(stderr.contains(part), "{part:?} not in: {stderr}");
    }
    assert!(
        !dir.path().join("ipopt").exists(),
        "a failed run writes nothing"
    );
}
