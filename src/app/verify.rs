//! Independent re-evaluation of a solution file (`hopper verify`): the residuals of every
//! condition of PROBLEM.md §2/§4 (§9 for a Hermite–Simpson file) in their own form, the cost
//! recomputed from x and u against the file's claim, and, for an implicit-Euler file, the
//! replay of its controls through the simulator (§3).

use crate::app::pipeline::{PipelineError, replay};
use crate::io::{SolutionFile, task_of, trajectory_of};
use crate::ocp::cost::trajectory_cost;
use crate::ocp::residuals::{self, Residuals};

/// Tolerances of [`verify`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerifyTolerances {
    /// Largest residual of any condition (PROBLEM.md §4: 1e-8).
    pub residual: f64,
    /// Largest relative difference between the claimed and the recomputed cost.
    pub cost_relative: f64,
    /// Largest state deviation (∞-norm over all knots) of the simulator replay.
    pub replay: f64,
}

impl Default for VerifyTolerances {
    fn default() -> Self {
        Self {
            residual: 1e-8,
            cost_relative: 1e-9,
            replay: 1e-6,
        }
    }
}

/// The outcome of [`verify`].
#[derive(Debug, Clone)]
pub struct VerifyReport {
    /// Residual of every condition family.
    pub residuals: Residuals,
    /// The cost recomputed from the file's x and u.
    pub cost: f64,
    /// The cost the file claims, if any.
    pub claimed_cost: Option<f64>,
    /// Largest |x_replay − x| over all knots and components, or the simulator's error;
    /// `None` for a Hermite–Simpson file, which the implicit-Euler simulator cannot replay
    /// (its check is the continuous replay, `hopper replay`).
    pub replay_deviation: Option<Result<f64, String>>,
    /// The tolerances used.
    pub tolerances: VerifyTolerances,
}

impl VerifyReport {
    /// Relative difference of the claimed and recomputed costs (0 without a claim).
    pub fn cost_error(&self) -> f64 {
        self.claimed_cost
            .map_or(0.0, |c| (c - self.cost).abs() / self.cost.abs().max(1.0))
    }

    /// Every check and whether it passed: `(name, value, tolerance, passed)`.
    pub fn checks(&self) -> Vec<(&'static str, f64, f64, bool)> {
        let t = &self.tolerances;
        let mut checks: Vec<_> = self
            .residuals
            .named()
            .into_iter()
            .map(|(name, v)| (name, v, t.residual, v <= t.residual))
            .collect();
        let c = self.cost_error();
        checks.push(("cost (relative)", c, t.cost_relative, c <= t.cost_relative));
        if let Some(replay) = &self.replay_deviation {
            let r = replay.clone().unwrap_or(f64::INFINITY);
            checks.push(("simulator replay", r, t.replay, r <= t.replay));
        }
        checks
    }

    /// Whether every check passed.
    pub fn passed(&self) -> bool {
        self.checks().iter().all(|c| c.3)
    }
}

/// Re-evaluates `file` against the task it records.
pub fn verify(
    file: &SolutionFile,
    tolerances: VerifyTolerances,
) -> Result<VerifyReport, PipelineError> {
    let task = task_of(file)?;
    let traj = trajectory_of(file);
    let residuals = residuals::evaluate(&task, &traj);
    let cost = trajectory_cost(&task, &traj.x, &traj.u);
    let replay_deviation =
        (task.scheme == crate::ocp::Scheme::ImplicitEuler).then(|| match replay(file) {
            Ok(sim) => Ok(sim
                .rollout
                .x
                .iter()
                .zip(&traj.x)
                .map(|(a, b)| (a - b).amax())
                .fold(0.0, f64::max)),
            Err(e) => Err(e.to_string()),
        });
    Ok(VerifyReport {
        residuals,
        cost,
        claimed_cost: file.solver.cost,
        replay_deviation,
        tolerances,
    })
}
