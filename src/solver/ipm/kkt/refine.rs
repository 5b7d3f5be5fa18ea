//! What every direct KKT solver here shares: the static regularization, the inertia count
//! from the pivots, and iterative refinement against the unregularized matrix.

use super::{Inertia, KktError, KktPattern};
use crate::solver::ipm::algebra::inf_norm;

/// Static regularization subtracted from the diagonal of the dual block before factoring
/// (the default; [`KktSolver::set_dual_regularization`](super::KktSolver::set_dual_regularization)
/// replaces it).
pub const STATIC_DUAL_REGULARIZATION: f64 = 1e-10;
/// Static regularization added to the diagonal of the primal block before factoring, so
/// that a variable with a structurally zero diagonal (no curvature, no bound) that the
/// ordering eliminates before its constraints does not give an exact zero pivot.
pub(crate) const STATIC_PRIMAL_REGULARIZATION: f64 = 1e-9;
/// A primal pivot with `|d| ≤ ZERO_PIVOT_RELATIVE · max_j |K_kj|` (the largest entry of
/// its own row of the matrix) counts as zero.
const ZERO_PIVOT_RELATIVE: f64 = 1e-14;
/// Maximum number of iterative-refinement steps per solve.
const MAX_REFINEMENT_STEPS: usize = 10;
/// Refinement stops once the relative residual is below this (the default: a target out
/// of reach in double precision, so that refinement runs until its residual stops falling).
const REFINEMENT_TOLERANCE: f64 = 1e-15;
/// Refinement of a factorization with the static dual regularization δ_d stops once the
/// relative residual is below this times δ_d (and never below [`REFINEMENT_TOLERANCE`]).
///
/// The first substitution through such a factor leaves a relative residual of about δ_d
/// (10⁻¹⁰ by default), and every refinement step divides it by a few hundred on the
/// hopper's matrices: refining to 1% of δ_d instead of to the floor of double precision
/// saves a step or two per solve (the paper tasks' instructions fall by 11–18%, their
/// iterations and minima unchanged; README, *Performance*). Tied to δ_d rather than
/// fixed: where δ_d is scaled down (the fine grids, see `HopperNlp::cost_scale`) the
/// target falls with it, and a fixed 10⁻¹² sent the 4,800-knot hop to a costlier
/// minimum. Unregularized factorizations (`LuSolve`'s LU) and the balanced `SparseLdl`,
/// whose purpose is accurate directions of ill-conditioned matrices, keep
/// [`REFINEMENT_TOLERANCE`].
const REFINEMENT_BELOW_REGULARIZATION: f64 = 1e-2;

/// The refinement tolerance of a factorization whose dual rows carry the static
/// regularization `delta_d` (see [`REFINEMENT_BELOW_REGULARIZATION`]).
fn regularized_refinement_tolerance(delta_d: f64) -> f64 {
    (REFINEMENT_BELOW_REGULARIZATION * delta_d).max(REFINEMENT_TOLERANCE)
}

/// The static regularization of a row with the default δ_d (`+δ_p` primal, `−δ_d` dual).
pub(crate) fn static_regularization(dual: bool) -> f64 {
    if dual {
        -STATIC_DUAL_REGULARIZATION
    } else {
        STATIC_PRIMAL_REGULARIZATION
    }
}

/// Replaces the dual entries (negative) of a regularization vector by `−delta`; `dual[i]`
/// says whether entry `i` is dual. For the solvers' `set_dual_regularization`.
pub(crate) fn set_dual_entries(reg: &mut [f64], dual: impl Iterator<Item = bool>, delta: f64) {
    for (r, d) in reg.iter_mut().zip(dual) {
        if d {
            *r = -delta;
        }
    }
}

/// The largest absolute entry of every row (both triangles) into `row_max`; returns the
/// largest entry overall.
pub(crate) fn row_max(pattern: &KktPattern, values: &[f64], row_max: &mut [f64]) -> f64 {
    fold_row_max(pattern, values, row_max, |x, _, _| x)
}

