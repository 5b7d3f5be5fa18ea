//! `hopper solve`.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use hopper::app::pipeline::{Backend, LinearSolver, SolveOutcome, solve_task};
use hopper::io::csv::write_trajectory_csv;
use hopper::ocp::Task;
use hopper::ocp::tasks::BUILTIN_TASKS;
use hopper::solver::SolveStatus;
use hopper::solver::ipm::{IpmOptions, IterationRecord, MuStrategy};

/// Which NLP solver to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SolverChoice {
    /// The native interior-point method (default).
    Native,
    /// The system IPOPT library (build with `--features ipopt`).
    Ipopt,
}

/// Barrier-parameter strategy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MuChoice {
    /// Fiacco–McCormick monotone decrease (IPOPT's own default).
    Monotone,
    /// IPOPT's adaptive strategy (default, both solvers): μ chosen every iteration by the
    /// quality function while the iterates make progress, the monotone rule otherwise. Tasks
    /// without bounds (the paper's five) solve the same either way.
    Adaptive,
}

/// The native solver's KKT linear solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LinearSolverChoice {
    /// Sparse LDLᵀ in a fixed fill-reducing order, no pivoting (fastest per iteration; its
    /// directions are inexact where the inertia correction adds a large δ_w).
    SparseLdl,
    /// Sparse LDLᵀ, and a stage-wise factorization with Bunch–Kaufman pivoting on the
    /// matrices where the fixed order breaks down (on the Hermite–Simpson physical tasks it
    /// avoids perturbing matrices that are not singular: with the monotone rule
    /// forward-hop-physical then takes 44 iterations instead of 414, the back flip more).
    PivotingFallback,
    /// The stage-wise factorization with Bunch–Kaufman pivoting on every matrix.
    BlockLdl,
    /// The inertia of `pivoting-fallback`, and every direction from a sparse LU with
    /// partial pivoting of the unregularized matrix: the Newton direction where the
    /// regularized factorizations' refinement stalls (the default under Hermite–Simpson,
    /// whose physical tasks then take 78 / 23 / 25 / 111 iterations, and for problems with
    /// inequalities under implicit Euler), at about 5× the time per iteration.
    LuSolve,
    /// `pivoting-fallback`, and the directions of the matrices the inertia correction
    /// perturbed (δ_w > 0) from a second sparse LDLᵀ of the same matrix under Ruiz's
    /// equilibration (the default under implicit Euler where the problem has no inequalities,
    /// the paper's tasks: they then converge from ≥ 99% of perturbed starts).
    BalancedLdl,
}

impl From<LinearSolverChoice> for LinearSolver {
    fn from(c: LinearSolverChoice) -> Self {
        match c {
            LinearSolverChoice::SparseLdl => LinearSolver::SparseLdl,
            LinearSolverChoice::PivotingFallback => LinearSolver::PivotingFallback,
            LinearSolverChoice::BlockLdl => LinearSolver::BlockLdl,
            LinearSolverChoice::LuSolve => LinearSolver::LuSolve,
            LinearSolverChoice::BalancedLdl => LinearSolver::BalancedLdl,
        }
    }
}

