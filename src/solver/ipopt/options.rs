//! Settings of the IPOPT backend and their validation.
//!
//! Besides the settings named here, every solve sets these IPOPT options (a raw option in
//! [`IpoptOptions::extra`] with the same name overrides them, except that the Hessian is
//! always exact):
//!
//! | option | value | why |
//! |---|---|---|
//! | `hessian_approximation` | `exact` | the NLP provides exact second derivatives |
//! | `acceptable_tol`, `acceptable_constr_viol_tol`, `acceptable_dual_inf_tol`, `acceptable_compl_inf_tol` | the strict `tol`, `constr_viol_tol`, `dual_inf_tol`, `compl_inf_tol` | an "acceptable" stop can then happen only at a point that meets the strict tolerances |
//! | `option_file_name` | `""` | no `ipopt.opt` is read from the working directory |
//! | `sb` | `yes` | no banner on stdout |
//! | `bound_relax_factor` | [`IpoptOptions::bound_relax_factor`], 0 by default | a relaxed inequality ends on its relaxed bound: violated, and with a complementarity of multiplier × relaxation against the true bound |
//!
//! IPOPT's scaled overall error is bounded by `tol`; its unscaled constraint violation,
//! dual infeasibility and complementarity by the three other tolerances, which are the ones
//! [`super::recheck`] checks again on the final point.

use std::path::PathBuf;

use super::error::IpoptError;

/// IPOPT's barrier-parameter update (`mu_strategy`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MuStrategy {
    /// Fiacco–McCormick: μ decreases once the barrier problem is solved well enough.
    #[default]
    Monotone,
    /// μ chosen anew every iteration (quality-function oracle).
    Adaptive,
}

impl MuStrategy {
    /// The value IPOPT expects for `mu_strategy`.
    pub fn as_str(self) -> &'static str {
        match self {
            MuStrategy::Monotone => "monotone",
            MuStrategy::Adaptive => "adaptive",
        }
    }
}

/// The value of a raw IPOPT option, in the type IPOPT registers the option with.
#[derive(Debug, Clone, PartialEq)]
pub enum OptionValue {
    /// An integer option (`AddIpoptIntOption`).
    Int(i32),
    /// A floating-point option (`AddIpoptNumOption`).
    Num(f64),
    /// A string option (`AddIpoptStrOption`).
    Str(String),
}

impl std::fmt::Display for OptionValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OptionValue::Int(value) => write!(f, "{value}"),
            OptionValue::Num(value) => write!(f, "{value:e}"),
            OptionValue::Str(value) => write!(f, "{value:?}"),
        }
    }
}

/// One IPOPT option passed through unchanged, for instance from the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct RawOption {
    /// IPOPT's option name, e.g. `"linear_solver"`.
    pub name: String,
    /// The value, of the type IPOPT registers the option with.
    pub value: OptionValue,
}

impl RawOption {
    /// A raw option `name = value`.
    pub fn new(name: impl Into<String>, value: OptionValue) -> Self {
        Self {
            name: name.into(),
            value,
        }
    }
}

/// Settings of an IPOPT solve. All tolerances are absolute and unscaled except `tol`.
#[derive(Debug, Clone, PartialEq)]
pub struct IpoptOptions {
    /// IPOPT's `tol`: bound on the scaled overall optimality error. Default 1e-8.
    pub tol: f64,
    /// Largest accepted constraint or bound violation, in the units of g and x. Default 1e-8.
    pub constr_viol_tol: f64,
    /// Largest accepted ‖∇f + Jᵀy − z_L + z_U‖∞, in the units of ∇f. Default 1e-6.
    pub dual_inf_tol: f64,
    /// Largest accepted complementarity (multiplier × distance to its bound). Default 1e-6
    /// (IPOPT's own default is 1e-4).
    pub compl_inf_tol: f64,
    /// Iteration limit (`max_iter`). Default 3000.
    pub max_iter: u32,
    /// Verbosity of IPOPT's log on stdout, 0 (silent, the default) to 12; 5 is IPOPT's usual
    /// iteration log.
    pub print_level: i32,
    /// Barrier-parameter strategy. Default [`MuStrategy::Monotone`].
    pub mu_strategy: MuStrategy,
    /// IPOPT's `bound_relax_factor`: before the solve, IPOPT widens every inequality and
    /// bound by δ = factor × max(1, |bound|), and its final point may use the widened room.
    /// For variable bounds IPOPT projects the result back (`honor_original_bounds`); for
    /// constraints it does not, so an active inequality ends δ outside its bound, and its
    /// complementarity against the true bound (what [`super::recheck`] checks) is |y| · δ.
    /// Measured: IPOPT's default 1e-8 ends 2.5e-7 outside HS071's bound of 25; on the
    /// vertical hop with foot clearance (multiplier ≈ 9.2e3 N/m at the touchdown knot) even
    /// 1e-9 leaves a complementarity of 9.2e-6 > `compl_inf_tol`. No factor > 0 is safe for
    /// every multiplier, so the default is 0: no relaxation (IPOPT still moves a bound by
    /// ~ε^¾ · max(1, |bound|) where a slack underflows). A positive factor is for
    /// experiments; the verification then judges the point against the true bounds.
    pub bound_relax_factor: f64,
    /// If set, IPOPT also writes its log to this file, at `file_print_level`.
    pub output_file: Option<PathBuf>,
    /// Verbosity of `output_file`, 0 to 12. Default 5.
    pub file_print_level: i32,
    /// Further IPOPT options, applied after all others (so they override them).
    pub extra: Vec<RawOption>,
}

