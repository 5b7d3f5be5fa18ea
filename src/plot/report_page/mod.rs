//! The HTML report: per task its interactive animation beside its figures, a row of facts,
//! where a simulator replay is given the solver-vs-simulator figure, and where a continuous
//! replay is given its verdict and the plan-vs-replay figure — the paper's Results section,
//! reproduced from solution files, with each physical task of PROBLEM.md §6 shown beside the
//! paper task of the same motion. Everything is written under one directory and referenced
//! by relative paths, with the solution files themselves; nothing on the network.
//! (The application's report job solves and replays the tasks and calls this.)
//!
//! - `facts`: the cells of the summary table and of each section's facts, and their
//!   shading.
//! - `sections`: one task's section, and the section of a motion that pairs a paper task
//!   with its physical counterpart.

mod facts;
mod sections;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::io::SolutionFile;
use crate::ocp::tasks::paper_counterpart;
use crate::plot::PlotError;
use crate::plot::animation_gif::{
    GIF_FILE, GifOptions, write_animation_gif, write_animation_gifs_on_one_scale,
};
use crate::plot::animation_html::{HTML_FILE, PLAYER_CSS, PLAYER_JS, write_animation_html};
use crate::plot::compare::{write_plan_vs_replay, write_solver_vs_simulator};
use crate::plot::figures::write_figures;
use crate::plot::markup::{escape_html, slug};
use crate::plot::series::checked;
use crate::replay::ReplayReport;

/// One task of the report.
#[derive(Debug, Clone)]
pub struct ReportEntry {
    /// The optimizer's solution.
    pub solution: SolutionFile,
    /// The implicit-Euler simulator's replay of the solution's controls (same knots), if
    /// run (PROBLEM.md §3; a Hermite–Simpson plan has none: the simulator integrates
    /// implicit Euler).
    pub replay: Option<SolutionFile>,
    /// Largest |solver − replay| over every knot and state component (m, rad, m/s, rad/s),
    /// if a replay was run.
    pub replay_deviation: Option<f64>,
    /// The continuous replay of the solution's controls (PROBLEM.md §9,
    /// [`crate::replay::replay_file`]): `None` if it was not run, `Some(Err(reason))` if it
    /// could not be carried out (shown as a failed check).
    pub continuous: Option<Result<ReplayReport, String>>,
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
/// File name of each task's continuous replay (its `replayed` trajectory as a solution
/// file) in its report directory, when there is one — the name `hopper replay` writes.
pub const CONTINUOUS_REPLAY_FILE: &str = "replay.json";
/// File name of the animation of each task's continuous replay, when there is one.
pub const CONTINUOUS_REPLAY_GIF: &str = "replay.gif";

/// What the page shows, in order: a task on its own, or a paper task and its physical
/// counterpart side by side (indices into the entries).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Block {
    /// One task's section.
    Single(usize),
    /// The section of one motion: the paper's plan and the physical leg's.
    Pair {
        /// The paper task's entry.
        paper: usize,
        /// The physical task's entry.
        physical: usize,
    },
}

impl Block {
    /// The entries of the block, in the order they are shown.
    fn entries(self) -> Vec<usize> {
        match self {
            Block::Single(i) => vec![i],
            Block::Pair { paper, physical } => vec![paper, physical],
        }
    }
}

/// Pairs every entry of a physical task (PROBLEM.md §6) with the first entry, not yet
/// paired, of its paper counterpart ([`paper_counterpart`]); the others stand alone. Blocks
/// come in the order of their first entry.
fn layout(entries: &[ReportEntry]) -> Vec<Block> {
    let n = entries.len();
    let mut partner: Vec<Option<usize>> = vec![None; n];
    for i in 0..n {
        let Some(paper) = paper_counterpart(&entries[i].solution.task) else {
            continue;
        };
        if let Some(j) =
            (0..n).find(|&j| j != i && partner[j].is_none() && entries[j].solution.task == paper)
        {
            partner[i] = Some(j);
            partner[j] = Some(i);
        }
    }
    let mut blocks = Vec::with_capacity(n);
    for (i, p) in partner.iter().enumerate() {
        match *p {
            None => blocks.push(Block::Single(i)),
            Some(j) if j > i => {
                let physical_first = paper_counterpart(&entries[i].solution.task).is_some();
                let (paper, physical) = if physical_first { (j, i) } else { (i, j) };
                blocks.push(Block::Pair { paper, physical });
            }
            Some(_) => {}
        }
    }
    blocks
}

