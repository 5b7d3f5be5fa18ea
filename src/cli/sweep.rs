//! `hopper sweep`.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;

use anyhow::Context;
use clap::Args;
use hopper::app::pipeline::{Backend, default_native_options};
use hopper::app::sweep::{self, Axis, PointRecord};
use hopper::io::csv::write_trajectory_csv;
use hopper::plot::sweep::{SweepFigure, SweepPanel, write_sweep_figure};

use super::solve::SolverChoice;

/// Solve a task over a grid of parameter values, in parallel, and tabulate the results.
///
/// Every `--set` adds an axis; the grid is their product. Points are solved in parallel
/// waves, each warm-started from a solved neighbour (retried from the reference if that
/// does not converge). Writes, into DIR/NAME-sweep/: sweep.csv and sweep.jsonl (one row per
/// point: parameters, status, iterations, cost, solve time, diagnostics), sweep.svg/.png
/// (cost and diagnostics against the first parameter, a curve per value of the others) and
/// every point's solution.json and trajectory.csv. Exit status 0 if every point converged,
/// 1 if not (everything is written all the same), 2 on an error.
///
/// A sweep is independent solves: to spread one over many machines, write each point as a
/// task file and run `hopper solve FILE` as a job array.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Task file (`.toml`) or built-in task name.
    pub task: String,
    /// A swept parameter: NAME=LO:HI:COUNT (COUNT values from LO to HI) or NAME=V1,V2,…
    /// NAME: m1, m2, l1, l2, I1, I2, g, h; apex, distance, rotation (every flight phase)
    /// or phase[I].apex etc. (one); friction; torque_limit (both limits). Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUES", required = true)]
    pub set: Vec<String>,
    /// Output directory: the sweep goes to DIR/NAME-sweep/.
    #[arg(long, value_name = "DIR", default_value_os_t = super::default_out())]
    pub out: PathBuf,
    /// NLP solver (IPOPT's points run one at a time).
    #[arg(long, value_enum, default_value_t = SolverChoice::Native)]
    pub solver: SolverChoice,
    /// Iteration limit of each solve.
    #[arg(long, value_name = "N", default_value_t = 3000)]
    pub max_iter: usize,
    /// Print only the summary, no progress.
    #[arg(long, short)]
    pub quiet: bool,
}

fn backend(args: &SweepArgs) -> anyhow::Result<Backend> {
    match args.solver {
        SolverChoice::Native => Ok(Backend::native(hopper::solver::ipm::IpmOptions {
            max_iter: args.max_iter,
            ..default_native_options()
        })),
        #[cfg(feature = "ipopt")]
        SolverChoice::Ipopt => Ok(Backend::Ipopt(hopper::solver::ipopt::IpoptOptions {
            max_iter: u32::try_from(args.max_iter).context("--max-iter is too large for IPOPT")?,
            print_level: 0,
            ..hopper::app::pipeline::default_ipopt_options()
        })),
        #[cfg(not(feature = "ipopt"))]
        SolverChoice::Ipopt => anyhow::bail!(
            "this hopper was built without IPOPT; rebuild with `--features ipopt` (needs Debian's coinor-libipopt-dev)"
        ),
    }
}

