//! The interior-point solver: structure analysis and memory in [`IpmSolver::new`], the
//! iteration in [`IpmSolver::solve`].

use std::time::Instant;

use super::IpmError;
use super::assembly::KktAssembly;
use super::filter::Filter;
use super::iterate::{Iterate, inf_norm};
use super::kkt::{Inertia, KktSolver, SparseLdl};
use super::log::{IterationRecord, StepKind};
use super::options::{IpmOptions, MuStrategy};
use super::problem::{Layout, RowKind, check_dim};
use super::residuals::{
    Errors, barrier_gradient, barrier_objective, bound_violation, complementarity,
    constraint_residual, jac_t_mul, lagrangian_gradients,
};
use super::restoration::RestorationBuffers;
use crate::solver::{EvalError, Nlp, SolveResult, SolveStatus};

/// IPOPT's filter and line-search constants (Wächter & Biegler 2006, §2 and §3).
pub(crate) mod constants {
    /// γ_θ: required relative decrease of θ.
    pub const GAMMA_THETA: f64 = 1e-5;
    /// γ_φ: required decrease of φ relative to θ.
    pub const GAMMA_PHI: f64 = 1e-8;
    /// δ of the switching condition.
    pub const DELTA: f64 = 1.0;
    /// s_θ of the switching condition.
    pub const S_THETA: f64 = 1.1;
    /// s_φ of the switching condition.
    pub const S_PHI: f64 = 2.3;
    /// η_φ of the Armijo condition.
    pub const ETA_PHI: f64 = 1e-8;
    /// γ_α: safety factor of the minimal step size.
    pub const ALPHA_MIN_FRAC: f64 = 0.05;
    /// κ_soc: required θ reduction by a second-order correction.
    pub const KAPPA_SOC: f64 = 0.99;
    /// Inertia correction (Algorithm IC): δ̄_w⁰, δ̄_w^min, δ̄_w^max, κ_w⁻, κ_w⁺, κ̄_w⁺.
    pub const DELTA_W_FIRST: f64 = 1e-4;
    /// Smallest Hessian perturbation.
    pub const DELTA_W_MIN: f64 = 1e-20;
    /// Largest Hessian perturbation before giving up.
    pub const DELTA_W_MAX: f64 = 1e20;
    /// Decrease factor of the remembered perturbation.
    pub const KAPPA_W_MINUS: f64 = 1.0 / 3.0;
    /// Increase factor when a perturbation was remembered.
    pub const KAPPA_W_PLUS: f64 = 8.0;
    /// Increase factor for a first perturbation.
    pub const KAPPA_W_PLUS_BAR: f64 = 100.0;
    /// δ̄_c and κ_c of the constraint-block perturbation δ_c = δ̄_c μ^κ_c.
    pub const DELTA_C_BAR: f64 = 1e-8;
    /// Exponent of the constraint-block perturbation.
    pub const KAPPA_C: f64 = 0.25;
    /// A solve whose relative residual exceeds this is treated as a singular matrix.
    pub const MAX_RESIDUAL_RATIO: f64 = 1e-6;
    /// Components of a step below this relative size make it a "tiny step".
    pub const TINY_STEP: f64 = 10.0 * f64::EPSILON;
}
use constants::*;

/// A starting point for a re-solve, in the sign convention of [`crate::solver::nlp`].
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

/// All vectors of one solve, allocated once.
#[derive(Debug, Clone)]
pub(crate) struct Workspace {
    pub it: Iterate,
    pub trial: Iterate,
    pub dir: Iterate,
    pub dir_soc: Iterate,
    pub f: f64,
    pub grad: Vec<f64>,
    pub g: Vec<f64>,
    pub jac: Vec<f64>,
    pub hess: Vec<f64>,
    pub f_trial: f64,
    pub g_trial: Vec<f64>,
    pub c: Vec<f64>,
    pub c_trial: Vec<f64>,
    pub c_soc: Vec<f64>,
    pub jty: Vec<f64>,
    pub lag_x: Vec<f64>,
    pub lag_s: Vec<f64>,
    pub phi_x: Vec<f64>,
    pub phi_s: Vec<f64>,
    pub sigma_x: Vec<f64>,
    pub d_s: Vec<f64>,
    pub d_s_inv: Vec<f64>,
    pub diag_x: Vec<f64>,
    pub diag_c: Vec<f64>,
    pub rhs: Vec<f64>,
    /// The diagonal the KKT solves refine against on top of the factored matrix (n + m).
    pub refine_shift: Vec<f64>,
    pub filter: Filter,
    /// Whether f, ∇f, g, J and the residuals belong to the current x.
    pub evaluated: bool,
}

