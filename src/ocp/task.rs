//! A trajectory-optimization task (PROBLEM.md §4–§5): the knots and their modes, the initial
//! state, the goal, the reference, the weights and the options beyond the paper.

use serde::{Deserialize, Serialize};

use crate::model::{Actuation, Mode, Params, State};
use crate::ocp::{OcpError, Scheme, StepKind};

/// State component indices, in the order `[x, y, θ1, θ2, ẋ, ẏ, θ̇1, θ̇2]`.
pub mod component {
    /// x of link 1's centre, m.
    pub const X: usize = 0;
    /// y of link 1's centre, m.
    pub const Y: usize = 1;
    /// θ1, rad.
    pub const THETA1: usize = 2;
    /// θ2, rad.
    pub const THETA2: usize = 3;
    /// ẋ, m/s.
    pub const VX: usize = 4;
    /// ẏ, m/s.
    pub const VY: usize = 5;
    /// θ̇1, rad/s.
    pub const OMEGA1: usize = 6;
    /// θ̇2, rad/s.
    pub const OMEGA2: usize = 7;
}

/// Diagonal cost weights of PROBLEM.md §4.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Weights {
    /// Diagonal of Q, the running state weight.
    pub q: [f64; 8],
    /// Diagonal of R, the control weight.
    pub r: [f64; 2],
    /// Diagonal of Q_N, the terminal state weight.
    pub qn: [f64; 8],
}

impl Weights {
    /// Checks that every weight is finite and ≥ 0; the error names the diagonal
    /// (`weights.Q`, `weights.R`, `weights.QN`).
    pub fn validate(&self) -> Result<(), OcpError> {
        for (field, values) in [
            ("weights.Q", &self.q[..]),
            ("weights.R", &self.r[..]),
            ("weights.QN", &self.qn[..]),
        ] {
            if let Some(v) = values.iter().find(|v| !v.is_finite() || **v < 0.0) {
                return Err(OcpError::InvalidTask {
                    field: field.into(),
                    reason: format!("weights must be finite and ≥ 0, got {v}"),
                });
            }
        }
        Ok(())
    }
}

impl Default for Weights {
    /// The source code's weights: Q = Q_N = 4·I₈, R = I₂.
    fn default() -> Self {
        Self {
            q: [4.0; 8],
            r: [1.0; 2],
            qn: [4.0; 8],
        }
    }
}

/// The goal at the last knot: `x_{N−1}[i] = state[i]` for every `i` in `components`.
#[derive(Debug, Clone, PartialEq)]
pub struct Goal {
    /// The goal state (all 8 components, also those not constrained).
    pub state: State,
    /// The constrained component indices (see [`component`]).
    pub components: Vec<usize>,
}

impl Goal {
    /// The goal `state` with the components PROBLEM.md §4 allows for the schedule `modes`:
    /// when the last two knots are in stance, only x, θ1, θ2, θ̇1, θ̇2 (y, ẋ and ẏ follow from
    /// the contact conditions, and constraining them too would make the Jacobian rank
    /// deficient); otherwise all eight.
    pub fn for_schedule(state: State, modes: &[Mode]) -> Self {
        use component::*;
        let n = modes.len();
        let landed = n >= 2 && modes[n - 1] == Mode::Stance && modes[n - 2] == Mode::Stance;
        let components = if landed {
            vec![X, THETA1, THETA2, OMEGA1, OMEGA2]
        } else {
            (0..8).collect()
        };
        Self { state, components }
    }
}

/// Options beyond the paper (PROBLEM.md §6), each independent and off by default. The serde
/// names are those of the solution file's `options` object (§7) and of a task file's
/// `[options]` table (§8).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaskOptions {
    /// Unilateral contact: λy ≥ 0 (N) on every step into a stance knot.
    pub unilateral: bool,
    /// Coulomb friction coefficient μ > 0: `−μ λy ≤ λx ≤ μ λy` on every step into a stance
    /// knot; `None` for no friction cone.
    pub friction: Option<f64>,
    /// Foot height p_f,y ≥ 0 (m) at every flight knot.
    pub foot_clearance: bool,
    /// Actuator limits `[τ1max, τ2max]` > 0 (N·m): `|u_k,i| ≤ τi,max` on every step, for the
    /// controls of the task's actuation (`[τ1, τ2]` or `[τa, τk]`); `None` for no limit.
    pub torque_limit: Option<[f64; 2]>,
    /// Knee range `[lo, hi]` (rad, lo < hi): `lo ≤ θ1 − θ2 ≤ hi` at every knot but knot 0;
    /// `None` for no range.
    pub knee_range: Option<[f64; 2]>,
}

impl TaskOptions {
    /// Whether any option is set.
    pub fn any(&self) -> bool {
        self.unilateral
            || self.friction.is_some()
            || self.foot_clearance
            || self.torque_limit.is_some()
            || self.knee_range.is_some()
    }

