//! Trajectory optimization (PROBLEM.md §4): a [`Task`] — knots, modes, reference, weights,
//! boundary conditions — and its transcription into a sparse NLP that implements
//! [`crate::nlp::Nlp`].

mod constraints;
pub mod cost;
pub mod definition;
pub mod diagnostics;
pub mod layout;
pub mod problem;
pub mod residuals;
pub mod schedule;
pub mod scheme;
mod stages;
pub mod task;
pub mod task_file;
pub mod tasks;
pub mod trajectory;

pub use definition::TaskDefinition;
pub use diagnostics::Diagnostics;
pub use problem::HopperNlp;
pub use scheme::{Scheme, StepKind};
pub use task::{Goal, Task, TaskOptions, Weights};
pub use trajectory::Trajectory;

use thiserror::Error;

/// A task that cannot be transcribed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OcpError {
    /// A field of the task is invalid.
    #[error("invalid task field `{field}`: {reason}")]
    InvalidTask {
        /// The field.
        field: String,
        /// Why.
        reason: String,
    },
    /// No built-in task has that name.
    #[error("unknown task `{0}` (`hopper tasks` lists the built-in ones)")]
    UnknownTask(String),
}