impl Workspace {
    fn new(layout: &Layout, max_iter: usize) -> Self {
        let (n, m, ns) = (layout.n, layout.m, layout.ns());
        Self {
            it: Iterate::zeros(layout),
            trial: Iterate::zeros(layout),
            dir: Iterate::zeros(layout),
            dir_soc: Iterate::zeros(layout),
            f: 0.0,
            grad: vec![0.0; n],
            g: vec![0.0; m],
            jac: vec![0.0; layout.jac.len()],
            hess: vec![0.0; layout.hess.len()],
            f_trial: 0.0,
            g_trial: vec![0.0; m],
            c: vec![0.0; m],
            c_trial: vec![0.0; m],
            c_soc: vec![0.0; m],
            jty: vec![0.0; n],
            lag_x: vec![0.0; n],
            lag_s: vec![0.0; ns],
            phi_x: vec![0.0; n],
            phi_s: vec![0.0; ns],
            sigma_x: vec![0.0; n],
            d_s: vec![0.0; ns],
            d_s_inv: vec![0.0; ns],
            diag_x: vec![0.0; n],
            diag_c: vec![0.0; m],
            rhs: vec![0.0; n + m],
            refine_shift: vec![0.0; n + m],
            filter: Filter::with_capacity(2 * max_iter.min(100_000) + 8),
            evaluated: false,
        }
    }
}

/// The state of the iteration that is not a vector.
#[derive(Debug, Clone, Copy)]
pub(crate) struct State {
    pub mu: f64,
    pub tau: f64,
    pub theta_max: f64,
    pub theta_min: f64,
    pub delta_w_last: f64,
    /// δ_c of the last direction (0 if none).
    pub delta_c_step: f64,
    /// KKT factorizations of the last direction.
    pub factorizations_step: usize,
    pub iter: usize,
}

