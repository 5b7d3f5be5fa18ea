//! The continuous replay of PROBLEM.md §9: what a plan's controls do to the real, continuous
//! hybrid leg, integrated accurately instead of by the plan's own time-stepping scheme.
//!
//! From the plan's x_init, with each control `u_k` held constant over its step k (duration
//! h), the leg moves under one of two continuous dynamics:
//!
//! - **stance**, the foot pinned at `p*` (its position when the stance began), with the
//!   Baumgarte-stabilized constraint of [`stance_dynamics`]:
//!
//!   ```text
//!   [M  −J_fᵀ] [q̈]   [B u − C(q, q̇)                               ]
//!   [J_f   0 ] [λ] = [−J̇_f q̇ − 2ω J_f q̇ − ω² (p_f(q) − p*)       ]
//!   ```
//!
//! - **flight**, the free dynamics `M q̈ = B u − C` with λ = 0 (and τa = 0 for the knee
//!   actuation, [`crate::model::Actuation::effective_control`]),
//!
//! each integrated by classical fourth-order Runge–Kutta with a fixed number of
//! substeps per h. Which one acts on step k (knot k → k+1) follows the plan's modes: stance
//! if knots k and k+1 are both stance; flight if knot k+1 is flight (a take-off from a stance
//! knot k, or within a flight); a step from a flight knot into a stance knot is flown and
//! ends with the plastic impact of [`crate::model::dynamics::impact`] at knot k+1, which
//! pins the foot at
//! `p* = (p_f,x(q⁻), 0)` whatever its height there. See [`replay_continuous`].
//!
//! Only the model layer is used; nothing here knows of plans, files or tasks.

mod hybrid;
mod options;
mod pinned;
mod rk4;

pub use hybrid::{
    ContinuousReplay, ContinuousStep, StepDynamics, StepExtreme, Touchdown, replay_continuous,
};
pub use options::ContinuousOptions;
pub use pinned::{Pinned, baumgarte_term, stance_dynamics};