/// Runs the sweep, writes its table, figure and point files.
pub fn run(args: &SweepArgs) -> anyhow::Result<ExitCode> {
    let base = hopper::ocp::task_file::resolve(&args.task)?;
    let axes: Vec<Axis> = args
        .set
        .iter()
        .map(|s| sweep::parse_axis(s))
        .collect::<Result<_, _>>()?;
    let mut seen = std::collections::BTreeSet::new();
    if let Some(a) = axes.iter().find(|a| !seen.insert(a.name.as_str())) {
        anyhow::bail!("--set `{}` is given twice", a.name);
    }
    let backend = backend(args)?;
    // Every point is checked before anything is solved.
    let tasks = sweep::grid(&base, &axes)?;
    let total = tasks.len();
    let dir = args.out.join(format!("{}-sweep", base.name));
    println!(
        "== sweep of {} over {} ({} points, {}, {} threads)",
        base.name,
        axes.iter()
            .map(|a| format!("{} ({} values)", a.name, a.values.len()))
            .collect::<Vec<_>>()
            .join(" × "),
        total,
        backend.name(),
        rayon::current_num_threads()
    );
    let bar = (!args.quiet && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(total as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:30} {pos}/{len} points {elapsed_precise} eta {eta}  {wide_msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let write_errors = Mutex::new(Vec::new());
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let records = sweep::run(&tasks, &axes, &backend, &|record, outcome| {
        let point_dir = dir.join(&outcome.file.task);
        let written = outcome
            .file
            .write(&point_dir.join("solution.json"))
            .and_then(|()| write_trajectory_csv(&outcome.file, &point_dir.join("trajectory.csv")));
        if let Err(e) = written
            && let Ok(mut errors) = write_errors.lock()
        {
            errors.push(e.to_string());
        }
        let n = finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        let line = format!(
            "point {:>4} ({}): {} in {} iterations, cost {:.6}",
            record.point,
            sweep::describe(&axes, &record.values),
            record.solve.status.as_str(),
            record.solve.iterations,
            record.solve.cost
        );
        match &bar {
            Some(bar) => {
                bar.set_message(line);
                bar.inc(1);
            }
            None if !args.quiet => println!("[{n}/{total}] {line}"),
            None => {}
        }
    })?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    if let Some(e) = write_errors.lock().ok().and_then(|e| e.first().cloned()) {
        anyhow::bail!("{e}");
    }
    let converged = records.iter().filter(|r| r.solve.converged()).count();
    let csv = dir.join("sweep.csv");
    hopper::io::write_text(&csv, &table_csv(&base.name, &axes, &records))?;
    let jsonl = dir.join("sweep.jsonl");
    let mut lines = String::new();
    for r in &records {
        let mut row = serde_json::to_value(r)?;
        if let Some(obj) = row.as_object_mut() {
            for (a, v) in axes.iter().zip(&r.values) {
                obj.insert(a.name.clone(), serde_json::json!(v));
            }
            obj.insert(
                "solution".into(),
                serde_json::json!(format!("{}-p{:04}/solution.json", base.name, r.point)),
            );
        }
        lines.push_str(&serde_json::to_string(&row)?);
        lines.push('\n');
    }
    hopper::io::write_text(&jsonl, &lines)?;
    let figure = figure(&base.name, &axes, &records, converged);
    let drawn = write_sweep_figure(&figure, &dir).context("drawing the sweep figure")?;
    println!(
        "{}: {converged}/{} points converged; cost {} … {}",
        base.name,
        records.len(),
        fmt_opt(
            records
                .iter()
                .filter(|r| r.solve.converged())
                .map(|r| r.solve.cost)
                .reduce(f64::min)
        ),
        fmt_opt(
            records
                .iter()
                .filter(|r| r.solve.converged())
                .map(|r| r.solve.cost)
                .reduce(f64::max)
        ),
    );
    println!("wrote {} and {}", csv.display(), jsonl.display());
    for p in drawn {
        println!("wrote {}", p.display());
    }
    Ok(if converged == records.len() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{v:.6}"))
}

/// A number as the table writes it: exact, with an exponent where it is very small or
/// large (Rust's shortest round-trip form).
fn num(v: f64) -> String {
    format!("{v:?}")
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), num)
}

/// The table as CSV: a header, then one row per point.
fn table_csv(name: &str, axes: &[Axis], records: &[PointRecord]) -> String {
    let mut s = String::from("point");
    for a in axes {
        let _ = write!(s, ",{}", a.name);
    }
    s.push_str(
        ",status,iterations,cost,max_constraint_violation,dual_infeasibility,solve_seconds,start,neighbour,min_stance_lambda_y,min_flight_foot_height,max_abs_u1,max_abs_u2,max_friction_ratio,solution\n",
    );
    for r in records {
        let _ = write!(s, "{}", r.point);
        for &v in &r.values {
            let _ = write!(s, ",{}", num(v));
        }
        let start = serde_json::to_value(r.start)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            ",{},{},{},{},{},{},{},{},{},{},{},{},{},{name}-p{:04}/solution.json",
            r.solve.status.as_str(),
            r.solve.iterations,
            num(r.solve.cost),
            num(r.solve.max_constraint_violation),
            num(r.solve.dual_infeasibility),
            num(r.solve.solve_seconds),
            start,
            r.neighbour.map_or(String::new(), |n| n.to_string()),
            opt(r.min_stance_lambda_y),
            opt(r.min_flight_foot_height),
            num(r.max_abs_torque[0]),
            num(r.max_abs_torque[1]),
            opt(r.max_friction_ratio),
            r.point
        );
    }
    s
}

/// Cost, iterations and key diagnostics against the first axis, one curve per value
/// combination of the other axes; cost and diagnostics of converged points only.
fn figure(name: &str, axes: &[Axis], records: &[PointRecord], converged: usize) -> SweepFigure {
    let group = |r: &PointRecord| -> String {
        let rest: Vec<String> = axes
            .iter()
            .zip(&r.values)
            .skip(1)
            .map(|(a, v)| format!("{}={v}", a.name))
            .collect();
        if rest.is_empty() {
            "converged".into()
        } else {
            rest.join(", ")
        }
    };
    let mut groups: Vec<String> = Vec::new();
    for r in records {
        let g = group(r);
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    let panel = |caption: &str,
                 y_desc: &str,
                 all: bool,
                 value: &dyn Fn(&PointRecord) -> Option<f64>| SweepPanel {
        caption: caption.into(),
        y_desc: y_desc.into(),
        curves: groups
            .iter()
            .map(|g| {
                let label = if all && axes.len() == 1 {
                    "all points".to_string()
                } else {
                    g.clone()
                };
                let points = records
                    .iter()
                    .filter(|r| &group(r) == g && (all || r.solve.converged()))
                    .filter_map(|r| value(r).map(|v| (r.values[0], v)))
                    .collect();
                (label, points)
            })
            .collect(),
    };
    SweepFigure {
        title: format!(
            "{name}: sweep of {} ({converged}/{} converged)",
            axes.iter()
                .map(|a| a.name.as_str())
                .collect::<Vec<_>>()
                .join(" × "),
            records.len()
        ),
        x_desc: axes[0].name.clone(),
        panels: vec![
            panel("cost (converged points)", "cost", false, &|r| {
                Some(r.solve.cost)
            }),
            panel("iterations (every point)", "iterations", true, &|r| {
                Some(r.solve.iterations as f64)
            }),
            panel(
                "largest |u| over both controls",
                "torque [N·m]",
                false,
                &|r| Some(r.max_abs_torque[0].max(r.max_abs_torque[1])),
            ),
            panel("smallest λy in stance", "force [N]", false, &|r| {
                r.min_stance_lambda_y
            }),
            panel("lowest foot height in flight", "height [m]", false, &|r| {
                r.min_flight_foot_height
            }),
        ],
    }
}
