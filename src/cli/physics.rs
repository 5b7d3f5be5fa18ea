//! The physical-leg options of PROBLEM.md §6 as command-line flags, shared by `solve`,
//! `report` and `bench`.

use clap::{Args, ValueEnum};
use hopper::model::Actuation;
use hopper::ocp::{Scheme, Task};

/// Actuation model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ActuationChoice {
    /// The paper's: torques τ1, τ2 on the absolute link angles (can spin the leg up in the air).
    Seed,
    /// A physical leg: knee motor τk between the links and ankle torque τa from the ground
    /// (zero in flight).
    Knee,
}

impl From<ActuationChoice> for Actuation {
    fn from(c: ActuationChoice) -> Self {
        match c {
            ActuationChoice::Seed => Actuation::Seed,
            ActuationChoice::Knee => Actuation::Knee,
        }
    }
}

/// Transcription scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SchemeChoice {
    /// Backward Euler (PROBLEM.md §2; the paper's).
    ImplicitEuler,
    /// Separated Hermite–Simpson with a flown landing and a velocity projection (§9).
    HermiteSimpson,
}

impl From<SchemeChoice> for Scheme {
    fn from(c: SchemeChoice) -> Self {
        match c {
            SchemeChoice::ImplicitEuler => Scheme::ImplicitEuler,
            SchemeChoice::HermiteSimpson => Scheme::HermiteSimpson,
        }
    }
}

/// Physical-leg flags (PROBLEM.md §6), each adding its constraint to every task solved, and
/// the transcription scheme (§9).
#[derive(Debug, Clone, Default, Args)]
pub struct PhysicsArgs {
    /// Transcription of the dynamics (default: the task's own; the paper's tasks use
    /// implicit-euler, the physical ones hermite-simpson).
    #[arg(long, value_enum)]
    pub scheme: Option<SchemeChoice>,
    /// Actuation model (default: the task's own; the paper's tasks use `seed`).
    #[arg(long, value_enum)]
    pub actuation: Option<ActuationChoice>,
    /// Unilateral contact: the ground can only push (λy ≥ 0) on every step into stance.
    #[arg(long)]
    pub unilateral: bool,
    /// Friction cone −μ·λy ≤ λx ≤ μ·λy with coefficient MU > 0 on every step into stance.
    #[arg(long, value_name = "MU", value_parser = parse_positive, allow_hyphen_values = true)]
    pub friction: Option<f64>,
    /// Keep the foot above the ground (p_f,y ≥ 0) at every flight knot.
    #[arg(long)]
    pub foot_clearance: bool,
    /// Torque limit |u_i| ≤ T N·m on both controls, or T1,T2 for each (the controls of the
    /// actuation: τ1, τ2 or τa, τk).
    #[arg(long, value_name = "T|T1,T2", value_parser = parse_torque_limit, allow_hyphen_values = true)]
    pub torque_limit: Option<[f64; 2]>,
    /// Knee range LO ≤ θ1 − θ2 ≤ HI (rad) at every knot but the first.
    #[arg(long, value_name = "LO,HI", value_parser = parse_pair, allow_hyphen_values = true)]
    pub knee_range: Option<[f64; 2]>,
}

impl PhysicsArgs {
    /// Adds the flags to `task` (flags only switch options on or set their values; an option
    /// the task has and the flags do not mention is kept) and checks the result.
    pub fn apply(&self, task: &mut Task) -> anyhow::Result<()> {
        if let Some(a) = self.actuation {
            task.actuation = a.into();
        }
        if let Some(s) = self.scheme {
            task.scheme = s.into();
        }
        let o = &mut task.options;
        o.unilateral |= self.unilateral;
        o.foot_clearance |= self.foot_clearance;
        o.friction = self.friction.or(o.friction);
        o.torque_limit = self.torque_limit.or(o.torque_limit);
        o.knee_range = self.knee_range.or(o.knee_range);
        o.validate()?;
        Ok(())
    }

    /// The flags as they would be typed, for a reproducible command line.
    pub fn command_line(&self) -> String {
        let mut out = String::new();
        if let Some(s) = self.scheme {
            out.push_str(&format!(" --scheme {}", Scheme::from(s).name()));
        }
        if let Some(a) = self.actuation {
            out.push_str(match a {
                ActuationChoice::Seed => " --actuation seed",
                ActuationChoice::Knee => " --actuation knee",
            });
        }
        if self.unilateral {
            out.push_str(" --unilateral");
        }
        if let Some(mu) = self.friction {
            out.push_str(&format!(" --friction {mu}"));
        }
        if self.foot_clearance {
            out.push_str(" --foot-clearance");
        }
        if let Some([t1, t2]) = self.torque_limit {
            out.push_str(&format!(" --torque-limit {t1},{t2}"));
        }
        if let Some([lo, hi]) = self.knee_range {
            out.push_str(&format!(" --knee-range {lo},{hi}"));
        }
        out
    }
}

fn number(text: &str) -> Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{text}` is not finite"))
    }
}

/// A finite number > 0.
fn parse_positive(text: &str) -> Result<f64, String> {
    let v = number(text)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("must be > 0, got {v}"))
    }
}

/// A finite number ≥ 0.
pub(super) fn parse_non_negative(text: &str) -> Result<f64, String> {
    let v = number(text)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("must be ≥ 0, got {v}"))
    }
}

/// `T` or `T1,T2`, each finite and > 0.
fn parse_torque_limit(text: &str) -> Result<[f64; 2], String> {
    let limit = match text.split_once(',') {
        None => [number(text)?; 2],
        Some((a, b)) => [number(a)?, number(b)?],
    };
    if limit.iter().any(|t| *t <= 0.0) {
        return Err("torque limits must be > 0 N·m".into());
    }
    Ok(limit)
}

/// `LO,HI`, finite with LO < HI.
fn parse_pair(text: &str) -> Result<[f64; 2], String> {
    let (a, b) = text
        .split_once(',')
        .ok_or_else(|| format!("expected LO,HI, got `{text}`"))?;
    let (lo, hi) = (number(a)?, number(b)?);
    if lo >= hi {
        return Err(format!("need LO < HI, got {lo} ≥ {hi}"));
    }
    Ok([lo, hi])
}
