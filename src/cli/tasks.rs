//! `hopper tasks`.

use std::process::ExitCode;

use hopper::ocp::tasks::{BUILTIN_TASKS, describe};

/// Prints every built-in task with its one-line description.
pub fn run() -> anyhow::Result<ExitCode> {
    for name in BUILTIN_TASKS {
        println!("{name:<14} {}", describe(name).unwrap_or_default());
    }
    Ok(ExitCode::SUCCESS)
}
