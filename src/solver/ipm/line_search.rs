//! The filter line search with second-order corrections (Wächter & Biegler 2006, §2.3–2.4
//! and Algorithm A, steps) and the fraction-to-the-boundary rule.

use super::algebra::{all_finite, dot, l1_norm};
use super::constants::*;
use super::filter::Filter;
use super::iterate::Iterate;
use super::iteration::Iteration;
use super::kkt::KktSolver;
use super::log::StepKind;
use super::problem::Layout;
use super::residuals::{barrier_objective, constraint_residual};
use super::workspace::State;
use crate::solver::{EvalError, Nlp};

impl<K: KktSolver> Iteration<K> {
    /// The filter line search with second-order corrections (Wächter & Biegler 2006,
    /// Algorithm A, steps ). On success the trial point (primal, y and bound
    /// multipliers) is in `ws.trial` with f and g evaluated there. `None` means α fell
    /// below α_min: the restoration phase is next.
    pub(crate) fn line_search(&mut self, nlp: &dyn Nlp, st: &State) -> Option<LineSearchResult> {
        let mu = st.mu;
        let tau = st.tau;
        let (theta, phi, grad_phi_d, alpha_max, tiny) = {
            let layout = &self.layout;
            let ws = &self.ws;
            let theta = l1_norm(&ws.c);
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
                if let Some(f_type) = test.accepts(&mut self.ws.filter, alpha, theta_t, phi_t) {
                    self.filter_reset_heuristic();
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
                            test.accepts(&mut self.ws.filter, alpha, theta_soc, phi_soc)
                        {
                            self.filter_reset_heuristic();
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

    /// After an accepted trial point: IPOPT's filter reset heuristic (the filter is
    /// cleared after [`FILTER_RESET_TRIGGER`] line searches in a row that ended after a
    /// rejection by the filter, at most [`MAX_FILTER_RESETS`] times in a solve).
    fn filter_reset_heuristic(&mut self) {
        self.ws
            .filter
            .note_acceptance(FILTER_RESET_TRIGGER, MAX_FILTER_RESETS);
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
    pub(crate) fn accept_trial(&mut self, nlp: &dyn Nlp, mu: f64) -> Result<(), EvalError> {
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
            for b in layout.bounds() {
                let d = b.distance_at(&ws.it);
                clamp(b.mult_mut(&mut ws.it), d);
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
    /// for an h-type one (sufficient decrease of θ or φ, with φ not rising by more than
    /// [`OBJ_MAX_INC`] orders of magnitude), `None` for a rejection.
    ///
    /// As in IPOPT, the test against the current iterate comes first and the filter second,
    /// and `filter` records which of them rejected the point (for its reset heuristic).
    fn accepts(&self, filter: &mut Filter, alpha: f64, theta_t: f64, phi_t: f64) -> Option<bool> {
        if !(theta_t.is_finite() && phi_t.is_finite()) || theta_t > self.theta_max {
            return None;
        }
        let switching = self.grad_phi_d < 0.0
            && alpha * (-self.grad_phi_d).powf(S_PHI) > DELTA * self.theta.powf(S_THETA);
        let f_type = self.theta <= self.theta_min && switching;
        let to_current = if f_type {
            phi_t <= self.phi + ETA_PHI * alpha * self.grad_phi_d
        } else {
            !self.objective_jumps(phi_t)
                && (theta_t <= (1.0 - GAMMA_THETA) * self.theta
                    || phi_t <= self.phi - GAMMA_PHI * self.theta)
        };
        if !to_current {
            filter.note_rejection(false);
            return None;
        }
        if !filter.acceptable(theta_t, phi_t) {
            filter.note_rejection(true);
            return None;
        }
        Some(f_type)
    }

    /// IPOPT's `obj_max_inc` (`FilterLSAcceptor::IsAcceptableToCurrentIterate`): φ rising by
    /// more than [`OBJ_MAX_INC`] orders of magnitude above max(1, log10 |φ|).
    fn objective_jumps(&self, phi_t: f64) -> bool {
        if phi_t <= self.phi {
            return false;
        }
        let base = if self.phi.abs() > 10.0 {
            self.phi.abs().log10()
        } else {
            1.0
        };
        (phi_t - self.phi).log10() > OBJ_MAX_INC + base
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

/// Largest α ∈ (0, 1] with x + α Δx, s + α Δs at least a fraction 1 − τ of their distance
/// to the bounds away from them.
pub(crate) fn fraction_to_boundary_primal(
    layout: &Layout,
    it: &Iterate,
    dir: &Iterate,
    tau: f64,
) -> f64 {
    let mut alpha = 1.0f64;
    for b in layout.bounds() {
        let d = b.step_of(dir);
        if d < 0.0 {
            alpha = alpha.min(-tau * b.distance_at(it) / d);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn at(theta: f64, phi: f64) -> Acceptance {
        Acceptance {
            theta,
            phi,
            grad_phi_d: 1.0,
            theta_max: 1e10,
            theta_min: 1e-10,
        }
    }

    #[test]
    fn a_jump_of_the_barrier_objective_is_rejected_even_where_theta_falls() {
        let mut filter = Filter::with_capacity(4);
        // φ = 100 (log10 = 2): a rise of up to 10^(5 + 2) is admissible, 10^7.3 is not.
        let test = at(1.0, 100.0);
        assert_eq!(
            test.accepts(&mut filter, 1.0, 0.5, 100.0 + 1e7),
            Some(false)
        );
        assert_eq!(test.accepts(&mut filter, 1.0, 0.5, 100.0 + 2e7), None);
        // |φ| ≤ 10: the base is 1, so a rise of 10^6 is the limit.
        let test = at(1.0, -3.0);
        assert_eq!(
            test.accepts(&mut filter, 1.0, 0.5, -3.0 + 0.9e6),
            Some(false)
        );
        assert_eq!(test.accepts(&mut filter, 1.0, 0.5, -3.0 + 1.1e6), None);
        // A falling φ is never a jump.
        assert_eq!(test.accepts(&mut filter, 1.0, 2.0, -1e9), Some(false));
    }

    #[test]
    fn the_filter_learns_which_test_rejected_a_trial_point() {
        let test = at(1.0, 1.0);
        let mut filter = Filter::with_capacity(4);
        filter.add(0.5, 0.5);
        // θ falls enough for the current iterate, but the filter's entry dominates.
        assert_eq!(test.accepts(&mut filter, 1.0, 0.6, 2.0), None);
        assert!(
            filter.note_acceptance(1, 5),
            "a rejection by the filter counts"
        );
        filter.add(0.5, 0.5);
        // Neither θ nor φ falls: the current iterate's test rejects it first.
        assert_eq!(test.accepts(&mut filter, 1.0, 1.0, 1.0), None);
        assert!(
            !filter.note_acceptance(1, 5),
            "a rejection by the iterate's test does not"
        );
    }
}
