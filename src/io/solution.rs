//! The solution file of PROBLEM.md §7 (`format: "hopper-solution/1"`).
//!
//! One JSON object per solved (or simulated) task. State rows are
//! `[x, y, θ1, θ2, ẋ, ẏ, θ̇1, θ̇2]` in m, rad, m/s and rad/s; control rows `[τ1, τ2]` in N·m;
//! contact-force rows `[λx, λy]` in N (the ground's force on the foot, world frame). `modes`,
//! `x` and `reference` have one row per knot, `u` and `lambda` one per step.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::io::IoError;
use crate::model::Params;
use crate::model::contact::Mode;
use crate::nlp::SolveStatus;
use crate::ocp::{Diagnostics, Scheme, TaskOptions};

/// The value of the `format` field this version writes and reads.
pub const SOLUTION_FORMAT: &str = "hopper-solution/1";

/// A knot's contact mode (the model's [`Mode`], under the name the file format uses).
pub type ModeName = Mode;

/// Model parameters as written in the file (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamsRecord {
    /// Mass of link 1 (lower, with the foot), kg.
    pub m1: f64,
    /// Mass of link 2 (upper), kg.
    pub m2: f64,
    /// Length of link 1, m.
    pub l1: f64,
    /// Length of link 2, m.
    pub l2: f64,
    /// Inertia of link 1 about its centre of mass, kg·m².
    #[serde(rename = "I1")]
    pub i1: f64,
    /// Inertia of link 2 about its centre of mass, kg·m².
    #[serde(rename = "I2")]
    pub i2: f64,
    /// Gravity along −y, m/s².
    pub g: f64,
    /// Time step, s.
    pub h: f64,
    /// Actuation model name: `"seed"` (PROBLEM.md §1's B, `u = [τ1, τ2]`) or `"knee"` (§6,
    /// `u = [τa, τk]`).
    pub actuation: String,
    /// Transcription scheme (`implicit-euler`, or `hermite-simpson` of PROBLEM.md §9); a
    /// file without it is `implicit-euler`.
    #[serde(default)]
    pub scheme: Scheme,
}

impl ParamsRecord {
    /// The record of model parameters `p` with the actuation model named `actuation` and
    /// the scheme `scheme`.
    pub fn new(p: &Params, actuation: &str, scheme: Scheme) -> Self {
        Self {
            m1: p.m1,
            m2: p.m2,
            l1: p.l1,
            l2: p.l2,
            i1: p.i1,
            i2: p.i2,
            g: p.g,
            h: p.h,
            actuation: actuation.to_string(),
            scheme,
        }
    }

    /// The model parameters of the record (not validated; see [`Params::validate`]).
    pub fn params(&self) -> Params {
        Params {
            m1: self.m1,
            m2: self.m2,
            l1: self.l1,
            l2: self.l2,
            i1: self.i1,
            i2: self.i2,
            g: self.g,
            h: self.h,
        }
    }
}

/// Diagonals of the cost weights Q, R and Q_N.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WeightsRecord {
    /// Diagonal of the running state weight Q (8).
    #[serde(rename = "Q")]
    pub q: Vec<f64>,
    /// Diagonal of the control weight R (2).
    #[serde(rename = "R")]
    pub r: Vec<f64>,
    /// Diagonal of the terminal state weight Q_N (8).
    #[serde(rename = "QN")]
    pub qn: Vec<f64>,
}

/// `solver.status` of a solution file (PROBLEM.md §7): a solver's [`SolveStatus`], or
/// `simulated` for the simulator's files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecordStatus {
    /// Primal and dual residuals within their tolerances.
    Converged,
    /// The iteration limit was reached first.
    MaxIterations,
    /// The constraints could not be satisfied.
    Infeasible,
    /// The iteration broke down.
    NumericalFailure,
    /// Written by the simulator (no optimization).
    Simulated,
}

