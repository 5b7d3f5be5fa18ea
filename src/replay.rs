//! Does a plan hold up on the real leg? Its controls replayed through the continuous hybrid
//! dynamics ([`crate::sim::continuous`], PROBLEM.md §9) and compared with its knots
//! (`hopper replay`).
//!
//! The replay starts from the plan's x_init and holds each of the plan's controls over its
//! step. The comparison reports, over all knots and at each landing knot, the largest
//! |Δθ1|, |Δθ2| (rad) and distance between the centres of link 1 (m); the foot's height at
//! each touch-down; the smallest λy of the replay's stance phases and how far its contact
//! force leaves the friction cone (over every RK4 substep boundary of every stance step);
//! and the spread of angular momentum about the centre of mass over each planned flight in
//! the replay and in the plan. A plan is *confirmed* when it passes [`ConfirmTolerances`].

use crate::io::{RecordStatus, SolutionFile, SolverRecord, diagnostics_of, task_of};
use crate::model::{Actuation, Control, State};
use crate::ocp::Scheme;
use crate::ocp::cost::trajectory_cost;
use crate::ocp::diagnostics::FlightMomentum;
use crate::sim::continuous::{ContinuousOptions, StepExtreme, replay_continuous};

/// The solver name of a replayed trajectory's solution file (`solver.name`).
pub const REPLAY_SOLVER_NAME: &str = "continuous-replay";

/// When a replay confirms a plan (PROBLEM.md §9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConfirmTolerances {
    /// Largest |Δθ1| and |Δθ2| at any knot, rad. Default 0.05.
    pub angle: f64,
    /// Largest distance between the plan's and the replay's centre of link 1 at any knot,
    /// m. Default 0.01.
    pub center: f64,
    /// How far the replay's contact force may leave what the task's `unilateral` and
    /// `friction` options allow, N: λy ≥ −force and |λx| − μ λy ≤ force. Default 1.
    pub force: f64,
}

impl Default for ConfirmTolerances {
    fn default() -> Self {
        Self {
            angle: 0.05,
            center: 0.01,
            force: 1.0,
        }
    }
}

/// How far a replay is from a plan: the largest deviations over a set of knots.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Deviation {
    /// Largest |θ1,replay − θ1,plan|, rad (not wrapped: a turn too many is 2π).
    pub theta1: f64,
    /// Largest |θ2,replay − θ2,plan|, rad.
    pub theta2: f64,
    /// Largest distance between the centres of link 1, m.
    pub center: f64,
}

impl Deviation {
    /// The deviation of the replay's state `replay` from the plan's `plan` at one knot.
    pub fn at(plan: &State, replay: &State) -> Self {
        Self {
            theta1: (replay[2] - plan[2]).abs(),
            theta2: (replay[3] - plan[3]).abs(),
            center: (replay[0] - plan[0]).hypot(replay[1] - plan[1]),
        }
    }

    /// The component-wise larger of two deviations.
    pub fn max(self, other: Self) -> Self {
        Self {
            theta1: self.theta1.max(other.theta1),
            theta2: self.theta2.max(other.theta2),
            center: self.center.max(other.center),
        }
    }

    /// Whether both angles are within `tol.angle` and the centre within `tol.center`.
    pub fn within(&self, tol: &ConfirmTolerances) -> bool {
        self.theta1 <= tol.angle && self.theta2 <= tol.angle && self.center <= tol.center
    }
}

/// The replay at one landing knot (the first stance knot after a flight).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LandingCheck {
    /// The landing knot.
    pub knot: usize,
    /// The deviation at that knot.
    pub deviation: Deviation,
    /// The replay's foot height just before its impact there, m (negative: below the
    /// ground; the plan has its foot at 0).
    pub foot_height: f64,
}

/// Angular momentum about the centre of mass over one planned flight: from the take-off
/// knot (the last stance knot before it) through its last flight knot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightCheck {
    /// The take-off knot.
    pub take_off_knot: usize,
    /// The last flight knot.
    pub last_flight_knot: usize,
    /// Spread (max − min) of the replay's angular momentum over those knots, kg·m²/s (a
    /// real leg conserves it: the knee actuation's replay shows RK4's error only).
    pub replay_spread: f64,
    /// The same spread in the plan, kg·m²/s.
    pub plan_spread: f64,
}

/// The friction cone's margin in the replay (a task with `friction` only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionCheck {
    /// The task's friction coefficient μ.
    pub mu: f64,
    /// The largest `|λx| − μ λy` over the replay's stance samples, N (> 0: outside the
    /// cone), with its step; `None` without stance steps.
    pub max_excess: Option<StepExtreme>,
}

