//! The feasibility restoration phase (Wächter & Biegler 2006, §3.3).
//!
//! When the line search fails (or no inertia correction works), the algorithm solves, from
//! the current point x_R, the ℓ1 restoration problem
//!
//! ```text
//!     minimize    ρ Σᵢ (pᵢ + nᵢ) + ζ/2 ‖D_R (x − x_R)‖²
//!     subject to  g_L ≤ g(x) − p + n ≤ g_U,   x_L ≤ x ≤ x_U,   p, n ≥ 0
//! ```
//!
//! with ρ = 1000, ζ = √μ and D_R = diag(min(1, 1/|x_R|)), by the same interior-point
//! method (restoration switched off inside), from its own barrier parameter μ_R = max(μ,
//! ‖c‖∞). As in IPOPT's `RestoIterateInitializer`, p and n start where c − p + n = 0 and
//! their complementarity against ρ is μ_R. With the outer μ instead (the rule before),
//! far-from-feasible starts whose μ had fallen to 10⁻⁵ gave the nearly satisfied rows
//! p = n ≈ 10⁻⁸ and restoration steps of length 10¹⁰; from 20 perturbed starts the
//! Hermite–Simpson physical tasks then converged on 19 / 20 / 14 / 19 instead of 20 / 20 /
//! 19 / 19. It stops as soon as the original filter
//! (augmented by x_R) accepts the point and θ (ℓ1) has fallen to κ_resto θ(x_R). IPOPT's
//! `RestoConvergenceCheck` asks this of ‖c‖∞, with a floor at min(tol, constr_viol_tol);
//! measured with that test, the physical vertical hop ends on its costlier minimum
//! (20,975.17 after 88 iterations, against 11,884.72 after 78) and the front flip takes 104
//! iterations instead of 111. If it instead converges to a minimizer of the infeasibility
//! with θ above the constraint tolerance, and the problem has inequality rows, the
//! restoration problem is solved a second time from the same point of entry, with the
//! slacks' multipliers IPOPT's (those of the entry point, capped at ρ; the first attempt
//! starts them at the warm start's floor, which measured better as the first rule). Only if
//! that attempt ends there too is the point locally infeasible. (Measured with the
//! iteration's restart, see [`IpmOptions::monotone_restart`]: from 20 perturbed starts per
//! physical task and seed, seeds 1 and 2, 159 of 160 converge, 155 without both; the second
//! attempt is what rescues physical front-flip start 9 of seed 1.)
//!
//! Back in the original problem, x and the slacks are the restoration's, the constraint
//! multipliers y the ℓ1 problem's, and the bound multipliers follow IPOPT's rule
//! (`MinC_1NrmRestorationPhase::PerformRestoration`): the whole move of the slacks of the
//! bounds is taken as one primal-dual Newton step from the entry point, whose
//! complementarity rows give the multipliers' step, cut by the fraction-to-the-boundary
//! rule, and all of them are reset to `bound_mult_init_val` if any ends above 1000. (The
//! restoration problem's own bound multipliers of x answer to its ρ-weighted ℓ1 objective,
//! not to the original one.) Measured on the Hermite–Simpson physical tasks from the
//! reference guess, before the starting point above: 73 / 23 / 25 / 111 iterations
//! (vertical hop, forward hop, back flip, front flip) against 112 / 23 / 25 / 127 with
//! the restoration's multipliers copied, and IPOPT's 118 / 23 / 25 / 126. Not kept,
//! measured with it: IPOPT's y = 0 (135 / 23 / 25 / 97), and ζ following the restoration
//! iteration's own μ as IPOPT's `RestoIpoptNLP::Eta` does (362 / 23 / 25 / 99).
//!
//! [`Restoration`] is the iteration's [`RestorationPhase`]: it sees only the
//! [`RestorationEntry`] the iteration hands it and writes the restored point back; its own
//! solver is an [`Iteration`] of the ℓ1 problem without a restoration phase.

use super::IpmError;
use super::algebra::inf_norm;
use super::iterate::Iterate;
use super::iteration::{
    Iteration, NoRestoration, Outcome, RestorationEntry, RestorationPhase, WarmStart,
};
use super::kkt::KktSolver;
use super::line_search::fraction_to_boundary_dual;
use super::log::IterationRecord;
use super::options::{IpmOptions, MuStrategy};
use super::problem::{Layout, RowKind};
use super::residuals::barrier_objective;
use crate::solver::{EvalError, Nlp, SparsityPattern};
use std::borrow::Cow;
use std::cell::Cell;

