//! The knee range (PROBLEM.md §6): `lo ≤ θ1_k − θ2_k ≤ hi` (rad) at every knot but knot 0
//! (knot 0 is fixed by x_init).

use crate::nlp::SparsityPattern;
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::Layout;

/// Joint limits of the knee angle θ1 − θ2.
pub(crate) struct KneeRange {
    pub(crate) layout: Layout,
    /// `[lo, hi]`, rad.
    pub(crate) range: [f64; 2],
}

impl ConstraintFamily for KneeRange {
    fn name(&self) -> &'static str {
        "knee_range"
    }
    fn num_rows(&self) -> usize {
        self.layout.knots - 1
    }
    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(self.range[0]);
        upper.fill(self.range[1]);
    }
    fn values(&self, w: &[f64], out: &mut [f64]) {
        for (r, value) in out.iter_mut().enumerate() {
            let x = self.layout.x(r + 1);
            *value = w[x + 2] - w[x + 3];
        }
    }
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        for r in 0..self.num_rows() {
            let x = self.layout.x(r + 1);
            pattern.push(row0 + r, x + 2);
            pattern.push(row0 + r, x + 3);
        }
    }
    fn jacobian_values(&self, _w: &[f64], out: &mut [f64]) {
        for pair in out.chunks_exact_mut(2) {
            pair.copy_from_slice(&[1.0, -1.0]);
        }
    }
}
