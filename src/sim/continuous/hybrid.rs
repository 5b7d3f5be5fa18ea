//! The hybrid replay: stance, take-off, flight and landing over a plan's mode schedule.

use nalgebra::Vector2;

use crate::model::dynamics::{accelerations, foot_velocity, impact, join_state, split_state};
use crate::model::kinematics::{self, Point};
use crate::model::{Actuation, Control, Force, Mode, Params, State};
use crate::sim::SimError;
use crate::sim::continuous::options::ContinuousOptions;
use crate::sim::continuous::pinned::{Pinned, stance_dynamics};
use crate::sim::continuous::rk4::rk4_step;

/// Which continuous dynamics acted on a step k (knot k → k+1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepDynamics {
    /// Knots k and k+1 in stance: the pinned-foot dynamics.
    Stance,
    /// Knot k+1 in flight: the free dynamics (a take-off when knot k is in stance).
    Flight,
    /// Knot k in flight, knot k+1 in stance: the free dynamics, then the plastic impact at
    /// knot k+1.
    Landing,
}

impl StepDynamics {
    /// The dynamics of a step from a knot of mode `from` to one of mode `to`.
    pub fn of(from: Mode, to: Mode) -> Self {
        match (from, to) {
            (_, Mode::Flight) => StepDynamics::Flight,
            (Mode::Stance, Mode::Stance) => StepDynamics::Stance,
            (Mode::Flight, Mode::Stance) => StepDynamics::Landing,
        }
    }

    /// The mode under which the step's controls act
    /// ([`Actuation::effective_control`]): flight for a flown step (flight or landing, so
    /// the knee actuation's ankle torque τa is zero), stance otherwise.
    pub fn control_mode(self) -> Mode {
        match self {
            StepDynamics::Stance => Mode::Stance,
            StepDynamics::Flight | StepDynamics::Landing => Mode::Flight,
        }
    }
}

/// What happened on one step of a continuous replay.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuousStep {
    /// The dynamics that acted.
    pub dynamics: StepDynamics,
    /// The foot's pin `p*` on a stance step, m; `None` otherwise.
    pub pin: Option<Point>,
    /// The contact force (N, the ground's force on the foot) of a stance step, sampled at
    /// every RK4 substep boundary: `substeps + 1` samples from the step's start to its end
    /// (each from the pinned-foot system at that state). Empty on other steps (λ = 0).
    pub lambda: Vec<Force>,
    /// Largest distance |p_f(q) − p*| of the foot from its pin at the same boundaries, m;
    /// 0 on other steps.
    pub max_pin_drift: f64,
}

impl ContinuousStep {
    /// The contact force at the step's end (N); zero on a step without contact.
    pub fn lambda_end(&self) -> Force {
        self.lambda.last().copied().unwrap_or_else(Force::zeros)
    }
}

/// A touch-down: the plastic impact that ends a landing step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touchdown {
    /// The knot of the impact (the first stance knot after a flight).
    pub knot: usize,
    /// The state just before the impact.
    pub x_before: State,
    /// The foot's height p_f,y just before the impact, m (negative: below the ground).
    pub foot_height: f64,
    /// The foot's velocity `J_f q̇⁻` just before the impact, m/s.
    pub foot_velocity: Vector2<f64>,
    /// The impulse of the ground on the foot, N·s.
    pub impulse: Force,
    /// The new pin `p* = (p_f,x(q⁻), 0)`, m.
    pub pin: Point,
}

/// The largest (or smallest) value of a per-sample quantity and the step it occurs on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepExtreme {
    /// The value (unit of the quantity).
    pub value: f64,
    /// The step k (knot k → k+1).
    pub step: usize,
}

/// A continuous replay of a plan's controls ([`replay_continuous`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuousReplay {
    /// The plan's mode of every knot (N).
    pub modes: Vec<Mode>,
    /// The replay's state at every knot (N); at a landing knot the state just after the
    /// impact.
    pub x: Vec<State>,
    /// The controls that acted on every step (N−1), N·m: the plan's, with the knee
    /// actuation's ankle torque τa zero on flown steps (into flight, and landing steps).
    pub u: Vec<Control>,
    /// What happened on every step (N−1).
    pub steps: Vec<ContinuousStep>,
    /// Every touch-down, in order.
    pub touchdowns: Vec<Touchdown>,
    /// The time step h, s.
    pub h: f64,
    /// The settings used.
    pub options: ContinuousOptions,
}

impl ContinuousReplay {
    /// One contact force per step (N−1 rows, N), in the solution file's convention
    /// (PROBLEM.md §2 and §9): on a stance step its value at the step's end; zero on a step
    /// into flight; on a landing step the impact's impulse divided by h (the force that,
    /// held over the step, carries the impulse).
    pub fn step_forces(&self) -> Vec<Force> {
        let mut impulses = self.touchdowns.iter();
        self.steps
            .iter()
            .map(|s| match s.dynamics {
                StepDynamics::Stance => s.lambda_end(),
                StepDynamics::Flight => Force::zeros(),
                StepDynamics::Landing => impulses
                    .next()
                    .map_or_else(Force::zeros, |t| t.impulse / self.h),
            })
            .collect()
    }

