//! The C++ example (`examples/cpp/main.cpp`, built by `make test` against `include/toppath.h`
//! and the shared library) prints the Rust API's result: its exit code is 0 (every misuse case
//! returned its code) and the T it prints for box_conveyor.toml is `Scenario::solve`'s.
//!
//! Ignored by default: it needs the compiled program, whose path `make test` passes in
//! `TOPPATH_CPP_EXAMPLE` (`cargo test --test capi_cpp -- --ignored`).

mod common;

use std::process::Command;

use toppath::scenario::Scenario;

#[test]
#[ignore = "needs the C++ example: run by `make test` with TOPPATH_CPP_EXAMPLE set"]
fn the_cpp_example_prints_the_rust_api_result() {
    let program = std::env::var("TOPPATH_CPP_EXAMPLE")
        .expect("TOPPATH_CPP_EXAMPLE names the compiled examples/cpp/main.cpp");
    let output = Command::new(&program)
        .arg("scenarios/box_conveyor.toml")
        .current_dir(common::repo())
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{program} failed ({}):\n{stdout}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(!stdout.contains("FAIL"), "{stdout}");
    assert!(
        stdout.contains("passed: 0 unexpected result(s)"),
        "{stdout}"
    );
    // `duration robot=0 name=panda T=1.5579...` with 17 significant digits.
    let printed: f64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("duration robot=0 name=panda T="))
        .unwrap_or_else(|| panic!("no duration line in:\n{stdout}"))
        .parse()
        .unwrap();
    let result = Scenario::from_path(&common::repo_path("scenarios/box_conveyor.toml"))
        .unwrap()
        .solve(&mut |_| {})
        .unwrap();
    let expected = result.robot("panda").unwrap().duration;
    // Equal to round-off: two solves may differ in the last bits (MUMPS's threaded SCOTCH
    // ordering of the free-space solves, see `IpoptOptions::with_nested_dissection`).
    assert!(
        (printed - expected).abs() <= 1e-12 * expected,
        "the C++ program's T {printed} is the Rust API's {expected}"
    );
}
