//! Stance with the foot pinned: the model's constrained dynamics with Baumgarte
//! stabilization of the pin.

use nalgebra::{Vector2, Vector4};

use crate::model::dynamics::{foot_velocity, pinned_dynamics, split_state};
use crate::model::kinematics::{self, Point};
use crate::model::{Actuation, Control, Force, Params, State};

/// Accelerations and contact force of the pinned-foot dynamics at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pinned {
    /// Generalized accelerations `q̈ = [ẍ, ÿ, θ̈1, θ̈2]` (m/s², rad/s²).
    pub qdd: Vector4<f64>,
    /// Contact force `λ = [λx, λy]` that the ground applies to the foot, world frame, N
    /// (λy > 0 pushes up).
    pub lambda: Force,
}

/// The Baumgarte term `2ω J_f q̇ + ω² (p_f(q) − pin)` (m/s²) at `x`: the foot
/// acceleration that makes its drift `e = p_f − pin` obey `ë + 2ω ė + ω² e = 0`.
pub fn baumgarte_term(params: &Params, x: &State, pin: &Point, omega: f64) -> Vector2<f64> {
    let drift = kinematics::foot(params, &split_state(x).0) - pin;
    2.0 * omega * foot_velocity(params, x) + omega * omega * drift
}

/// The stance dynamics of PROBLEM.md §9 at state `x` under controls `u` (N·m, as the
/// actuation defines them), the foot held at `pin` (m) with Baumgarte rate `omega` (s⁻¹):
///
/// ```text
/// [M  −J_fᵀ] [q̈]   [B u − C(q, q̇)                            ]
/// [J_f   0 ] [λ] = [−J̇_f q̇ − 2ω J_f q̇ − ω² (p_f(q) − pin)    ]
/// ```
///
/// ([`crate::model::dynamics::pinned_dynamics`] with [`baumgarte_term`]). Returns `None`
/// when the system is singular or its solution is not finite.
pub fn stance_dynamics(
    params: &Params,
    actuation: Actuation,
    x: &State,
    u: &Control,
    pin: &Point,
    omega: f64,
) -> Option<Pinned> {
    let foot_accel = baumgarte_term(params, x, pin, omega);
    pinned_dynamics(params, actuation, x, u, &foot_accel)
        .map(|(qdd, lambda)| Pinned { qdd, lambda })
}
