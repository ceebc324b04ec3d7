//! The mutation fuzzer of the scenario reader (`Scenario::from_str`) and of the C API's
//! `toppath_problem_from_string`: seeds, a seeded mutator, the checks of one input and the
//! runner with its tally.
//!
//! One copy serves the quick run (tests/scenario_fuzz.rs, 10 000 inputs in `make test`) and the
//! long run (examples/bench_fuzz.rs, a million inputs), both through `#[path]`: test and example
//! targets cannot share a module otherwise, and a test-only harness does not belong in the
//! library's API. It lives under tests/ because it is a specification of the reader: what every
//! input must satisfy.
//!
//! # Inputs
//! Input `i` of a run with seed `S` is a pure function of `(S, i)` (its own SplitMix64 stream),
//! so any input can be rebuilt from its index alone, whatever the thread count. Inputs
//! `0..seeds.len()` are the seeds unchanged; every other input is one seed (every file of
//! scenarios/, tests/scenario_files/ and tests/scenarios_broken/, and the crate example)
//! with 1 to 6 mutations: byte flips and replacements (also invalid UTF-8 and NUL), token
//! deletions and duplications, line deletions, duplications and swaps, numbers replaced by
//! special values (`nan`, `inf`, `-0`, `1e308`, `-1e308`, `9223372036854775807`, `""`, ...) or
//! perturbed, empty strings, deep nesting (arrays, inline tables, dotted keys and table
//! headers up to 100 000 deep), repeated tables (a section or its header repeated up to 2000
//! times, at most 256 KiB of copies) and long
//! strings (up to 1 MiB).
//!
//! # Criteria
//! Per input ([`check_input`]): no panic (Rust API, and no `TOPPATH_CODE_INTERNAL` from the C
//! API, which catches panics), no call slower than [`TIME_LIMIT`], every rejection located
//! ([`located`]: `label:LINE:COL: ` with an existing line and column for parse, invalid and
//! infeasible errors, and a field path for the latter two), and the C API returns the class of
//! the Rust API for the same text (`TOPPATH_CODE_INVALID_UTF8` for bytes that are not UTF-8)
//! with the Rust message as its last error. For a few cheap valid mutations ([`check_solve`]):
//! every certified robot keeps its torque, velocity and acceleration limits at 1 kHz and every
//! pair its `eps` (within 1e-4), re-measured here.

#![allow(dead_code)] // the test and the example use different parts

use std::cell::RefCell;
use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use toppath::capi::{
    toppath_last_error_message, toppath_problem_destroy, toppath_problem_from_string, ToppathCode,
    ToppathProblem,
};
use toppath::collision::ClearanceEvaluator;
use toppath::scenario::{RobotResult, RobotStatus, Scenario, ScenarioError};
use toppath::topp::{controller_times, GridSpec};

/// The longest a call may take to accept or reject one input.
pub const TIME_LIMIT: Duration = Duration::from_secs(1);

/// Relative tolerance of the limit re-check (of the limit's range).
const LIMIT_TOLERANCE: f64 = 1e-4;
/// Absolute tolerance of the clearance re-check (m), the certification's own.
const CLEARANCE_TOLERANCE: f64 = 1e-4;

// ------------------------------------------------------------------------------------------
// Random numbers.

/// SplitMix64 (Steele, Lea and Flood 2014; the constants of Vigna's reference
/// implementation): tiny, seeded, and good enough to choose mutations.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator with state `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n > 0`; Lemire's multiply-shift, bias below 2^-32 for these n).
    pub fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }

    /// One of `items` (not empty).
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }

    /// `true` with probability `1 / n`.
    pub fn one_in(&mut self, n: usize) -> bool {
        self.below(n) == 0
    }
}

/// The generator of input `index` of the run with seed `run_seed`.
fn input_rng(run_seed: u64, index: u64) -> Rng {
    let a = Rng::new(run_seed).next_u64();
    let b = Rng::new(index ^ 0x5DEE_CE66_D1CE_4E5B).next_u64();
    Rng::new(a ^ b.rotate_left(17))
}

// ------------------------------------------------------------------------------------------
// Seeds.

/// A scenario text to mutate, with the folder its relative URDF paths start from.
#[derive(Debug, Clone)]
pub struct Seed {
    /// The file label passed to both APIs (the path from the repository root).
    pub label: String,
    /// The folder of the file.
    pub base_dir: PathBuf,
    /// The file's bytes (tests/scenarios_broken/not_utf8.toml is not UTF-8).
    pub bytes: Vec<u8>,
}

impl Seed {
    /// `true` for the files of tests/scenarios_broken/.
    pub fn broken(&self) -> bool {
        self.label.starts_with("tests/scenarios_broken/")
    }
}

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The crate documentation's example scenario (src/scenario/mod.rs): a small free-space UR5.
const INLINE_UR5: &str = r#"
version = 1
[[robots]]
name = "ur5"
builtin = "ur5"
path.joint_line = { start = [0.0, -1.2, 1.2, -1.5, -1.5, 0.0],
                    end   = [1.0, -1.0, 1.0, -1.5, -1.5, 0.5] }
[problem]
intervals = 40
"#;

/// Every shipped and test scenario, sorted by label, then the inline example.
pub fn seeds() -> Vec<Seed> {
    let mut out = Vec::new();
    for folder in [
        "scenarios",
        "tests/scenario_files",
        "tests/scenarios_broken",
    ] {
        let dir = repo().join(folder);
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.expect("a directory entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        files.sort();
        for path in files {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            out.push(Seed {
                label: format!("{folder}/{name}"),
                base_dir: dir.clone(),
                bytes: std::fs::read(&path).unwrap_or_else(|e| panic!("{name}: {e}")),
            });
        }
    }
    out.push(Seed {
        label: "inline/ur5_example.toml".to_string(),
        base_dir: repo(),
        bytes: INLINE_UR5.as_bytes().to_vec(),
    });
    out
}

// ------------------------------------------------------------------------------------------
// Mutations.

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Space,
    Newline,
    Comment,
    Str,
    Word,
    Punct,
}

