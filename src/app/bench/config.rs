//! What a benchmark run measures: the tasks, the solvers, the repetitions and the scaling
//! study, and why a configuration or a run can fail.

use crate::app::pipeline::{Backend, LinearSolver, SolveError};
use crate::ocp::Task;

/// An NLP backend that the benchmark can run, with its default options.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// The native interior-point method, [`crate::solver::ipm`] (`native-ipm`).
    Native,
    /// The system IPOPT library, [`crate::solver::ipopt`] (`ipopt`, cargo feature `ipopt`).
    #[cfg(feature = "ipopt")]
    Ipopt,
}

impl Solver {
    /// Every backend this build contains: the native one, and IPOPT with the feature.
    pub fn available() -> Vec<Solver> {
        vec![
            Solver::Native,
            #[cfg(feature = "ipopt")]
            Solver::Ipopt,
        ]
    }

    /// The backend's name as in solution files (`native-ipm`, `ipopt`).
    pub fn name(self) -> &'static str {
        self.backend(None, LinearSolver::default()).name()
    }

    /// The backend with the options `hopper solve` uses by default (IPOPT silent), except
    /// the iteration limit where `max_iter` is given and the native solver's KKT solver
    /// `linear` (IPOPT ignores it).
    pub fn backend(self, max_iter: Option<usize>, linear: LinearSolver) -> Backend {
        match self {
            Solver::Native => {
                let defaults = crate::app::pipeline::default_native_options();
                Backend::Native(
                    crate::solver::ipm::IpmOptions {
                        max_iter: max_iter.unwrap_or(defaults.max_iter),
                        ..defaults
                    },
                    linear,
                )
            }
            #[cfg(feature = "ipopt")]
            Solver::Ipopt => {
                let defaults = crate::app::pipeline::default_ipopt_options();
                let max_iter = max_iter.map_or(defaults.max_iter, |limit| {
                    u32::try_from(limit).unwrap_or(u32::MAX)
                });
                Backend::Ipopt(crate::solver::ipopt::IpoptOptions {
                    max_iter,
                    ..defaults
                })
            }
        }
    }
}

/// The scaling study: the vertical hop stretched by each factor
/// ([`crate::ocp::tasks::stretched_vertical_hop`]: 75·factor knots, h = 0.01 s / factor, the
/// same motion).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScalingConfig {
    /// Stretch factors, each ≥ 1 (1 is the paper's 75-knot hop).
    pub factors: Vec<usize>,
    /// Timed solves per factor and solver (≥ 1); the first also measures memory.
    pub repeat: usize,
}

impl Default for ScalingConfig {
    /// Factors 1, 4, 16, 64 (75, 300, 1,200 and 4,800 knots), 3 solves each.
    fn default() -> Self {
        Self {
            factors: vec![1, 4, 16, 64],
            repeat: 3,
        }
    }
}

/// A whole benchmark run.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchConfig {
    /// The tasks of the timing table (may be empty).
    pub tasks: Vec<Task>,
    /// The solvers, in the order of the tables (at least one).
    pub solvers: Vec<Solver>,
    /// Timed solves per task and solver (≥ 1); the table reports their median.
    pub repeat: usize,
    /// The scaling study, or `None` to skip it.
    pub scaling: Option<ScalingConfig>,
    /// Iteration limit of every solve; `None` keeps each solver's default (3000).
    pub max_iter: Option<usize>,
    /// The native solver's KKT solver (default: by the transcription and the inequalities).
    pub linear_solver: LinearSolver,
}

impl BenchConfig {
    /// Checks the counts: at least one solver, `repeat` ≥ 1, `max_iter` ≥ 1, scaling factors
    /// and repeat ≥ 1, and at least one task or scaling factor to measure.
    ///
    /// # Errors
    /// [`BenchError::InvalidConfig`] naming the field.
    pub fn validate(&self) -> Result<(), BenchError> {
        let invalid = |field: &'static str, reason: &str| BenchError::InvalidConfig {
            field,
            reason: reason.to_string(),
        };
        if self.solvers.is_empty() {
            return Err(invalid("solvers", "at least one solver is needed"));
        }
        if self.repeat == 0 {
            return Err(invalid("repeat", "must be at least 1"));
        }
        if self.max_iter == Some(0) {
            return Err(invalid("max_iter", "must be at least 1"));
        }
        if let Some(scaling) = &self.scaling {
            if scaling.repeat == 0 {
                return Err(invalid("scaling.repeat", "must be at least 1"));
            }
            if scaling.factors.contains(&0) {
                return Err(invalid(
                    "scaling.factors",
                    "every factor must be at least 1",
                ));
            }
        }
        let scaling_rows = self.scaling.as_ref().map_or(0, |s| s.factors.len());
        if self.tasks.is_empty() && scaling_rows == 0 {
            return Err(invalid(
                "tasks",
                "nothing to measure: no task and no scaling factor",
            ));
        }
        Ok(())
    }
}

/// Why a benchmark could not be run. A solve that ends without converging is not an error;
/// its status is in the report.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// A field of [`BenchConfig`] is invalid.
    #[error("invalid benchmark setting `{field}`: {reason}")]
    InvalidConfig {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// A task cannot be transcribed.
    #[error(transparent)]
    Task(#[from] crate::ocp::OcpError),
    /// A solve could not be carried out (invalid task, rejected options).
    #[error("{task} with {solver}: {source}")]
    Solve {
        /// The task's name.
        task: String,
        /// The solver's name.
        solver: &'static str,
        /// What failed.
        #[source]
        source: SolveError,
    },
}
