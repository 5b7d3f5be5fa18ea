//! Options of the interior-point solver, with IPOPT's names and defaults.

use super::IpmError;

/// How the barrier parameter μ is driven to zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MuStrategy {
    /// IPOPT's monotone Fiacco–McCormick rule: μ is decreased by
    /// `μ ← max(tol/10, min(κ_μ μ, μ^θ_μ))` once the barrier problem is solved to
    /// `κ_ε μ`, and the filter is reset.
    #[default]
    Monotone,
    /// IPOPT's adaptive strategy (`mu_strategy adaptive` with its default quality-function
    /// oracle and obj-constr-filter globalization; Nocedal, Wächter & Waltz 2009): μ is
    /// chosen every iteration from the affine-scaling and centring directions while the
    /// iterates make progress, and by the monotone rule otherwise. See the `barrier`
    /// module.
    Adaptive,
}

/// Options of [`IpmSolver`](super::IpmSolver). Names and defaults follow IPOPT.
#[derive(Debug, Clone, PartialEq)]
pub struct IpmOptions {
    /// Tolerance on IPOPT's scaled overall optimality error E₀ (default 1e-8).
    pub tol: f64,
    /// Tolerance on the unscaled constraint violation max |g − bound| (default 1e-8).
    pub constr_viol_tol: f64,
    /// Tolerance on the unscaled dual infeasibility ‖∇f + Jᵀy − z_L + z_U‖∞ (default 1e-6).
    pub dual_inf_tol: f64,
    /// Tolerance on the unscaled complementarity max (x − x_L)·z_L, … (default 1e-8).
    pub compl_inf_tol: f64,
    /// Maximum number of iterations, restoration iterations included (default 3000).
    pub max_iter: usize,
    /// Barrier parameter update rule (default monotone).
    pub mu_strategy: MuStrategy,
    /// Initial barrier parameter (default 0.1).
    pub mu_init: f64,
    /// Monotone barrier decrease factor κ_μ (default 0.2).
    pub mu_linear_decrease_factor: f64,
    /// Monotone barrier superlinear exponent θ_μ (default 1.5).
    pub mu_superlinear_decrease_power: f64,
    /// κ_ε: the barrier problem counts as solved when E_μ ≤ κ_ε μ (default 10).
    pub barrier_tol_factor: f64,
    /// τ_min in the fraction-to-the-boundary rule τ = max(τ_min, 1 − μ) (default 0.99).
    pub tau_min: f64,
    /// κ₁: absolute push of the initial point into the bounds (default 1e-2).
    pub bound_push: f64,
    /// κ₂: relative push of the initial point into the bounds (default 1e-2).
    pub bound_frac: f64,
    /// Initial value of the bound multipliers (default 1).
    pub bound_mult_init_val: f64,
    /// Least-squares multiplier estimates larger than this (∞-norm) are replaced by zero
    /// (default 1000).
    pub constr_mult_init_max: f64,
    /// κ_σ: safeguard of the bound multipliers against the primal-dual centrality
    /// (default 1e10).
    pub kappa_sigma: f64,
    /// Maximum number of second-order corrections per line search (default 4).
    pub max_soc: usize,
    /// Absolute and relative push of a warm-start point into the bounds (default 1e-3).
    pub warm_start_bound_push: f64,
    /// Lower limit of warm-start bound multipliers (default 1e-3).
    pub warm_start_mult_bound_push: f64,
    /// Static regularization δ_d subtracted from the dual block of the (equilibrated) KKT
    /// matrix before every factorization (default 1e-10). The unpivoted factorizations need
    /// it; iterative refinement removes it from the directions, as long as it stays below
    /// the dual block's smallest eigenvalues. Those shrink on fine time grids (like h² on
    /// the hopper's stance): `hopper` lowers it there.
    pub static_dual_regularization: f64,
    /// IPOPT's `neg_curv_test_tol` (α_n of Zavala & Chiang 2014): if > 0, a factorization
    /// of the wrong inertia (but nonsingular) is not perturbed when its direction d has
    /// sufficiently positive curvature, dᵀ(W + Σ + δ_w I)d ≥ α_n ‖d‖², the test taken with
    /// the primal regularization (IPOPT's `neg_curv_test_reg yes`). Default 0: the inertia
    /// test alone (IPOPT's default). Where it is > 0 it applies to every problem, and
    /// [`neg_curv_test_relative`](Self::neg_curv_test_relative) is ignored.
    pub neg_curv_test_tol: f64,
    /// κ_n of a curvature test scaled by the objective, on problems without inequalities
    /// (not IPOPT's): where [`neg_curv_test_tol`](Self::neg_curv_test_tol) is 0, κ_n > 0
    /// and the problem has neither variable bounds nor inequality rows (fixed variables do
    /// not count), the test above runs with α_n = κ_n · c_f, c_f the smallest positive
    /// diagonal entry of ∇²f at the starting point (the objective's weakest curvature, in
    /// its units: scaling f by a factor scales α_n alike). A problem whose ∇²f(x₀) has no
    /// positive diagonal entry, and every problem with inequalities (the restoration
    /// problem among them), keeps the inertia test alone. Default 0 (IPOPT's behaviour:
    /// no test); κ_n = 1 asks for at least the objective's own weakest curvature along the
    /// direction.
    pub neg_curv_test_relative: f64,
    /// IPOPT's `adaptive_mu_safeguard_factor` (undocumented there): with the adaptive
    /// barrier update, μ is kept at or above this factor times the larger of the average
    /// dual and primal infeasibilities relative to their first values, so that μ does not
    /// fall while the iterate is far from feasible. Default 0 (IPOPT's): no safeguard.
    pub adaptive_mu_safeguard_factor: f64,
    /// With the adaptive barrier update on a problem with bounds: whether a solve that ends
    /// at a point of local infeasibility (its restoration phase converged to a minimizer of
    /// the constraint violation) is solved once more from its starting point with the
    /// monotone rule, in the iterations left (default true). Not IPOPT's: from far-off
    /// starts the adaptive update drives μ down while the iterate is far from feasible,
    /// and its restoration phases can end where the monotone rule's do not.
    pub monotone_restart: bool,
    /// Whether the restoration phase may be entered (default true; it is switched off
    /// inside the restoration phase itself).
    pub restoration: bool,
    /// Whether [`IpmSolver::new`](super::IpmSolver::new) also builds the restoration
    /// problem's solver, so that no iteration allocates, a first entry into the
    /// restoration phase included (default false: it is built on the first entry, and a
    /// problem that never needs it does not pay its memory). For repeated warm-started
    /// solves (model-predictive control).
    pub preallocate_restoration: bool,
    /// Whether the KKT solver builds at once what it would otherwise build at its first
    /// breakdown ([`KktSolver::prepare_fallback`](super::kkt::KktSolver::prepare_fallback):
    /// the pivoting factorization of [`PivotingFallback`](super::kkt::PivotingFallback) and
    /// of the solvers built on it), so that no iteration allocates (default false: a solve
    /// that never breaks down does not pay its memory). For repeated warm-started solves,
    /// with [`preallocate_restoration`](Self::preallocate_restoration).
    pub preallocate_fallback: bool,
}

