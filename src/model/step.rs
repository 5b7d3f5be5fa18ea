//! One implicit-Euler step (PROBLEM.md §2) and its exact first and second derivatives.
//!
//! The step `x_{k+1} = x_k + h f(x_{k+1}, u_k, λ_k)` is written in the equivalent
//! inverse-free form (same solutions, no M⁻¹, cheap second derivatives):
//!
//! ```text
//!     r_q = q_{k+1} − q_k − h v_{k+1}                                          (4)
//!     r_v = M(q_{k+1}) (v_{k+1} − v_k) + h (C(q_{k+1}, v_{k+1}) − B u_k − J_f(q_{k+1})ᵀ λ_k)  (4)
//! ```
//!
//! The residual `r = [r_q; r_v]` is zero exactly when the step holds. Derivatives are taken
//! with respect to the 20 step variables `z = [x_k (8), x_{k+1} (8), u_k (2), λ_k (2)]`,
//! indexed by the constants of [`var`]. Only θ1, θ2 of `x_{k+1}`, the velocities and λ enter
//! nonlinearly, so the Hessian has few nonzeros ([`hessian_pattern`]).

use nalgebra::{SMatrix, Vector4};

use crate::model::dynamics::{
    Coefficients, Control, Force, State, Trig, bias, contact_generalized_force,
    continuous_dynamics, mass_matrix,
};
use crate::model::{Actuation, InputMatrix, Params};

/// Number of step variables `[x_k, x_{k+1}, u_k, λ_k]`.
pub const STEP_VARS: usize = 20;

/// Jacobian of the 8 step residuals with respect to the 20 step variables.
pub type StepJacobian = SMatrix<f64, 8, STEP_VARS>;

/// Symmetric Hessian of a weighted sum of the step residuals (20 × 20, both triangles).
pub type StepHessian = SMatrix<f64, STEP_VARS, STEP_VARS>;

/// Indices of the step variables within `z = [x_k, x_{k+1}, u_k, λ_k]`.
pub mod var {
    /// Start of `x_k` (its q then its v).
    pub const XK: usize = 0;
    /// Start of `v_k` within z.
    pub const VK: usize = 4;
    /// Start of `x_{k+1}`.
    pub const XK1: usize = 8;
    /// θ1 of `x_{k+1}`.
    pub const THETA1_NEXT: usize = 10;
    /// θ2 of `x_{k+1}`.
    pub const THETA2_NEXT: usize = 11;
    /// Start of `v_{k+1}`.
    pub const VK1: usize = 12;
    /// Start of `u_k`.
    pub const U: usize = 16;
    /// Start of `λ_k`.
    pub const LAMBDA: usize = 18;
}

/// The arguments of one step, borrowed.
#[derive(Debug, Clone, Copy)]
pub struct StepPoint<'a> {
    /// State at the start of the step, `x_k`.
    pub x: &'a State,
    /// State at the end of the step, `x_{k+1}`.
    pub x_next: &'a State,
    /// Controls of the step, N·m.
    pub u: &'a Control,
    /// Contact force of the step, N.
    pub lambda: &'a Force,
}

