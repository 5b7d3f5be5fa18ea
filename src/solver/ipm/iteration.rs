//! The core iteration of the interior-point method: [`Iteration`] holds the options, the
//! problem's layout, the KKT assembly and linear solver and the workspace of one problem
//! structure, and runs Algorithm A of Wächter & Biegler 2006. Its parts live beside it,
//! each an `impl` block of [`Iteration`] on its own concern: `init` (the starting point),
//! `direction` (KKT assembly, inertia correction, the step), `line_search` (filter,
//! second-order corrections, fraction to the boundary); the memory is `workspace`, the
//! constants `constants`.
//!
//! The restoration phase is not part of it: the iteration hands the point where it is
//! needed to a [`RestorationPhase`] (the `restoration` module's, or [`NoRestoration`]
//! inside the restoration problem itself) and takes back the restored point. So the
//! restoration module depends on the iteration and not the other way round.

use super::IpmError;
use super::algebra::{all_finite, inf_norm, l1_norm};
use super::assembly::KktAssembly;
use super::constants::{GAMMA_PHI, GAMMA_THETA};
use super::direction::NoDirection;
use super::filter::Filter;
use super::iterate::Iterate;
use super::kkt::KktSolver;
use super::log::{IterationRecord, StepKind};
use super::options::{IpmOptions, MuStrategy};
use super::problem::{Layout, RowKind};
use super::residuals::{Errors, barrier_objective, bound_violation, constraint_residual};
use super::workspace::{State, Workspace};
use crate::solver::{Nlp, SolveResult, SolveStatus};

/// A starting point for a re-solve, in the sign convention of [`crate::nlp`].
/// Slices have the problem's lengths (x, z: n; y, v: m). Missing multipliers are estimated
/// as in a cold start (the slacks' from y where y is given).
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
    /// Multipliers of the inequality rows' lower bounds g_L ≤ g(x), by row (m, entries of
    /// rows without a lower bound ignored); without them max(−y,
    /// `warm_start_mult_bound_push`), or `bound_mult_init_val` without y.
    pub v_lower: Option<&'a [f64]>,
    /// Multipliers of the inequality rows' upper bounds g(x) ≤ g_U, by row (m, entries of
    /// rows without an upper bound ignored); without them from +y, as for `v_lower`.
    pub v_upper: Option<&'a [f64]>,
}

/// A stop test asked after every accepted step with the iterate and g(x).
pub(crate) type StopHook<'a> = dyn FnMut(&Iterate, &[f64]) -> bool + 'a;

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

/// Where the iteration needs the restoration phase: the current point and what the phase
/// must know of the iteration to return a point the iteration accepts.
pub(crate) struct RestorationEntry<'a> {
    /// The problem's layout (bounds, row kinds).
    pub layout: &'a Layout,
    /// The iteration's options.
    pub options: &'a IpmOptions,
    /// The current iterate x_R (with its slacks and multipliers).
    pub it: &'a Iterate,
    /// The constraint residual c(x_R, s_R).
    pub c: &'a [f64],
    /// The objective f(x_R).
    pub f: f64,
    /// θ(x_R) = ‖c‖₁.
    pub theta: f64,
    /// The barrier parameter μ.
    pub mu: f64,
    /// The iteration's filter, already augmented by x_R.
    pub filter: &'a Filter,
    /// Iterations left before `max_iter`.
    pub iterations_left: usize,
}

/// The restoration phase as the iteration sees it.
pub(crate) trait RestorationPhase {
    /// Restores feasibility from `entry`, writing the restored point (x, s, y and bound
    /// multipliers) into `out`; the restoration's iterations go to `callback` numbered from
    /// `iter_offset`. Returns the iterations taken, and the outcome to report if it failed.
    fn restore(
        &mut self,
        nlp: &dyn Nlp,
        entry: &RestorationEntry<'_>,
        out: &mut Iterate,
        callback: &mut dyn FnMut(&IterationRecord),
        iter_offset: usize,
    ) -> (Result<(), Outcome>, usize);
}

/// No restoration phase (inside the restoration problem itself).
pub(crate) struct NoRestoration;

impl RestorationPhase for NoRestoration {
    fn restore(
        &mut self,
        _: &dyn Nlp,
        _: &RestorationEntry<'_>,
        _: &mut Iterate,
        _: &mut dyn FnMut(&IterationRecord),
        _: usize,
    ) -> (Result<(), Outcome>, usize) {
        (Err(Outcome::RestorationNeeded), 0)
    }
}

/// The iteration of one problem structure, with all its memory: what
/// [`IpmSolver`](super::IpmSolver) runs on the problem and the restoration phase on its ℓ1
/// problem.
#[derive(Debug)]
pub(crate) struct Iteration<K: KktSolver> {
    pub(crate) options: IpmOptions,
    pub(crate) layout: Layout,
    pub(crate) asm: KktAssembly,
    pub(crate) linear: K,
    pub(crate) ws: Workspace,
    /// α_n of the curvature test in this solve (0: the inertia test alone), set by
    /// `initialize` from [`IpmOptions::neg_curv_test_tol`] or
    /// [`IpmOptions::neg_curv_test_relative`].
    pub(crate) curvature_tol: f64,
}

