//! `hopper report`.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Parser};
use hopper::app::html_report::{TaskSummary, solve_and_report};
use hopper::app::pipeline::Backend;
use hopper::ocp::Task;
use hopper::ocp::tasks::{BUILTIN_TASKS, PHYSICAL_TASKS};

use super::solve::{SolveArgs, SolverChoice};

/// Solve the five tasks of the paper and the four physical ones, replay each plan through the
/// continuous hybrid leg (PROBLEM.md §9; the implicit-Euler plans also through the
/// simulator), and write an HTML report (DIR/index.html) with animations, figures and
/// solution files, each physical task beside the paper task of the same motion. Exit status
/// 1 if a task did not converge (the report is written all the same).
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Output directory of the report.
    #[arg(long, value_name = "DIR", default_value_os_t = default_report_dir())]
    pub out: PathBuf,
    /// NLP solver, with the default options of `hopper solve`.
    #[arg(long, value_enum, default_value_t = SolverChoice::Native)]
    pub solver: SolverChoice,
    /// Physical-leg options (PROBLEM.md §6), added to every task (the physical tasks keep
    /// their own and gain these).
    #[command(flatten)]
    pub physics: super::physics::PhysicsArgs,
    /// Iteration limit of each solve.
    #[arg(long, value_name = "N", default_value_t = 3000)]
    pub max_iter: usize,
    /// Tasks to report, comma-separated: built-in names and task files (`.toml`) [default:
    /// the five paper tasks and the four physical ones].
    #[arg(long, value_name = "TASKS", value_delimiter = ',')]
    pub tasks: Vec<String>,
}

/// `out/report`: under the directory where `hopper solve` writes by default.
pub fn default_report_dir() -> PathBuf {
    super::default_out().join("report")
}

impl ReportArgs {
    fn tasks(&self) -> anyhow::Result<Vec<Task>> {
        let specs: Vec<&str> = if self.tasks.is_empty() {
            BUILTIN_TASKS
                .iter()
                .chain(&PHYSICAL_TASKS)
                .copied()
                .collect()
        } else {
            self.tasks.iter().map(String::as_str).collect()
        };
        let tasks: Vec<Task> = specs
            .into_iter()
            .map(|spec| super::task_from(spec, 1, &self.physics))
            .collect::<anyhow::Result<_>>()?;
        let mut seen = std::collections::BTreeSet::new();
        if let Some(t) = tasks.iter().find(|t| !seen.insert(t.name.as_str())) {
            anyhow::bail!(
                "--tasks: two tasks are named `{}` (each writes DIR/NAME/); rename one",
                t.name
            );
        }
        Ok(tasks)
    }

    /// The command line that reproduces this report.
    fn command_line(&self) -> String {
        let mut cmd = format!("hopper report --out {}", self.out.display());
        if self.solver == SolverChoice::Ipopt {
            cmd.push_str(" --solver ipopt");
        }
        if !self.tasks.is_empty() {
            cmd.push_str(&format!(" --tasks {}", self.tasks.join(",")));
        }
        cmd.push_str(&self.physics.command_line());
        if self.max_iter != 3000 {
            cmd.push_str(&format!(" --max-iter {}", self.max_iter));
        }
        cmd
    }
}

/// The backend of `hopper solve all --quiet --solver SOLVER --max-iter N`: the report
/// solves with exactly the solve command's default options (tolerances included).
fn backend(choice: SolverChoice, max_iter: usize) -> anyhow::Result<Backend> {
    #[derive(Parser)]
    struct Solve {
        #[command(flatten)]
        args: SolveArgs,
    }
    let solver = match choice {
        SolverChoice::Native => "native",
        SolverChoice::Ipopt => "ipopt",
    };
    let max_iter = max_iter.to_string();
    let argv = [
        "hopper solve",
        "all",
        "--quiet",
        "--solver",
        solver,
        "--max-iter",
        &max_iter,
    ];
    let solve = Solve::try_parse_from(argv).context("the solve command's options")?;
    solve.args.backend()
}

fn print_summary(s: &TaskSummary) {
    let continuous = match &s.continuous {
        Ok(c) => format!(
            "continuous replay {} (|Δθ| {:.2e} rad, centre {:.2e} m)",
            if c.confirmed {
                "confirmed"
            } else {
                "not confirmed"
            },
            c.deviation.theta1.max(c.deviation.theta2),
            c.deviation.center
        ),
        Err(e) => format!("continuous replay failed: {e}"),
    };
    let simulator = match &s.replay_deviation {
        Some(Ok(d)) => format!("simulator replay deviation {d:.2e}"),
        Some(Err(e)) => format!("simulator replay failed: {e}"),
        None => "no simulator replay (hermite-simpson)".to_string(),
    };
    println!(
        "{:<21} status {:<17} iterations {:>4}  cost {:>14.6}  max constraint {:.2e}  max dual {:.2e}  {continuous}  {simulator}",
        s.task,
        s.solve.status.as_str(),
        s.solve.iterations,
        s.solve.cost,
        s.solve.max_constraint_violation,
        s.solve.dual_infeasibility,
    );
}

/// Solves, replays, writes the report, prints where it is; exit status 0 only when every
/// task converged.
pub fn run(args: &ReportArgs) -> anyhow::Result<ExitCode> {
    let backend = backend(args.solver, args.max_iter)?;
    let tasks = args.tasks()?;
    let note = format!(
        "Produced by `{}` (hopper {}, solver {}).",
        args.command_line(),
        env!("CARGO_PKG_VERSION"),
        backend.name()
    );
    let outcome = solve_and_report(&tasks, &backend, &args.out, &note, print_summary)
        .with_context(|| format!("writing the report into {}", args.out.display()))?;
    let shown = std::path::absolute(&outcome.index).unwrap_or_else(|_| outcome.index.clone());
    println!("report: {}", outcome.index.display());
    println!("open file://{}", shown.display());
    if outcome.all_converged() {
        Ok(ExitCode::SUCCESS)
    } else {
        let failed: Vec<&str> = outcome
            .tasks
            .iter()
            .filter(|t| !t.converged())
            .map(|t| t.task.as_str())
            .collect();
        eprintln!("not converged: {}", failed.join(", "));
        Ok(ExitCode::from(1))
    }
}
