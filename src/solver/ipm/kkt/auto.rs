//! [`AutoKkt`]: the stage-structured [`BlockLdl`] where the pattern allows it, the general
//! [`SparseLdl`] otherwise.

use super::{BlockLdl, Inertia, KktError, KktPattern, KktSolver, SparseLdl};

/// A [`KktSolver`] that picks its factorization from the pattern: [`BlockLdl`] when the
/// pattern has stages ([`KktPattern::with_stages`]) and every entry couples stages at most
/// one apart, [`SparseLdl`] otherwise (keeping why `BlockLdl` refused).
// One per solve, never in a collection: the size difference of the variants costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum AutoKkt {
    /// The pattern is block tridiagonal over its stages.
    Staged(BlockLdl),
    /// No valid stage structure: the general sparse LDLᵀ.
    General {
        /// The solver in use.
        solver: SparseLdl,
        /// Why [`BlockLdl::new`](KktSolver::new) refused the pattern (always a
        /// [`KktError::Analysis`]).
        refused: KktError,
    },
}

impl AutoKkt {
    /// Whether the stage-structured [`BlockLdl`] was chosen.
    pub fn is_staged(&self) -> bool {
        matches!(self, Self::Staged(_))
    }

    /// The name of the chosen solver: `"BlockLdl"` or `"SparseLdl"`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Staged(_) => "BlockLdl",
            Self::General { .. } => "SparseLdl",
        }
    }

    /// Why `BlockLdl` was not chosen, if it was not.
    pub fn refusal(&self) -> Option<&KktError> {
        match self {
            Self::Staged(_) => None,
            Self::General { refused, .. } => Some(refused),
        }
    }
}

impl KktSolver for AutoKkt {
    /// [`BlockLdl`] if it accepts `pattern`, else [`SparseLdl`].
    ///
    /// # Errors
    /// [`KktError::OutOfMemory`] from either solver, or [`SparseLdl`]'s analysis errors.
    fn new(pattern: &KktPattern) -> Result<Self, KktError> {
        match BlockLdl::new(pattern) {
            Ok(solver) => Ok(Self::Staged(solver)),
            Err(refused @ KktError::Analysis(_)) => Ok(Self::General {
                solver: SparseLdl::new(pattern)?,
                refused,
            }),
            Err(e) => Err(e),
        }
    }

    fn factor(&mut self, values: &[f64]) -> Result<Inertia, KktError> {
        match self {
            Self::Staged(s) => s.factor(values),
            Self::General { solver, .. } => solver.factor(values),
        }
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<f64, KktError> {
        match self {
            Self::Staged(s) => s.solve(rhs),
            Self::General { solver, .. } => solver.solve(rhs),
        }
    }

    fn set_dual_regularization(&mut self, delta: f64) {
        match self {
            Self::Staged(s) => s.set_dual_regularization(delta),
            Self::General { solver, .. } => solver.set_dual_regularization(delta),
        }
    }

    fn refinement_steps(&self) -> usize {
        match self {
            Self::Staged(s) => s.refinement_steps(),
            Self::General { solver, .. } => solver.refinement_steps(),
        }
    }

    fn set_refinement_shift(&mut self, shift: &[f64]) -> Result<(), KktError> {
        match self {
            Self::Staged(s) => s.set_refinement_shift(shift),
            Self::General { solver, .. } => solver.set_refinement_shift(shift),
        }
    }
}
