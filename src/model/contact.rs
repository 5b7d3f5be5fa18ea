//! The stance contact conditions of a step (PROBLEM.md §2): a step that arrives at a stance
//! knot pins the foot of `x_{k+1}` to the ground where the foot of `x_k` was,
//!
//! ```text
//!     c_x = p_f,x(q_{k+1}) − p_f,x(q_k) = 0      (the foot has not slid)
//!     c_y = p_f,y(q_{k+1})              = 0      (the foot is on the ground)
//! ```
//!
//! in metres. Derivatives are with respect to the step variables of [`crate::model::step`].

use nalgebra::{SMatrix, Vector2};
use serde::{Deserialize, Serialize};

use crate::model::Params;
use crate::model::dynamics::State;
use crate::model::step::{STEP_VARS, var};

/// The contact mode of a knot. A step's contact conditions are decided by the mode of the
/// knot it arrives at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Foot pinned to the ground; the contact force is whatever holds it.
    Stance,
    /// Foot free; no contact force.
    Flight,
}

impl Mode {
    /// The name used in solution files and CSV (`stance`, `flight`).
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::Stance => "stance",
            Mode::Flight => "flight",
        }
    }
}

/// Jacobian of `[c_x, c_y]` with respect to the 20 step variables.
pub type ContactJacobian = SMatrix<f64, 2, STEP_VARS>;

/// The foot-pin residuals of a step `[c_x, c_y]`, m.
pub fn pin_residual(params: &Params, x: &State, x_next: &State) -> Vector2<f64> {
    let a = 0.5 * params.l1;
    let foot_x = |s: &State| s[0] + a * s[2].sin();
    Vector2::new(foot_x(x_next) - foot_x(x), x_next[1] - a * x_next[2].cos())
}

/// The Jacobian of [`pin_residual`] (2 × 20).
pub fn pin_jacobian(params: &Params, x: &State, x_next: &State) -> ContactJacobian {
    let a = 0.5 * params.l1;
    let mut jac = ContactJacobian::zeros();
    jac[(0, var::XK1)] = 1.0;
    jac[(0, var::THETA1_NEXT)] = a * x_next[2].cos();
    jac[(0, var::XK)] = -1.0;
    jac[(0, var::XK + 2)] = -a * x[2].cos();
    jac[(1, var::XK1 + 1)] = 1.0;
    jac[(1, var::THETA1_NEXT)] = a * x_next[2].sin();
    jac
}

/// The second derivatives of `μ_x c_x + μ_y c_y`: the only nonzeros are on the diagonal at
/// θ1 of `x_k` and θ1 of `x_{k+1}`; returned as `(d²/dθ1_k², d²/dθ1_{k+1}²)`.
pub fn pin_weighted_hessian(
    params: &Params,
    x: &State,
    x_next: &State,
    mu: &Vector2<f64>,
) -> (f64, f64) {
    let a = 0.5 * params.l1;
    (
        mu[0] * a * x[2].sin(),
        -mu[0] * a * x_next[2].sin() + mu[1] * a * x_next[2].cos(),
    )
}
