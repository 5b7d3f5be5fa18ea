//! The planar RR leg of PROBLEM.md §1: parameters, kinematics, the equations of motion from
//! the Lagrangian, physical quantities, one implicit-Euler step and the contact conditions,
//! each with exact derivatives. Knows nothing of simulation or optimization.

pub mod actuation;
pub mod contact;
pub mod dynamics;
pub mod inverse_dynamics;
pub mod kinematics;
pub mod params;
pub mod quantities;
pub mod step;

pub use actuation::{Actuation, InputMatrix};
pub use contact::Mode;
pub use dynamics::{Control, Force, State};
pub use params::Params;

use thiserror::Error;

/// An invalid model input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A physical parameter is out of its domain.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name as in PROBLEM.md (`m1`, `I2`, `h`, …).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
}
