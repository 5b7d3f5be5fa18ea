//! The text tables of `hopper bench`.

use std::fmt::Write;

use super::records::{BenchReport, Ratio, ScalingReport, SolverTiming, TaskBench};

const MIB: f64 = 1024.0 * 1024.0;

fn ms(seconds: f64) -> String {
    format!("{:.3}", seconds * 1e3)
}

fn ms_per_iteration(timing: &SolverTiming) -> String {
    timing
        .seconds_per_iteration
        .map_or_else(|| "-".to_string(), ms)
}

fn steady_ms(timing: &SolverTiming) -> String {
    timing
        .steady_seconds_per_iteration
        .map_or_else(|| "-".to_string(), ms)
}

fn resolve_ms(timing: &SolverTiming) -> String {
    timing
        .resolve_median_seconds
        .map_or_else(|| "-".to_string(), ms)
}

fn factorizations(timing: &SolverTiming) -> String {
    timing
        .factorizations
        .map_or_else(|| "-".to_string(), |f| f.to_string())
}

fn mib(bytes: Option<u64>) -> String {
    bytes.map_or_else(|| "-".to_string(), |b| format!("{:.2}", b as f64 / MIB))
}

fn ratio_cells(ratio: &Ratio) -> (String, String) {
    (
        format!("{:.3}", ratio.time),
        ratio
            .time_per_iteration
            .map_or_else(|| "-".to_string(), |r| format!("{r:.3}")),
    )
}

/// A mark after the iteration count of a solve whose repetitions disagreed.
fn iterations(timing: &SolverTiming) -> String {
    if timing.repeatable {
        timing.iterations.to_string()
    } else {
        format!("{}!", timing.iterations)
    }
}

/// The task's actuation (where not the paper's) and options, as a short suffix
/// (`+knee+fc+uni+μ0.8+τ50,50+knee[lo,hi]`).
fn options_suffix(task: &TaskBench) -> String {
    let o = &task.options;
    let mut out = String::new();
    if task.actuation != "seed" {
        out.push_str(&format!("+{}", task.actuation));
    }
    if o.foot_clearance {
        out.push_str("+fc");
    }
    if o.unilateral {
        out.push_str("+uni");
    }
    if let Some(mu) = o.friction {
        out.push_str(&format!("+μ{mu}"));
    }
    if let Some([t1, t2]) = o.torque_limit {
        out.push_str(&format!("+τ{t1},{t2}"));
    }
    if let Some([lo, hi]) = o.knee_range {
        out.push_str(&format!("+knee[{lo},{hi}]"));
    }
    if out.is_empty() {
        out
    } else {
        format!(" {out}")
    }
}

/// The timing table: per task and solver the status, iterations, KKT factorizations, median
/// solve time, median re-solve time (one solver built once, native only), time per
/// iteration (whole solve / iterations, and the steady state without set-up and first
/// iteration) and cost, and the native/IPOPT ratios.
pub fn task_table(report: &BenchReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Solve time: median of {} solves per task and solver, from the built task to the final iterate; \
         re-solve: as many solves by one solver built once (transcription, KKT analysis and memory before the first)",
        report.repeat
    );
    let _ = writeln!(
        out,
        "{:<22} {:<13} {:<17} {:>5} {:>5} {:>11} {:>11} {:>9} {:>9} {:>15}",
        "task",
        "solver",
        "status",
        "iter",
        "fac",
        "median ms",
        "re-solve ms",
        "ms/iter",
        "steady ms",
        "cost"
    );
    for task in &report.tasks {
        let name = format!("{}{}", task.task, options_suffix(task));
        for (i, timing) in task.solvers.iter().enumerate() {
            let _ = writeln!(
                out,
                "{:<22} {:<13} {:<17} {:>5} {:>5} {:>11} {:>11} {:>9} {:>9} {:>15.6}",
                if i == 0 { name.as_str() } else { "" },
                timing.solver,
                timing.status,
                iterations(timing),
                factorizations(timing),
                ms(timing.median_seconds),
                resolve_ms(timing),
                ms_per_iteration(timing),
                steady_ms(timing),
                timing.cost
            );
        }
        if let Some(ratio) = &task.native_over_ipopt {
            let (time, per_iteration) = ratio_cells(ratio);
            let _ = writeln!(
                out,
                "{:<22} {:<13} {:<17} {:>5} {:>5} {:>11} {:>11} {:>9}",
                "", "native/ipopt", "", "", "", time, "", per_iteration
            );
        }
    }
    if report
        .tasks
        .iter()
        .flat_map(|t| &t.solvers)
        .any(|t| !t.repeatable)
    {
        let _ = writeln!(
            out,
            "! the repetitions of this solve did not all end with the same status and iterations"
        );
    }
    out
}

