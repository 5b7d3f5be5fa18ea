//! The HTML report: per task its interactive animation beside its figures, a row of facts
//! and, where a simulator replay is given, the solver-vs-simulator figure — the paper's
//! Results section, reproduced from solution files. Everything is written under one
//! directory and referenced by relative paths; nothing on the network.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::io::SolutionFile;
use crate::plot::PlotError;
use crate::plot::animation_gif::{GIF_FILE, GifOptions, write_animation_gif};
use crate::plot::animation_html::{
    HTML_FILE, PLAYER_CSS, PLAYER_JS, player_fragment, write_animation_html,
};
use crate::plot::compare::{COMPARE_STEM, write_solver_vs_simulator};
use crate::plot::figures::{TRAJECTORY_STEM, write_figures};
use crate::plot::markup::{escape_html, num, slug};

/// One task of the report.
#[derive(Debug, Clone)]
pub struct ReportEntry {
    /// The optimizer's solution.
    pub solution: SolutionFile,
    /// The simulator's replay of the solution's controls (same knots), if run.
    pub replay: Option<SolutionFile>,
    /// Largest |solver − replay| over the generalized coordinates q of every knot, m or rad,
    /// if a replay was run.
    pub replay_deviation: Option<f64>,
}

/// File name of the report page.
pub const REPORT_FILE: &str = "index.html";

/// Writes `dir/index.html` and, per entry, a directory `dir/<task>/` (task name made
/// file-safe, suffixed `-2`, `-3`, … if repeated) holding `trajectory.svg`/`.png`,
/// `animation.gif`, `animation.html` and, with a replay, `solver_vs_simulator.svg`/`.png`.
/// Returns the path of `index.html`.
///
/// The page holds one section per entry in the given order: a facts table (status,
/// iterations, cost, max constraint violation, dual infeasibility, solve time, replay
/// deviation), the interactive player with the figure beside it, and the comparison figure.
///
/// # Errors
/// [`PlotError::Solution`] if a solution or replay is invalid, [`PlotError::Mismatch`] if a
/// replay does not match its solution's knots, [`PlotError::Write`] / [`PlotError::Draw`] if
/// an output cannot be written.
pub fn write_report(dir: &Path, entries: &[ReportEntry]) -> Result<PathBuf, PlotError> {
    let mut used = BTreeSet::new();
    let mut sections = String::new();
    let mut summary = String::new();
    for (i, entry) in entries.iter().enumerate() {
        let sol = &entry.solution;
        let base = slug(&sol.task);
        let mut sub = base.clone();
        let mut n = 1;
        while !used.insert(sub.clone()) {
            n += 1;
            sub = format!("{base}-{n}");
        }
        let out = dir.join(&sub);
        write_figures(sol, &out)?;
        write_animation_gif(sol, &out.join(GIF_FILE), &GifOptions::default())?;
        write_animation_html(sol, &out.join(HTML_FILE))?;
        if let Some(replay) = &entry.replay {
            write_solver_vs_simulator(sol, replay, &out)?;
        }
        summary.push_str(&summary_row(entry, &sub));
        sections.push_str(&section(entry, &sub, i)?);
    }
    let body = if entries.is_empty() {
        "<p>No tasks.</p>".to_string()
    } else {
        format!(
            "<table class=\"facts\">\n<thead><tr><th>task</th><th>status</th><th>iterations</th>\
             <th>cost</th><th>max constraint violation</th><th>dual infeasibility</th>\
             <th>solve time [s]</th><th>replay deviation [m or rad]</th></tr></thead>\n\
             <tbody>\n{summary}</tbody>\n</table>\n{sections}"
        )
    };
    let page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>hopper — results</title>\n<style>\n{REPORT_CSS}{PLAYER_CSS}</style>\n</head>\n\
         <body>\n<h1>hopper — results</h1>\n{INTRO}\n{body}\n<script>\n{PLAYER_JS}</script>\n\
         </body>\n</html>\n"
    );
    let path = dir.join(REPORT_FILE);
    crate::io::write_text(&path, &page)?;
    Ok(path)
}

const REPORT_CSS: &str = "body { margin: 20px; background: #fafafa; color: #282828; \
font-family: \"DejaVu Sans\", Verdana, sans-serif; }\n\
h1 { font-size: 24px; } h2 { font-size: 20px; margin-top: 36px; border-top: 1px solid #ccc; \
padding-top: 16px; }\n\
table.facts { border-collapse: collapse; font-size: 14px; margin: 8px 0; }\n\
table.facts th, table.facts td { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }\n\
table.facts th { background: #eee; } table.facts td:first-child { text-align: left; }\n\
.links, .setup { font-size: 14px; } figure { margin: 12px 0; } figure img { max-width: 900px; width: 100%; }\n";

