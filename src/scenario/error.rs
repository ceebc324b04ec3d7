//! Errors of reading, validating and solving a scenario, and where in the file they point.
//!
//! Every input error names the file, the line and column (1-based; columns count characters)
//! and the field path in the document, e.g. `obstacles[1].motion.constant_velocity.linear`
//! (array entries by 0-based index, tables by key). Parse errors quote the TOML reader's
//! "expected … found …" text; semantic errors say what is wrong with the value and what to do.

use std::ops::Range;

use thiserror::Error;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::settings::ScenarioSetting;

/// `field: ` or nothing for an empty field path.
fn field_prefix(field: &str) -> String {
    if field.is_empty() {
        String::new()
    } else {
        format!("{field}: ")
    }
}

/// A position in a scenario file.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Location {
    /// The file label (the path as given, or the label passed to
    /// [`crate::scenario::Scenario::from_str`]).
    pub file: String,
    /// Line, 1-based.
    pub line: usize,
    /// Column, 1-based, in characters.
    pub column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// What kind of failure an error is; the `toppath` CLI maps it to its exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ErrorClass {
    /// The scenario file is unreadable, malformed or inconsistent (CLI exit code 2).
    Input,
    /// The scenario is well formed but its problem has no solution, found before any solve,
    /// e.g. gravity alone needs more torque than a joint has (CLI exit code 3).
    Infeasible,
    /// A solver could not run (CLI exit code 4).
    Solver,
    /// The outputs could not be written (CLI exit code 1).
    Output,
}