impl RecordStatus {
    /// The name in the file.
    pub fn as_str(self) -> &'static str {
        match self {
            RecordStatus::Converged => "converged",
            RecordStatus::MaxIterations => "max_iterations",
            RecordStatus::Infeasible => "infeasible",
            RecordStatus::NumericalFailure => "numerical_failure",
            RecordStatus::Simulated => "simulated",
        }
    }

    /// Whether the run ended well: converged, or a simulation.
    pub fn is_ok(self) -> bool {
        matches!(self, RecordStatus::Converged | RecordStatus::Simulated)
    }
}

impl From<SolveStatus> for RecordStatus {
    fn from(s: SolveStatus) -> Self {
        match s {
            SolveStatus::Converged => RecordStatus::Converged,
            SolveStatus::MaxIterations => RecordStatus::MaxIterations,
            SolveStatus::Infeasible => RecordStatus::Infeasible,
            SolveStatus::NumericalFailure => RecordStatus::NumericalFailure,
        }
    }
}

impl std::fmt::Display for RecordStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl PartialEq<&str> for RecordStatus {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

/// How the trajectory was obtained and how good it is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolverRecord {
    /// Backend name: `native-ipm`, `ipopt` or `simulator`.
    pub name: String,
    /// How the run that wrote the file ended.
    pub status: RecordStatus,
    /// Iterations taken (Newton iterations summed over steps for the simulator).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iterations: Option<usize>,
    /// Wall time of the solve, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solve_seconds: Option<f64>,
    /// Objective value of PROBLEM.md §4 at the trajectory.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost: Option<f64>,
    /// Largest |residual| of the §2 dynamics, contact and boundary constraints.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_constraint_violation: Option<f64>,
    /// ‖∇f + Jᵀy − z‖∞ at the final iterate.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dual_infeasibility: Option<f64>,
}

/// A whole solution file. Unknown fields of newer writers are kept in `extra`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolutionFile {
    /// Always [`SOLUTION_FORMAT`].
    pub format: String,
    /// Task name (`dynamics`, `vertical-hop`, …).
    pub task: String,
    /// The task's one-line description; absent from files of older writers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Whether the task constrains every control to zero (the pure-dynamics task); files of
    /// older writers lack it, and `task = "dynamics"` then implies it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zero_controls: Option<bool>,
    /// Model parameters.
    pub params: ParamsRecord,
    /// Mode of every knot (N).
    pub modes: Vec<ModeName>,
    /// States at every knot (N × 8).
    pub x: Vec<[f64; 8]>,
    /// Controls of every step (N−1 × 2), N·m.
    pub u: Vec<[f64; 2]>,
    /// Contact forces of every step (N−1 × 2), N.
    pub lambda: Vec<[f64; 2]>,
    /// Reference trajectory (N × 8).
    pub reference: Vec<[f64; 8]>,
    /// Hermite–Simpson collocation states z_k (N−1 × 8, PROBLEM.md §9); absent for
    /// implicit Euler.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_mid: Option<Vec<[f64; 8]>>,
    /// Hermite–Simpson velocity corrections ν_k (N−1 × 2, N·s; zero rows where a step has
    /// none); absent for implicit Euler.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nu: Option<Vec<[f64; 2]>>,
    /// Initial state.
    pub x_init: [f64; 8],
    /// Goal state, `null` where the task has none.
    pub x_goal: Option<[f64; 8]>,
    /// Cost weights.
    pub weights: WeightsRecord,
    /// Solver record.
    pub solver: SolverRecord,
    /// The options of PROBLEM.md §6 under their §7 names, every one present (off as `false`
    /// or `null`); a file without the object has them all off.
    #[serde(default)]
    pub options: TaskOptions,
    /// What the trajectory does physically ([`Diagnostics`]); written by every solve and
    /// simulation, absent from files of older writers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diagnostics: Option<Diagnostics>,
    /// Fields this version does not know, kept as read.
    #[serde(flatten)]
    pub extra: BTreeMap<String, serde_json::Value>,
}

