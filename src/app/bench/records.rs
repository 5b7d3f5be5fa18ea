//! What a benchmark run found, as plain records (the JSON of `hopper bench --json`).

use serde::{Deserialize, Serialize};

/// The `format` tag of a [`BenchReport`].
pub const BENCH_FORMAT: &str = "hopper-bench/1";

/// Repeated solves of one task by one solver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolverTiming {
    /// Backend name (`native-ipm`, `ipopt`).
    pub solver: String,
    /// Status of the first solve (`converged`, `max_iterations`, `infeasible`,
    /// `numerical_failure`).
    pub status: String,
    /// Iterations of the first solve.
    pub iterations: usize,
    /// PROBLEM.md §4 cost of the first solve's trajectory.
    pub cost: f64,
    /// Whether every repetition ended with the first one's status and iteration count.
    pub repeatable: bool,
    /// Number of timed solves.
    pub runs: usize,
    /// Median wall time of a solve, s: from the built task to the final iterate (NLP
    /// construction, structure analysis and every iteration), as
    /// [`crate::app::pipeline::SolveOutcome::solve_seconds`].
    pub median_seconds: f64,
    /// Fastest solve, s.
    pub min_seconds: f64,
    /// Slowest solve, s.
    pub max_seconds: f64,
    /// `median_seconds / iterations`, s; `None` for a solve without iterations.
    pub seconds_per_iteration: Option<f64>,
    /// Steady-state time per iteration, s: the median over the timed solves of the wall
    /// time from the end of the first iteration to the end of the last, over the
    /// iterations in between (no set-up, no initialization, no first iteration). Native
    /// solver only (IPOPT reports no per-iteration times through this seam); `None` with
    /// fewer than two iterations.
    #[serde(default)]
    pub steady_seconds_per_iteration: Option<f64>,
    /// KKT factorizations of the first solve, the inertia correction's retries included
    /// (native solver only).
    #[serde(default)]
    pub factorizations: Option<usize>,
    /// Median wall time of a re-solve, s: the same solve by one
    /// [`TaskSolver`](crate::app::pipeline::TaskSolver) built once (the task transcribed,
    /// the KKT structure analysed and the memory allocated before the first timed solve),
    /// what a multi-start or a warm-started re-solve pays per solve. Native solver only.
    #[serde(default)]
    pub resolve_median_seconds: Option<f64>,
}

/// Native over IPOPT, from solves of the same run (below 1: the native solver is faster).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ratio {
    /// Median solve time, native / IPOPT.
    pub time: f64,
    /// Median time per iteration, native / IPOPT; `None` if either took no iteration.
    pub time_per_iteration: Option<f64>,
}

impl Ratio {
    /// The ratio of two timings (`None` if the denominator's time is not positive).
    pub fn of(native: &SolverTiming, ipopt: &SolverTiming) -> Option<Self> {
        (ipopt.median_seconds > 0.0).then(|| Self {
            time: native.median_seconds / ipopt.median_seconds,
            time_per_iteration: native
                .seconds_per_iteration
                .zip(ipopt.seconds_per_iteration)
                .map(|(a, b)| a / b),
        })
    }
}

/// One row of the timing table: a task and every solver on it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskBench {
    /// Task name.
    pub task: String,
    /// Number of knots N.
    pub knots: usize,
    /// Actuation model (`seed` or `knee`, PROBLEM.md §6).
    pub actuation: String,
    /// The task's options of PROBLEM.md §6, under their solution-file names.
    pub options: crate::ocp::TaskOptions,
    /// One entry per solver, in the configured order.
    pub solvers: Vec<SolverTiming>,
    /// Native / IPOPT, where both ran.
    pub native_over_ipopt: Option<Ratio>,
}

/// One solver on one stretched hop: timing and memory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalingRun {
    /// Timing over the repetitions.
    #[serde(flatten)]
    pub timing: SolverTiming,
    /// Peak Rust-heap growth during the first solve, bytes (C allocations of IPOPT and
    /// MUMPS are not included); `None` without a heap probe.
    pub peak_heap_bytes: Option<u64>,
    /// Peak resident-set (`VmHWM`) growth of the process during the first solve, bytes;
    /// `None` where it cannot be measured.
    pub peak_rss_delta_bytes: Option<u64>,
}

/// One size of the scaling study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalingRow {
    /// Stretch factor.
    pub factor: usize,
    /// Number of knots, 75 · factor.
    pub knots: usize,
    /// Time step, s.
    pub h: f64,
    /// NLP variables.
    pub variables: usize,
    /// NLP constraints.
    pub constraints: usize,
    /// One entry per solver.
    pub solvers: Vec<ScalingRun>,
    /// Native / IPOPT, where both ran.
    pub native_over_ipopt: Option<Ratio>,
}

/// The scaling study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalingReport {
    /// The task that is stretched (`vertical-hop`).
    pub base_task: String,
    /// Timed solves per size and solver.
    pub repeat: usize,
    /// One row per factor, in the configured order.
    pub rows: Vec<ScalingRow>,
}

/// A whole benchmark run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchReport {
    /// Always [`BENCH_FORMAT`].
    pub format: String,
    /// Whether the library was built without optimizations (timings then mean little).
    pub debug_build: bool,
    /// Hardware threads available to the process.
    pub available_parallelism: usize,
    /// The solvers, in table order.
    pub solvers: Vec<String>,
    /// Timed solves per task and solver.
    pub repeat: usize,
    /// Iteration limit of every solve; `None`: each solver's default (3000).
    pub max_iter: Option<usize>,
    /// The native solver's KKT solver (`auto`: by the transcription and the inequalities).
    pub linear_solver: String,
    /// The timing table, one entry per task.
    pub tasks: Vec<TaskBench>,
    /// The scaling study, `None` if it was not run.
    pub scaling: Option<ScalingReport>,
}

/// The median of `values` (the mean of the middle two for an even count); 0 for none.
pub(super) fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => 0.0,
        _ if n % 2 == 1 => values[n / 2],
        _ => 0.5 * (values[n / 2 - 1] + values[n / 2]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median(&mut [7.0]), 7.0);
        assert_eq!(median(&mut []), 0.0);
    }
}
