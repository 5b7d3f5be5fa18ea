//! The interior-point solver: structure analysis and memory in [`IpmSolver::new`], the
//! iteration in [`IpmSolver::solve`]. The iteration's parts live beside it, each an `impl`
//! block of [`IpmSolver`] on its own concern: `init` (the starting point), `direction`
//! (KKT assembly, inertia correction, the step), `line_search` (filter, second-order
//! corrections, fraction to the boundary) and `restoration` (the feasibility restoration
//! phase); the memory is `workspace`, the constants `constants`.

use std::time::Instant;

use super::IpmError;
use super::algebra::{all_finite, inf_norm};
use super::assembly::KktAssembly;
use super::iterate::Iterate;
use super::kkt::{KktSolver, SparseLdl};
use super::log::{IterationRecord, StepKind};
use super::options::{IpmOptions, MuStrategy};
use super::problem::{Layout, RowKind, check_dim};
use super::residuals::{Errors, bound_violation, complementarity, constraint_residual};
use super::restoration::RestorationBuffers;
use super::workspace::{State, Workspace};
use crate::solver::{Nlp, SolveResult, SolveStatus};

/// A starting point for a re-solve, in the sign convention of [`crate::nlp`].
/// Slices have the problem's lengths (x, z: n; y: m). Missing multipliers are estimated as
/// in a cold start.
#[derive(Debug, Clone, Copy)]
pub struct WarmStart<'a> {
    /// Primal starting point (pushed into the bounds by `warm_start_bound_push`).
    pub x: &'a [f64],
    /// Constraint multipliers y.
    pub y: Option<&'a [f64]>,
    /// Lower-bound multipliers z_L (n, entries without a bound are ignored).
    pub z_lower: Option<&'a [f64]>,
    /// Upper-bound multipliers z_U (n, entries without a bound are ignored).
    pub z_upper: Option<&'a [f64]>,
}

/// A stop test asked after every accepted step with the layout, the iterate and g(x).
pub(crate) type StopHook<'a> = dyn FnMut(&Layout, &Iterate, &[f64]) -> bool + 'a;

/// How the core iteration ended (the restoration phase needs more than [`SolveStatus`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Outcome {
    Converged,
    MaxIterations,
    Infeasible,
    NumericalFailure,
    /// The caller's stop test accepted the iterate (restoration succeeded).
    Stopped,
    /// Restoration was needed but is switched off (inside the restoration phase).
    RestorationNeeded,
}

/// The native primal-dual interior-point solver (IPOPT's algorithm, Wächter & Biegler
/// 2006) for any [`Nlp`], generic over the KKT linear solver: `IpmSolver` (default
/// [`SparseLdl`]) or `IpmSolver<FaerLdlt>` (faer's general sparse LDLᵀ).
///
/// [`FaerLdlt`]: super::kkt::FaerLdlt
///
/// Building it analyses the problem's structure and allocates all memory; each
/// [`solve`](IpmSolver::solve) reuses it. Only entering the restoration phase for the
/// first time allocates (the restoration problem's own solver, kept for later calls),
/// unless [`IpmOptions::preallocate_restoration`] has it built here too: then no iteration
/// allocates, restoration included.
#[derive(Debug)]
pub struct IpmSolver<K: KktSolver = SparseLdl> {
    pub(crate) options: IpmOptions,
    pub(crate) layout: Layout,
    pub(crate) asm: KktAssembly,
    pub(crate) linear: K,
    pub(crate) ws: Workspace,
    pub(crate) resto: Option<Box<IpmSolver<K>>>,
    pub(crate) resto_buf: RestorationBuffers,
}

impl<K: KktSolver> IpmSolver<K> {
    /// Validates `options` and the structure of `nlp`, analyses the KKT structure and
    /// allocates all memory of a solve.
    ///
    /// # Errors
    /// [`IpmError`] for invalid options, inconsistent bounds, out-of-range or upper-
    /// triangular structure entries, or a failed symbolic analysis.
    pub fn new(nlp: &dyn Nlp, options: IpmOptions) -> Result<Self, IpmError> {
        options.validate()?;
        let layout = Layout::new(nlp)?;
        let asm = KktAssembly::new(&layout, nlp.stage_structure())?;
        let mut linear = K::new(&asm.pattern)?;
        linear.set_dual_regularization(options.static_dual_regularization);
        let ws = Workspace::new(&layout, options.max_iter);
        let resto_buf = RestorationBuffers::new(&layout);
        let mut solver = Self {
            options,
            layout,
            asm,
            linear,
            ws,
            resto: None,
            resto_buf,
        };
        if solver.options.restoration && solver.options.preallocate_restoration {
            solver.resto = Some(Box::new(solver.restoration_solver(nlp)?));
        }
        Ok(solver)
    }

    /// The structure of the reduced KKT matrix (variables first, then constraints).
    pub fn kkt_pattern(&self) -> &super::kkt::KktPattern {
        &self.asm.pattern
    }