#[derive(Debug, Clone, Copy)]
struct Token {
    kind: Kind,
    start: usize,
    end: usize,
}

fn is_word_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'+' | b'.')
}

/// A rough TOML lexer: enough to find strings, numbers, keys and punctuation.
fn tokens(b: &[u8]) -> Vec<Token> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let start = i;
        let kind = match b[i] {
            b' ' | b'\t' | b'\r' => {
                while i < b.len() && matches!(b[i], b' ' | b'\t' | b'\r') {
                    i += 1;
                }
                Kind::Space
            }
            b'\n' => {
                i += 1;
                Kind::Newline
            }
            b'#' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                Kind::Comment
            }
            q @ (b'"' | b'\'') => {
                let triple = b[i..].starts_with(&[q, q, q]);
                if triple {
                    i += 3;
                    while i < b.len() && !b[i..].starts_with(&[q, q, q]) {
                        i += if q == b'"' && b[i] == b'\\' { 2 } else { 1 };
                    }
                    i = (i + 3).min(b.len());
                } else {
                    i += 1;
                    while i < b.len() && b[i] != q && b[i] != b'\n' {
                        i += if q == b'"' && b[i] == b'\\' { 2 } else { 1 };
                    }
                    i = (i + 1).min(b.len());
                }
                Kind::Str
            }
            c if is_word_byte(c) => {
                while i < b.len() && is_word_byte(b[i]) {
                    i += 1;
                }
                Kind::Word
            }
            _ => {
                i += 1;
                Kind::Punct
            }
        };
        out.push(Token {
            kind,
            start,
            end: i.min(b.len()),
        });
    }
    out
}

fn is_number(word: &[u8]) -> bool {
    let digits = match word.first() {
        Some(b'+' | b'-') => &word[1..],
        _ => word,
    };
    digits.first().is_some_and(u8::is_ascii_digit) || matches!(digits, b"nan" | b"inf")
}

/// The tokens of `b` that satisfy `keep`.
fn tokens_where(b: &[u8], keep: impl Fn(&Token, &[u8]) -> bool) -> Vec<Token> {
    tokens(b)
        .into_iter()
        .filter(|t| keep(t, &b[t.start..t.end]))
        .collect()
}

fn numbers(b: &[u8]) -> Vec<Token> {
    tokens_where(b, |t, s| t.kind == Kind::Word && is_number(s))
}

fn strings(b: &[u8]) -> Vec<Token> {
    tokens_where(b, |t, _| t.kind == Kind::Str)
}

/// Values: numbers, strings and the words `true` / `false`.
fn values(b: &[u8]) -> Vec<Token> {
    tokens_where(b, |t, s| {
        t.kind == Kind::Str
            || (t.kind == Kind::Word && (is_number(s) || s == b"true" || s == b"false"))
    })
}

fn splice(b: &mut Vec<u8>, t: Token, with: &[u8]) {
    b.splice(t.start..t.end, with.iter().copied());
}

/// Start offsets of the lines of `b`.
fn line_starts(b: &[u8]) -> Vec<usize> {
    std::iter::once(0)
        .chain(
            b.iter()
                .enumerate()
                .filter(|(_, c)| **c == b'\n')
                .map(|(i, _)| i + 1),
        )
        .collect()
}

/// The byte range of line `k` of `b` with its newline.
fn line_range(starts: &[usize], k: usize, len: usize) -> std::ops::Range<usize> {
    starts[k]..starts.get(k + 1).copied().unwrap_or(len)
}

/// Special numbers (and non-numbers where a number belongs).
const SPECIAL_NUMBERS: &[&str] = &[
    "nan",
    "+nan",
    "-nan",
    "inf",
    "+inf",
    "-inf",
    "-0",
    "-0.0",
    "0",
    "0.0",
    "-1",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e-308",
    "5e-324",
    "1e400",
    "9223372036854775807",
    "-9223372036854775808",
    "9223372036854775808",
    "18446744073709551615",
    "4294967296",
    "0x7fffffffffffffff",
    "0b1",
    "1_000",
    "\"\"",
    "\"1\"",
    "[]",
    "{}",
    "true",
    "1979-05-27T07:32:00Z",
];

/// Interesting bytes for replacements and insertions.
const BYTES: &[u8] = &[
    b'[', b']', b'{', b'}', b'=', b'"', b'\'', b',', b'.', b'\n', b'#', b'-', b'0', b'\\', b' ',
    0x00, 0x7F, 0xFF, 0xC3, 0x80, 0xF0, 0xE2,
];

/// A value nested `depth` deep.
fn nested(rng: &mut Rng, depth: usize) -> String {
    match rng.below(3) {
        0 => format!("{}1{}", "[".repeat(depth), "]".repeat(depth)),
        1 => format!("{}1{}", "{ a = ".repeat(depth), " }".repeat(depth)),
        _ => format!("{}1{}", "[{ a = ".repeat(depth), " }]".repeat(depth)),
    }
}

/// `len` bytes of string content (UTF-8, no quote, no backslash except whole escapes).
fn long_content(rng: &mut Rng, len: usize) -> String {
    let unit = *rng.pick(&["a", "é", "\\u00e9", "panda_link7 ", "€𝄞"]);
    unit.repeat(len / unit.len() + 1)
}