impl Default for IpmOptions {
    fn default() -> Self {
        Self {
            tol: 1e-8,
            constr_viol_tol: 1e-8,
            dual_inf_tol: 1e-6,
            compl_inf_tol: 1e-8,
            max_iter: 3000,
            mu_strategy: MuStrategy::Monotone,
            mu_init: 0.1,
            mu_linear_decrease_factor: 0.2,
            mu_superlinear_decrease_power: 1.5,
            barrier_tol_factor: 10.0,
            tau_min: 0.99,
            bound_push: 1e-2,
            bound_frac: 1e-2,
            bound_mult_init_val: 1.0,
            constr_mult_init_max: 1000.0,
            kappa_sigma: 1e10,
            max_soc: 4,
            warm_start_bound_push: 1e-3,
            warm_start_mult_bound_push: 1e-3,
            static_dual_regularization: crate::solver::ipm::kkt::STATIC_DUAL_REGULARIZATION,
            neg_curv_test_tol: 0.0,
            neg_curv_test_relative: 0.0,
            adaptive_mu_safeguard_factor: 0.0,
            monotone_restart: true,
            restoration: true,
            preallocate_restoration: false,
            preallocate_fallback: false,
        }
    }
}

impl IpmOptions {
    /// Checks every option against its admissible range.
    ///
    /// # Errors
    /// [`IpmError::InvalidOption`] naming the first offending option and the reason.
    pub fn validate(&self) -> Result<(), IpmError> {
        positive("tol", self.tol)?;
        positive("constr_viol_tol", self.constr_viol_tol)?;
        positive("dual_inf_tol", self.dual_inf_tol)?;
        positive("compl_inf_tol", self.compl_inf_tol)?;
        positive("mu_init", self.mu_init)?;
        open_unit("mu_linear_decrease_factor", self.mu_linear_decrease_factor)?;
        if !(self.mu_superlinear_decrease_power > 1.0 && self.mu_superlinear_decrease_power < 2.0) {
            return Err(invalid(
                "mu_superlinear_decrease_power",
                self.mu_superlinear_decrease_power,
                "must lie in (1, 2)",
            ));
        }
        positive("barrier_tol_factor", self.barrier_tol_factor)?;
        open_unit("tau_min", self.tau_min)?;
        open_half("bound_push", self.bound_push)?;
        open_half("bound_frac", self.bound_frac)?;
        positive("bound_mult_init_val", self.bound_mult_init_val)?;
        if self.constr_mult_init_max.is_nan() || self.constr_mult_init_max < 0.0 {
            return Err(invalid(
                "constr_mult_init_max",
                self.constr_mult_init_max,
                "must be ≥ 0",
            ));
        }
        open_half("warm_start_bound_push", self.warm_start_bound_push)?;
        positive(
            "warm_start_mult_bound_push",
            self.warm_start_mult_bound_push,
        )?;
        if self.kappa_sigma.is_nan() || self.kappa_sigma < 1.0 {
            return Err(invalid("kappa_sigma", self.kappa_sigma, "must be ≥ 1"));
        }
        if !(self.neg_curv_test_tol >= 0.0 && self.neg_curv_test_tol.is_finite()) {
            return Err(invalid(
                "neg_curv_test_tol",
                self.neg_curv_test_tol,
                "must be finite and ≥ 0",
            ));
        }
        if !(self.neg_curv_test_relative >= 0.0 && self.neg_curv_test_relative.is_finite()) {
            return Err(invalid(
                "neg_curv_test_relative",
                self.neg_curv_test_relative,
                "must be finite and ≥ 0",
            ));
        }
        if !(self.adaptive_mu_safeguard_factor >= 0.0
            && self.adaptive_mu_safeguard_factor.is_finite())
        {
            return Err(invalid(
                "adaptive_mu_safeguard_factor",
                self.adaptive_mu_safeguard_factor,
                "must be finite and ≥ 0",
            ));
        }
        if !(self.static_dual_regularization >= 0.0 && self.static_dual_regularization < 1.0) {
            return Err(invalid(
                "static_dual_regularization",
                self.static_dual_regularization,
                "must lie in [0, 1)",
            ));
        }
        Ok(())
    }
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> IpmError {
    IpmError::InvalidOption {
        name,
        value: value.to_string(),
        reason,
    }
}

fn positive(name: &'static str, v: f64) -> Result<(), IpmError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, v, "must be finite and > 0"))
    }
}

fn open_unit(name: &'static str, v: f64) -> Result<(), IpmError> {
    if v > 0.0 && v < 1.0 {
        Ok(())
    } else {
        Err(invalid(name, v, "must lie in (0, 1)"))
    }
}

fn open_half(name: &'static str, v: f64) -> Result<(), IpmError> {
    if v > 0.0 && v < 0.5 {
        Ok(())
    } else {
        Err(invalid(name, v, "must lie in (0, 0.5)"))
    }
}
