//! Nonlinear-programming solvers. They see only the [`Nlp`] trait, never a hopper.
//!
//! - [`ipm`]: the native primal-dual interior-point method (the default backend).
//! - `ipopt` (cargo feature `ipopt`): the system IPOPT library through its C interface.

pub mod ipm;
#[cfg(feature = "ipopt")]
pub mod ipopt;
pub mod nlp;
pub mod result;

pub use nlp::{EvalError, Nlp, SparsityPattern, StageStructure};
pub use result::{SolveResult, SolveStatus};
