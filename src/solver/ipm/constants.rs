//! IPOPT's filter and line-search constants (Wächter & Biegler 2006, §2 and §3).

/// γ_θ: required relative decrease of θ.
pub(crate) const GAMMA_THETA: f64 = 1e-5;
/// γ_φ: required decrease of φ relative to θ.
pub(crate) const GAMMA_PHI: f64 = 1e-8;
/// δ of the switching condition.
pub(crate) const DELTA: f64 = 1.0;
/// s_θ of the switching condition.
pub(crate) const S_THETA: f64 = 1.1;
/// s_φ of the switching condition.
pub(crate) const S_PHI: f64 = 2.3;
/// η_φ of the Armijo condition.
pub(crate) const ETA_PHI: f64 = 1e-8;
/// γ_α: safety factor of the minimal step size.
pub(crate) const ALPHA_MIN_FRAC: f64 = 0.05;
/// κ_soc: required θ reduction by a second-order correction.
pub(crate) const KAPPA_SOC: f64 = 0.99;
/// Inertia correction (Algorithm IC): δ̄_w⁰, δ̄_w^min, δ̄_w^max, κ_w⁻, κ_w⁺, κ̄_w⁺.
pub(crate) const DELTA_W_FIRST: f64 = 1e-4;
/// Smallest Hessian perturbation.
pub(crate) const DELTA_W_MIN: f64 = 1e-20;
/// Largest Hessian perturbation before giving up.
pub(crate) const DELTA_W_MAX: f64 = 1e20;
/// Decrease factor of the remembered perturbation.
pub(crate) const KAPPA_W_MINUS: f64 = 1.0 / 3.0;
/// Increase factor when a perturbation was remembered.
pub(crate) const KAPPA_W_PLUS: f64 = 8.0;
/// Increase factor for a first perturbation.
pub(crate) const KAPPA_W_PLUS_BAR: f64 = 100.0;
/// δ̄_c and κ_c of the constraint-block perturbation δ_c = δ̄_c μ^κ_c.
pub(crate) const DELTA_C_BAR: f64 = 1e-8;
/// Exponent of the constraint-block perturbation.
pub(crate) const KAPPA_C: f64 = 0.25;
/// A solve whose relative residual exceeds this is treated as a singular matrix.
pub(crate) const MAX_RESIDUAL_RATIO: f64 = 1e-6;
/// Components of a step below this relative size make it a "tiny step".
pub(crate) const TINY_STEP: f64 = 10.0 * f64::EPSILON;
/// IPOPT's `obj_max_inc`: a trial point whose barrier objective rises by more than this
/// many orders of magnitude is rejected.
pub(crate) const OBJ_MAX_INC: f64 = 5.0;
/// IPOPT's `filter_reset_trigger`: the filter is cleared after this many line searches in a
/// row whose accepted point came after a rejection by the filter.
pub(crate) const FILTER_RESET_TRIGGER: usize = 5;
/// IPOPT's `max_filter_resets`, its documented limit on those resets in a solve. (IPOPT's
/// `FilterLSAcceptor` never counts them, so it resets without limit.) Measured from 100
/// perturbed starts per seed, seeds 1–3 (σ 0.1): the back and front flips converge from
/// 298 / 300 and 300 / 300 with this limit or none, 295 and 299 without resets; the
/// pure-dynamics task from 297 (298 without), the hops from all 600 either way.
pub(crate) const MAX_FILTER_RESETS: usize = 5;
