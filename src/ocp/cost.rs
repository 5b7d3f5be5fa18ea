//! The objective of PROBLEM.md §4:
//! `Σ_{k<N−1} [½ (x_k − r_k)ᵀ Q (x_k − r_k) + ½ u_kᵀ R u_k] + ½ (x_{N−1} − r_{N−1})ᵀ Q_N (x_{N−1} − r_{N−1})`.

use crate::model::{Control, State};
use crate::nlp::SparsityPattern;
use crate::ocp::Task;
use crate::ocp::layout::Layout;

/// The objective evaluated on a trajectory given as rows (states N, controls N−1).
pub fn trajectory_cost(task: &Task, x: &[State], u: &[Control]) -> f64 {
    let w = &task.weights;
    let n = x.len();
    let mut cost = 0.0;
    for (k, xk) in x.iter().enumerate() {
        let q = if k + 1 == n { &w.qn } else { &w.q };
        let d = xk - task.reference[k];
        cost += 0.5 * (0..8).map(|i| q[i] * d[i] * d[i]).sum::<f64>();
    }
    for uk in u {
        cost += 0.5 * (w.r[0] * uk[0] * uk[0] + w.r[1] * uk[1] * uk[1]);
    }
    cost
}

/// The quadratic tracking objective on the NLP's decision vector.
#[derive(Debug, Clone)]
pub(crate) struct TrackingCost {
    layout: Layout,
}

impl TrackingCost {
    pub(crate) fn new(layout: Layout) -> Self {
        Self { layout }
    }

    fn state_weights<'a>(&self, task: &'a Task, k: usize) -> &'a [f64; 8] {
        if k + 1 == self.layout.knots {
            &task.weights.qn
        } else {
            &task.weights.q
        }
    }

    pub(crate) fn value(&self, task: &Task, w: &[f64]) -> f64 {
        let l = &self.layout;
        let mut cost = 0.0;
        for k in 0..l.knots {
            let q = self.state_weights(task, k);
            let r = &task.reference[k];
            let x = &w[l.x(k)..l.x(k) + 8];
            cost += 0.5 * (0..8).map(|i| q[i] * (x[i] - r[i]).powi(2)).sum::<f64>();
        }
        for k in 0..l.steps() {
            let u = &w[l.u(k)..l.u(k) + 2];
            cost += 0.5 * (task.weights.r[0] * u[0] * u[0] + task.weights.r[1] * u[1] * u[1]);
        }
        cost
    }

    pub(crate) fn gradient(&self, task: &Task, w: &[f64], grad: &mut [f64]) {
        let l = &self.layout;
        grad.fill(0.0);
        for k in 0..l.knots {
            let q = self.state_weights(task, k);
            let r = &task.reference[k];
            for i in 0..8 {
                grad[l.x(k) + i] = q[i] * (w[l.x(k) + i] - r[i]);
            }
        }
        for k in 0..l.steps() {
            for j in 0..2 {
                grad[l.u(k) + j] = task.weights.r[j] * w[l.u(k) + j];
            }
        }
    }

    /// Diagonal entries for every state and control variable, in a fixed order.
    pub(crate) fn hessian_structure(&self, pattern: &mut SparsityPattern) {
        let l = &self.layout;
        for k in 0..l.knots {
            for i in 0..8 {
                pattern.push(l.x(k) + i, l.x(k) + i);
            }
            if k < l.steps() {
                for j in 0..2 {
                    pattern.push(l.u(k) + j, l.u(k) + j);
                }
            }
        }
    }

    pub(crate) fn hessian_values(&self, task: &Task, factor: f64, out: &mut [f64]) {
        let l = &self.layout;
        let mut e = 0;
        for k in 0..l.knots {
            let q = self.state_weights(task, k);
            for qi in q {
                out[e] = factor * qi;
                e += 1;
            }
            if k < l.steps() {
                for rj in &task.weights.r {
                    out[e] = factor * rj;
                    e += 1;
                }
            }
        }
    }
}
