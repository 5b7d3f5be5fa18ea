//! The linear algebra of one interior-point iteration: the symmetric indefinite KKT
//! matrix, its fixed sparsity structure, and the solvers that factor it and report its
//! inertia.
//!
//! The matrix the algorithm factors is the reduced primal-dual system
//!
//! ```text
//!     [ W + Σ_x + δ_w I      Jᵀ   ] [ Δx ]     [ r_x ]
//!     [        J           −D_c   ] [ Δy ]  = −[ r_c ]
//! ```
//!
//! of dimension n + m (slacks of inequality constraints are eliminated, they add the
//! positive diagonal `D_c`). Its inertia must be (n, m, 0) for the step to be a descent
//! direction of the barrier problem; the inertia correction of the algorithm perturbs
//! `δ_w` and `D_c` until it is.
//!
//! - [`pattern`]: [`KktPattern`], the upper-triangular CSC structure and the scatter map
//!   from coordinate entries to value slots, built once.
//! - [`faer_ldlt`]: [`FaerLdlt`], a [`KktSolver`] on faer's sparse LDLᵀ (AMD ordering).
//! - [`sparse_ldl`]: [`SparseLdl`], an up-looking sparse LDLᵀ whose symbolic work (AMD
//!   ordering, elimination tree, row patterns of L) is all done once: several times faster
//!   than faer's on the very sparse KKT matrices of stage-structured problems.
//! - [`block_ldl`]: [`BlockLdl`], a block LDLᵀ over the time stages of a pattern with
//!   stages ([`KktPattern::with_stages`]): the block-tridiagonal recursion
//!   `S_k = A_kk − B_k S_{k−1}⁻¹ B_kᵀ` with every `S_k` factored densely by Bunch–Kaufman
//!   pivoting.
//! - [`auto`]: [`AutoKkt`], [`BlockLdl`] when the pattern has a valid stage structure and
//!   [`SparseLdl`] otherwise.
//! - [`fallback`]: [`PivotingFallback`], [`SparseLdl`], and [`BlockLdl`] on the matrices
//!   where `SparseLdl`'s fixed order meets a zero pivot.
//! - [`lu_solve`]: [`LuSolve`], `PivotingFallback`'s inertia and the directions of a sparse
//!   LU with partial pivoting (faer) of the unregularized matrix.
//! - [`balanced`]: [`BalancedLdl`], `SparseLdl`'s inertia and directions, and the directions
//!   of the matrices with a Hessian perturbation δ_w from a Ruiz-balanced `SparseLdl`.

pub mod auto;
pub mod balanced;
pub mod block_ldl;
pub mod faer_ldlt;
pub mod fallback;
pub mod lu_solve;
pub mod pattern;
mod refine;
pub mod sparse_ldl;

pub use auto::AutoKkt;
pub use balanced::BalancedLdl;
pub use block_ldl::BlockLdl;
pub use faer_ldlt::{FactorizationKind, FaerLdlt};
pub use fallback::PivotingFallback;
pub use lu_solve::LuSolve;
pub use pattern::KktPattern;
pub use refine::STATIC_DUAL_REGULARIZATION;
pub use sparse_ldl::SparseLdl;

use thiserror::Error;

/// The inertia of a symmetric matrix: how many eigenvalues are positive, negative and
/// (numerically) zero. By Sylvester's law it equals the signs of the pivots of any
/// LDLᵀ factorization.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Inertia {
    /// Number of positive eigenvalues.
    pub positive: usize,
    /// Number of negative eigenvalues.
    pub negative: usize,
    /// Number of zero eigenvalues (pivots that vanished or were too small to trust).
    pub zero: usize,
}

/// A failure of a KKT solver that the algorithm cannot repair by regularization.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum KktError {
    /// The symbolic analysis (ordering, elimination tree) failed.
    #[error("symbolic analysis of the KKT matrix failed: {0}")]
    Analysis(String),
    /// Workspace could not be allocated.
    #[error("could not allocate the KKT workspace: {0}")]
    OutOfMemory(String),
    /// A coordinate entry lies outside the matrix.
    #[error("entry {index} at ({row}, {col}) lies outside the {dim} × {dim} matrix")]
    EntryOutOfRange {
        /// Index of the entry.
        index: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// The matrix dimension.
        dim: usize,
    },
    /// `solve` was called without a successful `factor`.
    #[error("the KKT matrix has no valid factorization (singular or not factored)")]
    NotFactored,
    /// A value array or right-hand side of the wrong length was passed.
    #[error("{what} has length {got}, expected {expected}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The length the pattern implies.
        expected: usize,
    },
}

