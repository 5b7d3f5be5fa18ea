//! The sections of the report: one task's (facts, player, figures, links, replays), and one
//! motion's, which puts a paper task and its physical counterpart side by side.

use crate::io::SolutionFile;
use crate::plot::PlotError;
use crate::plot::animation_gif::GIF_FILE;
use crate::plot::animation_html::{HTML_FILE, player_fragment};
use crate::plot::compare::{COMPARE_STEM, REPLAY_STEM};
use crate::plot::figures::TRAJECTORY_STEM;
use crate::plot::markup::{escape_html, num};

use super::facts::{
    FACT_GROUPS, FACT_HEADERS, REPLAY_HEADERS, diagnostics, fact_cells, is_hermite_simpson,
    max_angle, opt, replay_cells, status_ok, verdict,
};
use super::{
    CONTINUOUS_REPLAY_FILE, CONTINUOUS_REPLAY_GIF, REPLAY_FILE, ReportEntry, SOLUTION_FILE,
};

/// "back-flip" → "Back flip": a motion's name as a title.
fn title(task: &str) -> String {
    let words = task.replace('-', " ");
    let mut chars = words.chars();
    match chars.next() {
        Some(first) => first.to_uppercase().chain(chars).collect(),
        None => String::new(),
    }
}

/// Transcription, actuation model, time step and any task options beyond the paper, as
/// one line.
fn setup(sol: &SolutionFile) -> String {
    let mut out = format!(
        "actuation: {}; h = {} s; {} knots",
        sol.params.actuation,
        sol.params.h,
        sol.num_knots()
    );
    if is_hermite_simpson(sol) {
        out.push_str("; transcription: hermite-simpson");
    }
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

/// A verdict as an inline, shaded span.
fn verdict_span(entry: &ReportEntry) -> String {
    match verdict(entry) {
        (text, Some(class)) => format!("<span class=\"{class}\">{text}</span>"),
        (text, None) => text.to_string(),
    }
}

/// What the section says about the continuous replay: its verdict and report lines, the
/// plan-vs-replay figure and its links; or why it could not be carried out.
fn continuous_part(entry: &ReportEntry, sub: &str) -> String {
    let task = escape_html(&entry.solution.task);
    match &entry.continuous {
        None => String::new(),
        Some(Err(e)) => format!(
            "<p class=\"remark\">The continuous replay (PROBLEM.md §9) could not be carried \
             out: {}</p>\n",
            escape_html(e)
        ),
        Some(Ok(r)) => {
            let lines = escape_html(&r.lines().join("\n"));
            let replayed = diagnostics(&r.replayed)
                .map(|d| {
                    format!(
                        "<p class=\"setup\">diagnostics of the replay: {}</p>\n",
                        escape_html(&d.summary())
                    )
                })
                .unwrap_or_default();
            format!(
                "<p class=\"setup\">Continuous replay (PROBLEM.md §9): {verdict}; max |Δθ1| \
                 {t1} rad, max |Δθ2| {t2} rad, max centre distance {c} m.</p>\n\
                 <pre class=\"replay\">{lines}</pre>\n{replayed}\
                 <figure><img src=\"{sub}/{REPLAY_STEM}.svg\" alt=\"plan vs continuous replay, \
                 {task}\"><figcaption>Plan (wide, light) vs the continuous replay of the same \
                 controls (dashed).</figcaption></figure>\n\
                 <p class=\"links\"><a href=\"{sub}/{REPLAY_STEM}.png\">plan vs replay (PNG)</a> \
                 · <a href=\"{sub}/{CONTINUOUS_REPLAY_GIF}\">replay (animated GIF)</a> · \
                 <a href=\"{sub}/{CONTINUOUS_REPLAY_FILE}\">continuous replay (JSON)</a></p>\n",
                verdict = verdict_span(entry),
                t1 = num(r.deviation.theta1),
                t2 = num(r.deviation.theta2),
                c = num(r.deviation.center),
            )
        }
    }
}

/// One task's section, under a heading of level `level` (2 on its own, 3 inside a
/// motion's section) with the anchor `task-<sub>`; `index` makes the player's element ids
/// unique on the page.
pub(super) fn task_section(
    entry: &ReportEntry,
    sub: &str,
    index: usize,
    level: u8,
) -> Result<String, PlotError> {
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
    } else if is_hermite_simpson(sol) {
        "<p class=\"setup\">No simulator replay: the simulator integrates implicit Euler and \
         this plan is Hermite–Simpson (PROBLEM.md §9), so the solver-vs-simulator check of the \
         transcription does not apply; the continuous replay checks the plan.</p>\n"
            .to_string()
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
        "<h{level} id=\"task-{sub}\">{task}</h{level}>\n<p>{desc}</p>\n\
         <p class=\"setup\">{setup}</p>\n\
         <p class=\"setup\">diagnostics: {diagnostics}</p>\n\
         <table class=\"facts\"><tr><th rowspan=\"2\">solver</th>{FACT_GROUPS}</tr>\n\
         <tr>{FACT_HEADERS}</tr>\n\
         <tr><td>{name}</td>{cells}</tr></table>\n{notes}\
         {player}\n<p class=\"links\"><a href=\"{sub}/{HTML_FILE}\">player page</a> · \
         <a href=\"{sub}/{GIF_FILE}\">animated GIF</a> · \
         <a href=\"{sub}/{TRAJECTORY_STEM}.png\">figure (PNG)</a> · \
         <a href=\"{sub}/{TRAJECTORY_STEM}.svg\">figure (SVG)</a> · \
         <a href=\"{sub}/{SOLUTION_FILE}\">solution (JSON)</a>{replay_links}</p>\n{compare}\
         {continuous}",
        task = escape_html(&sol.task),
        desc = escape_html(sol.description.as_deref().unwrap_or_default()),
        setup = escape_html(&setup(sol)),
        diagnostics = escape_html(&diagnostics(sol)?.summary()),
        name = escape_html(&sol.solver.name),
        cells = fact_cells(entry)?,
        continuous = continuous_part(entry, sub),
    ))
}

