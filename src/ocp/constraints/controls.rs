//! `u_k = 0` for every step (the pure-dynamics task).

use crate::nlp::SparsityPattern;
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::Layout;

/// Zero controls.
pub(crate) struct ZeroControls {
    pub(crate) layout: Layout,
}

impl ConstraintFamily for ZeroControls {
    fn name(&self) -> &'static str {
        "zero_controls"
    }
    fn num_rows(&self) -> usize {
        2 * self.layout.steps()
    }
    fn values(&self, w: &[f64], out: &mut [f64]) {
        for k in 0..self.layout.steps() {
            out[2 * k] = w[self.layout.u(k)];
            out[2 * k + 1] = w[self.layout.u(k) + 1];
        }
    }
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        for k in 0..self.layout.steps() {
            pattern.push(row0 + 2 * k, self.layout.u(k));
            pattern.push(row0 + 2 * k + 1, self.layout.u(k) + 1);
        }
    }
    fn jacobian_values(&self, _w: &[f64], out: &mut [f64]) {
        out.fill(1.0);
    }
}
