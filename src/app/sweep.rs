//! Parameter sweeps: a task definition solved over the grid of one or more swept
//! parameters, in parallel, each point warm-started from a solved neighbour.
//!
//! A sweep is independent solves and nothing more: each point is the task file with its
//! parameters set, and `hopper solve` of that file gives the same result (bar the warm
//! start). Past one machine, run the points as a job array of `hopper solve FILE`.
//!
//! Order and parallelism: the grid is traversed in waves of equal index sum (the
//! anti-diagonals of a 2-D grid). Every point of a wave has its neighbour — the point with
//! its last non-zero index one lower — in the wave before, so a wave's points are solved in
//! parallel (rayon), each from its neighbour's solution when that converged and from the
//! reference otherwise; a warm start that does not converge is retried from the reference.
//! A 1-D sweep is therefore a chain, solved one point after another.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::app::pipeline::{
    Backend, InitialGuess, SolveError, SolveOutcome, SolveSummary, solve_task_from,
};
use crate::io::SolutionFile;
use crate::model::Mode;
use crate::ocp::{OcpError, Task, TaskDefinition};
use crate::solver::SolveStatus;

/// Largest number of grid points of one sweep.
pub const MAX_POINTS: usize = 100_000;

/// What a swept parameter sets in the task definition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// A model parameter (`m1`, `m2`, `l1`, `l2`, `I1`, `I2`, `g`, `h`).
    Model(&'static str),
    /// A flight motion (`apex`, `distance`, `rotation`) of one phase, or of every flight
    /// phase (`None`).
    Flight {
        /// The phase index, or every flight phase.
        phase: Option<usize>,
        /// `apex`, `distance` or `rotation`.
        field: &'static str,
    },
    /// The friction coefficient μ.
    Friction,
    /// Both torque limits, N·m.
    TorqueLimit,
}

/// One swept parameter and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The name as given (`apex`, `phase[3].rotation`, `friction`, …).
    pub name: String,
    /// What it sets.
    pub target: Target,
    /// The values, in sweep order.
    pub values: Vec<f64>,
}

/// A sweep that cannot be run.
#[derive(Debug, Error)]
pub enum SweepError {
    /// A `--set` specification is malformed.
    #[error("--set `{spec}`: {reason}")]
    Spec {
        /// The specification.
        spec: String,
        /// Why.
        reason: String,
    },
    /// A grid point defines an invalid task.
    #[error("sweep point {point} ({values}): {source}")]
    Point {
        /// Its index.
        point: usize,
        /// Its parameter values.
        values: String,
        /// Why.
        source: OcpError,
    },
    /// A solve could not be carried out.
    #[error("sweep point {point}: {source}")]
    Solve {
        /// Its index.
        point: usize,
        /// Why.
        source: SolveError,
    },
}

const MODEL: [&str; 8] = ["m1", "m2", "l1", "l2", "I1", "I2", "g", "h"];
const MOTION: [&str; 3] = ["apex", "distance", "rotation"];

fn target_of(name: &str) -> Option<Target> {
    let bare = name
        .strip_prefix("model.")
        .or_else(|| name.strip_prefix("options."))
        .unwrap_or(name);
    if let Some(&m) = MODEL.iter().find(|&&m| m == bare) {
        return Some(Target::Model(m));
    }
    if let Some(&f) = MOTION.iter().find(|&&f| f == bare) {
        return Some(Target::Flight {
            phase: None,
            field: f,
        });
    }
    match bare {
        "friction" => return Some(Target::Friction),
        "torque_limit" => return Some(Target::TorqueLimit),
        _ => {}
    }
    // phase[i].field
    let rest = name.strip_prefix("phase[")?;
    let (index, field) = rest.split_once("].")?;
    let phase = index.parse().ok()?;
    let &field = MOTION.iter().find(|&&f| f == field)?;
    Some(Target::Flight {
        phase: Some(phase),
        field,
    })
}

