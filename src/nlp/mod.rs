//! The seam between a problem and a solver: a smooth nonlinear program in the form of
//! IPOPT's TNLP,
//!
//! ```text
//!     minimize    f(x)                 x ∈ Rⁿ
//!     subject to  g_L ≤ g(x) ≤ g_U     g: Rⁿ → Rᵐ
//!                 x_L ≤ x    ≤ x_U
//! ```
//!
//! An equality constraint has `g_L = g_U`; a missing bound is `±f64::INFINITY`.
//! The sign convention of the multipliers, shared by every backend, is that of the
//! Lagrangian
//!
//! ```text
//!     L(x, y, z_L, z_U) = f(x) + yᵀ g(x) − z_Lᵀ (x − x_L) + z_Uᵀ (x − x_U),   z_L, z_U ≥ 0,
//! ```
//!
//! so the dual residual at a solution is `∇f + J_gᵀ y − z_L + z_U = 0`.
//!
//! Sparse matrices are given in coordinate (triplet) form: a structure (row and column of
//! every entry, fixed for the life of the problem) and values filled in place in the same
//! order. Entries that share a position are summed. The Hessian of the Lagrangian is given
//! by its lower triangle only (`row ≥ col`).

pub mod result;

pub use result::{SolveResult, SolveStatus};

use std::borrow::Cow;
use thiserror::Error;

/// A failure to evaluate the problem at a point (for instance a non-finite value).
/// Solvers treat it as a rejected trial point where they can, or stop with
/// [`SolveStatus::NumericalFailure`].
#[derive(Debug, Clone, PartialEq, Error)]
#[error("NLP evaluation failed: {0}")]
pub struct EvalError(pub String);

/// The row and column indices of the entries of a sparse matrix in coordinate form.
///
/// Entry `i` sits at `(rows[i], cols[i])`; both vectors have the same length. Duplicates
/// are allowed and mean summation.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SparsityPattern {
    /// Row index of every entry (0-based).
    pub rows: Vec<usize>,
    /// Column index of every entry (0-based).
    pub cols: Vec<usize>,
}

impl SparsityPattern {
    /// An empty pattern with room for `capacity` entries.
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            rows: Vec::with_capacity(capacity),
            cols: Vec::with_capacity(capacity),
        }
    }

    /// Appends the entry at `(row, col)` and returns its index in the value array.
    pub fn push(&mut self, row: usize, col: usize) -> usize {
        self.rows.push(row);
        self.cols.push(col);
        self.rows.len() - 1
    }

    /// Number of entries (with duplicates).
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether the pattern has no entries.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
}

/// The time-stage structure of a stage-interleaved NLP (an optimal control problem over
/// knots): the stage of every variable and of every constraint.
///
/// Conventions: stages are numbered `0, 1, …, K − 1` in time order (stage k is knot k of a
/// transcription); `variable_stage[j]` is the stage of variable `j` (length
/// [`Nlp::num_variables`]) and `constraint_stage[i]` that of constraint row `i` (length
/// [`Nlp::num_constraints`]). A constraint that links stage k to stage k + 1 belongs to
/// stage k (its earlier stage). The structure is useful to a KKT solver when every entry of
/// the Jacobian and of the Hessian of the Lagrangian couples stages at most one apart: the
/// KKT matrix is then block tridiagonal over the stages. Nothing here checks that; a solver
/// that relies on it must (the solver's block-tridiagonal factorization does).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct StageStructure {
    /// Stage index of every variable (length n).
    pub variable_stage: Vec<usize>,
    /// Stage index of every constraint row (length m).
    pub constraint_stage: Vec<usize>,
}

impl StageStructure {
    /// Number of stages `K` (one more than the largest stage index; 0 if there is no
    /// variable and no constraint).
    pub fn num_stages(&self) -> usize {
        self.variable_stage
            .iter()
            .chain(&self.constraint_stage)
            .max()
            .map_or(0, |&s| s + 1)
    }

    /// The stage of every row of the reduced KKT matrix `[[W, Jᵀ], [J, −D]]` (variables
    /// first, then constraints): `variable_stage` followed by `constraint_stage`, the form
    /// the solver's stage-structured KKT pattern takes.
    pub fn kkt_stages(&self) -> Vec<usize> {
        self.variable_stage
            .iter()
            .chain(&self.constraint_stage)
            .copied()
            .collect()
    }
}

/// A smooth nonlinear program with exact first and second derivatives.
///
/// All slices passed in have the lengths the dimensions imply: `x` has
/// [`num_variables`](Nlp::num_variables) entries, constraint vectors and `y` have
/// [`num_constraints`](Nlp::num_constraints), value arrays have the length of the matching
/// structure. Evaluation takes `&self`: a problem holds no state that changes while it is
/// solved, so that one problem can be solved many times (warm starts, benchmarks).
pub trait Nlp {
    /// Number of decision variables n.
    fn num_variables(&self) -> usize;

    /// Number of constraints m (equalities and inequalities together).
    fn num_constraints(&self) -> usize;

    /// Fills the variable bounds `x_L` and `x_U` (`±f64::INFINITY` where there is none).
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]);

    /// Fills the constraint bounds `g_L` and `g_U` (equal for an equality constraint).
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]);

    /// Fills the initial guess of the primal variables.
    fn initial_point(&self, x: &mut [f64]);

    /// The objective f(x).
    fn objective(&self, x: &[f64]) -> Result<f64, EvalError>;

    /// The gradient ∇f(x), dense, into `grad`.
    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError>;

    /// The constraint values g(x) into `g`.
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError>;

    /// The structure of the constraint Jacobian ∂g/∂x (m × n), fixed for the problem's life:
    /// borrowed where the problem keeps it (the solvers ask for it on every solve), owned
    /// where it is built on demand.
    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern>;

    /// The values of the constraint Jacobian at `x`, in the order of
    /// [`jacobian_structure`](Nlp::jacobian_structure).
    fn jacobian_values(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError>;

    /// The structure of the lower triangle (`row ≥ col`) of the Hessian of the Lagrangian
    /// (n × n), fixed for the problem's life; borrowed or owned as the Jacobian's.
    fn hessian_structure(&self) -> Cow<'_, SparsityPattern>;

    /// The values of `σ ∇²f(x) + Σᵢ yᵢ ∇²gᵢ(x)` (lower triangle), in the order of
    /// [`hessian_structure`](Nlp::hessian_structure). `objective_factor` is σ.
    fn hessian_values(
        &self,
        x: &[f64],
        objective_factor: f64,
        y: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError>;

    /// The stage of every variable and constraint if the problem is stage-interleaved
    /// (see [`StageStructure`] for the conventions), for structure-exploiting linear
    /// algebra. The default is `None`: no structure known.
    fn stage_structure(&self) -> Option<StageStructure> {
        None
    }
}