/// The largest absolute value of `entry(value, row, col)` over every row (both triangles of
/// the symmetric pattern) into `row_max`, for the stored `values` of `pattern`; returns the
/// largest overall. `entry` is called once per stored entry, column by column and in each
/// column by ascending row, with `col` the column's index.
fn fold_row_max(
    pattern: &KktPattern,
    values: &[f64],
    row_max: &mut [f64],
    mut entry: impl FnMut(f64, usize, usize) -> f64,
) -> f64 {
    let n = pattern.dim();
    let row_max = &mut row_max[..n];
    row_max.fill(0.0);
    let (ptr, rows) = (pattern.col_ptr(), pattern.row_idx());
    let values = &values[..rows.len()];
    let mut all = 0.0f64;
    // `if a > r { a } else { r }`: the larger of the two, and `r` where `a` is NaN (NaN
    // entries are caught by the factorization). Unconditional stores of selects, not
    // conditional stores, so that the loop has no data-dependent branch.
    for j in 0..n {
        let mut col = 0.0f64;
        let range = ptr[j]..ptr[j + 1];
        for (&v, &i) in values[range.clone()].iter().zip(&rows[range]) {
            let a = entry(v, i, j).abs();
            let r = row_max[i];
            row_max[i] = if a > r { a } else { r };
            col = if a > col { a } else { col };
        }
        let r = row_max[j];
        row_max[j] = if col > r { col } else { r };
        all = if col > all { col } else { all };
    }
    all
}

/// Adds the sign of pivot `d` of original row `row` to `inertia`. A non-finite pivot, a
/// pivot of a row without entries and a primal pivot below the relative threshold count
/// as zero.
pub(crate) fn count_pivot(inertia: &mut Inertia, d: f64, dual: bool, row_max: f64) {
    let tiny = row_max == 0.0 || (!dual && d.abs() <= ZERO_PIVOT_RELATIVE * row_max);
    if !d.is_finite() || tiny || d == 0.0 {
        inertia.zero += 1;
    } else if d > 0.0 {
        inertia.positive += 1;
    } else {
        inertia.negative += 1;
    }
}

/// Work vectors of iterative refinement, allocated once.
#[derive(Debug, Clone)]
pub(crate) struct Refinement {
    rhs: Vec<f64>,
    residual: Vec<f64>,
    solution: Vec<f64>,
    /// Diagonal added to the factored matrix for the residuals (see
    /// [`KktSolver::set_refinement_shift`](super::KktSolver::set_refinement_shift)).
    shift: Vec<f64>,
    shifted: bool,
    /// Refinement steps of the last solve.
    steps: usize,
    /// Refinement stops once the relative residual is below this (the solver's rule, see
    /// [`regularized_refinement_tolerance`]) ...
    tolerance: f64,
    /// ... or below this where it is set (a caller's choice that the rule does not move).
    fixed_tolerance: Option<f64>,
}

impl Refinement {
    pub fn new(dim: usize) -> Self {
        Self {
            rhs: vec![0.0; dim],
            residual: vec![0.0; dim],
            solution: vec![0.0; dim],
            shift: vec![0.0; dim],
            shifted: false,
            steps: 0,
            tolerance: REFINEMENT_TOLERANCE,
            fixed_tolerance: None,
        }
    }

    /// The same for a factorization with the default static regularization (see
    /// [`follow_regularization`](Self::follow_regularization)).
    pub fn regularized(dim: usize) -> Self {
        let mut refinement = Self::new(dim);
        refinement.follow_regularization(STATIC_DUAL_REGULARIZATION);
        refinement
    }

