//! The goal at the last knot: `x_{N−1}[i] = goal[i]` for the goal's components.

use crate::nlp::SparsityPattern;
use crate::ocp::Goal;
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::Layout;

/// The terminal condition.
pub(crate) struct GoalState {
    pub(crate) layout: Layout,
    pub(crate) goal: Goal,
}

impl ConstraintFamily for GoalState {
    fn name(&self) -> &'static str {
        "goal"
    }
    fn num_rows(&self) -> usize {
        self.goal.components.len()
    }
    fn values(&self, w: &[f64], out: &mut [f64]) {
        let last = self.layout.x(self.layout.knots - 1);
        for (r, &i) in self.goal.components.iter().enumerate() {
            out[r] = w[last + i] - self.goal.state[i];
        }
    }
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        let last = self.layout.x(self.layout.knots - 1);
        for (r, &i) in self.goal.components.iter().enumerate() {
            pattern.push(row0 + r, last + i);
        }
    }
    fn jacobian_values(&self, _w: &[f64], out: &mut [f64]) {
        out.fill(1.0);
    }
}