/// The native primal-dual interior-point solver (IPOPT's algorithm, Wächter & Biegler
/// 2006) for any [`Nlp`], generic over the KKT linear solver: `IpmSolver` (default
/// [`SparseLdl`]) or `IpmSolver<FaerLdlt>` (faer's general sparse LDLᵀ).
///
/// [`FaerLdlt`]: super::kkt::FaerLdlt
///
/// Building it analyses the problem's structure and allocates all memory; each
/// [`solve`](IpmSolver::solve) reuses it. Only entering the restoration phase for the
/// first time allocates (the restoration problem's own solver, kept for later calls).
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
        let asm = KktAssembly::new(&layout)?;
        let linear = K::new(&asm.pattern)?;
        let ws = Workspace::new(&layout, options.max_iter);
        let resto_buf = RestorationBuffers::new(&layout);
        Ok(Self {
            options,
            layout,
            asm,
            linear,
            ws,
            resto: None,
            resto_buf,
        })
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

    /// Evaluates f, ∇f, g and J at the current x.
    fn evaluate_current(&mut self, nlp: &dyn Nlp) -> Result<(), EvalError> {
        let ws = &mut self.ws;
        ws.f = nlp.objective(&ws.it.x)?;
        nlp.gradient(&ws.it.x, &mut ws.grad)?;
        nlp.constraints(&ws.it.x, &mut ws.g)?;
        nlp.jacobian_values(&ws.it.x, &mut ws.jac)?;
        if !ws.f.is_finite() || !all_finite(&ws.grad) || !all_finite(&ws.g) || !all_finite(&ws.jac)
        {
            return Err(EvalError("non-finite value at the current point".into()));
        }
        Ok(())
    }

    /// Recomputes c, Jᵀy, the Lagrangian gradients and the error measures at the current
    /// iterate.
    pub(crate) fn update_residuals(&mut self) -> Errors {
        let layout = &self.layout;
        let ws = &mut self.ws;
        let theta = constraint_residual(layout, &ws.g, &ws.it.s, &mut ws.c);
        jac_t_mul(layout, &ws.jac, &ws.it.y, &mut ws.jty);
        lagrangian_gradients(
            layout,
            &ws.it,
            &ws.grad,
            &ws.jty,
            &mut ws.lag_x,
            &mut ws.lag_s,
        );
        Errors::compute(layout, &ws.it, &ws.lag_x, &ws.lag_s, theta)
    }

    /// IPOPT's initialization: bound push, slacks, bound multipliers, least-squares y.
    fn initialize(&mut self, nlp: &dyn Nlp, warm: Option<WarmStart<'_>>) -> Result<(), EvalError> {
        let opts = &self.options;
        let layout = &self.layout;
        let ws = &mut self.ws;
        let (push, frac) = match &warm {
            Some(w) => {
                ws.it.x.copy_from_slice(w.x);
                (opts.warm_start_bound_push, opts.warm_start_bound_push)
            }
            None => {
                nlp.initial_point(&mut ws.it.x);
                (opts.bound_push, opts.bound_frac)
            }
        };
        for j in 0..layout.n {
            ws.it.x[j] = if layout.fixed[j] {
                layout.x_l[j]
            } else {
                push_into(ws.it.x[j], layout.x_l[j], layout.x_u[j], push, frac)
            };
        }
        self.evaluate_current(nlp)?;
        let (layout, ws, opts) = (&self.layout, &mut self.ws, &self.options);
        for (k, &i) in layout.slack_row.iter().enumerate() {
            ws.it.s[k] = push_into(ws.g[i], layout.g_l[i], layout.g_u[i], push, frac);
        }
        let mult_push = opts.warm_start_mult_bound_push;
        let init = opts.bound_mult_init_val;
        let from = |src: Option<&[f64]>, list: &[usize], out: &mut [f64]| match src {
            Some(z) => {
                for (k, &j) in list.iter().enumerate() {
                    out[k] = z[j].max(mult_push);
                }
            }
            None => out.fill(init),
        };
        from(warm.and_then(|w| w.z_lower), &layout.x_lower, &mut ws.it.zl);
        from(warm.and_then(|w| w.z_upper), &layout.x_upper, &mut ws.it.zu);
        match warm.and_then(|w| w.y) {
            Some(y) => {
                ws.it.y.copy_from_slice(y);
                for (k, &sk) in layout.s_lower.iter().enumerate() {
                    ws.it.vl[k] = (-y[layout.slack_row[sk]]).max(mult_push);
                }
                for (k, &sk) in layout.s_upper.iter().enumerate() {
                    ws.it.vu[k] = y[layout.slack_row[sk]].max(mult_push);
                }
            }
            None => {
                ws.it.vl.fill(init);
                ws.it.vu.fill(init);
                self.least_squares_multipliers();
            }
        }
        Ok(())
    }

    /// y from the least-squares problem min ‖∇f + Jᵀy − z‖² (IPOPT's estimate), or 0 if
    /// that fails or is larger than `constr_mult_init_max`.
    pub(crate) fn least_squares_multipliers(&mut self) {
        let (n, m) = (self.layout.n, self.layout.m);
        if m == 0 {
            return;
        }
        let layout = &self.layout;
        let ws = &mut self.ws;
        ws.it.y.fill(0.0);
        // lag_x with y = 0: ∇f − z_L + z_U; lag_s with y = 0: −v_L + v_U.
        jac_t_mul(layout, &ws.jac, &ws.it.y, &mut ws.jty);
        lagrangian_gradients(
            layout,
            &ws.it,
            &ws.grad,
            &ws.jty,
            &mut ws.lag_x,
            &mut ws.lag_s,
        );
        for j in 0..n {
            ws.diag_x[j] = 1.0;
            ws.rhs[j] = -ws.lag_x[j];
        }
        for i in 0..m {
            let (d, r) = match layout.rows[i] {
                RowKind::Equality => (0.0, 0.0),
                RowKind::Inequality(k) => (-1.0, ws.lag_s[k]),
                RowKind::Free => (-1.0, 0.0),
            };
            ws.diag_c[i] = d;
            ws.rhs[n + i] = r;
        }
        self.asm.load(None, &ws.jac);
        let values = self.asm.with_diagonal(&ws.diag_x, &ws.diag_c);
        let ok = match self.linear.factor(values) {
            Ok(inertia) => inertia == expected_inertia(n, m),
            Err(_) => false,
        };
        let solved =
            ok && matches!(self.linear.solve(&mut ws.rhs), Ok(r) if r <= MAX_RESIDUAL_RATIO);
        let y_ls = &ws.rhs[n..];
        if solved && all_finite(y_ls) && inf_norm(y_ls) <= self.options.constr_mult_init_max {
            ws.it.y.copy_from_slice(y_ls);
            for i in 0..m {
                if layout.rows[i] == RowKind::Free {
                    ws.it.y[i] = 0.0;
                }
            }
        }
    }

    /// Assembles and factors the KKT matrix with IPOPT's inertia correction (Algorithm
    /// IC), then computes the full search direction into `ws.dir`. Returns δ_w, or `None`
    /// if no perturbation gives the right inertia (the restoration phase is next).
    fn direction(&mut self, st: &mut State) -> Option<f64> {
        let (n, m) = (self.layout.n, self.layout.m);
        let mu = st.mu;
        {
            let layout = &self.layout;
            let ws = &mut self.ws;
            // Σ_x and the barrier gradient.
            ws.sigma_x.fill(0.0);
            for (k, &j) in layout.x_lower.iter().enumerate() {
                ws.sigma_x[j] += ws.it.zl[k] / (ws.it.x[j] - layout.x_l[j]);
            }
            for (k, &j) in layout.x_upper.iter().enumerate() {
                ws.sigma_x[j] += ws.it.zu[k] / (layout.x_u[j] - ws.it.x[j]);
            }
            ws.d_s.fill(0.0);
            for (k, &sk) in layout.s_lower.iter().enumerate() {
                ws.d_s[sk] += ws.it.vl[k] / (ws.it.s[sk] - layout.s_l(sk));
            }
            for (k, &sk) in layout.s_upper.iter().enumerate() {
                ws.d_s[sk] += ws.it.vu[k] / (layout.s_u(sk) - ws.it.s[sk]);
            }
            for j in 0..n {
                ws.phi_x[j] = if layout.fixed[j] { 0.0 } else { ws.grad[j] };
            }
            barrier_gradient(layout, &ws.it.x, &ws.it.s, mu, &mut ws.phi_x, &mut ws.phi_s);
            for j in 0..n {
                if layout.fixed[j] {
                    ws.phi_x[j] = 0.0;
                }
            }
            self.asm.load(Some(&ws.hess), &ws.jac);
        }
        let expected = expected_inertia(n, m);
        let mut delta_w = 0.0;
        let mut delta_c = 0.0;
        let mut attempt = 0usize;
        st.factorizations_step = 0;
        loop {
            let inertia = self.factor_with(delta_w, delta_c);
            st.factorizations_step += 1;
            st.delta_c_step = delta_c;
            let mut singular = inertia.zero > 0;
            if inertia == expected {
                // Solve; an inaccurate solve counts as singular. A constraint-block
                // perturbation δ_c that the factorization needed is first kept out of the
                // direction by refining against the matrix without it (the factorization
                // with δ_c then only preconditions); only where that refinement does not
                // converge (a truly rank-deficient Jacobian) does the direction keep δ_c.
                if delta_c > 0.0 && self.set_refinement_shift(delta_c) {
                    match self.solve_direction(st.mu, false) {
                        Some(ratio) if ratio <= MAX_RESIDUAL_RATIO => {
                            if delta_w > 0.0 {
                                st.delta_w_last = delta_w;
                            }
                            return Some(delta_w);
                        }
                        _ => {
                            self.set_refinement_shift(0.0);
                        }
                    }
                }
                match self.solve_direction(st.mu, false) {
                    Some(ratio) if ratio <= MAX_RESIDUAL_RATIO => {
                        if delta_w > 0.0 {
                            st.delta_w_last = delta_w;
                        }
                        return Some(delta_w);
                    }
                    _ => singular = true,
                }
            }
            if attempt == 0 {
                if singular {
                    delta_c = DELTA_C_BAR * mu.powf(KAPPA_C);
                }
                delta_w = if st.delta_w_last == 0.0 {
                    DELTA_W_FIRST
                } else {
                    DELTA_W_MIN.max(KAPPA_W_MINUS * st.delta_w_last)
                };
            } else {
                if singular && delta_c == 0.0 {
                    delta_c = DELTA_C_BAR * mu.powf(KAPPA_C);
                }
                delta_w *= if st.delta_w_last == 0.0 {
                    KAPPA_W_PLUS_BAR
                } else {
                    KAPPA_W_PLUS
                };
                if delta_w > DELTA_W_MAX {
                    return None;
                }
            }
            attempt += 1;
        }
    }

    /// Makes the KKT solves refine against the factored matrix plus `delta_c` on every
    /// constrained row (the matrix without the constraint perturbation δ_c). Returns
    /// whether the KKT solver took it.
    fn set_refinement_shift(&mut self, delta_c: f64) -> bool {
        let layout = &self.layout;
        let n = layout.n;
        let shift = &mut self.ws.refine_shift;
        shift.fill(0.0);
        for (i, kind) in layout.rows.iter().enumerate() {
            if *kind != RowKind::Free {
                shift[n + i] = delta_c;
            }
        }
        self.linear.set_refinement_shift(shift).is_ok()
    }

    /// Sets the diagonal for (δ_w, δ_c) and factors (which makes the solves refine against
    /// the factored matrix itself again).
    fn factor_with(&mut self, delta_w: f64, delta_c: f64) -> Inertia {
        let layout = &self.layout;
        let ws = &mut self.ws;
        for j in 0..layout.n {
            ws.diag_x[j] = if layout.fixed[j] {
                1.0
            } else {
                ws.sigma_x[j] + delta_w
            };
        }
        for i in 0..layout.m {
            ws.diag_c[i] = match layout.rows[i] {
                RowKind::Equality => -delta_c,
                RowKind::Inequality(k) => {
                    // D_s = Σ_s + δ_w; the eliminated slack adds −1/D_s.
                    let d_inv = 1.0 / (ws.d_s[k] + delta_w);
                    ws.d_s_inv[k] = d_inv;
                    -(delta_c + d_inv)
                }
                RowKind::Free => -1.0,
            };
        }
        let values = self.asm.with_diagonal(&ws.diag_x, &ws.diag_c);
        match self.linear.factor(values) {
            Ok(i) => i,
            Err(_) => Inertia {
                positive: 0,
                negative: 0,
                zero: layout.n + layout.m,
            },
        }
    }

    /// Solves for the search direction with the current factorization. With `soc`, the
    /// constraint residual is `ws.c_soc` and the result goes to `ws.dir_soc`. Returns the
    /// relative residual of the linear solve.
    fn solve_direction(&mut self, mu: f64, soc: bool) -> Option<f64> {
        let layout = &self.layout;
        let ws = &mut self.ws;
        let (n, m) = (layout.n, layout.m);
        // Jᵀy (ws.jty) is current from `update_residuals`; 1/D_s from `factor_with`.
        for j in 0..n {
            ws.rhs[j] = if layout.fixed[j] {
                0.0
            } else {
                -(ws.phi_x[j] + ws.jty[j])
            };
        }
        let c = if soc { &ws.c_soc } else { &ws.c };
        for (i, (r, &ci)) in ws.rhs[n..].iter_mut().zip(c).enumerate() {
            *r = match layout.rows[i] {
                RowKind::Equality => -ci,
                RowKind::Inequality(k) => -(ci + (ws.phi_s[k] - ws.it.y[i]) * ws.d_s_inv[k]),
                RowKind::Free => 0.0,
            };
        }
        let ratio = self.linear.solve(&mut ws.rhs).ok()?;
        if !all_finite(&ws.rhs) {
            return None;
        }
        let dir = if soc { &mut ws.dir_soc } else { &mut ws.dir };
        dir.x.copy_from_slice(&ws.rhs[..n]);
        dir.y.copy_from_slice(&ws.rhs[n..]);
        for i in 0..m {
            if layout.rows[i] == RowKind::Free {
                dir.y[i] = -ws.it.y[i];
            }
        }
        for (k, &i) in layout.slack_row.iter().enumerate() {
            let r_s = ws.phi_s[k] - ws.it.y[i];
            let d_inv = ws.d_s_inv[k];
            dir.s[k] = (dir.y[i] - r_s) * d_inv;
        }
        let it = &ws.it;
        for (k, &j) in layout.x_lower.iter().enumerate() {
            let d = it.x[j] - layout.x_l[j];
            dir.zl[k] = (mu - it.zl[k] * d - it.zl[k] * dir.x[j]) / d;
        }
        for (k, &j) in layout.x_upper.iter().enumerate() {
            let d = layout.x_u[j] - it.x[j];
            dir.zu[k] = (mu - it.zu[k] * d + it.zu[k] * dir.x[j]) / d;
        }
        for (k, &sk) in layout.s_lower.iter().enumerate() {
            let d = it.s[sk] - layout.s_l(sk);
            dir.vl[k] = (mu - it.vl[k] * d - it.vl[k] * dir.s[sk]) / d;
        }
        for (k, &sk) in layout.s_upper.iter().enumerate() {
            let d = layout.s_u(sk) - it.s[sk];
            dir.vu[k] = (mu - it.vu[k] * d + it.vu[k] * dir.s[sk]) / d;
        }
        Some(ratio)
    }

    /// The filter line search with second-order corrections (Wächter & Biegler 2006,
    /// Algorithm A, steps ). On success the trial point (primal, y and bound
    /// multipliers) is in `ws.trial` with f and g evaluated there. `None` means α fell
    /// below α_min: the restoration phase is next.
    fn line_search(&mut self, nlp: &dyn Nlp, st: &State) -> Option<LineSearchResult> {
        let mu = st.mu;
        let tau = st.tau;
        let (theta, phi, grad_phi_d, alpha_max, tiny) = {
            let layout = &self.layout;
            let ws = &self.ws;
            let theta = residual_l1(&ws.c);
            let phi = barrier_objective(layout, ws.f, &ws.it.x, &ws.it.s, mu);
            let grad_phi_d = dot(&ws.phi_x, &ws.dir.x) + dot(&ws.phi_s, &ws.dir.s);
            let alpha_max = fraction_to_boundary_primal(layout, &ws.it, &ws.dir, tau);
            let tiny = is_tiny(&ws.dir.x, &ws.it.x) && is_tiny(&ws.dir.s, &ws.it.s);
            (theta, phi, grad_phi_d, alpha_max, tiny)
        };
        let alpha_min = if grad_phi_d < 0.0 {
            let a = GAMMA_THETA.min(GAMMA_PHI * theta / -grad_phi_d);
            ALPHA_MIN_FRAC
                * if theta <= st.theta_min {
                    a.min(DELTA * theta.powf(S_THETA) / (-grad_phi_d).powf(S_PHI))
                } else {
                    a
                }
        } else {
            ALPHA_MIN_FRAC * GAMMA_THETA
        };
        let test = Acceptance {
            theta,
            phi,
            grad_phi_d,
            theta_max: st.theta_max,
            theta_min: st.theta_min,
        };
        let mut alpha = alpha_max;
        let mut trials = 0usize;
        loop {
            trials += 1;
            {
                let ws = &mut self.ws;
                ws.trial.set_primal_step(&ws.it, alpha, &ws.dir);
            }
            if self.eval_trial(nlp) {
                if tiny {
                    return Some(self.finish_trial(
                        alpha,
                        tau,
                        StepKind::Tiny,
                        trials,
                        None,
                        false,
                    ));
                }
                let (theta_t, phi_t) = self.trial_merit(mu);
                if let Some(f_type) = test.accepts(&self.ws.filter, alpha, theta_t, phi_t) {
                    let (kind, augment) = kind_of(f_type, false, &test);
                    return Some(self.finish_trial(alpha, tau, kind, trials, augment, false));
                }
                if trials == 1 && theta_t >= theta && self.options.max_soc > 0 {
                    // Second-order corrections: c_soc = α c(x) + c(x + α d), then repeated.
                    {
                        let ws = &mut self.ws;
                        for i in 0..ws.c_soc.len() {
                            ws.c_soc[i] = alpha * ws.c[i] + ws.c_trial[i];
                        }
                    }
                    let mut theta_old = theta;
                    for _ in 0..self.options.max_soc {
                        trials += 1;
                        if self.solve_direction(mu, true).is_none() {
                            break;
                        }
                        let alpha_soc = {
                            let ws = &mut self.ws;
                            let a =
                                fraction_to_boundary_primal(&self.layout, &ws.it, &ws.dir_soc, tau);
                            ws.trial.set_primal_step(&ws.it, a, &ws.dir_soc);
                            a
                        };
                        if !self.eval_trial(nlp) {
                            break;
                        }
                        let (theta_soc, phi_soc) = self.trial_merit(mu);
                        if let Some(f_type) =
                            test.accepts(&self.ws.filter, alpha, theta_soc, phi_soc)
                        {
                            let (kind, augment) = kind_of(f_type, true, &test);
                            return Some(
                                self.finish_trial(alpha_soc, tau, kind, trials, augment, true),
                            );
                        }
                        if theta_soc > KAPPA_SOC * theta_old {
                            break;
                        }
                        theta_old = theta_soc;
                        let ws = &mut self.ws;
                        for i in 0..ws.c_soc.len() {
                            ws.c_soc[i] = alpha_soc * ws.c_soc[i] + ws.c_trial[i];
                        }
                    }
                }
            }
            alpha *= 0.5;
            if alpha < alpha_min {
                return None;
            }
        }
    }

    /// Evaluates f and g at the trial point; false on an evaluation error or non-finite
    /// values.
    fn eval_trial(&mut self, nlp: &dyn Nlp) -> bool {
        let ws = &mut self.ws;
        match nlp.objective(&ws.trial.x) {
            Ok(f) if f.is_finite() => ws.f_trial = f,
            _ => return false,
        }
        nlp.constraints(&ws.trial.x, &mut ws.g_trial).is_ok() && all_finite(&ws.g_trial)
    }

    /// (θ, φ) at the evaluated trial point; fills `ws.c_trial`.
    fn trial_merit(&mut self, mu: f64) -> (f64, f64) {
        let layout = &self.layout;
        let ws = &mut self.ws;
        let theta = constraint_residual(layout, &ws.g_trial, &ws.trial.s, &mut ws.c_trial).0;
        let phi = barrier_objective(layout, ws.f_trial, &ws.trial.x, &ws.trial.s, mu);
        (theta, phi)
    }

    /// Completes the trial point's dual part for the accepted primal step size.
    fn finish_trial(
        &mut self,
        alpha: f64,
        tau: f64,
        kind: StepKind,
        trials: usize,
        augment: Option<(f64, f64)>,
        soc: bool,
    ) -> LineSearchResult {
        let ws = &mut self.ws;
        if soc {
            std::mem::swap(&mut ws.dir, &mut ws.dir_soc);
        }
        let alpha_du = fraction_to_boundary_dual(&ws.it, &ws.dir, tau);
        ws.trial.set_y_step(&ws.it, alpha, &ws.dir);
        ws.trial.set_bound_mult_step(&ws.it, alpha_du, &ws.dir);
        LineSearchResult {
            alpha_pr: alpha,
            alpha_du,
            kind,
            trials,
            augment,
        }
    }

    /// Makes the trial point current: κ_σ safeguard of the bound multipliers, derivatives
    /// at the new point.
    fn accept_trial(&mut self, nlp: &dyn Nlp, mu: f64) -> Result<(), EvalError> {
        {
            let layout = &self.layout;
            let ws = &mut self.ws;
            std::mem::swap(&mut ws.it, &mut ws.trial);
            std::mem::swap(&mut ws.g, &mut ws.g_trial);
            ws.f = ws.f_trial;
            let ks = self.options.kappa_sigma;
            let clamp = |z: &mut f64, d: f64| {
                *z = z.min(ks * mu / d).max(mu / (ks * d));
            };
            for (k, &j) in layout.x_lower.iter().enumerate() {
                clamp(&mut ws.it.zl[k], ws.it.x[j] - layout.x_l[j]);
            }
            for (k, &j) in layout.x_upper.iter().enumerate() {
                clamp(&mut ws.it.zu[k], layout.x_u[j] - ws.it.x[j]);
            }
            for (k, &sk) in layout.s_lower.iter().enumerate() {
                clamp(&mut ws.it.vl[k], ws.it.s[sk] - layout.s_l(sk));
            }
            for (k, &sk) in layout.s_upper.iter().enumerate() {
                clamp(&mut ws.it.vu[k], layout.s_u(sk) - ws.it.s[sk]);
            }
        }
        let ws = &mut self.ws;
        nlp.gradient(&ws.it.x, &mut ws.grad)?;
        nlp.jacobian_values(&ws.it.x, &mut ws.jac)?;
        if !all_finite(&ws.grad) || !all_finite(&ws.jac) {
            return Err(EvalError(
                "non-finite derivative at the accepted point".into(),
            ));
        }
        Ok(())
    }
}