impl<K: KktSolver> Iteration<K> {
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
        if options.preallocate_fallback {
            linear.prepare_fallback()?;
        }
        let ws = Workspace::new(&layout, options.max_iter);
        Ok(Self {
            options,
            layout,
            asm,
            linear,
            ws,
            curvature_tol: 0.0,
        })
    }

    /// Replaces the options (validated).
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

    /// Reads the bounds of `nlp` (same structure) again.
    ///
    /// # Errors
    /// [`IpmError`] for inconsistent bounds.
    pub fn refresh_bounds(&mut self, nlp: &dyn Nlp) -> Result<(), IpmError> {
        self.layout.refresh_bounds(nlp)
    }

    /// The current iterate.
    pub fn iterate(&self) -> &Iterate {
        &self.ws.it
    }

    /// g(x) at the current iterate.
    pub fn constraint_values(&self) -> &[f64] {
        &self.ws.g
    }

    /// Builds the result from the current iterate (in the seam's full-length convention).
    pub fn result(&mut self, status: SolveStatus, iterations: usize, seconds: f64) -> SolveResult {
        let layout = &self.layout;
        let ws = &mut self.ws;
        let n = layout.n;
        let mut z_lower = vec![0.0; n];
        let mut z_upper = vec![0.0; n];
        for b in layout.bounds().filter(|b| !b.on_slack) {
            let z = if b.lower { &mut z_lower } else { &mut z_upper };
            z[b.index] = b.mult(&ws.it);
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
    /// `hook`, if given, is asked after every accepted step whether to stop; `phase`
    /// restores feasibility where the line search or the inertia correction fails.
    pub(crate) fn run(
        &mut self,
        nlp: &dyn Nlp,
        warm: Option<WarmStart<'_>>,
        callback: &mut dyn FnMut(&IterationRecord),
        mut hook: Option<&mut StopHook<'_>>,
        iter_offset: usize,
        phase: &mut dyn RestorationPhase,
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
            free_mu: true,
            mu_max: -1.0,
            tiny_step: false,
            init_dual_inf: -1.0,
            init_primal_inf: -1.0,
        };
        self.ws.mu_filter.clear();
        self.ws.filter.restart();
        let mut rec = IterationRecord {
            iter: iter_offset,
            restoration: false,
            objective: self.ws.f,
            phase_objective: self.ws.f,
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
            rec.phase_objective = self.ws.f;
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
            // Barrier parameter update (the `barrier` module).
            let free_mu = match opts.mu_strategy {
                MuStrategy::Monotone => {
                    self.monotone_mu_update(&mut st, &err);
                    false
                }
                MuStrategy::Adaptive => self.adaptive_mu_mode(&mut st, &err),
            };
            st.iter += 1;
            // Search direction with inertia correction (in the adaptive free mode with
            // the choice of μ), then the line search; the restoration phase where either
            // fails.
            let direction = if free_mu {
                self.free_mu_direction(&mut st, &err)
            } else {
                self.direction(&mut st)
            };
            let delta_w = match direction {
                Ok(delta_w) => Some(delta_w),
                Err(NoDirection::Inertia) => None,
                Err(NoDirection::KktRefused) => return (Outcome::NumericalFailure, st.iter),
            };
            let step = match delta_w {
                Some(_) => self.line_search(nlp, &st),
                None => None,
            };
            match (step, delta_w) {
                (Some(ls), Some(delta_w)) => {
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
                    st.tiny_step = ls.kind == StepKind::Tiny;
                    if let Some((t, p)) = ls.augment {
                        self.ws.filter.add(t, p);
                    }
                    if self.accept_trial(nlp, st.mu).is_err() {
                        self.ws.evaluated = false;
                        return (Outcome::NumericalFailure, st.iter);
                    }
                }
                _ => {
                    if let Err(o) = self.restore(nlp, &mut st, callback, iter_offset, phase) {
                        return (o, st.iter);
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
                if h(&self.ws.it, &self.ws.g) {
                    return (Outcome::Stopped, st.iter);
                }
            }
        }
    }

    /// Hands the current point to `phase` (after augmenting the filter by it, Wächter &
    /// Biegler 2006, step A-9) and makes the restored point current, with f, ∇f, g and J
    /// evaluated there. The restoration's iterations are added to `st.iter`.
    fn restore(
        &mut self,
        nlp: &dyn Nlp,
        st: &mut State,
        callback: &mut dyn FnMut(&IterationRecord),
        iter_offset: usize,
        phase: &mut dyn RestorationPhase,
    ) -> Result<(), Outcome> {
        if !self.options.restoration {
            return Err(Outcome::RestorationNeeded);
        }
        if st.iter >= self.options.max_iter {
            return Err(Outcome::MaxIterations);
        }
        let ws = &mut self.ws;
        let theta = l1_norm(&ws.c);
        let phi = barrier_objective(&self.layout, ws.f, &ws.it.x, &ws.it.s, st.mu);
        ws.filter
            .add((1.0 - GAMMA_THETA) * theta, phi - GAMMA_PHI * theta);
        let entry = RestorationEntry {
            layout: &self.layout,
            options: &self.options,
            it: &ws.it,
            c: &ws.c,
            f: ws.f,
            theta,
            mu: st.mu,
            filter: &ws.filter,
            iterations_left: self.options.max_iter - st.iter,
        };
        let (outcome, used) =
            phase.restore(nlp, &entry, &mut ws.trial, callback, iter_offset + st.iter);
        st.iter += used;
        outcome?;
        std::mem::swap(&mut ws.it, &mut ws.trial);
        if self.evaluate_current(nlp).is_err() {
            self.ws.evaluated = false;
            return Err(Outcome::NumericalFailure);
        }
        Ok(())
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