    /// The options of PROBLEM.md §6's four physical tasks: unilateral, μ = 0.8, foot
    /// clearance, |τ| ≤ 50 N·m, no knee range.
    pub fn physical() -> Self {
        Self {
            unilateral: true,
            friction: Some(0.8),
            foot_clearance: true,
            torque_limit: Some([50.0, 50.0]),
            knee_range: None,
        }
    }

    /// Checks each option's domain: μ finite and positive, torque limits finite and
    /// positive, a knee range finite with lo < hi. The error names the option.
    pub fn validate(&self) -> Result<(), OcpError> {
        let bad = |field: &str, reason: String| OcpError::InvalidTask {
            field: format!("options.{field}"),
            reason,
        };
        if let Some(mu) = self.friction {
            if !mu.is_finite() || mu <= 0.0 {
                return Err(bad(
                    "friction",
                    format!("μ must be finite and > 0, got {mu}"),
                ));
            }
        }
        if let Some(limit) = self.torque_limit {
            if let Some(t) = limit.iter().find(|t| !t.is_finite() || **t <= 0.0) {
                return Err(bad(
                    "torque_limit",
                    format!("each limit must be finite and > 0 N·m, got {t}"),
                ));
            }
        }
        if let Some([lo, hi]) = self.knee_range {
            if !lo.is_finite() || !hi.is_finite() || lo >= hi {
                return Err(bad(
                    "knee_range",
                    format!("need finite lo < hi (rad), got [{lo}, {hi}]"),
                ));
            }
        }
        Ok(())
    }
}

/// A whole task, ready to be transcribed into an NLP or simulated.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// Task name (`vertical-hop`, …).
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Model parameters, with the time step h.
    pub params: Params,
    /// Actuation model.
    pub actuation: Actuation,
    /// Transcription of the dynamics.
    pub scheme: Scheme,
    /// Mode of every knot (N).
    pub modes: Vec<Mode>,
    /// Initial state x_init, imposed as x_0 = x_init.
    pub x_init: State,
    /// Goal at the last knot, if any.
    pub goal: Option<Goal>,
    /// Reference trajectory r_k (N), also the initial guess of the states.
    pub reference: Vec<State>,
    /// Cost weights.
    pub weights: Weights,
    /// Whether every control is constrained to zero (the pure-dynamics task).
    pub zero_controls: bool,
    /// Options beyond the paper.
    pub options: TaskOptions,
}

impl Task {
    /// Number of knots N.
    pub fn num_knots(&self) -> usize {
        self.modes.len()
    }

    /// Number of steps N − 1.
    pub fn num_steps(&self) -> usize {
        self.modes.len().saturating_sub(1)
    }

    /// The kind of step k (from knot k to knot k + 1).
    pub fn step_kind(&self, k: usize) -> StepKind {
        StepKind::of(&self.modes, k)
    }

    /// Whether step k is flown under the task's scheme ([`Scheme::flown`]).
    pub fn flown(&self, k: usize) -> bool {
        self.scheme.flown(self.step_kind(k))
    }

    /// Time of knot k, s.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.params.h
    }

    /// Checks the task's consistency: valid parameters, N ≥ 2, knot 0 in stance, a reference
    /// row per knot, finite numbers, non-negative weights, valid goal components.
    pub fn validate(&self) -> Result<(), OcpError> {
        let bad = |field: &str, reason: String| OcpError::InvalidTask {
            field: field.to_string(),
            reason,
        };
        self.params
            .validate()
            .map_err(|e| bad("params", e.to_string()))?;
        self.options.validate()?;
        let n = self.modes.len();
        if n < 2 {
            return Err(bad("modes", format!("need at least 2 knots, got {n}")));
        }
        if self.modes[0] != Mode::Stance {
            return Err(bad("modes", "knot 0 must be in stance".into()));
        }
        if self.reference.len() != n {
            return Err(bad(
                "reference",
                format!("expected {n} rows, got {}", self.reference.len()),
            ));
        }
        if self.x_init.iter().any(|v| !v.is_finite()) {
            return Err(bad("x_init", "has a non-finite value".into()));
        }
        if let Some(k) = self
            .reference
            .iter()
            .position(|r| r.iter().any(|v| !v.is_finite()))
        {
            return Err(bad("reference", format!("row {k} has a non-finite value")));
        }
        self.weights.validate()?;
        if let Some(goal) = &self.goal {
            if goal.state.iter().any(|v| !v.is_finite()) {
                return Err(bad("goal", "has a non-finite value".into()));
            }
            let mut seen = [false; 8];
            for &i in &goal.components {
                if i >= 8 || seen[i] {
                    return Err(bad("goal", format!("invalid or repeated component {i}")));
                }
                seen[i] = true;
            }
        }
        Ok(())
    }
}
