//! The HTML report: per task its interactive animation beside its figures, a row of facts
//! and, where a simulator replay is given, the solver-vs-simulator figure — the paper's
//! Results section, reproduced from solution files. Everything is written under one
//! directory and referenced by relative paths, with the solution files themselves; nothing
//! on the network. ([`crate::report`] is the job that solves the tasks and calls this.)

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
use crate::plot::series::checked;

/// One task of the report.
#[derive(Debug, Clone)]
pub struct ReportEntry {
    /// The optimizer's solution.
    pub solution: SolutionFile,
    /// The simulator's replay of the solution's controls (same knots), if run.
    pub replay: Option<SolutionFile>,
    /// Largest |solver − replay| over every knot and state component (m, rad, m/s, rad/s),
    /// if a replay was run.
    pub replay_deviation: Option<f64>,
    /// Remarks shown in the task's section as plain text (a failed replay, a solve that did
    /// not converge, …).
    pub notes: Vec<String>,
}

/// File name of the report page.
pub const REPORT_FILE: &str = "index.html";
/// File name of each task's solution file in its report directory.
pub const SOLUTION_FILE: &str = "solution.json";
/// File name of each task's simulator replay in its report directory (when there is one).
pub const REPLAY_FILE: &str = "simulation.json";

/// Limits against which the report shades a plan that has no such option of its own: the
/// friction coefficient and torque limit of PROBLEM.md §6's physical tasks.
const REFERENCE_FRICTION: f64 = 0.8;
/// See [`REFERENCE_FRICTION`]; N·m.
const REFERENCE_TORQUE_LIMIT: f64 = 50.0;
/// Tolerance of the shading: a value past its limit by less than this is not shaded.
const SHADE_TOL: f64 = 1e-6;

