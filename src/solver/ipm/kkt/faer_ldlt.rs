//! A [`KktSolver`] on faer's sparse LDLᵀ without pivoting (AMD fill-reducing ordering).
//!
//! faer's sparse LDLᵀ does not pivot, so it is made safe for KKT matrices the way
//! quasi-definite solvers (Clarabel, OSQP) do it: a tiny static regularization
//! `−δ_s` on the diagonal of the dual block keeps every structural zero pivot away from
//! zero, and iterative refinement against the unregularized matrix removes its effect
//! from the solution. The inertia is counted from the signs of `D`, which is exact by
//! Sylvester's law whenever the factorization exists; primal pivots below a relative
//! threshold, and pivots of rows without any entry, are reported as zero eigenvalues.
//! A tiny static regularization `+δ_p` on the primal diagonal likewise keeps a variable
//! without curvature or bounds (a contact force, say) from giving an exact zero pivot when
//! the ordering eliminates it before its constraints.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LdltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky, supernodal::SupernodalLdltRef,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};

use super::refine::{
    Refinement, STATIC_DUAL_REGULARIZATION, count_pivot, row_max, static_regularization,
};
use super::{Inertia, KktError, KktPattern, KktSolver};

/// Which of faer's two numeric factorizations to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FactorizationKind {
    /// faer decides from the estimated flop count (the default).
    #[default]
    Auto,
    /// Column-by-column (best for very sparse factors such as banded KKT matrices).
    Simplicial,
    /// Blocked over supernodes with dense kernels.
    Supernodal,
}

/// Sparse LDLᵀ KKT solver on faer, with static dual regularization and iterative
/// refinement. All memory is allocated in [`KktSolver::new`].
pub struct FaerLdlt {
    pattern: KktPattern,
    structure: SymbolicSparseColMat<usize>,
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    regularized: Vec<f64>,
    l_values: Vec<f64>,
    mem: MemBuffer,
    diag: Vec<f64>,
    refinement: Refinement,
    max_abs: f64,
    row_max: Vec<f64>,
    factored: bool,
    /// δ_d subtracted from the dual diagonal before factoring.
    dual_regularization: f64,
}

/// One solve with the factorization (no refinement).
fn backsolve(
    symbolic: &SymbolicCholesky<usize>,
    l_values: &[f64],
    mem: &mut MemBuffer,
    v: &mut [f64],
) {
    let ldlt = LdltRef::new(symbolic, l_values);
    let stack = MemStack::new(mem);
    let n = v.len();
    ldlt.solve_in_place_with_conj(
        Conj::No,
        MatMut::from_column_major_slice_mut(v, n, 1),
        Par::Seq,
        stack,
    );
}

impl std::fmt::Debug for FaerLdlt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FaerLdlt")
            .field("dim", &self.pattern.dim())
            .field("nnz", &self.pattern.nnz())
            .field("factor_len", &self.l_values.len())
            .field("factored", &self.factored)
            .field("supernodal", &self.is_supernodal())
            .finish_non_exhaustive()
    }
}

impl FaerLdlt {
    /// Fixes the relative residual at which iterative refinement stops, in place of the
    /// default rule (10⁻² δ_d, the static dual regularization: 10⁻¹² by default); `None` returns to the rule. The residual
    /// is `‖rhs − K v‖∞ / (‖rhs‖∞ + max|K| ‖v‖∞)`; `Some(0.0)` refines as long as a step
    /// cuts it by a tenth.
    pub fn set_refinement_tolerance(&mut self, tolerance: Option<f64>) {
        self.refinement.fix_tolerance(tolerance);
    }

    /// Number of stored values of the factor L (a measure of fill-in).
    pub fn factor_len(&self) -> usize {
        self.l_values.len()
    }

    /// Whether faer chose its supernodal (blocked) factorization for this structure
    /// rather than the simplicial one.
    pub fn is_supernodal(&self) -> bool {
        matches!(self.symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_))
    }

    /// The pivots `D` of the last factorization in factor order (for tests and diagnostics).
    pub fn pivots(&self) -> &[f64] {
        &self.diag
    }

    fn read_pivots(&mut self) {
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => {
                let ptr = s.col_ptr();
                for (k, d) in self.diag.iter_mut().enumerate() {
                    *d = self.l_values[ptr[k]];
                }
            }
            SymbolicCholeskyRaw::Supernodal(s) => {
                let l = SupernodalLdltRef::new(s, &self.l_values);
                for sn in 0..s.n_supernodes() {
                    let node = l.supernode(sn);
                    let start = node.start();
                    let val = node.val();
                    for j in 0..val.ncols() {
                        self.diag[start + j] = val[(j, j)];
                    }
                }
            }
        }
    }

    fn count_inertia(&self) -> Inertia {
        let mut inertia = Inertia::default();
        let dual = self.pattern.dual_rows();
        let perm = self.symbolic.perm();
        for (k, &d) in self.diag.iter().enumerate() {
            let original = match perm {
                Some(p) => p.arrays().0[k],
                None => k,
            };
            count_pivot(&mut inertia, d, dual[original], self.row_max[original]);
        }
        inertia
    }
}

