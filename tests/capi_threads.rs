//! The C API from several threads at once, each with its own handles: no crash, and every
//! result equal bit for bit to the serial one.
//!
//! `scenarios/box_conveyor.toml` and `scenarios/two_robots.toml` are solved once each on the
//! test's thread (the references); then [`THREADS`] threads each open their own handle per
//! scenario and solve both, alternately, [`SOLVES`] times each, reading after every solve all
//! that a C caller can read (tests/common/capi_outcome.rs: statuses, `T`, iterations, minimum
//! clearance, the seven arrays of `toppath_sample` at 1 kHz and `toppath_result_json` with its
//! wall times masked). Ipopt solves take turns (the process-wide lock of
//! src/solvers/ipopt/mod.rs); scenario parsing, the native free-space and clearance phases,
//! sampling and the fine-grid check run in parallel. Bit-identical results are expected: the
//! collision solves use MUMPS's deterministic ordering, and the free-space solves' SCOTCH
//! ordering (`IpoptOptions::with_nested_dissection`) must not leak state between threads.
//!
//! The full 4 threads x 25 solves of each scenario, with the throughput, is
//! `cargo run --release --example bench_threads`.
//!
//! Sanitizers run on a shorter version in C++, examples/cpp/threads.cpp (std::threads with
//! their own handles solving box_conveyor.toml, every result compared byte for byte):
//! - `make capi-threads` (part of `make test` through `make capi`): 4 threads x 2 solves, the
//!   driver built with `-fsanitize=thread`; toppath, Ipopt and MUMPS are not instrumented
//!   (ThreadSanitizer for Rust needs a nightly toolchain);
//! - `make capi-helgrind` (not in `make test`: 21 minutes at load 10): 4 threads x 1 solve,
//!   `valgrind --tool=helgrind --fair-sched=yes --num-callers=50
//!   --suppressions=examples/cpp/threads.supp target/capi/toppath_threads
//!   scenarios/box_conveyor.toml --threads 4 --solves 1` (0 errors). The same with `--tool=drd`
//!   reported nothing in 41 minutes but was stopped before the end (not verified clean). The
//!   suppression file explains its entries: helgrind and DRD do not see Rust's futex-based
//!   `Mutex`, the lock around every Ipopt call.

#[path = "common/capi_outcome.rs"]
mod capi_outcome;

use std::sync::{Arc, Barrier};
use std::thread;
use std::time::Instant;

use capi_outcome::{Handle, Outcome};

const SCENARIOS: [&str; 2] = ["scenarios/box_conveyor.toml", "scenarios/two_robots.toml"];

/// Threads solving at once.
const THREADS: usize = 4;

/// Solves of each scenario per thread. Measured in the test profile (opt-level 2) on the
/// project's 2-core machine on 2026-12-17, shared with two other builds (load average 7-11):
/// 25 solves (200 threaded solves, all bit-identical) took 903 s wall and 241 s of CPU time
/// (1.2 s per solve; the serial pair 5.3 s wall), too much for `make test` (about 4 minutes
/// even on an idle machine, since Ipopt solves take turns); 2 solves took 42 s wall. 3 solves
/// (24 threaded solves, about 30 s of CPU) keep all 4 threads solving both scenarios at once
/// for several Ipopt turns each. The full 4 x 25 is `examples/bench_threads.rs`.
const SOLVES: usize = 3;

fn solve_once(scenario: &str) -> Outcome {
    let mut h = Handle::open(scenario);
    h.solve();
    h.outcome()
}

#[test]
fn four_threads_with_their_own_handles_reproduce_the_serial_results_bit_for_bit() {
    let start = Instant::now();
    let references: Arc<Vec<Outcome>> = Arc::new(SCENARIOS.iter().map(|s| solve_once(s)).collect());
    let serial = start.elapsed();
    let barrier = Arc::new(Barrier::new(THREADS));
    let start = Instant::now();
    let workers: Vec<_> = (0..THREADS)
        .map(|t| {
            let (references, barrier) = (Arc::clone(&references), Arc::clone(&barrier));
            thread::spawn(move || {
                let mut handles: Vec<Handle> = SCENARIOS.iter().map(|s| Handle::open(s)).collect();
                barrier.wait();
                let mut mismatches = Vec::new();
                for round in 0..SOLVES {
                    // Threads start on different scenarios, so both run at once.
                    for k in 0..SCENARIOS.len() {
                        let k = (k + t) % SCENARIOS.len();
                        handles[k].solve();
                        let outcome = handles[k].outcome();
                        if let Some(d) = outcome.differences(&references[k]) {
                            mismatches.push(format!(
                                "thread {t}, solve {round} of {}:\n{d}",
                                SCENARIOS[k]
                            ));
                        }
                    }
                }
                mismatches
            })
        })
        .collect();
    let mismatches: Vec<String> = workers
        .into_iter()
        .flat_map(|w| w.join().expect("a solving thread panicked"))
        .collect();
    eprintln!(
        "serial: {:.2} s for one solve of each scenario; {THREADS} threads x {SOLVES} solves of \
         each: {:.2} s",
        serial.as_secs_f64(),
        start.elapsed().as_secs_f64()
    );
    assert!(
        mismatches.is_empty(),
        "{} of {} threaded solves differ from the serial ones:\n{}",
        mismatches.len(),
        THREADS * SOLVES * SCENARIOS.len(),
        mismatches.join("\n")
    );
}

#[test]
fn the_wall_time_mask_replaces_only_the_wall_times() {
    let text = r#"{"total_seconds":1.25e-3,"T":0.5,"timings":{"solve_seconds":0.1,"total_seconds":null},"rounds":[{"solve_seconds":2,"iterations":3}]}"#;
    assert_eq!(
        capi_outcome::mask_wall_times(text),
        r#"{"total_seconds":0,"T":0.5,"timings":{"solve_seconds":0,"total_seconds":0},"rounds":[{"solve_seconds":0,"iterations":3}]}"#
    );
}
