//! A task as a person defines it (PROBLEM.md §8): the leg, the schedule of phases, the
//! weights and options, and whether it has a goal. Every built-in task is one
//! ([`crate::ocp::tasks::definition`]), a task file holds one
//! ([`crate::ocp::task_file`]), and [`TaskDefinition::task`] derives the [`Task`] the
//! transcription takes: its modes, its reference and its goal.

use crate::model::kinematics::{Coords, foot};
use crate::model::{Actuation, Mode, Params, State};
use crate::ocp::schedule::{self, Phase};
use crate::ocp::{Goal, OcpError, Scheme, Task, TaskOptions, Weights};

/// Largest |p_f,y| (m) of x_init's foot that counts as on the ground (PROBLEM.md §8).
pub const FOOT_ON_GROUND_TOLERANCE: f64 = 1e-9;

/// Peak heap of a native solve per NLP variable, bytes: 265 MiB for the 57,596 variables of
/// the vertical hop stretched to 4,800 knots (about 4.7 KiB, restoration included),
/// rounded up.
pub const BYTES_PER_VARIABLE: usize = 6 * 1024;

/// The memory this machine has available for a new process, bytes (`MemAvailable` of
/// `/proc/meminfo`), or `None` where that is not known.
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

fn human_bytes(bytes: u128) -> String {
    const GIB: f64 = (1u64 << 30) as f64;
    if bytes >= 1 << 40 {
        format!("{:.3e} GiB", bytes as f64 / GIB)
    } else {
        format!("{:.1} GiB", bytes as f64 / GIB)
    }
}

/// A task defined by its schedule of phases.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskDefinition {
    /// Name: letters, digits and '-' (it names the output folder).
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Model parameters and the time step h.
    pub params: Params,
    /// Actuation model.
    pub actuation: Actuation,
    /// Transcription of the dynamics.
    pub scheme: Scheme,
    /// Initial state x_init, `[x, y, θ1, θ2, ẋ, ẏ, θ̇1, θ̇2]`.
    pub x_init: State,
    /// The phases in order (the first in stance).
    pub phases: Vec<Phase>,
    /// Cost weights.
    pub weights: Weights,
    /// Options of PROBLEM.md §6.
    pub options: TaskOptions,
    /// Whether the last knot has a goal: the last pose, under the reduced-goal rule of §4.
    pub goal: bool,
    /// Whether every control is constrained to zero (the pure-dynamics task).
    pub zero_controls: bool,
}

/// Checks a task name: non-empty, letters, digits and '-' only.
pub fn validate_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("must not be empty".into());
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || *c == '-'))
    {
        return Err(format!(
            "may hold only letters, digits and '-' (it names the output folder), found {c:?}"
        ));
    }
    Ok(())
}

impl TaskDefinition {
    /// Number of knots N (saturating).
    pub fn num_knots(&self) -> usize {
        schedule::num_knots(&self.phases).unwrap_or(usize::MAX)
    }

    /// Checks everything a definition can get wrong on its own: the name, the parameters,
    /// the schedule, the options, x_init (finite, its foot on the ground), the weights, and
    /// that a last phase in flight has no goal. The error names the field.
    pub fn validate(&self) -> Result<(), OcpError> {
        let bad = |field: &str, reason: String| OcpError::InvalidTask {
            field: field.to_string(),
            reason,
        };
        validate_name(&self.name).map_err(|r| bad("name", r))?;
        self.params
            .validate()
            .map_err(|e| bad("model", e.to_string()))?;
        schedule::validate(&self.phases).map_err(|e| {
            let field = e
                .phase
                .map_or("phase".to_string(), |i| format!("phase[{i}]"));
            bad(&field, e.reason)
        })?;
        self.options.validate()?;
        self.check_memory(available_memory())?;
        if let Some(i) = self.x_init.iter().position(|v| !v.is_finite()) {
            return Err(bad("x_init", format!("component {i} is not finite")));
        }
        let q = Coords::new(
            self.x_init[0],
            self.x_init[1],
            self.x_init[2],
            self.x_init[3],
        );
        let height = foot(&self.params, &q).y;
        if height.abs() > FOOT_ON_GROUND_TOLERANCE {
            return Err(bad(
                "x_init",
                format!(
                    "the foot is at p_f,y = y − ½·l1·cos θ1 = {height} m; it must be on the ground (|p_f,y| ≤ {FOOT_ON_GROUND_TOLERANCE:e} m)"
                ),
            ));
        }
        self.weights.validate()?;
        let last = self.phases.last().map(|p| p.mode);
        if self.goal && last == Some(Mode::Flight) {
            return Err(bad(
                "goal",
                "the last phase is a flight: a ballistic body cannot come to rest in mid-air; say `goal = false` or end in stance".into(),
            ));
        }
        Ok(())
    }