    /// The smallest λy (N) over every sample of every stance step (negative: the ground
    /// would have to pull); `None` without stance steps.
    pub fn min_stance_lambda_y(&self) -> Option<StepExtreme> {
        self.extreme_over_samples(|l| -l[1]).map(|e| StepExtreme {
            value: -e.value,
            step: e.step,
        })
    }

    /// The largest `|λx| − μ λy` (N) over every sample of every stance step: how far the
    /// contact force leaves the friction cone of coefficient `mu` (≤ 0: inside it);
    /// `None` without stance steps.
    pub fn max_friction_excess(&self, mu: f64) -> Option<StepExtreme> {
        self.extreme_over_samples(|l| l[0].abs() - mu * l[1])
    }

    /// The largest drift |p_f(q) − p*| of the pinned foot from its pin over every stance
    /// step's substep boundaries, m (0 without stance steps).
    pub fn max_pin_drift(&self) -> f64 {
        self.steps
            .iter()
            .map(|s| s.max_pin_drift)
            .fold(0.0, f64::max)
    }

    fn extreme_over_samples(&self, value: impl Fn(&Force) -> f64) -> Option<StepExtreme> {
        self.steps
            .iter()
            .enumerate()
            .flat_map(|(step, s)| s.lambda.iter().map(move |l| (step, l)))
            .map(|(step, l)| StepExtreme {
                value: value(l),
                step,
            })
            .reduce(|a, b| if b.value > a.value { b } else { a })
    }
}

fn check_finite(what: impl Fn() -> String, values: &[f64]) -> Result<(), SimError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SimError::NonFinite { what: what() })
    }
}

fn check_inputs(
    params: &Params,
    x_init: &State,
    modes: &[Mode],
    u: &[Control],
    options: &ContinuousOptions,
) -> Result<(), SimError> {
    params.validate()?;
    options.validate()?;
    if modes.len() < 2 || u.len() + 1 != modes.len() {
        return Err(SimError::Schedule(format!(
            "{} knots need at least 2 knots and one control row per step, got {} rows",
            modes.len(),
            u.len()
        )));
    }
    if modes[0] != Mode::Stance {
        return Err(SimError::Schedule(
            "knot 0 must be in stance (PROBLEM.md §2)".into(),
        ));
    }
    check_finite(|| "x_init".into(), x_init.as_slice())?;
    for (k, uk) in u.iter().enumerate() {
        check_finite(|| format!("u[{k}]"), uk.as_slice())?;
    }
    Ok(())
}

fn foot_of(params: &Params, x: &State) -> Point {
    kinematics::foot(params, &split_state(x).0)
}

/// One step's controls held over its substeps.
struct Held<'a> {
    params: &'a Params,
    actuation: Actuation,
    /// The controls that act, N·m.
    u: Control,
    /// The step index k.
    step: usize,
    /// Substep duration, s.
    dt: f64,
    substeps: usize,
}

impl Held<'_> {
    /// The pinned-foot dynamics at `x`, or the step's singularity error.
    fn pinned(&self, x: &State, pin: &Point, omega: f64) -> Result<Pinned, SimError> {
        stance_dynamics(self.params, self.actuation, x, &self.u, pin, omega).ok_or(
            SimError::Singular {
                step: self.step,
                system: "pinned-foot dynamics",
            },
        )
    }

    /// A stance step from `x` with the foot pinned at `pin`: the end state and the step's
    /// record (contact force and pin drift at every substep boundary).
    fn stance(
        &self,
        x: &State,
        pin: &Point,
        omega: f64,
    ) -> Result<(State, ContinuousStep), SimError> {
        let mut record = ContinuousStep {
            dynamics: StepDynamics::Stance,
            pin: Some(*pin),
            lambda: Vec::with_capacity(self.substeps + 1),
            max_pin_drift: 0.0,
        };
        let sample = |x: &State, record: &mut ContinuousStep| -> Result<(), SimError> {
            record.lambda.push(self.pinned(x, pin, omega)?.lambda);
            let drift = (foot_of(self.params, x) - pin).norm();
            record.max_pin_drift = record.max_pin_drift.max(drift);
            Ok(())
        };
        let mut f = |s: &State| -> Result<State, SimError> {
            Ok(join_state(
                &split_state(s).1,
                &self.pinned(s, pin, omega)?.qdd,
            ))
        };
        let mut x = *x;
        sample(&x, &mut record)?;
        for _ in 0..self.substeps {
            x = rk4_step(&x, self.dt, &mut f)?;
            sample(&x, &mut record)?;
        }
        Ok((x, record))
    }

    /// A flown step from `x` (free dynamics, λ = 0): the end state.
    fn flight(&self, x: &State) -> Result<State, SimError> {
        let mut f = |s: &State| -> Result<State, SimError> {
            let qdd = accelerations(self.params, self.actuation, s, &self.u, &Force::zeros())
                .ok_or(SimError::Singular {
                    step: self.step,
                    system: "mass matrix",
                })?;
            Ok(join_state(&split_state(s).1, &qdd))
        };
        let mut x = *x;
        for _ in 0..self.substeps {
            x = rk4_step(&x, self.dt, &mut f)?;
        }
        Ok(x)
    }
}

