//! The plastic impact of a landing foot.

use nalgebra::Vector6;

use crate::model::dynamics::{Coefficients, Trig, join_state, mass_matrix, split_state};
use crate::model::{Force, Params, State, kinematics};
use crate::sim::continuous::pinned::contact_system;

/// The outcome of a plastic impact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impact {
    /// The state just after the impact: the coordinates of the state before it, the
    /// velocities `q̇⁺` with the foot at rest (`J_f q̇⁺ = 0`).
    pub x_after: State,
    /// The impulse `Λ = [Λx, Λy]` of the ground on the foot, N·s (world frame).
    pub impulse: Force,
}

/// The plastic impact of PROBLEM.md §9 at the state `x` just before it (the foot at any
/// height): the foot stops dead, through an impulse at the foot,
///
/// ```text
/// [M  −J_fᵀ] [q̇⁺]   [M q̇⁻]
/// [J_f   0 ] [Λ ] = [ 0  ]
/// ```
///
/// with M and J_f at the unchanged coordinates. Angular momentum about the foot point is
/// conserved (the impulse acts through it). Returns `None` when the system is singular or
/// its solution not finite.
pub fn plastic_impact(params: &Params, x: &State) -> Option<Impact> {
    let k = Coefficients::new(params);
    let t = Trig::new(x[2], x[3]);
    let (q, v) = split_state(x);
    let m = mass_matrix(&k, &t);
    let jac = kinematics::foot_jacobian(params, &q);
    let system = contact_system(&m, &jac);
    let mut rhs = Vector6::zeros();
    rhs.fixed_rows_mut::<4>(0).copy_from(&(m * v));
    let sol = system.lu().solve(&rhs)?;
    if !sol.iter().all(|s| s.is_finite()) {
        return None;
    }
    Some(Impact {
        x_after: join_state(&q, &sol.fixed_rows::<4>(0).into()),
        impulse: sol.fixed_rows::<2>(4).into(),
    })
}
