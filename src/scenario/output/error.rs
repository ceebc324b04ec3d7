//! Why the outputs of a solved scenario could not be rendered or written.

use std::path::PathBuf;

use thiserror::Error;

use crate::algorithm::AlgorithmError;
use crate::collision::CollisionError;
use crate::path::PathError;
use crate::plot::PlotError;
use crate::scenario::SampleError;
use crate::topp::CsvWriteError;

/// Why [`crate::scenario::ScenarioResult::render_outputs`] or
/// [`crate::scenario::ScenarioResult::write_outputs`] failed: one variant per cause, each
/// naming the output file (a name inside the output folder) or the path, with the underlying
/// error as its source. Nothing new is left in the output folder on any of them.
#[derive(Debug, Error)]
pub enum OutputError {
    /// An output file name is not one plain file name inside the output folder. Robot names
    /// are validated when the scenario is read, so this is an internal error.
    #[error("cannot write {}: internal: an output name is not one plain file name", path.display())]
    InvalidFileName {
        /// The output folder joined with the name.
        path: PathBuf,
    },
    /// The output folder could not be created.
    #[error("cannot create the output folder {}: {source}", path.display())]
    CreateFolder {
        /// The folder.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file could not be written under its temporary name in the output folder.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The temporary file (`.NAME.tmp-PID` in the output folder).
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A written file could not be renamed from its temporary name to its own.
    #[error("cannot write {} (renaming {}): {source}", path.display(), from.display())]
    Rename {
        /// The temporary file.
        from: PathBuf,
        /// The file it was to become.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// An earlier run's `ROBOT.csv`, which this run does not certify, could not be removed.
    #[error(
        "cannot remove {} (an earlier run's motion that this run does not certify): {source}",
        path.display()
    )]
    RemoveStale {
        /// The stale motion file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A trajectory CSV could not be written.
    #[error("cannot write {file}: {source}")]
    Csv {
        /// The file name (`ROBOT.csv` or `ROBOT.uncertified.csv`).
        file: String,
        /// The CSV writer's error.
        #[source]
        source: CsvWriteError,
    },
    /// A plot or the scene picture could not be drawn.
    #[error("cannot write {file}: {source}")]
    Plot {
        /// The file name (`ROBOT_torques.svg`, `scene.svg`, ...).
        file: String,
        /// The plotting error.
        #[source]
        source: PlotError,
    },
    /// The motion of a robot could not be sampled for its torque plot.
    #[error("cannot write {file}: {source}")]
    Sample {
        /// The file name (`ROBOT_torques.svg`).
        file: String,
        /// The sampling error.
        #[source]
        source: SampleError,
    },
    /// The clearances of a robot could not be evaluated for its clearance plot.
    #[error("cannot write {file}: {source}")]
    Clearance {
        /// The file name (`ROBOT_clearance.svg`).
        file: String,
        /// The distance evaluation error.
        #[source]
        source: CollisionError,
    },
    /// A robot's path could not be evaluated for the scene picture.
    #[error("cannot write {file}: robot `{robot}`: {source}")]
    Path {
        /// The file name (`scene.svg`).
        file: String,
        /// The robot.
        robot: String,
        /// The path error.
        #[source]
        source: PathError,
    },
    /// A robot's joint or body poses could not be computed for the scene picture.
    #[error("cannot write {file}: robot `{robot}`: {source}")]
    Kinematics {
        /// The file name (`scene.svg`).
        file: String,
        /// The robot.
        robot: String,
        /// The kinematics error.
        #[source]
        source: AlgorithmError,
    },
    /// `result.json` could not be serialised.
    #[error("cannot write result.json: {0}")]
    Json(#[from] serde_json::Error),
}

impl OutputError {
    /// The CLI exit code of an output error: 1 (as [`crate::scenario::ErrorClass::Output`]).
    pub fn exit_code(&self) -> i32 {
        1
    }
}