/// Why a scenario could not be read, validated, solved or written.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read the scenario file {file}: {reason}")]
    Read {
        /// The file path.
        file: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The text is not TOML, or a value has the wrong type, or a field is unknown or missing.
    #[error("{location}: {}{message}", field_prefix(field))]
    Parse {
        /// Where.
        location: Location,
        /// The field path (empty when the document itself is malformed at that point).
        field: String,
        /// The reader's message ("invalid type: string \"a\", expected f64", ...).
        message: String,
    },
    /// A value is well typed but unusable (unknown link, zero-length tube, `N < 2`, ...).
    #[error("{location}: {field}: {message}")]
    Invalid {
        /// Where (the value of the field, or the closest enclosing entry that is written).
        location: Location,
        /// The field path.
        field: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// A value given to a setter of [`crate::scenario::Scenario`] (not read from the file) is
    /// out of its range; the same value in the file gives [`ScenarioError::Invalid`] at its
    /// line.
    #[error("{setting}: {reason}")]
    InvalidValue {
        /// The setting, by its field in the file (e.g. `problem.intervals`).
        setting: ScenarioSetting,
        /// The value given, as written by Rust's `Display`.
        value: String,
        /// What is wrong and what range is allowed.
        reason: String,
    },
    /// The problem of a robot has no solution, found before solving (path not admissible under
    /// the limits).
    #[error("{location}: {field}: robot `{robot}`: {message}")]
    Infeasible {
        /// Where (the robot's limits, or the robot entry).
        location: Location,
        /// The field path.
        field: String,
        /// The robot.
        robot: String,
        /// Why (joint, `s`, values).
        message: String,
    },
    /// A solver could not run (options rejected, callback failure).
    #[error("robot `{robot}`: the solver could not run: {message}")]
    Solver {
        /// The robot.
        robot: String,
        /// The solver's reason.
        message: String,
    },
    /// An output file could not be written.
    #[error("cannot write {path}: {reason}")]
    Output {
        /// The file or directory.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
}

impl ScenarioError {
    /// The class of the error (see [`ErrorClass`]).
    pub fn class(&self) -> ErrorClass {
        match self {
            ScenarioError::Read { .. }
            | ScenarioError::Parse { .. }
            | ScenarioError::Invalid { .. }
            | ScenarioError::InvalidValue { .. } => ErrorClass::Input,
            ScenarioError::Infeasible { .. } => ErrorClass::Infeasible,
            ScenarioError::Solver { .. } => ErrorClass::Solver,
            ScenarioError::Output { .. } => ErrorClass::Output,
        }
    }

    /// The CLI exit code of the error: 2 input, 3 infeasible, 4 solver, 1 output.
    pub fn exit_code(&self) -> i32 {
        match self.class() {
            ErrorClass::Input => 2,
            ErrorClass::Infeasible => 3,
            ErrorClass::Solver => 4,
            ErrorClass::Output => 1,
        }
    }

    /// The location in the scenario file, for the variants that have one.
    pub fn location(&self) -> Option<&Location> {
        match self {
            ScenarioError::Parse { location, .. }
            | ScenarioError::Invalid { location, .. }
            | ScenarioError::Infeasible { location, .. } => Some(location),
            _ => None,
        }
    }

    /// The field path, for the variants that have one.
    pub fn field(&self) -> Option<&str> {
        match self {
            ScenarioError::Parse { field, .. }
            | ScenarioError::Invalid { field, .. }
            | ScenarioError::Infeasible { field, .. } => Some(field),
            ScenarioError::InvalidValue { setting, .. } => Some(setting.field()),
            _ => None,
        }
    }
}

/// The text of a scenario with its label, to turn byte offsets and field paths into locations.
pub(crate) struct Source<'a> {
    pub text: &'a str,
    pub file: &'a str,
    /// The parsed document with spans (`None` when the text is not valid TOML).
    pub doc: Option<Spanned<DeTable<'a>>>,
}

impl<'a> Source<'a> {
    /// `text` parsed for its spans (no spans when it is not valid TOML).
    pub fn new(text: &'a str, file: &'a str) -> Self {
        Self {
            text,
            file,
            doc: DeTable::parse(text).ok(),
        }
    }

    /// `text` with the tree `doc` already parsed from it.
    pub fn with_doc(text: &'a str, file: &'a str, doc: Spanned<DeTable<'a>>) -> Self {
        Self {
            text,
            file,
            doc: Some(doc),
        }
    }

    /// `text` that is not valid TOML (errors have no field paths).
    pub fn unparsed(text: &'a str, file: &'a str) -> Self {
        Self {
            text,
            file,
            doc: None,
        }
    }

    /// Line and column of byte offset `offset`.
    pub fn location_of(&self, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let mut offset = offset;
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = self.text[line_start..offset].chars().count() + 1;
        Location {
            file: self.file.to_string(),
            line,
            column,
        }
    }

    /// The deepest field path whose key or value contains byte offset `offset`.
    pub fn field_at(&self, span: &Range<usize>) -> String {
        let Some(doc) = &self.doc else {
            return String::new();
        };
        let mut best = (0usize, String::new());
        walk_table(doc.get_ref(), "", 0, span.start, &mut best);
        best.1
    }

    /// The span of the value at field path `field` (segments `key` and `[index]`), or of its
    /// closest written ancestor.
    pub fn span_of(&self, field: &str) -> Range<usize> {
        let Some(doc) = &self.doc else {
            return 0..0;
        };
        let mut span = 0..0;
        let mut table: Option<&DeTable<'_>> = Some(doc.get_ref());
        let mut value: Option<&DeValue<'_>> = None;
        for segment in split_path(field) {
            let next = match (&segment, table, value) {
                (Segment::Key(k), Some(t), _) => t
                    .iter()
                    .find(|(key, _)| key.get_ref().as_ref() == *k)
                    .map(|(_, v)| v),
                (Segment::Index(i), _, Some(DeValue::Array(a))) => a.get(*i),
                _ => None,
            };
            let Some(next) = next else { break };
            span = next.span();
            value = Some(next.get_ref());
            table = match next.get_ref() {
                DeValue::Table(t) => Some(t),
                _ => None,
            };
        }
        span
    }

    /// A parse error from the TOML reader.
    pub fn parse_error(&self, e: &toml::de::Error) -> ScenarioError {
        let span = e.span().unwrap_or(0..0);
        ScenarioError::Parse {
            location: self.location_of(span.start),
            field: self.field_at(&span),
            message: e.message().trim().to_string(),
        }
    }

    /// A semantic error at `field`.
    pub fn invalid(&self, field: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError::Invalid {
            location: self.location_of(self.span_of(field).start),
            field: field.to_string(),
            message: message.into(),
        }
    }
}

enum Segment<'s> {
    Key(&'s str),
    Index(usize),
}

fn split_path(field: &str) -> Vec<Segment<'_>> {
    let mut out = Vec::new();
    for part in field.split('.') {
        let (key, rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            out.push(Segment::Key(key));
        }
        for index in rest.split('[').filter(|s| !s.is_empty()) {
            if let Ok(i) = index.trim_end_matches(']').parse() {
                out.push(Segment::Index(i));
            }
        }
    }
    out
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

fn walk_table(
    table: &DeTable<'_>,
    prefix: &str,
    depth: usize,
    offset: usize,
    best: &mut (usize, String),
) {
    for (key, value) in table.iter() {
        let path = join(prefix, key.get_ref().as_ref());
        walk_value(key.span(), value, &path, depth + 1, offset, best);
    }
}

fn walk_value(
    key_span: Range<usize>,
    value: &Spanned<DeValue<'_>>,
    path: &str,
    depth: usize,
    offset: usize,
    best: &mut (usize, String),
) {
    let contains = |s: &Range<usize>| s.start <= offset && (offset < s.end || s.start == offset);
    if (contains(&key_span) || contains(&value.span())) && depth >= best.0 {
        *best = (depth, path.to_string());
    }
    match value.get_ref() {
        DeValue::Table(t) => walk_table(t, path, depth, offset, best),
        DeValue::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                let p = format!("{path}[{i}]");
                walk_value(v.span(), v, &p, depth + 1, offset, best);
            }
        }
        _ => {}
    }
}
