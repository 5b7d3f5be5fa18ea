//! The time-stage structure of the transcription ([`StageStructure`]): which knot every
//! variable and every constraint row belongs to, for the stage-structured KKT solver
//! (the solver's block-tridiagonal KKT factorization).
//!
//! Stage k is knot k (`0 ≤ k < N`). The variables of step k — the state x_k, the controls
//! u_k, the contact force λ_k and the transcription's extras e_k (Hermite–Simpson's
//! collocation state, accelerations, velocity correction and pinned-foot points) — are in
//! stage k; the final state x_{N−1} is in stage N − 1 ([`Layout`] keeps each step's
//! variables contiguous, so the stage of variable j is `j / stride`).
//!
//! A constraint row is in the earliest stage among the variables it involves (from the
//! Jacobian structure): a row of step k that links knot k to knot k + 1 (dynamics,
//! collocation) is in stage k, a boundary row on the first or last knot (initial state,
//! goal) in that knot's stage, and a row of step k that involves only knot k + 1 in stage
//! k + 1. Every Jacobian entry of the transcription then couples a row to its own stage or
//! the next, and every Hessian entry lies within one step: the KKT matrix is block
//! tridiagonal over the stages. A row without any Jacobian entry (none exists today)
//! would take the stage of the row before it.

use crate::nlp::{SparsityPattern, StageStructure};
use crate::ocp::layout::Layout;

/// The stage structure of a problem with decision-vector layout `layout`, `num_constraints`
/// rows and constraint Jacobian structure `jacobian` (entries with row `≥ num_constraints`
/// or column outside the layout are ignored).
pub(crate) fn stage_structure(
    layout: &Layout,
    num_constraints: usize,
    jacobian: &SparsityPattern,
) -> StageStructure {
    let n = layout.num_variables();
    let last = layout.knots.saturating_sub(1);
    let variable_stage: Vec<usize> = (0..n)
        .map(|j| (j / layout.stride.max(1)).min(last))
        .collect();
    let mut earliest = vec![usize::MAX; num_constraints];
    for (&i, &j) in jacobian.rows.iter().zip(&jacobian.cols) {
        if let (Some(e), Some(&s)) = (earliest.get_mut(i), variable_stage.get(j)) {
            *e = (*e).min(s);
        }
    }
    let mut previous = 0;
    let constraint_stage = earliest
        .into_iter()
        .map(|e| {
            if e != usize::MAX {
                previous = e;
            }
            previous
        })
        .collect();
    StageStructure {
        variable_stage,
        constraint_stage,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_take_their_earliest_knot() {
        let layout = Layout::new(3); // 12 + 12 + 8 variables
        let mut jac = SparsityPattern::default();
        jac.push(0, 1); // initial state: knot 0
        jac.push(1, 3); // dynamics of step 0: knots 0 and 1
        jac.push(1, 13);
        jac.push(2, 30); // goal: knot 2
        // row 3 has no entry: the stage of row 2
        jac.push(4, 12); // a row of step 0 on knot 1 only
        let s = stage_structure(&layout, 5, &jac);
        assert_eq!(s.variable_stage.len(), 32);
        assert_eq!(s.variable_stage[11], 0);
        assert_eq!(s.variable_stage[12], 1);
        assert_eq!(s.variable_stage[31], 2);
        assert_eq!(s.constraint_stage, vec![0, 0, 2, 2, 1]);
        assert_eq!(s.num_stages(), 3);
    }
}