/// Writes `dir/index.html` and, per entry, a directory `dir/<task>/` (task name made
/// file-safe, suffixed `-2`, `-3`, … if repeated) holding `solution.json`,
/// `trajectory.svg`/`.png`, `animation.gif`, `animation.html` and, with a replay,
/// `simulation.json` and `solver_vs_simulator.svg`/`.png`. Returns the path of `index.html`.
///
/// The page opens with a summary table of every entry (status, iterations, cost, max
/// constraint violation, dual infeasibility, solve time, replay deviation, the height of the
/// leg's lowest point in flight and the smallest λy in stance — PROBLEM.md §6's two signs of
/// an unphysical motion), then holds one section per entry in the given order: its facts, the
/// interactive player with the figure beside it, its notes and the comparison figure.
/// `note` is shown as plain text under the introduction (what produced the report); an
/// empty `note` shows nothing.
///
/// # Errors
/// [`PlotError::Solution`] if a solution or replay is invalid, [`PlotError::Mismatch`] if a
/// replay does not match its solution's knots, [`PlotError::Write`] / [`PlotError::Draw`] if
/// an output cannot be written.
pub fn write_report(dir: &Path, entries: &[ReportEntry], note: &str) -> Result<PathBuf, PlotError> {
    for entry in entries {
        checked(&entry.solution, "solution")?;
        if let Some(replay) = &entry.replay {
            checked(replay, "replay")?;
        }
    }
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
        sol.write(&out.join(SOLUTION_FILE))?;
        write_figures(sol, &out)?;
        write_animation_gif(sol, &out.join(GIF_FILE), &GifOptions::default())?;
        write_animation_html(sol, &out.join(HTML_FILE))?;
        if let Some(replay) = &entry.replay {
            write_solver_vs_simulator(sol, replay, &out)?;
            replay.write(&out.join(REPLAY_FILE))?;
        }
        summary.push_str(&summary_row(entry, &sub)?);
        sections.push_str(&section(entry, &sub, i)?);
    }
    let body = if entries.is_empty() {
        "<p>No tasks.</p>".to_string()
    } else {
        format!(
            "<table class=\"facts\">\n<thead><tr><th>task</th>{FACT_HEADERS}</tr></thead>\n\
             <tbody>\n{summary}</tbody>\n</table>\n{sections}"
        )
    };
    let note = if note.is_empty() {
        String::new()
    } else {
        format!("<p class=\"note\">{}</p>\n", escape_html(note))
    };
    let page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>hopper — results</title>\n<style>\n{REPORT_CSS}{PLAYER_CSS}</style>\n</head>\n\
         <body>\n<h1>hopper — results</h1>\n{INTRO}\n{note}{body}\n<script>\n{PLAYER_JS}</script>\n\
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
table.facts th { background: #eee; } table.facts td:first-child, table.facts th:first-child { text-align: left; white-space: nowrap; }\n\
table.facts td.bad { background: #f6d5d5; color: #8a1010; font-weight: bold; }\n\
table.facts td.warn { background: #fbeccf; }\n\
.links, .setup, .note { font-size: 14px; } p.remark { background: #fbeccf; padding: 4px 8px; }\n\
figure { margin: 12px 0; } figure img { max-width: 900px; width: 100%; }\n";

const INTRO: &str = "<p>Trajectories of the planar two-link hopper (PROBLEM.md): for each task \
the optimized motion, drawn to scale, beside its time series (stance phases shaded, the \
reference dashed), and the solver's figures of merit. Where the simulator replayed the \
optimized controls, its trajectory is overlaid on the solver's (the paper's Fig. 3).</p>\n\
<p>The last five columns tell what is physical (PROBLEM.md §6), shaded where a motion is not: \
a leg that passes below the ground in flight (negative height of its lowest point, which is \
named), a ground that pulls the foot down in stance (negative λy), a contact force outside \
the friction cone (|λx|/λy above the task's μ, or 0.8 where the task has none), a torque \
beyond the task's limit (or 50 N·m). The last column is the largest spread of angular \
momentum about the centre of mass over a flight, relative to its size: a real leg conserves \
it (knee actuation), the paper's actuation need not. The paper's formulation allows all of \
these; <code>--actuation knee --unilateral --friction 0.8 --foot-clearance --torque-limit \
50</code> forbid them (the knee and hip are not kept above the ground). The replay deviation is \
the largest difference of any state component (m, rad, m/s, rad/s) between the solution and \
the simulator's replay of its controls. A status other than converged is shaded red.</p>";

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

/// A table cell, with class `bad` / `warn` when flagged.
fn cell(text: &str, class: Option<&str>) -> String {
    match class {
        Some(c) => format!("<td class=\"{c}\">{text}</td>"),
        None => format!("<td>{text}</td>"),
    }
}

/// The cells that the summary row and a section's facts share: status, iterations, cost,
/// max constraint violation, dual infeasibility, solve time, replay deviation, lowest point
/// in flight, smallest λy in stance.
fn fact_cells(entry: &ReportEntry) -> Result<String, PlotError> {
    let sol = &entry.solution;
    let s = &sol.solver;
    let d = diagnostics(sol)?;
    let status_ok = matches!(s.status.as_str(), "converged" | "simulated");
    let flag = |unphysical: bool| unphysical.then_some("warn");
    let lowest = d.lowest_flight_point.as_ref();
    let lowest_text = lowest.map_or_else(
        || "—".to_string(),
        |p| format!("{} ({})", num(p.height), p.point),
    );
    let mu = sol.options.friction.unwrap_or(REFERENCE_FRICTION);
    let limit = sol
        .options
        .torque_limit
        .unwrap_or([REFERENCE_TORQUE_LIMIT; 2]);
    let over_limit = (0..2).any(|i| d.max_abs_torque[i] > limit[i] + SHADE_TOL);
    let torque_text = format!(
        "{} {} / {} {}",
        escape_html(&d.controls[0]),
        num(d.max_abs_torque[0]),
        escape_html(&d.controls[1]),
        num(d.max_abs_torque[1])
    );
    let spread = d
        .flights
        .iter()
        .filter_map(|f| f.spread_relative)
        .reduce(f64::max);
    Ok([
        cell(&escape_html(&s.status), (!status_ok).then_some("bad")),
        cell(
            &s.iterations
                .map(|i| i.to_string())
                .unwrap_or_else(|| "—".into()),
            None,
        ),
        cell(&opt(s.cost), None),
        cell(&opt(s.max_constraint_violation), None),
        cell(&opt(s.dual_infeasibility), None),
        cell(&opt(s.solve_seconds), None),
        cell(&opt(entry.replay_deviation), None),
        cell(
            &lowest_text,
            flag(lowest.is_some_and(|p| p.height < -SHADE_TOL)),
        ),
        cell(
            &opt(d.min_stance_lambda_y),
            flag(d.min_stance_lambda_y.is_some_and(|l| l < -SHADE_TOL)),
        ),
        cell(
            &opt(d.max_friction_ratio),
            flag(d.max_friction_ratio.is_some_and(|r| r > mu + SHADE_TOL)),
        ),
        cell(&torque_text, flag(over_limit)),
        cell(
            &spread.map_or_else(|| "—".into(), |r| format!("{:.2}%", 100.0 * r)),
            None,
        ),
    ]
    .concat())
}

/// The diagnostics of a solution's trajectory, recomputed from it.
fn diagnostics(sol: &SolutionFile) -> Result<crate::ocp::Diagnostics, PlotError> {
    crate::io::diagnostics_of(sol).map_err(|source| PlotError::Solution {
        which: "solution".into(),
        source,
    })
}

/// Header cells matching [`fact_cells`].
const FACT_HEADERS: &str = "<th>status</th><th>iterations</th><th>cost</th>\
<th>max constraint violation</th><th>dual infeasibility</th><th>solve time [s]</th>\
<th>replay deviation</th><th>lowest point in flight [m]</th><th>smallest λy in stance [N]</th>\
<th>largest |λx|/λy in stance</th><th>largest |torque| [N·m]</th>\
<th>angular momentum spread in flight</th>";

fn summary_row(entry: &ReportEntry, sub: &str) -> Result<String, PlotError> {
    Ok(format!(
        "<tr><td><a href=\"#task-{sub}\">{task}</a></td>{cells}</tr>\n",
        task = escape_html(&entry.solution.task),
        cells = fact_cells(entry)?,
    ))
}

/// Actuation model, time step and any task options beyond the paper, as one line.
fn setup(sol: &SolutionFile) -> String {
    let mut out = format!(
        "actuation: {}; h = {} s; {} knots",
        sol.params.actuation,
        sol.params.h,
        sol.num_knots()
    );
    let o = &sol.options;
    let mut list = Vec::new();
    if o.unilateral {
        list.push("unilateral = true".to_string());
    }
    if let Some(mu) = o.friction {
        list.push(format!("friction = {mu}"));
    }
    if o.foot_clearance {
        list.push("foot_clearance = true".to_string());
    }
    if let Some([t1, t2]) = o.torque_limit {
        list.push(format!("torque_limit = [{t1}, {t2}]"));
    }
    if let Some([lo, hi]) = o.knee_range {
        list.push(format!("knee_range = [{lo}, {hi}]"));
    }
    if !list.is_empty() {
        out.push_str(&format!("; options: {}", list.join(", ")));
    }
    out
}

fn section(entry: &ReportEntry, sub: &str, index: usize) -> Result<String, PlotError> {
    let sol = &entry.solution;
    let player = player_fragment(sol, index, false)?;
    let compare = if entry.replay.is_some() {
        format!(
            "<figure><img src=\"{sub}/{COMPARE_STEM}.svg\" alt=\"solver vs simulator, {task}\">\
             <figcaption>Solver (wide, light) vs simulator replay of the same controls (dashed); \
             largest state deviation {dev} (m, rad, m/s, rad/s).</figcaption></figure>\n",
            task = escape_html(&sol.task),
            dev = opt(entry.replay_deviation),
        )
    } else {
        String::new()
    };
    let replay_links = if entry.replay.is_some() {
        format!(
            " · <a href=\"{sub}/{COMPARE_STEM}.png\">solver vs simulator (PNG)</a> · \
             <a href=\"{sub}/{REPLAY_FILE}\">simulator replay (JSON)</a>"
        )
    } else {
        String::new()
    };
    let notes: String = entry
        .notes
        .iter()
        .map(|n| format!("<p class=\"remark\">{}</p>\n", escape_html(n)))
        .collect();
    Ok(format!(
        "<h2 id=\"task-{sub}\">{task}</h2>\n<p>{desc}</p>\n<p class=\"setup\">{setup}</p>\n\
         <p class=\"setup\">diagnostics: {diagnostics}</p>\n\
         <table class=\"facts\"><tr><th>solver</th>{FACT_HEADERS}</tr>\n\
         <tr><td>{name}</td>{cells}</tr></table>\n{notes}\
         {player}\n<p class=\"links\"><a href=\"{sub}/{HTML_FILE}\">player page</a> · \
         <a href=\"{sub}/{GIF_FILE}\">animated GIF</a> · \
         <a href=\"{sub}/{TRAJECTORY_STEM}.png\">figure (PNG)</a> · \
         <a href=\"{sub}/{TRAJECTORY_STEM}.svg\">figure (SVG)</a> · \
         <a href=\"{sub}/{SOLUTION_FILE}\">solution (JSON)</a>{replay_links}</p>\n{compare}",
        task = escape_html(&sol.task),
        desc = escape_html(describe(&sol.task)),
        setup = escape_html(&setup(sol)),
        diagnostics = escape_html(&diagnostics(sol)?.summary()),
        name = escape_html(&sol.solver.name),
        cells = fact_cells(entry)?,
    ))
}
