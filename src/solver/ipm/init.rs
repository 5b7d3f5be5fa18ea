//! IPOPT's initialization (Wächter & Biegler 2006, §3.6): the primal point pushed into its
//! bounds, slacks, bound multipliers, and least-squares constraint multipliers.

use super::algebra::{all_finite, inf_norm};
use super::constants::*;
use super::direction::expected_inertia;
use super::iteration::{Iteration, WarmStart};
use super::kkt::KktSolver;
use super::problem::RowKind;
use crate::solver::{EvalError, Nlp};

impl<K: KktSolver> Iteration<K> {
    /// Evaluates f, ∇f, g and J at the current x.
    pub(crate) fn evaluate_current(&mut self, nlp: &dyn Nlp) -> Result<(), EvalError> {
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

    /// IPOPT's initialization: bound push, slacks, bound multipliers, least-squares y.
    pub(crate) fn initialize(
        &mut self,
        nlp: &dyn Nlp,
        warm: Option<WarmStart<'_>>,
    ) -> Result<(), EvalError> {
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
        self.curvature_tol = self.curvature_test_tol(nlp)?;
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
        // The slacks' multipliers: given by row, else from y (v_L − v_U = −y at a KKT
        // point), else IPOPT's initial value.
        let y = warm.and_then(|w| w.y);
        let (v_lower, v_upper) = warm.map_or((None, None), |w| (w.v_lower, w.v_upper));
        let slack_mult = |given: Option<&[f64]>, sign: f64, i: usize| match (given, y) {
            (Some(v), _) => v[i].max(mult_push),
            (None, Some(y)) => (sign * y[i]).max(mult_push),
            (None, None) => init,
        };
        for (k, &sk) in layout.s_lower.iter().enumerate() {
            ws.it.vl[k] = slack_mult(v_lower, -1.0, layout.slack_row[sk]);
        }
        for (k, &sk) in layout.s_upper.iter().enumerate() {
            ws.it.vu[k] = slack_mult(v_upper, 1.0, layout.slack_row[sk]);
        }
        match y {
            Some(y) => ws.it.y.copy_from_slice(y),
            None => self.least_squares_multipliers(),
        }
        Ok(())
    }

    /// α_n of the curvature test for this solve: `neg_curv_test_tol` where it is set,
    /// else `neg_curv_test_relative` times the smallest positive diagonal entry of ∇²f at
    /// the current x (over the free variables) on a problem without inequalities, else 0.
    /// Evaluates ∇²f into `ws.hess` (overwritten by the first iteration's Hessian) with y
    /// set to 0 (set afterwards by the initialization), its diagonal into `ws.diag_x`.
    fn curvature_test_tol(&mut self, nlp: &dyn Nlp) -> Result<f64, EvalError> {
        let opts = &self.options;
        let layout = &self.layout;
        if opts.neg_curv_test_tol > 0.0 {
            return Ok(opts.neg_curv_test_tol);
        }
        // Every inequality row has a slack with a finite bound, so the bounds are all
        // the inequalities.
        let inequalities = layout.bounds().next().is_some();
        if opts.neg_curv_test_relative <= 0.0 || inequalities {
            return Ok(0.0);
        }
        let ws = &mut self.ws;
        ws.it.y.fill(0.0);
        nlp.hessian_values(&ws.it.x, 1.0, &ws.it.y, &mut ws.hess)?;
        // The diagonal, duplicate entries summed (into a work vector the least-squares
        // multipliers overwrite).
        let diag = &mut ws.diag_x;
        diag.fill(0.0);
        for ((&r, &c), &v) in layout.hess.rows.iter().zip(&layout.hess.cols).zip(&ws.hess) {
            if r == c {
                diag[r] += v;
            }
        }
        let mut weakest = f64::INFINITY;
        for (&d, &fixed) in diag.iter().zip(&layout.fixed) {
            if !fixed && d > 0.0 && d < weakest {
                weakest = d;
            }
        }
        Ok(if weakest.is_finite() {
            opts.neg_curv_test_relative * weakest
        } else {
            0.0
        })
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
        // lag_x with y = 0: ∇f − z_L + z_U; lag_s with y = 0: −v_L + v_U. The slacks' rows
        // w_s − y = −lag_s(0) are eliminated into the inequality rows: J w_x − y = −lag_s(0).
        ws.update_lagrangian(layout);
        for j in 0..n {
            ws.diag_x[j] = 1.0;
            ws.rhs[j] = -ws.lag_x[j];
        }
        for i in 0..m {
            let (d, r) = match layout.rows[i] {
                RowKind::Equality => (0.0, 0.0),
                RowKind::Inequality(k) => (-1.0, -ws.lag_s[k]),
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