/// What the line search accepted.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LineSearchResult {
    pub alpha_pr: f64,
    pub alpha_du: f64,
    pub kind: StepKind,
    pub trials: usize,
    /// The filter entry to add (h-type steps), if any.
    pub augment: Option<(f64, f64)>,
}

/// The acceptance test of the filter line search at the current point.
#[derive(Debug, Clone, Copy)]
struct Acceptance {
    theta: f64,
    phi: f64,
    grad_phi_d: f64,
    theta_max: f64,
    theta_min: f64,
}

impl Acceptance {
    /// `Some(true)` for an f-type acceptance (switching condition and Armijo), `Some(false)`
    /// for an h-type one (sufficient decrease of θ or φ), `None` for a rejection.
    fn accepts(&self, filter: &Filter, alpha: f64, theta_t: f64, phi_t: f64) -> Option<bool> {
        if !(theta_t.is_finite() && phi_t.is_finite()) || theta_t > self.theta_max {
            return None;
        }
        if !filter.acceptable(theta_t, phi_t) {
            return None;
        }
        let switching = self.grad_phi_d < 0.0
            && alpha * (-self.grad_phi_d).powf(S_PHI) > DELTA * self.theta.powf(S_THETA);
        if self.theta <= self.theta_min && switching {
            let armijo = phi_t <= self.phi + ETA_PHI * alpha * self.grad_phi_d;
            return if armijo { Some(true) } else { None };
        }
        if theta_t <= (1.0 - GAMMA_THETA) * self.theta || phi_t <= self.phi - GAMMA_PHI * self.theta
        {
            Some(false)
        } else {
            None
        }
    }
}