/// Parses `NAME=LO:HI:COUNT` (COUNT ≥ 2 evenly spaced values from LO to HI) or
/// `NAME=V1,V2,…`. NAME is a model parameter (`m1` … `h`), a flight motion of every flight
/// phase (`apex`, `distance`, `rotation`) or of one (`phase[3].rotation`), `friction` or
/// `torque_limit` (both limits).
///
/// # Errors
/// [`SweepError::Spec`] naming what is wrong.
pub fn parse_axis(spec: &str) -> Result<Axis, SweepError> {
    let bad = |reason: String| SweepError::Spec {
        spec: spec.to_string(),
        reason,
    };
    let (name, values) = spec
        .split_once('=')
        .ok_or_else(|| bad("expected NAME=LO:HI:COUNT or NAME=V1,V2,…".into()))?;
    let name = name.trim();
    let target = target_of(name).ok_or_else(|| {
        bad(format!(
            "unknown parameter `{name}`: one of {}, {}, phase[I].{{apex,distance,rotation}}, friction, torque_limit",
            MODEL.join(", "),
            MOTION.join(", ")
        ))
    })?;
    let number = |t: &str| -> Result<f64, SweepError> {
        let v: f64 = t
            .trim()
            .parse()
            .map_err(|_| bad(format!("`{}` is not a number", t.trim())))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(bad(format!("`{}` is not finite", t.trim())))
        }
    };
    let values = if values.contains(':') {
        let parts: Vec<&str> = values.split(':').collect();
        let [lo, hi, count] = parts[..] else {
            return Err(bad("a range is LO:HI:COUNT".into()));
        };
        let (lo, hi) = (number(lo)?, number(hi)?);
        let count: usize = count
            .trim()
            .parse()
            .map_err(|_| bad(format!("COUNT `{}` is not a whole number", count.trim())))?;
        if !(2..=MAX_POINTS).contains(&count) {
            return Err(bad(format!("COUNT must be 2 … {MAX_POINTS}, got {count}")));
        }
        (0..count)
            .map(|i| {
                if i + 1 == count {
                    hi
                } else {
                    // To 12 significant digits, so that 0.05:0.25:5 gives 0.15, not
                    // 0.15000000000000002.
                    let v = lo + (hi - lo) * i as f64 / (count - 1) as f64;
                    format!("{v:.11e}").parse().unwrap_or(v)
                }
            })
            .collect()
    } else {
        values
            .split(',')
            .map(number)
            .collect::<Result<Vec<_>, _>>()?
    };
    if values.is_empty() {
        return Err(bad("no values".into()));
    }
    Ok(Axis {
        name: name.to_string(),
        target,
        values,
    })
}

/// Sets `target` to `value` in `def`.
///
/// # Errors
/// [`OcpError::InvalidTask`] if the target does not exist in this task (no such phase, or
/// a phase that is not a flight, or no flight at all).
pub fn apply(def: &mut TaskDefinition, target: Target, value: f64) -> Result<(), OcpError> {
    let bad = |field: String, reason: String| OcpError::InvalidTask { field, reason };
    match target {
        Target::Model(name) => {
            let p = &mut def.params;
            let slot = match name {
                "m1" => &mut p.m1,
                "m2" => &mut p.m2,
                "l1" => &mut p.l1,
                "l2" => &mut p.l2,
                "I1" => &mut p.i1,
                "I2" => &mut p.i2,
                "g" => &mut p.g,
                _ => &mut p.h,
            };
            *slot = value;
        }
        Target::Flight { phase, field } => {
            let indices: Vec<usize> = match phase {
                Some(i) => {
                    if def.phases.get(i).map(|p| p.mode) != Some(Mode::Flight) {
                        return Err(bad(
                            format!("phase[{i}].{field}"),
                            format!("the task has no flight phase {i}"),
                        ));
                    }
                    vec![i]
                }
                None => (0..def.phases.len())
                    .filter(|&i| def.phases[i].mode == Mode::Flight)
                    .collect(),
            };
            if indices.is_empty() {
                return Err(bad(field.into(), "the task has no flight phase".into()));
            }
            for i in indices {
                let p = &mut def.phases[i];
                match field {
                    "apex" => p.apex = value,
                    "distance" => p.distance = value,
                    _ => p.rotation = value,
                }
            }
        }
        Target::Friction => def.options.friction = Some(value),
        Target::TorqueLimit => def.options.torque_limit = Some([value; 2]),
    }
    Ok(())
}

