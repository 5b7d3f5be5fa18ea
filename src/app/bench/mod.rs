//! Benchmarks of the NLP backends on the hopper's tasks (`hopper bench`).
//!
//! Two studies, each measured in one run so that the solvers share the machine's state:
//!
//! - **timing**: every task solved `repeat` times by every solver; the median wall time of
//!   a solve (from the built task to the final iterate, [`crate::app::pipeline::solve_task`]),
//!   the time per iteration and the native/IPOPT ratios;
//! - **scaling**: the vertical hop stretched to 75 · factor knots with h = 0.01 s / factor
//!   ([`crate::ocp::tasks::stretched_vertical_hop`]): iterations, time per iteration and
//!   the memory of a solve ([`memory`]).
//!
//! ```no_run
//! use hopper::app::bench::{BenchConfig, ScalingConfig, Solver, run};
//! use hopper::ocp::tasks::builtin;
//! # fn demo() -> Result<(), hopper::app::bench::BenchError> {
//! let config = BenchConfig {
//!     tasks: builtin("vertical-hop").into_iter().collect(),
//!     solvers: Solver::available(),
//!     repeat: 5,
//!     scaling: Some(ScalingConfig::default()),
//!     max_iter: None,
//!     linear_solver: Default::default(),
//! };
//! let report = run(&config, None, &mut |line| eprintln!("{line}"))?;
//! println!("{report}");
//! println!("{}", serde_json::to_string_pretty(&report).unwrap_or_default());
//! # Ok(()) }
//! ```
//!
//! # JSON shape (`format` `hopper-bench/1`)
//!
//! ```json
//! {
//!   "format": "hopper-bench/1",
//!   "debug_build": false,
//!   "available_parallelism": 2,
//!   "solvers": ["native-ipm", "ipopt"],
//!   "repeat": 20,
//!   "max_iter": null,
//!   "linear_solver": "auto",
//!   "tasks": [
//!     {"task": "vertical-hop", "knots": 75, "actuation": "seed",
//!      "options": {"unilateral": false, "friction": null, "foot_clearance": false,
//!                  "torque_limit": null, "knee_range": null},
//!      "solvers": [
//!        {"solver": "native-ipm", "status": "converged", "iterations": 9,
//!         "cost": 5537.699388, "repeatable": true, "runs": 20, "median_seconds": 0.0087,
//!         "min_seconds": 0.0085, "max_seconds": 0.0110, "seconds_per_iteration": 0.00097,
//!         "steady_seconds_per_iteration": 0.00081, "factorizations": 11,
//!         "resolve_median_seconds": 0.0061}
//!      ],
//!      "native_over_ipopt": {"time": 0.26, "time_per_iteration": 0.21}}
//!   ],
//!   "scaling": {
//!     "base_task": "vertical-hop", "repeat": 3,
//!     "rows": [
//!       {"factor": 1, "knots": 75, "h": 0.01, "variables": 896, "constraints": 753,
//!        "solvers": [
//!          {"solver": "native-ipm", "status": "converged", "iterations": 9, "...": "as above",
//!           "peak_heap_bytes": 1234567, "peak_rss_delta_bytes": 2345678}
//!        ],
//!        "native_over_ipopt": {"time": 0.26, "time_per_iteration": 0.21}}
//!     ]
//!   }
//! }
//! ```
//!
//! Times are in seconds, memory in bytes. `native_over_ipopt` is `null` unless both
//! solvers ran; `scaling` is `null` if the study was skipped; `seconds_per_iteration`,
//! `steady_seconds_per_iteration` (from the end of the first iteration to the last, native
//! only), `factorizations` (KKT factorizations of the first solve, native only),
//! `resolve_median_seconds` (the same solves by one solver built once, native only),
//! `peak_heap_bytes` and `peak_rss_delta_bytes` are `null` where they do not exist or could
//! not be measured. For IPOPT, `peak_heap_bytes` counts only the Rust side (the NLP, its
//! patterns, the callbacks); `peak_rss_delta_bytes` includes IPOPT's and MUMPS's C
//! allocations. Fields may be added; none of these will change meaning.

mod config;
pub mod memory;
mod records;
mod table;

pub use config::{BenchConfig, BenchError, ScalingConfig, Solver};
pub use memory::HeapProbe;
pub use records::{
    BENCH_FORMAT, BenchReport, Ratio, ScalingReport, ScalingRow, ScalingRun, SolverTiming,
    TaskBench,
};
pub use table::{scaling_table, task_table};

