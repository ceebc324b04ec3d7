//! The quick run of the seeded avoidance suite (tests/support/avoidance_cases.rs): boxes of
//! varied sizes, speeds and crossing times around the box_conveyor path, two boxes at once, a
//! box at rest beside a moving one, two robots on varied paths. Every certified motion keeps
//! its clearances on a 1 kHz grid and its limits; every case with a clear start is certified;
//! no solver infeasibility is the answer. The long run (hundreds of cases, with the counts by outcome and the solve times) is
//! `cargo run --release --example bench_avoidance`.

#[path = "support/avoidance_cases.rs"]
mod avoidance_cases;

use avoidance_cases::{status_name, Suite};

/// The seed of `make test` (the bench's default seed, so these are its first cases).
const SEED: u64 = 2013;
const CASES: usize = 30;

#[test]
fn every_avoidable_case_is_certified_and_every_certified_motion_is_clear() {
    let suite = Suite::new();
    let mut failures = Vec::new();
    let mut certified = 0;
    for index in 0..CASES {
        let outcome = suite.run(suite.case(SEED, index));
        if outcome.status == toppath::collision::CollisionStatus::Certified {
            certified += 1;
        }
        if !outcome.violations.is_empty() {
            failures.push(format!(
                "case {index} ({:?}, boxes {:?}): {} — {}: {}",
                outcome.case.kind,
                outcome.case.boxes,
                outcome.violations.join("; "),
                status_name(&outcome.status),
                outcome.message
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Not vacuous: most cases need and get a collision solve's certified motion.
    assert!(
        certified >= CASES / 2,
        "only {certified} of {CASES} certified"
    );
}
