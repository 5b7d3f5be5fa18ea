//! Equations of motion from the Lagrangian (PROBLEM.md §1):
//!
//! ```text
//!     M(q) q̈ + C(q, q̇) = B u + J_f(q)ᵀ λ
//! ```
//!
//! with `T = ½m1|ṗ1|² + ½I1θ̇1² + ½m2|ṗ2|² + ½I2θ̇2²`, `V = m1 g y + m2 g p2,y` and
//! `C = (∂²L/∂q̇∂q) q̇ − ∂L/∂q` (Coriolis, centrifugal and gravity terms). Closed forms; the
//! tests check them against automatic differentiation of the Lagrangian.
//!
//! Shorthands used throughout (`a = ½l1`, `b = ½l2`): `mt = m1 + m2`, `A = m2 a`, `Bb = m2 b`,
//! `P = m2 a b`, `J1 = I1 + m2 a²`, `J2 = I2 + m2 b²`, and `s1 = sin θ1`, `c1 = cos θ1`,
//! `s2`, `c2`, `s12 = sin(θ1 − θ2)`, `c12 = cos(θ1 − θ2)`.

use nalgebra::{Matrix4, SVector, Vector2, Vector4};

use crate::model::{Actuation, Params, kinematics};

/// Full state `[x, y, θ1, θ2, ẋ, ẏ, θ̇1, θ̇2]` (m, rad, m/s, rad/s).
pub type State = SVector<f64, 8>;

/// Controls `[τ1, τ2]`, N·m.
pub type Control = Vector2<f64>;

/// Contact force `[λx, λy]` applied by the ground to the foot, world frame, N.
pub type Force = Vector2<f64>;

/// Constants of the closed-form dynamics derived from [`Params`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// ½ l1, m.
    pub a: f64,
    /// ½ l2, m.
    pub b: f64,
    /// m1 + m2, kg.
    pub mt: f64,
    /// m2 a, kg·m.
    pub ma: f64,
    /// m2 b, kg·m.
    pub mb: f64,
    /// m2 a b, kg·m².
    pub p: f64,
    /// I1 + m2 a², kg·m².
    pub j1: f64,
    /// I2 + m2 b², kg·m².
    pub j2: f64,
    /// g, m/s².
    pub g: f64,
}

impl Coefficients {
    /// Computes the constants for `params`.
    pub fn new(params: &Params) -> Self {
        let a = 0.5 * params.l1;
        let b = 0.5 * params.l2;
        let m2 = params.m2;
        Self {
            a,
            b,
            mt: params.total_mass(),
            ma: m2 * a,
            mb: m2 * b,
            p: m2 * a * b,
            j1: params.i1 + m2 * a * a,
            j2: params.i2 + m2 * b * b,
            g: params.g,
        }
    }
}

/// Sines and cosines of the two link angles, computed once per configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trig {
    /// sin θ1.
    pub s1: f64,
    /// cos θ1.
    pub c1: f64,
    /// sin θ2.
    pub s2: f64,
    /// cos θ2.
    pub c2: f64,
    /// sin(θ1 − θ2).
    pub s12: f64,
    /// cos(θ1 − θ2).
    pub c12: f64,
}

impl Trig {
    /// Evaluates the trigonometric terms at link angles `theta1`, `theta2` (rad).
    pub fn new(theta1: f64, theta2: f64) -> Self {
        let (s1, c1) = theta1.sin_cos();
        let (s2, c2) = theta2.sin_cos();
        let (s12, c12) = (theta1 - theta2).sin_cos();
        Self {
            s1,
            c1,
            s2,
            c2,
            s12,
            c12,
        }
    }
}

/// The mass matrix M(q) (symmetric positive definite, kg and kg·m and kg·m² entries).
pub fn mass_matrix(k: &Coefficients, t: &Trig) -> Matrix4<f64> {
    let m13 = -k.ma * t.c1;
    let m14 = -k.mb * t.c2;
    let m23 = -k.ma * t.s1;
    let m24 = -k.mb * t.s2;
    let m34 = k.p * t.c12;
    Matrix4::new(
        k.mt, 0.0, m13, m14, //
        0.0, k.mt, m23, m24, //
        m13, m23, k.j1, m34, //
        m14, m24, m34, k.j2,
    )
}

/// The bias term C(q, q̇): Coriolis, centrifugal and gravity generalized forces.
/// Only the angular rates `omega = [θ̇1, θ̇2]` enter it.
pub fn bias(k: &Coefficients, t: &Trig, omega1: f64, omega2: f64) -> Vector4<f64> {
    let w1 = omega1 * omega1;
    let w2 = omega2 * omega2;
    Vector4::new(
        k.ma * t.s1 * w1 + k.mb * t.s2 * w2,
        -k.ma * t.c1 * w1 - k.mb * t.c2 * w2 + k.mt * k.g,
        k.p * t.s12 * w2 - k.ma * k.g * t.s1,
        -k.p * t.s12 * w1 - k.mb * k.g * t.s2,
    )
}

/// The generalized force of the contact force, `J_f(q)ᵀ λ`.
pub fn contact_generalized_force(k: &Coefficients, t: &Trig, lambda: &Force) -> Vector4<f64> {
    Vector4::new(
        lambda[0],
        lambda[1],
        k.a * (t.c1 * lambda[0] + t.s1 * lambda[1]),
        0.0,
    )
}

/// Splits a state into coordinates q and velocities q̇.
pub fn split_state(x: &State) -> (Vector4<f64>, Vector4<f64>) {
    (x.fixed_rows::<4>(0).into(), x.fixed_rows::<4>(4).into())
}

