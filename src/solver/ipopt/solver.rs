//! [`IpoptSolver`]: hands an [`Nlp`] to IPOPT and checks what comes back.

use std::sync::{Mutex, PoisonError};
use std::time::Instant;

use super::callbacks::CallbackContext;
use super::error::IpoptError;
use super::ffi::Index;
use super::options::IpoptOptions;
use super::problem::{Bounds, Iterate, Problem};
use super::recheck::residuals_or_infinite;
use super::status::{ApplicationReturnStatus, Verification, map_status};
use crate::solver::{Nlp, SolveResult, SparsityPattern};

/// Serializes IPOPT solves within the process: MUMPS is not thread-safe, and Ipopt 3.11
/// (unlike 3.14 and later) does not serialize its calls to MUMPS itself.
static IPOPT_LOCK: Mutex<()> = Mutex::new(());

/// A solve's result together with what only IPOPT can tell.
#[derive(Debug, Clone, PartialEq)]
pub struct IpoptOutcome {
    /// The result in the backend-independent form; its status is mapped as the
    /// [`status`](super::status) module documents.
    pub result: SolveResult,
    /// IPOPT's own return status.
    pub ipopt_status: ApplicationReturnStatus,
    /// Largest wrong-signed part of a multiplier at the final point (units of ∇f): a
    /// negative bound multiplier, or a constraint multiplier pushing against a side
    /// without a bound. ∞ if the point could not be evaluated.
    pub multiplier_sign_violation: f64,
    /// Largest complementarity product multiplier × distance to its bound at the final
    /// point (units of f). ∞ if the point could not be evaluated.
    pub complementarity: f64,
    /// The first failed evaluation (an [`EvalError`](crate::solver::EvalError) or a panic
    /// of the NLP) during the solve or at the final point. IPOPT recovers from failures
    /// at trial points by shortening the step, so a message here does not by itself mean
    /// that the solve failed.
    pub evaluation_failure: Option<String>,
}

/// The IPOPT backend with fixed settings; it can solve any number of problems.
#[derive(Debug, Clone, PartialEq)]
pub struct IpoptSolver {
    options: IpoptOptions,
}

impl IpoptSolver {
    /// A solver with the given settings.
    ///
    /// # Errors
    /// [`IpoptError::InvalidOption`] if a setting is invalid
    /// ([`IpoptOptions::validate`]).
    pub fn new(options: IpoptOptions) -> Result<Self, IpoptError> {
        options.validate()?;
        Ok(Self { options })
    }

    /// The settings.
    pub fn options(&self) -> &IpoptOptions {
        &self.options
    }

    /// Solves `nlp` from its initial point. See [`solve_detailed`](Self::solve_detailed).
    ///
    /// # Errors
    /// As [`solve_detailed`](Self::solve_detailed).
    pub fn solve(&self, nlp: &dyn Nlp) -> Result<SolveResult, IpoptError> {
        self.solve_detailed(nlp).map(|outcome| outcome.result)
    }