    /// Refines a factorization whose dual rows carry the static regularization `delta_d`:
    /// to a relative residual of [`REFINEMENT_BELOW_REGULARIZATION`] · δ_d (never below
    /// [`REFINEMENT_TOLERANCE`]); a [fixed](Self::fix_tolerance) tolerance takes precedence.
    pub fn follow_regularization(&mut self, delta_d: f64) {
        self.tolerance = regularized_refinement_tolerance(delta_d);
    }

    /// Fixes the relative residual `‖rhs − K v‖∞ / (‖rhs‖∞ + max|K| ‖v‖∞)` at which
    /// refinement stops, in place of the solver's rule (never below [`REFINEMENT_TOLERANCE`]:
    /// `Some(0.0)` refines until the residual stops falling by a tenth per step), or with
    /// `None` returns to the rule. For solves that must be accurate to the floor of double
    /// precision on ill-conditioned matrices: there a normwise residual of 10⁻¹² can leave
    /// an error of 10⁻⁸ relative and more.
    pub fn fix_tolerance(&mut self, tolerance: Option<f64>) {
        self.fixed_tolerance = tolerance.map(|t| t.max(REFINEMENT_TOLERANCE));
    }

    /// Refinement steps (substitutions after the first) of the last solve.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Refines against the factored matrix itself again (called by every factorization).
    pub fn clear_shift(&mut self) {
        if self.shifted {
            self.shift.fill(0.0);
            self.shifted = false;
        }
    }

    /// Sets the diagonal shift of the matrix refined against.
    pub fn set_shift(&mut self, shift: &[f64]) -> Result<(), KktError> {
        if shift.len() != self.shift.len() {
            return Err(KktError::Dimension {
                what: "refinement shift",
                got: shift.len(),
                expected: self.shift.len(),
            });
        }
        self.shift.copy_from_slice(shift);
        self.shifted = shift.iter().any(|&v| v != 0.0);
        Ok(())
    }

    /// Solves `K v = rhs` in place: one `backsolve` with the (regularized) factorization,
    /// then refinement steps against `K` (given by `pattern` and `values`) while the
    /// relative residual is above the tolerance and falls by more than a tenth per step.
    /// Returns the final relative residual `‖rhs − K v‖∞ / (‖rhs‖∞ + max_abs ‖v‖∞)`.
    pub fn solve(
        &mut self,
        pattern: &KktPattern,
        values: &[f64],
        max_abs: f64,
        rhs: &mut [f64],
        backsolve: &mut dyn FnMut(&mut [f64]),
    ) -> f64 {
        self.rhs.copy_from_slice(rhs);
        let b_norm = inf_norm(&self.rhs);
        self.solution.copy_from_slice(rhs);
        backsolve(&mut self.solution);
        self.steps = 0;
        let tolerance = self.fixed_tolerance.unwrap_or(self.tolerance);
        let mut ratio = f64::INFINITY;
        for _ in 0..=MAX_REFINEMENT_STEPS {
            pattern.mul_vec(values, &self.solution, &mut self.residual);
            if self.shifted {
                for ((r, d), v) in self
                    .residual
                    .iter_mut()
                    .zip(&self.shift)
                    .zip(&self.solution)
                {
                    *r += d * v;
                }
            }
            for (r, b) in self.residual.iter_mut().zip(&self.rhs) {
                *r = b - *r;
            }
            let denom = b_norm + max_abs * inf_norm(&self.solution);
            let new_ratio = if denom > 0.0 {
                inf_norm(&self.residual) / denom
            } else {
                0.0
            };
            if !new_ratio.is_finite() {
                ratio = new_ratio;
                break;
            }
            if new_ratio <= tolerance || new_ratio >= 0.9 * ratio {
                ratio = ratio.min(new_ratio);
                break;
            }
            ratio = new_ratio;
            backsolve(&mut self.residual);
            self.steps += 1;
            for (s, c) in self.solution.iter_mut().zip(&self.residual) {
                *s += c;
            }
        }
        rhs.copy_from_slice(&self.solution);
        ratio
    }
}