/// ρ: weight of the ℓ1 infeasibility.
const RHO: f64 = 1000.0;
/// κ_resto: required reduction of θ before the restoration phase returns.
const KAPPA_RESTO: f64 = 0.9;
/// Attempts at the restoration problem from the point of entry (see [`Restoration`]).
const ATTEMPTS: usize = 2;
/// Bound multipliers above this after restoration are reset (IPOPT's
/// `bound_mult_reset_threshold`).
const BOUND_MULT_RESET: f64 = 1000.0;

/// Vectors of the restoration phase, allocated with the solver.
#[derive(Debug, Clone)]
struct RestorationBuffers {
    x_ref: Vec<f64>,
    dr2: Vec<f64>,
    x0: Vec<f64>,
    y0: Vec<f64>,
    zl0: Vec<f64>,
    zu0: Vec<f64>,
    /// The inequality rows' slack multipliers of the second attempt, by row.
    vl0: Vec<f64>,
    vu0: Vec<f64>,
    g_orig: Vec<f64>,
    /// The bound-multiplier step of the return to the original problem (its x, s and y
    /// parts unused).
    dz: Iterate,
}

impl RestorationBuffers {
    fn new(layout: &Layout) -> Self {
        let (n, m) = (layout.n, layout.m);
        Self {
            x_ref: vec![0.0; n],
            dr2: vec![0.0; n],
            x0: vec![0.0; n + 2 * m],
            y0: vec![0.0; m],
            zl0: vec![0.0; n + 2 * m],
            zu0: vec![0.0; n + 2 * m],
            vl0: vec![0.0; m],
            vu0: vec![0.0; m],
            g_orig: vec![0.0; m],
            dz: Iterate::zeros(layout),
        }
    }
}

/// The restoration problem of an original problem at a reference point.
struct RestorationNlp<'a> {
    orig: &'a dyn Nlp,
    layout: &'a Layout,
    x_ref: &'a [f64],
    dr2: &'a [f64],
    zeta: f64,
}

impl Nlp for RestorationNlp<'_> {
    fn num_variables(&self) -> usize {
        self.layout.n + 2 * self.layout.m
    }
    fn num_constraints(&self) -> usize {
        self.layout.m
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        let n = self.layout.n;
        lower[..n].copy_from_slice(&self.layout.x_l);
        upper[..n].copy_from_slice(&self.layout.x_u);
        lower[n..].fill(0.0);
        upper[n..].fill(f64::INFINITY);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&self.layout.g_l);
        upper.copy_from_slice(&self.layout.g_u);
    }
    fn initial_point(&self, x: &mut [f64]) {
        let n = self.layout.n;
        x[..n].copy_from_slice(self.x_ref);
        x[n..].fill(1.0);
    }
    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        let n = self.layout.n;
        let pn: f64 = x[n..].iter().sum();
        let prox: f64 = (0..n)
            .map(|j| self.dr2[j] * (x[j] - self.x_ref[j]).powi(2))
            .sum();
        Ok(RHO * pn + 0.5 * self.zeta * prox)
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        let n = self.layout.n;
        for j in 0..n {
            grad[j] = self.zeta * self.dr2[j] * (x[j] - self.x_ref[j]);
        }
        grad[n..].fill(RHO);
        Ok(())
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        let (n, m) = (self.layout.n, self.layout.m);
        self.orig.constraints(&x[..n], g)?;
        for i in 0..m {
            g[i] += -x[n + i] + x[n + m + i];
        }
        Ok(())
    }
    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let (n, m) = (self.layout.n, self.layout.m);
            let mut p = SparsityPattern::with_capacity(self.layout.jac.len() + 2 * m);
            p.rows.extend_from_slice(&self.layout.jac.rows);
            p.cols.extend_from_slice(&self.layout.jac.cols);
            for i in 0..m {
                p.push(i, n + i);
                p.push(i, n + m + i);
            }
            p
        })
    }
    fn jacobian_values(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        let (n, nj) = (self.layout.n, self.layout.jac.len());
        self.orig.jacobian_values(&x[..n], &mut values[..nj])?;
        for pair in values[nj..].chunks_exact_mut(2) {
            pair[0] = -1.0;
            pair[1] = 1.0;
        }
        Ok(())
    }
    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let n = self.layout.n;
            let mut p = SparsityPattern::with_capacity(self.layout.hess.len() + n);
            p.rows.extend_from_slice(&self.layout.hess.rows);
            p.cols.extend_from_slice(&self.layout.hess.cols);
            for j in 0..n {
                p.push(j, j);
            }
            p
        })
    }
    fn hessian_values(
        &self,
        x: &[f64],
        objective_factor: f64,
        y: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let (n, nh) = (self.layout.n, self.layout.hess.len());
        self.orig
            .hessian_values(&x[..n], 0.0, y, &mut values[..nh])?;
        for j in 0..n {
            values[nh + j] = objective_factor * self.zeta * self.dr2[j];
        }
        Ok(())
    }
}