/// A direct solver for symmetric quasi-definite-or-indefinite KKT matrices of one fixed
/// sparsity structure.
///
/// The structure is analysed once in [`KktSolver::new`] (fill-reducing ordering, symbolic
/// factorization, workspace); afterwards [`factor`](KktSolver::factor) and
/// [`solve`](KktSolver::solve) allocate nothing.
pub trait KktSolver: Sized + std::fmt::Debug {
    /// Analyses the structure of `pattern` and allocates all memory.
    ///
    /// # Errors
    /// [`KktError::Analysis`] or [`KktError::OutOfMemory`].
    fn new(pattern: &KktPattern) -> Result<Self, KktError>;

    /// Factors the matrix whose values, in the slot order of the pattern, are `values`
    /// (length [`KktPattern::nnz`]) and returns its inertia. A matrix found singular
    /// reports `zero > 0`; it may then not be solved with.
    ///
    /// # Errors
    /// [`KktError::Dimension`] if `values` has the wrong length.
    fn factor(&mut self, values: &[f64]) -> Result<Inertia, KktError>;

    /// Solves `K v = rhs` in place with the last factorization, refining iteratively
    /// against the matrix passed to [`factor`](KktSolver::factor). Returns the final
    /// relative residual `‖rhs − K v‖∞ / (‖rhs‖∞ + ‖K‖_max ‖v‖∞)`.
    ///
    /// # Errors
    /// [`KktError::NotFactored`] after a failed factorization, [`KktError::Dimension`].
    fn solve(&mut self, rhs: &mut [f64]) -> Result<f64, KktError>;

    /// The iterative-refinement steps of the last [`solve`](KktSolver::solve): the
    /// substitutions through the factor after the first one (0 for a solver that does not
    /// refine).
    fn refinement_steps(&self) -> usize {
        0
    }

    /// Replaces the static regularization δ_d subtracted from the diagonal of the dual block
    /// before every factorization (default [`STATIC_DUAL_REGULARIZATION`], on the
    /// equilibrated matrix where the solver equilibrates; `delta` ≥ 0). Refinement removes
    /// it from the solutions as far as it converges, which it does not once δ_d exceeds the
    /// smallest eigenvalues of the dual block. A solver without static regularization
    /// ignores it.
    fn set_dual_regularization(&mut self, delta: f64) {
        let _ = delta;
    }

    /// Makes later [`solve`](KktSolver::solve)s refine against `K + diag(shift)` instead of
    /// the factored `K` (the factorization then only preconditions): a regularization that
    /// the factorization needed is kept out of the solution where refinement can remove it.
    /// `shift` has the matrix's dimension; all zeros restores the default, and so does every
    /// [`factor`](KktSolver::factor).
    ///
    /// # Errors
    /// [`KktError::Dimension`] if `shift` has the wrong length.
    fn set_refinement_shift(&mut self, shift: &[f64]) -> Result<(), KktError>;

    /// Tells the solver the Hessian perturbation δ_w (≥ 0) that the inertia correction
    /// added to the primal diagonal of the matrix of the next [`factor`](KktSolver::factor),
    /// for solvers that choose how to solve by it. The default ignores it.
    fn set_hessian_perturbation(&mut self, delta_w: f64) {
        let _ = delta_w;
    }

    /// Builds now what the solver would otherwise build on demand, at the first matrix it
    /// cannot factor by its first method (the pivoting factorization of
    /// [`PivotingFallback`]), so that no later call allocates. The default has nothing to
    /// build.
    ///
    /// # Errors
    /// [`KktError::OutOfMemory`] (or an analysis error) from what it builds.
    fn prepare_fallback(&mut self) -> Result<(), KktError> {
        Ok(())
    }
}