const INTRO: &str = "<p>Trajectories of the planar two-link hopper (PROBLEM.md): for each task \
the optimized motion, drawn to scale, beside its time series (stance phases shaded, the \
reference dashed), and the solver's figures of merit. Where the simulator replayed the \
optimized controls, its trajectory is overlaid on the solver's (the paper's Fig. 3).</p>";

/// A one-line description of the paper's tasks (PROBLEM.md §5).
fn describe(task: &str) -> &'static str {
    match task {
        "dynamics" => {
            "Pure dynamics: no torques (u ≡ 0), all knots in stance, the leg hanging from the \
             pinned foot; the optimum must equal the simulator's rollout."
        }
        "vertical-hop" => "Vertical hop: stance, 0.2 m flight apex, landing where it took off.",
        "forward-hop" => "Forward hop: stance, 0.1 m apex, landing 0.15 m further in +x.",
        "front-flip" => "Front flip: one turn clockwise (−2π) in flight, landing and settling.",
        "back-flip" => {
            "Back flip: one turn counter-clockwise (+2π) in flight, landing and settling."
        }
        _ => "",
    }
}

fn opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_else(|| "—".into())
}

fn summary_row(entry: &ReportEntry, sub: &str) -> String {
    let s = &entry.solution.solver;
    format!(
        "<tr><td><a href=\"#task-{sub}\">{task}</a></td><td>{status}</td><td>{it}</td><td>{cost}</td>\
         <td>{viol}</td><td>{dual}</td><td>{time}</td><td>{dev}</td></tr>\n",
        task = escape_html(&entry.solution.task),
        status = escape_html(&s.status),
        it = s
            .iterations
            .map(|i| i.to_string())
            .unwrap_or_else(|| "—".into()),
        cost = opt(s.cost),
        viol = opt(s.max_constraint_violation),
        dual = opt(s.dual_infeasibility),
        time = opt(s.solve_seconds),
        dev = opt(entry.replay_deviation),
    )
}

/// Actuation model, time step and any task options beyond the paper, as one line.
fn setup(sol: &SolutionFile) -> String {
    let mut out = format!(
        "actuation: {}; h = {} s; {} knots",
        sol.params.actuation,
        sol.params.h,
        sol.num_knots()
    );
    if let Some(options) = sol.options.as_ref().filter(|o| !o.is_empty()) {
        let list: Vec<String> = options.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        out.push_str(&format!("; options: {}", list.join(", ")));
    }
    out
}

fn section(entry: &ReportEntry, sub: &str, index: usize) -> Result<String, PlotError> {
    let sol = &entry.solution;
    let s = &sol.solver;
    let player = player_fragment(sol, index, false)?;
    let compare = if entry.replay.is_some() {
        format!(
            "<figure><img src=\"{sub}/{COMPARE_STEM}.svg\" alt=\"solver vs simulator, {task}\">\
             <figcaption>Solver (wide, light) vs simulator replay of the same controls (dashed); \
             max deviation {dev} (m or rad).</figcaption></figure>\n",
            task = escape_html(&sol.task),
            dev = opt(entry.replay_deviation),
        )
    } else {
        String::new()
    };
    let replay_link = if entry.replay.is_some() {
        format!(" · <a href=\"{sub}/{COMPARE_STEM}.png\">solver vs simulator (PNG)</a>")
    } else {
        String::new()
    };
    Ok(format!(
        "<h2 id=\"task-{sub}\">{task}</h2>\n<p>{desc}</p>\n<p class=\"setup\">{setup}</p>\n\
         <table class=\"facts\"><tr><th>solver</th><th>status</th><th>iterations</th><th>cost</th>\
         <th>max constraint violation</th><th>dual infeasibility</th><th>solve time [s]</th>\
         <th>replay deviation [m or rad]</th><th>knots</th></tr>\n\
         <tr><td>{name}</td><td>{status}</td><td>{it}</td><td>{cost}</td><td>{viol}</td><td>{dual}</td>\
         <td>{time}</td><td>{dev}</td><td>{n}</td></tr></table>\n\
         {player}\n<p class=\"links\"><a href=\"{sub}/{HTML_FILE}\">player page</a> · \
         <a href=\"{sub}/{GIF_FILE}\">animated GIF</a> · \
         <a href=\"{sub}/{TRAJECTORY_STEM}.png\">figure (PNG)</a> · \
         <a href=\"{sub}/{TRAJECTORY_STEM}.svg\">figure (SVG)</a>{replay_link}</p>\n{compare}",
        task = escape_html(&sol.task),
        desc = escape_html(describe(&sol.task)),
        setup = escape_html(&setup(sol)),
        name = escape_html(&s.name),
        status = escape_html(&s.status),
        it = s
            .iterations
            .map(|i| i.to_string())
            .unwrap_or_else(|| "—".into()),
        cost = opt(s.cost),
        viol = opt(s.max_constraint_violation),
        dual = opt(s.dual_infeasibility),
        time = opt(s.solve_seconds),
        dev = opt(entry.replay_deviation),
        n = sol.num_knots(),
    ))
}
