//! [`PivotingFallback`]: [`SparseLdl`], and where its fixed pivot order breaks down the
//! pivoting [`BlockLdl`] on the same matrix.

use super::{BlockLdl, Inertia, KktError, KktPattern, KktSolver, SparseLdl};

/// A [`KktSolver`] that factors with [`SparseLdl`] and, on a matrix where that meets a zero
/// pivot in its fixed order, factors the same matrix again with the Bunch–Kaufman pivoting
/// of [`BlockLdl`] (when the pattern's stages allow it; otherwise it reports `SparseLdl`'s
/// inertia). So the interior-point method perturbs a matrix (δ_c, δ_w) only where a
/// pivoting factorization also finds it singular or of the wrong inertia, in the manner of
/// IPOPT asking its linear solver for more pivoting before it perturbs. The next
/// factorization starts with `SparseLdl` again.
///
/// Why it matters: on the Hermite–Simpson physical tasks `SparseLdl` breaks down on
/// nonsingular matrices, and the δ_c that the inertia correction then adds keeps the steps
/// from removing the constraint residual along the foot pins' nearly dependent rows (their
/// singular values are ≈ h²/12, comparable to δ_c over the curvature); see the README's
/// Performance section for the measurements.
#[derive(Debug, Clone)]
pub struct PivotingFallback {
    sparse: SparseLdl,
    /// `BlockLdl`, analysed and allocated at the first breakdown of `SparseLdl`.
    block: Option<BlockLdl>,
    /// Whether that analysis is still to be tried (the pattern has stages).
    pending: bool,
    /// The dual regularization to give `BlockLdl` when it is built.
    dual_regularization: Option<f64>,
    /// Whether the last factorization is `BlockLdl`'s.
    pivoted: bool,
    /// Factorizations so far that fell back to `BlockLdl`.
    fallbacks: usize,
}

impl PivotingFallback {
    /// Factorizations so far that fell back to `BlockLdl`.
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }

    /// Whether the fallback is available: the pattern has stages and, if `BlockLdl` has
    /// been analysed already, they allowed it (else this is `SparseLdl` alone).
    pub fn can_pivot(&self) -> bool {
        self.block.is_some() || self.pending
    }

    /// `BlockLdl`, analysed on the first call that needs it (`None` where the stages do
    /// not allow it).
    fn block(&mut self) -> Result<Option<&mut BlockLdl>, KktError> {
        if std::mem::take(&mut self.pending) {
            match BlockLdl::new(self.sparse.pattern()) {
                Ok(mut b) => {
                    if let Some(delta) = self.dual_regularization {
                        b.set_dual_regularization(delta);
                    }
                    self.block = Some(b);
                }
                Err(KktError::Analysis(_)) => {}
                Err(e) => return Err(e),
            }
        }
        Ok(self.block.as_mut())
    }

    /// Whether the last factorization is `BlockLdl`'s.
    pub fn pivoted(&self) -> bool {
        self.pivoted
    }

    /// Its `SparseLdl`.
    pub(crate) fn sparse_ldl(&self) -> &SparseLdl {
        &self.sparse
    }
}

impl KktSolver for PivotingFallback {
    /// `SparseLdl`'s analysis. `BlockLdl`'s (where the pattern has valid stages) waits for
    /// the first matrix on which `SparseLdl` breaks down: many solves never need it, and
    /// its analysis and memory cost more than `SparseLdl`'s (about three times the memory
    /// at 19,200 knots). That first breakdown is then the one place after construction
    /// where this solver allocates.
    ///
    /// # Errors
    /// [`SparseLdl`]'s analysis errors; [`KktError::OutOfMemory`] from `BlockLdl` at the
    /// first breakdown.
    fn new(pattern: &KktPattern) -> Result<Self, KktError> {
        Ok(Self {
            sparse: SparseLdl::new(pattern)?,
            block: None,
            pending: pattern.stages().is_some(),
            dual_regularization: None,
            pivoted: false,
            fallbacks: 0,
        })
    }

    fn factor(&mut self, values: &[f64]) -> Result<Inertia, KktError> {
        self.pivoted = false;
        let inertia = self.sparse.factor(values)?;
        if inertia.zero == 0 {
            return Ok(inertia);
        }
        match self.block()? {
            Some(block) => {
                let inertia = block.factor(values);
                self.pivoted = true;
                self.fallbacks += 1;
                inertia
            }
            None => Ok(inertia),
        }
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<f64, KktError> {
        match (&mut self.block, self.pivoted) {
            (Some(block), true) => block.solve(rhs),
            _ => self.sparse.solve(rhs),
        }
    }

    fn refinement_steps(&self) -> usize {
        match (&self.block, self.pivoted) {
            (Some(block), true) => block.refinement_steps(),
            _ => self.sparse.refinement_steps(),
        }
    }

    fn prepare_fallback(&mut self) -> Result<(), KktError> {
        self.block().map(|_| ())
    }

    fn set_dual_regularization(&mut self, delta: f64) {
        self.sparse.set_dual_regularization(delta);
        self.dual_regularization = Some(delta);
        if let Some(block) = self.block.as_mut() {
            block.set_dual_regularization(delta);
        }
    }

    fn set_refinement_shift(&mut self, shift: &[f64]) -> Result<(), KktError> {
        match (&mut self.block, self.pivoted) {
            (Some(block), true) => block.set_refinement_shift(shift),
            _ => self.sparse.set_refinement_shift(shift),
        }
    }
}
