//! The barrier-parameter updates of the iteration: IPOPT's monotone Fiacco–McCormick rule
//! and its adaptive strategy (Nocedal, Wächter & Waltz 2009, "Adaptive barrier update
//! strategies for nonlinear interior methods"; IPOPT's `IpAdaptiveMuUpdate.cpp` and
//! `IpQualityFunctionMuOracle.cpp` with their default options).
//!
//! The adaptive strategy has two modes. In the *free* mode every iteration computes the
//! affine-scaling direction (μ = 0) and the centring direction from the same
//! factorization, and picks μ = σ · (average complementarity) by a golden-section search
//! for the σ whose step, cut by the fraction-to-the-boundary rule, minimizes the quality
//! function
//!
//! ```text
//!     q(σ) = (1 − α_du)² ‖∇L‖² / n_d  +  (1 − α_pr)² ‖c‖² / n_p  +  ‖(X + α_pr ΔX)(z + α_du Δz)‖² / n_c
//! ```
//!
//! (`quality_function_norm_type` 2-norm-squared, no centrality or balancing term,
//! σ ∈ [10⁻⁶, 100], at most 8 section steps, `quality_function_section_sigma_tol` 10⁻²).
//! The free mode lasts while every iterate is acceptable to a filter of the objective and
//! the constraint violation (`adaptive_mu_globalization` obj-constr-filter, margin
//! 10⁻⁵ · min(1, E₀)). Otherwise the *fixed* mode starts from μ = 0.8 · (average
//! complementarity) and decreases μ by the monotone rule, until an iterate is acceptable
//! to that filter again. A problem without bounds has no complementarity to balance: there
//! the monotone rule runs (where IPOPT fixes μ at its minimum; the monotone rule's filter
//! resets are measured to make the hopper's bound-free flips more robust from perturbed
//! starts).

use super::algebra::dot;
use super::constants::MAX_RESIDUAL_RATIO;
use super::direction::NoDirection;
use super::iterate::Iterate;
use super::iteration::Iteration;
use super::kkt::KktSolver;
use super::line_search::{fraction_to_boundary_dual, fraction_to_boundary_primal};
use super::options::IpmOptions;
use super::problem::Layout;
use super::residuals::{Errors, bound_pairs, complementarity};
use super::workspace::State;

/// IPOPT's `mu_max_fact`: μ_max is this times the initial average complementarity.
const MU_MAX_FACT: f64 = 1e3;
/// IPOPT's `sigma_max` and `sigma_min`: the range of the centring parameter σ.
const SIGMA_MAX: f64 = 1e2;
const SIGMA_MIN: f64 = 1e-6;
/// IPOPT's `quality_function_max_section_steps`.
const MAX_SECTION_STEPS: usize = 8;
/// IPOPT's `quality_function_section_sigma_tol`.
const SECTION_SIGMA_TOL: f64 = 1e-2;
/// IPOPT's `filter_margin_fact` and `filter_max_margin` (obj-constr-filter).
const FILTER_MARGIN_FACT: f64 = 1e-5;
const FILTER_MAX_MARGIN: f64 = 1.0;
/// IPOPT's `adaptive_mu_monotone_init_factor`.
const MONOTONE_INIT_FACTOR: f64 = 0.8;

/// The smallest μ of the adaptive strategy (IPOPT's `mu_min` default,
/// min(10⁻¹¹, ½ min(tol, compl_inf_tol))).
pub(crate) fn adaptive_mu_min(opts: &IpmOptions) -> f64 {
    1e-11f64.min(0.5 * opts.tol.min(opts.compl_inf_tol))
}

/// The monotone rule's next μ: max(floor, min(κ_μ μ, μ^θ_μ)).
fn decreased_mu(opts: &IpmOptions, mu: f64, floor: f64) -> f64 {
    (opts.mu_linear_decrease_factor * mu)
        .min(mu.powf(opts.mu_superlinear_decrease_power))
        .max(floor)
}

/// The average complementarity Σ (distance · multiplier) / (number of bounds); 0 without
/// bounds.
pub(crate) fn average_complementarity(layout: &Layout, it: &Iterate) -> f64 {
    let sum: f64 = bound_pairs(layout, it).map(|(d, z)| d * z).sum();
    let count = it.bound_count();
    if count > 0 { sum / count as f64 } else { 0.0 }
}