/// The comparison of a plan with its continuous replay ([`replay_file`]).
#[derive(Debug, Clone)]
pub struct ReplayReport {
    /// Task name.
    pub task: String,
    /// Number of knots N.
    pub knots: usize,
    /// The actuation of the task.
    pub actuation: Actuation,
    /// The plan's `solver.name` and `solver.status`.
    pub plan_solver: (String, RecordStatus),
    /// The replay's settings.
    pub options: ContinuousOptions,
    /// The largest deviations over all knots.
    pub deviation: Deviation,
    /// One entry per landing (touch-down), in order.
    pub landings: Vec<LandingCheck>,
    /// The smallest λy over the replay's stance samples (every RK4 substep boundary of
    /// every step between two stance knots), N, with its step; `None` without stance steps.
    pub min_stance_lambda_y: Option<StepExtreme>,
    /// The friction margin, for a task with `friction`.
    pub friction: Option<FrictionCheck>,
    /// Whether the task has `unilateral` or `friction`, so that the contact force is part
    /// of the verdict.
    pub force_checked: bool,
    /// One entry per planned flight, in order.
    pub flights: Vec<FlightCheck>,
    /// The largest drift of the pinned foot from its pin over the stance steps, m (the
    /// Baumgarte-stabilized constraint's error; after a touch-down above or below the
    /// ground it starts at that height and decays).
    pub max_pin_drift: f64,
    /// The tolerances of the verdict.
    pub tolerances: ConfirmTolerances,
    /// Whether the replay confirms the plan (see [`ReplayReport::judge`]).
    pub confirmed: bool,
    /// The replayed trajectory as a solution file: the plan's file with `x` the replay's
    /// knots (after the impact at a landing knot), `u` the controls that acted (τa = 0 on
    /// flown steps with the knee actuation), `lambda` one force per step (on a stance step
    /// its value at the step's end; zero into flight; on a landing step the impulse / h),
    /// `solver` = `continuous-replay` / `simulated` with the replay's cost, its own
    /// diagnostics, no `x_mid` / `nu` and `params.scheme` the default `implicit-euler` (the
    /// file format ties those arrays to the scheme; the replay is neither scheme).
    pub replayed: SolutionFile,
}

impl ReplayReport {
    /// Whether the replay passes `tol`: both angles and the centre within tolerance at
    /// every knot and, for a task with `unilateral` or `friction`, λy ≥ −`tol.force` and
    /// (with friction) |λx| − μ λy ≤ `tol.force` at every stance sample.
    pub fn judge(&self, tol: &ConfirmTolerances) -> bool {
        let lambda_y_ok = self
            .min_stance_lambda_y
            .is_none_or(|m| m.value >= -tol.force);
        let cone_ok = self
            .friction
            .and_then(|f| f.max_excess)
            .is_none_or(|e| e.value <= tol.force);
        self.deviation.within(tol) && (!self.force_checked || (lambda_y_ok && cone_ok))
    }

    /// `confirmed` or `not confirmed`.
    pub fn verdict(&self) -> &'static str {
        if self.confirmed {
            "confirmed"
        } else {
            "not confirmed"
        }
    }

    /// The report as printed by `hopper replay`, one line per entry, without the verdict
    /// ([`ReplayReport::verdict`]).
    pub fn lines(&self) -> Vec<String> {
        let t = &self.tolerances;
        let ok = |pass: bool| if pass { "ok" } else { "FAIL" };
        let dev = |d: &Deviation| {
            format!(
                "|Δθ1| {:.3e} rad, |Δθ2| {:.3e} rad, |Δcentre| {:.3e} m",
                d.theta1, d.theta2, d.center
            )
        };
        let mut lines = vec![
            format!(
                "{} ({} knots, {} actuation, plan {} / {}): continuous replay, RK4 {} substeps \
                 per step, Baumgarte ω {} s⁻¹",
                self.task,
                self.knots,
                self.actuation.name(),
                self.plan_solver.0,
                self.plan_solver.1,
                self.options.substeps,
                self.options.baumgarte_omega
            ),
            format!(
                "  all knots       {}  (tol {} rad, {} m)  {}",
                dev(&self.deviation),
                t.angle,
                t.center,
                ok(self.deviation.within(t))
            ),
        ];
        for l in &self.landings {
            lines.push(format!(
                "  landing @{:<6} {}; foot at touch-down {:+.3e} m",
                l.knot,
                dev(&l.deviation),
                l.foot_height
            ));
        }
        for f in &self.flights {
            lines.push(format!(
                "  flight {:>3}-{:<3}  spread of L about the CoM: replay {:.3e}, plan {:.3e} kg·m²/s",
                f.take_off_knot, f.last_flight_knot, f.replay_spread, f.plan_spread
            ));
        }
        if let Some(m) = self.min_stance_lambda_y {
            let verdict = if self.force_checked {
                format!("(tol ≥ −{} N)  {}", t.force, ok(m.value >= -t.force))
            } else {
                "(not checked: the task has neither unilateral nor friction)".to_string()
            };
            lines.push(format!(
                "  min stance λy   {:.3} N (step {})  {verdict}",
                m.value, m.step
            ));
        }
        if let Some(FrictionCheck {
            mu,
            max_excess: Some(e),
        }) = self.friction
        {
            lines.push(format!(
                "  friction cone   max |λx| − {mu}·λy {:.3} N (step {})  (tol ≤ {} N)  {}",
                e.value,
                e.step,
                t.force,
                ok(e.value <= t.force)
            ));
        }
        lines.push(format!(
            "  foot pin drift  max {:.3e} m over the stance steps",
            self.max_pin_drift
        ));
        lines
    }
}