/// Solve one built-in task, or all of them, by trajectory optimization.
#[derive(Debug, Args)]
pub struct SolveArgs {
    /// Built-in task name (see `hopper task list`), `all`, or a task file (`.toml`, see
    /// `hopper task show`).
    pub task: String,
    /// Output directory: writes DIR/TASK/solution.json and DIR/TASK/trajectory.csv.
    #[arg(long, value_name = "DIR", default_value_os_t = super::default_out())]
    pub out: PathBuf,
    /// NLP solver.
    #[arg(long, value_enum, default_value_t = SolverChoice::Native)]
    pub solver: SolverChoice,
    /// Print only the summary, not the iteration log.
    #[arg(long, short)]
    pub quiet: bool,
    /// Physical-leg options (PROBLEM.md §6).
    #[command(flatten)]
    pub physics: super::physics::PhysicsArgs,
    /// Stretch a task with a flight: every phase F times as many knots, h divided by F (the
    /// same motion at a finer time step; the output directory is TASK-xF).
    #[arg(long, value_name = "F", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub stretch: u32,
    /// Multi-start: solve from the reference and N−1 perturbed initial guesses in parallel
    /// (all cores), keep the cheapest converged solution, and report how many starts
    /// converged and the distinct local minima found. Writes multistart.json (every start)
    /// next to the kept solution.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100000))]
    pub starts: u32,
    /// Seed of the multi-start perturbations (the same seed gives the same starts).
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Relative size of the multi-start perturbations: states by σ·(1 + |r|), controls by
    /// σ times the torque limit (50 N·m without one), Gaussian.
    #[arg(long, value_name = "F", default_value_t = 0.05, value_parser = super::physics::parse_non_negative)]
    pub sigma: f64,
    /// Scaled overall optimality tolerance (IPOPT's `tol`).
    #[arg(long, default_value_t = 1e-8)]
    pub tol: f64,
    /// Largest unscaled constraint violation at convergence. PROBLEM.md §4 asks for 1e-8; the
    /// default is stricter so that the simulator's replay of the controls reproduces the
    /// states to 1e-6 even on the flips, whose flight amplifies residuals ~10⁵-fold.
    #[arg(long, default_value_t = hopper::app::pipeline::DEFAULT_CONSTR_VIOL_TOL)]
    pub constr_viol_tol: f64,
    /// Largest unscaled dual infeasibility ‖∇f + Jᵀy − z‖∞ at convergence.
    #[arg(long, default_value_t = 1e-6)]
    pub dual_inf_tol: f64,
    /// Iteration limit.
    #[arg(long, default_value_t = 3000)]
    pub max_iter: usize,
    /// Barrier-parameter update rule.
    #[arg(long, value_enum, default_value_t = MuChoice::Adaptive)]
    pub mu_strategy: MuChoice,
    /// IPOPT's `neg_curv_test_tol` α_n (Zavala & Chiang 2014), for both solvers, on every
    /// problem: where the KKT matrix has the wrong inertia, keep its direction d without
    /// perturbing the Hessian if dᵀ(W + Σ + δ_w I)d ≥ α_n‖d‖²; 0 tests the inertia alone.
    /// Without this option IPOPT tests the inertia alone (its default) and the native
    /// solver runs the test on the problems without inequalities only (the paper's tasks),
    /// with α_n the cost's weakest curvature (R = 1 times the cost scale h/0.01): the back
    /// flip then takes 13 iterations instead of 43, to the same minimum. IPOPT's
    /// recommended 1e-12 sends the front flip to a 63% costlier minimum.
    #[arg(long, value_name = "ALPHA", value_parser = super::physics::parse_non_negative)]
    pub neg_curv_test_tol: Option<f64>,
    /// IPOPT's `adaptive_mu_safeguard_factor`, for both solvers: with the adaptive barrier
    /// update, keep μ at or above F times the larger of the average dual and primal
    /// infeasibilities relative to their first values, so that μ does not fall while the
    /// iterate is far from feasible. 0 (the default, IPOPT's) has no safeguard. Measured on
    /// the four physical tasks: with F = 1, 77 of 80 perturbed starts converge (78 with 0) in
    /// 2–3× the iterations, and from the reference guess the hops and the front flip take
    /// 4–10× the iterations.
    #[arg(long, value_name = "F", default_value_t = 0.0, value_parser = super::physics::parse_non_negative)]
    pub adaptive_mu_safeguard_factor: f64,
    /// Native solver, adaptive update: do not solve again with the monotone rule when a solve
    /// ends at a point of local infeasibility. By default such a solve restarts once from
    /// its starting point with the monotone rule, in the iterations left (the log marks the
    /// restart with `M`). Measured from 20 perturbed starts per physical task and seed
    /// (seeds 1 and 2), with the restoration phase's second attempt: 159 of 160 converge,
    /// 155 without either.
    #[arg(long)]
    pub no_monotone_restart: bool,
    /// KKT linear solver of the native solver [default: by the problem: lu-solve under
    /// Hermite–Simpson and wherever the problem has inequalities (the physical options),
    /// balanced-ldl under implicit Euler without them] (with `--solver ipopt` use
    /// `--ipopt-option linear_solver=NAME`).
    #[arg(long, value_enum)]
    pub linear_solver: Option<LinearSolverChoice>,
    /// Extra IPOPT option NAME=VALUE (repeatable), e.g. `--ipopt-option linear_solver=mumps`.
    /// VALUE is an integer option's value if it is an integer (`max_iter=100`), a numeric
    /// option's if it has a decimal point or an exponent (`tol=1.0`, `tol=1e-9`: IPOPT
    /// refuses `tol=1`), and a string otherwise. Only with `--solver ipopt`.
    #[arg(long = "ipopt-option", value_name = "NAME=VALUE")]
    pub ipopt_options: Vec<String>,
    /// Also draw the figures next to each solution file (as `hopper plot` does).
    #[arg(long)]
    pub plot: bool,
    /// Also write animation.gif and animation.html next to each solution file (as
    /// `hopper animate` does, with its default GIF options).
    #[arg(long)]
    pub animate: bool,
}