/// Nesting depths (the TOML reader's limit is 80); 100 000 one time in 16.
const DEPTHS: &[usize] = &[16, 79, 80, 81, 200, 1000, 5000, 20_000];
const REPEATS: &[usize] = &[2, 3, 16, 256, 2000];
/// Lengths of long strings; [`LONGEST_STRING`] one time in 4.
const LONG_LENGTHS: &[usize] = &[4096, 65_536];

/// The longest string a mutation writes (bytes): 1 MiB by default (the long run); the quick run
/// of `make test` lowers it to keep within its time ([`set_longest_string`]): its inputs of a
/// MiB took most of its time, and the long run covers them.
static LONGEST_STRING: std::sync::atomic::AtomicUsize =
    std::sync::atomic::AtomicUsize::new(1 << 20);

/// Sets [`LONGEST_STRING`] for the inputs generated from now on.
pub fn set_longest_string(bytes: usize) {
    LONGEST_STRING.store(bytes, std::sync::atomic::Ordering::Relaxed);
}
/// The most bytes a table repetition adds.
const MAX_REPEATED: usize = 256 << 10;

/// Applies one random mutation to `b`; returns its description.
fn mutate_once(rng: &mut Rng, b: &mut Vec<u8>) -> String {
    let len = b.len();
    match rng.below(100) {
        // Byte flips and replacements (including invalid UTF-8 and NUL).
        0..=6 if len > 0 => {
            let i = rng.below(len);
            let bit = rng.below(8);
            b[i] ^= 1 << bit;
            format!("flip bit {bit} of byte {i}")
        }
        7..=10 if len > 0 => {
            let i = rng.below(len);
            let c = *rng.pick(BYTES);
            b[i] = c;
            format!("byte {i} := {c:#04x}")
        }
        11..=13 => {
            let i = rng.below(len + 1);
            let c = *rng.pick(BYTES);
            b.insert(i, c);
            format!("insert {c:#04x} at {i}")
        }
        // Tokens.
        14..=19 => {
            let t = tokens_where(b, |t, _| !matches!(t.kind, Kind::Space | Kind::Newline));
            if t.is_empty() {
                return "no token to delete".to_string();
            }
            let t = *rng.pick(&t);
            let what = String::from_utf8_lossy(&b[t.start..t.end])
                .chars()
                .take(40)
                .collect::<String>();
            splice(b, t, b"");
            format!("delete token {what:?} at {}", t.start)
        }
        20..=24 => {
            let t = tokens_where(b, |t, _| t.kind != Kind::Space);
            if t.is_empty() {
                return "no token to duplicate".to_string();
            }
            let t = *rng.pick(&t);
            let copy = b[t.start..t.end].to_vec();
            b.splice(t.end..t.end, copy.iter().copied());
            format!(
                "duplicate token {:?} at {}",
                String::from_utf8_lossy(&copy)
                    .chars()
                    .take(40)
                    .collect::<String>(),
                t.start
            )
        }
        // Numbers.
        25..=42 => {
            let n = numbers(b);
            if n.is_empty() {
                return "no number".to_string();
            }
            let t = *rng.pick(&n);
            let with = *rng.pick(SPECIAL_NUMBERS);
            splice(b, t, with.as_bytes());
            format!("number at {} := {with}", t.start)
        }
        43..=57 | 95..=99 => {
            let n = numbers(b);
            if n.is_empty() {
                return "no number".to_string();
            }
            let t = *rng.pick(&n);
            let old = String::from_utf8_lossy(&b[t.start..t.end]).into_owned();
            let with = match rng.below(5) {
                0 => format!("-{}", old.trim_start_matches(['-', '+'])),
                1 => format!("{old}e3"),
                2 => format!("{old}e-3"),
                3 => rng.below(8).to_string(),
                _ => format!("{}.5", rng.below(4)),
            };
            splice(b, t, with.as_bytes());
            format!("number {old} at {} := {with}", t.start)
        }
        // Strings.
        58..=62 => {
            let s = strings(b);
            if s.is_empty() {
                return "no string".to_string();
            }
            let t = *rng.pick(&s);
            splice(b, t, b"\"\"");
            format!("string at {} := \"\"", t.start)
        }
        63..=65 => {
            let n = if rng.one_in(4) {
                LONGEST_STRING.load(std::sync::atomic::Ordering::Relaxed)
            } else {
                *rng.pick(LONG_LENGTHS)
            };
            let content = long_content(rng, n);
            let s = strings(b);
            if s.is_empty() || rng.one_in(4) {
                let starts = line_starts(b);
                let at = *rng.pick(&starts);
                let line = if rng.one_in(2) {
                    format!("# {content}\n")
                } else {
                    format!("long = \"{content}\"\n")
                };
                b.splice(at..at, line.bytes());
                format!("insert a line of {n} bytes at {at}")
            } else {
                let t = *rng.pick(&s);
                splice(b, t, format!("\"{content}\"").as_bytes());
                format!("string at {} := {n} bytes", t.start)
            }
        }
        // Deep nesting.
        66..=70 => {
            let depth = if rng.one_in(16) {
                100_000
            } else {
                *rng.pick(DEPTHS)
            };
            match rng.below(4) {
                0 | 1 => {
                    let v = values(b);
                    let with = nested(rng, depth);
                    if v.is_empty() {
                        b.splice(0..0, format!("deep = {with}\n").bytes());
                        format!("insert a value nested {depth} deep")
                    } else {
                        let t = *rng.pick(&v);
                        splice(b, t, with.as_bytes());
                        format!("value at {} := nested {depth} deep", t.start)
                    }
                }
                2 => {
                    let starts = line_starts(b);
                    let at = *rng.pick(&starts);
                    let key = vec!["a"; depth].join(".");
                    b.splice(at..at, format!("{key} = 1\n").bytes());
                    format!("insert a dotted key {depth} deep at {at}")
                }
                _ => {
                    let starts = line_starts(b);
                    let at = *rng.pick(&starts);
                    let key = vec!["robots"; depth].join(".");
                    let header = if rng.one_in(2) {
                        format!("[{key}]\n")
                    } else {
                        format!("[[{key}]]\n")
                    };
                    b.splice(at..at, header.bytes());
                    format!("insert a table header {depth} deep at {at}")
                }
            }
        }
        // Repeated tables.
        71..=78 => {
            let starts = line_starts(b);
            let headers: Vec<usize> = (0..starts.len())
                .filter(|&k| {
                    let r = line_range(&starts, k, b.len());
                    b[r].iter().find(|c| !c.is_ascii_whitespace()) == Some(&b'[')
                })
                .collect();
            if headers.is_empty() {
                return "no table".to_string();
            }
            let h = rng.below(headers.len());
            let first = starts[headers[h]];
            let end = headers.get(h + 1).map_or(b.len(), |&k| starts[k]);
            let mut section = b[first..end].to_vec();
            if section.last() != Some(&b'\n') {
                section.push(b'\n');
            }
            // At most MAX_REPEATED bytes of copies: the repetition is the point, not the size.
            let times = (*rng.pick(REPEATS)).min((MAX_REPEATED / section.len()).max(1));
            let copies: Vec<u8> = if rng.one_in(3) {
                // The header alone, repeated.
                let header_end = line_range(&starts, headers[h], b.len()).end;
                let mut header = b[first..header_end].to_vec();
                if header.last() != Some(&b'\n') {
                    header.push(b'\n');
                }
                header.repeat(times)
            } else {
                section.repeat(times)
            };
            let at = if end == b.len() && b.last() != Some(&b'\n') {
                b.push(b'\n');
                b.len()
            } else {
                end
            };
            b.splice(at..at, copies);
            format!("repeat the table at line {} {times} times", headers[h] + 1)
        }
        // Lines.
        79..=84 => {
            let starts = line_starts(b);
            let k = rng.below(starts.len());
            let r = line_range(&starts, k, b.len());
            b.drain(r);
            format!("delete line {}", k + 1)
        }
        85..=90 => {
            let starts = line_starts(b);
            let k = rng.below(starts.len());
            let r = line_range(&starts, k, b.len());
            let mut line = b[r.clone()].to_vec();
            if line.last() != Some(&b'\n') {
                line.insert(0, b'\n');
            }
            let at = r.end;
            b.splice(at..at, line);
            format!("duplicate line {}", k + 1)
        }
        91..=94 => {
            let text: Vec<&[u8]> = b.split(|c| *c == b'\n').collect();
            let (i, j) = (rng.below(text.len()), rng.below(text.len()));
            let mut lines: Vec<Vec<u8>> = text.into_iter().map(<[u8]>::to_vec).collect();
            lines.swap(i, j);
            *b = lines.join(&b'\n');
            format!("swap lines {} and {}", i + 1, j + 1)
        }
        _ => "nothing (empty input)".to_string(),
    }
}

