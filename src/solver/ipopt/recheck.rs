//! Independent, unscaled checks of IPOPT's final point, in the sign convention of
//! [`crate::nlp`]: L = f + yᵀg − z_Lᵀ(x − x_L) + z_Uᵀ(x − x_U).
//!
//! - primal: the largest violation of g_L ≤ g(x) ≤ g_U and x_L ≤ x ≤ x_U;
//! - dual: ‖∇f + Jᵀy − z_L + z_U‖∞;
//! - sign: how far a multiplier has the wrong sign for the bound it belongs to: z_L, z_U < 0,
//!   or a constraint multiplier pushing against a side that has no bound (y < 0 needs a finite
//!   g_L, y > 0 a finite g_U). It is the residual of IPOPT's slack equations, so it is held to
//!   the dual tolerance;
//! - complementarity: the largest |z_L,i (x_i − x_L,i)|, |z_U,i (x_U,i − x_i)|, and for an
//!   inequality constraint |min(y,0) (g − g_L)|, |max(y,0) (g_U − g)|.
//!
//! A fixed variable (x_L = x_U) is treated as IPOPT's default `fixed_variable_treatment
//! make_parameter` treats it, as a constant: both bounds are active, any z_L − z_U is a valid
//! pair of multipliers, and the one that zeroes its row of the dual residual is reported.
//! The NLP is evaluated under [`catch_unwind`]; a failure or a panic makes every measure
//! infinite, so that the point cannot count as converged.

use std::panic::{AssertUnwindSafe, catch_unwind};

use super::callbacks::panic_message;
use super::problem::{Bounds, Iterate};
use crate::solver::{EvalError, Nlp, SparsityPattern};

/// The measures of a final point (all ∞ if the NLP could not be evaluated there).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residuals {
    /// f(x), NaN if it could not be evaluated.
    pub objective: f64,
    /// Largest violation of a constraint or a variable bound (units of g and x).
    pub max_constraint_violation: f64,
    /// ‖∇f + Jᵀy − z_L + z_U‖∞ (units of ∇f).
    pub dual_infeasibility: f64,
    /// Largest wrong-signed part of a multiplier (units of ∇f).
    pub multiplier_sign_violation: f64,
    /// Largest complementarity product (units of f).
    pub complementarity: f64,
}

impl Residuals {
    fn unevaluable() -> Self {
        Self {
            objective: f64::NAN,
            max_constraint_violation: f64::INFINITY,
            dual_infeasibility: f64::INFINITY,
            multiplier_sign_violation: f64::INFINITY,
            complementarity: f64::INFINITY,
        }
    }
}

/// Evaluates the final point. Repairs the multipliers of `iterate` that the sign
/// convention fixes: zero where a bound is infinite, and the multipliers of fixed
/// variables (see the [module documentation](self)).
///
/// # Errors
/// The first evaluation failure or panic of the NLP, as text.
pub(super) fn residuals(
    nlp: &dyn Nlp,
    bounds: &Bounds,
    jacobian: &SparsityPattern,
    iterate: &mut Iterate,
) -> Result<Residuals, String> {
    let evaluated = catch_unwind(AssertUnwindSafe(|| {
        evaluate(nlp, bounds, jacobian, iterate)
    }));
    match evaluated {
        Ok(Ok(residuals)) => Ok(residuals),
        Ok(Err(error)) => Err(format!("at the final point: {error}")),
        Err(payload) => Err(format!(
            "at the final point: panicked: {}",
            panic_message(&*payload)
        )),
    }
}

/// [`residuals`], or all-infinite measures and the failure.
pub(super) fn residuals_or_infinite(
    nlp: &dyn Nlp,
    bounds: &Bounds,
    jacobian: &SparsityPattern,
    iterate: &mut Iterate,
) -> (Residuals, Option<String>) {
    match residuals(nlp, bounds, jacobian, iterate) {
        Ok(residuals) => (residuals, None),
        Err(failure) => (Residuals::unevaluable(), Some(failure)),
    }
}

fn evaluate(
    nlp: &dyn Nlp,
    bounds: &Bounds,
    jacobian: &SparsityPattern,
    iterate: &mut Iterate,
) -> Result<Residuals, EvalError> {
    let finite = |values: &[f64]| values.iter().all(|value| value.is_finite());
    let all = [&iterate.x, &iterate.y, &iterate.z_lower, &iterate.z_upper];
    if !all.iter().all(|values| finite(values)) {
        return Err(EvalError("IPOPT's final iterate is not finite".to_string()));
    }
    let x = &iterate.x;
    let objective = nlp.objective(x)?;
    let mut g = vec![0.0; bounds.g_lower.len()];
    nlp.constraints(x, &mut g)?;
    let mut dual = vec![0.0; x.len()];
    nlp.gradient(x, &mut dual)?;
    let mut values = vec![0.0; jacobian.len()];
    nlp.jacobian_values(x, &mut values)?;
    for ((&row, &col), &value) in jacobian.rows.iter().zip(&jacobian.cols).zip(&values) {
        dual[col] += value * iterate.y[row];
    }
    // `f64::max` ignores NaN, so non-finite values are caught here, before the maxima.
    if !objective.is_finite() || !g.iter().chain(&dual).all(|value| value.is_finite()) {
        return Err(EvalError(
            "the objective, constraints or derivatives are not finite at the final point"
                .to_string(),
        ));
    }

    let mut violation = 0.0_f64;
    let mut sign = 0.0_f64;
    let mut complementarity = 0.0_f64;
    for (i, &gi) in g.iter().enumerate() {
        let (lower, upper, y) = (bounds.g_lower[i], bounds.g_upper[i], iterate.y[i]);
        violation = violation.max(lower - gi).max(gi - upper);
        if lower == upper {
            continue;
        }
        let (pull_down, push_up) = ((-y).max(0.0), y.max(0.0));
        if lower.is_finite() {
            complementarity = complementarity.max(pull_down * (gi - lower).abs());
        } else {
            sign = sign.max(pull_down);
        }
        if upper.is_finite() {
            complementarity = complementarity.max(push_up * (upper - gi).abs());
        } else {
            sign = sign.max(push_up);
        }
    }

    let mut dual_infeasibility = 0.0_f64;
    for (i, &xi) in x.iter().enumerate() {
        let (lower, upper) = (bounds.x_lower[i], bounds.x_upper[i]);
        violation = violation.max(lower - xi).max(xi - upper);
        if !lower.is_finite() {
            iterate.z_lower[i] = 0.0;
        }
        if !upper.is_finite() {
            iterate.z_upper[i] = 0.0;
        }
        if lower == upper {
            // Fixed: the residual of this row, ∇f + Jᵀy, is absorbed by z_L − z_U.
            iterate.z_lower[i] = dual[i].max(0.0);
            iterate.z_upper[i] = (-dual[i]).max(0.0);
        }
        let (z_lower, z_upper) = (iterate.z_lower[i], iterate.z_upper[i]);
        sign = sign.max(-z_lower).max(-z_upper);
        if lower.is_finite() {
            complementarity = complementarity.max((z_lower * (xi - lower)).abs());
        }
        if upper.is_finite() {
            complementarity = complementarity.max((z_upper * (upper - xi)).abs());
        }
        dual_infeasibility = dual_infeasibility.max((dual[i] - z_lower + z_upper).abs());
    }

    Ok(Residuals {
        objective,
        max_constraint_violation: violation,
        dual_infeasibility,
        multiplier_sign_violation: sign,
        complementarity,
    })
}
