//! [`BalancedLdl`]: [`PivotingFallback`]'s factorization and inertia, and the directions of
//! the matrices with a Hessian perturbation δ_w from a [`SparseLdl`] of the same matrix under
//! Ruiz's equilibration.
//!
//! [`SparseLdl`] factors `S K S` with the one-pass scaling `S = diag(1/√max_j |K_ij|)`. When
//! the inertia correction adds a large δ_w (10² and more on the flips, up to 10¹⁴ from bad
//! starts), that δ_w sets the scale of every primal row, the entries coupling those rows to
//! the constraints shrink by 1/√δ_w, and the static regularization of the constraint rows
//! is no longer small against their Schur complement. Iterative refinement then still
//! meets its normwise test (a median residual ratio of 2.5·10⁻¹⁶ over the reference back
//! flip's solves) but the direction is not Newton's: at the back flip's 4th iterate
//! (δ_w = 10^1.9) it has ‖Δx‖∞ = 2.76 where the exact direction (a pivoted LU of the same
//! matrix) has 0.481. From perturbed starts such directions make the flips wander with
//! δ_w at 10¹⁴ until the iteration limit.
//!
//! Ruiz's iteration (`S ← S/√(max_j |(S K S)_ij|)` until every row maximum is within 0.1
//! of 1) balances the constraint rows against the perturbed primal rows, and the balanced
//! factorization's directions agree with the pivoted LU's to every printed digit on the
//! back flip. It is used where it helps and not elsewhere:
//! - the inertia, which decides δ_w and δ_c, always comes from [`PivotingFallback`]: the
//!   one-pass `SparseLdl`, and `BlockLdl`'s Bunch–Kaufman pivoting on the matrices where
//!   that breaks down. With Ruiz's scaling the static regularization moves near-zero
//!   eigenvalues across zero (at 19,200 knots the balanced factorization reports one
//!   negative eigenvalue more than the one-pass one at δ_w = 0, and δ_w then ratchets up
//!   to 10³·⁸); without the pivoting fallback the pure-dynamics task converges from 192 of
//!   200 perturbed starts instead of 199;
//! - a matrix factored with δ_w = 0 is solved by the inertia's factorization as before
//!   (the fine grids, whose directions the balanced factorization does not improve, never
//!   need δ_w in the default path);
//! - a matrix factored with δ_w > 0 is factored once more, balanced, at its first solve
//!   (not for the inertia correction's attempts that fail), with static pivots: a pivot
//!   that counts as zero is replaced by its row's static regularization, which refinement
//!   removes. Where the balanced factorization breaks down anyway (a non-finite pivot),
//!   the inertia's factorization solves;
//! - with δ_w ≥ 10⁻⁴ the balanced factorization comes first: with the curvature test every
//!   such matrix is solved (for its direction, or for the test where its inertia is wrong),
//!   so it would be made anyway. Where its inertia is not the one the inertia correction
//!   wants (and it replaced no pivot), that is the verdict, and the one-pass factorization
//!   is not made; where it is the wanted one, the one-pass inertia decides as before. On
//!   these matrices the two inertias differ only the other way: trusting the balanced one
//!   where it is the wanted one costs the pure-dynamics task 4 of its 500 perturbed starts,
//!   while taking its "wrong" keeps every path (all nine tasks to the bit, and the 2,500
//!   perturbed paper starts' outcomes and iterations) and saves the back flip 5 of its 33
//!   factorizations (measured 2026-12-25). Below 10⁻⁴ the perturbation does not dominate
//!   the static regularization, and the balanced inertia can be wrong where the one-pass
//!   one is not (with the rule at every δ_w > 0 the 4,800-knot hop takes 24 iterations
//!   instead of 21).
//!
//! Memory: both `SparseLdl` factorizations (one symbolic analysis, two numeric factors) and
//! a copy of the matrix's values are allocated in [`KktSolver::new`]; the fallback's `BlockLdl` at the first breakdown (or at
//! [`KktSolver::prepare_fallback`]).

use super::{Inertia, KktError, KktPattern, KktSolver, PivotingFallback, SparseLdl};

/// The smallest δ_w at which the balanced factorization is made first and its verdict of a
/// wrong inertia taken (IPOPT's first trial value of δ_w; see the
/// [module documentation](self)).
const BALANCED_FIRST_MIN_DELTA_W: f64 = 1e-4;

/// The state of the balanced factorization of the last factored matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Balanced {
    /// Not wanted (δ_w = 0) or not factored (the matrix was singular).
    Unused,
    /// Wanted, to be factored at the first solve.
    Pending,
    /// Factored and solving.
    Ready,
    /// Its factorization broke down; the one-pass factorization solves.
    Failed,
}

/// [`PivotingFallback`]'s inertia and solves, with the Ruiz-balanced solves of the matrices
/// that carry a Hessian perturbation (see the [module documentation](self)).
#[derive(Debug, Clone)]
pub struct BalancedLdl {
    one_pass: PivotingFallback,
    balanced: SparseLdl,
    /// The values of the last factored matrix (for the lazy balanced factorization).
    values: Vec<f64>,
    /// δ_w of the next factorization ([`KktSolver::set_hessian_perturbation`]).
    delta_w: f64,
    state: Balanced,
    /// The inertia the inertia correction wants: a positive eigenvalue per primal row, a
    /// negative one per dual row.
    wanted: Inertia,
    /// The refinement shift of the current matrix, re-applied after the lazy factorization.
    shift: Vec<f64>,
    shifted: bool,
    /// Solves by the balanced factorization so far, and balanced factorizations that
    /// broke down.
    balanced_solves: usize,
    balanced_failures: usize,
    /// Factorizations whose wrong inertia came from the balanced factorization alone.
    balanced_verdicts: usize,
}

