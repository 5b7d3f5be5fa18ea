//! Errors of the interior-point solver: invalid options and inconsistent problems. All
//! numerical outcomes are statuses of a [`SolveResult`](crate::solver::SolveResult).

use thiserror::Error;

use super::kkt::KktError;

/// Why a solver could not be built or a solve could not start.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IpmError {
    /// An option is out of its admissible range.
    #[error("invalid option `{name}` = {value}: {reason}")]
    InvalidOption {
        /// The option's name (IPOPT's).
        name: &'static str,
        /// Its value as given.
        value: String,
        /// What it must satisfy.
        reason: &'static str,
    },
    /// The problem's dimensions differ from those the solver was built for, or a
    /// warm-start vector has the wrong length.
    #[error("dimension mismatch in {what}: got {got}, expected {expected}")]
    Dimension {
        /// Which quantity.
        what: &'static str,
        /// Its length or size.
        got: usize,
        /// What the problem implies.
        expected: usize,
    },
    /// A sparsity structure is invalid.
    #[error("invalid {what} structure: entry {index} at ({row}, {col}): {reason}")]
    Structure {
        /// `"Jacobian"` or `"Hessian"`.
        what: &'static str,
        /// Index of the entry in the triplet arrays.
        index: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// The problem's structure differs from the one the solver was built for.
    #[error("the {what} structure differs from the one the solver was built for")]
    StructureChanged {
        /// `"Jacobian"` or `"Hessian"`.
        what: &'static str,
    },
    /// A bound pair is inconsistent (lower > upper, or NaN).
    #[error("inconsistent {what} bounds at index {index}: lower {lower} > upper {upper}")]
    Bounds {
        /// `"variable"` or `"constraint"`.
        what: &'static str,
        /// Index of the variable or constraint.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// The KKT solver could not analyse the structure.
    #[error(transparent)]
    Kkt(#[from] KktError),
}
