//! The residuals of a trajectory against its task, in the form PROBLEM.md §2, §4 and §9
//! write the conditions (implicit Euler as `x_k + h f(x_{k+1}, u_k, λ_k) − x_{k+1}`, not the
//! transcription's inverse-free form; Hermite–Simpson with `f` through M⁻¹, not with the
//! transcription's acceleration variables). This is how solution files are judged.

use crate::model::contact::pin_residual;
use crate::model::dynamics::{
    continuous_dynamics, foot_velocity as foot_velocity_of, impulse_response, pinned_dynamics,
};
use crate::model::step::{StepPoint, explicit_residual};
use crate::model::{Force, Mode, State, kinematics};
use crate::ocp::{Scheme, StepKind, Task, Trajectory};

/// Largest absolute residual of each family of conditions (units of the condition: state
/// units for dynamics, initial and goal; m for contact and clearance; N or N·m for forces
/// and controls that must vanish or be non-negative).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Residuals {
    /// Dynamics of every step, ∞-norm of the §2 residual (of the §9 collocation defects
    /// under Hermite–Simpson).
    pub dynamics: f64,
    /// Foot pin into stance (m), λ = 0 into flight (N) and, under Hermite–Simpson, the
    /// foot's velocity at stance knots (m/s).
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
/// forces, and under Hermite–Simpson N−1 collocation states and corrections; the caller
/// checks the lengths). A singular mass matrix counts as an infinite dynamics residual.
pub fn evaluate(task: &Task, traj: &Trajectory) -> Residuals {
    let p = &task.params;
    let (x, u, lambda) = (&traj.x, &traj.u, &traj.lambda);
    let mut r = Residuals::default();
    let o = &task.options;
    for k in 0..x.len().saturating_sub(1) {
        let kind = task.step_kind(k);
        match task.scheme {
            Scheme::ImplicitEuler => {
                let step = StepPoint {
                    x: &x[k],
                    x_next: &x[k + 1],
                    u: &u[k],
                    lambda: &lambda[k],
                };
                let d =
                    explicit_residual(p, task.actuation, &step).map_or(f64::INFINITY, |v| v.amax());
                r.dynamics = r.dynamics.max(d);
            }
            Scheme::HermiteSimpson => {
                let step = hermite_simpson_step(task, traj, k);
                r.dynamics = r.dynamics.max(step.dynamics);
                r.contact = r.contact.max(step.foot_velocity);
                if o.unilateral {
                    for l in &step.pinned_forces {
                        r.unilateral = r.unilateral.max(-l[1]);
                    }
                }
                if let Some(mu) = o.friction {
                    for l in &step.pinned_forces {
                        r.friction = r.friction.max(l[0].abs() - mu * l[1]);
                    }
                }
            }
        }
        let c = match (kind, task.scheme) {
            (StepKind::Flight, _) => lambda[k].amax(),
            (StepKind::Landing, Scheme::HermiteSimpson) => {
                pin_residual(p, &x[k], &x[k + 1])[1].abs()
            }
            _ => pin_residual(p, &x[k], &x[k + 1]).amax(),
        };
        r.contact = r.contact.max(c);
        if task.zero_controls {
            r.controls = r.controls.max(u[k].amax());
        }
        let into_stance = kind.into_stance();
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
        if let (Some(i), true) = (task.actuation.ground_only_control(), task.flown(k)) {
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

/// The conditions of one Hermite–Simpson step (PROBLEM.md §9) in their §9 form.
struct HermiteSimpsonStep {
    /// Largest |z defect|, |Simpson defect| (state units) and, on a step without a
    /// correction, |ν| (N·s).
    dynamics: f64,
    /// |J_f(q_{k+1}) v_{k+1}| on a step into stance, m/s.
    foot_velocity: f64,
    /// The pinned-foot contact force λ_c at x_k, z_k and x_{k+1} of a stance step (not a
    /// landing), N.
    pinned_forces: Vec<Force>,
}

/// Evaluates step k of a Hermite–Simpson trajectory: ṽ_{k+1} is recovered from v_{k+1} and
/// the step's correction (ν_k in stance, the impulse h λ_k at a landing).
fn hermite_simpson_step(task: &Task, traj: &Trajectory, k: usize) -> HermiteSimpsonStep {
    let p = &task.params;
    let h = p.h;
    let kind = task.step_kind(k);
    let bad = HermiteSimpsonStep {
        dynamics: f64::INFINITY,
        foot_velocity: f64::INFINITY,
        pinned_forces: Vec::new(),
    };
    let (Some(z), Some(nu)) = (traj.x_mid.get(k), traj.nu.get(k)) else {
        return bad;
    };
    let (xk, x1, uk) = (&traj.x[k], &traj.x[k + 1], &traj.u[k]);
    let inner = if kind == StepKind::Stance {
        traj.lambda[k]
    } else {
        Force::zeros()
    };
    let impulse = match kind {
        StepKind::Flight => Force::zeros(),
        StepKind::Stance => *nu,
        StepKind::Landing => h * traj.lambda[k],
    };
    let Some(jump) = impulse_response(p, x1, &impulse) else {
        return bad;
    };
    let mut x_tilde = *x1;
    for i in 0..4 {
        x_tilde[4 + i] -= jump[i];
    }
    let f = |x: &State| continuous_dynamics(p, task.actuation, x, uk, &inner);
    let (Some(f0), Some(fm), Some(f1)) = (f(xk), f(z), f(&x_tilde)) else {
        return bad;
    };
    let z_defect = z - 0.5 * (xk + x_tilde) - (h / 8.0) * (f0 - f1);
    let simpson = xk + (h / 6.0) * (f0 + 4.0 * fm + f1) - x_tilde;
    let mut dynamics = z_defect.amax().max(simpson.amax());
    let foot_velocity = if kind.into_stance() {
        foot_velocity_of(p, x1).amax()
    } else {
        0.0
    };
    if kind != StepKind::Stance {
        dynamics = dynamics.max(nu.amax());
    }
    let mut pinned_forces = Vec::new();
    if kind == StepKind::Stance {
        for point in [xk, z, x1] {
            match pinned_dynamics(p, task.actuation, point, uk, &nalgebra::Vector2::zeros()) {
                Some((_, l)) => pinned_forces.push(l),
                None => return bad,
            }
        }
    }
    HermiteSimpsonStep {
        dynamics,
        foot_velocity,
        pinned_forces,
    }
}