use crate::app::pipeline::{Backend, TaskSolver, solve_task};
use crate::ocp::tasks::stretched_vertical_hop;
use crate::ocp::{HopperNlp, Task};
use crate::solver::Nlp;
use memory::MemoryWindow;
use records::median;

/// Runs both studies as `config` says; `progress` receives one line per measurement.
///
/// # Errors
/// [`BenchError::InvalidConfig`] for an invalid configuration, [`BenchError::Solve`] if a
/// solve cannot be started. Solves that do not converge are reported by their status.
pub fn run(
    config: &BenchConfig,
    heap: Option<&dyn HeapProbe>,
    progress: &mut dyn FnMut(&str),
) -> Result<BenchReport, BenchError> {
    config.validate()?;
    let mut tasks = Vec::with_capacity(config.tasks.len());
    for task in &config.tasks {
        let mut solvers = Vec::with_capacity(config.solvers.len());
        for &solver in &config.solvers {
            progress(&format!(
                "{}: {} × {}",
                task.name,
                config.repeat,
                solver.name()
            ));
            solvers.push(
                measure(
                    task,
                    solver.backend(config.max_iter, config.linear_solver),
                    config.repeat,
                    false,
                    None,
                    true,
                )?
                .0,
            );
        }
        tasks.push(TaskBench {
            task: task.name.clone(),
            knots: task.num_knots(),
            actuation: task.actuation.name().to_string(),
            options: task.options,
            native_over_ipopt: native_over_ipopt(&solvers),
            solvers,
        });
    }

    let scaling = match &config.scaling {
        Some(scaling) => Some(run_scaling(config, scaling, heap, progress)?),
        None => None,
    };

    Ok(BenchReport {
        format: BENCH_FORMAT.to_string(),
        debug_build: cfg!(debug_assertions),
        available_parallelism: std::thread::available_parallelism().map_or(1, |n| n.get()),
        solvers: config
            .solvers
            .iter()
            .map(|s| s.name().to_string())
            .collect(),
        repeat: config.repeat,
        max_iter: config.max_iter,
        linear_solver: config.linear_solver.name().to_string(),
        tasks,
        scaling,
    })
}

fn run_scaling(
    config: &BenchConfig,
    scaling: &ScalingConfig,
    heap: Option<&dyn HeapProbe>,
    progress: &mut dyn FnMut(&str),
) -> Result<ScalingReport, BenchError> {
    let mut rows = Vec::with_capacity(scaling.factors.len());
    for &factor in &scaling.factors {
        let task = stretched_vertical_hop(factor).ok_or_else(|| BenchError::InvalidConfig {
            field: "scaling.factors",
            reason: format!("no stretched vertical hop for factor {factor}"),
        })?;
        let nlp = HopperNlp::new(task.clone())?;
        let (variables, constraints) = (nlp.num_variables(), nlp.num_constraints());
        drop(nlp);
        let mut solvers = Vec::with_capacity(config.solvers.len());
        for &solver in &config.solvers {
            progress(&format!(
                "{} ({} knots): {} × {}",
                task.name,
                task.num_knots(),
                scaling.repeat,
                solver.name()
            ));
            let backend = solver.backend(config.max_iter, config.linear_solver);
            let (timing, memory) = measure(&task, backend, scaling.repeat, true, heap, false)?;
            let (peak_heap_bytes, peak_rss_delta_bytes) = memory.unwrap_or((None, None));
            solvers.push(ScalingRun {
                timing,
                peak_heap_bytes,
                peak_rss_delta_bytes,
            });
        }
        rows.push(ScalingRow {
            factor,
            knots: task.num_knots(),
            h: task.params.h,
            variables,
            constraints,
            native_over_ipopt: native_over_ipopt(solvers.iter().map(|run| &run.timing)),
            solvers,
        });
    }
    Ok(ScalingReport {
        base_task: "vertical-hop".to_string(),
        repeat: scaling.repeat,
        rows,
    })
}

/// Peak heap and peak RSS growth of a solve, bytes.
type Memory = (Option<u64>, Option<u64>);