impl Default for IpoptOptions {
    fn default() -> Self {
        Self {
            tol: 1e-8,
            constr_viol_tol: 1e-8,
            dual_inf_tol: 1e-6,
            compl_inf_tol: 1e-6,
            max_iter: 3000,
            print_level: 0,
            mu_strategy: MuStrategy::Monotone,
            bound_relax_factor: 0.0,
            output_file: None,
            file_print_level: 5,
            extra: Vec::new(),
        }
    }
}

/// IPOPT's range of print levels (`J_NONE` to `J_ALL`).
const PRINT_LEVELS: std::ops::RangeInclusive<i32> = 0..=12;

impl IpoptOptions {
    /// Adds a raw option (builder style).
    pub fn with_option(mut self, name: impl Into<String>, value: OptionValue) -> Self {
        self.extra.push(RawOption::new(name, value));
        self
    }

    /// Checks every setting; IPOPT checks the raw options again when they are set.
    ///
    /// # Errors
    /// [`IpoptError::InvalidOption`] naming the first offending setting.
    pub fn validate(&self) -> Result<(), IpoptError> {
        positive("tol", self.tol)?;
        positive("constr_viol_tol", self.constr_viol_tol)?;
        positive("dual_inf_tol", self.dual_inf_tol)?;
        positive("compl_inf_tol", self.compl_inf_tol)?;
        let factor = self.bound_relax_factor;
        if !(factor.is_finite() && factor >= 0.0) {
            return Err(invalid(
                "bound_relax_factor",
                format!("{factor} is not a finite number ≥ 0"),
            ));
        }
        if i32::try_from(self.max_iter).is_err() {
            return Err(invalid(
                "max_iter",
                format!("{} exceeds i32::MAX", self.max_iter),
            ));
        }
        if !PRINT_LEVELS.contains(&self.print_level) {
            return Err(invalid(
                "print_level",
                format!("{} is not in 0..=12", self.print_level),
            ));
        }
        if !PRINT_LEVELS.contains(&self.file_print_level) {
            return Err(invalid(
                "file_print_level",
                format!("{} is not in 0..=12", self.file_print_level),
            ));
        }
        if let Some(path) = &self.output_file {
            if path.as_os_str().is_empty() {
                return Err(invalid("output_file", "is empty".to_string()));
            }
            if path.to_str().is_none_or(|text| text.contains('\0')) {
                return Err(invalid(
                    "output_file",
                    "must be valid UTF-8 without NUL bytes".to_string(),
                ));
            }
        }
        for option in &self.extra {
            validate_raw(option)?;
        }
        Ok(())
    }

    /// Every option handed to IPOPT, in order: the fixed ones, the named settings, then
    /// [`extra`](Self::extra).
    pub(super) fn ipopt_options(&self) -> Vec<RawOption> {
        let num = |name: &str, value: f64| RawOption::new(name, OptionValue::Num(value));
        let int = |name: &str, value: i32| RawOption::new(name, OptionValue::Int(value));
        let text = |name: &str, value: &str| RawOption::new(name, OptionValue::Str(value.into()));
        let max_iter = i32::try_from(self.max_iter).unwrap_or(i32::MAX);
        let mut options = vec![
            text("option_file_name", ""),
            text("sb", "yes"),
            text("hessian_approximation", "exact"),
            num("tol", self.tol),
            num("constr_viol_tol", self.constr_viol_tol),
            num("dual_inf_tol", self.dual_inf_tol),
            num("compl_inf_tol", self.compl_inf_tol),
            num("acceptable_tol", self.tol),
            num("acceptable_constr_viol_tol", self.constr_viol_tol),
            num("acceptable_dual_inf_tol", self.dual_inf_tol),
            num("acceptable_compl_inf_tol", self.compl_inf_tol),
            int("max_iter", max_iter),
            int("print_level", self.print_level),
            text("mu_strategy", self.mu_strategy.as_str()),
            num("bound_relax_factor", self.bound_relax_factor),
        ];
        options.extend(self.extra.iter().cloned());
        options
    }
}

fn invalid(field: &str, reason: String) -> IpoptError {
    IpoptError::InvalidOption {
        name: field.to_string(),
        reason,
    }
}

fn positive(field: &str, value: f64) -> Result<(), IpoptError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("{value} is not a positive finite number"),
        ))
    }
}

fn validate_raw(option: &RawOption) -> Result<(), IpoptError> {
    let name = option.name.as_str();
    if name.is_empty() || name.contains('\0') || name.contains(char::is_whitespace) {
        return Err(invalid(
            name,
            "an option name must be non-empty, without whitespace or NUL".to_string(),
        ));
    }
    match &option.value {
        OptionValue::Num(value) if value.is_nan() => {
            return Err(invalid(name, "the value is NaN".to_string()));
        }
        OptionValue::Str(value) if value.contains('\0') => {
            return Err(invalid(name, "the value contains a NUL byte".to_string()));
        }
        _ => {}
    }
    if name == "hessian_approximation" && option.value != OptionValue::Str("exact".into()) {
        return Err(invalid(
            name,
            "this backend always uses the exact Hessian of the NLP".to_string(),
        ));
    }
    Ok(())
}
