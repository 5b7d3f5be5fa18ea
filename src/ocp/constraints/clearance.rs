//! Foot clearance (PROBLEM.md §6): `p_f,y(q_k) = y_k − ½l1 cos θ1_k ≥ 0` at every flight knot.

use crate::model::Mode;
use crate::nlp::SparsityPattern;
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::Layout;

/// The foot stays above the ground in flight.
pub(crate) struct FootClearance {
    pub(crate) layout: Layout,
    /// ½ l1, m.
    pub(crate) half_l1: f64,
    /// The flight knots.
    pub(crate) knots: Vec<usize>,
}

impl FootClearance {
    pub(crate) fn new(layout: Layout, l1: f64, modes: &[Mode]) -> Self {
        let knots = (0..modes.len())
            .filter(|&k| modes[k] == Mode::Flight)
            .collect();
        Self {
            layout,
            half_l1: 0.5 * l1,
            knots,
        }
    }
}

impl ConstraintFamily for FootClearance {
    fn name(&self) -> &'static str {
        "foot_clearance"
    }
    fn num_rows(&self) -> usize {
        self.knots.len()
    }
    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(0.0);
        upper.fill(f64::INFINITY);
    }
    fn values(&self, w: &[f64], out: &mut [f64]) {
        for (r, &k) in self.knots.iter().enumerate() {
            let x = self.layout.x(k);
            out[r] = w[x + 1] - self.half_l1 * w[x + 2].cos();
        }
    }
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        for (r, &k) in self.knots.iter().enumerate() {
            let x = self.layout.x(k);
            pattern.push(row0 + r, x + 1);
            pattern.push(row0 + r, x + 2);
        }
    }
    fn jacobian_values(&self, w: &[f64], out: &mut [f64]) {
        for (r, &k) in self.knots.iter().enumerate() {
            let x = self.layout.x(k);
            out[2 * r] = 1.0;
            out[2 * r + 1] = self.half_l1 * w[x + 2].sin();
        }
    }
    fn hessian_structure(&self, pattern: &mut SparsityPattern) {
        for &k in &self.knots {
            let t = self.layout.x(k) + 2;
            pattern.push(t, t);
        }
    }
    fn hessian_values(&self, w: &[f64], y: &[f64], out: &mut [f64]) {
        for (r, &k) in self.knots.iter().enumerate() {
            out[r] = y[r] * self.half_l1 * w[self.layout.x(k) + 2].cos();
        }
    }
}
