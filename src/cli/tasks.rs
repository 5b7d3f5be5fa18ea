//! `hopper tasks`.

use std::process::ExitCode;

use hopper::ocp::tasks::{BUILTIN_TASKS, PHYSICAL_TASKS, builtin, describe};

/// Prints every built-in task with its scheme and one-line description: the paper's five,
/// then the four physical ones.
pub fn run() -> anyhow::Result<ExitCode> {
    for name in BUILTIN_TASKS.into_iter().chain(PHYSICAL_TASKS) {
        let scheme = builtin(name).map_or("", |t| t.scheme.name());
        println!(
            "{name:<22} {scheme:<16} {}",
            describe(name).unwrap_or_default()
        );
    }
    Ok(ExitCode::SUCCESS)
}