impl SolveArgs {
    fn tasks(&self) -> anyhow::Result<Vec<Task>> {
        let specs: Vec<&str> = if self.task == "all" {
            BUILTIN_TASKS.to_vec()
        } else {
            vec![self.task.as_str()]
        };
        specs
            .into_iter()
            .map(|spec| super::task_from(spec, self.stretch as usize, &self.physics))
            .collect()
    }

    /// The backend the options describe.
    pub fn backend(&self) -> anyhow::Result<Backend> {
        if self.adaptive_mu_safeguard_factor > 0.0 && self.mu_strategy == MuChoice::Monotone {
            bail!(
                "--adaptive-mu-safeguard-factor applies to the adaptive barrier update; drop --mu-strategy monotone"
            );
        }
        if self.no_monotone_restart && self.mu_strategy == MuChoice::Monotone {
            bail!(
                "--no-monotone-restart applies to the adaptive barrier update; drop --mu-strategy monotone"
            );
        }
        match self.solver {
            SolverChoice::Native => {
                if !self.ipopt_options.is_empty() {
                    bail!("--ipopt-option needs --solver ipopt");
                }
                let mu_strategy = match self.mu_strategy {
                    MuChoice::Monotone => MuStrategy::Monotone,
                    MuChoice::Adaptive => MuStrategy::Adaptive,
                };
                let defaults = hopper::app::pipeline::default_native_options();
                let options = IpmOptions {
                    tol: self.tol,
                    constr_viol_tol: self.constr_viol_tol,
                    dual_inf_tol: self.dual_inf_tol,
                    max_iter: self.max_iter,
                    mu_strategy,
                    // An explicit α_n (0 included) replaces the objective-scaled default.
                    neg_curv_test_tol: self.neg_curv_test_tol.unwrap_or(0.0),
                    neg_curv_test_relative: if self.neg_curv_test_tol.is_some() {
                        0.0
                    } else {
                        defaults.neg_curv_test_relative
                    },
                    adaptive_mu_safeguard_factor: self.adaptive_mu_safeguard_factor,
                    monotone_restart: !self.no_monotone_restart,
                    ..defaults
                };
                options.validate()?;
                let linear = self
                    .linear_solver
                    .map(LinearSolver::from)
                    .unwrap_or_default();
                Ok(Backend::Native(options, linear))
            }
            SolverChoice::Ipopt => {
                if self.no_monotone_restart {
                    bail!("--no-monotone-restart is the native solver's; IPOPT has no restart");
                }
                if self.linear_solver.is_some() {
                    bail!(
                        "--linear-solver is the native solver's; with --solver ipopt use --ipopt-option linear_solver=NAME"
                    );
                }
                ipopt_backend(self)
            }
        }
    }
}

#[cfg(feature = "ipopt")]
fn ipopt_backend(args: &SolveArgs) -> anyhow::Result<Backend> {
    use hopper::solver::ipopt::{IpoptOptions, MuStrategy as IpoptMu, OptionValue};
    let mut options = IpoptOptions {
        tol: args.tol,
        constr_viol_tol: args.constr_viol_tol,
        dual_inf_tol: args.dual_inf_tol,
        max_iter: u32::try_from(args.max_iter).context("--max-iter is too large for IPOPT")?,
        print_level: if args.quiet { 0 } else { 5 },
        mu_strategy: match args.mu_strategy {
            MuChoice::Monotone => IpoptMu::Monotone,
            MuChoice::Adaptive => IpoptMu::Adaptive,
        },
        ..IpoptOptions::default()
    };
    if let Some(alpha) = args.neg_curv_test_tol.filter(|&a| a > 0.0) {
        options = options.with_option("neg_curv_test_tol", OptionValue::Num(alpha));
    }
    if args.adaptive_mu_safeguard_factor > 0.0 {
        options = options.with_option(
            "adaptive_mu_safeguard_factor",
            OptionValue::Num(args.adaptive_mu_safeguard_factor),
        );
    }
    for raw in &args.ipopt_options {
        let Some((name, value)) = raw.split_once('=') else {
            bail!("--ipopt-option `{raw}`: expected NAME=VALUE");
        };
        let value = if let Ok(i) = value.parse::<i32>() {
            OptionValue::Int(i)
        } else if let Ok(x) = value.parse::<f64>() {
            OptionValue::Num(x)
        } else {
            OptionValue::Str(value.to_string())
        };
        options = options.with_option(name, value);
    }
    options.validate()?;
    Ok(Backend::Ipopt(options))
}

#[cfg(not(feature = "ipopt"))]
fn ipopt_backend(_args: &SolveArgs) -> anyhow::Result<Backend> {
    bail!(
        "this hopper was built without IPOPT; rebuild with `--features ipopt` (needs Debian's coinor-libipopt-dev)"
    )
}

