//! The memory of one solve: every vector of the iteration, allocated once per problem
//! structure, and the iteration's scalar state.

use super::filter::Filter;
use super::iterate::Iterate;
use super::problem::Layout;
use super::residuals::{jac_t_mul, lagrangian_gradients};

/// All vectors of one solve, allocated once.
#[derive(Debug, Clone)]
pub(crate) struct Workspace {
    pub it: Iterate,
    pub trial: Iterate,
    pub dir: Iterate,
    pub dir_soc: Iterate,
    /// The affine-scaling direction (μ = 0) and the centring direction of the adaptive
    /// barrier update.
    pub dir_aff: Iterate,
    pub dir_cen: Iterate,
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
    /// The adaptive barrier update's filter of (θ, f) pairs, without margins.
    pub mu_filter: Filter,
    /// Iterative-refinement steps of the KKT solves since the last direction began
    /// (second-order corrections included).
    pub refinements: usize,
    /// Whether f, ∇f, g, J and the residuals belong to the current x.
    pub evaluated: bool,
}

impl Workspace {
    pub fn new(layout: &Layout, max_iter: usize) -> Self {
        let (n, m, ns) = (layout.n, layout.m, layout.ns());
        Self {
            it: Iterate::zeros(layout),
            trial: Iterate::zeros(layout),
            dir: Iterate::zeros(layout),
            dir_soc: Iterate::zeros(layout),
            dir_aff: Iterate::zeros(layout),
            dir_cen: Iterate::zeros(layout),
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
            mu_filter: Filter::with_capacity(max_iter.min(100_000) + 8),
            refinements: 0,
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
    /// Adaptive barrier update: whether the iteration is in the free mode, μ_max (negative
    /// until set from the first iterate), and whether the last step was a tiny one.
    pub free_mu: bool,
    pub mu_max: f64,
    pub tiny_step: bool,
    /// The safeguard's reference infeasibilities (negative until set from the first
    /// iterate; see [`IpmOptions::adaptive_mu_safeguard_factor`](super::IpmOptions)).
    pub init_dual_inf: f64,
    pub init_primal_inf: f64,
}

impl Workspace {
    /// Recomputes Jᵀy and the gradients of the Lagrangian (`lag_x`, `lag_s`) at the current
    /// iterate from its `grad` and `jac`.
    pub fn update_lagrangian(&mut self, layout: &Layout) {
        jac_t_mul(layout, &self.jac, &self.it.y, &mut self.jty);
        lagrangian_gradients(
            layout,
            &self.it,
            &self.grad,
            &self.jty,
            &mut self.lag_x,
            &mut self.lag_s,
        );
    }
}
