//! Name rules: the scenario and robot names (they become output folder and file names), and
//! the names of bodies and obstacles (they name pairs in reports).

use std::collections::HashSet;

use super::{Resolver, R};
use crate::scenario::file::ScenarioFile;

/// Longest robot or scenario name (bytes; every allowed character is one byte): names become
/// file and folder names, which file systems limit to 255 bytes with the suffixes added.
pub(crate) const MAX_NAME_LEN: usize = 64;

/// Why `name` cannot name an output file (robot names: `ROBOT.csv`) or, with `dots`, an output
/// folder (the scenario name: `out/NAME`), if it cannot. Allowed: ASCII letters, digits, `_`,
/// `-` (and `.` with `dots`, but not `.` or `..` alone), 1 to [`MAX_NAME_LEN`] characters; so
/// no separator, no NUL, no absolute path and no parent folder can come from a file's content.
pub(crate) fn name_problem(name: &str, dots: bool) -> Option<String> {
    let shown: String = name
        .chars()
        .take(MAX_NAME_LEN)
        .flat_map(char::escape_debug)
        .collect();
    let shown = if name.chars().count() > MAX_NAME_LEN {
        format!("{shown}…")
    } else {
        shown
    };
    let allowed = if dots {
        "letters, digits, `_`, `-` and `.`"
    } else {
        "letters, digits, `_` and `-`"
    };
    if name.is_empty() {
        return Some(format!(
            "name is empty: give 1 to {MAX_NAME_LEN} characters"
        ));
    }
    if name.len() > MAX_NAME_LEN {
        return Some(format!(
            "name `{shown}` has {} bytes; at most {MAX_NAME_LEN} are allowed",
            name.len()
        ));
    }
    if let Some(c) = name
        .chars()
        .find(|&c| !(c.is_ascii_alphanumeric() || c == '_' || c == '-' || (dots && c == '.')))
    {
        return Some(format!(
            "name `{shown}` contains {}: use only {allowed}",
            match c {
                '/' | '\\' => format!("the path separator `{c}`"),
                '\0' => "a NUL character".to_string(),
                c => format!("`{}`", c.escape_debug()),
            }
        ));
    }
    if name == "." || name == ".." {
        return Some(format!(
            "name `{name}` would name the folder itself or its parent: use a name with \
             letters or digits"
        ));
    }
    None
}

impl Resolver<'_> {
    /// The scenario name is one plain folder name; robot names are file names, each used once.
    pub(super) fn scenario_and_robot_names(&self, doc: &ScenarioFile) -> R<()> {
        if let Some(name) = &doc.name {
            if let Some(problem) = name_problem(name, true) {
                return Err(self.invalid(
                    "name",
                    format!(
                        "scenario {problem} (the scenario name is the default output folder \
                         out/NAME, so it must be one plain folder name)"
                    ),
                ));
            }
        }
        let mut seen = HashSet::new();
        for (i, r) in doc.robots.iter().enumerate() {
            let field = format!("robots[{i}].name");
            if let Some(problem) = name_problem(&r.name, false) {
                return Err(self.invalid(
                    &field,
                    format!("robot {problem} (the robot name names its output files)"),
                ));
            }
            if !seen.insert(r.name.clone()) {
                return Err(self.invalid(&field, format!("robot name `{}` is used twice", r.name)));
            }
        }
        Ok(())
    }

    /// A body or obstacle name (`kind`) at `field`: non-empty, without `/`, not in `seen` yet
    /// (`scope` ends the "used twice" message, e.g. " in this robot"); added to `seen`.
    pub(super) fn entry_name(
        &self,
        field: &str,
        kind: &str,
        name: &str,
        seen: &mut HashSet<String>,
        scope: &str,
    ) -> R<()> {
        if name.is_empty() || name.contains('/') {
            return Err(self.invalid(
                field,
                format!("{kind} name `{name}` must be non-empty and without `/`"),
            ));
        }
        if !seen.insert(name.to_string()) {
            return Err(self.invalid(field, format!("{kind} name `{name}` is used twice{scope}")));
        }
        Ok(())
    }
}
