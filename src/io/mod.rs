//! Reading and writing results: the solution file (PROBLEM.md §7) and the trajectory CSV.

pub mod csv;
pub mod record;
pub mod solution;

pub use crate::ocp::Trajectory;
pub use record::{diagnostics_of, solution_file, task_of, trajectory_of};
pub use solution::{
    ModeName, ParamsRecord, RecordStatus, SOLUTION_FORMAT, SolutionFile, SolverRecord,
    WeightsRecord,
};

use std::path::{Path, PathBuf};

use thiserror::Error;

/// A failure to read, parse, validate or write a result file.
#[derive(Debug, Error)]
pub enum IoError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file could not be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not valid JSON of the expected shape.
    #[error("cannot parse {path}: {source}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: serde_json::Error,
    },
    /// A field has a value the format does not allow.
    #[error("invalid field `{field}`: {reason}")]
    Invalid {
        /// The offending field.
        field: String,
        /// Why it is invalid.
        reason: String,
    },
}

/// Writes `text` to `path`, creating the parent directories.
pub fn write_text(path: &Path, text: &str) -> Result<(), IoError> {
    write_bytes(path, text.as_bytes())
}

/// Writes `bytes` to `path` atomically, creating the parent directories: into a temporary
/// file beside it, then renamed over it, so that an interrupted run leaves either the old
/// file or the whole new one, never a truncated one.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let wrap = |source| IoError::Write {
        path: path.to_path_buf(),
        source,
    };
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(wrap)?;
    }
    let name = path.file_name().map_or_else(
        || std::ffi::OsString::from("output"),
        std::ffi::OsStr::to_os_string,
    );
    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(&name);
    temp_name.push(format!(
        ".tmp-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    let temp = path.with_file_name(temp_name);
    let written = std::fs::write(&temp, bytes).and_then(|()| std::fs::rename(&temp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    written.map_err(wrap)
}
