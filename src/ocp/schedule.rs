//! A mode schedule of any number of phases and the reference and goal it implies
//! (PROBLEM.md §8, generalizing §5's single flight).
//!
//! The pose P_0 is x_init; every flight phase j takes the pose P_j (held at the last stance
//! knot before it) to P_{j+1} = P_j with x + distance_j and θ1, θ2 + rotation_j, velocities
//! zero. At a flight knot k the reference is §5's rule between the two poses: with k0 the
//! last stance knot before the phase, k1 the first knot after it and s = (k − k0)/(k1 − k0),
//! link 1's centre is P_j's plus (distance·s, apex·4s(1 − s)), both angles P_j's plus
//! rotation·s, and the velocities (distance, apex·4(1 − 2s), rotation, rotation)/((k1 − k0)·h).
//! At a stance knot the reference is the pose of the last flight before it (P_0 before any).
//! A last phase in flight has no stance knot after it: k1 is then N, the knot after the last.

use crate::model::{Mode, State};
use crate::ocp::task::component::*;

/// One phase of a schedule: `knots` consecutive knots of one mode and, for a flight, the
/// motion it makes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phase {
    /// Mode of every knot of the phase.
    pub mode: Mode,
    /// Number of knots (≥ 1).
    pub knots: usize,
    /// Flight only: height of the reference apex above the pose before it, m.
    pub apex: f64,
    /// Flight only: distance travelled along x, m.
    pub distance: f64,
    /// Flight only: rotation added to both link angles, rad (counter-clockwise positive).
    pub rotation: f64,
}

impl Phase {
    /// A stance phase of `knots` knots.
    pub fn stance(knots: usize) -> Self {
        Self {
            mode: Mode::Stance,
            knots,
            apex: 0.0,
            distance: 0.0,
            rotation: 0.0,
        }
    }

    /// A flight phase of `knots` knots with its apex (m), distance (m) and rotation (rad).
    pub fn flight(knots: usize, apex: f64, distance: f64, rotation: f64) -> Self {
        Self {
            mode: Mode::Flight,
            knots,
            apex,
            distance,
            rotation,
        }
    }

    /// The same phase with `factor` times as many knots.
    pub fn stretched(&self, factor: usize) -> Self {
        Self {
            knots: self.knots.saturating_mul(factor),
            ..*self
        }
    }

    /// The pose after this phase from the pose `before` (unchanged by a stance phase).
    fn pose_after(&self, before: &State) -> State {
        if self.mode == Mode::Stance {
            return *before;
        }
        let mut pose = *before;
        pose[X] += self.distance;
        pose[THETA1] += self.rotation;
        pose[THETA2] += self.rotation;
        for v in [VX, VY, OMEGA1, OMEGA2] {
            pose[v] = 0.0;
        }
        pose
    }
}

/// Why a schedule cannot be used: the index of the offending phase and the reason.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduleError {
    /// Index of the phase (0-based), or `None` for the schedule as a whole.
    pub phase: Option<usize>,
    /// Why.
    pub reason: String,
}

/// Total number of knots N, or `None` if it overflows `usize`.
pub fn num_knots(phases: &[Phase]) -> Option<usize> {
    phases
        .iter()
        .try_fold(0usize, |n, p| n.checked_add(p.knots))
}

/// Checks a schedule: at least one phase, the first in stance, no empty phase, no phase of
/// the same mode as the one before it (merge them), N ≥ 2 knots, finite flight motions
/// and no motion on a stance phase.
pub fn validate(phases: &[Phase]) -> Result<(), ScheduleError> {
    let at = |i: usize, reason: String| ScheduleError {
        phase: Some(i),
        reason,
    };
    let Some(first) = phases.first() else {
        return Err(ScheduleError {
            phase: None,
            reason: "a schedule needs at least one phase".into(),
        });
    };
    if first.mode != Mode::Stance {
        return Err(at(
            0,
            "the first phase must be a stance phase (knot 0 has its foot on the ground)".into(),
        ));
    }
    for (i, p) in phases.iter().enumerate() {
        if p.knots == 0 {
            return Err(at(i, "a phase needs at least 1 knot".into()));
        }
        if i > 0 && phases[i - 1].mode == p.mode {
            return Err(at(
                i,
                format!(
                    "follows another {} phase; merge the two into one",
                    p.mode.as_str()
                ),
            ));
        }
        for (what, v) in [
            ("apex", p.apex),
            ("distance", p.distance),
            ("rotation", p.rotation),
        ] {
            if !v.is_finite() {
                return Err(at(i, format!("{what} must be finite, got {v}")));
            }
            if p.mode == Mode::Stance && v != 0.0 {
                return Err(at(
                    i,
                    format!("{what} belongs to a flight phase, not a stance phase"),
                ));
            }
        }
    }
    match num_knots(phases) {
        None => Err(ScheduleError {
            phase: None,
            reason: "the number of knots overflows".into(),
        }),
        Some(n) if n < 2 => Err(ScheduleError {
            phase: None,
            reason: format!("need at least 2 knots in all, got {n}"),
        }),
        Some(_) => Ok(()),
    }
}

/// The mode of every knot (N).
pub fn modes(phases: &[Phase]) -> Vec<Mode> {
    let mut modes = Vec::with_capacity(num_knots(phases).unwrap_or(0));
    for p in phases {
        modes.extend(std::iter::repeat_n(p.mode, p.knots));
    }
    modes
}

/// The last pose: x_init moved by every flight (the goal state of a task with a goal).
pub fn last_pose(phases: &[Phase], x_init: &State) -> State {
    phases.iter().fold(*x_init, |pose, p| p.pose_after(&pose))
}

/// The reference r_k of every knot (N) at time step `h` (s).
pub fn reference(phases: &[Phase], x_init: &State, h: f64) -> Vec<State> {
    let mut reference = Vec::with_capacity(num_knots(phases).unwrap_or(0));
    let mut pose = *x_init;
    for p in phases {
        let start = reference.len();
        match p.mode {
            Mode::Stance => reference.extend(std::iter::repeat_n(pose, p.knots)),
            Mode::Flight => {
                let k0 = start as f64 - 1.0;
                let k1 = (start + p.knots) as f64;
                let span = (k1 - k0) * h;
                for k in start..start + p.knots {
                    let s = (k as f64 - k0) / (k1 - k0);
                    let mut r = pose;
                    r[X] += p.distance * s;
                    r[Y] += p.apex * 4.0 * s * (1.0 - s);
                    r[THETA1] += p.rotation * s;
                    r[THETA2] += p.rotation * s;
                    r[VX] = p.distance / span;
                    r[VY] = p.apex * 4.0 * (1.0 - 2.0 * s) / span;
                    r[OMEGA1] = p.rotation / span;
                    r[OMEGA2] = p.rotation / span;
                    reference.push(r);
                }
            }
        }
        pose = p.pose_after(&pose);
    }
    reference
}
