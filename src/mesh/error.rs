//! Why a mesh file or a resource name was refused.

use std::path::PathBuf;

use thiserror::Error;

use crate::geometry::GeometryError;

/// Why a mesh file gives no collision body.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeshError {
    /// The name does not resolve to a file.
    #[error(transparent)]
    Resolve(#[from] ResolveError),
    /// The file cannot be read or parsed (missing, unreadable, unknown format, malformed).
    #[error(
        "mesh file {}: {reason}; give an STL (binary or ASCII), OBJ or COLLADA (.dae) file",
        file.display()
    )]
    Read {
        /// The file.
        file: PathBuf,
        /// What the reader reported.
        reason: String,
    },
    /// The file holds no triangle.
    #[error("mesh file {}: it holds no triangle", file.display())]
    Empty {
        /// The file.
        file: PathBuf,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("mesh file {}: vertex {vertex} has a coordinate that is not a finite number", file.display())]
    NonFinite {
        /// The file.
        file: PathBuf,
        /// Index of the vertex (0-based, over all meshes of the file).
        vertex: usize,
    },
    /// A scale factor is not a finite positive number.
    #[error("mesh file {}: scale {value} is not a finite positive number", file.display())]
    InvalidScale {
        /// The file.
        file: PathBuf,
        /// The factor.
        value: f64,
    },
    /// The vertices give no solid body (flat, too few) or the face budget is too small.
    #[error("mesh file {}: {source}", file.display())]
    Shape {
        /// The file.
        file: PathBuf,
        /// The geometry error.
        source: GeometryError,
    },
}

/// Why a file name (`package://`, `file://`, relative or absolute) names no file.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ResolveError {
    /// No folder of the search list holds the package.
    #[error(
        "`{uri}`: package `{package}` not found; looked in {}; add the folder that contains \
         `{package}/` to the scenario's `package_dirs` or to the ROS_PACKAGE_PATH environment \
         variable",
        looked_in_list(looked_in)
    )]
    PackageNotFound {
        /// The name as written.
        uri: String,
        /// The package name.
        package: String,
        /// Every folder searched, in order (given folders, then `ROS_PACKAGE_PATH`).
        looked_in: Vec<PathBuf>,
    },
    /// A scheme other than `package://` and `file://`, or an empty name.
    #[error("`{uri}`: {reason}")]
    Unsupported {
        /// The name as written.
        uri: String,
        /// What is wrong and what to do.
        reason: String,
    },
    /// A relative name where no folder is known to resolve it against (a builtin description).
    #[error("`{uri}`: a relative file name needs the folder of the file that names it, and there is none here; give an absolute path or a package:// name")]
    NoBaseFolder {
        /// The name as written.
        uri: String,
    },
    /// The resolved file does not exist.
    #[error("`{uri}` resolves to {}, which does not exist", path.display())]
    Missing {
        /// The name as written.
        uri: String,
        /// The path it resolved to.
        path: PathBuf,
    },
}

fn looked_in_list(dirs: &[PathBuf]) -> String {
    if dirs.is_empty() {
        return "no folder (no package_dirs given and ROS_PACKAGE_PATH is not set)".into();
    }
    dirs.iter()
        .map(|d| d.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