/// Joins coordinates q and velocities q̇ into a state.
pub fn join_state(q: &Vector4<f64>, v: &Vector4<f64>) -> State {
    let mut x = State::zeros();
    x.fixed_rows_mut::<4>(0).copy_from(q);
    x.fixed_rows_mut::<4>(4).copy_from(v);
    x
}

/// Generalized accelerations `q̈ = M⁻¹ (B u + J_fᵀ λ − C)`, or `None` if M is singular
/// (which only non-physical parameters can cause).
pub fn accelerations(
    params: &Params,
    actuation: Actuation,
    x: &State,
    u: &Control,
    lambda: &Force,
) -> Option<Vector4<f64>> {
    let k = Coefficients::new(params);
    let t = Trig::new(x[2], x[3]);
    let m = mass_matrix(&k, &t);
    let rhs = actuation.input_matrix() * u + contact_generalized_force(&k, &t, lambda)
        - bias(&k, &t, x[6], x[7]);
    m.cholesky().map(|c| c.solve(&rhs))
}

/// Continuous dynamics `f(x, u, λ) = [q̇; M⁻¹(B u + J_fᵀ λ − C)]`, or `None` if M is singular.
pub fn continuous_dynamics(
    params: &Params,
    actuation: Actuation,
    x: &State,
    u: &Control,
    lambda: &Force,
) -> Option<State> {
    let qdd = accelerations(params, actuation, x, u, lambda)?;
    let (_, v) = split_state(x);
    Some(join_state(&v, &qdd))
}

/// The foot velocity `J_f(q) q̇`, m/s.
pub fn foot_velocity(params: &Params, x: &State) -> Vector2<f64> {
    let (q, v) = split_state(x);
    kinematics::foot_jacobian(params, &q) * v
}

/// The constrained dynamics of a leg whose foot is pinned (PROBLEM.md §9):
///
/// ```text
///     [M  −J_fᵀ] [q̈  ]   [B u − C(q, q̇)          ]
///     [J_f   0 ] [λ_c] = [−J̇_f q̇ − foot_accel     ]
/// ```
///
/// `foot_accel` is a commanded foot acceleration (m/s²): zero for an ideal pin, the
/// Baumgarte term `2ω J_f q̇ + ω² (p_f − p*)` for a stabilized one. Returns `(q̈, λ_c)` — the
/// accelerations and the contact force (N) the pinned foot needs — or `None` if the system
/// is singular (only non-physical parameters can cause it).
pub fn pinned_dynamics(
    params: &Params,
    actuation: Actuation,
    x: &State,
    u: &Control,
    foot_accel: &Vector2<f64>,
) -> Option<(Vector4<f64>, Force)> {
    let k = Coefficients::new(params);
    let t = Trig::new(x[2], x[3]);
    let m = mass_matrix(&k, &t);
    let (q, v) = split_state(x);
    let jf = kinematics::foot_jacobian(params, &q);
    // J̇_f q̇ = [−a s1 θ̇1², a c1 θ̇1²]
    let w = v[2] * v[2];
    let jdot_v = Vector2::new(-k.a * t.s1 * w, k.a * t.c1 * w);
    let rhs_q = actuation.input_matrix() * u - bias(&k, &t, v[2], v[3]);
    solve_pinned(&m, &jf, &rhs_q, &(-jdot_v - foot_accel))
}

/// The velocity after a plastic impact of the foot (PROBLEM.md §9):
/// `[M −J_fᵀ; J_f 0][q̇⁺; Λ] = [M q̇⁻; 0]`. Returns `(q̇⁺, Λ)`, Λ the impulse (N·s), or `None`
/// if the system is singular.
pub fn impact(params: &Params, x: &State) -> Option<(Vector4<f64>, Force)> {
    let k = Coefficients::new(params);
    let t = Trig::new(x[2], x[3]);
    let m = mass_matrix(&k, &t);
    let (q, v) = split_state(x);
    let jf = kinematics::foot_jacobian(params, &q);
    solve_pinned(&m, &jf, &(m * v), &Vector2::zeros())
}

/// Solves the saddle system of a pinned foot, `[M −J_fᵀ; J_f 0][s; λ] = [top; bottom]`,
/// returning `(s, λ)`, or `None` if it is singular or the solution is not finite.
fn solve_pinned(
    m: &Matrix4<f64>,
    jf: &nalgebra::Matrix2x4<f64>,
    top: &Vector4<f64>,
    bottom: &Vector2<f64>,
) -> Option<(Vector4<f64>, Force)> {
    let mut kkt = nalgebra::Matrix6::<f64>::zeros();
    kkt.fixed_view_mut::<4, 4>(0, 0).copy_from(m);
    kkt.fixed_view_mut::<4, 2>(0, 4)
        .copy_from(&(-jf.transpose()));
    kkt.fixed_view_mut::<2, 4>(4, 0).copy_from(jf);
    let rhs = nalgebra::Vector6::new(top[0], top[1], top[2], top[3], bottom[0], bottom[1]);
    let sol = kkt.lu().solve(&rhs)?;
    if sol.iter().any(|s| !s.is_finite()) {
        return None;
    }
    Some((
        Vector4::new(sol[0], sol[1], sol[2], sol[3]),
        Force::new(sol[4], sol[5]),
    ))
}

/// The Hermite–Simpson velocity correction's effect: `M(q)⁻¹ J_f(q)ᵀ μ` (m/s and rad/s per
/// N·s of `μ`), the velocity change that an impulse `μ` on the foot causes; `None` if M is
/// singular.
pub fn impulse_response(params: &Params, x: &State, mu: &Force) -> Option<Vector4<f64>> {
    let k = Coefficients::new(params);
    let t = Trig::new(x[2], x[3]);
    let rhs = contact_generalized_force(&k, &t, mu);
    mass_matrix(&k, &t).cholesky().map(|c| c.solve(&rhs))
}
