//! A rollout over a mode schedule.

use crate::model::step::{ImplicitEuler, StepPoint, explicit_residual};
use crate::model::{Actuation, Control, Force, Mode, Params, State, kinematics};
use crate::sim::{SimError, simulate_step};

/// Newton settings of the simulator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Residual tolerance of each step's implicit equations (∞-norm). PROBLEM.md §3: 1e-12.
    pub tol: f64,
    /// Newton iteration limit per step.
    pub max_iter: usize,
    /// Largest foot height (m) accepted at knot 0 when it is in stance.
    pub ground_tol: f64,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            tol: 1e-12,
            max_iter: 50,
            ground_tol: 1e-9,
        }
    }
}

/// A simulated trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Rollout {
    /// Mode of every knot (N).
    pub modes: Vec<Mode>,
    /// State at every knot (N), `x[0]` the initial state.
    pub x: Vec<State>,
    /// Controls that acted on every step (N−1), N·m: the given ones, except that a
    /// ground-only control (the knee actuation's ankle torque τa) is zero on a step into
    /// flight ([`Actuation::effective_control`]).
    pub u: Vec<Control>,
    /// Contact force of every step (N−1), N.
    pub lambda: Vec<Force>,
    /// Newton iterations summed over the steps.
    pub newton_iterations: usize,
    /// Largest final Newton residual over the steps (inverse-free form and contact).
    pub max_newton_residual: f64,
    /// Largest ∞-norm over the steps of the §2 residual `x_k + h f(x_{k+1}, u_k, λ_k) −
    /// x_{k+1}`.
    pub max_step_residual: f64,
}

fn check_finite(what: impl Fn() -> String, values: &[f64]) -> Result<(), SimError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SimError::NonFinite { what: what() })
    }
}

/// Rolls out `x_init` over the mode schedule `modes` (N knots) with controls `u` (N−1
/// steps), PROBLEM.md §3. Knot 0 must be in stance with its foot on the ground. With the
/// knee actuation the ankle torque τa of a step into flight is taken as zero whatever `u`
/// says (PROBLEM.md §6: the ankle has nothing to push on); [`Rollout::u`] holds what acted.
pub fn simulate(
    params: &Params,
    actuation: Actuation,
    x_init: &State,
    modes: &[Mode],
    u: &[Control],
    options: &SimOptions,
) -> Result<Rollout, SimError> {
    params.validate()?;
    if options.tol.is_nan() || options.tol <= 0.0 {
        return Err(SimError::InvalidOption {
            name: "tol",
            value: options.tol,
            reason: "must be positive",
        });
    }
    if modes.len() < 2 {
        return Err(SimError::Schedule(format!(
            "need at least 2 knots, got {}",
            modes.len()
        )));
    }
    if u.len() + 1 != modes.len() {
        return Err(SimError::Schedule(format!(
            "{} knots need {} control rows, got {}",
            modes.len(),
            modes.len() - 1,
            u.len()
        )));
    }
    if modes[0] != Mode::Stance {
        return Err(SimError::Schedule(
            "knot 0 must be in stance (PROBLEM.md §2)".into(),
        ));
    }
    check_finite(|| "x_init".into(), x_init.as_slice())?;
    for (k, uk) in u.iter().enumerate() {
        check_finite(|| format!("u[{k}]"), uk.as_slice())?;
    }
    let q0 = x_init.fixed_rows::<4>(0).into();
    let height = kinematics::foot(params, &q0)[1];
    if height.abs() > options.ground_tol {
        return Err(SimError::FootNotOnGround { height });
    }

    let scheme = ImplicitEuler::new(params, actuation);
    let n = modes.len();
    let mut rollout = Rollout {
        modes: modes.to_vec(),
        x: Vec::with_capacity(n),
        u: Vec::with_capacity(n - 1),
        lambda: Vec::with_capacity(n - 1),
        newton_iterations: 0,
        max_newton_residual: 0.0,
        max_step_residual: 0.0,
    };
    rollout.x.push(*x_init);
    let mut lambda_guess = Force::zeros();
    for (k, requested) in u.iter().enumerate() {
        let xk = rollout.x[k];
        let uk = &actuation.effective_control(requested, modes[k + 1]);
        let out = simulate_step(
            params,
            &scheme,
            k,
            &xk,
            uk,
            modes[k + 1],
            (xk, lambda_guess),
            options.tol,
            options.max_iter,
        )?;
        check_finite(|| format!("x[{}]", k + 1), out.x_next.as_slice())?;
        let point = StepPoint {
            x: &xk,
            x_next: &out.x_next,
            u: uk,
            lambda: &out.lambda,
        };
        let step_residual = explicit_residual(params, actuation, &point)
            .map(|r| r.amax())
            .unwrap_or(f64::INFINITY);
        rollout.newton_iterations += out.iterations;
        rollout.max_newton_residual = rollout.max_newton_residual.max(out.residual);
        rollout.max_step_residual = rollout.max_step_residual.max(step_residual);
        lambda_guess = out.lambda;
        rollout.x.push(out.x_next);
        rollout.lambda.push(out.lambda);
        rollout.u.push(*uk);
    }
    Ok(rollout)
}