/// A discretization of the dynamics over one step: 8 residuals of
/// `(x_k, x_{k+1}, u_k, λ_k)` with exact derivatives. Implemented by [`ImplicitEuler`]; a
/// higher-order or momentum-conserving scheme would be another implementation.
pub trait Transcription {
    /// The 8 residuals, zero when the step holds.
    fn residual(&self, s: &StepPoint<'_>) -> State;
    /// Their Jacobian with respect to `z` (8 × 20).
    fn jacobian(&self, s: &StepPoint<'_>) -> StepJacobian;
    /// The Hessian of `yᵀ r(z)` with respect to `z` (20 × 20, symmetric).
    fn weighted_hessian(&self, s: &StepPoint<'_>, y: &State) -> StepHessian;
    /// Lower-triangle positions `(row, col)` (row ≥ col) that
    /// [`weighted_hessian`](Transcription::weighted_hessian) may fill with nonzeros.
    fn hessian_pattern(&self) -> &'static [(usize, usize)];
}

/// Backward (implicit) Euler in inverse-free form for one actuation model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImplicitEuler {
    /// Model constants.
    pub coefficients: Coefficients,
    /// Input matrix B of the actuation model.
    pub input: InputMatrix,
    /// Time step, s.
    pub h: f64,
}

/// Lower-triangle nonzero positions of the implicit-Euler step Hessian.
pub fn hessian_pattern() -> &'static [(usize, usize)] {
    use var::*;
    const T1: usize = THETA1_NEXT;
    const T2: usize = THETA2_NEXT;
    const P: [(usize, usize); 23] = [
        (T1, T1),
        (T2, T1),
        (T2, T2),
        (T1, VK),
        (T1, VK + 1),
        (T1, VK + 2),
        (T1, VK + 3),
        (T2, VK),
        (T2, VK + 1),
        (T2, VK + 2),
        (T2, VK + 3),
        (VK1, T1),
        (VK1 + 1, T1),
        (VK1 + 2, T1),
        (VK1 + 3, T1),
        (VK1, T2),
        (VK1 + 1, T2),
        (VK1 + 2, T2),
        (VK1 + 3, T2),
        (VK1 + 2, VK1 + 2),
        (VK1 + 3, VK1 + 3),
        (LAMBDA, T1),
        (LAMBDA + 1, T1),
    ];
    &P
}

/// Positions `(row, col)` of the step Jacobian that [`ImplicitEuler`] may fill with nonzeros,
/// for the input matrix `input` (its zero entries give structural zeros).
pub fn jacobian_pattern(input: &InputMatrix) -> Vec<(usize, usize)> {
    use var::*;
    let mut pattern = Vec::with_capacity(72);
    for i in 0..4 {
        pattern.extend([(i, XK + i), (i, XK1 + i), (i, VK1 + i)]);
    }
    // Columns of v_k and v_{k+1} that each r_v row touches (M has M_xy = M_yx = 0, and C
    // depends only on θ1, θ2, ω1, ω2).
    let velocity_cols: [&[usize]; 4] = [&[0, 2, 3], &[1, 2, 3], &[0, 1, 2, 3], &[0, 1, 2, 3]];
    let lambda_cols: [&[usize]; 4] = [&[0], &[1], &[0, 1], &[]];
    for i in 0..4 {
        let row = 4 + i;
        pattern.extend(velocity_cols[i].iter().map(|&j| (row, VK + j)));
        pattern.extend([(row, THETA1_NEXT), (row, THETA2_NEXT)]);
        pattern.extend(velocity_cols[i].iter().map(|&j| (row, VK1 + j)));
        pattern.extend(
            (0..2)
                .filter(|&j| input[(i, j)] != 0.0)
                .map(|j| (row, U + j)),
        );
        pattern.extend(lambda_cols[i].iter().map(|&j| (row, LAMBDA + j)));
    }
    pattern
}

impl ImplicitEuler {
    /// The scheme for `params` (its time step `h`) and `actuation`.
    pub fn new(params: &Params, actuation: Actuation) -> Self {
        Self {
            coefficients: Coefficients::new(params),
            input: actuation.input_matrix(),
            h: params.h,
        }
    }
}

fn velocity(x: &State) -> Vector4<f64> {
    x.fixed_rows::<4>(4).into()
}

fn coords(x: &State) -> Vector4<f64> {
    x.fixed_rows::<4>(0).into()
}

impl Transcription for ImplicitEuler {
    fn residual(&self, s: &StepPoint<'_>) -> State {
        let k = &self.coefficients;
        let h = self.h;
        let t = Trig::new(s.x_next[2], s.x_next[3]);
        let v = velocity(s.x);
        let v1 = velocity(s.x_next);
        let r_q = coords(s.x_next) - coords(s.x) - h * v1;
        let r_v = mass_matrix(k, &t) * (v1 - v)
            + h * (bias(k, &t, v1[2], v1[3])
                - self.input * s.u
                - contact_generalized_force(k, &t, s.lambda));
        let mut r = State::zeros();
        r.fixed_rows_mut::<4>(0).copy_from(&r_q);
        r.fixed_rows_mut::<4>(4).copy_from(&r_v);
        r
    }

