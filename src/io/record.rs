//! Conversions between tasks and trajectories and the solution file.

use std::collections::BTreeMap;

use crate::io::{
    IoError, ParamsRecord, SOLUTION_FORMAT, SolutionFile, SolverRecord, WeightsRecord,
};
use crate::model::{Actuation, Control, Force, State};
use crate::ocp::{Diagnostics, Goal, Scheme, Task, Trajectory, Weights, diagnostics};

fn rows<const D: usize>(v: &[nalgebra::SVector<f64, D>]) -> Vec<[f64; D]> {
    v.iter().map(|r| (*r).into()).collect()
}

/// The solution file of `task` with trajectory `traj` and solver record `solver`.
pub fn solution_file(task: &Task, traj: &Trajectory, solver: SolverRecord) -> SolutionFile {
    let p = &task.params;
    let diagnostics = diagnostics::evaluate(
        p,
        task.actuation,
        &task.modes,
        &traj.x,
        &traj.u,
        &traj.lambda,
    );
    SolutionFile {
        format: SOLUTION_FORMAT.to_string(),
        task: task.name.clone(),
        description: (!task.description.is_empty()).then(|| task.description.clone()),
        zero_controls: Some(task.zero_controls),
        params: ParamsRecord::new(p, task.actuation.name(), task.scheme),
        modes: task.modes.clone(),
        x: rows(&traj.x),
        u: rows(&traj.u),
        lambda: rows(&traj.lambda),
        reference: rows(&task.reference),
        x_mid: (task.scheme == Scheme::HermiteSimpson).then(|| rows(&traj.x_mid)),
        nu: (task.scheme == Scheme::HermiteSimpson).then(|| rows(&traj.nu)),
        x_init: task.x_init.into(),
        x_goal: task.goal.as_ref().map(|g| g.state.into()),
        weights: WeightsRecord {
            q: task.weights.q.to_vec(),
            r: task.weights.r.to_vec(),
            qn: task.weights.qn.to_vec(),
        },
        solver,
        options: task.options,
        diagnostics: Some(diagnostics),
        extra: BTreeMap::new(),
    }
}

fn fixed<const D: usize>(field: &str, v: &[f64]) -> Result<[f64; D], IoError> {
    v.try_into().map_err(|_| IoError::Invalid {
        field: field.to_string(),
        reason: format!("expected {D} values, found {}", v.len()),
    })
}

/// Reconstructs the task a solution file was made for: its parameters, schedule, initial
/// state, goal (with the components PROBLEM.md §4 constrains for its schedule), reference,
/// weights and options. A file without `zero_controls` has it implied by the name `dynamics`.
pub fn task_of(file: &SolutionFile) -> Result<Task, IoError> {
    file.validate()?;
    let r = &file.params;
    let actuation = actuation_of(file)?;
    let params = r.params();
    params.validate().map_err(|e| IoError::Invalid {
        field: "params".into(),
        reason: e.to_string(),
    })?;
    let weights = Weights {
        q: fixed("weights.Q", &file.weights.q)?,
        r: fixed("weights.R", &file.weights.r)?,
        qn: fixed("weights.QN", &file.weights.qn)?,
    };
    file.options.validate().map_err(|e| IoError::Invalid {
        field: "options".into(),
        reason: e.to_string(),
    })?;
    let goal = file
        .x_goal
        .map(|g| Goal::for_schedule(State::from(g), &file.modes));
    Ok(Task {
        name: file.task.clone(),
        description: file.description.clone().unwrap_or_default(),
        params,
        actuation,
        scheme: r.scheme,
        modes: file.modes.clone(),
        x_init: State::from(file.x_init),
        goal,
        reference: file.reference.iter().map(|r| State::from(*r)).collect(),
        weights,
        zero_controls: file.zero_controls.unwrap_or(file.task == "dynamics"),
        options: file.options,
    })
}

/// The trajectory stored in a solution file.
pub fn trajectory_of(file: &SolutionFile) -> Trajectory {
    Trajectory {
        x: file.x.iter().map(|r| State::from(*r)).collect(),
        u: file.u.iter().map(|r| Control::from(*r)).collect(),
        lambda: file.lambda.iter().map(|r| Force::from(*r)).collect(),
        x_mid: file
            .x_mid
            .iter()
            .flatten()
            .map(|r| State::from(*r))
            .collect(),
        nu: file.nu.iter().flatten().map(|r| Force::from(*r)).collect(),
    }
}

/// The diagnostics of a solution file's trajectory ([`crate::ocp::diagnostics`]), computed
/// from its states, controls and forces (not read from its `diagnostics` object).
pub fn diagnostics_of(file: &SolutionFile) -> Result<Diagnostics, IoError> {
    file.validate()?;
    let actuation = actuation_of(file)?;
    let traj = trajectory_of(file);
    Ok(diagnostics::evaluate(
        &file.params.params(),
        actuation,
        &file.modes,
        &traj.x,
        &traj.u,
        &traj.lambda,
    ))
}

fn actuation_of(file: &SolutionFile) -> Result<Actuation, IoError> {
    Actuation::from_name(&file.params.actuation).ok_or_else(|| IoError::Invalid {
        field: "params.actuation".into(),
        reason: format!("unknown actuation model \"{}\"", file.params.actuation),
    })
}