/// The touch-down at the end of landing step `k` from the state `x` before it: its record
/// and the state after the impact.
fn touch_down(params: &Params, x: &State, k: usize) -> Result<(Touchdown, State), SimError> {
    let foot = foot_of(params, x);
    let (v_after, impulse) = impact(params, x).ok_or(SimError::Singular {
        step: k,
        system: "impact",
    })?;
    let touchdown = Touchdown {
        knot: k + 1,
        x_before: *x,
        foot_height: foot[1],
        foot_velocity: foot_velocity(params, x),
        impulse,
        pin: Point::new(foot[0], 0.0),
    };
    Ok((touchdown, join_state(&split_state(x).0, &v_after)))
}

/// Replays the controls `u` (N−1 rows, N·m, as `actuation` defines them) of a plan with
/// the mode schedule `modes` (N knots) through the continuous hybrid dynamics of
/// PROBLEM.md §9, from `x_init`, each control held constant over its step of duration
/// `params.h`:
///
/// - a step between two stance knots: the pinned-foot dynamics
///   ([`stance_dynamics`](super::stance_dynamics)) with the foot held at `p*`, its
///   position at `x_init` for the first stance and `(p_f,x(q⁻), 0)` after a touch-down;
/// - a step into a flight knot (the take-off at the last stance knot before a flight, or
///   within the flight): the free dynamics, λ = 0, with the knee actuation's τa = 0;
/// - a step from a flight knot into a stance knot: flown like a flight step, then the
///   plastic impact ([`crate::model::dynamics::impact`]) at knot k+1, whatever the
///   foot's height there.
///
/// Every step is integrated by RK4 with `options.substeps` substeps. Knot 0 must be in
/// stance; its foot is pinned where it is (PROBLEM.md §2 puts it on the ground; this is not
/// checked here).
///
/// # Errors
/// [`SimError::Model`] / [`SimError::InvalidOption`] for invalid parameters or options
/// (naming them), [`SimError::Schedule`] for a schedule that does not fit the controls or
/// starts in flight, [`SimError::NonFinite`] for a non-finite input or a replay that blows
/// up, [`SimError::Singular`] if a linear system of the dynamics is singular.
pub fn replay_continuous(
    params: &Params,
    actuation: Actuation,
    x_init: &State,
    modes: &[Mode],
    u: &[Control],
    options: &ContinuousOptions,
) -> Result<ContinuousReplay, SimError> {
    check_inputs(params, x_init, modes, u, options)?;
    let n = modes.len();
    let (h, substeps, omega) = (params.h, options.substeps, options.baumgarte_omega);
    let mut replay = ContinuousReplay {
        modes: modes.to_vec(),
        x: Vec::with_capacity(n),
        u: Vec::with_capacity(n - 1),
        steps: Vec::with_capacity(n - 1),
        touchdowns: Vec::new(),
        h,
        options: *options,
    };
    replay.x.push(*x_init);
    let mut pin = foot_of(params, x_init);
    for (k, requested) in u.iter().enumerate() {
        let dynamics = StepDynamics::of(modes[k], modes[k + 1]);
        let uk = actuation.effective_control(requested, dynamics.control_mode());
        let held = Held {
            params,
            actuation,
            u: uk,
            step: k,
            dt: h / substeps as f64,
            substeps,
        };
        let (mut x, step) = match dynamics {
            StepDynamics::Stance => held.stance(&replay.x[k], &pin, omega)?,
            StepDynamics::Flight | StepDynamics::Landing => {
                let record = ContinuousStep {
                    dynamics,
                    pin: None,
                    lambda: Vec::new(),
                    max_pin_drift: 0.0,
                };
                (held.flight(&replay.x[k])?, record)
            }
        };
        check_finite(|| format!("replayed x[{}]", k + 1), x.as_slice())?;
        if dynamics == StepDynamics::Landing {
            let (touchdown, after) = touch_down(params, &x, k)?;
            pin = touchdown.pin;
            x = after;
            replay.touchdowns.push(touchdown);
        }
        replay.x.push(x);
        replay.u.push(uk);
        replay.steps.push(step);
    }
    Ok(replay)
}
