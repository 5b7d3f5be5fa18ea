//! `hopper replay`.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use hopper::io::SolutionFile;
use hopper::plot::compare::write_plan_vs_replay;
use hopper::replay::replay_file;
use hopper::sim::ContinuousOptions;

use crate::cli::plot::dir_of;

/// Replay a plan's controls through the continuous hybrid leg (PROBLEM.md §9).
#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// The plan: a solution file (hopper-solution/1 JSON), e.g. out/back-flip/solution.json.
    pub file: PathBuf,
    /// Output directory (default: the file's directory). Writes replay.json (the replayed
    /// trajectory as a solution file) and replay.svg/.png (plan and replay overlaid);
    /// existing files of those names are replaced.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// RK4 substeps per time step h.
    #[arg(long, default_value_t = ContinuousOptions::default().substeps)]
    pub substeps: usize,
    /// Baumgarte rate ω (1/s) that holds the pinned foot on its point in stance.
    #[arg(
        long,
        value_name = "OMEGA",
        allow_hyphen_values = true,
        default_value_t = ContinuousOptions::default().baumgarte_omega
    )]
    pub baumgarte_omega: f64,
}

/// Replays, prints the report, writes the files; exit status 0 when the replay confirms
/// the plan, 1 otherwise.
pub fn run(args: &ReplayArgs) -> anyhow::Result<ExitCode> {
    let plan = SolutionFile::read(&args.file)?;
    let options = ContinuousOptions {
        substeps: args.substeps,
        baumgarte_omega: args.baumgarte_omega,
    };
    let report = replay_file(&plan, &options)
        .with_context(|| format!("replaying {}", args.file.display()))?;
    for line in report.lines() {
        println!("{line}");
    }
    let dir = args.out.clone().unwrap_or_else(|| dir_of(&args.file));
    let json = dir.join("replay.json");
    report.replayed.write(&json)?;
    println!("wrote {}", json.display());
    let figures = write_plan_vs_replay(&plan, &report.replayed, &dir)
        .with_context(|| format!("plotting the replay of {}", args.file.display()))?;
    for p in figures {
        println!("wrote {}", p.display());
    }
    println!("{}", report.verdict());
    Ok(if report.confirmed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
