//! The five tasks of the paper (PROBLEM.md §5) and their references.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

use crate::model::{Actuation, Params, State};
use crate::ocp::definition::TaskDefinition;
use crate::ocp::schedule::Phase;
use crate::ocp::task::{Task, TaskOptions, Weights};
use crate::ocp::{OcpError, Scheme};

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
    /// The schedule: stance, flight, stance.
    pub fn phases(&self) -> Vec<Phase> {
        vec![
            Phase::stance(self.stance_before),
            Phase::flight(self.flight, self.apex, self.distance, self.rotation),
            Phase::stance(self.stance_after),
        ]
    }

    /// The definition of this maneuver from the standing state with default weights, the
    /// paper's actuation and implicit Euler, and a goal.
    pub fn definition(&self, name: &str, description: &str, params: Params) -> TaskDefinition {
        TaskDefinition {
            name: name.to_string(),
            description: description.to_string(),
            params,
            actuation: Actuation::Seed,
            scheme: Scheme::ImplicitEuler,
            x_init: standing_state(),
            phases: self.phases(),
            weights: Weights::default(),
            options: TaskOptions::default(),
            goal: true,
            zero_controls: false,
        }
    }

    /// The task of this maneuver from the standing state with default weights.
    ///
    /// # Panics
    /// If the maneuver has an empty phase or `params` are invalid (a programming error:
    /// user input goes through [`TaskDefinition::task`], which returns the error).
    pub fn task(&self, name: &str, description: &str, params: Params) -> Task {
        match self.definition(name, description, params).task() {
            Ok(task) => task,
            Err(e) => panic!("invalid maneuver {name}: {e}"),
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

/// The description of a built-in task (it is the task's own, carried into its solution file
/// and shown by the report).
pub fn describe(name: &str) -> Option<&'static str> {
    Some(match name {
        "dynamics" => {
            "Pure dynamics: 70 knots all in stance, no torques (u ≡ 0), the leg hanging from the pinned foot; the optimum must equal the simulator's rollout"
        }
        "vertical-hop" => {
            "Vertical hop: 75 knots (stance 0-24, flight 25-49, stance 50-74), 0.2 m flight apex, landing where it took off"
        }
        "forward-hop" => {
            "Forward hop: 75 knots (stance 0-24, flight 25-49, stance 50-74), 0.1 m apex, landing 0.15 m further in +x"
        }
        "front-flip" => {
            "Front flip: 100 knots (stance 0-29, flight 30-79, stance 80-99), 0.375 m apex, one turn clockwise (−2π) in flight, landing and settling"
        }
        "back-flip" => {
            "Back flip: 100 knots (stance 0-29, flight 30-79, stance 80-99), 0.375 m apex, one turn counter-clockwise (+2π) in flight, landing and settling"
        }
        "vertical-hop-physical" => {
            "Vertical hop on the physical leg (PROBLEM.md §6): knee motor and an ankle torque only on the ground, a ground that only pushes, μ = 0.8, the foot above the ground in flight, |τ| ≤ 50 N·m; Hermite–Simpson (§9); 90 knots (stance 0-39, flight 40-64, stance 65-89), 0.2 m apex"
        }
        "forward-hop-physical" => {
            "Forward hop on the physical leg (PROBLEM.md §6): knee motor and an ankle torque only on the ground, a ground that only pushes, μ = 0.8, the foot above the ground in flight, |τ| ≤ 50 N·m; Hermite–Simpson (§9); 80 knots (stance 0-29, flight 30-54, stance 55-79), 0.1 m apex, 0.15 m ahead"
        }
        "back-flip-physical" => {
            "Back flip on the physical leg (PROBLEM.md §6): knee motor and an ankle torque only on the ground, a ground that only pushes, μ = 0.8, the foot above the ground in flight, |τ| ≤ 50 N·m; Hermite–Simpson (§9); 100 knots (stance 0-29, flight 30-79, stance 80-99), 0.375 m apex, +2π"
        }
        "front-flip-physical" => {
            "Front flip on the physical leg (PROBLEM.md §6): knee motor and an ankle torque only on the ground, a ground that only pushes, μ = 0.8, the foot above the ground in flight, |τ| ≤ 50 N·m; Hermite–Simpson (§9); a longer first stance: 130 knots (stance 0-59, flight 60-109, stance 110-129), 0.375 m apex, −2π"
        }
        _ => return None,
    })
}

/// The pure-dynamics task: 70 stance knots, zero controls, no goal, reference x_init.
pub fn dynamics_definition(params: Params) -> TaskDefinition {
    TaskDefinition {
        name: "dynamics".into(),
        description: describe("dynamics").unwrap_or_default().into(),
        params,
        actuation: Actuation::Seed,
        scheme: Scheme::ImplicitEuler,
        x_init: hanging_state(),
        phases: vec![Phase::stance(70)],
        weights: Weights::default(),
        options: TaskOptions::default(),
        goal: false,
        zero_controls: true,
    }
}

/// The pure-dynamics task with parameters `params` (see [`dynamics_definition`]).
///
/// # Errors
/// [`OcpError::InvalidTask`] if `params` are invalid.
pub fn dynamics_task(params: Params) -> Result<Task, OcpError> {
    dynamics_definition(params).task()
}

/// The definition of a built-in task (a paper task or a physical one) with default
/// parameters, or `None` for an unknown name.
pub fn definition(name: &str) -> Option<TaskDefinition> {
    if name == "dynamics" {
        return Some(dynamics_definition(Params::default()));
    }
    let (m, physical) = builtin_maneuver(name)?;
    let mut def = m.definition(name, describe(name).unwrap_or_default(), Params::default());
    if physical {
        def.actuation = Actuation::Knee;
        def.scheme = Scheme::HermiteSimpson;
        def.options = TaskOptions::physical();
    }
    Some(def)
}

/// A built-in task by name (a paper task or a physical one) with default parameters, or
/// `None` for an unknown name.
pub fn builtin(name: &str) -> Option<Task> {
    definition(name)?.task().ok()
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
    if factor == 0 || name == "dynamics" {
        return None;
    }
    definition(name)?.stretched_named(factor).task().ok()
}

/// The vertical hop with every phase `factor` times as long in knots and `h` divided by
/// `factor`, so that the motion is the same (75·factor knots), named `vertical-hop-x{factor}`
/// (also for factor 1).
pub fn stretched_vertical_hop(factor: usize) -> Option<Task> {
    let mut task = stretched("vertical-hop", factor.max(1))?;
    task.name = format!("vertical-hop-x{factor}");
    Some(task)
}