/// One input of a run.
#[derive(Debug, Clone)]
pub struct Input {
    /// Its index in the run.
    pub index: u64,
    /// Index into the seeds.
    pub seed: usize,
    /// The mutated bytes.
    pub bytes: Vec<u8>,
    /// What was done to the seed (empty: the seed itself).
    pub mutations: Vec<String>,
}

/// Input `index` of the run with seed `run_seed` (the seeds themselves for the first
/// `seeds.len()` indices).
pub fn generate(seeds: &[Seed], run_seed: u64, index: u64) -> Input {
    if (index as usize) < seeds.len() {
        let seed = index as usize;
        return Input {
            index,
            seed,
            bytes: seeds[seed].bytes.clone(),
            mutations: Vec::new(),
        };
    }
    let mut rng = input_rng(run_seed, index);
    // Half the inputs start from a valid scenario (8 of the 50 seeds), to reach validation.
    let valid: Vec<usize> = (0..seeds.len()).filter(|&k| !seeds[k].broken()).collect();
    let seed = if rng.one_in(2) && !valid.is_empty() {
        *rng.pick(&valid)
    } else {
        rng.below(seeds.len())
    };
    let count = match rng.below(8) {
        0..=3 => 1,
        4 | 5 => 2,
        _ => 3 + rng.below(4),
    };
    let mut bytes = seeds[seed].bytes.clone();
    let mutations = (0..count)
        .map(|_| mutate_once(&mut rng, &mut bytes))
        .collect();
    Input {
        index,
        seed,
        bytes,
        mutations,
    }
}

// ------------------------------------------------------------------------------------------
// The checks of one input.

/// How the Rust API classed an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Class {
    /// Accepted.
    Valid,
    /// `ScenarioError::Parse`.
    Parse,
    /// `ScenarioError::Invalid`.
    Invalid,
    /// `ScenarioError::Infeasible`.
    Infeasible,
    /// `ScenarioError::Read`.
    Read,
    /// `ScenarioError::Solver` or `Output` (never expected from reading).
    Other,
    /// A panic.
    Panic,
}

impl Class {
    /// Every class, in table order.
    pub const ALL: [Class; 7] = [
        Class::Valid,
        Class::Parse,
        Class::Invalid,
        Class::Infeasible,
        Class::Read,
        Class::Other,
        Class::Panic,
    ];

