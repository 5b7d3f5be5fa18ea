//! The five tasks of the paper (PROBLEM.md §5) and their references.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

use crate::model::{Actuation, Mode, Params, State};
use crate::ocp::Scheme;
use crate::ocp::task::{Goal, Task, TaskOptions, Weights, component};

/// Names of the paper's built-in tasks (PROBLEM.md §5), in the paper's order.
pub const BUILTIN_TASKS: [&str; 5] = [
    "dynamics",
    "vertical-hop",
    "forward-hop",
    "front-flip",
    "back-flip",
];

/// Names of the physical built-in tasks (PROBLEM.md §6): knee actuation, unilateral
/// contact, μ = 0.8, foot clearance, |τ| ≤ 50 N·m, Hermite–Simpson.
pub const PHYSICAL_TASKS: [&str; 4] = [
    "vertical-hop-physical",
    "forward-hop-physical",
    "back-flip-physical",
    "front-flip-physical",
];

/// The physical task of the same motion as a paper task: `(name, paper task, knots of the
/// stance, flight and stance phases)` (PROBLEM.md §6).
const PHYSICAL: [(&str, &str, [usize; 3]); 4] = [
    ("vertical-hop-physical", "vertical-hop", [40, 25, 25]),
    ("forward-hop-physical", "forward-hop", [30, 25, 25]),
    ("back-flip-physical", "back-flip", [30, 50, 20]),
    ("front-flip-physical", "front-flip", [60, 50, 20]),
];

/// The paper task whose motion a physical task makes (`back-flip` for
/// `back-flip-physical`), or `None` if `name` is not a physical task.
pub fn paper_counterpart(name: &str) -> Option<&'static str> {
    PHYSICAL.iter().find(|p| p.0 == name).map(|p| p.1)
}

/// The initial state of the hops and flips: foot at the origin, knee bent towards −x,
/// `[−½ sin(π/4), ½ cos(π/4), π/4, −π/4, 0, 0, 0, 0]`.
pub fn standing_state() -> State {
    State::from([
        -0.5 * FRAC_PI_4.sin(),
        0.5 * FRAC_PI_4.cos(),
        FRAC_PI_4,
        -FRAC_PI_4,
        0.0,
        0.0,
        0.0,
        0.0,
    ])
}

/// The initial state of the pure-dynamics task: hanging from the pinned foot,
/// `[−½ sin π, ½ cos π, π, π/2, 0, 0, 0, 0]`.
pub fn hanging_state() -> State {
    State::from([
        -0.5 * PI.sin(),
        0.5 * PI.cos(),
        PI,
        FRAC_PI_2,
        0.0,
        0.0,
        0.0,
        0.0,
    ])
}

/// A stance–flight–stance maneuver: its schedule and the flight's shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Maneuver {
    /// Knots in the first stance phase.
    pub stance_before: usize,
    /// Knots in the flight phase.
    pub flight: usize,
    /// Knots in the last stance phase.
    pub stance_after: usize,
    /// Height of the reference apex above the start, m.
    pub apex: f64,
    /// Horizontal distance travelled, m.
    pub distance: f64,
    /// Rotation of both links over the flight, rad (counter-clockwise positive).
    pub rotation: f64,
}

impl Maneuver {
    /// The mode schedule: stance, flight, stance.
    pub fn modes(&self) -> Vec<Mode> {
        let mut modes = vec![Mode::Stance; self.stance_before];
        modes.extend(std::iter::repeat_n(Mode::Flight, self.flight));
        modes.extend(std::iter::repeat_n(Mode::Stance, self.stance_after));
        modes
    }

    /// The goal state: x_init shifted by the distance in x and rotated by the rotation.
    pub fn goal_state(&self, x_init: &State) -> State {
        let mut goal = *x_init;
        goal[component::X] += self.distance;
        goal[component::THETA1] += self.rotation;
        goal[component::THETA2] += self.rotation;
        goal
    }

    /// The reference of PROBLEM.md §5 at time step `h`.
    pub fn reference(&self, x_init: &State, h: f64) -> Vec<State> {
        use component::*;
        let goal = self.goal_state(x_init);
        let modes = self.modes();
        let k0 = self.stance_before as f64 - 1.0;
        let k1 = (self.stance_before + self.flight) as f64;
        let span = (k1 - k0) * h;
        let mut reference = Vec::with_capacity(modes.len());
        for k in 0..modes.len() {
            let row = if k < self.stance_before {
                *x_init
            } else if k < self.stance_before + self.flight {
                let s = (k as f64 - k0) / (k1 - k0);
                let mut r = *x_init;
                r[X] += self.distance * s;
                r[Y] += self.apex * 4.0 * s * (1.0 - s);
                r[THETA1] += self.rotation * s;
                r[THETA2] += self.rotation * s;
                r[VX] = self.distance / span;
                r[VY] = self.apex * 4.0 * (1.0 - 2.0 * s) / span;
                r[OMEGA1] = self.rotation / span;
                r[OMEGA2] = self.rotation / span;
                r
            } else {
                goal
            };
            reference.push(row);
        }
        reference
    }

    /// The same maneuver with every phase `factor` times as many knots (and `h` divided by
    /// `factor` where it is used), for scaling studies.
    pub fn stretched(&self, factor: usize) -> Self {
        Self {
            stance_before: self.stance_before * factor,
            flight: self.flight * factor,
            stance_after: self.stance_after * factor,
            ..*self
        }
    }

