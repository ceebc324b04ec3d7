//! Command-line plumbing shared by the examples (not an example itself): flag parsing, the
//! error-to-exit-code wrapper and medians for the benchmark tables.

#![allow(dead_code)] // each example uses part of it

use std::process::ExitCode;

/// Parses `--name VALUE` flags (and `-h`/`--help`, which prints `usage` and exits 0) from the
/// command line: returns the value of each flag in `names` (in that order; `None` where
/// absent). Unknown flags are an error naming them.
pub fn parse_flags(usage: &str, names: &[&str]) -> Result<Vec<Option<String>>, String> {
    let mut values = vec![None; names.len()];
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        if flag == "-h" || flag == "--help" {
            println!("usage: {usage}");
            std::process::exit(0);
        }
        let index = names
            .iter()
            .position(|n| *n == flag)
            .ok_or_else(|| format!("unknown argument '{flag}' (usage: {usage})"))?;
        values[index] = Some(it.next().ok_or_else(|| format!("{flag} needs a value"))?);
    }
    Ok(values)
}

/// Parses a flag value as `T`, naming the flag and the expectation on failure.
pub fn parse_value<T: std::str::FromStr>(
    flag: &str,
    value: &str,
    expected: &str,
) -> Result<T, String> {
    value
        .parse()
        .map_err(|_| format!("{flag}: '{value}' is not {expected}"))
}

/// Runs `run`; an error is printed on stderr and becomes exit code 2.
pub fn main_with(run: impl FnOnce() -> Result<ExitCode, String>) -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

/// Writes `text` to `DIR/name` and says so on stdout; the error names the file.
pub fn write_output(dir: &str, name: &str, text: String) -> Result<(), String> {
    let file = format!("{dir}/{name}");
    std::fs::write(&file, text).map_err(|e| format!("cannot write {file}: {e}"))?;
    println!("wrote {file}");
    Ok(())
}

/// The `--repeats R` of a benchmark (a positive integer; `default` when absent).
pub fn repeats(default: usize) -> usize {
    let parsed = parse_flags("BENCH [--repeats R]", &["--repeats"]).and_then(|v| match &v[0] {
        None => Ok(default),
        Some(r) => parse_value::<usize>("--repeats", r, "a positive integer").and_then(|r| {
            if r > 0 {
                Ok(r)
            } else {
                Err("--repeats must be at least 1".to_string())
            }
        }),
    });
    parsed.unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    })
}

/// The value of `name` in `args` (`--name N`, a positive integer; `default` when absent);
/// anything else after the flag prints an error and exits with code 2.
pub fn count_arg(args: &[String], name: &str, default: usize) -> usize {
    match args.iter().position(|a| a == name) {
        Some(i) => args
            .get(i + 1)
            .and_then(|v| v.parse().ok())
            .filter(|&r| r > 0)
            .unwrap_or_else(|| {
                eprintln!("error: {name} needs a positive integer");
                std::process::exit(2)
            }),
        None => default,
    }
}

/// The median of `values` (the mean of the middle two for an even count).
pub fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(|a, b| a.total_cmp(b));
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// The CPU model of /proc/cpuinfo ("?" elsewhere).
pub fn machine() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|v| v.trim().to_string())
        })
        .unwrap_or_else(|| "?".to_string())
}

/// The three load averages of /proc/loadavg ("?" elsewhere).
pub fn loadavg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|t| t.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "?".to_string())
}