    fn of(result: &Result<Scenario, ScenarioError>) -> Class {
        match result {
            Ok(_) => Class::Valid,
            Err(ScenarioError::Parse { .. }) => Class::Parse,
            Err(ScenarioError::Invalid { .. }) => Class::Invalid,
            Err(ScenarioError::Infeasible { .. }) => Class::Infeasible,
            Err(ScenarioError::Read { .. }) => Class::Read,
            Err(_) => Class::Other,
        }
    }

    /// The C API's code for an input of this class.
    fn capi_code(self) -> Option<ToppathCode> {
        match self {
            Class::Valid => Some(ToppathCode::Ok),
            Class::Parse | Class::Invalid | Class::Read => Some(ToppathCode::InvalidInput),
            Class::Infeasible => Some(ToppathCode::Infeasible),
            Class::Other | Class::Panic => None,
        }
    }
}

/// `Ok` when error `e` of reading `text` (labelled `label`) names where: for parse, invalid and
/// infeasible errors a location in `label` at an existing line and column (1-based, columns
/// in characters, one past the end allowed), a Display that starts with `label:LINE:COL: ` and
/// goes on, and a field path for invalid and infeasible errors; for read errors the file.
pub fn located(e: &ScenarioError, label: &str, text: &str) -> Result<(), String> {
    let shown = e.to_string();
    match e {
        ScenarioError::Parse { location, .. }
        | ScenarioError::Invalid { location, .. }
        | ScenarioError::Infeasible { location, .. } => {
            if location.file != label {
                return Err(format!(
                    "the location names {:?}, not {label:?}",
                    location.file
                ));
            }
            let line = location
                .line
                .checked_sub(1)
                .and_then(|k| text.split('\n').nth(k))
                .ok_or_else(|| format!("line {} does not exist", location.line))?;
            let columns = line.chars().count() + 1;
            if location.column < 1 || location.column > columns {
                return Err(format!(
                    "column {} of line {} does not exist (1..={columns})",
                    location.column, location.line
                ));
            }
            let prefix = format!("{label}:{}:{}: ", location.line, location.column);
            if !shown.starts_with(&prefix) || shown.len() == prefix.len() {
                return Err(format!(
                    "the message does not start with {prefix:?} and a reason"
                ));
            }
            let needs_field = !matches!(e, ScenarioError::Parse { .. });
            if needs_field && e.field().is_none_or(str::is_empty) {
                return Err("no field path".to_string());
            }
            Ok(())
        }
        ScenarioError::Read { file, .. } => {
            if file == label
                && shown.starts_with(&format!("cannot read the scenario file {label}: "))
            {
                Ok(())
            } else {
                Err("a read error that does not name the file".to_string())
            }
        }
        _ => Err("reading returned a solver or output error".to_string()),
    }
}

thread_local! {
    /// Set while an input is checked: the panic hook records there instead of printing.
    static PANIC: RefCell<Option<Option<String>>> = const { RefCell::new(None) };
}

/// Installs (once) a panic hook that, on threads checking an input, records the panic's
/// message and location instead of printing them; elsewhere it is the previous hook.
fn quiet_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let recorded = PANIC.with(|p| {
                let mut p = p.borrow_mut();
                match p.as_mut() {
                    Some(slot) => {
                        *slot = Some(info.to_string());
                        true
                    }
                    None => false,
                }
            });
            if !recorded {
                previous(info);
            }
        }));
    });
}

/// Runs `f` with panics caught and recorded; `Err` is the panic's message and location.
fn caught<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    quiet_panics();
    PANIC.with(|p| *p.borrow_mut() = Some(None));
    let result = catch_unwind(AssertUnwindSafe(f));
    let message = PANIC.with(|p| p.borrow_mut().take().flatten());
    result.map_err(|_| message.unwrap_or_else(|| "a panic".to_string()))
}

/// The Rust API on `text`: the result (Err: a panic) and the time it took.
fn rust_api(
    text: &str,
    seed: &Seed,
) -> (Result<Result<Scenario, ScenarioError>, String>, Duration) {
    let start = Instant::now();
    let result = caught(|| Scenario::from_str(text, &seed.base_dir, &seed.label));
    (result, start.elapsed())
}

/// The C API on `bytes` (cut at the first NUL, as C sees them): the code, the last error
/// message on failure and the time it took; `Err` when the handle contradicts the code.
fn c_api(bytes: &[u8], seed: &Seed) -> (Result<(ToppathCode, String), String>, Duration) {
    let text = CString::new(bytes.split(|b| *b == 0).next().unwrap_or_default())
        .expect("cut at the first NUL");
    let base_dir = CString::new(seed.base_dir.to_string_lossy().into_owned()).expect("no NUL");
    let label = CString::new(seed.label.clone()).expect("no NUL");
    let mut handle: *mut ToppathProblem = std::ptr::null_mut();
    let start = Instant::now();
    // SAFETY: three NUL-terminated strings and a valid out pointer.
    let code = caught(|| unsafe {
        toppath_problem_from_string(
            text.as_ptr(),
            base_dir.as_ptr(),
            label.as_ptr(),
            &mut handle,
        )
    });
    let elapsed = start.elapsed();
    let result = code.and_then(|code| {
        let handle_ok = (code == ToppathCode::Ok) != handle.is_null();
        // SAFETY: NULL or the handle just created.
        unsafe { toppath_problem_destroy(handle) };
        if !handle_ok {
            return Err(format!("{code:?} with handle {handle:?}"));
        }
        let message = if code == ToppathCode::Ok {
            String::new()
        } else {
            last_error_message()
        };
        Ok((code, message))
    });
    (result, elapsed)
}

fn last_error_message() -> String {
    // SAFETY: a length query, then a copy into a buffer of that length plus the NUL.
    unsafe {
        let n = toppath_last_error_message(std::ptr::null_mut(), 0);
        let mut buffer = vec![0u8; n + 1];
        toppath_last_error_message(buffer.as_mut_ptr().cast::<c_char>(), buffer.len());
        buffer.truncate(n);
        String::from_utf8_lossy(&buffer).into_owned()
    }
}