/// What the equilibrating KKT solvers ([`SparseLdl`](super::SparseLdl),
/// [`BlockLdl`](super::BlockLdl)) share around their factorizations: the symmetric scaling
/// `S = diag(1/√max_j |K_ij|)` of the matrix they factor (`S K S`), the refinement against
/// it, and the solve in the original units. All memory is allocated in [`new`](Self::new).
#[derive(Debug, Clone)]
pub(crate) struct Equilibrated {
    /// S, one entry per row.
    pub scale: Vec<f64>,
    /// Work vector of [`set_shift`](Self::set_shift).
    shift_scaled: Vec<f64>,
    refinement: Refinement,
    /// How S is computed.
    mode: Equilibration,
}

/// How [`Equilibrated`] computes its symmetric scaling S.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Equilibration {
    /// One pass: `S = diag(1/√max_j |K_ij|)`.
    OnePass,
    /// Ruiz's iteration from the one-pass scaling: `S ← S/√(max_j |(S K S)_ij|)` until
    /// every row maximum of `S K S` lies within [`RUIZ_TOLERANCE`] of 1 (at most
    /// [`RUIZ_MAX_PASSES`] passes).
    Ruiz,
}

/// Ruiz's iteration stops once every row maximum of `S K S` is within this of 1.
pub(crate) const RUIZ_TOLERANCE: f64 = 0.1;
/// Ruiz's iteration stops after this many passes.
pub(crate) const RUIZ_MAX_PASSES: usize = 10;

impl Equilibrated {
    pub fn new(dim: usize) -> Self {
        Self {
            scale: vec![1.0; dim],
            shift_scaled: vec![0.0; dim],
            refinement: Refinement::new(dim),
            mode: Equilibration::OnePass,
        }
    }

    /// The same with the equilibration `mode` (refined to the floor of double precision).
    pub fn with_mode(dim: usize, mode: Equilibration) -> Self {
        Self {
            mode,
            ..Self::new(dim)
        }
    }

    /// The same for a factorization with the default static regularization (see
    /// [`Refinement::follow_regularization`]; the solvers' `set_dual_regularization` moves
    /// the tolerance with δ_d).
    pub fn regularized(dim: usize, mode: Equilibration) -> Self {
        Self {
            mode,
            refinement: Refinement::regularized(dim),
            ..Self::new(dim)
        }
    }

    /// Checks the length of a matrix's `values`, clears the refinement shift and sets S
    /// from the largest entry of every row of the matrix (into `row_max`, which the caller
    /// may reuse afterwards).
    pub fn start_factor(
        &mut self,
        pattern: &KktPattern,
        values: &[f64],
        row_max_buf: &mut [f64],
    ) -> Result<(), KktError> {
        if values.len() != pattern.nnz() {
            return Err(KktError::Dimension {
                what: "KKT values",
                got: values.len(),
                expected: pattern.nnz(),
            });
        }
        self.refinement.clear_shift();
        row_max(pattern, values, row_max_buf);
        // Branch-free (the square root of a row that keeps 1 is computed and discarded),
        // so that the loop vectorizes; `1.0 / 1.0` is exactly 1.
        for (s, &r) in self.scale.iter_mut().zip(row_max_buf.iter()) {
            let root = if r > 0.0 && r.is_finite() {
                r.sqrt()
            } else {
                1.0
            };
            *s = 1.0 / root;
        }
        if self.mode == Equilibration::Ruiz {
            for _ in 0..RUIZ_MAX_PASSES {
                let scale = &self.scale;
                fold_row_max(pattern, values, row_max_buf, |v, i, j| {
                    v * scale[i] * scale[j]
                });
                let balanced = row_max_buf
                    .iter()
                    .all(|&r| r == 0.0 || !r.is_finite() || (r - 1.0).abs() <= RUIZ_TOLERANCE);
                if balanced {
                    break;
                }
                for (s, &r) in self.scale.iter_mut().zip(row_max_buf.iter()) {
                    // `s / 1.0` is exactly `s`: branch-free, as above.
                    let root = if r > 0.0 && r.is_finite() {
                        r.sqrt()
                    } else {
                        1.0
                    };
                    *s /= root;
                }
            }
        }
        Ok(())
    }

