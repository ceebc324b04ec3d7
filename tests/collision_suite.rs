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

/// Fifty seeded variants of box_conveyor (one box of varied size, start and speed; some cannot
/// be avoided), solved by the default backend (the native method, then Ipopt) and by Ipopt
/// alone: both meet every criterion of the suite, both certify the same cases, and where both
/// certify the default's T is Ipopt's within 1e-6 (relative) or shorter (another local
/// optimum, certified all the same; BENCHMARKS.md §13 runs all 240 cases), or longer where
/// Ipopt's motion is not an optimum: case 164, whose fifth round Ipopt ends `Infeasible` at a
/// point that certifies (T 1.4825 s) and the native method solves to an optimum of 1.4969 s
/// (BENCHMARKS.md §23).
#[test]
fn fifty_box_conveyor_variants_agree_between_the_backends() {
    use toppath::collision::{CollisionBackend, CollisionStatus};
    let native = Suite::new();
    let mut ipopt = Suite::new();
    ipopt.settings.backend = CollisionBackend::ipopt();
    let mut failures = Vec::new();
    let (mut certified, mut unavoidable, mut shorter) = (0, 0, 0);
    let mut after_unsolved = 0;
    // the kinds cycle through four; every fourth case is one box
    let one_box: Vec<usize> = (0..)
        .map(|k| 4 * k)
        .filter(|&i| native.case(SEED, i).kind == avoidance_cases::Kind::OneBox)
        .take(50)
        .collect();
    assert_eq!(one_box.len(), 50);
    for &index in &one_box {
        let ours = native.run(native.case(SEED, index));
        let reference = ipopt.run(ipopt.case(SEED, index));
        for (name, outcome) in [("default", &ours), ("Ipopt", &reference)] {
            if !outcome.violations.is_empty() {
                failures.push(format!(
                    "case {index} {name}: {}",
                    outcome.violations.join("; ")
                ));
            }
        }
        match (&ours.status, &reference.status) {
            (CollisionStatus::Certified, CollisionStatus::Certified) => {
                certified += 1;
                // Equal T, or a shorter certified motion (another local optimum); longer only
                // where Ipopt's motion is the last iterate of a round it ended without a
                // solution, no optimum of that round's problem (reported and counted).
                let relative = (ours.duration - reference.duration) / reference.duration;
                if relative > 1e-6 && !reference.rounds_solved {
                    println!(
                        "case {index}: T {} against Ipopt's {}, the iterate of a round Ipopt \
                         ended without a solution",
                        ours.duration, reference.duration
                    );
                    after_unsolved += 1;
                } else if relative > 1e-6 {
                    failures.push(format!(
                        "case {index}: T {} against Ipopt's {}",
                        ours.duration, reference.duration
                    ));
                }
                if relative < -1e-6 {
                    println!(
                        "case {index}: T {} shorter than Ipopt's {}",
                        ours.duration, reference.duration
                    );
                    shorter += 1;
                }
            }
            (CollisionStatus::CannotBeAvoided, CollisionStatus::CannotBeAvoided) => {
                unavoidable += 1
            }
            (a, b) => failures.push(format!(
                "case {index}: {} against Ipopt's {}",
                status_name(a),
                status_name(b)
            )),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Not vacuous: most are solved, some cannot be avoided.
    assert!(
        certified >= 30 && unavoidable >= 1,
        "{certified} certified, {unavoidable} unavoidable"
    );
    // and shorter, or longer than an unsolved round of Ipopt's, only now and then: the
    // backends follow the same path
    assert!(shorter <= 5, "{shorter} cases shorter than Ipopt's");
    assert!(
        after_unsolved <= 2,
        "{after_unsolved} cases longer than Ipopt's unsolved rounds"
    );
    println!(
        "{certified} certified by both ({shorter} shorter natively), {unavoidable} unavoidable"
    );
}

/// Solves seeded case `index` with the default backend: it meets the suite's criteria and
/// certifies the motion of `duration` (s, to 1e-8) in at most `iterations`; returns its kind.
fn certifies_within(index: usize, duration: f64, iterations: usize) -> avoidance_cases::Kind {
    let suite = Suite::new();
    let outcome = suite.run(suite.case(SEED, index));
    assert!(outcome.violations.is_empty(), "{:?}", outcome.violations);
    assert_eq!(
        outcome.status,
        toppath::collision::CollisionStatus::Certified
    );
    assert!(
        (outcome.duration - duration).abs() < 1e-8,
        "case {index}: T = {}",
        outcome.duration
    );
    assert!(
        outcome.iterations <= iterations,
        "case {index}: {} iterations",
        outcome.iterations
    );
    outcome.case.kind
}

/// Case 215 (two robots): the first round's optimum is degenerate (each Newton step there
/// needs an inertia correction and grows to 1e-3 and back), so its last digits never settle
/// to the tolerance; the native method spent 340 of its 398 iterations there (412 in all,
/// Ipopt 74) until it stopped at Ipopt's acceptable level (src/solvers/interior_point/
/// iterate.rs): 249 now, the same motion.
#[test]
fn a_degenerate_optimum_stops_at_the_acceptable_level() {
    let kind = certifies_within(215, 1.173828972, 300);
    assert_eq!(
        kind,
        avoidance_cases::Kind::TwoRobots,
        "the case list changed"
    );
}

/// Case 188: a round's problem sends the native method into restoration phase after
/// restoration; the fifth restoration ends the native solve (src/solvers/interior_point/
/// iterate.rs) and the Ipopt fallback solves the round (185 iterations): Ipopt's certified
/// motion, in 291 iterations in all. (Until the transcription left `b ≥ 0` to `e² = b`,
/// BENCHMARKS.md §23, this was case 164: 1180 iterations before the limit, 338 with it.)
#[test]
fn repeated_restorations_hand_over_to_the_fallback() {
    certifies_within(188, 1.756301659, 350);
}
