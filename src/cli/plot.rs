//! `hopper plot`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use hopper::app::pipeline::replay;
use hopper::io::SolutionFile;
use hopper::plot::compare::write_solver_vs_simulator;
use hopper::plot::figures::write_figures;

/// Draw the figures of a solution file: its time series and, unless it is itself a
/// simulation, the simulator's replay of its controls over it (the paper's Fig. 3).
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The solution file (hopper-solution/1 JSON), e.g. out/vertical-hop/solution.json.
    pub file: PathBuf,
    /// Output directory (default: the file's directory). Writes trajectory.svg/.png and
    /// solver_vs_simulator.svg/.png; existing files of those names are replaced.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Do not replay the controls through the simulator (no solver_vs_simulator figure).
    #[arg(long)]
    pub no_replay: bool,
}

/// The directory of `file`, `.` for a bare file name.
pub fn dir_of(file: &Path) -> PathBuf {
    match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Writes the figures of `sol` into `dir` and returns their paths: the trajectory figure
/// and, if `with_replay` and `sol` is not a simulator file, the solver-vs-simulator figure
/// of its replay. A replay that fails is reported on stderr, not an error.
pub fn write_plots(
    sol: &SolutionFile,
    dir: &Path,
    with_replay: bool,
) -> anyhow::Result<Vec<PathBuf>> {
    let mut paths = write_figures(sol, dir)?;
    if with_replay && sol.solver.status != "simulated" {
        match replay(sol) {
            Ok(sim) => paths.extend(write_solver_vs_simulator(sol, &sim.file, dir)?),
            Err(e) => eprintln!(
                "warning: no solver_vs_simulator figure for {}: the simulator could not replay \
                 its controls: {e}",
                sol.task
            ),
        }
    }
    Ok(paths)
}

/// Reads the file, draws, prints what was written.
pub fn run(args: &PlotArgs) -> anyhow::Result<ExitCode> {
    let sol = SolutionFile::read(&args.file)?;
    let dir = args.out.clone().unwrap_or_else(|| dir_of(&args.file));
    let paths = write_plots(&sol, &dir, !args.no_replay)
        .with_context(|| format!("plotting {}", args.file.display()))?;
    for p in paths {
        println!("wrote {}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}
