//! The iteration log: one record per iteration with IPOPT's columns, and a formatter that
//! prints it exactly in IPOPT's style. The solver prints nothing itself; it hands every
//! record to the caller's callback.

use std::fmt;

/// How the step that led to an iterate was accepted (IPOPT's character after `alpha_pr`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepKind {
    /// No step yet (iteration 0).
    Initial,
    /// Accepted by the Armijo condition on the barrier objective (`f`).
    FType,
    /// Accepted by the filter's sufficient decrease in θ or φ (`h`).
    HType,
    /// An `f`-type step after a second-order correction (`F`).
    FTypeSoc,
    /// An `h`-type step after a second-order correction (`H`).
    HTypeSoc,
    /// A negligible step taken in full without line search (`T`).
    Tiny,
    /// The iterate returned by the restoration phase (`R`).
    Restoration,
    /// The starting point again, where a solve that ended locally infeasible restarts with
    /// the monotone barrier rule (`M`, not IPOPT's; see
    /// [`IpmOptions::monotone_restart`](super::IpmOptions::monotone_restart)).
    Restart,
}

impl StepKind {
    /// IPOPT's one-character tag (a blank for the initial point).
    pub fn tag(self) -> char {
        match self {
            StepKind::Initial => ' ',
            StepKind::FType => 'f',
            StepKind::HType => 'h',
            StepKind::FTypeSoc => 'F',
            StepKind::HTypeSoc => 'H',
            StepKind::Tiny => 'T',
            StepKind::Restoration => 'R',
            StepKind::Restart => 'M',
        }
    }
}

/// One row of the iteration log. Residuals are unscaled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterationRecord {
    /// Iteration number (restoration iterations continue the count).
    pub iter: usize,
    /// Whether this iterate belongs to the restoration phase; printed as an `r` after the
    /// iteration number. Its `objective` and `inf_pr` are then the original problem's at the
    /// restoration iterate's x (as IPOPT prints them), the other fields the restoration
    /// problem's.
    pub restoration: bool,
    /// Objective f(x) of the original problem.
    pub objective: f64,
    /// The objective of the problem iterated: `objective`, or in the restoration phase the
    /// ℓ1 problem's ρ Σ (p + n) + ζ/2 ‖D_R (x − x_R)‖².
    pub phase_objective: f64,
    /// Primal infeasibility max |c(x, s)| of the original problem (∞-norm of the constraint
    /// residual with slacks).
    pub inf_pr: f64,
    /// Dual infeasibility ‖∇f + Jᵀy − z_L + z_U‖∞ (slack rows included).
    pub inf_du: f64,
    /// Barrier parameter μ.
    pub mu: f64,
    /// ‖(Δx, Δs)‖∞ of the step that led here (0 at iteration 0).
    pub d_norm: f64,
    /// The Hessian perturbation δ_w used for that step, if any.
    pub regularization: Option<f64>,
    /// The constraint-block perturbation δ_c of that step's factorization, if any (the
    /// direction itself is refined against the matrix without it where that converges).
    pub constraint_regularization: Option<f64>,
    /// KKT factorizations that step took (inertia-correction attempts).
    pub factorizations: usize,
    /// Iterative-refinement steps of that step's KKT solves (substitutions through the
    /// factor after the first of each solve; second-order corrections included).
    pub refinements: usize,
    /// Step size of the bound multipliers.
    pub alpha_du: f64,
    /// Step size of the primal variables (and of y).
    pub alpha_pr: f64,
    /// How the step was accepted.
    pub step_kind: StepKind,
    /// Number of line-search trials (backtracking steps + 1, second-order corrections
    /// included).
    pub ls: usize,
}

impl IterationRecord {
    /// IPOPT's header line for the log.
    pub const HEADER: &'static str = "iter    objective    inf_pr   inf_du lg(mu)  ||d||  lg(rg) alpha_du alpha_pr  ls lg(dc) fac ref";
}

/// C's `%.{prec}e`: mantissa, `e`, sign and at least two exponent digits.
pub fn c_exp(v: f64, prec: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let s = format!("{v:.prec$e}");
    match s.split_once('e') {
        Some((mant, exp)) => {
            let (sign, digits) = match exp.strip_prefix('-') {
                Some(d) => ('-', d),
                None => ('+', exp),
            };
            format!("{mant}e{sign}{digits:0>2}")
        }
        None => s,
    }
}

impl fmt::Display for IterationRecord {
    /// A row as IPOPT prints it, `%4d%c%14.7e %7.2e %7.2e %5.1f %7.2e %5s %7.2e %7.2e%c%3d`,
    /// followed by lg(δ_c), the number of factorizations and of refinement steps.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rg = match self.regularization {
            Some(d) if d > 0.0 => format!("{:5.1}", d.log10()),
            _ => "   - ".to_string(),
        };
        let dc = match self.constraint_regularization {
            Some(d) if d > 0.0 => format!("{:6.1}", d.log10()),
            _ => "    - ".to_string(),
        };
        write!(
            f,
            "{:4}{}{:>14} {:>7} {:>7} {:5.1} {:>7} {:>5} {:>7} {:>7}{}{:3} {} {:3} {:3}",
            self.iter,
            if self.restoration { 'r' } else { ' ' },
            c_exp(self.objective, 7),
            c_exp(self.inf_pr, 2),
            c_exp(self.inf_du, 2),
            self.mu.log10(),
            c_exp(self.d_norm, 2),
            rg,
            c_exp(self.alpha_du, 2),
            c_exp(self.alpha_pr, 2),
            self.step_kind.tag(),
            self.ls,
            dc,
            self.factorizations,
            self.refinements
        )
    }
}
