//! Stance with the foot pinned: the constrained dynamics and their contact force.

use nalgebra::{Matrix2x4, Matrix4, Matrix6, Vector2, Vector4, Vector6};

use crate::model::dynamics::{Coefficients, Trig, bias, mass_matrix, split_state};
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

/// The matrix `[M −J_fᵀ; J_f 0]` shared by the pinned dynamics and the impact.
pub(super) fn contact_system(m: &Matrix4<f64>, jac: &Matrix2x4<f64>) -> Matrix6<f64> {
    let mut system = Matrix6::zeros();
    system.fixed_view_mut::<4, 4>(0, 0).copy_from(m);
    system
        .fixed_view_mut::<4, 2>(0, 4)
        .copy_from(&(-jac.transpose()));
    system.fixed_view_mut::<2, 4>(4, 0).copy_from(jac);
    system
}

/// `J̇_f(q, q̇) q̇`, the foot acceleration at zero `q̈` (m/s²): with `a = ½l1`,
/// `(−a sin θ1 θ̇1², a cos θ1 θ̇1²)`.
pub(crate) fn foot_acceleration_bias(params: &Params, x: &State) -> Vector2<f64> {
    let a = 0.5 * params.l1;
    let (s1, c1) = x[2].sin_cos();
    let w2 = x[6] * x[6];
    Vector2::new(-a * s1 * w2, a * c1 * w2)
}

/// The pinned-foot dynamics of PROBLEM.md §9 at state `x` under controls `u` (N·m, as the
/// actuation defines them), the foot held at `pin` (m) by a Baumgarte-stabilized constraint
/// of rate `omega` (s⁻¹):
///
/// ```text
/// [M  −J_fᵀ] [q̈]   [B u − C(q, q̇)                            ]
/// [J_f   0 ] [λ] = [−J̇_f q̇ − 2ω J_f q̇ − ω² (p_f(q) − pin)    ]
/// ```
///
/// The 6×6 system is solved by LU with partial pivoting. Returns `None` when it is singular
/// or its solution is not finite (only non-physical parameters or states cause that).
pub fn pinned_dynamics(
    params: &Params,
    actuation: Actuation,
    x: &State,
    u: &Control,
    pin: &Point,
    omega: f64,
) -> Option<Pinned> {
    let k = Coefficients::new(params);
    let t = Trig::new(x[2], x[3]);
    let (q, v) = split_state(x);
    let jac = kinematics::foot_jacobian(params, &q);
    let system = contact_system(&mass_matrix(&k, &t), &jac);
    let forces = actuation.input_matrix() * u - bias(&k, &t, x[6], x[7]);
    let drift = kinematics::foot(params, &q) - pin;
    let foot_rate = jac * v;
    let pin_rhs =
        -foot_acceleration_bias(params, x) - 2.0 * omega * foot_rate - omega * omega * drift;
    let mut rhs = Vector6::zeros();
    rhs.fixed_rows_mut::<4>(0).copy_from(&forces);
    rhs.fixed_rows_mut::<2>(4).copy_from(&pin_rhs);
    let sol = system.lu().solve(&rhs)?;
    if !sol.iter().all(|s| s.is_finite()) {
        return None;
    }
    Some(Pinned {
        qdd: sol.fixed_rows::<4>(0).into(),
        lambda: sol.fixed_rows::<2>(4).into(),
    })
}