impl BalancedLdl {
    /// Solves so far that the balanced factorization made.
    pub fn balanced_solves(&self) -> usize {
        self.balanced_solves
    }

    /// Balanced factorizations so far that broke down (their matrices were solved by the
    /// inertia's factorization).
    pub fn balanced_failures(&self) -> usize {
        self.balanced_failures
    }

    /// Factorizations so far whose inertia (not the wanted one) came from the balanced
    /// factorization alone, without the one-pass one.
    pub fn balanced_verdicts(&self) -> usize {
        self.balanced_verdicts
    }

    /// Whether the solves of the current matrix go through the balanced factorization
    /// (factoring it if that is still to be done).
    fn use_balanced(&mut self) -> bool {
        if self.state == Balanced::Pending {
            let factored = matches!(self.balanced.factor(&self.values), Ok(i) if i.zero == 0);
            self.state = self.balanced_outcome(factored);
            if self.state == Balanced::Ready && self.shifted {
                // Same dimension as the one the one-pass factorization accepted.
                if self.balanced.set_refinement_shift(&self.shift).is_err() {
                    self.state = Balanced::Failed;
                }
            }
        }
        self.state == Balanced::Ready
    }

    /// The state after a balanced factorization of the current matrix: `Ready` where it
    /// `factored` without a zero pivot, else `Failed` (counted).
    fn balanced_outcome(&mut self, factored: bool) -> Balanced {
        if factored {
            Balanced::Ready
        } else {
            self.balanced_failures += 1;
            Balanced::Failed
        }
    }
}

impl KktSolver for BalancedLdl {
    /// [`PivotingFallback`]'s analysis; the balanced `SparseLdl` shares its `SparseLdl`'s
    /// symbolic factorization.
    ///
    /// # Errors
    /// [`SparseLdl`]'s analysis errors.
    fn new(pattern: &KktPattern) -> Result<Self, KktError> {
        let one_pass = PivotingFallback::new(pattern)?;
        let balanced = SparseLdl::balanced_sharing(one_pass.sparse_ldl());
        let dual = pattern.dual_rows().iter().filter(|&&d| d).count();
        let wanted = Inertia {
            positive: pattern.dim() - dual,
            negative: dual,
            zero: 0,
        };
        Ok(Self {
            one_pass,
            balanced,
            values: vec![0.0; pattern.nnz()],
            delta_w: 0.0,
            state: Balanced::Unused,
            wanted,
            shift: vec![0.0; pattern.dim()],
            shifted: false,
            balanced_solves: 0,
            balanced_failures: 0,
            balanced_verdicts: 0,
        })
    }

    /// [`PivotingFallback`]'s factorization and inertia; with δ_w > 0 the balanced
    /// factorization of the same matrix follows at the first solve. With δ_w ≥ 10⁻⁴ the
    /// balanced factorization comes first, and its inertia where that is not the wanted
    /// one (see the [module documentation](self)).
    fn factor(&mut self, values: &[f64]) -> Result<Inertia, KktError> {
        self.shifted = false;
        if self.delta_w >= BALANCED_FIRST_MIN_DELTA_W {
            let balanced = self.balanced.factor(values)?;
            let trusted = balanced.zero == 0 && self.balanced.replaced_pivots() == 0;
            if trusted && balanced != self.wanted {
                self.balanced_verdicts += 1;
                self.state = Balanced::Ready;
                return Ok(balanced);
            }
            let inertia = self.one_pass.factor(values)?;
            self.state = if inertia.zero > 0 {
                Balanced::Unused
            } else {
                self.balanced_outcome(balanced.zero == 0)
            };
            return Ok(inertia);
        }
        let inertia = self.one_pass.factor(values)?;
        self.state = if self.delta_w > 0.0 && inertia.zero == 0 {
            self.values.copy_from_slice(values);
            Balanced::Pending
        } else {
            Balanced::Unused
        };
        Ok(inertia)
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<f64, KktError> {
        if self.use_balanced() {
            self.balanced_solves += 1;
            self.balanced.solve(rhs)
        } else {
            self.one_pass.solve(rhs)
        }
    }

    fn refinement_steps(&self) -> usize {
        if self.state == Balanced::Ready {
            self.balanced.refinement_steps()
        } else {
            self.one_pass.refinement_steps()
        }
    }

    fn set_dual_regularization(&mut self, delta: f64) {
        self.one_pass.set_dual_regularization(delta);
        self.balanced.set_dual_regularization(delta);
    }

    fn set_refinement_shift(&mut self, shift: &[f64]) -> Result<(), KktError> {
        self.one_pass.set_refinement_shift(shift)?;
        self.shift.copy_from_slice(shift);
        self.shifted = shift.iter().any(|&v| v != 0.0);
        if self.state == Balanced::Ready {
            self.balanced.set_refinement_shift(shift)?;
        }
        Ok(())
    }

    fn set_hessian_perturbation(&mut self, delta_w: f64) {
        self.delta_w = delta_w;
    }

    fn prepare_fallback(&mut self) -> Result<(), KktError> {
        self.one_pass.prepare_fallback()
    }
}
