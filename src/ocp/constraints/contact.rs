//! The contact conditions of every step, decided by the mode of the knot it arrives at
//! (PROBLEM.md §2): into stance, the foot pin `[c_x, c_y] = 0` of
//! [`crate::model::contact`]; into flight, `λ_k = 0`. Two rows per step either way.

use nalgebra::Vector2;

use crate::model::contact::{pin_jacobian, pin_residual, pin_weighted_hessian};
use crate::model::step::var;
use crate::model::{Mode, Params};
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::Layout;
use crate::solver::SparsityPattern;

/// Jacobian columns of a pin row (step variables): c_x uses x_k, θ1_k, x_{k+1}, θ1_{k+1};
/// c_y uses y_{k+1}, θ1_{k+1}.
const PIN_X: [usize; 4] = [var::XK, var::XK + 2, var::XK1, var::THETA1_NEXT];
const PIN_Y: [usize; 2] = [var::XK1 + 1, var::THETA1_NEXT];

/// Contact conditions.
pub(crate) struct Contact {
    pub(crate) layout: Layout,
    pub(crate) params: Params,
    /// Mode of every knot.
    pub(crate) modes: Vec<Mode>,
}

impl Contact {
    fn arrives_in_stance(&self, k: usize) -> bool {
        self.modes[k + 1] == Mode::Stance
    }
}

impl ConstraintFamily for Contact {
    fn name(&self) -> &'static str {
        "contact"
    }
    fn num_rows(&self) -> usize {
        2 * self.layout.steps()
    }
    fn values(&self, w: &[f64], out: &mut [f64]) {
        let l = &self.layout;
        for k in 0..l.steps() {
            let v = if self.arrives_in_stance(k) {
                pin_residual(&self.params, &l.state(w, k), &l.state(w, k + 1))
            } else {
                l.force(w, k)
            };
            out[2 * k] = v[0];
            out[2 * k + 1] = v[1];
        }
    }
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        let l = &self.layout;
        for k in 0..l.steps() {
            let (rx, ry) = (row0 + 2 * k, row0 + 2 * k + 1);
            if self.arrives_in_stance(k) {
                for z in PIN_X {
                    pattern.push(rx, l.step_var(k, z));
                }
                for z in PIN_Y {
                    pattern.push(ry, l.step_var(k, z));
                }
            } else {
                pattern.push(rx, l.lambda(k));
                pattern.push(ry, l.lambda(k) + 1);
            }
        }
    }
    fn jacobian_values(&self, w: &[f64], out: &mut [f64]) {
        let l = &self.layout;
        let mut e = 0;
        for k in 0..l.steps() {
            if self.arrives_in_stance(k) {
                let jac = pin_jacobian(&self.params, &l.state(w, k), &l.state(w, k + 1));
                for z in PIN_X {
                    out[e] = jac[(0, z)];
                    e += 1;
                }
                for z in PIN_Y {
                    out[e] = jac[(1, z)];
                    e += 1;
                }
            } else {
                out[e] = 1.0;
                out[e + 1] = 1.0;
                e += 2;
            }
        }
    }
    fn hessian_structure(&self, pattern: &mut SparsityPattern) {
        let l = &self.layout;
        for k in 0..l.steps() {
            if self.arrives_in_stance(k) {
                let (t, t_next) = (l.x(k) + 2, l.x(k + 1) + 2);
                pattern.push(t, t);
                pattern.push(t_next, t_next);
            }
        }
    }
    fn hessian_values(&self, w: &[f64], y: &[f64], out: &mut [f64]) {
        let l = &self.layout;
        let mut e = 0;
        for k in 0..l.steps() {
            if self.arrives_in_stance(k) {
                let mu = Vector2::new(y[2 * k], y[2 * k + 1]);
                let (h_k, h_next) =
                    pin_weighted_hessian(&self.params, &l.state(w, k), &l.state(w, k + 1), &mu);
                out[e] = h_k;
                out[e + 1] = h_next;
                e += 2;
            }
        }
    }
}
