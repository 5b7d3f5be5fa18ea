//! Errors of the IPOPT backend: the problem or the options could not be handed to IPOPT.
//!
//! How a solve ended (converged, infeasible, …) is not an error; it is the
//! [`crate::solver::SolveStatus`] of the result.

use thiserror::Error;

/// Why a solve could not be started.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IpoptError {
    /// A setting of [`super::IpoptOptions`] or a raw option is invalid.
    #[error("invalid IPOPT option `{name}`: {reason}")]
    InvalidOption {
        /// The setting or IPOPT option name.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// IPOPT refused an option (unknown name, wrong type or value out of range).
    #[error(
        "IPOPT rejected option `{name}` = {value} (unknown name, wrong type or out of range; a numeric option's value needs a decimal point or an exponent, as in 1.0)"
    )]
    OptionRejected {
        /// IPOPT's option name.
        name: String,
        /// The value as it was given.
        value: String,
    },
    /// A dimension or number of nonzeros does not fit IPOPT's 32-bit `Index`.
    #[error("{what} = {value} does not fit IPOPT's 32-bit index")]
    TooLarge {
        /// Which count (`num_variables`, `jacobian nonzeros`, …).
        what: &'static str,
        /// Its value.
        value: usize,
    },
    /// A sparsity pattern of the NLP is malformed.
    #[error("{matrix} structure, entry {entry} at ({row}, {col}): {reason}")]
    InvalidStructure {
        /// `"jacobian"` or `"hessian"`.
        matrix: &'static str,
        /// Index of the entry in the pattern.
        entry: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A bound of the NLP is NaN, or a lower bound exceeds its upper bound.
    #[error("{kind} bound {index}: [{lower}, {upper}] is not a valid interval")]
    InvalidBounds {
        /// `"variable"` or `"constraint"`.
        kind: &'static str,
        /// Index of the variable or constraint.
        index: usize,
        /// The lower bound given.
        lower: f64,
        /// The upper bound given.
        upper: f64,
    },
    /// `CreateIpoptProblem` returned null.
    #[error("CreateIpoptProblem failed (n = {n}, m = {m}, jacobian nonzeros = {nele_jac})")]
    CreateFailed {
        /// Number of variables.
        n: usize,
        /// Number of constraints.
        m: usize,
        /// Number of Jacobian entries handed to IPOPT.
        nele_jac: usize,
    },
    /// IPOPT could not open the log file of [`super::IpoptOptions::output_file`].
    #[error("IPOPT could not open its output file {path}")]
    OutputFile {
        /// The path given.
        path: String,
    },
}
