//! The implicit-Euler hybrid simulator of PROBLEM.md §3, and the continuous replay of §9.
//!
//! Each step solves the implicit equations of [`crate::model::step`] by Newton's method for
//! `x_{k+1}` (and, when the step arrives at a stance knot, for the contact force `λ_k`, with
//! the foot-pin conditions of [`crate::model::contact`] as extra equations). A rollout chains
//! the steps over a mode schedule. [`continuous`] replays a plan's controls through the
//! continuous hybrid dynamics by RK4 instead ([`replay_continuous`]). The simulator knows
//! nothing of optimization.

pub mod continuous;
mod newton;
mod rollout;

pub use continuous::{ContinuousOptions, ContinuousReplay, replay_continuous};
pub use newton::{StepOutcome, simulate_step};
pub use rollout::{Rollout, SimOptions, simulate};

use thiserror::Error;

use crate::model::ModelError;

/// Why a simulation could not be carried out. Never a silent wrong answer.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// The model parameters are invalid.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// An option is out of range.
    #[error("invalid simulator option `{name}` = {value}: {reason}")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// The schedule and the controls do not fit together.
    #[error("invalid schedule: {0}")]
    Schedule(String),
    /// An input (state, control) holds NaN or infinity.
    #[error("non-finite value in {what}")]
    NonFinite {
        /// Which input, e.g. `x_init` or `u[12]`.
        what: String,
    },
    /// The initial state does not have its foot on the ground although knot 0 is in stance.
    #[error("knot 0 is in stance but its foot is at height {height:.3e} m, not on the ground")]
    FootNotOnGround {
        /// Foot height p_f,y of the initial state, m.
        height: f64,
    },
    /// A linear system of the continuous dynamics is singular or has a non-finite
    /// solution (only non-physical parameters or states cause that).
    #[error("singular {system} in step {step} (knot {step} -> {})", step + 1)]
    Singular {
        /// Step index k (from knot k to knot k+1).
        step: usize,
        /// Which system: `pinned-foot dynamics`, `mass matrix` or `impact`.
        system: &'static str,
    },
    /// Newton's method did not reach the residual tolerance.
    #[error(
        "Newton's method did not converge in step {step} (knot {step} -> {}): residual {residual:.3e} after {iterations} iterations",
        step + 1
    )]
    NewtonFailed {
        /// Step index k (from knot k to knot k+1).
        step: usize,
        /// Final ∞-norm of the step residual.
        residual: f64,
        /// Iterations taken.
        iterations: usize,
    },
}
