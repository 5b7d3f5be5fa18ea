//! One implicit step solved by Newton's method.

use nalgebra::{SMatrix, SVector, Vector4};

use crate::model::contact::{pin_jacobian, pin_residual};
use crate::model::dynamics::{Trig, mass_matrix};
use crate::model::step::{ImplicitEuler, StepPoint, Transcription, var};
use crate::model::{Control, Force, Mode, Params, State};
use crate::sim::SimError;

/// The result of one simulated step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome {
    /// State at the end of the step.
    pub x_next: State,
    /// Contact force of the step, N (zero into flight).
    pub lambda: Force,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Final ∞-norm of the step equations: the dynamics in both the inverse-free and the
    /// §2 form (`M⁻¹`-scaled), and the contact conditions.
    pub residual: f64,
}

/// Solves one step from `x` with controls `u` into a knot of mode `arrival`.
///
/// `guess` is the starting point of Newton's method for `(x_{k+1}, λ_k)`; `tol` the
/// residual tolerance (∞-norm of the implicit equations) and `max_iter` the iteration limit.
/// Plain Newton with a backtracking line search on the residual norm.
#[allow(clippy::too_many_arguments)]
pub fn simulate_step(
    params: &Params,
    scheme: &ImplicitEuler,
    step: usize,
    x: &State,
    u: &Control,
    arrival: Mode,
    guess: (State, Force),
    tol: f64,
    max_iter: usize,
) -> Result<StepOutcome, SimError> {
    let stance = arrival == Mode::Stance;
    let guess = if stance {
        guess
    } else {
        (guess.0, Force::zeros())
    };
    newton(params, scheme, step, x, u, stance, guess, tol, max_iter)
}

/// Unknowns `[x_{k+1} (8); λ_k (2)]`; into flight the last two equations are `λ_k = 0`.
type Unknowns = SVector<f64, 10>;

/// The ∞-norm by which a step is judged: the §2 form of the dynamics residual
/// (`[r_q; M⁻¹ r_v]`) and the contact residual.
fn judged_norm(scheme: &ImplicitEuler, x_next: &State, f: &Unknowns) -> f64 {
    let t = Trig::new(x_next[2], x_next[3]);
    let r_v = Vector4::new(f[4], f[5], f[6], f[7]);
    let explicit_v = mass_matrix(&scheme.coefficients, &t)
        .cholesky()
        .map_or(f64::INFINITY, |c| c.solve(&r_v).amax());
    f.amax().max(explicit_v)
}

/// Residual and Jacobian of the step equations in the unknowns `[x_{k+1}; λ_k]`.
fn equations(
    params: &Params,
    scheme: &ImplicitEuler,
    x: &State,
    u: &Control,
    x_next: &State,
    lambda: &Force,
    stance: bool,
) -> (Unknowns, SMatrix<f64, 10, 10>) {
    let point = StepPoint {
        x,
        x_next,
        u,
        lambda,
    };
    let r = scheme.residual(&point);
    let jac = scheme.jacobian(&point);
    let mut f = Unknowns::zeros();
    let mut df = SMatrix::<f64, 10, 10>::zeros();
    for i in 0..8 {
        f[i] = r[i];
        for j in 0..8 {
            df[(i, j)] = jac[(i, var::XK1 + j)];
        }
        df[(i, 8)] = jac[(i, var::LAMBDA)];
        df[(i, 9)] = jac[(i, var::LAMBDA + 1)];
    }
    if stance {
        let c = pin_residual(params, x, x_next);
        let cj = pin_jacobian(params, x, x_next);
        for i in 0..2 {
            f[8 + i] = c[i];
            for j in 0..8 {
                df[(8 + i, j)] = cj[(i, var::XK1 + j)];
            }
        }
    } else {
        f[8] = lambda[0];
        f[9] = lambda[1];
        df[(8, 8)] = 1.0;
        df[(9, 9)] = 1.0;
    }
    (f, df)
}

#[allow(clippy::too_many_arguments)]
fn newton(
    params: &Params,
    scheme: &ImplicitEuler,
    step: usize,
    x: &State,
    u: &Control,
    stance: bool,
    guess: (State, Force),
    tol: f64,
    max_iter: usize,
) -> Result<StepOutcome, SimError> {
    let (mut x_next, mut lambda) = guess;
    let (mut f, mut df) = equations(params, scheme, x, u, &x_next, &lambda, stance);
    let mut norm = judged_norm(scheme, &x_next, &f);
    let mut iterations = 0;
    let failed = |residual: f64, iterations: usize| SimError::NewtonFailed {
        step,
        residual,
        iterations,
    };
    while norm.is_nan() || norm > tol {
        if iterations >= max_iter || !norm.is_finite() {
            return Err(failed(norm, iterations));
        }
        iterations += 1;
        let delta = df.lu().solve(&f).ok_or(failed(norm, iterations))?;
        let mut alpha = 1.0;
        loop {
            let mut trial_x = x_next;
            let mut trial_l = lambda;
            for j in 0..8 {
                trial_x[j] -= alpha * delta[j];
            }
            trial_l[0] -= alpha * delta[8];
            trial_l[1] -= alpha * delta[9];
            let (tf, tdf) = equations(params, scheme, x, u, &trial_x, &trial_l, stance);
            let trial_norm = judged_norm(scheme, &trial_x, &tf);
            // Accept any decrease; near the solution the full step is taken (quadratic
            // convergence), far from it the step is halved until the residual drops.
            if trial_norm < norm || alpha < 1e-4 {
                x_next = trial_x;
                lambda = trial_l;
                f = tf;
                df = tdf;
                norm = trial_norm;
                break;
            }
            alpha *= 0.5;
        }
    }
    Ok(StepOutcome {
        x_next,
        lambda,
        iterations,
        residual: norm,
    })
}
