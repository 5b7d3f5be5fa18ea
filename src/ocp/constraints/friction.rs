//! The friction cone (PROBLEM.md §6): two linear rows `λx + μ λy ≥ 0` and
//! `μ λy − λx ≥ 0`, i.e. `−μ λy ≤ λx ≤ μ λy` (N), on the contact force of every step into a
//! stance knot and, under Hermite–Simpson, on the pinned-foot forces λ_c (§9).

use crate::model::Mode;
use crate::nlp::SparsityPattern;
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::Layout;

/// Coulomb friction on a list of contact forces.
pub(crate) struct FrictionCone {
    /// Friction coefficient μ > 0.
    pub(crate) mu: f64,
    /// Global index of λx of every force (λy follows it).
    pub(crate) forces: Vec<usize>,
}

impl FrictionCone {
    /// The cone on the contact force of every step into a stance knot, plus the forces
    /// `more` (indices of their λx).
    pub(crate) fn new(layout: Layout, mu: f64, modes: &[Mode], more: Vec<usize>) -> Self {
        let mut forces: Vec<usize> = (0..layout.steps())
            .filter(|&k| modes[k + 1] == Mode::Stance)
            .map(|k| layout.lambda(k))
            .collect();
        forces.extend(more);
        Self { mu, forces }
    }
}

impl ConstraintFamily for FrictionCone {
    fn name(&self) -> &'static str {
        "friction"
    }
    fn num_rows(&self) -> usize {
        2 * self.forces.len()
    }
    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(0.0);
        upper.fill(f64::INFINITY);
    }
    fn values(&self, w: &[f64], out: &mut [f64]) {
        for (r, &l) in self.forces.iter().enumerate() {
            let (fx, fy) = (w[l], w[l + 1]);
            out[2 * r] = fx + self.mu * fy;
            out[2 * r + 1] = self.mu * fy - fx;
        }
    }
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        for (r, &l) in self.forces.iter().enumerate() {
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
