//! What a solve returns, whichever backend ran it.

use serde::{Deserialize, Serialize};

/// How a solve ended. The names are those of the solution file (`solver.status`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolveStatus {
    /// Primal and dual residuals within their tolerances.
    Converged,
    /// The iteration limit was reached first.
    MaxIterations,
    /// The constraints could not be satisfied (restoration phase failed, or the iterate
    /// converged to a stationary point of the infeasibility).
    Infeasible,
    /// The iteration broke down: a factorization failed beyond repair, a step became too
    /// small, or the problem could not be evaluated.
    NumericalFailure,
}

impl SolveStatus {
    /// The name used in solution files and logs.
    pub fn as_str(self) -> &'static str {
        match self {
            SolveStatus::Converged => "converged",
            SolveStatus::MaxIterations => "max_iterations",
            SolveStatus::Infeasible => "infeasible",
            SolveStatus::NumericalFailure => "numerical_failure",
        }
    }
}

impl std::fmt::Display for SolveStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The final iterate of a solve and how good it is, in the sign convention of
/// [`crate::nlp`].
#[derive(Debug, Clone, PartialEq)]
pub struct SolveResult {
    /// How the solve ended.
    pub status: SolveStatus,
    /// Final primal point (n).
    pub x: Vec<f64>,
    /// Constraint multipliers y (m).
    pub y: Vec<f64>,
    /// Lower-bound multipliers z_L ≥ 0 (n; zero where there is no bound).
    pub z_lower: Vec<f64>,
    /// Upper-bound multipliers z_U ≥ 0 (n; zero where there is no bound).
    pub z_upper: Vec<f64>,
    /// Objective f(x) at the final point.
    pub objective: f64,
    /// Number of iterations taken.
    pub iterations: usize,
    /// Largest violation of any constraint or variable bound at `x` (unscaled, ∞-norm).
    pub max_constraint_violation: f64,
    /// ‖∇f + Jᵀy − z_L + z_U‖∞ at the final point (unscaled).
    pub dual_infeasibility: f64,
    /// Wall time of the solver call in seconds.
    pub solve_seconds: f64,
}
