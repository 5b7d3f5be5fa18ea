//! `hopper bench`.

mod counting_allocator;

use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, ValueEnum};
use hopper::app::bench::{BenchConfig, BenchReport, HeapProbe, ScalingConfig, Solver};
use hopper::ocp::Task;
use hopper::ocp::tasks::{BUILTIN_TASKS, builtin};

/// A solver to measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SolverChoice {
    /// The native interior-point method.
    Native,
    /// The system IPOPT library (only in a build with `--features ipopt`).
    Ipopt,
}

/// What `hopper bench --help` says besides the options.
const LONG_HELP: &str = "\
Timing table: each task solved --repeat times by each solver (IPOPT only in a build with \
--features ipopt), with default options: the median wall time from the built task to the final \
iterate, the time per iteration, and the native/IPOPT ratios, measured in the same run.

Scaling table: the vertical hop at 75*factor knots with h = 0.01 s / factor (the same motion), \
--scaling-repeat solves per size and solver; memory of the first: the peak growth of the Rust \
heap during the solve (IPOPT's and MUMPS's C allocations are not in it) and the peak growth of \
the process's resident set (VmHWM, reset before the solve; Linux only), which sees them.

Progress goes to stderr, the tables or the JSON to stdout. Exit status 1 if any solve did not \
converge. The numbers are wall times: use a release build on an otherwise idle machine.";

/// The arguments of `hopper bench`.
#[derive(Debug, Args)]
#[command(after_long_help = LONG_HELP)]
pub struct BenchArgs {
    /// Tasks of the timing table, comma-separated (see `hopper tasks`), `all`, or `none`.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "all",
        value_name = "TASKS"
    )]
    pub tasks: Vec<String>,
    /// Solvers, comma-separated [default: every solver of this build].
    #[arg(long, value_enum, value_delimiter = ',', value_name = "SOLVERS")]
    pub solvers: Vec<SolverChoice>,
    /// Timed solves per task and solver in the timing table (their median is shown).
    #[arg(long, default_value_t = 20, value_name = "N")]
    pub repeat: usize,
    /// Run the scaling study (the default).
    #[arg(long, overrides_with = "no_scaling")]
    pub scaling: bool,
    /// Skip the scaling study.
    #[arg(long, overrides_with = "scaling")]
    pub no_scaling: bool,
    /// Stretch factors of the scaling study, comma-separated (75·factor knots each).
    #[arg(long, value_delimiter = ',', default_values_t = [1, 4, 16, 64], value_name = "FACTORS")]
    pub scaling_factors: Vec<usize>,
    /// Timed solves per size and solver in the scaling study.
    #[arg(long, default_value_t = 3, value_name = "N")]
    pub scaling_repeat: usize,
    /// Iteration limit of every solve [default: each solver's own, 3000].
    #[arg(long, value_name = "N")]
    pub max_iter: Option<usize>,
    /// The native solver's KKT linear solver [default: by the transcription, as `hopper
    /// solve`].
    #[arg(long, value_enum, value_name = "SOLVER")]
    pub linear_solver: Option<super::solve::LinearSolverChoice>,
    /// Physical-leg options (PROBLEM.md §6) of the timing-table tasks.
    #[command(flatten)]
    pub physics: super::physics::PhysicsArgs,
    /// Print the report as JSON (format hopper-bench/1, documented in `hopper::bench`)
    /// instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// No progress lines on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

impl BenchArgs {
    fn tasks(&self) -> anyhow::Result<Vec<Task>> {
        let mut names = Vec::new();
        for name in &self.tasks {
            match name.as_str() {
                "all" => names.extend(BUILTIN_TASKS),
                "none" => {}
                other => names.push(other),
            }
        }
        names
            .into_iter()
            .map(|name| {
                let mut task = builtin(name).with_context(|| {
                    format!("unknown task `{name}`; `hopper tasks` lists them (or `all`, `none`)")
                })?;
                self.physics.apply(&mut task)?;
                Ok(task)
            })
            .collect()
    }

    fn solvers(&self) -> anyhow::Result<Vec<Solver>> {
        if self.solvers.is_empty() {
            return Ok(Solver::available());
        }
        let mut solvers = Vec::with_capacity(self.solvers.len());
        for choice in &self.solvers {
            let solver = match choice {
                SolverChoice::Native => Solver::Native,
                SolverChoice::Ipopt => ipopt()?,
            };
            if !solvers.contains(&solver) {
                solvers.push(solver);
            }
        }
        Ok(solvers)
    }

    /// The configuration the arguments describe.
    pub fn config(&self) -> anyhow::Result<BenchConfig> {
        let config = BenchConfig {
            tasks: self.tasks()?,
            solvers: self.solvers()?,
            repeat: self.repeat,
            scaling: (!self.no_scaling).then(|| ScalingConfig {
                factors: self.scaling_factors.clone(),
                repeat: self.scaling_repeat,
            }),
            max_iter: self.max_iter,
            linear_solver: self.linear_solver.map(Into::into).unwrap_or_default(),
        };
        config.validate()?;
        Ok(config)
    }
}

#[cfg(feature = "ipopt")]
fn ipopt() -> anyhow::Result<Solver> {
    Ok(Solver::Ipopt)
}

#[cfg(not(feature = "ipopt"))]
fn ipopt() -> anyhow::Result<Solver> {
    anyhow::bail!(
        "this hopper was built without IPOPT; rebuild with `--features ipopt` (needs Debian's coinor-libipopt-dev)"
    )
}

/// Runs the benchmark and prints the tables or the JSON.
pub fn run(args: &BenchArgs) -> anyhow::Result<ExitCode> {
    let config = args.config()?;
    let heap: &dyn HeapProbe = &counting_allocator::ALLOCATOR;
    let quiet = args.quiet;
    let report = hopper::app::bench::run(&config, Some(heap), &mut |line| {
        if !quiet {
            eprintln!("bench: {line}");
        }
    })?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{report}");
    }
    let failed = failed_solves(&report);
    if failed.is_empty() {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!("not converged: {}", failed.join(", "));
        Ok(ExitCode::from(1))
    }
}

/// `task (solver): status` of every solve that did not converge.
fn failed_solves(report: &BenchReport) -> Vec<String> {
    let tasks = report
        .tasks
        .iter()
        .flat_map(|t| t.solvers.iter().map(move |s| (t.task.clone(), s)));
    let scaling = report.scaling.iter().flat_map(|s| {
        s.rows.iter().flat_map(move |row| {
            row.solvers
                .iter()
                .map(move |r| (format!("{} ×{}", s.base_task, row.factor), &r.timing))
        })
    });
    tasks
        .chain(scaling)
        .filter(|(_, timing)| timing.status != "converged")
        .map(|(task, timing)| format!("{task} ({}): {}", timing.solver, timing.status))
        .collect()
}
