//! `hopper verify`.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use hopper::app::verify::{VerifyTolerances, verify};
use hopper::io::SolutionFile;

/// Re-evaluate a solution file independently of the solver that wrote it.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// The solution file (hopper-solution/1 JSON).
    pub file: PathBuf,
    /// Largest accepted residual of any condition (dynamics in the form
    /// x_k + h f(x_{k+1}, u_k, λ_k) − x_{k+1}, or the Hermite–Simpson defects; contact,
    /// initial state, goal, options).
    #[arg(long, default_value_t = VerifyTolerances::default().residual)]
    pub residual_tol: f64,
    /// Largest accepted relative difference of the claimed and the recomputed cost.
    #[arg(long, default_value_t = VerifyTolerances::default().cost_relative)]
    pub cost_tol: f64,
    /// Largest accepted state deviation of the simulator's replay of the file's controls.
    #[arg(long, default_value_t = VerifyTolerances::default().replay)]
    pub replay_tol: f64,
}

/// Prints every check; exit status 0 only when all pass, 1 otherwise.
pub fn run(args: &VerifyArgs) -> anyhow::Result<ExitCode> {
    let file = SolutionFile::read(&args.file)?;
    let tolerances = VerifyTolerances {
        residual: args.residual_tol,
        cost_relative: args.cost_tol,
        replay: args.replay_tol,
    };
    let report = verify(&file, tolerances)?;
    println!(
        "{} ({} knots, solver {} / {})",
        file.task,
        file.num_knots(),
        file.solver.name,
        file.solver.status
    );
    for (name, value, tol, ok) in report.checks() {
        let verdict = if ok { "ok" } else { "FAIL" };
        println!("  {name:<18} {value:>10.3e}  (tol {tol:.0e})  {verdict}");
    }
    match &report.replay_deviation {
        Some(Err(e)) => println!("  replay failed: {e}"),
        None => println!(
            "  simulator replay   not applicable ({} is not implicit Euler; `hopper replay` checks it)",
            file.params.scheme.name()
        ),
        Some(Ok(_)) => {}
    }
    println!(
        "  cost recomputed {:.10} vs claimed {}",
        report.cost,
        report
            .claimed_cost
            .map_or("none".to_string(), |c| format!("{c:.10}"))
    );
    if report.passed() {
        println!("verified");
        Ok(ExitCode::SUCCESS)
    } else {
        println!("NOT verified");
        Ok(ExitCode::from(1))
    }
}
