//! Resource names of robot descriptions as files: `package://NAME/rest` (ROS convention),
//! `file://PATH`, and plain absolute or relative paths.
//!
//! A package `NAME` is found in a search folder `D` when `D/NAME` is a folder, when
//! `D/package.xml` declares `<name>NAME</name>`, or when a sub-folder `D/E` holds such a
//! `package.xml` (one level down). The folders given by the user come first, then those of the
//! `ROS_PACKAGE_PATH` environment variable (separated by `:`), each in order.

use std::path::{Component, Path, PathBuf};

use super::ResolveError;

/// The environment variable of ROS's package search folders.
pub const ROS_PACKAGE_PATH: &str = "ROS_PACKAGE_PATH";

/// The folders where `package://` names are looked up.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PackagePaths {
    given: Vec<PathBuf>,
    ros: Vec<PathBuf>,
}

/// A name resolved to a file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ResolvedFile {
    /// The file (lexically normalised: no `.` or `..` components).
    pub path: PathBuf,
    /// For `package://` names: the package's folder, and whether the file lies outside it
    /// (a `..` in the name climbs out of the package).
    pub package: Option<(PathBuf, bool)>,
}

impl ResolvedFile {
    /// `true` when a `package://` name climbed out of its package's folder.
    pub fn outside_package(&self) -> bool {
        matches!(self.package, Some((_, true)))
    }
}

impl PackagePaths {
    /// The folders `given`, searched in order; no environment variable is read.
    pub fn new(given: Vec<PathBuf>) -> Self {
        Self {
            given,
            ros: Vec::new(),
        }
    }

    /// These folders followed by those of `ROS_PACKAGE_PATH` as set in the environment.
    pub fn with_ros_package_path(self) -> Self {
        let value = std::env::var_os(ROS_PACKAGE_PATH).unwrap_or_default();
        self.with_ros_package_path_value(&value.to_string_lossy())
    }

    /// These folders followed by those of `value`, a `ROS_PACKAGE_PATH` value (folders
    /// separated by `:`; empty entries skipped).
    pub fn with_ros_package_path_value(mut self, value: &str) -> Self {
        self.ros = value
            .split(':')
            .filter(|s| !s.is_empty())
            .map(PathBuf::from)
            .collect();
        self
    }

    /// Every search folder, in order.
    pub fn folders(&self) -> impl Iterator<Item = &PathBuf> {
        self.given.iter().chain(&self.ros)
    }

    /// The folder of package `name`, if a search folder holds it.
    pub fn find_package(&self, name: &str) -> Option<PathBuf> {
        self.folders().find_map(|d| package_in(d, name))
    }

    /// The file that `uri` names: `package://NAME/rest` in the package's folder,
    /// `file:///abs` or `file://rel`, or a plain path; relative paths start at `base` (the
    /// folder of the file that holds the name). The file must exist.
    ///
    /// # Errors
    /// [`ResolveError::PackageNotFound`] with every folder looked in,
    /// [`ResolveError::Unsupported`] for another scheme or an empty name,
    /// [`ResolveError::NoBaseFolder`] for a relative name without `base`,
    /// [`ResolveError::Missing`] when the resolved file does not exist.
    pub fn resolve(&self, uri: &str, base: Option<&Path>) -> Result<ResolvedFile, ResolveError> {
        let resolved = if let Some(rest) = uri.strip_prefix("package://") {
            let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
            if package.is_empty() || inner.is_empty() {
                return Err(ResolveError::Unsupported {
                    uri: uri.into(),
                    reason: "a package name needs the form package://NAME/path/to/file".into(),
                });
            }
            let root = self
                .find_package(package)
                .ok_or_else(|| ResolveError::PackageNotFound {
                    uri: uri.into(),
                    package: package.into(),
                    looked_in: self.folders().cloned().collect(),
                })?;
            let root = normalise(&root);
            let path = normalise(&root.join(inner));
            let outside = !path.starts_with(&root);
            ResolvedFile {
                path,
                package: Some((root, outside)),
            }
        } else {
            let plain = match uri.split_once("://") {
                Some(("file", rest)) => rest,
                Some((scheme, _)) => {
                    return Err(ResolveError::Unsupported {
                        uri: uri.into(),
                        reason: format!(
                            "the scheme `{scheme}://` is not supported: use package://, file:// \
                             or a file path"
                        ),
                    })
                }
                None => uri,
            };
            if plain.is_empty() {
                return Err(ResolveError::Unsupported {
                    uri: uri.into(),
                    reason: "the file name is empty".into(),
                });
            }
            let path = Path::new(plain);
            let path = if path.is_absolute() {
                path.to_path_buf()
            } else {
                base.ok_or_else(|| ResolveError::NoBaseFolder { uri: uri.into() })?
                    .join(path)
            };
            ResolvedFile {
                path: normalise(&path),
                package: None,
            }
        };
        if !resolved.path.is_file() {
            return Err(ResolveError::Missing {
                uri: uri.into(),
                path: resolved.path,
            });
        }
        Ok(resolved)
    }
}

/// The folder of package `name` in search folder `dir`, by the rules of the module.
fn package_in(dir: &Path, name: &str) -> Option<PathBuf> {
    let direct = dir.join(name);
    if direct.is_dir() {
        return Some(direct);
    }
    if declares(dir, name) {
        return Some(dir.to_path_buf());
    }
    std::fs::read_dir(dir)
        .ok()?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .find(|p| declares(p, name))
}

/// `true` when `dir/package.xml` declares `<name>NAME</name>`.
fn declares(dir: &Path, name: &str) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join("package.xml")) else {
        return false;
    };
    text.split("<name>")
        .nth(1)
        .and_then(|rest| rest.split("</name>").next())
        .is_some_and(|declared| declared.trim() == name)
}

/// `path` without `.` components and with each `..` removing the component before it (lexical:
/// symbolic links are not followed, so a link in the search folders stays what was given).
fn normalise(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                let climbs = matches!(out.components().next_back(), Some(Component::ParentDir));
                if climbs || !out.pop() {
                    out.push("..");
                }
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::normalise;
    use std::path::Path;

    #[test]
    fn normalise_removes_dot_and_dot_dot() {
        assert_eq!(normalise(Path::new("/a/./b/../c")), Path::new("/a/c"));
        assert_eq!(normalise(Path::new("a/../../b")), Path::new("../b"));
        assert_eq!(normalise(Path::new("../../b")), Path::new("../../b"));
    }
}