/// Why a plan could not be replayed.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The file is invalid or does not describe a task.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
    /// The continuous replay cannot be carried out.
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
}

/// Replays the controls of the plan `file` through the continuous hybrid dynamics with
/// `options` and compares the replay with the plan's knots under the default
/// [`ConfirmTolerances`].
///
/// # Errors
/// [`ReplayError::Io`] if the file is invalid or does not describe a task,
/// [`ReplayError::Sim`] if the replay cannot be carried out (invalid options, a schedule
/// starting in flight, a singular system, a replay that blows up).
pub fn replay_file(
    file: &SolutionFile,
    options: &ContinuousOptions,
) -> Result<ReplayReport, ReplayError> {
    let task = task_of(file)?;
    let controls: Vec<Control> = file.u.iter().map(|u| Control::from(*u)).collect();
    let replay = replay_continuous(
        &task.params,
        task.actuation,
        &task.x_init,
        &task.modes,
        &controls,
        options,
    )?;
    let plan: Vec<State> = file.x.iter().map(|r| State::from(*r)).collect();
    let deviation = plan
        .iter()
        .zip(&replay.x)
        .map(|(p, r)| Deviation::at(p, r))
        .fold(Deviation::default(), Deviation::max);
    let landings = replay
        .touchdowns
        .iter()
        .map(|t| LandingCheck {
            knot: t.knot,
            deviation: Deviation::at(&plan[t.knot], &replay.x[t.knot]),
            foot_height: t.foot_height,
        })
        .collect();

    let mut replayed = file.clone();
    replayed.x = replay.x.iter().map(|x| (*x).into()).collect();
    replayed.u = replay.u.iter().map(|u| (*u).into()).collect();
    replayed.lambda = replay.step_forces().iter().map(|l| (*l).into()).collect();
    // The arrays of a Hermite–Simpson plan (collocation states, projections) say nothing
    // about the replay; a file without them is recorded under the default scheme.
    replayed.x_mid = None;
    replayed.nu = None;
    replayed.params.scheme = Scheme::default();
    replayed.solver = SolverRecord {
        name: REPLAY_SOLVER_NAME.into(),
        status: crate::io::RecordStatus::Simulated,
        iterations: None,
        solve_seconds: None,
        cost: Some(trajectory_cost(&task, &replay.x, &replay.u)),
        max_constraint_violation: None,
        dual_infeasibility: None,
    };
    let replay_diagnostics = diagnostics_of(&replayed)?;
    replayed.diagnostics = Some(replay_diagnostics.clone());
    let plan_diagnostics = diagnostics_of(file)?;
    let flights = flight_checks(
        &plan_diagnostics.flights,
        &replay_diagnostics.flights,
        file.num_knots(),
    );

    let mut report = ReplayReport {
        task: file.task.clone(),
        knots: file.num_knots(),
        actuation: task.actuation,
        plan_solver: (file.solver.name.clone(), file.solver.status),
        options: *options,
        deviation,
        landings,
        min_stance_lambda_y: replay.min_stance_lambda_y(),
        friction: task.options.friction.map(|mu| FrictionCheck {
            mu,
            max_excess: replay.max_friction_excess(mu),
        }),
        force_checked: task.options.unilateral || task.options.friction.is_some(),
        flights,
        max_pin_drift: replay.max_pin_drift(),
        tolerances: ConfirmTolerances::default(),
        confirmed: false,
        replayed,
    };
    report.confirmed = report.judge(&report.tolerances);
    Ok(report)
}

/// Pairs the plan's and the replay's flights (same schedule, so same phases).
fn flight_checks(
    plan: &[FlightMomentum],
    replay: &[FlightMomentum],
    knots: usize,
) -> Vec<FlightCheck> {
    plan.iter()
        .zip(replay)
        .map(|(p, r)| FlightCheck {
            take_off_knot: p.take_off_knot,
            last_flight_knot: p.landing_knot.map_or(knots - 1, |k| k - 1),
            replay_spread: r.spread,
            plan_spread: p.spread,
        })
        .collect()
}