    /// The options in use.
    pub fn options(&self) -> &IpmOptions {
        &self.options
    }

    /// Replaces the options (validated) for the following solves.
    ///
    /// # Errors
    /// [`IpmError::InvalidOption`].
    pub fn set_options(&mut self, options: IpmOptions) -> Result<(), IpmError> {
        options.validate()?;
        self.linear
            .set_dual_regularization(options.static_dual_regularization);
        self.options = options;
        Ok(())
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
        self.layout.refresh(nlp)?;
        if let Some(w) = &warm {
            check_dim("warm start x", w.x.len(), self.layout.n)?;
            if let Some(y) = w.y {
                check_dim("warm start y", y.len(), self.layout.m)?;
            }
            if let Some(z) = w.z_lower {
                check_dim("warm start z_lower", z.len(), self.layout.n)?;
            }
            if let Some(z) = w.z_upper {
                check_dim("warm start z_upper", z.len(), self.layout.n)?;
            }
        }
        let mut noop = |_: &IterationRecord| {};
        let callback: &mut dyn FnMut(&IterationRecord) = match callback {
            Some(c) => c,
            None => &mut noop,
        };
        let (outcome, iterations) = self.run(nlp, warm, callback, None, 0);
        let status = match outcome {
            Outcome::Converged => SolveStatus::Converged,
            Outcome::MaxIterations => SolveStatus::MaxIterations,
            Outcome::Infeasible | Outcome::RestorationNeeded => SolveStatus::Infeasible,
            Outcome::NumericalFailure | Outcome::Stopped => SolveStatus::NumericalFailure,
        };
        Ok(self.result(status, iterations, start.elapsed().as_secs_f64()))
    }

    /// Builds the result from the current iterate (in the seam's full-length convention).
    fn result(&mut self, status: SolveStatus, iterations: usize, seconds: f64) -> SolveResult {
        let layout = &self.layout;
        let ws = &mut self.ws;
        let n = layout.n;
        let mut z_lower = vec![0.0; n];
        let mut z_upper = vec![0.0; n];
        for (k, &j) in layout.x_lower.iter().enumerate() {
            z_lower[j] = ws.it.zl[k];
        }
        for (k, &j) in layout.x_upper.iter().enumerate() {
            z_upper[j] = ws.it.zu[k];
        }
        // ws.jty holds Jᵀy at the final point (kept current by `update_residuals`).
        for j in 0..n {
            if layout.fixed[j] {
                let r = ws.grad[j] + ws.jty[j];
                if r >= 0.0 {
                    z_lower[j] = r;
                } else {
                    z_upper[j] = -r;
                }
            }
        }
        let mut y = ws.it.y.clone();
        for (yi, kind) in y.iter_mut().zip(&layout.rows) {
            if *kind == RowKind::Free {
                *yi = 0.0;
            }
        }
        // Residuals that could not be evaluated at the final x are reported as NaN.
        let (objective, violation, dual) = if ws.evaluated {
            (
                ws.f,
                bound_violation(layout, &ws.it.x, &ws.g),
                inf_norm(&ws.lag_x),
            )
        } else {
            (f64::NAN, f64::NAN, f64::NAN)
        };
        SolveResult {
            status,
            x: ws.it.x.clone(),
            y,
            z_lower,
            z_upper,
            objective,
            iterations,
            max_constraint_violation: violation,
            dual_infeasibility: dual,
            solve_seconds: seconds,
        }
    }