    /// The task of this maneuver from the standing state with default weights.
    pub fn task(&self, name: &str, description: &str, params: Params) -> Task {
        let x_init = standing_state();
        let modes = self.modes();
        let goal = Goal::for_schedule(self.goal_state(&x_init), &modes);
        Task {
            name: name.to_string(),
            description: description.to_string(),
            params,
            actuation: Actuation::Seed,
            scheme: Scheme::ImplicitEuler,
            reference: self.reference(&x_init, params.h),
            modes,
            x_init,
            goal: Some(goal),
            weights: Weights::default(),
            zero_controls: false,
            options: TaskOptions::default(),
        }
    }
}

/// The maneuver of a built-in hop or flip, or `None` for `dynamics` and unknown names.
pub fn maneuver(name: &str) -> Option<Maneuver> {
    let hop = |apex, distance| Maneuver {
        stance_before: 25,
        flight: 25,
        stance_after: 25,
        apex,
        distance,
        rotation: 0.0,
    };
    let flip = |rotation| Maneuver {
        stance_before: 30,
        flight: 50,
        stance_after: 20,
        apex: 0.375,
        distance: 0.0,
        rotation,
    };
    match name {
        "vertical-hop" => Some(hop(0.2, 0.0)),
        "forward-hop" => Some(hop(0.1, 0.15)),
        "front-flip" => Some(flip(-TAU)),
        "back-flip" => Some(flip(TAU)),
        _ => None,
    }
}

/// One-line description of a built-in task.
pub fn describe(name: &str) -> Option<&'static str> {
    Some(match name {
        "dynamics" => {
            "70 stance knots, u = 0, hanging from the pinned foot: the optimum is the simulator's rollout"
        }
        "vertical-hop" => {
            "75 knots (stance 0-24, flight 25-49, stance 50-74), apex 0.2 m, lands where it started"
        }
        "forward-hop" => {
            "75 knots (stance 0-24, flight 25-49, stance 50-74), apex 0.1 m, lands 0.15 m ahead"
        }
        "front-flip" => {
            "100 knots (stance 0-29, flight 30-79, stance 80-99), apex 0.375 m, rotation -2π"
        }
        "back-flip" => {
            "100 knots (stance 0-29, flight 30-79, stance 80-99), apex 0.375 m, rotation +2π"
        }
        "vertical-hop-physical" => {
            "physical leg, 90 knots (stance 0-39, flight 40-64, stance 65-89), apex 0.2 m"
        }
        "forward-hop-physical" => {
            "physical leg, 80 knots (stance 0-29, flight 30-54, stance 55-79), apex 0.1 m, 0.15 m ahead"
        }
        "back-flip-physical" => {
            "physical leg, 100 knots (stance 0-29, flight 30-79, stance 80-99), apex 0.375 m, rotation +2π"
        }
        "front-flip-physical" => {
            "physical leg, 130 knots (stance 0-59, flight 60-109, stance 110-129), apex 0.375 m, rotation -2π"
        }
        _ => return None,
    })
}

/// The pure-dynamics task: 70 stance knots, zero controls, no goal, reference x_init.
pub fn dynamics_task(params: Params) -> Task {
    let x_init = hanging_state();
    let n = 70;
    Task {
        name: "dynamics".into(),
        description: describe("dynamics").unwrap_or_default().into(),
        params,
        actuation: Actuation::Seed,
        scheme: Scheme::ImplicitEuler,
        modes: vec![Mode::Stance; n],
        x_init,
        goal: None,
        reference: vec![x_init; n],
        weights: Weights::default(),
        zero_controls: true,
        options: TaskOptions::default(),
    }
}

/// A built-in task by name (a paper task or a physical one) with default parameters, or
/// `None` for an unknown name.
pub fn builtin(name: &str) -> Option<Task> {
    if name == "dynamics" {
        return Some(dynamics_task(Params::default()));
    }
    stretched(name, 1)
}

/// The maneuver of a built-in hop or flip (paper or physical) and whether it is physical.
fn builtin_maneuver(name: &str) -> Option<(Maneuver, bool)> {
    match PHYSICAL.iter().find(|p| p.0 == name) {
        Some(&(_, paper, [before, flight, after])) => Some((
            Maneuver {
                stance_before: before,
                flight,
                stance_after: after,
                ..maneuver(paper)?
            },
            true,
        )),
        None => Some((maneuver(name)?, false)),
    }
}

/// A built-in hop or flip with every phase `factor` (≥ 1) times as many knots and h divided
/// by `factor`: the same motion at a finer time step (`factor = 1` is the task itself), with
/// the task's own actuation, scheme and options. `None` for `dynamics`, an unknown name or
/// `factor = 0`.
pub fn stretched(name: &str, factor: usize) -> Option<Task> {
    if factor == 0 {
        return None;
    }
    let (m, physical) = builtin_maneuver(name)?;
    let params = Params::default().with_time_step(Params::default().h / factor as f64);
    let mut task = m
        .stretched(factor)
        .task(name, describe(name).unwrap_or_default(), params);
    if physical {
        task.actuation = Actuation::Knee;
        task.scheme = Scheme::HermiteSimpson;
        task.options = TaskOptions::physical();
    }
    if factor > 1 {
        task.name = format!("{name}-x{factor}");
        task.description = format!(
            "{} (stretched ×{factor}: {} knots, h = {} s)",
            task.description,
            task.num_knots(),
            task.params.h
        );
    }
    Some(task)
}

/// The vertical hop with every phase `factor` times as long in knots and `h` divided by
/// `factor`, so that the motion is the same (75·factor knots), named `vertical-hop-x{factor}`
/// (also for factor 1).
pub fn stretched_vertical_hop(factor: usize) -> Option<Task> {
    let mut task = stretched("vertical-hop", factor.max(1))?;
    task.name = format!("vertical-hop-x{factor}");
    Some(task)
}
