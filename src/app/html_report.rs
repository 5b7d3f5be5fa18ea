//! The report job behind `hopper report`: solve tasks, replay each solution's controls
//! through the continuous hybrid leg (PROBLEM.md §9, [`crate::replay`]) and, for an
//! implicit-Euler plan, through the simulator (§3), and write the HTML report of
//! [`crate::plot::report_page`] with every figure, animation and data file.
//!
//! A task that does not converge is still reported (its status shows on the page), and so is
//! a replay that cannot be carried out (its reason shows); only a task that cannot be solved
//! at all (an invalid task or solver option) or an output that cannot be written stops the
//! job.

use std::path::{Path, PathBuf};

use crate::app::pipeline::{Backend, SolveError, SolveSummary, replay, solve_task};
use crate::io::SolutionFile;
use crate::ocp::{Scheme, Task};
use crate::plot::PlotError;
use crate::plot::report_page::{ReportEntry, write_report};
use crate::replay::{Deviation, replay_file};
use crate::sim::ContinuousOptions;
use crate::solver::SolveStatus;

/// Why the report job stopped.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A task could not be solved at all (not a numerical outcome, which is a status).
    #[error("solving task `{task}`: {source}")]
    Solve {
        /// The task's name.
        task: String,
        /// The cause.
        #[source]
        source: SolveError,
    },
    /// The report or one of its files could not be rendered or written.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// What the job found for one task.
#[derive(Debug, Clone)]
pub struct TaskSummary {
    /// The task's name.
    pub task: String,
    /// Its solve.
    pub solve: SolveSummary,
    /// Largest |x_replay − x| over every knot and all eight state components (m, rad, m/s,
    /// rad/s) of the simulator's replay of the solution's controls, or why the replay failed;
    /// `None` for a Hermite–Simpson plan, which has no such replay (the simulator integrates
    /// implicit Euler).
    pub replay_deviation: Option<Result<f64, String>>,
    /// What the continuous replay of the solution's controls found (PROBLEM.md §9), or why
    /// it could not be carried out.
    pub continuous: Result<ContinuousVerdict, String>,
}

/// The outcome of a plan's continuous replay (PROBLEM.md §9, [`crate::replay::ReplayReport`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousVerdict {
    /// The largest deviations of the replay from the plan over all knots (rad, rad, m).
    pub deviation: Deviation,
    /// Whether the replay confirms the plan under the default tolerances.
    pub confirmed: bool,
}

impl TaskSummary {
    /// Whether the solve converged (PROBLEM.md §4's tolerances, as the backend applied them).
    pub fn converged(&self) -> bool {
        self.solve.converged()
    }
}

/// The written report.
#[derive(Debug, Clone)]
pub struct ReportOutcome {
    /// Path of `index.html`.
    pub index: PathBuf,
    /// One summary per task, in the order solved.
    pub tasks: Vec<TaskSummary>,
}

impl ReportOutcome {
    /// Whether every task converged.
    pub fn all_converged(&self) -> bool {
        self.tasks.iter().all(TaskSummary::converged)
    }
}

/// Largest |a − b| over every knot and component of two trajectories of the same length.
fn state_deviation(a: &SolutionFile, b: &SolutionFile) -> f64 {
    a.x.iter()
        .zip(&b.x)
        .flat_map(|(p, q)| p.iter().zip(q).map(|(u, v)| (u - v).abs()))
        .fold(0.0, f64::max)
}

/// Solves every task of `tasks` with `backend`, replays each solution through the
/// continuous hybrid leg ([`replay_file`] with the default [`ContinuousOptions`]) and, for
/// an implicit-Euler plan, through the simulator, and writes the report into `dir` (see
/// [`write_report`]: `dir/index.html` and one sub-directory per task with `solution.json`,
/// `simulation.json` (implicit Euler only), `replay.json`, figures and animations; a
/// physical task is shown beside its paper counterpart when both are solved). `note` is shown under the report's introduction as plain text (what was
/// run, e.g. the command line). `progress` is called after each task is solved.
///
/// # Errors
/// [`ReportError::Solve`] if a task cannot be transcribed or the backend rejects it (a
/// solve that merely fails to converge is reported, not an error); [`ReportError::Plot`] if
/// an output cannot be rendered or written.
pub fn solve_and_report(
    tasks: &[Task],
    backend: &Backend,
    dir: &Path,
    note: &str,
    mut progress: impl FnMut(&TaskSummary),
) -> Result<ReportOutcome, ReportError> {
    let mut entries = Vec::with_capacity(tasks.len());
    let mut summaries = Vec::with_capacity(tasks.len());
    for task in tasks {
        let outcome = solve_task(task, backend, None).map_err(|source| ReportError::Solve {
            task: task.name.clone(),
            source,
        })?;
        // The simulator integrates implicit Euler: it checks that transcription only.
        let simulated = (outcome.file.params.scheme == Scheme::ImplicitEuler).then(|| {
            replay(&outcome.file)
                .map(|sim| {
                    let dev = state_deviation(&outcome.file, &sim.file);
                    (sim.file, dev)
                })
                .map_err(|e| e.to_string())
        });
        let continuous =
            replay_file(&outcome.file, &ContinuousOptions::default()).map_err(|e| e.to_string());
        let mut notes = Vec::new();
        if let Some(Err(e)) = &simulated {
            notes.push(format!("The simulator could not replay the controls: {e}"));
        }
        if outcome.result.status != SolveStatus::Converged {
            notes.push(format!(
                "The solver stopped without converging ({}); the trajectory shown is its last \
                 iterate.",
                outcome.result.status
            ));
        }
        let summary = TaskSummary {
            task: task.name.clone(),
            solve: outcome.summary(),
            replay_deviation: simulated
                .as_ref()
                .map(|r| r.as_ref().map(|(_, d)| *d).map_err(Clone::clone)),
            continuous: continuous
                .as_ref()
                .map(|r| ContinuousVerdict {
                    deviation: r.deviation,
                    confirmed: r.confirmed,
                })
                .map_err(Clone::clone),
        };
        progress(&summary);
        summaries.push(summary);
        let (sim_file, replay_deviation) = match simulated {
            Some(Ok((file, dev))) => (Some(file), Some(dev)),
            _ => (None, None),
        };
        entries.push(ReportEntry {
            solution: outcome.file,
            replay: sim_file,
            replay_deviation,
            continuous: Some(continuous),
            notes,
        });
    }
    let index = write_report(dir, &entries, note)?;
    Ok(ReportOutcome {
        index,
        tasks: summaries,
    })
}
