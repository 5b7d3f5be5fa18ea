//! Residuals and merit quantities of an iterate: constraint residual c(x, s), gradients of
//! the Lagrangian, complementarity, IPOPT's optimality errors, and the barrier objective.

use super::algebra::{inf_norm, l1_norm};
use super::iterate::Iterate;
use super::problem::{Layout, RowKind};

/// IPOPT's κ_d: weight of the damping term for variables bounded on one side only.
pub(crate) const KAPPA_D: f64 = 1e-5;
/// IPOPT's s_max in the scaling of the optimality error.
const S_MAX: f64 = 100.0;

/// The constraint residual `c` (eq rows `g − g_L`, inequality rows `g − s`, free rows 0)
/// into `c`; returns (‖c‖₁, ‖c‖∞).
pub(crate) fn constraint_residual(
    layout: &Layout,
    g: &[f64],
    s: &[f64],
    c: &mut [f64],
) -> (f64, f64) {
    let mut l1 = 0.0;
    let mut linf = 0.0f64;
    for i in 0..layout.m {
        let r = match layout.rows[i] {
            RowKind::Equality => g[i] - layout.g_l[i],
            RowKind::Inequality(k) => g[i] - s[k],
            RowKind::Free => 0.0,
        };
        c[i] = r;
        l1 += r.abs();
        linf = linf.max(r.abs());
    }
    (l1, linf)
}

/// `out = Jᵀ y` from the Jacobian triplets.
pub(crate) fn jac_t_mul(layout: &Layout, jac: &[f64], y: &[f64], out: &mut [f64]) {
    out.fill(0.0);
    for ((&i, &j), &v) in layout.jac.rows.iter().zip(&layout.jac.cols).zip(jac) {
        out[j] += v * y[i];
    }
}

/// Gradients of the Lagrangian: `lag_x = ∇f + Jᵀy − z_L + z_U` (0 at fixed variables) and
/// `lag_s = −y_I − v_L + v_U`. `jty` must hold Jᵀy.
pub(crate) fn lagrangian_gradients(
    layout: &Layout,
    it: &Iterate,
    grad: &[f64],
    jty: &[f64],
    lag_x: &mut [f64],
    lag_s: &mut [f64],
) {
    for j in 0..layout.n {
        lag_x[j] = if layout.fixed[j] {
            0.0
        } else {
            grad[j] + jty[j]
        };
    }
    for (k, &i) in layout.slack_row.iter().enumerate() {
        lag_s[k] = -it.y[i];
    }
    for b in layout.bounds() {
        let lag = if b.on_slack { &mut *lag_s } else { &mut *lag_x };
        lag[b.index] -= b.sign() * b.mult(it);
    }
}

/// (distance to the bound, its multiplier) for every finite bound of the variables and the
/// slacks, in the layout's order (x_L, x_U, s_L, s_U).
pub(crate) fn bound_pairs<'a>(
    layout: &'a Layout,
    it: &'a Iterate,
) -> impl Iterator<Item = (f64, f64)> + 'a {
    layout
        .bounds()
        .map(move |b| (b.distance_at(it), b.mult(it)))
}

/// max |(x − x_L) z_L − μ|, … over all finite bounds of variables and slacks.
pub(crate) fn complementarity(layout: &Layout, it: &Iterate, mu: f64) -> f64 {
    bound_pairs(layout, it).fold(0.0f64, |e, (d, z)| e.max((d * z - mu).abs()))
}

/// The scaling factors (s_d, s_c) of IPOPT's optimality error.
pub(crate) fn error_scaling(it: &Iterate) -> (f64, f64) {
    let (z1, nz) = it.bound_mult_l1();
    let y1 = l1_norm(&it.y);
    let count = it.y.len() + nz;
    let s_d = if count > 0 {
        (S_MAX.max((y1 + z1) / count as f64)) / S_MAX
    } else {
        1.0
    };
    let s_c = if nz > 0 {
        (S_MAX.max(z1 / nz as f64)) / S_MAX
    } else {
        1.0
    };
    (s_d, s_c)
}

/// Unscaled error measures of an iterate.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Errors {
    /// ‖c(x, s)‖∞.
    pub primal: f64,
    /// ‖c(x, s)‖₁ (the filter's θ).
    pub theta: f64,
    /// max(‖lag_x‖∞, ‖lag_s‖∞).
    pub dual: f64,
    /// Complementarity with target 0.
    pub compl: f64,
    /// Scaling factors of the optimality error.
    pub s_d: f64,
    /// Scaling factor of complementarity.
    pub s_c: f64,
}

impl Errors {
    /// IPOPT's scaled barrier error E_μ (E₀ for μ = 0); `compl_mu` is the complementarity
    /// against target μ.
    pub fn scaled(&self, compl_mu: f64) -> f64 {
        (self.dual / self.s_d)
            .max(self.primal)
            .max(compl_mu / self.s_c)
    }

    /// Collects the error measures.
    pub fn compute(
        layout: &Layout,
        it: &Iterate,
        lag_x: &[f64],
        lag_s: &[f64],
        theta: (f64, f64),
    ) -> Self {
        let dual_x = inf_norm(lag_x);
        let (s_d, s_c) = error_scaling(it);
        Self {
            primal: theta.1,
            theta: theta.0,
            dual: dual_x.max(inf_norm(lag_s)),
            compl: complementarity(layout, it, 0.0),
            s_d,
            s_c,
        }
    }
}

/// The barrier objective φ_μ(x, s) = f − μ Σ ln(distances) + κ_d μ Σ (one-sided distances).
/// Returns +∞ if a distance is not positive.
pub(crate) fn barrier_objective(layout: &Layout, f: f64, x: &[f64], s: &[f64], mu: f64) -> f64 {
    let mut phi = f;
    let mut logs = 0.0;
    let mut damp = 0.0;
    for b in layout.bounds() {
        let d = b.distance(b.of(x, s));
        if d <= 0.0 {
            return f64::INFINITY;
        }
        logs += d.ln();
        if !b.two_sided {
            damp += d;
        }
    }
    phi += -mu * logs + KAPPA_D * mu * damp;
    phi
}

/// Gradients of the barrier terms (without ∇f) with respect to x and s, added into
/// `phi_x` (n) and written into `phi_s` (ns).
pub(crate) fn barrier_gradient(
    layout: &Layout,
    x: &[f64],
    s: &[f64],
    mu: f64,
    phi_x: &mut [f64],
    phi_s: &mut [f64],
) {
    phi_s.fill(0.0);
    for b in layout.bounds() {
        let d = b.distance(b.of(x, s));
        let phi = if b.on_slack { &mut *phi_s } else { &mut *phi_x };
        phi[b.index] -= b.sign() * (mu / d);
        if !b.two_sided {
            phi[b.index] += b.sign() * (KAPPA_D * mu);
        }
    }
}

/// Largest violation of the constraint bounds by g and of the variable bounds by x.
pub(crate) fn bound_violation(layout: &Layout, x: &[f64], g: &[f64]) -> f64 {
    let mut v = 0.0f64;
    for ((&gi, &l), &u) in g.iter().zip(&layout.g_l).zip(&layout.g_u) {
        v = v.max(l - gi).max(gi - u);
    }
    for ((&xj, &l), &u) in x.iter().zip(&layout.x_l).zip(&layout.x_u) {
        v = v.max(l - xj).max(xj - u);
    }
    v
}