    /// Solves `nlp` from its initial point and reports IPOPT's status and the checks of
    /// the final point besides the result.
    ///
    /// The status is `Converged` only when IPOPT reports success and the final point
    /// meets `constr_viol_tol`, `dual_inf_tol` (also for the multiplier signs) and
    /// `compl_inf_tol` of the options in this crate's own unscaled measures.
    /// `solve_seconds` is the wall time from the moment this call holds the process-wide
    /// IPOPT lock (solves are serialized, see below) to the end of the checks: problem
    /// creation, options, the solve and the verification.
    ///
    /// Concurrent calls from several threads are safe; they run one after the other.
    /// A panic of the NLP inside a callback is caught and treated as a failed evaluation.
    ///
    /// # Errors
    /// [`IpoptError`] if the problem's patterns, bounds or sizes cannot be handed to IPOPT,
    /// if IPOPT rejects an option or cannot open the output file, or if
    /// `CreateIpoptProblem` fails. How the solve itself ended is the result's status.
    pub fn solve_detailed(&self, nlp: &dyn Nlp) -> Result<IpoptOutcome, IpoptError> {
        let _serialized = IPOPT_LOCK.lock().unwrap_or_else(PoisonError::into_inner);
        let start = Instant::now();
        let n = nlp.num_variables();
        let m = nlp.num_constraints();

        let mut bounds = Bounds {
            x_lower: vec![0.0; n],
            x_upper: vec![0.0; n],
            g_lower: vec![0.0; m],
            g_upper: vec![0.0; m],
        };
        nlp.variable_bounds(&mut bounds.x_lower, &mut bounds.x_upper);
        nlp.constraint_bounds(&mut bounds.g_lower, &mut bounds.g_upper);
        check_bounds("variable", &bounds.x_lower, &bounds.x_upper)?;
        check_bounds("constraint", &bounds.g_lower, &bounds.g_upper)?;

        let jacobian = nlp.jacobian_structure();
        check_pattern("jacobian", &jacobian, m, n, false)?;
        let mut jacobian_indices = to_indices(&jacobian)?;
        if m > 0 && jacobian.is_empty() {
            // CreateIpoptProblem refuses nele_jac = 0 when m > 0: one explicit zero.
            jacobian_indices.0.push(0);
            jacobian_indices.1.push(0);
        }
        let hessian = nlp.hessian_structure();
        check_pattern("hessian", &hessian, n, n, true)?;
        let hessian_indices = to_indices(&hessian)?;

        let nele_jac = jacobian_indices.0.len();
        let nele_hess = hessian_indices.0.len();
        let mut problem = Problem::create(&mut bounds, nele_jac, nele_hess)?;
        for option in self.options.ipopt_options() {
            problem.set_option(&option)?;
        }
        if let Some(path) = &self.options.output_file {
            let path = path.to_str().ok_or_else(|| IpoptError::OutputFile {
                path: path.display().to_string(),
            })?;
            problem.open_output_file(path, self.options.file_print_level)?;
        }

        let context = CallbackContext::new(nlp, jacobian_indices, jacobian.len(), hessian_indices);
        let mut iterate = Iterate {
            x: vec![0.0; n],
            y: vec![0.0; m],
            z_lower: vec![0.0; n],
            z_upper: vec![0.0; n],
        };
        nlp.initial_point(&mut iterate.x);
        let ipopt_status = ApplicationReturnStatus::from_raw(problem.solve(&mut iterate, &context));
        drop(problem);

        let (residuals, final_failure) =
            residuals_or_infinite(nlp, &bounds, &jacobian, &mut iterate);
        let options = &self.options;
        let feasible = residuals.max_constraint_violation <= options.constr_viol_tol;
        let verification = Verification {
            feasible,
            optimal: feasible
                && final_failure.is_none()
                && residuals.dual_infeasibility <= options.dual_inf_tol
                && residuals.multiplier_sign_violation <= options.dual_inf_tol
                && residuals.complementarity <= options.compl_inf_tol,
        };
        let status = map_status(ipopt_status, verification);
        let evaluation_failure = context.take_failure().or(final_failure);
        let iterations = context.iterations();

        Ok(IpoptOutcome {
            result: SolveResult {
                status,
                x: iterate.x,
                y: iterate.y,
                z_lower: iterate.z_lower,
                z_upper: iterate.z_upper,
                objective: residuals.objective,
                iterations,
                max_constraint_violation: residuals.max_constraint_violation,
                dual_infeasibility: residuals.dual_infeasibility,
                solve_seconds: start.elapsed().as_secs_f64(),
            },
            ipopt_status,
            multiplier_sign_violation: residuals.multiplier_sign_violation,
            complementarity: residuals.complementarity,
            evaluation_failure,
        })
    }
}

/// Solves `nlp` with IPOPT: `IpoptSolver::new(options.clone())?.solve(nlp)`.
///
/// # Errors
/// As [`IpoptSolver::new`] and [`IpoptSolver::solve_detailed`].
pub fn solve_ipopt(nlp: &dyn Nlp, options: &IpoptOptions) -> Result<SolveResult, IpoptError> {
    IpoptSolver::new(options.clone())?.solve(nlp)
}

fn check_bounds(kind: &'static str, lower: &[f64], upper: &[f64]) -> Result<(), IpoptError> {
    for (index, (&lower, &upper)) in lower.iter().zip(upper).enumerate() {
        let ordered = matches!(
            lower.partial_cmp(&upper),
            Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
        );
        if !ordered || lower == f64::INFINITY || upper == f64::NEG_INFINITY {
            return Err(IpoptError::InvalidBounds {
                kind,
                index,
                lower,
                upper,
            });
        }
    }
    Ok(())
}

fn check_pattern(
    matrix: &'static str,
    pattern: &SparsityPattern,
    rows: usize,
    cols: usize,
    lower_triangle: bool,
) -> Result<(), IpoptError> {
    if pattern.rows.len() != pattern.cols.len() {
        return Err(IpoptError::InvalidStructure {
            matrix,
            entry: pattern.rows.len().min(pattern.cols.len()),
            row: pattern.rows.len(),
            col: pattern.cols.len(),
            reason: "rows and cols have different lengths (shown as row, col)",
        });
    }
    for (entry, (&row, &col)) in pattern.rows.iter().zip(&pattern.cols).enumerate() {
        let reason = if row >= rows {
            "row out of range"
        } else if col >= cols {
            "column out of range"
        } else if lower_triangle && row < col {
            "entry above the diagonal (the Hessian pattern must be the lower triangle)"
        } else {
            continue;
        };
        return Err(IpoptError::InvalidStructure {
            matrix,
            entry,
            row,
            col,
            reason,
        });
    }
    Ok(())
}

fn to_indices(pattern: &SparsityPattern) -> Result<(Vec<Index>, Vec<Index>), IpoptError> {
    let convert = |values: &[usize]| {
        values
            .iter()
            .map(|&value| {
                Index::try_from(value).map_err(|_| IpoptError::TooLarge {
                    what: "sparsity index",
                    value,
                })
            })
            .collect::<Result<Vec<_>, _>>()
    };
    let mut rows = convert(&pattern.rows)?;
    let mut cols = convert(&pattern.cols)?;
    // Room for the one padding entry a constant Jacobian may need.
    rows.reserve_exact(1);
    cols.reserve_exact(1);
    Ok((rows, cols))
}
