//! `hopper task`: the built-in tasks as task files, and checking a task file.

use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Subcommand};
use hopper::model::Mode;
use hopper::ocp::task_file::{self, resolve};

/// Task files (PROBLEM.md §8): list the built-in tasks, print one as a task file, check one.
#[derive(Debug, Args)]
pub struct TaskArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: TaskCommand,
}

/// The `task` subcommands.
#[derive(Debug, Subcommand)]
pub enum TaskCommand {
    /// List the built-in tasks (as `hopper tasks` does).
    List,
    /// Print a built-in task (or a task file, normalized) as a complete task file, every
    /// field written out: `hopper task show back-flip > my-flip.toml` starts a new task.
    Show {
        /// Built-in task name (see `hopper task list`) or a task file (`.toml`).
        task: String,
    },
    /// Check a task file (or a built-in task) and print what it defines: the schedule
    /// with its knot ranges, the scheme, the actuation and the options. Exit status 2 and
    /// one message naming the line, column and field if it is invalid.
    Check {
        /// Task file (`.toml`) or built-in task name.
        task: String,
    },
}

/// Runs a `task` subcommand.
pub fn run(args: &TaskArgs) -> anyhow::Result<ExitCode> {
    match &args.command {
        TaskCommand::List => super::tasks::run(),
        TaskCommand::Show { task } => {
            let def = resolve(task)?;
            print!("{}", task_file::to_toml(&def));
            Ok(ExitCode::SUCCESS)
        }
        TaskCommand::Check { task } => {
            let def = resolve(task)?;
            let built = def
                .task()
                .with_context(|| format!("{task}: the task cannot be built"))?;
            println!("{}: a valid task `{}`", task, def.name);
            if !def.description.is_empty() {
                println!("  {}", def.description);
            }
            println!(
                "  {} knots, h = {} s ({:.3} s), {}, {} actuation",
                built.num_knots(),
                def.params.h,
                built.num_steps() as f64 * def.params.h,
                def.scheme.name(),
                def.actuation.name()
            );
            let mut first = 0;
            for (i, p) in def.phases.iter().enumerate() {
                let last = first + p.knots - 1;
                let motion = if p.mode == Mode::Flight {
                    format!(
                        ", apex {} m, distance {} m, rotation {} rad",
                        p.apex, p.distance, p.rotation
                    )
                } else {
                    String::new()
                };
                println!(
                    "  phase {i}: {} knots {first}-{last} ({}){motion}",
                    p.mode.as_str(),
                    p.knots
                );
                first = last + 1;
            }
            match &built.goal {
                Some(g) => println!(
                    "  goal at knot {} on components {:?}",
                    built.num_knots() - 1,
                    g.components
                ),
                None => println!("  no goal"),
            }
            println!("  options {}", serde_json::to_string(&def.options)?);
            Ok(ExitCode::SUCCESS)
        }
    }
}