/// The step kind and filter entry of an accepted step.
fn kind_of(f_type: bool, soc: bool, test: &Acceptance) -> (StepKind, Option<(f64, f64)>) {
    let kind = match (f_type, soc) {
        (true, false) => StepKind::FType,
        (false, false) => StepKind::HType,
        (true, true) => StepKind::FTypeSoc,
        (false, true) => StepKind::HTypeSoc,
    };
    let augment = if f_type {
        None
    } else {
        Some((
            (1.0 - GAMMA_THETA) * test.theta,
            test.phi - GAMMA_PHI * test.theta,
        ))
    };
    (kind, augment)
}

/// The inertia the reduced KKT matrix must have: n positive, m negative.
pub(crate) fn expected_inertia(n: usize, m: usize) -> Inertia {
    Inertia {
        positive: n,
        negative: m,
        zero: 0,
    }
}

/// Pushes `x` into `[l, u]` by IPOPT's rule with absolute push κ₁ and relative κ₂.
pub(crate) fn push_into(x: f64, l: f64, u: f64, k1: f64, k2: f64) -> f64 {
    let (lf, uf) = (l.is_finite(), u.is_finite());
    let pl = if lf {
        if uf {
            (k1 * l.abs().max(1.0)).min(k2 * (u - l))
        } else {
            k1 * l.abs().max(1.0)
        }
    } else {
        0.0
    };
    let pu = if uf {
        if lf {
            (k1 * u.abs().max(1.0)).min(k2 * (u - l))
        } else {
            k1 * u.abs().max(1.0)
        }
    } else {
        0.0
    };
    let mut v = x;
    if lf && uf && l + pl > u - pu {
        return 0.5 * (l + u);
    }
    if lf {
        v = v.max(l + pl);
    }
    if uf {
        v = v.min(u - pu);
    }
    v
}