/// The scaling table: per size and solver the iterations, time per iteration and memory.
pub fn scaling_table(scaling: &ScalingReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Scaling: {} stretched (h = 0.01 s / factor, same motion); median of {} solves, memory of the first",
        scaling.base_task, scaling.repeat
    );
    let _ = writeln!(
        out,
        "{:>6} {:>9} {:<13} {:<17} {:>5} {:>11} {:>9} {:>14} {:>15}",
        "knots",
        "variables",
        "solver",
        "status",
        "iter",
        "median ms",
        "ms/iter",
        "peak heap MiB",
        "peak RSS Δ MiB"
    );
    let mut c_allocations = false;
    for row in &scaling.rows {
        for (i, run) in row.solvers.iter().enumerate() {
            let (knots, variables) = if i == 0 {
                (row.knots.to_string(), row.variables.to_string())
            } else {
                (String::new(), String::new())
            };
            let rust_only = run.timing.solver == "ipopt" && run.peak_heap_bytes.is_some();
            c_allocations |= rust_only;
            let heap = format!(
                "{}{}",
                mib(run.peak_heap_bytes),
                if rust_only { "*" } else { "" }
            );
            let _ = writeln!(
                out,
                "{:>6} {:>9} {:<13} {:<17} {:>5} {:>11} {:>9} {:>14} {:>15}",
                knots,
                variables,
                run.timing.solver,
                run.timing.status,
                iterations(&run.timing),
                ms(run.timing.median_seconds),
                ms_per_iteration(&run.timing),
                heap,
                mib(run.peak_rss_delta_bytes)
            );
        }
        if let Some(ratio) = &row.native_over_ipopt {
            let (time, per_iteration) = ratio_cells(ratio);
            let _ = writeln!(
                out,
                "{:>6} {:>9} {:<13} {:<17} {:>5} {:>11} {:>9}",
                "", "", "native/ipopt", "", "", time, per_iteration
            );
        }
    }
    let _ = writeln!(
        out,
        "peak heap: growth of the Rust heap during the solve (counting global allocator of the binary)"
    );
    if c_allocations {
        let _ = writeln!(
            out,
            "* Rust allocations only: IPOPT and MUMPS allocate in C, which only the RSS column sees"
        );
    }
    let _ = writeln!(
        out,
        "peak RSS Δ: growth of the process's peak resident set (VmHWM, reset after malloc_trim before the solve),\n  all allocations, a lower bound (memory the allocator still holds is reused unseen)"
    );
    out
}

impl std::fmt::Display for BenchReport {
    /// Both tables, with a warning for an unoptimized build.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.debug_build {
            writeln!(
                f,
                "warning: unoptimized (debug) build; timings are not representative"
            )?;
        }
        writeln!(
            f,
            "{} hardware threads available; solvers: {}; native linear solver: {}; native curvature test: α_n = {} × the objective's weakest curvature, on problems without inequalities",
            self.available_parallelism,
            self.solvers.join(", "),
            self.linear_solver,
            crate::app::pipeline::default_native_options().neg_curv_test_relative
        )?;
        if !self.tasks.is_empty() {
            writeln!(f)?;
            f.write_str(&task_table(self))?;
        }
        if let Some(scaling) = &self.scaling {
            writeln!(f)?;
            f.write_str(&scaling_table(scaling))?;
        }
        Ok(())
    }
}