    fn jacobian(&self, s: &StepPoint<'_>) -> StepJacobian {
        use var::*;
        let k = &self.coefficients;
        let h = self.h;
        let t = Trig::new(s.x_next[2], s.x_next[3]);
        let m = mass_matrix(k, &t);
        let v1 = velocity(s.x_next);
        let w = v1 - velocity(s.x);
        let (o1, o2) = (v1[2], v1[3]);
        let (lx, ly) = (s.lambda[0], s.lambda[1]);
        let mut jac = StepJacobian::zeros();
        for i in 0..4 {
            jac[(i, XK + i)] = -1.0;
            jac[(i, XK1 + i)] = 1.0;
            jac[(i, VK1 + i)] = -h;
        }
        // ∂r_v/∂θ1' = ∂(M w)/∂θ1 + h ∂C/∂θ1 − h ∂(J_fᵀλ)/∂θ1
        let d_t1 = Vector4::new(
            k.ma * t.s1 * w[2] + h * k.ma * t.c1 * o1 * o1,
            -k.ma * t.c1 * w[2] + h * k.ma * t.s1 * o1 * o1,
            k.ma * t.s1 * w[0] - k.ma * t.c1 * w[1] - k.p * t.s12 * w[3]
                + h * (k.p * t.c12 * o2 * o2 - k.ma * k.g * t.c1)
                - h * k.a * (-t.s1 * lx + t.c1 * ly),
            -k.p * t.s12 * w[2] - h * k.p * t.c12 * o1 * o1,
        );
        let d_t2 = Vector4::new(
            k.mb * t.s2 * w[3] + h * k.mb * t.c2 * o2 * o2,
            -k.mb * t.c2 * w[3] + h * k.mb * t.s2 * o2 * o2,
            k.p * t.s12 * w[3] - h * k.p * t.c12 * o2 * o2,
            k.mb * t.s2 * w[0] - k.mb * t.c2 * w[1]
                + k.p * t.s12 * w[2]
                + h * (k.p * t.c12 * o1 * o1 - k.mb * k.g * t.c2),
        );
        // h ∂C/∂ω1', h ∂C/∂ω2'
        let d_o1 = h * Vector4::new(
            2.0 * k.ma * t.s1 * o1,
            -2.0 * k.ma * t.c1 * o1,
            0.0,
            -2.0 * k.p * t.s12 * o1,
        );
        let d_o2 = h * Vector4::new(
            2.0 * k.mb * t.s2 * o2,
            -2.0 * k.mb * t.c2 * o2,
            2.0 * k.p * t.s12 * o2,
            0.0,
        );
        for i in 0..4 {
            for j in 0..4 {
                jac[(4 + i, VK + j)] = -m[(i, j)];
                jac[(4 + i, VK1 + j)] = m[(i, j)];
            }
            jac[(4 + i, VK1 + 2)] += d_o1[i];
            jac[(4 + i, VK1 + 3)] += d_o2[i];
            jac[(4 + i, THETA1_NEXT)] = d_t1[i];
            jac[(4 + i, THETA2_NEXT)] = d_t2[i];
            for j in 0..2 {
                jac[(4 + i, U + j)] = -h * self.input[(i, j)];
            }
        }
        // −h J_fᵀ
        jac[(4, LAMBDA)] = -h;
        jac[(5, LAMBDA + 1)] = -h;
        jac[(6, LAMBDA)] = -h * k.a * t.c1;
        jac[(6, LAMBDA + 1)] = -h * k.a * t.s1;
        jac
    }

