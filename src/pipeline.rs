//! The library's end-to-end jobs, above the layers they combine: simulate a task, replay a
//! solution file's controls, and (with [`crate::solver`]) solve a task into a solution file.
//! The CLI only parses arguments, calls these and prints.

use crate::io::{SolutionFile, SolverRecord, Trajectory, solution_file, task_of};
use crate::model::{Control, quantities};
use crate::ocp::cost::trajectory_cost;
use crate::ocp::{Task, residuals};
use crate::sim::{Rollout, SimError, SimOptions, simulate};

/// Why a job failed.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// Simulation failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A file could not be read or is invalid.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
    /// The task is invalid.
    #[error(transparent)]
    Ocp(#[from] crate::ocp::OcpError),
}

/// A simulation and the facts a user wants to see about it.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The rollout.
    pub rollout: Rollout,
    /// The §7 file of the rollout (solver name `simulator`, status `simulated`).
    pub file: SolutionFile,
    /// Total energy at the first knot, J.
    pub energy_start: f64,
    /// Total energy at the last knot, J.
    pub energy_end: f64,
    /// Largest |λ| component over the steps, N.
    pub max_force: f64,
}

/// Rolls `task` out from its x_init with `controls` (N−1 rows) and records it in a §7 file
/// whose reference is the task's reference.
pub fn simulate_task(task: &Task, controls: &[Control]) -> Result<Simulation, PipelineError> {
    task.validate()?;
    let rollout = simulate(
        &task.params,
        task.actuation,
        &task.x_init,
        &task.modes,
        controls,
        &SimOptions::default(),
    )?;
    let traj = Trajectory {
        x: rollout.x.clone(),
        u: rollout.u.clone(),
        lambda: rollout.lambda.clone(),
    };
    let res = residuals::evaluate(task, &traj.x, &traj.u, &traj.lambda);
    // The simulator satisfies dynamics, contact and the initial state; a goal is not its
    // business, so its violation is not reported as a constraint violation.
    let violation = res.dynamics.max(res.contact).max(res.initial);
    let record = SolverRecord {
        name: "simulator".into(),
        status: "simulated".into(),
        iterations: Some(rollout.newton_iterations),
        solve_seconds: None,
        cost: Some(trajectory_cost(task, &traj.x, &traj.u)),
        max_constraint_violation: Some(violation),
        dual_infeasibility: None,
    };
    let file = solution_file(task, &traj, record);
    let p = &task.params;
    let energy_start = quantities::total_energy(p, &rollout.x[0]);
    let energy_end = rollout
        .x
        .last()
        .map_or(energy_start, |x| quantities::total_energy(p, x));
    let max_force = rollout.lambda.iter().map(|l| l.amax()).fold(0.0, f64::max);
    Ok(Simulation {
        rollout,
        file,
        energy_start,
        energy_end,
        max_force,
    })
}

/// Replays the controls and modes of a solution file through the simulator from its
/// x_init, with its parameters.
pub fn replay(file: &SolutionFile) -> Result<Simulation, PipelineError> {
    let task = task_of(file)?;
    let controls: Vec<Control> = file.u.iter().map(|u| Control::from(*u)).collect();
    simulate_task(&task, &controls)
}