    /// The core iteration. Returns the outcome and the number of iterations taken.
    /// `hook`, if given, is asked after every accepted step whether to stop.
    pub(crate) fn run(
        &mut self,
        nlp: &dyn Nlp,
        warm: Option<WarmStart<'_>>,
        callback: &mut dyn FnMut(&IterationRecord),
        mut hook: Option<&mut StopHook<'_>>,
        iter_offset: usize,
    ) -> (Outcome, usize) {
        let opts = self.options.clone();
        self.ws.evaluated = false;
        if self.initialize(nlp, warm).is_err() {
            return (Outcome::NumericalFailure, 0);
        }
        self.ws.evaluated = true;
        let theta0 = self.update_residuals().theta;
        let mut st = State {
            mu: opts.mu_init,
            tau: opts.tau_min.max(1.0 - opts.mu_init),
            theta_max: 1e4 * theta0.max(1.0),
            theta_min: 1e-4 * theta0.max(1.0),
            delta_w_last: 0.0,
            delta_c_step: 0.0,
            factorizations_step: 0,
            iter: 0,
        };
        self.ws.filter.clear();
        let mut rec = IterationRecord {
            iter: iter_offset,
            restoration: false,
            objective: self.ws.f,
            inf_pr: 0.0,
            inf_du: 0.0,
            mu: st.mu,
            d_norm: 0.0,
            regularization: None,
            constraint_regularization: None,
            factorizations: 0,
            refinements: 0,
            alpha_du: 0.0,
            alpha_pr: 0.0,
            step_kind: StepKind::Initial,
            ls: 0,
        };
        loop {
            let err = self.update_residuals();
            rec.iter = iter_offset + st.iter;
            rec.objective = self.ws.f;
            rec.inf_pr = err.primal;
            rec.inf_du = err.dual;
            rec.mu = st.mu;
            callback(&rec);
            let e0 = err.scaled(err.compl);
            if e0 <= opts.tol
                && err.primal <= opts.constr_viol_tol
                && err.dual <= opts.dual_inf_tol
                && err.compl <= opts.compl_inf_tol
            {
                return (Outcome::Converged, st.iter);
            }
            if st.iter >= opts.max_iter {
                return (Outcome::MaxIterations, st.iter);
            }
            if nlp
                .hessian_values(&self.ws.it.x, 1.0, &self.ws.it.y, &mut self.ws.hess)
                .is_err()
                || !all_finite(&self.ws.hess)
            {
                return (Outcome::NumericalFailure, st.iter);
            }
            // Barrier parameter update (monotone Fiacco–McCormick).
            match opts.mu_strategy {
                MuStrategy::Monotone => {
                    let mu_min = opts.tol.min(opts.compl_inf_tol) / 10.0;
                    while st.mu > mu_min
                        && err.scaled(complementarity(&self.layout, &self.ws.it, st.mu))
                            <= opts.barrier_tol_factor * st.mu
                    {
                        let new_mu = (opts.mu_linear_decrease_factor * st.mu)
                            .min(st.mu.powf(opts.mu_superlinear_decrease_power))
                            .max(mu_min);
                        st.mu = new_mu;
                        st.tau = opts.tau_min.max(1.0 - st.mu);
                        self.ws.filter.clear();
                    }
                }
            }
            st.iter += 1;
            // Search direction with inertia correction.
            let delta_w = match self.direction(&mut st) {
                Some(d) => d,
                None => {
                    match self.restore(nlp, &mut st, callback, iter_offset) {
                        Ok(()) => {}
                        Err(o) => return (o, st.iter),
                    }
                    rec.step_kind = StepKind::Restoration;
                    rec.d_norm = 0.0;
                    rec.regularization = None;
                    rec.constraint_regularization = None;
                    rec.factorizations = 0;
                    rec.refinements = 0;
                    rec.alpha_du = 1.0;
                    rec.alpha_pr = 1.0;
                    rec.ls = 0;
                    if let Some(h) = hook.as_mut() {
                        if h(&self.layout, &self.ws.it, &self.ws.g) {
                            return (Outcome::Stopped, st.iter);
                        }
                    }
                    continue;
                }
            };
            // Line search.
            match self.line_search(nlp, &st) {
                Some(ls) => {
                    rec.d_norm = self.ws.dir.primal_inf_norm();
                    rec.regularization = if delta_w > 0.0 { Some(delta_w) } else { None };
                    rec.constraint_regularization =
                        (st.delta_c_step > 0.0).then_some(st.delta_c_step);
                    rec.factorizations = st.factorizations_step;
                    rec.refinements = self.ws.refinements;
                    rec.alpha_pr = ls.alpha_pr;
                    rec.alpha_du = ls.alpha_du;
                    rec.step_kind = ls.kind;
                    rec.ls = ls.trials;
                    if let Some((t, p)) = ls.augment {
                        self.ws.filter.add(t, p);
                    }
                    if self.accept_trial(nlp, st.mu).is_err() {
                        self.ws.evaluated = false;
                        return (Outcome::NumericalFailure, st.iter);
                    }
                }
                None => {
                    match self.restore(nlp, &mut st, callback, iter_offset) {
                        Ok(()) => {}
                        Err(o) => return (o, st.iter),
                    }
                    rec.step_kind = StepKind::Restoration;
                    rec.d_norm = 0.0;
                    rec.regularization = None;
                    rec.constraint_regularization = None;
                    rec.factorizations = 0;
                    rec.refinements = 0;
                    rec.alpha_du = 1.0;
                    rec.alpha_pr = 1.0;
                    rec.ls = 0;
                }
            }
            if let Some(h) = hook.as_mut() {
                if h(&self.layout, &self.ws.it, &self.ws.g) {
                    return (Outcome::Stopped, st.iter);
                }
            }
        }
    }

    /// Recomputes c, Jᵀy, the Lagrangian gradients and the error measures at the current
    /// iterate.
    pub(crate) fn update_residuals(&mut self) -> Errors {
        let layout = &self.layout;
        let ws = &mut self.ws;
        let theta = constraint_residual(layout, &ws.g, &ws.it.s, &mut ws.c);
        ws.update_lagrangian(layout);
        Errors::compute(layout, &ws.it, &ws.lag_x, &ws.lag_s, theta)
    }
}