/// What checking one input found.
#[derive(Debug)]
pub struct Outcome {
    /// The Rust API's class of the text (of its lossy UTF-8 decoding when not UTF-8).
    pub class: Class,
    /// `false` when the bytes the C API sees are not UTF-8.
    pub utf8: bool,
    /// The C API's code.
    pub capi: Option<ToppathCode>,
    /// The slowest of the calls.
    pub slowest: Duration,
    /// Every criterion that failed.
    pub failures: Vec<String>,
    /// The scenario, when valid.
    pub scenario: Option<Scenario>,
}

/// Checks one input against every criterion of the module documentation.
pub fn check_input(seed: &Seed, bytes: &[u8]) -> Outcome {
    let mut failures = Vec::new();
    let text = String::from_utf8_lossy(bytes);
    let (rust, rust_time) = rust_api(&text, seed);
    let mut slowest = rust_time;
    let mut rust_message = None;
    let (class, scenario) = match rust {
        Err(panic) => {
            failures.push(format!("Scenario::from_str panicked: {panic}"));
            (Class::Panic, None)
        }
        Ok(result) => {
            let class = Class::of(&result);
            match result {
                Ok(s) => (class, Some(s)),
                Err(e) => {
                    if let Err(why) = located(&e, &seed.label, &text) {
                        failures.push(format!("rejection without a location ({why}): {e}"));
                    }
                    rust_message = Some(e.to_string());
                    (class, None)
                }
            }
        }
    };
    // What the C API sees: the bytes up to the first NUL.
    let c_bytes = bytes.split(|b| *b == 0).next().unwrap_or_default();
    let c_text = std::str::from_utf8(c_bytes).ok();
    let (capi, c_time) = c_api(bytes, seed);
    slowest = slowest.max(c_time);
    // The Rust class and message of the text the C API sees (`None`: not comparable).
    let expected = match c_text {
        None => Some((Some(ToppathCode::InvalidUtf8), None)),
        Some(t) if t.len() == bytes.len() => Some((class.capi_code(), rust_message)),
        Some(t) => {
            let (r, time) = rust_api(t, seed);
            slowest = slowest.max(time);
            match r {
                Err(panic) => {
                    failures.push(format!(
                        "Scenario::from_str panicked on the text before the NUL: {panic}"
                    ));
                    None
                }
                Ok(r) => {
                    if let Err(e) = &r {
                        if let Err(why) = located(e, &seed.label, t) {
                            failures.push(format!("rejection without a location ({why}): {e}"));
                        }
                    }
                    Some((Class::of(&r).capi_code(), r.err().map(|e| e.to_string())))
                }
            }
        }
    };
    let code = match capi {
        Err(why) => {
            failures.push(format!("toppath_problem_from_string: {why}"));
            None
        }
        Ok((code, message)) => {
            if code == ToppathCode::Internal {
                failures.push(format!(
                    "toppath_problem_from_string: internal error: {message}"
                ));
            }
            if let Some((want, rust_message)) = expected {
                if want != Some(code) {
                    failures.push(format!(
                        "the C API returned {code:?}, the Rust API's class gives {want:?} ({message})"
                    ));
                } else if code != ToppathCode::Ok && code != ToppathCode::InvalidUtf8 {
                    if let Some(m) = rust_message {
                        let want =
                            format!("toppath_problem_from_string: {}", m.replace('\0', "\\0"));
                        if message != want {
                            failures.push(format!(
                                "the C API's message differs from the Rust API's:\n  C:    {message}\n  Rust: {want}"
                            ));
                        }
                    }
                }
            }
            Some(code)
        }
    };
    if slowest > TIME_LIMIT {
        // Wall time: a busy machine (other builds, the other fuzz thread) can stretch one
        // reading; the input is too slow only if two more readings are too.
        let retimed = (0..2)
            .map(|_| rust_api(&text, seed).1.max(c_api(bytes, seed).1))
            .min()
            .unwrap_or(slowest);
        if retimed > TIME_LIMIT {
            failures.push(format!(
                "too slow: {:.0} ms (Rust {:.0} ms, C {:.0} ms; {:.0} ms at best of two more)",
                slowest.as_secs_f64() * 1e3,
                rust_time.as_secs_f64() * 1e3,
                c_time.as_secs_f64() * 1e3,
                retimed.as_secs_f64() * 1e3
            ));
        }
    }
    Outcome {
        class,
        utf8: c_text.is_some(),
        capi: code,
        slowest,
        failures,
        scenario,
    }
}

// ------------------------------------------------------------------------------------------
// Solves.

/// Grid intervals of a grid.
fn intervals(grid: &GridSpec) -> usize {
    match grid {
        GridSpec::Uniform(n) => *n,
        GridSpec::Nodes(nodes) => nodes.len().saturating_sub(1),
    }
}

/// `true` for a scenario cheap enough to solve in the quick run: at most 2 robots, at most 100
/// intervals and the default Ipopt iteration limits or fewer.
pub fn cheap_to_solve(s: &Scenario) -> bool {
    let collision = s.collision_settings();
    let free_space = s.free_space_settings();
    s.robots().len() <= 2
        && intervals(&collision.free_space.grid) <= 100
        && intervals(&free_space.grid) <= 100
        && collision.backend.max_iterations() <= 3000
        && free_space
            .backend
            .ipopt_options()
            .is_none_or(|o| o.max_iterations <= 3000)
}