    /// Writes `S K S` (the matrix `values` scaled by the S of the last
    /// [`start_factor`](Self::start_factor)) into `scaled` and the largest entry of every
    /// scaled row into `row_max` (for the zero-pivot test) in one pass; returns the largest
    /// scaled entry.
    pub fn scale_matrix(
        &self,
        pattern: &KktPattern,
        values: &[f64],
        scaled: &mut [f64],
        row_max: &mut [f64],
    ) -> f64 {
        let scale = &self.scale;
        let mut slot = 0;
        fold_row_max(pattern, values, row_max, |v, i, j| {
            let x = v * scale[i] * scale[j];
            scaled[slot] = x;
            slot += 1;
            x
        })
    }

    /// See [`Refinement::follow_regularization`].
    pub fn follow_regularization(&mut self, delta_d: f64) {
        self.refinement.follow_regularization(delta_d);
    }

    /// See [`Refinement::fix_tolerance`].
    pub fn fix_refinement_tolerance(&mut self, tolerance: Option<f64>) {
        self.refinement.fix_tolerance(tolerance);
    }

    /// Refinement steps of the last [`solve`](Self::solve).
    pub fn refinement_steps(&self) -> usize {
        self.refinement.steps()
    }

    /// [`KktSolver::set_refinement_shift`](super::KktSolver::set_refinement_shift) for a
    /// solver that refines on `S K S`: the shift becomes `S shift S`.
    pub fn set_shift(&mut self, shift: &[f64]) -> Result<(), KktError> {
        if shift.len() != self.scale.len() {
            return Err(KktError::Dimension {
                what: "refinement shift",
                got: shift.len(),
                expected: self.scale.len(),
            });
        }
        for ((w, &d), &s) in self.shift_scaled.iter_mut().zip(shift).zip(&self.scale) {
            *w = d * s * s;
        }
        self.refinement.set_shift(&self.shift_scaled)
    }

    /// [`KktSolver::solve`](super::KktSolver::solve) in the original units: checks the
    /// right-hand side and that a factorization exists (`factored`), scales by S, refines
    /// against the scaled matrix `scaled_values` (largest entry `max_abs`) with
    /// `backsolve`, and scales back. Returns the refinement's residual ratio.
    pub fn solve(
        &mut self,
        pattern: &KktPattern,
        scaled_values: &[f64],
        max_abs: f64,
        factored: bool,
        rhs: &mut [f64],
        backsolve: &mut dyn FnMut(&mut [f64]),
    ) -> Result<f64, KktError> {
        if rhs.len() != self.scale.len() {
            return Err(KktError::Dimension {
                what: "KKT right-hand side",
                got: rhs.len(),
                expected: self.scale.len(),
            });
        }
        if !factored {
            return Err(KktError::NotFactored);
        }
        for (r, s) in rhs.iter_mut().zip(&self.scale) {
            *r *= s;
        }
        let ratio = self
            .refinement
            .solve(pattern, scaled_values, max_abs, rhs, backsolve);
        for (r, s) in rhs.iter_mut().zip(&self.scale) {
            *r *= s;
        }
        Ok(ratio)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_refinement_target_is_a_hundredth_of_the_regularization_above_the_floor() {
        assert_eq!(regularized_refinement_tolerance(1e-10), 1e-12);
        assert_eq!(regularized_refinement_tolerance(1e-8), 1e-10);
        assert_eq!(
            regularized_refinement_tolerance(1e-14),
            REFINEMENT_TOLERANCE
        );
        assert_eq!(regularized_refinement_tolerance(0.0), REFINEMENT_TOLERANCE);
    }
}
