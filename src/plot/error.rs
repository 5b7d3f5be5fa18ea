//! The error type of the plotting module.

use std::path::PathBuf;

use thiserror::Error;

use crate::io::IoError;

/// A failure to render or write a figure, animation or report.
#[derive(Debug, Error)]
pub enum PlotError {
    /// The solution file given to a plotting function is not valid (PROBLEM.md §7).
    #[error("invalid solution `{which}`: {source}")]
    Solution {
        /// Which input was invalid (`solution`, `replay`).
        which: String,
        /// The validation failure, naming the field.
        source: IoError,
    },
    /// Two solution files that must describe the same knots do not.
    #[error("solution and replay do not match: field `{field}`: {reason}")]
    Mismatch {
        /// The field that differs.
        field: String,
        /// How it differs.
        reason: String,
    },
    /// An option has a value that cannot be rendered.
    #[error("invalid plot option `{field}`: {reason}")]
    Option {
        /// The option.
        field: String,
        /// Why it is invalid.
        reason: String,
    },
    /// The embedded font could not be registered with plotters.
    #[error("cannot register the embedded DejaVu Sans font with plotters")]
    Font,
    /// Drawing failed in the plotting backend.
    #[error("cannot draw {path}: {message}")]
    Draw {
        /// The output being drawn.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
    /// An output file or directory could not be written.
    #[error(transparent)]
    Write(#[from] IoError),
}

impl PlotError {
    /// Wraps a plotters error for the output `path`.
    pub(crate) fn draw(path: &std::path::Path, err: impl std::fmt::Display) -> Self {
        PlotError::Draw {
            path: path.to_path_buf(),
            message: err.to_string(),
        }
    }
}