    /// Refuses a definition whose solve would need more than `available` bytes (when
    /// known) by [`estimated_solve_bytes`](Self::estimated_solve_bytes), before anything of its size is allocated.
    pub fn check_memory(&self, available: Option<u64>) -> Result<(), OcpError> {
        let needed = self.estimated_solve_bytes();
        match available {
            Some(avail) if needed > u128::from(avail) => Err(OcpError::InvalidTask {
                field: "phase".into(),
                reason: format!(
                    "{} knots need about {} to solve, but this machine has {} available",
                    self.num_knots(),
                    human_bytes(needed),
                    human_bytes(u128::from(avail))
                ),
            }),
            _ => Ok(()),
        }
    }

    /// Estimated peak heap of a native solve, bytes: [`BYTES_PER_VARIABLE`] times the
    /// number of NLP variables of the schedule's knots under the task's scheme.
    pub fn estimated_solve_bytes(&self) -> u128 {
        let per_step = match self.scheme {
            Scheme::ImplicitEuler => crate::ocp::layout::STAGE,
            Scheme::HermiteSimpson => {
                let pinned = self.options.unilateral || self.options.friction.is_some();
                crate::ocp::layout::STAGE + crate::ocp::constraints::hermite_simpson::extras(pinned)
            }
        };
        let knots = schedule::num_knots(&self.phases).map_or(u128::MAX, |n| n as u128);
        knots
            .saturating_mul(per_step as u128)
            .saturating_mul(BYTES_PER_VARIABLE as u128)
    }

    /// The task: modes, reference and goal from the schedule (PROBLEM.md §8).
    ///
    /// # Errors
    /// [`OcpError::InvalidTask`] naming the field, as [`validate`](Self::validate).
    pub fn task(&self) -> Result<Task, OcpError> {
        self.validate()?;
        let modes = schedule::modes(&self.phases);
        let goal = self
            .goal
            .then(|| Goal::for_schedule(schedule::last_pose(&self.phases, &self.x_init), &modes));
        let task = Task {
            name: self.name.clone(),
            description: self.description.clone(),
            params: self.params,
            actuation: self.actuation,
            scheme: self.scheme,
            reference: schedule::reference(&self.phases, &self.x_init, self.params.h),
            modes,
            x_init: self.x_init,
            goal,
            weights: self.weights,
            zero_controls: self.zero_controls,
            options: self.options,
        };
        task.validate()?;
        Ok(task)
    }

    /// [`stretched`](Self::stretched), named `NAME-xF` and described as such for
    /// `factor` > 1 (unchanged for 1).
    pub fn stretched_named(&self, factor: usize) -> Self {
        let mut def = self.stretched(factor);
        if factor > 1 {
            def.name = format!("{}-x{factor}", self.name);
            def.description = format!(
                "{} (stretched ×{factor}: {} knots, h = {} s)",
                self.description,
                def.num_knots(),
                def.params.h
            );
        }
        def
    }

    /// Whether the schedule has a flight phase.
    pub fn has_flight(&self) -> bool {
        self.phases.iter().any(|p| p.mode == Mode::Flight)
    }

    /// The same definition with every phase `factor` (≥ 1) times as many knots and h
    /// divided by `factor`: the same motion at a finer time step.
    pub fn stretched(&self, factor: usize) -> Self {
        Self {
            params: self
                .params
                .with_time_step(self.params.h / factor.max(1) as f64),
            phases: self
                .phases
                .iter()
                .map(|p| p.stretched(factor.max(1)))
                .collect(),
            ..self.clone()
        }
    }
}