/// What a solve gave.
#[derive(Debug, Default, Clone)]
pub struct SolveOutcome {
    /// The solve returned an error (a fine outcome).
    pub error: Option<String>,
    /// Robots certified (and re-checked).
    pub certified: usize,
    /// Robots with another status.
    pub other: usize,
    /// Failed re-checks of certified robots.
    pub failures: Vec<String>,
    /// Wall time.
    pub seconds: f64,
}

/// Solves `s` and re-checks every certified robot ([`recheck`]).
pub fn check_solve(s: &Scenario) -> SolveOutcome {
    let start = Instant::now();
    let mut out = SolveOutcome::default();
    match caught(|| s.solve(&mut |_| {})) {
        Err(panic) => out
            .failures
            .push(format!("Scenario::solve panicked: {panic}")),
        Ok(Err(e)) => out.error = Some(e.to_string()),
        Ok(Ok(result)) => {
            for r in &result.robots {
                if r.status == RobotStatus::Certified {
                    out.certified += 1;
                    if let Err(why) = recheck(r) {
                        out.failures
                            .push(format!("robot `{}` certified, but {why}", r.name));
                    }
                } else {
                    out.other += 1;
                }
            }
        }
    }
    out.seconds = start.elapsed().as_secs_f64();
    out
}

/// `value` within `[lower, upper]` widened by `LIMIT_TOLERANCE` of the range.
fn within(value: f64, lower: f64, upper: f64) -> bool {
    let tolerance = LIMIT_TOLERANCE * (upper - lower);
    value >= lower - tolerance && value <= upper + tolerance
}

/// `value >= bound`, false for NaN.
fn at_least(value: f64, bound: f64) -> bool {
    value >= bound
}

/// Re-checks a certified robot independently of its certificate, at 1 kHz from 0 to `T`:
/// torques, velocities and accelerations (when limited) within their limits (tolerance 1e-4 of
/// each limit's range), and every pair at least `eps - 1e-4` apart, measured here along the
/// timing and as reported.
pub fn recheck(r: &RobotResult) -> Result<(), String> {
    if !(r.duration.is_finite() && r.duration > 0.0) {
        return Err(format!("T = {}", r.duration));
    }
    let limits = &r.limits;
    let states = r
        .sample(1000.0)
        .map_err(|e| format!("cannot be sampled: {e}"))?;
    for state in &states {
        let t = state.path.t;
        for i in 0..limits.dof() {
            let (lo, hi) = (limits.torque_lower[i], limits.torque_upper[i]);
            if !within(state.tau[i], lo, hi) {
                return Err(format!(
                    "tau[{i}] = {} at t = {t} outside [{lo}, {hi}]",
                    state.tau[i]
                ));
            }
            let v = limits.velocity[i];
            if !within(state.qdot[i], -v, v) {
                return Err(format!(
                    "qdot[{i}] = {} at t = {t} outside ±{v}",
                    state.qdot[i]
                ));
            }
            if let Some((lower, upper)) = &limits.acceleration {
                if !within(state.qddot[i], lower[i], upper[i]) {
                    return Err(format!(
                        "qddot[{i}] = {} at t = {t} outside [{}, {}]",
                        state.qddot[i], lower[i], upper[i]
                    ));
                }
            }
        }
    }
    for c in &r.clearances {
        if !at_least(c.min_distance, c.eps - CLEARANCE_TOLERANCE) {
            return Err(format!(
                "pair {} reports {} m < eps {}",
                c.name, c.min_distance, c.eps
            ));
        }
    }
    let scene = r.scene();
    if !scene.pairs().is_empty() {
        let path: &toppath::scenario::ScenarioPath = r.path();
        let mut evaluator = ClearanceEvaluator::new(r.model(), path, scene);
        let mut distances = Vec::new();
        for t in controller_times(r.timing.duration(), 1000.0) {
            evaluator
                .distances_at(&r.timing, t, &mut distances)
                .map_err(|e| format!("distances at t = {t}: {e}"))?;
            for (p, d) in scene.pairs().iter().zip(&distances) {
                if !at_least(*d, p.eps - CLEARANCE_TOLERANCE) {
                    return Err(format!(
                        "pair {} is {d} m apart at t = {t} < eps {}",
                        p.name, p.eps
                    ));
                }
            }
        }
    }
    Ok(())
}

// ------------------------------------------------------------------------------------------
// The runner.

/// A failed input, saved for reproduction.
#[derive(Debug, Clone)]
pub struct Failure {
    /// Input index.
    pub index: u64,
    /// Seed label.
    pub seed: String,
    /// The mutations.
    pub mutations: Vec<String>,
    /// What failed.
    pub what: Vec<String>,
    /// Where the input was written.
    pub file: Option<PathBuf>,
}

/// The tally of a run.
#[derive(Debug, Clone, Default)]
pub struct Tally {
    /// Inputs checked.
    pub inputs: u64,
    /// Per Rust class, in [`Class::ALL`] order.
    pub classes: [u64; 7],
    /// Inputs whose C text is not UTF-8.
    pub not_utf8: u64,
    /// Inputs that failed a criterion.
    pub failed: u64,
    /// The first failures (at most [`Tally::KEPT`]).
    pub failures: Vec<Failure>,
    /// The slowest input: time, index, seed label, mutations.
    pub slowest: (Duration, u64, String, Vec<String>),
    /// Per-input wall times (µs), generation and both calls.
    pub micros: Vec<f32>,
    /// Valid mutated inputs cheap to solve: (index, seed).
    pub solve_candidates: Vec<(u64, usize)>,
}

impl Tally {
    /// How many failures are kept with their inputs.
    pub const KEPT: usize = 50;

    /// Inputs of class `c`.
    pub fn count(&self, c: Class) -> u64 {
        self.classes[Class::ALL.iter().position(|k| *k == c).unwrap()]
    }