/// The restoration phase of one problem structure: its buffers, and the solver of its ℓ1
/// problem (built on the first entry, or ahead by [`prepare`](Self::prepare)).
#[derive(Debug)]
pub(crate) struct Restoration<K: KktSolver> {
    solver: Option<Box<Iteration<K>>>,
    buf: RestorationBuffers,
}

impl<K: KktSolver> Restoration<K> {
    /// The phase of a problem with `layout`; allocates its buffers, not its solver.
    pub fn new(layout: &Layout) -> Self {
        Self {
            solver: None,
            buf: RestorationBuffers::new(layout),
        }
    }

    /// Builds the restoration problem's solver ahead of any iteration
    /// ([`IpmOptions::preallocate_restoration`]).
    ///
    /// # Errors
    /// [`IpmError`] if the restoration problem's structure cannot be analysed.
    pub fn prepare(
        &mut self,
        nlp: &dyn Nlp,
        layout: &Layout,
        options: &IpmOptions,
    ) -> Result<(), IpmError> {
        if self.solver.is_none() {
            self.solver = Some(Box::new(self.build(nlp, layout, options)?));
        }
        Ok(())
    }

    /// The solver of the restoration problem of `nlp` (restoration switched off inside);
    /// its bounds and options are set again at every entry.
    fn build(
        &self,
        nlp: &dyn Nlp,
        layout: &Layout,
        options: &IpmOptions,
    ) -> Result<Iteration<K>, IpmError> {
        let resto_nlp = RestorationNlp {
            orig: nlp,
            layout,
            x_ref: &self.buf.x_ref,
            dr2: &self.buf.dr2,
            zeta: 1.0,
        };
        let mut options = options.clone();
        options.restoration = false;
        options.preallocate_restoration = false;
        Iteration::<K>::new(&resto_nlp, options)
    }

    /// The starting point of the restoration problem at the entry point: x = x_R, p and n
    /// from the quadratic of IPOPT's `RestoIterateInitializer`, bound multipliers of x from
    /// the entry capped at ρ, those of p and n μ/p and μ/n.
    fn starting_point(&mut self, entry: &RestorationEntry<'_>) {
        let (layout, it) = (entry.layout, entry.it);
        // p, n and their multipliers answer to the restoration's own first μ, as in IPOPT's
        // `RestoIterateInitializer::SetInitialIterates`.
        let mu = resto_mu(entry);
        let (n, m) = (layout.n, layout.m);
        let b = &mut self.buf;
        b.x_ref.copy_from_slice(&it.x);
        for j in 0..n {
            b.dr2[j] = (1.0f64).min(1.0 / it.x[j].abs()).powi(2);
        }
        b.x0[..n].copy_from_slice(&it.x);
        b.zl0.fill(0.0);
        b.zu0.fill(0.0);
        for bound in layout.bounds().filter(|b| !b.on_slack) {
            let z0 = if bound.lower { &mut b.zl0 } else { &mut b.zu0 };
            z0[bound.index] = bound.mult(it).min(RHO);
        }
        for i in 0..m {
            let c = entry.c[i];
            let a = (mu - RHO * c) / (2.0 * RHO);
            let nn = a + (a * a + mu * c / (2.0 * RHO)).sqrt();
            let pp = c + nn;
            b.x0[n + i] = pp;
            b.x0[n + m + i] = nn;
            b.zl0[n + i] = mu / pp;
            b.zl0[n + m + i] = mu / nn;
        }
        // y = 0, and with it the inequality rows' slack multipliers start at the warm start's
        // floor (max(−y, 10⁻¹²)). IPOPT starts them at min(ρ, v) of the entry point; measured
        // on the Hermite–Simpson physical tasks from 20 perturbed starts (σ 0.1, seed 1),
        // that converged on 20 / 20 / 16 / 17 against 20 / 20 / 19 / 19, and μ_R over the
        // slack's distance on 15 / 16 back and front flips.
        b.y0.fill(0.0);
        // The second attempt's slack multipliers: IPOPT's, the entry point's capped at ρ.
        b.vl0.fill(0.0);
        b.vu0.fill(0.0);
        for bound in layout.bounds().filter(|b| b.on_slack) {
            let v0 = if bound.lower { &mut b.vl0 } else { &mut b.vu0 };
            v0[layout.slack_row[bound.index]] = bound.mult(it).min(RHO);
        }
    }
}

