//! The search direction: the KKT matrix assembled and factored with the inertia
//! correction of Wächter & Biegler 2006 (Algorithm IC), and the full primal-dual step recovered from the
//! reduced solve.

use super::algebra::all_finite;
use super::constants::*;
use super::iteration::Iteration;
use super::kkt::{Inertia, KktSolver};
use super::problem::RowKind;
use super::residuals::barrier_gradient;
use super::workspace::State;

impl<K: KktSolver> Iteration<K> {
    /// Assembles and factors the KKT matrix with IPOPT's inertia correction (Algorithm
    /// IC), then computes the full search direction of the barrier problem for `st.mu`
    /// into `ws.dir`. Returns δ_w, or why there is no direction.
    pub(crate) fn direction(&mut self, st: &mut State) -> Result<f64, NoDirection> {
        let mu = st.mu;
        self.direction_for(st, mu)
    }

    /// [`direction`](Self::direction) for the barrier parameter `rhs_mu` in the
    /// right-hand side (the barrier gradient and the bound multipliers' step); the
    /// constraint perturbation δ_c is that of `st.mu`. The direction is affine in
    /// `rhs_mu`, which the adaptive barrier update uses.
    pub(crate) fn direction_for(
        &mut self,
        st: &mut State,
        rhs_mu: f64,
    ) -> Result<f64, NoDirection> {
        let (n, m) = (self.layout.n, self.layout.m);
        let mu = st.mu;
        {
            let layout = &self.layout;
            let ws = &mut self.ws;
            // Σ_x and the barrier gradient.
            ws.sigma_x.fill(0.0);
            ws.d_s.fill(0.0);
            for b in layout.bounds() {
                let t = b.mult(&ws.it) / b.distance_at(&ws.it);
                if b.on_slack {
                    ws.d_s[b.index] += t;
                } else {
                    ws.sigma_x[b.index] += t;
                }
            }
            self.asm.load(Some(&ws.hess), &ws.jac);
        }
        self.set_barrier_gradient(rhs_mu);
        let expected = expected_inertia(n, m);
        let mut delta_w = 0.0;
        let mut delta_c = 0.0;
        let mut attempt = 0usize;
        st.factorizations_step = 0;
        self.ws.refinements = 0;
        loop {
            let Some(inertia) = self.factor_with(delta_w, delta_c) else {
                return Err(NoDirection::KktRefused);
            };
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
                    match self.solve_direction(rhs_mu, false) {
                        Some(ratio) if ratio <= MAX_RESIDUAL_RATIO => {
                            return Ok(accept(st, delta_w));
                        }
                        _ => {
                            self.set_refinement_shift(0.0);
                        }
                    }
                }
                match self.solve_direction(rhs_mu, false) {
                    Some(ratio) if ratio <= MAX_RESIDUAL_RATIO => return Ok(accept(st, delta_w)),
                    _ => singular = true,
                }
            }
            if !singular
                && inertia != expected
                && self.curvature_tol > 0.0
                && delta_c == 0.0
                && let Some(ratio) = self.solve_direction(rhs_mu, false)
                && ratio <= MAX_RESIDUAL_RATIO
                && self.sufficient_curvature(delta_w)
            {
                return Ok(accept(st, delta_w));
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
                    return Err(NoDirection::Inertia);
                }
            }
            attempt += 1;
        }
    }

    /// Zavala & Chiang's curvature test on the direction in `ws.dir` (IPOPT's
    /// `PDFullSpaceSolver::SolveOnce` with `neg_curv_test_tol`): whether
    /// dₓᵀ(W + Σ_x + δ_w)dₓ + dₛᵀ(Σ_s + δ_w)dₛ ≥ α_n (‖dₓ‖² + ‖dₛ‖²).
    fn sufficient_curvature(&self, delta_w: f64) -> bool {
        let layout = &self.layout;
        let ws = &self.ws;
        let dx = &ws.dir.x;
        let mut curv = 0.0;
        for ((&r, &c), &v) in layout.hess.rows.iter().zip(&layout.hess.cols).zip(&ws.hess) {
            if layout.fixed[r] || layout.fixed[c] {
                continue;
            }
            curv += if r == c {
                v * dx[r] * dx[r]
            } else {
                2.0 * v * dx[r] * dx[c]
            };
        }
        let mut norm2 = 0.0;
        for ((&d, &fixed), &sigma) in dx.iter().zip(&layout.fixed).zip(&ws.sigma_x) {
            if !fixed {
                curv += (sigma + delta_w) * d * d;
                norm2 += d * d;
            }
        }
        for (&d, &sigma) in ws.dir.s.iter().zip(&ws.d_s) {
            curv += (sigma + delta_w) * d * d;
            norm2 += d * d;
        }
        curv >= self.curvature_tol * norm2
    }

    /// The gradient of the barrier objective φ_μ into `ws.phi_x`, `ws.phi_s` (0 at fixed
    /// variables): the right-hand side of the direction and the slope of the line search.
    pub(crate) fn set_barrier_gradient(&mut self, mu: f64) {
        let layout = &self.layout;
        let ws = &mut self.ws;
        for j in 0..layout.n {
            ws.phi_x[j] = if layout.fixed[j] { 0.0 } else { ws.grad[j] };
        }
        barrier_gradient(layout, &ws.it.x, &ws.it.s, mu, &mut ws.phi_x, &mut ws.phi_s);
        for j in 0..layout.n {
            if layout.fixed[j] {
                ws.phi_x[j] = 0.0;
            }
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
    /// the factored matrix itself again). `None` if the KKT solver refused the matrix (a
    /// structural error, not a singular matrix: singularity is in the inertia).
    fn factor_with(&mut self, delta_w: f64, delta_c: f64) -> Option<Inertia> {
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
        self.linear.set_hessian_perturbation(delta_w);
        self.linear.factor(values).ok()
    }

    /// Solves for the search direction with the current factorization. With `soc`, the
    /// constraint residual is `ws.c_soc` and the result goes to `ws.dir_soc`. Returns the
    /// relative residual of the linear solve.
    pub(crate) fn solve_direction(&mut self, mu: f64, soc: bool) -> Option<f64> {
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
        ws.refinements += self.linear.refinement_steps();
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
        for b in layout.bounds() {
            let (d, z) = (b.distance_at(it), b.mult(it));
            let dd = b.step_of(dir);
            *b.mult_mut(dir) = (mu - z * d - z * dd) / d;
        }
        Some(ratio)
    }
}

/// Why [`Iteration::direction`] has no direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum NoDirection {
    /// No perturbation gave the right inertia, or the solve with the factorization failed:
    /// the restoration phase is next.
    Inertia,
    /// The KKT solver refused the matrix (a structural error such as wrong dimensions or a
    /// failed analysis, not a singular matrix): the solve ends as a numerical failure.
    KktRefused,
}

/// Takes δ_w for the direction: remembers it for the next matrix where it is positive
/// (Algorithm IC's δ_w^last) and returns it.
fn accept(st: &mut State, delta_w: f64) -> f64 {
    if delta_w > 0.0 {
        st.delta_w_last = delta_w;
    }
    delta_w
}

/// The inertia the reduced KKT matrix must have: n positive, m negative.
pub(crate) fn expected_inertia(n: usize, m: usize) -> Inertia {
    Inertia {
        positive: n,
        negative: m,
        zero: 0,
    }
}