impl SolutionFile {
    /// Checks the shapes and values that the format requires: format tag, N ≥ 2 knots,
    /// N−1 steps, finite numbers.
    pub fn validate(&self) -> Result<(), IoError> {
        let bad = |field: &str, reason: String| IoError::Invalid {
            field: field.to_string(),
            reason,
        };
        if self.format != SOLUTION_FORMAT {
            return Err(bad(
                "format",
                format!("expected \"{SOLUTION_FORMAT}\", found \"{}\"", self.format),
            ));
        }
        let n = self.modes.len();
        if n < 2 {
            return Err(bad("modes", format!("need at least 2 knots, found {n}")));
        }
        for (field, len, want) in [
            ("x", self.x.len(), n),
            ("reference", self.reference.len(), n),
            ("u", self.u.len(), n - 1),
            ("lambda", self.lambda.len(), n - 1),
        ] {
            if len != want {
                return Err(bad(field, format!("expected {want} rows, found {len}")));
            }
        }
        let rows8 = [("x", &self.x), ("reference", &self.reference)];
        for (field, rows) in rows8 {
            if let Some(k) = rows.iter().position(|r| r.iter().any(|v| !v.is_finite())) {
                return Err(bad(field, format!("row {k} has a non-finite value")));
            }
        }
        let rows2 = [("u", &self.u), ("lambda", &self.lambda)];
        for (field, rows) in rows2 {
            if let Some(k) = rows.iter().position(|r| r.iter().any(|v| !v.is_finite())) {
                return Err(bad(field, format!("row {k} has a non-finite value")));
            }
        }
        let hs = self.params.scheme == Scheme::HermiteSimpson;
        match (&self.x_mid, &self.nu) {
            (Some(x_mid), Some(nu)) if hs => {
                if x_mid.len() != n - 1 || nu.len() != n - 1 {
                    return Err(bad(
                        "x_mid",
                        format!(
                            "x_mid and nu need {} rows, found {} and {}",
                            n - 1,
                            x_mid.len(),
                            nu.len()
                        ),
                    ));
                }
                let finite8 = x_mid.iter().all(|r| r.iter().all(|v| v.is_finite()));
                let finite2 = nu.iter().all(|r| r.iter().all(|v| v.is_finite()));
                if !finite8 || !finite2 {
                    return Err(bad("x_mid", "x_mid or nu has a non-finite value".into()));
                }
            }
            (None, None) if !hs => {}
            _ if hs => {
                return Err(bad(
                    "x_mid",
                    "a hermite-simpson file needs both x_mid and nu".into(),
                ));
            }
            _ => {
                return Err(bad(
                    "x_mid",
                    "x_mid and nu belong to hermite-simpson files only".into(),
                ));
            }
        }
        if self.x_init.iter().any(|v| !v.is_finite()) {
            return Err(bad("x_init", "has a non-finite value".into()));
        }
        Ok(())
    }

    /// Reads and validates a solution file.
    pub fn read(path: &Path) -> Result<Self, IoError> {
        let text = std::fs::read_to_string(path).map_err(|source| IoError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let file: SolutionFile = serde_json::from_str(&text).map_err(|source| IoError::Parse {
            path: path.to_path_buf(),
            source,
        })?;
        file.validate()?;
        Ok(file)
    }

    /// Writes the file as pretty JSON, creating parent directories.
    pub fn write(&self, path: &Path) -> Result<(), IoError> {
        let text = serde_json::to_string_pretty(self).map_err(|source| IoError::Parse {
            path: path.to_path_buf(),
            source,
        })?;
        super::write_text(path, &text)
    }

    /// Number of knots N.
    pub fn num_knots(&self) -> usize {
        self.modes.len()
    }

    /// Time of knot k in seconds (k·h).
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.params.h
    }
}
