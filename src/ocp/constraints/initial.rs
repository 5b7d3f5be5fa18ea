//! `x_0 = x_init` (8 linear rows).

use crate::model::State;
use crate::nlp::SparsityPattern;
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::Layout;

/// The initial-state condition.
pub(crate) struct InitialState {
    pub(crate) layout: Layout,
    pub(crate) x_init: State,
}

impl ConstraintFamily for InitialState {
    fn name(&self) -> &'static str {
        "initial"
    }
    fn num_rows(&self) -> usize {
        8
    }
    fn values(&self, w: &[f64], out: &mut [f64]) {
        let x0 = self.layout.x(0);
        for i in 0..8 {
            out[i] = w[x0 + i] - self.x_init[i];
        }
    }
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        for i in 0..8 {
            pattern.push(row0 + i, self.layout.x(0) + i);
        }
    }
    fn jacobian_values(&self, _w: &[f64], out: &mut [f64]) {
        out.fill(1.0);
    }
}