/// How a point was started.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StartKind {
    /// From the reference (the first point, or a neighbour that did not converge).
    Reference,
    /// From the neighbour's solution.
    Neighbour,
    /// From the reference after the warm start did not converge.
    ReferenceRetry,
}

/// One grid point's result: a row of the sweep table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointRecord {
    /// Point index (row-major over the axes, the last axis fastest).
    pub point: usize,
    /// The value of every axis.
    pub values: Vec<f64>,
    /// The solve kept (a retry's own, its time including the warm start's).
    #[serde(flatten)]
    pub solve: SolveSummary,
    /// How it was started.
    pub start: StartKind,
    /// The neighbour it was warm-started from.
    pub neighbour: Option<usize>,
    /// Smallest λy over the steps into stance, N.
    pub min_stance_lambda_y: Option<f64>,
    /// Lowest foot height in flight, m.
    pub min_flight_foot_height: Option<f64>,
    /// Largest |u| per control, N·m.
    pub max_abs_torque: [f64; 2],
    /// Largest |λx|/λy in stance.
    pub max_friction_ratio: Option<f64>,
}

/// The tasks of all grid points, row-major (the last axis fastest), each named
/// `NAME-pIIII`.
///
/// # Errors
/// [`SweepError::Point`] for the first point whose task is invalid, before anything is
/// solved; [`SweepError::Spec`] for a grid of more than [`MAX_POINTS`] points.
pub fn grid(base: &TaskDefinition, axes: &[Axis]) -> Result<Vec<Task>, SweepError> {
    let total = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .filter(|&n| n <= MAX_POINTS)
        .ok_or_else(|| SweepError::Spec {
            spec: describe_axes(axes),
            reason: format!("the grid has more than {MAX_POINTS} points"),
        })?;
    (0..total)
        .map(|point| {
            let coords = coordinates(axes, point);
            let mut def = base.clone();
            let values = point_values(axes, &coords);
            for (axis, &v) in axes.iter().zip(&values) {
                apply(&mut def, axis.target, v).map_err(|source| SweepError::Point {
                    point,
                    values: describe(axes, &values),
                    source,
                })?;
            }
            def.name = format!("{}-p{point:04}", base.name);
            def.task().map_err(|source| SweepError::Point {
                point,
                values: describe(axes, &values),
                source,
            })
        })
        .collect()
}

/// `name × name × …` of the axes.
fn describe_axes(axes: &[Axis]) -> String {
    axes.iter()
        .map(|a| a.name.as_str())
        .collect::<Vec<_>>()
        .join(" × ")
}