impl<K: KktSolver> Iteration<K> {
    /// IPOPT's monotone update: while the barrier problem is solved to κ_ε μ, μ ←
    /// max(μ_min, min(κ_μ μ, μ^θ_μ)), τ = max(τ_min, 1 − μ), and the filter is reset.
    pub(crate) fn monotone_mu_update(&mut self, st: &mut State, err: &Errors) {
        let opts = &self.options;
        let mu_min = opts.tol.min(opts.compl_inf_tol) / 10.0;
        while st.mu > mu_min
            && err.scaled(complementarity(&self.layout, &self.ws.it, st.mu))
                <= opts.barrier_tol_factor * st.mu
        {
            st.mu = decreased_mu(opts, st.mu, mu_min);
            st.tau = opts.tau_min.max(1.0 - st.mu);
            self.ws.filter.clear();
        }
    }

    /// The mode switch of the adaptive strategy, before the direction: returns whether
    /// this iteration is in the free mode (then [`free_mu_direction`](Self::free_mu_direction)
    /// chooses μ); in the fixed mode μ is updated here.
    pub(crate) fn adaptive_mu_mode(&mut self, st: &mut State, err: &Errors) -> bool {
        if self.ws.it.bound_count() == 0 {
            // No complementarity to balance: IPOPT sets μ to its minimum here; the monotone
            // rule's filter resets make the bound-free flips more robust from perturbed
            // starts (measured with `SparseLdl`: 97/100 and 98/100 against 94/100 and
            // 96/100 with μ at its minimum).
            self.monotone_mu_update(st, err);
            return false;
        }
        let opts = &self.options;
        let mu_min = adaptive_mu_min(opts);
        if st.mu_max < 0.0 {
            st.mu_max = MU_MAX_FACT * average_complementarity(&self.layout, &self.ws.it);
        }
        let f = self.ws.f;
        let e0 = err.scaled(err.compl);
        let margin = FILTER_MARGIN_FACT * FILTER_MAX_MARGIN.min(e0);
        let progress =
            self.ws.mu_filter.acceptable(err.theta + margin, f + margin) && !st.tiny_step;
        if progress {
            self.ws.mu_filter.add(err.theta, f);
            st.free_mu = true;
            return true;
        }
        if st.free_mu {
            st.free_mu = false;
            let safe = self.lower_mu_safeguard(st, err);
            let mu = (MONOTONE_INIT_FACTOR * average_complementarity(&self.layout, &self.ws.it))
                .max(safe)
                .max(mu_min)
                .min(st.mu_max);
            st.mu = mu;
            st.tau = opts.tau_min.max(1.0 - mu);
            self.ws.filter.clear();
        } else if err.scaled(complementarity(&self.layout, &self.ws.it, st.mu))
            <= opts.barrier_tol_factor * st.mu
            || st.tiny_step
        {
            let mu = st.mu;
            let floor = opts.tol.min(opts.compl_inf_tol) / (opts.barrier_tol_factor + 1.0);
            st.mu = decreased_mu(opts, mu, floor);
            // IPOPT's fixed mode takes τ from the μ before the decrease.
            st.tau = opts.tau_min.max(1.0 - mu);
            self.ws.filter.clear();
        }
        false
    }

