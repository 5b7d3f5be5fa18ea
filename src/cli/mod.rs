//! Command-line interface (clap derive). Each subcommand lives in its own file.

mod animate;
mod bench;
mod physics;
mod plot;
mod replay;
mod report;
mod simulate;
mod solve;
mod sweep;
mod task;
mod tasks;
mod verify;

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand};

/// Plans hops and flips for a planar two-link robot leg by trajectory optimization.
///
/// The model, simulator and optimization problem are those of the project's PROBLEM.md:
/// a two-link leg (1 kg, 1 m links), implicit Euler at 100 Hz, the foot pinned in stance and
/// free in flight. Results are written as JSON solution files (format hopper-solution/1).
#[derive(Debug, Parser)]
#[command(name = "hopper", version, about, long_about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the built-in tasks.
    Tasks,
    /// Task files (PROBLEM.md §8): print a built-in task as one, check one.
    ///
    /// A task file (TOML, format hopper-task/1) defines a task that is not built in: the
    /// leg's parameters and time step, the actuation and scheme, a schedule of any number
    /// of stance and flight phases (each flight with its apex, distance and rotation),
    /// x_init, weights, the physical options, and whether there is a goal. `hopper solve`,
    /// `simulate` and `report --tasks` take a task file wherever they take a task name.
    Task(task::TaskArgs),
    /// Solve a task (or `all`) by trajectory optimization and write its solution file.
    Solve(solve::SolveArgs),
    /// Simulate a task with zero controls, or replay the controls of a solution file.
    Simulate(simulate::SimulateArgs),
    /// Re-check a solution file: residuals, cost and the simulator replay of its controls.
    Verify(verify::VerifyArgs),
    /// Replay a plan's controls through the continuous hybrid leg and say whether it holds.
    ///
    /// From the plan's x_init, each control held over its step: the foot pinned in stance
    /// (Baumgarte-stabilized), free in flight, a plastic impact at each landing knot,
    /// integrated by RK4 (PROBLEM.md §9). Prints the largest deviations of the link angles
    /// and of link 1's centre from the plan (over all knots and at each landing), the foot's
    /// height at each touch-down, the smallest λy and the friction-cone margin of the
    /// replay's stance, and the spread of angular momentum over each flight; then
    /// `confirmed` (angles within 0.05 rad, centre within 1 cm at every knot and, with
    /// unilateral or friction, the contact force within 1 N of what they allow) or
    /// `not confirmed`. Writes replay.json and replay.svg/.png next to the file (or into
    /// --out DIR). Exit status 0 if confirmed, 1 if not, 2 on an error.
    Replay(replay::ReplayArgs),
    /// Solve a task over a grid of parameter values, in parallel, and tabulate the results.
    ///
    /// `hopper sweep FILE.toml --set apex=0.1:0.5:9 --set friction=0.3,0.5,0.8`: the grid
    /// of every `--set` axis, solved in parallel waves with each point warm-started from a
    /// solved neighbour; writes DIR/NAME-sweep/ with sweep.csv, sweep.jsonl (a row per
    /// point), sweep.svg/.png and every point's solution. Exit status 1 if a point did not
    /// converge (all is written all the same), 2 on an error.
    Sweep(sweep::SweepArgs),
    /// Measure the solvers: solve times on the tasks, and scaling with the number of knots.
    Bench(bench::BenchArgs),
    /// Draw the figures of a solution file (time series; solver vs simulator replay).
    ///
    /// Writes trajectory.svg/.png (positions, angles, contact force and torques over time,
    /// stance shaded, reference dashed) and, unless the file is itself a simulation,
    /// solver_vs_simulator.svg/.png (the simulator's replay of its controls over it).
    Plot(plot::PlotArgs),
    /// Animate a solution file: an animated GIF and an interactive HTML player.
    ///
    /// Writes animation.gif (the leg to scale, the contact force as an arrow, looping) and
    /// animation.html (a self-contained player: play/pause, time slider, speed, the figure
    /// with a time cursor; `?t=SECONDS` in the URL shows that instant).
    Animate(animate::AnimateArgs),
    /// Solve the five paper tasks and the four physical ones, replay them, write an HTML
    /// report.
    ///
    /// Every plan is replayed through the continuous hybrid leg (PROBLEM.md §9: confirmed or
    /// not confirmed), the implicit-Euler plans also through the simulator; each physical
    /// task is shown beside the paper task of the same motion. Writes DIR/index.html and,
    /// per task, DIR/TASK/ with solution.json, replay.json, simulation.json (implicit Euler
    /// only), the figures and the animations; prints where the report is. Exit status 1 if
    /// a task did not converge (the report is written all the same), 2 on an error.
    Report(report::ReportArgs),
}

/// The task `spec` names (a built-in name or a `.toml` task file), stretched by `stretch`
/// (1: as it is) and with the physical-leg flags applied.
pub fn task_from(
    spec: &str,
    stretch: usize,
    physics: &physics::PhysicsArgs,
) -> anyhow::Result<hopper::ocp::Task> {
    let mut def = hopper::ocp::task_file::resolve(spec)?;
    if stretch > 1 {
        if !def.has_flight() {
            anyhow::bail!(
                "cannot stretch `{spec}`: --stretch applies to tasks with a flight phase (the hops and flips)"
            );
        }
        def = def.stretched_named(stretch);
    }
    let mut task = def.task().with_context(|| format!("task `{spec}`"))?;
    physics.apply(&mut task)?;
    Ok(task)
}

/// Where results go by default.
pub fn default_out() -> PathBuf {
    PathBuf::from("out")
}

/// Parses the command line, runs it and maps the outcome to an exit status.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Tasks => tasks::run(),
        Command::Task(args) => task::run(&args),
        Command::Solve(args) => solve::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Verify(args) => verify::run(&args),
        Command::Replay(args) => replay::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Plot(args) => plot::run(&args),
        Command::Animate(args) => animate::run(&args),
        Command::Report(args) => report::run(&args),
    };
    match outcome {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {}", one_line(&err));
            ExitCode::from(2)
        }
    }
}

/// The error and its causes as one line, each cause once: a library error whose message
/// already quotes its source is not followed by that source again.
fn one_line(err: &anyhow::Error) -> String {
    let mut line = err.to_string();
    for cause in err.chain().skip(1) {
        let text = cause.to_string();
        if !line.contains(&text) {
            line.push_str(": ");
            line.push_str(&text);
        }
    }
    line
}