impl<K: KktSolver> RestorationPhase for Restoration<K> {
    fn restore(
        &mut self,
        nlp: &dyn Nlp,
        entry: &RestorationEntry<'_>,
        out: &mut Iterate,
        callback: &mut dyn FnMut(&IterationRecord),
        iter_offset: usize,
    ) -> (Result<(), Outcome>, usize) {
        let (layout, mu) = (entry.layout, entry.mu);
        let (n, m) = (layout.n, layout.m);
        let theta_r = entry.theta;
        self.starting_point(entry);
        let mut inner_opts = entry.options.clone();
        inner_opts.restoration = false;
        inner_opts.preallocate_restoration = false;
        inner_opts.mu_init = resto_mu(entry);
        // The ℓ1 problem follows the barrier strategy the iteration runs: for a problem
        // without bounds the adaptive update is the monotone rule (the `barrier` module), and
        // so it is in its restoration problem too (whose p and n have bounds). Measured on
        // the bound-free back flip from perturbed starts (with `SparseLdl`): 97/100 so,
        // 93/100 with the adaptive update inside the restoration.
        if entry.it.bound_count() == 0 {
            inner_opts.mu_strategy = MuStrategy::Monotone;
        }
        inner_opts.max_iter = entry.iterations_left;
        inner_opts.warm_start_bound_push = 1e-12;
        inner_opts.warm_start_mult_bound_push = 1e-12;
        if self.solver.is_none() {
            match self.build(nlp, layout, entry.options) {
                Ok(s) => self.solver = Some(Box::new(s)),
                Err(_) => return (Err(Outcome::NumericalFailure), 0),
            }
        }
        let RestorationBuffers {
            x_ref,
            dr2,
            x0,
            y0,
            zl0,
            zu0,
            vl0,
            vu0,
            g_orig,
            dz,
        } = &mut self.buf;
        let resto_nlp = RestorationNlp {
            orig: nlp,
            layout,
            x_ref,
            dr2,
            zeta: mu.sqrt(),
        };
        let Some(inner) = self.solver.as_mut() else {
            return (Err(Outcome::NumericalFailure), 0);
        };
        if inner.set_options(inner_opts).is_err() || inner.refresh_bounds(&resto_nlp).is_err() {
            return (Err(Outcome::NumericalFailure), 0);
        }
        let mut used = 0;
        let mut failed = None;
        for attempt in 0..ATTEMPTS {
            let second = attempt > 0;
            let warm = WarmStart {
                x: x0,
                y: Some(y0),
                z_lower: Some(zl0),
                z_upper: Some(zu0),
                v_lower: second.then_some(&vl0[..]),
                v_upper: second.then_some(&vu0[..]),
            };
            if second {
                let mut o = inner.options.clone();
                o.max_iter = entry.iterations_left - used;
                if inner.set_options(o).is_err() {
                    return (Err(Outcome::NumericalFailure), used);
                }
            }
            let filter = entry.filter;
            // The log shows the original problem's f and ‖c‖∞ at the restoration's iterates,
            // as IPOPT's: from the entry point, then from each accepted step (the hook).
            let shown = Cell::new((entry.f, inf_norm(entry.c)));
            let mut forward = |r: &IterationRecord| {
                let mut r = *r;
                r.restoration = true;
                (r.objective, r.inf_pr) = shown.get();
                callback(&r);
            };
            let mut hook = |iit: &Iterate, ig: &[f64]| -> bool {
                let (theta, theta_inf) = original_theta(layout, iit, ig, g_orig);
                let Ok(f) = nlp.objective(&iit.x[..n]) else {
                    shown.set((f64::NAN, theta_inf));
                    return false;
                };
                shown.set((f, theta_inf));
                if theta > KAPPA_RESTO * theta_r {
                    return false;
                }
                let phi = barrier_objective(layout, f, &iit.x[..n], &iit.s, mu);
                phi.is_finite() && filter.acceptable(theta, phi)
            };
            let (outcome, u) = inner.run(
                &resto_nlp,
                Some(warm),
                &mut forward,
                Some(&mut hook),
                iter_offset + used,
                &mut NoRestoration,
            );
            used += u;
            failed = match outcome {
                Outcome::Stopped => None,
                Outcome::Converged => {
                    let (_, theta_inf) =
                        original_theta(layout, inner.iterate(), inner.constraint_values(), g_orig);
                    (theta_inf > entry.options.constr_viol_tol).then_some(Outcome::Infeasible)
                }
                Outcome::MaxIterations => Some(Outcome::MaxIterations),
                Outcome::NumericalFailure => Some(Outcome::NumericalFailure),
                Outcome::Infeasible | Outcome::RestorationNeeded => Some(Outcome::Infeasible),
            };
            let retry = failed == Some(Outcome::Infeasible)
                && layout.bounds().any(|b| b.on_slack)
                && used < entry.iterations_left;
            if !retry {
                break;
            }
        }
        if let Some(o) = failed {
            return (Err(o), used);
        }
        // Back to the original problem: its part of the restoration iterate (y from the
        // ℓ1 problem), the bound multipliers by IPOPT's step from the entry point (reset
        // where they grew large), y = 0 on free rows.
        let inner_it = inner.iterate();
        out.x.copy_from_slice(&inner_it.x[..n]);
        out.s.copy_from_slice(&inner_it.s);
        out.y.copy_from_slice(&inner_it.y);
        bound_multiplier_step(layout, entry.it, out, dz, mu);
        let tau = entry.options.tau_min.max(1.0 - mu);
        let alpha = fraction_to_boundary_dual(entry.it, dz, tau);
        out.set_bound_mult_step(entry.it, alpha, dz);
        let (z1, _) = out.bound_mult_l1();
        let zmax = inf_norm(&out.zl)
            .max(inf_norm(&out.zu))
            .max(inf_norm(&out.vl))
            .max(inf_norm(&out.vu));
        if zmax > BOUND_MULT_RESET && z1 > 0.0 {
            let v = entry.options.bound_mult_init_val;
            out.zl.fill(v);
            out.zu.fill(v);
            out.vl.fill(v);
            out.vu.fill(v);
        }
        for i in 0..m {
            if layout.rows[i] == RowKind::Free {
                out.y[i] = 0.0;
            }
        }
        (Ok(()), used)
    }
}