    /// The direction of a free-mode iteration: the KKT matrix factored once (inertia
    /// correction as always), the affine-scaling and the centring directions solved with
    /// it, μ = σ · (average complementarity) with σ minimizing the quality function, and
    /// `ws.dir` their combination for that μ. Sets `st.mu` and `st.tau` and resets the
    /// filter; returns δ_w like [`direction`](Self::direction).
    pub(crate) fn free_mu_direction(
        &mut self,
        st: &mut State,
        err: &Errors,
    ) -> Result<f64, NoDirection> {
        let delta_w = self.direction_for(st, 0.0)?;
        let avg = average_complementarity(&self.layout, &self.ws.it);
        {
            let ws = &mut self.ws;
            ws.dir_aff.copy_from(&ws.dir);
        }
        self.set_barrier_gradient(avg);
        match self.solve_direction(avg, false) {
            Some(ratio) if ratio <= MAX_RESIDUAL_RATIO => {}
            _ => return Err(NoDirection::Inertia),
        }
        {
            let ws = &mut self.ws;
            combine(&mut ws.dir_cen, &ws.dir, 1.0, &ws.dir_aff, -1.0);
        }
        let e0 = err.scaled(err.compl);
        st.tau = self.options.tau_min.max(1.0 - e0);
        let mu_min = adaptive_mu_min(&self.options);
        let mut sigma = self.quality_function_sigma(avg, mu_min, st.mu_max, st.tau);
        let safe = self.lower_mu_safeguard(st, err);
        if sigma * avg < safe {
            sigma = safe / avg;
        }
        let mu = (sigma * avg).max(mu_min).min(st.mu_max);
        {
            let ws = &mut self.ws;
            combine(&mut ws.dir, &ws.dir_aff, 1.0, &ws.dir_cen, sigma);
        }
        st.mu = mu;
        self.set_barrier_gradient(mu);
        self.ws.filter.clear();
        Ok(delta_w)
    }

    /// IPOPT's lower safeguard on μ (`AdaptiveMuUpdate::lower_mu_safeguard`): the factor
    /// [`IpmOptions::adaptive_mu_safeguard_factor`] times the larger of the average dual
    /// infeasibility (‖∇L‖₁ per primal variable and slack) and the average primal
    /// infeasibility (‖c‖₁ per constraint), each relative to its value at the first call
    /// (at least 1). 0 if the factor is 0 (IPOPT's default).
    fn lower_mu_safeguard(&self, st: &mut State, err: &Errors) -> f64 {
        let factor = self.options.adaptive_mu_safeguard_factor;
        if factor == 0.0 {
            return 0.0;
        }
        let ws = &self.ws;
        let n_dual = (ws.lag_x.len() + ws.lag_s.len()).max(1) as f64;
        let dual = ws
            .lag_x
            .iter()
            .chain(&ws.lag_s)
            .map(|v| v.abs())
            .sum::<f64>()
            / n_dual;
        let n_pri = ws.c.len();
        let primal = if n_pri > 0 {
            err.theta / n_pri as f64
        } else {
            0.0
        };
        if st.init_dual_inf < 0.0 {
            st.init_dual_inf = dual.max(1.0);
        }
        if st.init_primal_inf < 0.0 {
            st.init_primal_inf = primal.max(1.0);
        }
        factor * (dual / st.init_dual_inf).max(primal / st.init_primal_inf)
    }

    /// IPOPT's `QualityFunctionMuOracle::CalculateMu`: the σ of the golden-section search
    /// (in σ itself, as IPOPT) over [max(σ_min, μ_min/avg), min(σ_max, μ_max/avg)], on the
    /// side of 1 where q decreases.
    fn quality_function_sigma(&mut self, avg: f64, mu_min: f64, mu_max: f64, tau: f64) -> f64 {
        let q1 = self.quality_function(1.0, tau);
        let sigma_1minus = 1.0 - 1e-4f64.max(SECTION_SIGMA_TOL);
        let q1minus = self.quality_function(sigma_1minus, tau);
        if q1minus > q1 {
            let up = SIGMA_MAX.min(mu_max / avg);
            let lo = 1.0;
            if lo >= up {
                up
            } else {
                self.golden_section(up, -100.0, lo, q1, tau)
            }
        } else {
            let lo = SIGMA_MIN.max(mu_min / avg);
            let up = lo.max(sigma_1minus).min(mu_max / avg);
            if lo >= up {
                lo
            } else {
                self.golden_section(up, q1minus, lo, -100.0, tau)
            }
        }
    }

