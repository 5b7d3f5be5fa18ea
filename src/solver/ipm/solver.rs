//! The public solver: the core [`Iteration`] with its restoration phase, structure analysis
//! and memory in [`IpmSolver::new`], a solve in [`IpmSolver::solve`].

use std::time::Instant;

use super::IpmError;
use super::iteration::Iteration;
pub use super::iteration::WarmStart;
use super::kkt::{KktSolver, SparseLdl};
use super::log::{IterationRecord, StepKind};
use super::options::{IpmOptions, MuStrategy};
use super::problem::check_dim;
use super::restoration::Restoration;
use crate::solver::{Nlp, SolveResult, SolveStatus};

use super::iteration::Outcome;

/// The native primal-dual interior-point solver (IPOPT's algorithm, Wächter & Biegler
/// 2006) for any [`Nlp`], generic over the KKT linear solver: `IpmSolver` (default
/// [`SparseLdl`]), `IpmSolver<FaerLdlt>` (faer's general sparse LDLᵀ), `IpmSolver<AutoKkt>`
/// (the stage-structured [`BlockLdl`]) or `IpmSolver<PivotingFallback>` (`SparseLdl`, and
/// `BlockLdl` on the matrices where it breaks down).
///
/// [`FaerLdlt`]: super::kkt::FaerLdlt
/// [`AutoKkt`]: super::kkt::AutoKkt
/// [`BlockLdl`]: super::kkt::BlockLdl
/// [`PivotingFallback`]: super::kkt::PivotingFallback
///
/// Building it analyses the problem's structure and allocates all memory; each
/// [`solve`](IpmSolver::solve) reuses it. Only entering the restoration phase for the
/// first time allocates (the restoration problem's own solver, kept for later calls),
/// unless [`IpmOptions::preallocate_restoration`] has it built here too: then no iteration
/// allocates, restoration included.
#[derive(Debug)]
pub struct IpmSolver<K: KktSolver = SparseLdl> {
    core: Iteration<K>,
    restoration: Restoration<K>,
}

impl<K: KktSolver> IpmSolver<K> {
    /// Validates `options` and the structure of `nlp`, analyses the KKT structure and
    /// allocates all memory of a solve.
    ///
    /// # Errors
    /// [`IpmError`] for invalid options, inconsistent bounds, out-of-range or upper-
    /// triangular structure entries, or a failed symbolic analysis.
    pub fn new(nlp: &dyn Nlp, options: IpmOptions) -> Result<Self, IpmError> {
        let core = Iteration::new(nlp, options)?;
        let mut restoration = Restoration::new(&core.layout);
        if core.options.restoration && core.options.preallocate_restoration {
            restoration.prepare(nlp, &core.layout, &core.options)?;
        }
        Ok(Self { core, restoration })
    }

    /// The structure of the reduced KKT matrix (variables first, then constraints).
    pub fn kkt_pattern(&self) -> &super::kkt::KktPattern {
        &self.core.asm.pattern
    }

    /// The options in use.
    pub fn options(&self) -> &IpmOptions {
        &self.core.options
    }

    /// Replaces the options (validated) for the following solves.
    ///
    /// # Errors
    /// [`IpmError::InvalidOption`].
    pub fn set_options(&mut self, options: IpmOptions) -> Result<(), IpmError> {
        self.core.set_options(options)
    }

    /// Solves `nlp` (which must have the structure the solver was built for) from its
    /// initial point or from `warm`, handing every iteration's record to `callback`.
    ///
    /// # Errors
    /// [`IpmError`] only if `nlp` or `warm` does not match the solver's dimensions and
    /// structure, or the bounds are inconsistent; every numerical outcome is a
    /// [`SolveStatus`] of the returned result, which always holds the final iterate.
    pub fn solve(
        &mut self,
        nlp: &dyn Nlp,
        warm: Option<WarmStart<'_>>,
        callback: Option<&mut dyn FnMut(&IterationRecord)>,
    ) -> Result<SolveResult, IpmError> {
        let start = Instant::now();
        let core = &mut self.core;
        core.layout.refresh(nlp)?;
        if let Some(w) = &warm {
            check_dim("warm start x", w.x.len(), core.layout.n)?;
            if let Some(y) = w.y {
                check_dim("warm start y", y.len(), core.layout.m)?;
            }
            if let Some(z) = w.z_lower {
                check_dim("warm start z_lower", z.len(), core.layout.n)?;
            }
            if let Some(z) = w.z_upper {
                check_dim("warm start z_upper", z.len(), core.layout.n)?;
            }
            if let Some(v) = w.v_lower {
                check_dim("warm start v_lower", v.len(), core.layout.m)?;
            }
            if let Some(v) = w.v_upper {
                check_dim("warm start v_upper", v.len(), core.layout.m)?;
            }
        }
        let mut noop = |_: &IterationRecord| {};
        let callback: &mut dyn FnMut(&IterationRecord) = match callback {
            Some(c) => c,
            None => &mut noop,
        };
        let (mut outcome, mut iterations) =
            core.run(nlp, warm, callback, None, 0, &mut self.restoration);
        if outcome == Outcome::Infeasible
            && core.options.monotone_restart
            && core.options.mu_strategy == MuStrategy::Adaptive
            && core.ws.it.bound_count() > 0
            && iterations < core.options.max_iter
        {
            // The same start once more with the monotone rule, in the iterations left; its
            // first record (the starting point) is marked as the restart.
            let options = core.options.clone();
            core.set_options(IpmOptions {
                mu_strategy: MuStrategy::Monotone,
                max_iter: options.max_iter - iterations,
                ..options.clone()
            })?;
            let offset = iterations;
            let mut marked = |r: &IterationRecord| {
                if r.iter == offset && r.step_kind == StepKind::Initial {
                    callback(&IterationRecord {
                        step_kind: StepKind::Restart,
                        ..*r
                    });
                } else {
                    callback(r);
                }
            };
            let (again, used) =
                core.run(nlp, warm, &mut marked, None, offset, &mut self.restoration);
            core.set_options(options)?;
            outcome = again;
            iterations += used;
        }
        let status = match outcome {
            Outcome::Converged => SolveStatus::Converged,
            Outcome::MaxIterations => SolveStatus::MaxIterations,
            Outcome::Infeasible | Outcome::RestorationNeeded => SolveStatus::Infeasible,
            Outcome::NumericalFailure | Outcome::Stopped => SolveStatus::NumericalFailure,
        };
        Ok(core.result(status, iterations, start.elapsed().as_secs_f64()))
    }
}