/// Solves, prints, writes; exit status 0 only when every solve converged.
pub fn run(args: &SolveArgs) -> anyhow::Result<ExitCode> {
    let backend = args.backend()?;
    let tasks = args.tasks()?;
    let mut all_converged = true;
    for task in &tasks {
        let dir = args.out.join(&task.name);
        let outcome = if args.starts > 1 {
            multistart(task, &backend, args, &dir)?
        } else {
            solve_one(task, &backend, args.quiet)?
        };
        let json = dir.join("solution.json");
        outcome.file.write(&json)?;
        write_trajectory_csv(&outcome.file, &dir.join("trajectory.csv"))?;
        print_summary(task, &outcome);
        println!("wrote {} and trajectory.csv", json.display());
        let mut drawn = Vec::new();
        if args.plot {
            drawn.extend(super::plot::write_plots(&outcome.file, &dir, true)?);
        }
        if args.animate {
            let gif = hopper::plot::animation_gif::GifOptions::default();
            drawn.extend(super::animate::write_animations(&outcome.file, &dir, &gif)?);
        }
        for path in drawn {
            println!("wrote {}", path.display());
        }
        all_converged &= outcome.result.status == SolveStatus::Converged;
    }
    Ok(if all_converged {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Multi-starts `task`, prints every start and the minima, writes multistart.json into
/// `dir`; returns the kept solution.
fn multistart(
    task: &Task,
    backend: &Backend,
    args: &SolveArgs,
    dir: &std::path::Path,
) -> anyhow::Result<SolveOutcome> {
    use hopper::app::multistart::{MultiStartOptions, solve_multistart};
    let options = MultiStartOptions {
        starts: args.starts as usize,
        seed: args.seed,
        sigma: args.sigma,
    };
    println!(
        "== {} ({} knots, {}): {} starts, seed {}, σ {}, {} threads",
        task.name,
        task.num_knots(),
        backend.name(),
        options.starts,
        options.seed,
        options.sigma,
        rayon::current_num_threads()
    );
    let quiet = args.quiet;
    let ms = solve_multistart(task, backend, &options, &|r| {
        if !quiet {
            println!(
                "  start {:>4}  {:<17} {:>5} iterations  cost {:>14.6}  {:.2} s",
                r.start,
                r.solve.status.as_str(),
                r.solve.iterations,
                r.solve.cost,
                r.solve.solve_seconds
            );
        }
    })
    .with_context(|| format!("solving {}", task.name))?;
    println!(
        "{}: {}/{} starts converged; {} distinct local minima (cost × starts):",
        task.name,
        ms.converged(),
        ms.starts.len(),
        ms.minima.len()
    );
    for m in &ms.minima {
        println!(
            "  {:>14.6} × {:<4} (first found by start {})",
            m.cost, m.count, m.first_start
        );
    }
    println!(
        "kept start {} ({})",
        ms.best_start,
        ms.best.result.status.as_str()
    );
    let record = serde_json::json!({
        "format": "hopper-multistart/1",
        "task": task.name,
        "seed": options.seed,
        "sigma": options.sigma,
        "kept_start": ms.best_start,
        "converged": ms.converged(),
        "minima": ms.minima,
        "starts": ms.starts,
    });
    let path = dir.join("multistart.json");
    hopper::io::write_text(&path, &serde_json::to_string_pretty(&record)?)?;
    println!("wrote {}", path.display());
    Ok(ms.best)
}

fn solve_one(task: &Task, backend: &Backend, quiet: bool) -> anyhow::Result<SolveOutcome> {
    if !quiet {
        println!(
            "== {} ({} knots, {})",
            task.name,
            task.num_knots(),
            backend.name()
        );
    }
    let outcome = if quiet || !matches!(backend, Backend::Native(..)) {
        solve_task(task, backend, None)
    } else {
        println!("{}", IterationRecord::HEADER);
        solve_task(
            task,
            backend,
            Some(&mut |r: &IterationRecord| println!("{r}")),
        )
    };
    outcome.with_context(|| format!("solving {}", task.name))
}

fn print_summary(task: &Task, o: &SolveOutcome) {
    let r = &o.result;
    println!(
        "{:<13} status {:<17} iterations {:>4}  cost {:>14.6}  max constraint {:.2e}  max dual {:.2e}  {:.2} ms",
        task.name,
        r.status.as_str(),
        r.iterations,
        o.file.solver.cost.unwrap_or(f64::NAN),
        o.residuals.max(),
        r.dual_infeasibility,
        o.solve_seconds * 1e3
    );
    if let Some(d) = &o.file.diagnostics {
        println!("{:<13} {}", "", d.summary());
    }
}