    /// IPOPT's `PerformGoldenSection` (a negative q marks a value not yet computed).
    fn golden_section(
        &mut self,
        sigma_up_in: f64,
        mut q_up: f64,
        sigma_lo_in: f64,
        mut q_lo: f64,
        tau: f64,
    ) -> f64 {
        let (mut up, mut lo) = (sigma_up_in, sigma_lo_in);
        let gfac = (3.0 - 5f64.sqrt()) / 2.0;
        let mut mid1 = lo + gfac * (up - lo);
        let mut mid2 = lo + (1.0 - gfac) * (up - lo);
        let mut q_mid1 = self.quality_function(mid1, tau);
        let mut q_mid2 = self.quality_function(mid2, tau);
        let spread =
            |a: f64, b: f64, c: f64, d: f64| 1.0 - a.min(b).min(c).min(d) / a.max(b).max(c).max(d);
        let mut sections = 0;
        // IPOPT's `quality_function_section_qf_tol` is 0: the spread test never stops.
        while up - lo >= SECTION_SIGMA_TOL * up
            && spread(q_lo, q_up, q_mid1, q_mid2) >= 0.0
            && sections < MAX_SECTION_STEPS
        {
            sections += 1;
            if q_mid1 > q_mid2 {
                lo = mid1;
                q_lo = q_mid1;
                mid1 = mid2;
                q_mid1 = q_mid2;
                mid2 = lo + (1.0 - gfac) * (up - lo);
                q_mid2 = self.quality_function(mid2, tau);
            } else {
                up = mid2;
                q_up = q_mid2;
                mid2 = mid1;
                q_mid2 = q_mid1;
                mid1 = lo + gfac * (up - lo);
                q_mid1 = self.quality_function(mid1, tau);
            }
        }
        let (sigma, q) = if q_mid1 < q_mid2 {
            (mid1, q_mid1)
        } else {
            (mid2, q_mid2)
        };
        // An end of the interval that the search never moved is compared too.
        let end = if up == sigma_up_in {
            Some((up, q_up))
        } else if lo == sigma_lo_in {
            Some((lo, q_lo))
        } else {
            None
        };
        match end {
            Some((s_end, q_end)) => {
                let q_end = if q_end < 0.0 {
                    self.quality_function(s_end, tau)
                } else {
                    q_end
                };
                if q_end < q { s_end } else { sigma }
            }
            None => sigma,
        }
    }

    /// The quality function q(σ) of the step `dir_aff + σ dir_cen` (written into
    /// `ws.dir`): squared 2-norms per entry of the dual and primal infeasibility, which
    /// the step's fraction α of the full Newton step removes, and of the complementarity
    /// at the step's point.
    fn quality_function(&mut self, sigma: f64, tau: f64) -> f64 {
        let layout = &self.layout;
        let ws = &mut self.ws;
        combine(&mut ws.dir, &ws.dir_aff, 1.0, &ws.dir_cen, sigma);
        let (it, d) = (&ws.it, &ws.dir);
        let alpha_pr = fraction_to_boundary_primal(layout, it, d, tau);
        let alpha_du = fraction_to_boundary_dual(it, d, tau);
        let mut compl = 0.0;
        let mut add = |slack: f64, dslack: f64, z: f64, dz: f64| {
            let p = (slack + alpha_pr * dslack) * (z + alpha_du * dz);
            compl += p * p;
        };
        for b in layout.bounds() {
            add(b.distance_at(it), b.step_of(d), b.mult(it), b.mult(d));
        }
        let n_dual = layout.fixed.iter().filter(|&&f| !f).count() + ws.lag_s.len();
        let dual2 = dot(&ws.lag_x, &ws.lag_x) + dot(&ws.lag_s, &ws.lag_s);
        let primal2 = dot(&ws.c, &ws.c);
        let per = |v: f64, count: usize| if count > 0 { v / count as f64 } else { 0.0 };
        per((1.0 - alpha_du).powi(2) * dual2, n_dual)
            + per((1.0 - alpha_pr).powi(2) * primal2, layout.m)
            + per(compl, it.bound_count())
    }
}

/// `out = a_w · a + b_w · b`, every component of the iterates.
fn combine(out: &mut Iterate, a: &Iterate, a_w: f64, b: &Iterate, b_w: f64) {
    let pairs = [
        (&mut out.x, &a.x, &b.x),
        (&mut out.s, &a.s, &b.s),
        (&mut out.y, &a.y, &b.y),
        (&mut out.zl, &a.zl, &b.zl),
        (&mut out.zu, &a.zu, &b.zu),
        (&mut out.vl, &a.vl, &b.vl),
        (&mut out.vu, &a.vu, &b.vu),
    ];
    for (o, a, b) in pairs {
        for ((o, a), b) in o.iter_mut().zip(a.iter()).zip(b.iter()) {
            *o = a_w * a + b_w * b;
        }
    }
}