    fn weighted_hessian(&self, s: &StepPoint<'_>, y: &State) -> StepHessian {
        use var::*;
        let k = &self.coefficients;
        let h = self.h;
        let t = Trig::new(s.x_next[2], s.x_next[3]);
        let v1 = velocity(s.x_next);
        let w = v1 - velocity(s.x);
        let (o1, o2) = (v1[2], v1[3]);
        let (lx, ly) = (s.lambda[0], s.lambda[1]);
        let (yx, yy, y1, y2) = (y[4], y[5], y[6], y[7]);
        let (a, ma, mb, p, g) = (k.a, k.ma, k.mb, k.p, k.g);
        let (s1, c1, s2, c2, s12, c12) = (t.s1, t.c1, t.s2, t.c2, t.s12, t.c12);

        let h11 = yx * ma * c1 * w[2]
            + yy * ma * s1 * w[2]
            + y1 * (ma * c1 * w[0] + ma * s1 * w[1] - p * c12 * w[3])
            - y2 * p * c12 * w[2]
            + h * (-yx * ma * s1 * o1 * o1
                + yy * ma * c1 * o1 * o1
                + y1 * (-p * s12 * o2 * o2 + ma * g * s1)
                + y2 * p * s12 * o1 * o1)
            + h * y1 * a * (c1 * lx + s1 * ly);
        let h22 = yx * mb * c2 * w[3] + yy * mb * s2 * w[3] - y1 * p * c12 * w[3]
            + y2 * (mb * c2 * w[0] + mb * s2 * w[1] - p * c12 * w[2])
            + h * (-yx * mb * s2 * o2 * o2 + yy * mb * c2 * o2 * o2 - y1 * p * s12 * o2 * o2
                + y2 * (p * s12 * o1 * o1 + mb * g * s2));
        let h12 = y1 * p * c12 * w[3]
            + y2 * p * c12 * w[2]
            + h * (y1 * p * s12 * o2 * o2 - y2 * p * s12 * o1 * o1);
        // ∂²φ/∂θ∂w (w = v' − v)
        let t1w = [
            y1 * ma * s1,
            -y1 * ma * c1,
            yx * ma * s1 - yy * ma * c1 - y2 * p * s12,
            -y1 * p * s12,
        ];
        let t2w = [
            y2 * mb * s2,
            -y2 * mb * c2,
            y2 * p * s12,
            yx * mb * s2 - yy * mb * c2 + y1 * p * s12,
        ];
        // ∂²φ/∂θ∂ω' from h C
        let t1o = [
            h * 2.0 * o1 * (yx * ma * c1 + yy * ma * s1 - y2 * p * c12),
            h * 2.0 * y1 * p * c12 * o2,
        ];
        let t2o = [
            h * 2.0 * y2 * p * c12 * o1,
            h * 2.0 * o2 * (yx * mb * c2 + yy * mb * s2 - y1 * p * c12),
        ];
        let o11 = h * 2.0 * (yx * ma * s1 - yy * ma * c1 - y2 * p * s12);
        let o22 = h * 2.0 * (yx * mb * s2 - yy * mb * c2 + y1 * p * s12);

        let mut hess = StepHessian::zeros();
        let mut set = |i: usize, j: usize, value: f64| {
            hess[(i, j)] = value;
            hess[(j, i)] = value;
        };
        set(THETA1_NEXT, THETA1_NEXT, h11);
        set(THETA2_NEXT, THETA2_NEXT, h22);
        set(THETA1_NEXT, THETA2_NEXT, h12);
        for j in 0..4 {
            let (o1j, o2j) = if j >= 2 {
                (t1o[j - 2], t2o[j - 2])
            } else {
                (0.0, 0.0)
            };
            set(THETA1_NEXT, VK1 + j, t1w[j] + o1j);
            set(THETA2_NEXT, VK1 + j, t2w[j] + o2j);
            set(THETA1_NEXT, VK + j, -t1w[j]);
            set(THETA2_NEXT, VK + j, -t2w[j]);
        }
        set(VK1 + 2, VK1 + 2, o11);
        set(VK1 + 3, VK1 + 3, o22);
        set(THETA1_NEXT, LAMBDA, h * y1 * a * s1);
        set(THETA1_NEXT, LAMBDA + 1, -h * y1 * a * c1);
        hess
    }

    fn hessian_pattern(&self) -> &'static [(usize, usize)] {
        hessian_pattern()
    }
}

/// The step residual in the form PROBLEM.md §2 writes it, `x_k + h f(x_{k+1}, u_k, λ_k) −
/// x_{k+1}` (units of the state), or `None` if M is singular. This is the residual that
/// solution files are judged by.
pub fn explicit_residual(
    params: &Params,
    actuation: Actuation,
    s: &StepPoint<'_>,
) -> Option<State> {
    let f = continuous_dynamics(params, actuation, s.x_next, s.u, s.lambda)?;
    Some(s.x + params.h * f - s.x_next)
}