/// Writes `dir/index.html` and, per entry, a directory `dir/<task>/` (task name made
/// file-safe, suffixed `-2`, `-3`, … if repeated) holding `solution.json`,
/// `trajectory.svg`/`.png`, `animation.gif`, `animation.html`; with a simulator replay,
/// `simulation.json` and `solver_vs_simulator.svg`/`.png`; with a continuous replay,
/// `replay.json`, `replay.svg`/`.png` (plan vs replay) and `replay.gif`. Returns the path of
/// `index.html`. The GIFs of a motion's section (below) are drawn on one scale.
///
/// The page opens with a summary table of every entry (status, iterations, cost, max
/// constraint violation, dual infeasibility, solve time, simulator replay deviation, the
/// height of the leg's lowest point in flight, the smallest λy in stance and the other
/// signs of an unphysical motion of PROBLEM.md §6, then the continuous replay's largest
/// |Δθ|, largest centre distance and verdict, `not confirmed` shaded). Then come the
/// sections, in the order of the entries: an entry of a physical task (`back-flip-physical`)
/// is shown in one section with the first entry of its paper counterpart (`back-flip`),
/// where both are given, at the place of the first of the two: the animations of the
/// paper's plan, of its continuous replay, of the physical plan and of its replay in a row,
/// a table of both replays' deviations and verdicts, then each plan's own section. Any other
/// entry has its own section: its facts, the interactive player with the figure beside it,
/// its notes, the comparison figures and the continuous replay's report. `note` is shown as
/// plain text under the introduction (what produced the report); an empty `note` shows
/// nothing.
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
        if let Some(Ok(r)) = &entry.continuous {
            checked(&r.replayed, "continuous replay")?;
        }
    }
    let mut used = BTreeSet::new();
    let mut dirs = Vec::with_capacity(entries.len());
    let mut subs = Vec::with_capacity(entries.len());
    for entry in entries {
        let sol = &entry.solution;
        let base = slug(&sol.task);
        let mut sub = base.clone();
        let mut n = 1;
        while !used.insert(sub.clone()) {
            n += 1;
            sub = format!("{base}-{n}");
        }
        let out = dir.join(&sub);
        write_entry_files(entry, &out)?;
        dirs.push(out);
        subs.push(sub);
    }
    let blocks = layout(entries);
    for block in &blocks {
        write_block_gifs(entries, &dirs, *block)?;
    }
    let mut summary = String::new();
    let mut body = String::new();
    for block in &blocks {
        for i in block.entries() {
            summary.push_str(&facts::summary_row(&entries[i], &subs[i])?);
        }
        body.push_str(&match *block {
            Block::Single(i) => sections::task_section(&entries[i], &subs[i], i, 2)?,
            Block::Pair { paper, physical } => sections::motion_section(
                [&entries[paper], &entries[physical]],
                [&subs[paper], &subs[physical]],
                [paper, physical],
            )?,
        });
    }
    let body = if entries.is_empty() {
        "<p>No tasks.</p>".to_string()
    } else {
        format!(
            "<table class=\"facts summary\">\n<thead><tr><th rowspan=\"2\">task</th>{groups}</tr>\n\
             <tr>{headers}</tr></thead>\n<tbody>\n{summary}</tbody>\n</table>\n{body}",
            groups = facts::FACT_GROUPS,
            headers = facts::FACT_HEADERS,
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

/// Writes the files of one entry into its directory `out`, but for its animated GIFs
/// ([`write_block_gifs`]).
fn write_entry_files(entry: &ReportEntry, out: &Path) -> Result<(), PlotError> {
    let sol = &entry.solution;
    sol.write(&out.join(SOLUTION_FILE))?;
    write_figures(sol, out)?;
    write_animation_html(sol, &out.join(HTML_FILE))?;
    if let Some(replay) = &entry.replay {
        write_solver_vs_simulator(sol, replay, out)?;
        replay.write(&out.join(REPLAY_FILE))?;
    }
    if let Some(Ok(r)) = &entry.continuous {
        r.replayed.write(&out.join(CONTINUOUS_REPLAY_FILE))?;
        write_plan_vs_replay(sol, &r.replayed, out)?;
    }
    Ok(())
}

/// Writes the animated GIFs of a block's entries into their directories `dirs`: each plan's
/// `animation.gif` and, with a continuous replay, `replay.gif`. A task on its own has each
/// GIF on its own scale; the four GIFs of a motion's section (two plans, two replays) share
/// one scale, so that the row compares them as they are.
fn write_block_gifs(
    entries: &[ReportEntry],
    dirs: &[PathBuf],
    block: Block,
) -> Result<(), PlotError> {
    let options = GifOptions::default();
    let mut items: Vec<(&SolutionFile, PathBuf)> = Vec::with_capacity(4);
    for i in block.entries() {
        items.push((&entries[i].solution, dirs[i].join(GIF_FILE)));
        if let Some(Ok(r)) = &entries[i].continuous {
            items.push((&r.replayed, dirs[i].join(CONTINUOUS_REPLAY_GIF)));
        }
    }
    match block {
        Block::Single(_) => {
            for (sol, path) in &items {
                write_animation_gif(sol, path, &options)?;
            }
        }
        Block::Pair { .. } => {
            let items: Vec<(&SolutionFile, &Path)> =
                items.iter().map(|(s, p)| (*s, p.as_path())).collect();
            write_animation_gifs_on_one_scale(&items, &options)?;
        }
    }
    Ok(())
}

const REPORT_CSS: &str = "body { margin: 20px; background: #fafafa; color: #282828; \
font-family: \"DejaVu Sans\", Verdana, sans-serif; }\n\
h1 { font-size: 24px; } h2 { font-size: 20px; margin-top: 36px; border-top: 1px solid #ccc; \
padding-top: 16px; }\n\
h3 { font-size: 17px; margin-top: 28px; border-top: 1px dashed #ccc; padding-top: 12px; }\n\
table.facts { border-collapse: collapse; font-size: 13px; margin: 8px 0; }\n\
table.facts th, table.facts td { border: 1px solid #ccc; padding: 3px 6px; text-align: right; }\n\
table.facts th[colspan] { text-align: center; } table.summary { font-size: 12px; }\n\
table.facts th { background: #eee; } table.facts td:first-child, table.facts th:first-child { text-align: left; white-space: nowrap; }\n\
table.facts td.bad { background: #f6d5d5; color: #8a1010; font-weight: bold; }\n\
table.facts td.warn { background: #fbeccf; }\n\
table.facts td.good { background: #dcefd9; color: #1d5e1d; font-weight: bold; }\n\
.links, .setup, .note { font-size: 14px; } p.remark { background: #fbeccf; padding: 4px 8px; }\n\
figure { margin: 12px 0; } figure img { max-width: 900px; width: 100%; }\n\
.gif-row { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; }\n\
.gif-row figure { flex: 1 1 280px; max-width: 420px; margin: 8px 0; }\n\
.gif-row figure img { width: 100%; background: #fff; border: 1px solid #ddd; }\n\
.gif-row figcaption, figure figcaption { font-size: 13px; }\n\
.gif-row .missing { border: 1px dashed #c66; padding: 24px 8px; font-size: 13px; }\n\
span.bad { background: #f6d5d5; color: #8a1010; font-weight: bold; padding: 0 3px; }\n\
span.good { background: #dcefd9; color: #1d5e1d; font-weight: bold; padding: 0 3px; }\n\
span.nw { white-space: nowrap; }\n\
pre.replay { font-size: 12px; background: #f0f0f0; padding: 6px 8px; overflow-x: auto; }\n";

const INTRO: &str = "<p>Trajectories of the planar two-link hopper (PROBLEM.md): for each task \
the optimized motion, drawn to scale, beside its time series (stance phases shaded, the \
reference dashed), and the solver's figures of merit. Where the simulator replayed the \
optimized controls, its trajectory is overlaid on the solver's (the paper's Fig. 3).</p>\n\
<p>The five columns headed <em>physical?</em> tell what is physical (PROBLEM.md §6), \
shaded where a motion is not: \
a leg that passes below the ground in flight (negative height of its lowest point, which is \
named), a ground that pulls the foot down in stance (negative λy), a contact force outside \
the friction cone (|λx|/λy above the task's μ, or 0.8 where the task has none), a torque \
beyond the task's limit (or 50 N·m). The fifth is the largest spread of angular \
momentum about the centre of mass over a flight, relative to its size: a real leg conserves \
it (knee actuation), the paper's actuation need not. The paper's formulation allows all of \
these; <code>--actuation knee --unilateral --friction 0.8 --foot-clearance --torque-limit \
50</code> forbid them (the knee and hip are not kept above the ground). The simulator replay \
deviation is the largest difference of any state component (m, rad, m/s, rad/s) between the \
solution and the implicit-Euler simulator's replay of its controls: it checks the \
transcription, and a Hermite–Simpson (HS) plan has none. A status other than converged is shaded \
red.</p>\n\
<p>The three columns headed <em>continuous replay</em> are what is real (PROBLEM.md §9): the plan's controls replayed \
through the continuous hybrid dynamics of the leg (RK4, the foot pinned in stance, a plastic \
impact at touch-down), the largest |Δθ1|, |Δθ2| (rad) and distance between the centres of \
link 1 (m) from the plan at any knot, and the verdict: a plan is <em>confirmed</em> when \
both angles stay within 0.05 rad and the centre within 1 cm and, for a task with unilateral \
contact or friction, the replay's contact force stays within 1 N of what they allow; \
<em>not confirmed</em> is shaded red. Each physical task (PROBLEM.md §6: knee motor, a ground \
that only pushes inside a μ = 0.8 cone, the foot above the ground in flight, |τ| ≤ 50 N·m, \
Hermite–Simpson) is shown beside the paper's task of the same motion, with the animations of \
both plans and of both replays in a row.</p>";
