//! The contact conditions of every step, decided by the mode of the knot it arrives at
//! (PROBLEM.md §2): into stance, the foot pin `[c_x, c_y] = 0` of
//! [`crate::model::contact`]; into flight, `λ_k = 0`. Two rows per step, except the
//! Hermite–Simpson landing step (§9), whose only row is the foot's height.

use nalgebra::Vector2;

use crate::model::contact::{pin_jacobian, pin_residual, pin_weighted_hessian};
use crate::model::step::var;
use crate::model::{Mode, Params};
use crate::nlp::SparsityPattern;
use crate::ocp::StepKind;
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::Layout;

/// Jacobian columns of a pin row (step variables): c_x uses x_k, θ1_k, x_{k+1}, θ1_{k+1};
/// c_y uses y_{k+1}, θ1_{k+1}.
const PIN_X: [usize; 4] = [var::XK, var::XK + 2, var::XK1, var::THETA1_NEXT];
const PIN_Y: [usize; 2] = [var::XK1 + 1, var::THETA1_NEXT];

/// What a step's contact rows say.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rows {
    /// `λ_k = 0` (into flight).
    NoForce,
    /// The foot pin `[c_x, c_y] = 0`.
    Pin,
    /// `c_y = p_f,y(q_{k+1}) = 0` only: a Hermite–Simpson landing, where the foot lands
    /// wherever the flight takes it.
    Height,
}

impl Rows {
    fn count(self) -> usize {
        match self {
            Rows::Height => 1,
            _ => 2,
        }
    }
}

/// Contact conditions.
pub(crate) struct Contact {
    pub(crate) layout: Layout,
    pub(crate) params: Params,
    /// The rows of every step.
    steps: Vec<Rows>,
}

impl Contact {
    /// The contact conditions of the schedule `modes`; `landing_height_only` for the
    /// Hermite–Simpson landing step (PROBLEM.md §9), which constrains only the foot's height.
    pub(crate) fn new(
        layout: Layout,
        params: Params,
        modes: &[Mode],
        landing_height_only: bool,
    ) -> Self {
        let steps = (0..layout.steps())
            .map(|k| match StepKind::of(modes, k) {
                StepKind::Flight => Rows::NoForce,
                StepKind::Landing if landing_height_only => Rows::Height,
                _ => Rows::Pin,
            })
            .collect();
        Self {
            layout,
            params,
            steps,
        }
    }
}

impl ConstraintFamily for Contact {
    fn name(&self) -> &'static str {
        "contact"
    }
    fn num_rows(&self) -> usize {
        self.steps.iter().map(|r| r.count()).sum()
    }
    fn values(&self, w: &[f64], out: &mut [f64]) {
        let l = &self.layout;
        let mut r = 0;
        for (k, rows) in self.steps.iter().enumerate() {
            let v = match rows {
                Rows::NoForce => l.force(w, k),
                _ => pin_residual(&self.params, &l.state(w, k), &l.state(w, k + 1)),
            };
            match rows {
                Rows::Height => out[r] = v[1],
                _ => {
                    out[r] = v[0];
                    out[r + 1] = v[1];
                }
            }
            r += rows.count();
        }
    }
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        let l = &self.layout;
        let mut r = row0;
        for (k, rows) in self.steps.iter().enumerate() {
            match rows {
                Rows::Pin => {
                    for z in PIN_X {
                        pattern.push(r, l.step_var(k, z));
                    }
                    for z in PIN_Y {
                        pattern.push(r + 1, l.step_var(k, z));
                    }
                }
                Rows::Height => {
                    for z in PIN_Y {
                        pattern.push(r, l.step_var(k, z));
                    }
                }
                Rows::NoForce => {
                    pattern.push(r, l.lambda(k));
                    pattern.push(r + 1, l.lambda(k) + 1);
                }
            }
            r += rows.count();
        }
    }
    fn jacobian_values(&self, w: &[f64], out: &mut [f64]) {
        let l = &self.layout;
        let mut e = 0;
        for (k, rows) in self.steps.iter().enumerate() {
            if *rows == Rows::NoForce {
                out[e] = 1.0;
                out[e + 1] = 1.0;
                e += 2;
                continue;
            }
            let jac = pin_jacobian(&self.params, &l.state(w, k), &l.state(w, k + 1));
            if *rows == Rows::Pin {
                for z in PIN_X {
                    out[e] = jac[(0, z)];
                    e += 1;
                }
            }
            for z in PIN_Y {
                out[e] = jac[(1, z)];
                e += 1;
            }
        }
    }
    fn hessian_structure(&self, pattern: &mut SparsityPattern) {
        let l = &self.layout;
        for (k, rows) in self.steps.iter().enumerate() {
            let (t, t_next) = (l.x(k) + 2, l.x(k + 1) + 2);
            match rows {
                Rows::Pin => {
                    pattern.push(t, t);
                    pattern.push(t_next, t_next);
                }
                Rows::Height => {
                    pattern.push(t_next, t_next);
                }
                Rows::NoForce => {}
            }
        }
    }
    fn hessian_values(&self, w: &[f64], y: &[f64], out: &mut [f64]) {
        let l = &self.layout;
        let (mut r, mut e) = (0, 0);
        for (k, rows) in self.steps.iter().enumerate() {
            let (x, x_next) = (l.state(w, k), l.state(w, k + 1));
            match rows {
                Rows::Pin => {
                    let mu = Vector2::new(y[r], y[r + 1]);
                    let (h_k, h_next) = pin_weighted_hessian(&self.params, &x, &x_next, &mu);
                    out[e] = h_k;
                    out[e + 1] = h_next;
                    e += 2;
                }
                Rows::Height => {
                    let mu = Vector2::new(0.0, y[r]);
                    out[e] = pin_weighted_hessian(&self.params, &x, &x_next, &mu).1;
                    e += 1;
                }
                Rows::NoForce => {}
            }
            r += rows.count();
        }
    }
}
