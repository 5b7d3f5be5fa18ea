//! Nonlinear-programming solvers. They see only the [`Nlp`] trait ([`crate::nlp`]), never a
//! hopper.
//!
//! - [`ipm`]: the native primal-dual interior-point method (the default backend).
//! - `ipopt` (cargo feature `ipopt`): the system IPOPT library through its C interface.

pub mod ipm;
#[cfg(feature = "ipopt")]
pub mod ipopt;

/// The problem interface and the result type, re-exported from [`crate::nlp`] where they
/// live (the solvers and the transcription both depend on that module, not on each other).
pub use crate::nlp::{EvalError, Nlp, SolveResult, SolveStatus, SparsityPattern, StageStructure};
