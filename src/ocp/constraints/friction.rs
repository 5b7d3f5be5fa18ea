//! The friction cone (PROBLEM.md §6): on every step into a stance knot, two linear rows
//! `λx + μ λy ≥ 0` and `μ λy − λx ≥ 0`, i.e. `−μ λy ≤ λx ≤ μ λy` (N).

use crate::model::Mode;
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::Layout;
use crate::solver::SparsityPattern;

/// Coulomb friction on the contact force of the steps into stance.
pub(crate) struct FrictionCone {
    pub(crate) layout: Layout,
    /// Friction coefficient μ > 0.
    pub(crate) mu: f64,
    /// The steps into a stance knot.
    pub(crate) steps: Vec<usize>,
}

impl FrictionCone {
    pub(crate) fn new(layout: Layout, mu: f64, modes: &[Mode]) -> Self {
        let steps = (0..layout.steps())
            .filter(|&k| modes[k + 1] == Mode::Stance)
            .collect();
        Self { layout, mu, steps }
    }
}

impl ConstraintFamily for FrictionCone {
    fn name(&self) -> &'static str {
        "friction"
    }
    fn num_rows(&self) -> usize {
        2 * self.steps.len()
    }
    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(0.0);
        upper.fill(f64::INFINITY);
    }
    fn values(&self, w: &[f64], out: &mut [f64]) {
        for (r, &k) in self.steps.iter().enumerate() {
            let f = self.layout.force(w, k);
            out[2 * r] = f[0] + self.mu * f[1];
            out[2 * r + 1] = self.mu * f[1] - f[0];
        }
    }
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        for (r, &k) in self.steps.iter().enumerate() {
            let l = self.layout.lambda(k);
            for row in [row0 + 2 * r, row0 + 2 * r + 1] {
                pattern.push(row, l);
                pattern.push(row, l + 1);
            }
        }
    }
    fn jacobian_values(&self, _w: &[f64], out: &mut [f64]) {
        for row in out.chunks_exact_mut(4) {
            row.copy_from_slice(&[1.0, self.mu, -1.0, self.mu]);
        }
    }
}
