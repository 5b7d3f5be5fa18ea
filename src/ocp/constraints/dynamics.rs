//! The implicit-Euler dynamics of every step (8 rows per step), PROBLEM.md §2, in the
//! inverse-free form of [`crate::model::step`].

use crate::model::step::{ImplicitEuler, StepPoint, Transcription};
use crate::nlp::SparsityPattern;
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::{Layout, lower};

/// The dynamics defects.
pub(crate) struct Dynamics {
    pub(crate) layout: Layout,
    pub(crate) scheme: ImplicitEuler,
    /// Step-local Jacobian positions (row, z).
    pub(crate) jacobian_pattern: Vec<(usize, usize)>,
}

impl Dynamics {
    fn with_step<R>(&self, w: &[f64], k: usize, f: impl FnOnce(&StepPoint<'_>) -> R) -> R {
        let l = &self.layout;
        let (x, x_next, u, lambda) = (
            l.state(w, k),
            l.state(w, k + 1),
            l.control(w, k),
            l.force(w, k),
        );
        f(&StepPoint {
            x: &x,
            x_next: &x_next,
            u: &u,
            lambda: &lambda,
        })
    }
}

impl ConstraintFamily for Dynamics {
    fn name(&self) -> &'static str {
        "dynamics"
    }
    fn num_rows(&self) -> usize {
        8 * self.layout.steps()
    }
    fn values(&self, w: &[f64], out: &mut [f64]) {
        for k in 0..self.layout.steps() {
            let r = self.with_step(w, k, |s| self.scheme.residual(s));
            out[8 * k..8 * k + 8].copy_from_slice(r.as_slice());
        }
    }
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        for k in 0..self.layout.steps() {
            for &(i, z) in &self.jacobian_pattern {
                pattern.push(row0 + 8 * k + i, self.layout.step_var(k, z));
            }
        }
    }
    fn jacobian_values(&self, w: &[f64], out: &mut [f64]) {
        let per_step = self.jacobian_pattern.len();
        for k in 0..self.layout.steps() {
            let jac = self.with_step(w, k, |s| self.scheme.jacobian(s));
            let block = &mut out[per_step * k..per_step * (k + 1)];
            for (value, &(i, z)) in block.iter_mut().zip(&self.jacobian_pattern) {
                *value = jac[(i, z)];
            }
        }
    }
    fn hessian_structure(&self, pattern: &mut SparsityPattern) {
        for k in 0..self.layout.steps() {
            for &(a, b) in self.scheme.hessian_pattern() {
                let (r, c) = lower(self.layout.step_var(k, a), self.layout.step_var(k, b));
                pattern.push(r, c);
            }
        }
    }
    fn hessian_values(&self, w: &[f64], y: &[f64], out: &mut [f64]) {
        let entries = self.scheme.hessian_pattern();
        for k in 0..self.layout.steps() {
            let yk = crate::model::State::from_column_slice(&y[8 * k..8 * k + 8]);
            let hess = self.with_step(w, k, |s| self.scheme.weighted_hessian(s, &yk));
            let block = &mut out[entries.len() * k..entries.len() * (k + 1)];
            for (value, &(a, b)) in block.iter_mut().zip(entries) {
                *value = hess[(a, b)];
            }
        }
    }
}