/// Solves `task` `repeat` times with `backend`. With `watch_memory`, the first solve is also
/// watched by a [`MemoryWindow`] (the resident set, and the heap if a probe is given). With
/// `resolves` (native backend only), `repeat` more solves by one solver built once give the
/// re-solve time.
fn measure(
    task: &Task,
    backend: Backend,
    repeat: usize,
    watch_memory: bool,
    heap: Option<&dyn HeapProbe>,
    resolves: bool,
) -> Result<(SolverTiming, Option<Memory>), BenchError> {
    let mut seconds = Vec::with_capacity(repeat);
    let mut first = None;
    let mut repeatable = true;
    let mut watched = None;
    let mut steady = Vec::with_capacity(repeat);
    let mut factorizations = None;
    for run in 0..repeat {
        let window = (watch_memory && run == 0).then(|| MemoryWindow::start(heap));
        // The time of every iteration record (the native solver's log), for the steady
        // state, and the factorizations of each step.
        let mut marks: Vec<std::time::Instant> = Vec::with_capacity(256);
        let mut factored = 0usize;
        let mut log = |record: &crate::solver::ipm::IterationRecord| {
            marks.push(std::time::Instant::now());
            factored += record.factorizations;
        };
        let outcome =
            solve_task(task, &backend, Some(&mut log)).map_err(|source| BenchError::Solve {
                task: task.name.clone(),
                solver: backend.name(),
                source,
            })?;
        // Record 0 is the initial point, record 1 the end of the first iteration.
        if marks.len() >= 3 {
            let span = marks[marks.len() - 1]
                .duration_since(marks[1])
                .as_secs_f64();
            steady.push(span / (marks.len() - 2) as f64);
        }
        if run == 0 && !marks.is_empty() {
            factorizations = Some(factored);
        }
        if let Some(window) = window {
            watched = Some((window.peak_heap_bytes(), window.peak_rss_delta_bytes()));
        }
        seconds.push(outcome.solve_seconds);
        let summary = (outcome.result.status, outcome.result.iterations);
        match &first {
            None => {
                let cost = outcome.file.solver.cost.unwrap_or(f64::NAN);
                first = Some((summary, cost));
            }
            Some((expected, _)) => repeatable &= *expected == summary,
        }
    }
    let ((status, iterations), cost) = first.ok_or(BenchError::InvalidConfig {
        field: "repeat",
        reason: "must be at least 1".to_string(),
    })?;
    // The same solves by one solver built once (native only: IPOPT builds its problem on
    // every solve): the re-solve time, without transcription, analysis and allocation.
    let mut resolve_median_seconds = None;
    if resolves && matches!(backend, Backend::Native(..)) {
        let wrap = |source| BenchError::Solve {
            task: task.name.clone(),
            solver: backend.name(),
            source,
        };
        let mut solver = TaskSolver::new(task, &backend).map_err(wrap)?;
        let mut resolves = Vec::with_capacity(repeat);
        for _ in 0..repeat {
            let outcome = solver.solve(None, None).map_err(wrap)?;
            let summary = (outcome.result.status, outcome.result.iterations);
            repeatable &= summary == (status, iterations);
            resolves.push(outcome.solve_seconds);
        }
        resolve_median_seconds = (!resolves.is_empty()).then(|| median(&mut resolves));
    }
    let min_seconds = seconds.iter().copied().fold(f64::INFINITY, f64::min);
    let max_seconds = seconds.iter().copied().fold(0.0, f64::max);
    let median_seconds = median(&mut seconds);
    Ok((
        SolverTiming {
            solver: backend.name().to_string(),
            status: status.as_str().to_string(),
            iterations,
            cost,
            repeatable,
            runs: repeat,
            median_seconds,
            min_seconds,
            max_seconds,
            seconds_per_iteration: (iterations > 0).then(|| median_seconds / iterations as f64),
            steady_seconds_per_iteration: (!steady.is_empty()).then(|| median(&mut steady)),
            factorizations,
            resolve_median_seconds,
        },
        watched,
    ))
}

/// The native/IPOPT ratio of a row's timings, where both solvers are in it.
fn native_over_ipopt<'a>(timings: impl IntoIterator<Item = &'a SolverTiming>) -> Option<Ratio> {
    let (mut native, mut ipopt) = (None, None);
    for timing in timings {
        match timing.solver.as_str() {
            "native-ipm" => native = Some(timing),
            "ipopt" => ipopt = Some(timing),
            _ => {}
        }
    }
    Ratio::of(native?, ipopt?)
}