    /// Adds the tally of another part of the run.
    pub fn merge(&mut self, other: Tally) {
        self.inputs += other.inputs;
        for (a, b) in self.classes.iter_mut().zip(other.classes) {
            *a += b;
        }
        self.not_utf8 += other.not_utf8;
        self.failed += other.failed;
        self.failures.extend(other.failures);
        self.failures.sort_by_key(|f| f.index);
        self.failures.truncate(Self::KEPT);
        if other.slowest.0 > self.slowest.0 {
            self.slowest = other.slowest;
        }
        self.micros.extend(other.micros);
        self.solve_candidates.extend(other.solve_candidates);
        self.solve_candidates.sort();
    }
}

/// The folder failing inputs are written to.
pub fn failure_dir() -> PathBuf {
    repo().join("target").join("scenario_fuzz")
}

/// Checks inputs `indices` of the run `run_seed`.
pub fn run_part(seeds: &[Seed], run_seed: u64, indices: impl Iterator<Item = u64>) -> Tally {
    let mut tally = Tally::default();
    for index in indices {
        let start = Instant::now();
        let input = generate(seeds, run_seed, index);
        let seed = &seeds[input.seed];
        let outcome = check_input(seed, &input.bytes);
        tally
            .micros
            .push((start.elapsed().as_secs_f64() * 1e6) as f32);
        tally.inputs += 1;
        tally.classes[Class::ALL.iter().position(|k| *k == outcome.class).unwrap()] += 1;
        tally.not_utf8 += u64::from(!outcome.utf8);
        if outcome.slowest > tally.slowest.0 {
            tally.slowest = (
                outcome.slowest,
                index,
                seed.label.clone(),
                input.mutations.clone(),
            );
        }
        if let Some(s) = &outcome.scenario {
            if !input.mutations.is_empty() && cheap_to_solve(s) {
                tally.solve_candidates.push((index, input.seed));
            }
        }
        if !outcome.failures.is_empty() {
            tally.failed += 1;
            if tally.failures.len() < Tally::KEPT {
                let file = failure_dir().join(format!("failure_{run_seed}_{index}.toml"));
                let written = std::fs::create_dir_all(failure_dir())
                    .and_then(|()| std::fs::write(&file, &input.bytes))
                    .is_ok();
                tally.failures.push(Failure {
                    index,
                    seed: seed.label.clone(),
                    mutations: input.mutations,
                    what: outcome.failures,
                    file: written.then_some(file),
                });
            }
        }
    }
    tally
}

/// Checks inputs `range` of the run `run_seed` on `threads` threads (input `i` on thread
/// `i % threads`; the tally does not depend on the thread count, the times aside).
pub fn run(seeds: &[Seed], run_seed: u64, range: std::ops::Range<u64>, threads: usize) -> Tally {
    let threads = threads.max(1) as u64;
    std::thread::scope(|scope| {
        let parts: Vec<_> = (0..threads)
            .map(|k| {
                let part = (range.start + k..range.end).step_by(threads as usize);
                scope.spawn(move || run_part(seeds, run_seed, part))
            })
            .collect();
        let mut tally = Tally::default();
        for part in parts {
            tally.merge(part.join().expect("a fuzz thread"));
        }
        tally
    })
}

/// The candidates to solve: the first cheap valid mutation of each seed, in index order, at
/// most `max` (deterministic for a run seed and input count).
pub fn solve_selection(tally: &Tally, max: usize) -> Vec<u64> {
    let mut seen = Vec::new();
    let mut out = Vec::new();
    for &(index, seed) in &tally.solve_candidates {
        if out.len() == max {
            break;
        }
        if !seen.contains(&seed) {
            seen.push(seed);
            out.push(index);
        }
    }
    out
}

/// The result of the solves of a run.
#[derive(Debug, Default)]
pub struct Solves {
    /// Scenarios solved.
    pub solved: usize,
    /// Solves that returned an error.
    pub errors: usize,
    /// Robots certified and re-checked.
    pub certified: usize,
    /// Robots with another status.
    pub other: usize,
    /// Failures (input index, seed, what).
    pub failures: Vec<(u64, String, String)>,
    /// The slowest solve (s) and its index.
    pub slowest: (f64, u64),
}

/// Solves the inputs `indices` of run `run_seed` one after the other and re-checks them.
pub fn run_solves(seeds: &[Seed], run_seed: u64, indices: &[u64]) -> Solves {
    let mut out = Solves::default();
    for &index in indices {
        let input = generate(seeds, run_seed, index);
        let seed = &seeds[input.seed];
        let text = String::from_utf8_lossy(&input.bytes);
        let Ok(scenario) = Scenario::from_str(&text, &seed.base_dir, &seed.label) else {
            out.failures
                .push((index, seed.label.clone(), "no longer valid".to_string()));
            continue;
        };
        let outcome = check_solve(&scenario);
        out.solved += 1;
        out.errors += usize::from(outcome.error.is_some());
        out.certified += outcome.certified;
        out.other += outcome.other;
        if outcome.seconds > out.slowest.0 {
            out.slowest = (outcome.seconds, index);
        }
        for f in outcome.failures {
            out.failures.push((index, seed.label.clone(), f));
        }
    }
    out
}

/// The report of a failure: input, seed, mutations, what failed and where the input is.
pub fn describe(f: &Failure) -> String {
    let file = f
        .file
        .as_deref()
        .map_or("(not written)".to_string(), |p: &Path| {
            p.display().to_string()
        });
    format!(
        "input {} from {} [{}] written to {file}:\n    {}",
        f.index,
        f.seed,
        f.mutations.join("; "),
        f.what.join("\n    ")
    )
}