/// `name=value, …` of a point.
pub fn describe(axes: &[Axis], values: &[f64]) -> String {
    axes.iter()
        .zip(values)
        .map(|(a, v)| format!("{}={v}", a.name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The per-axis indices of point `point` (row-major, the last axis fastest).
pub fn coordinates(axes: &[Axis], mut point: usize) -> Vec<usize> {
    let mut coords = vec![0; axes.len()];
    for (c, a) in coords.iter_mut().zip(axes).rev() {
        *c = point % a.values.len();
        point /= a.values.len();
    }
    coords
}

fn point_values(axes: &[Axis], coords: &[usize]) -> Vec<f64> {
    axes.iter().zip(coords).map(|(a, &c)| a.values[c]).collect()
}

fn index_of(axes: &[Axis], coords: &[usize]) -> usize {
    axes.iter()
        .zip(coords)
        .fold(0, |i, (a, &c)| i * a.values.len() + c)
}

/// The neighbour a point starts from: its last non-zero index one lower (`None` for the
/// first point).
pub fn neighbour(axes: &[Axis], point: usize) -> Option<usize> {
    let mut coords = coordinates(axes, point);
    let last = coords.iter().rposition(|&c| c > 0)?;
    coords[last] -= 1;
    Some(index_of(axes, &coords))
}

/// Solves every point of the grid `tasks` (from [`grid`] of `axes`; see the module
/// documentation for the order) and calls `done` with each point's record and outcome as
/// it finishes (from worker threads). Returns the records in point order.
///
/// # Errors
/// [`SweepError::Spec`] if `tasks` is not the grid of `axes`; [`SweepError::Solve`] if a
/// solve cannot be carried out.
pub fn run(
    tasks: &[Task],
    axes: &[Axis],
    backend: &Backend,
    done: &(dyn Fn(&PointRecord, &SolveOutcome) + Sync),
) -> Result<Vec<PointRecord>, SweepError> {
    let total = tasks.len();
    let points_of_axes = axes.iter().map(|a| a.values.len()).product::<usize>();
    if total != points_of_axes {
        return Err(SweepError::Spec {
            spec: describe_axes(axes),
            reason: format!("{total} tasks for a grid of {points_of_axes} points"),
        });
    }
    let mut solved: Vec<Option<(PointRecord, SolutionFile)>> = vec![None; total];
    let sums: Vec<usize> = (0..total)
        .map(|p| coordinates(axes, p).iter().sum())
        .collect();
    let waves = sums.iter().max().map_or(0, |m| m + 1);
    for wave in 0..waves {
        let points: Vec<usize> = (0..total).filter(|&p| sums[p] == wave).collect();
        let solve_point = |point: usize| -> Result<(PointRecord, SolutionFile), SweepError> {
            let task = &tasks[point];
            let from = neighbour(axes, point)
                .filter(|&n| solved[n].as_ref().is_some_and(|(r, _)| r.solve.converged()));
            let guess = from
                .and_then(|n| solved[n].as_ref())
                .and_then(|(_, file)| InitialGuess::from_file(file, task));
            let wrap = |source| SweepError::Solve { point, source };
            let mut outcome = solve_task_from(task, backend, guess.as_ref(), None).map_err(wrap)?;
            let mut seconds = outcome.solve_seconds;
            let mut start = if guess.is_some() {
                StartKind::Neighbour
            } else {
                StartKind::Reference
            };
            if guess.is_some() && outcome.result.status != SolveStatus::Converged {
                let retry = solve_task_from(task, backend, None, None).map_err(wrap)?;
                seconds += retry.solve_seconds;
                if retry.result.status == SolveStatus::Converged
                    || retry.file.solver.cost < outcome.file.solver.cost
                {
                    outcome = retry;
                }
                start = StartKind::ReferenceRetry;
            }
            let d = outcome.file.diagnostics.as_ref();
            let record = PointRecord {
                point,
                values: point_values(axes, &coordinates(axes, point)),
                solve: SolveSummary {
                    solve_seconds: seconds,
                    ..outcome.summary()
                },
                start,
                neighbour: guess.as_ref().and(from),
                min_stance_lambda_y: d.and_then(|d| d.min_stance_lambda_y),
                min_flight_foot_height: d.and_then(|d| d.min_flight_foot_height),
                max_abs_torque: d.map_or([f64::NAN; 2], |d| d.max_abs_torque),
                max_friction_ratio: d.and_then(|d| d.max_friction_ratio),
            };
            done(&record, &outcome);
            Ok((record, outcome.file))
        };
        let results: Vec<Result<(PointRecord, SolutionFile), SweepError>> =
            if matches!(backend, Backend::Native(..)) {
                points.par_iter().map(|&p| solve_point(p)).collect()
            } else {
                points.iter().map(|&p| solve_point(p)).collect()
            };
        for (&p, r) in points.iter().zip(results) {
            solved[p] = Some(r?);
        }
    }
    Ok(solved.into_iter().flatten().map(|(r, _)| r).collect())
}
