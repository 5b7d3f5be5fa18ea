//! `hopper simulate`.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::Args;
use hopper::app::pipeline::{Simulation, replay, simulate_task};
use hopper::io::SolutionFile;
use hopper::model::Control;

/// Simulate a task (zero controls) or replay a solution file's controls.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Built-in task (see `hopper task list`) or task file (`.toml`) to roll out with zero
    /// controls from its initial state; `dynamics` is the paper's pure-dynamics experiment.
    #[arg(required_unless_present = "controls", conflicts_with = "controls")]
    pub task: Option<String>,
    /// Replay the controls and modes of this solution file (hopper-solution/1 JSON) from its
    /// x_init, with its parameters.
    #[arg(long, value_name = "FILE")]
    pub controls: Option<PathBuf>,
    /// Output directory; the result goes to DIR/TASK/simulation.json.
    #[arg(long, value_name = "DIR", default_value_os_t = super::default_out())]
    pub out: PathBuf,
}

/// Runs the simulation, writes the file, prints a summary.
pub fn run(args: &SimulateArgs) -> anyhow::Result<ExitCode> {
    let sim = match (&args.task, &args.controls) {
        (_, Some(path)) => {
            let file = SolutionFile::read(path)?;
            replay(&file).with_context(|| format!("replaying {}", path.display()))?
        }
        (Some(name), None) => {
            let task = super::task_from(name, 1, &Default::default())?;
            let controls = vec![Control::zeros(); task.num_steps()];
            simulate_task(&task, &controls).with_context(|| format!("simulating {name}"))?
        }
        (None, None) => bail!("name a task or give --controls FILE"),
    };
    let path = args.out.join(&sim.file.task).join("simulation.json");
    sim.file.write(&path)?;
    print_summary(&sim);
    println!("wrote {}", path.display());
    Ok(ExitCode::SUCCESS)
}

fn print_summary(sim: &Simulation) {
    let r = &sim.rollout;
    println!("task            {}", sim.file.task);
    println!("knots           {}", r.x.len());
    println!("newton iters    {}", r.newton_iterations);
    println!(
        "max residual    {:.3e} (implicit-Euler step, PROBLEM.md §2)",
        r.max_step_residual
    );
    println!(
        "energy          {:.6} J -> {:.6} J",
        sim.energy_start, sim.energy_end
    );
    println!("max |lambda|    {:.3} N", sim.max_force);
}