/// The restoration problem's first μ: max(μ, ‖c‖∞) of the point of entry (IPOPT's
/// `resto_mu`).
fn resto_mu(entry: &RestorationEntry<'_>) -> f64 {
    entry.mu.max(inf_norm(entry.c))
}

/// The bound-multiplier step of IPOPT's return from restoration
/// (`MinC_1NrmRestorationPhase::ComputeBoundMultiplierStep`): the whole change of every
/// bound's slack from the entry point `from` to the restored point `to` is taken as one
/// primal-dual Newton step, whose complementarity row `s Δz + z Δs = μ − s z` gives
/// `Δz = (μ − z Δs)/s − z`, with s and z the slack and multiplier at `from`. Writes the
/// bound-multiplier parts of `dz`.
fn bound_multiplier_step(layout: &Layout, from: &Iterate, to: &Iterate, dz: &mut Iterate, mu: f64) {
    let step = |z: f64, s_from: f64, s_to: f64| (mu - z * (s_to - s_from)) / s_from - z;
    for b in layout.bounds() {
        let (s_from, s_to) = (b.distance_at(from), b.distance_at(to));
        *b.mult_mut(dz) = step(b.mult(from), s_from, s_to);
    }
}

/// θ (ℓ1) and ‖c‖∞ of the original problem at the x part of a restoration iterate, using
/// the restoration problem's constraint values `ig = g(x) − p + n` and its slacks.
fn original_theta(outer: &Layout, iit: &Iterate, ig: &[f64], g_orig: &mut [f64]) -> (f64, f64) {
    let (n, m) = (outer.n, outer.m);
    let mut l1 = 0.0;
    let mut linf = 0.0f64;
    for i in 0..m {
        g_orig[i] = ig[i] + iit.x[n + i] - iit.x[n + m + i];
        let r = match outer.rows[i] {
            RowKind::Equality => g_orig[i] - outer.g_l[i],
            RowKind::Inequality(k) => g_orig[i] - iit.s[k],
            RowKind::Free => 0.0,
        };
        l1 += r.abs();
        linf = linf.max(r.abs());
    }
    (l1, linf)
}