/// The caption of a plan's animation: who planned it, its status (shaded unless
/// converged) and cost.
fn plan_caption(who: &str, entry: &ReportEntry) -> String {
    let sol = &entry.solution;
    let status = escape_html(sol.solver.status.as_str());
    let status = if status_ok(sol) {
        status
    } else {
        format!("<span class=\"bad\">{status} (not converged)</span>")
    };
    format!(
        "<b>{who}</b> ({task}; {scheme}, {actuation} actuation): {status}, cost {cost}",
        task = escape_html(&sol.task),
        scheme = sol.params.scheme.name(),
        actuation = escape_html(&sol.params.actuation),
        cost = opt(sol.solver.cost),
    )
}

/// The two figures of one plan in a motion's row: its animation, and its continuous
/// replay's (or why there is none).
fn gif_pair(who: &str, entry: &ReportEntry, sub: &str) -> String {
    let task = escape_html(&entry.solution.task);
    let plan = format!(
        "<figure><a href=\"#task-{sub}\"><img src=\"{sub}/{GIF_FILE}\" alt=\"{who}, {task}\">\
         </a><figcaption>{caption}</figcaption></figure>\n",
        caption = plan_caption(who, entry),
    );
    let replay = match &entry.continuous {
        Some(Ok(r)) => format!(
            "<figure><img src=\"{sub}/{CONTINUOUS_REPLAY_GIF}\" alt=\"continuous replay of the \
             {who}, {task}\"><figcaption><b>its continuous replay</b>: {verdict}; <span class=\"nw\">max |Δθ| \
             {a} rad</span>, <span class=\"nw\">centre {c} m</span></figcaption></figure>\n",
            verdict = verdict_span(entry),
            a = num(max_angle(r)),
            c = num(r.deviation.center),
        ),
        Some(Err(e)) => format!(
            "<figure><div class=\"missing\">No continuous replay: {}</div><figcaption><b>its \
             continuous replay</b>: {}</figcaption></figure>\n",
            escape_html(e),
            verdict_span(entry),
        ),
        None => "<figure><div class=\"missing\">No continuous replay was run.</div>\
                 <figcaption><b>its continuous replay</b></figcaption></figure>\n"
            .to_string(),
    };
    plan + &replay
}

/// The section of one motion: `entries` = [paper task, physical task], `subs` their
/// directories, `indices` their players' indices. A heading with the anchor
/// `motion-<paper sub>`, the four animations in a row (the paper's plan, its continuous
/// replay, the physical plan, its replay), a table of both replays, then each plan's own
/// section.
pub(super) fn motion_section(
    entries: [&ReportEntry; 2],
    subs: [&str; 2],
    indices: [usize; 2],
) -> Result<String, PlotError> {
    let [paper, physical] = entries;
    let motion = escape_html(&title(&paper.solution.task));
    let gifs =
        gif_pair("paper's plan", paper, subs[0]) + &gif_pair("physical plan", physical, subs[1]);
    let rows: String = entries
        .iter()
        .zip(subs)
        .map(|(e, sub)| {
            format!(
                "<tr><td><a href=\"#task-{sub}\">{task}</a></td>{cells}</tr>\n",
                task = escape_html(&e.solution.task),
                cells = replay_cells(e),
            )
        })
        .collect();
    Ok(format!(
        "<section class=\"motion\" id=\"motion-{sub}\">\n\
         <h2>{motion}: the paper's plan and the physical leg's</h2>\n<p>{desc}</p>\n\
         <p class=\"setup\">Left, the plan of the paper's formulation and what its controls \
         do to the continuous leg; right, the plan of the physical leg (PROBLEM.md §6) and \
         its replay. The four animations are drawn on one scale.</p>\n\
         <div class=\"gif-row\">\n{gifs}</div>\n\
         <table class=\"facts replays\"><thead><tr><th>plan</th>{REPLAY_HEADERS}</tr></thead>\n\
         <tbody>\n{rows}</tbody></table>\n{paper_section}{physical_section}</section>\n",
        sub = subs[0],
        desc = escape_html(paper.solution.description.as_deref().unwrap_or_default()),
        paper_section = task_section(paper, subs[0], indices[0], 3)?,
        physical_section = task_section(physical, subs[1], indices[1], 3)?,
    ))
}
