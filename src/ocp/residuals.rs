//! The residuals of a trajectory against its task, in the form PROBLEM.md §2 and §4 write
//! the conditions (the dynamics as `x_k + h f(x_{k+1}, u_k, λ_k) − x_{k+1}`, not the
//! transcription's inverse-free form). This is how solution files are judged.

use crate::model::contact::pin_residual;
use crate::model::step::{StepPoint, explicit_residual};
use crate::model::{Control, Force, Mode, State, kinematics};
use crate::ocp::Task;

/// Largest absolute residual of each family of conditions (units of the condition: state
/// units for dynamics, initial and goal; m for contact and clearance; N or N·m for forces
/// and controls that must vanish or be non-negative).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Residuals {
    /// Dynamics of every step, ∞-norm of the §2 residual.
    pub dynamics: f64,
    /// Foot pin into stance (m) and λ = 0 into flight (N).
    pub contact: f64,
    /// `x_0 − x_init`.
    pub initial: f64,
    /// Goal components at the last knot.
    pub goal: f64,
    /// Controls of the pure-dynamics task (must be zero), N·m.
    pub controls: f64,
    /// Foot below the ground at a flight knot (only with the foot-clearance option), m.
    pub foot_clearance: f64,
    /// Negative λ_y into stance (only with the unilateral option), N.
    pub unilateral: f64,
    /// Excess `|λx| − μ λy` into stance (only with the friction option), N.
    pub friction: f64,
    /// Excess `|u_k,i| − τi,max` (only with the torque-limit option), N·m.
    pub torque_limit: f64,
    /// Distance of θ1 − θ2 outside `[lo, hi]` at knots 1 … N−1 (only with the knee-range
    /// option), rad.
    pub knee_range: f64,
    /// |τa| on steps into flight (only with the knee actuation, whose ankle cannot push in
    /// the air), N·m.
    pub ankle_in_flight: f64,
}

impl Residuals {
    /// The largest of all residuals.
    pub fn max(&self) -> f64 {
        [
            self.dynamics,
            self.contact,
            self.initial,
            self.goal,
            self.controls,
            self.foot_clearance,
            self.unilateral,
            self.friction,
            self.torque_limit,
            self.knee_range,
            self.ankle_in_flight,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }

    /// `(name, value)` of every family, for reports.
    pub fn named(&self) -> [(&'static str, f64); 11] {
        [
            ("dynamics", self.dynamics),
            ("contact", self.contact),
            ("initial", self.initial),
            ("goal", self.goal),
            ("controls", self.controls),
            ("foot_clearance", self.foot_clearance),
            ("unilateral", self.unilateral),
            ("friction", self.friction),
            ("torque_limit", self.torque_limit),
            ("knee_range", self.knee_range),
            ("ankle_in_flight", self.ankle_in_flight),
        ]
    }
}

/// Evaluates every condition of `task` on the trajectory (N states, N−1 controls and
/// forces; the caller checks the lengths). A singular mass matrix counts as an infinite
/// dynamics residual.
pub fn evaluate(task: &Task, x: &[State], u: &[Control], lambda: &[Force]) -> Residuals {
    let p = &task.params;
    let mut r = Residuals::default();
    for k in 0..x.len().saturating_sub(1) {
        let step = StepPoint {
            x: &x[k],
            x_next: &x[k + 1],
            u: &u[k],
            lambda: &lambda[k],
        };
        let d = explicit_residual(p, task.actuation, &step).map_or(f64::INFINITY, |v| v.amax());
        r.dynamics = r.dynamics.max(d);
        let c = match task.modes[k + 1] {
            Mode::Stance => pin_residual(p, &x[k], &x[k + 1]).amax(),
            Mode::Flight => lambda[k].amax(),
        };
        r.contact = r.contact.max(c);
        if task.zero_controls {
            r.controls = r.controls.max(u[k].amax());
        }
        let o = &task.options;
        let into_stance = task.modes[k + 1] == Mode::Stance;
        if o.unilateral && into_stance {
            r.unilateral = r.unilateral.max(-lambda[k][1]);
        }
        if let (Some(mu), true) = (o.friction, into_stance) {
            let excess = lambda[k][0].abs() - mu * lambda[k][1];
            r.friction = r.friction.max(excess);
        }
        if let Some(limit) = o.torque_limit {
            for i in 0..2 {
                r.torque_limit = r.torque_limit.max(u[k][i].abs() - limit[i]);
            }
        }
        if let (Some(i), false) = (task.actuation.ground_only_control(), into_stance) {
            r.ankle_in_flight = r.ankle_in_flight.max(u[k][i].abs());
        }
    }
    if let Some([lo, hi]) = task.options.knee_range {
        for xk in x.iter().skip(1) {
            let knee = xk[2] - xk[3];
            r.knee_range = r.knee_range.max(lo - knee).max(knee - hi);
        }
    }
    if let Some(x0) = x.first() {
        r.initial = (x0 - task.x_init).amax();
    }
    if let (Some(goal), Some(last)) = (&task.goal, x.last()) {
        r.goal = goal
            .components
            .iter()
            .map(|&i| (last[i] - goal.state[i]).abs())
            .fold(0.0, f64::max);
    }
    if task.options.foot_clearance {
        for (k, xk) in x.iter().enumerate() {
            if task.modes[k] == Mode::Flight {
                let q = xk.fixed_rows::<4>(0).into();
                r.foot_clearance = r.foot_clearance.max(-kinematics::foot(p, &q)[1]);
            }
        }
    }
    r
}