/// Largest α ∈ (0, 1] with x + α Δx, s + α Δs at least a fraction 1 − τ of their distance
/// to the bounds away from them.
pub(crate) fn fraction_to_boundary_primal(
    layout: &Layout,
    it: &Iterate,
    dir: &Iterate,
    tau: f64,
) -> f64 {
    let mut alpha = 1.0f64;
    for &j in &layout.x_lower {
        let d = dir.x[j];
        if d < 0.0 {
            alpha = alpha.min(-tau * (it.x[j] - layout.x_l[j]) / d);
        }
    }
    for &j in &layout.x_upper {
        let d = dir.x[j];
        if d > 0.0 {
            alpha = alpha.min(tau * (layout.x_u[j] - it.x[j]) / d);
        }
    }
    for &k in &layout.s_lower {
        let d = dir.s[k];
        if d < 0.0 {
            alpha = alpha.min(-tau * (it.s[k] - layout.s_l(k)) / d);
        }
    }
    for &k in &layout.s_upper {
        let d = dir.s[k];
        if d > 0.0 {
            alpha = alpha.min(tau * (layout.s_u(k) - it.s[k]) / d);
        }
    }
    alpha
}

/// Largest α ∈ (0, 1] keeping every bound multiplier above (1 − τ) times its value.
pub(crate) fn fraction_to_boundary_dual(it: &Iterate, dir: &Iterate, tau: f64) -> f64 {
    let mut alpha = 1.0f64;
    for (z, dz) in [
        (&it.zl, &dir.zl),
        (&it.zu, &dir.zu),
        (&it.vl, &dir.vl),
        (&it.vu, &dir.vu),
    ] {
        for (&v, &d) in z.iter().zip(dz.iter()) {
            if d < 0.0 {
                alpha = alpha.min(-tau * v / d);
            }
        }
    }
    alpha
}

fn is_tiny(d: &[f64], x: &[f64]) -> bool {
    d.iter()
        .zip(x)
        .all(|(d, x)| d.abs() <= TINY_STEP * (1.0 + x.abs()))
}

fn residual_l1(c: &[f64]) -> f64 {
    c.iter().map(|v| v.abs()).sum()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(crate) fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}
