//! The quick run of the scenario fuzzer (tests/support/scenario_fuzz.rs): 10 000 seeded
//! mutations of every shipped and test scenario through `Scenario::from_str` and the C API's
//! `toppath_problem_from_string`, each accepted or rejected with a location within 1 s, the
//! same way by both APIs, and a few cheap valid ones solved with their certified robots
//! re-checked. The long run is `cargo run --release --example bench_fuzz`.

#[path = "support/scenario_fuzz.rs"]
mod scenario_fuzz;

use std::time::Instant;

use scenario_fuzz::{Class, Tally};

/// The run seed of `make test` (any other reproduces differently; see bench_fuzz --seed).
const RUN_SEED: u64 = 20_261_217;
const INPUTS: u64 = 10_000;
/// Valid mutations solved (the first cheap one of each of that many seeds).
const SOLVES: usize = 4;

/// The seeds, with strings of 64 KiB at most in the generated inputs (the long run, bench_fuzz,
/// writes 1 MiB ones too): every test of this file starts here, so all see the same inputs.
fn quick_seeds() -> Vec<scenario_fuzz::Seed> {
    scenario_fuzz::set_longest_string(64 << 10);
    scenario_fuzz::seeds()
}

fn summary(tally: &Tally) -> String {
    format!(
        "inputs {}, valid {}, rejected {} (parse {}, invalid {}, infeasible {}), not UTF-8 {}, \
         failed {}, slowest input {:.1} ms",
        tally.inputs,
        tally.count(Class::Valid),
        tally.inputs - tally.count(Class::Valid),
        tally.count(Class::Parse),
        tally.count(Class::Invalid),
        tally.count(Class::Infeasible),
        tally.not_utf8,
        tally.failed,
        tally.slowest.0.as_secs_f64() * 1e3,
    )
}

#[test]
fn ten_thousand_mutated_scenarios_are_accepted_or_rejected_with_a_location() {
    let seeds = quick_seeds();
    assert!(seeds.len() >= 45, "{} seeds", seeds.len());
    let start = Instant::now();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(2));
    let tally = scenario_fuzz::run(&seeds, RUN_SEED, 0..INPUTS, threads);
    let read_seconds = start.elapsed().as_secs_f64();
    let selection = scenario_fuzz::solve_selection(&tally, SOLVES);
    let solves = scenario_fuzz::run_solves(&seeds, RUN_SEED, &selection);
    println!(
        "scenario fuzz: {}, solved {} (certified robots {}, other {}, errors {}, slowest {:.2} s); \
         {read_seconds:.1} s reading, {:.1} s in all",
        summary(&tally),
        solves.solved,
        solves.certified,
        solves.other,
        solves.errors,
        solves.slowest.0,
        start.elapsed().as_secs_f64()
    );
    println!(
        "slowest input: {} from {} [{}]",
        tally.slowest.1,
        tally.slowest.2,
        tally.slowest.3.join("; ")
    );
    let report: Vec<String> = tally.failures.iter().map(scenario_fuzz::describe).collect();
    assert!(
        tally.failed == 0,
        "{} inputs failed:\n{}",
        tally.failed,
        report.join("\n")
    );
    assert!(
        solves.failures.is_empty(),
        "uncertified successes: {:?}",
        solves.failures
    );
    assert_eq!(tally.inputs, INPUTS);
    // The mutations reach validation, not only the TOML reader.
    assert!(
        tally.count(Class::Valid) > INPUTS / 20,
        "{}",
        summary(&tally)
    );
    assert!(
        tally.count(Class::Invalid) > INPUTS / 20,
        "{}",
        summary(&tally)
    );
    assert!(tally.not_utf8 > 0, "{}", summary(&tally));
    assert!(solves.solved > 0, "nothing solved");
}

#[test]
fn the_seeds_pass_the_criteria_unmutated() {
    for seed in quick_seeds() {
        let outcome = scenario_fuzz::check_input(&seed, &seed.bytes);
        assert!(
            outcome.failures.is_empty(),
            "{}: {:?}",
            seed.label,
            outcome.failures
        );
        let broken = seed.label.starts_with("tests/scenarios_broken/");
        // Broken files that are only infeasible at solve time read as valid.
        if !broken {
            assert_eq!(outcome.class, Class::Valid, "{}", seed.label);
        }
    }
}

#[test]
fn the_mutator_is_deterministic_and_mutates() {
    let seeds = quick_seeds();
    let n = seeds.len() as u64;
    for index in [n, n + 1, 977, 123_456] {
        let a = scenario_fuzz::generate(&seeds, RUN_SEED, index);
        let b = scenario_fuzz::generate(&seeds, RUN_SEED, index);
        assert_eq!(a.bytes, b.bytes);
        assert_eq!(a.mutations, b.mutations);
        assert!(!a.mutations.is_empty());
    }
    let first = scenario_fuzz::generate(&seeds, RUN_SEED, 0);
    assert!(first.mutations.is_empty());
    assert_eq!(first.bytes, seeds[0].bytes);
}

/// What the fuzzer found, kept as cases: a tube of 1000 lateral faces took 0.75 s to validate
/// in release on a busy machine, 1.5 s in the test profile (parry's hull of 2000 cocircular
/// points, about k²): at most 256 faces now, rejected at once above; the tube whose finite
/// ends are 3.6e308 m apart (tests/scenarios_broken/tube_length_overflow.toml) panicked.
#[test]
fn the_inputs_the_fuzzer_found_pass_the_criteria() {
    let seeds = quick_seeds();
    let seed = seeds
        .iter()
        .find(|s| s.label == "scenarios/two_robots.toml")
        .expect("two_robots seed");
    let text = String::from_utf8(seed.bytes.clone()).unwrap();
    let last = text.rfind("faces = 8").unwrap();
    for (faces, valid) in [("1_000", false), ("257", false), ("256", true)] {
        let mutated = format!("{}faces = {faces}{}", &text[..last], &text[last + 9..]);
        let outcome = scenario_fuzz::check_input(seed, mutated.as_bytes());
        assert!(
            outcome.failures.is_empty(),
            "faces = {faces}: {:?}",
            outcome.failures
        );
        let expected = if valid { Class::Valid } else { Class::Invalid };
        assert_eq!(outcome.class, expected, "faces = {faces}");
    }
}