impl FaerLdlt {
    /// Analyses `pattern` with the given choice of numeric factorization.
    ///
    /// # Errors
    /// [`KktError::Analysis`] or [`KktError::OutOfMemory`].
    pub fn with_kind(pattern: &KktPattern, kind: FactorizationKind) -> Result<Self, KktError> {
        let dim = pattern.dim();
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: match kind {
                FactorizationKind::Auto => SupernodalThreshold::AUTO,
                FactorizationKind::Simplicial => SupernodalThreshold::FORCE_SIMPLICIAL,
                FactorizationKind::Supernodal => SupernodalThreshold::FORCE_SUPERNODAL,
            },
            ..Default::default()
        };
        let structure = SymbolicSparseColMat::new_checked(
            dim,
            dim,
            pattern.col_ptr().to_vec(),
            None,
            pattern.row_idx().to_vec(),
        );
        let symbolic = factorize_symbolic_cholesky(
            structure.as_ref(),
            Side::Upper,
            SymmetricOrdering::Amd,
            params,
        )
        .map_err(|e| KktError::Analysis(format!("{e:?}")))?;
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        let mem = MemBuffer::try_new(req).map_err(|e| KktError::OutOfMemory(format!("{e:?}")))?;
        let l_len = symbolic.len_val();
        Ok(Self {
            pattern: pattern.clone(),
            structure,
            symbolic,
            values: vec![0.0; pattern.nnz()],
            regularized: vec![0.0; pattern.nnz()],
            l_values: vec![0.0; l_len],
            mem,
            diag: vec![0.0; dim],
            refinement: Refinement::regularized(dim),
            max_abs: 0.0,
            row_max: vec![0.0; dim],
            factored: false,
            dual_regularization: STATIC_DUAL_REGULARIZATION,
        })
    }
}

impl KktSolver for FaerLdlt {
    fn new(pattern: &KktPattern) -> Result<Self, KktError> {
        Self::with_kind(pattern, FactorizationKind::Auto)
    }

    fn factor(&mut self, values: &[f64]) -> Result<Inertia, KktError> {
        if values.len() != self.pattern.nnz() {
            return Err(KktError::Dimension {
                what: "KKT values",
                got: values.len(),
                expected: self.pattern.nnz(),
            });
        }
        self.values.copy_from_slice(values);
        self.refinement.clear_shift();
        self.regularized.copy_from_slice(values);
        self.max_abs = row_max(&self.pattern, values, &mut self.row_max);
        for (i, &slot) in self.pattern.diag_slots().iter().enumerate() {
            self.regularized[slot] += if self.pattern.dual_rows()[i] {
                -self.dual_regularization
            } else {
                static_regularization(false)
            };
        }
        let matrix = SparseColMatRef::new(self.structure.as_ref(), &self.regularized);
        let stack = MemStack::new(&mut self.mem);
        let result = self.symbolic.factorize_numeric_ldlt(
            &mut self.l_values,
            matrix,
            Side::Upper,
            Default::default(),
            Par::Seq,
            stack,
            Default::default(),
        );
        match result {
            Ok(_) => {
                self.read_pivots();
                let inertia = self.count_inertia();
                self.factored = inertia.zero == 0;
                Ok(inertia)
            }
            Err(_) => {
                self.factored = false;
                Ok(Inertia {
                    positive: 0,
                    negative: 0,
                    zero: self.pattern.dim(),
                })
            }
        }
    }

    fn set_refinement_shift(&mut self, shift: &[f64]) -> Result<(), KktError> {
        self.refinement.set_shift(shift)
    }

    fn refinement_steps(&self) -> usize {
        self.refinement.steps()
    }

    fn set_dual_regularization(&mut self, delta: f64) {
        self.dual_regularization = delta;
        self.refinement.follow_regularization(delta);
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<f64, KktError> {
        let dim = self.pattern.dim();
        if rhs.len() != dim {
            return Err(KktError::Dimension {
                what: "KKT right-hand side",
                got: rhs.len(),
                expected: dim,
            });
        }
        if !self.factored {
            return Err(KktError::NotFactored);
        }
        let (symbolic, l_values, mem) = (&self.symbolic, &self.l_values, &mut self.mem);
        let ratio =
            self.refinement
                .solve(&self.pattern, &self.values, self.max_abs, rhs, &mut |v| {
                    backsolve(symbolic, l_values, mem, v)
                });
        Ok(ratio)
    }
}
