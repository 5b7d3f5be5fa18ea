//! The facts of an entry as table cells, shared by the summary table and each section:
//! the solve, the signs of an unphysical motion (PROBLEM.md §6) and the replays (§3, §9),
//! shaded where they fail.

use crate::io::SolutionFile;
use crate::plot::PlotError;
use crate::plot::markup::{escape_html, num};
use crate::replay::ReplayReport;

use super::ReportEntry;

/// Limits against which the report shades a plan that has no such option of its own: the
/// friction coefficient and torque limit of PROBLEM.md §6's physical tasks.
const REFERENCE_FRICTION: f64 = 0.8;
/// See [`REFERENCE_FRICTION`]; N·m.
const REFERENCE_TORQUE_LIMIT: f64 = 50.0;
/// Tolerance of the shading: a value past its limit by less than this is not shaded.
const SHADE_TOL: f64 = 1e-6;

/// A number, or a dash where there is none.
pub(super) fn opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_else(|| "—".into())
}

/// A table cell, with class `bad` / `warn` / `good` when flagged.
pub(super) fn cell(text: &str, class: Option<&str>) -> String {
    match class {
        Some(c) => format!("<td class=\"{c}\">{text}</td>"),
        None => format!("<td>{text}</td>"),
    }
}

/// `warn` when `flagged`.
fn warn(flagged: bool) -> Option<&'static str> {
    flagged.then_some("warn")
}

/// Whether a solve's status is a success (`converged`, or `simulated` for a rollout).
pub(super) fn status_ok(sol: &SolutionFile) -> bool {
    sol.solver.status.is_ok()
}

/// The largest |Δθ1|, |Δθ2| of a replay, rad.
pub(super) fn max_angle(r: &ReplayReport) -> f64 {
    r.deviation.theta1.max(r.deviation.theta2)
}

/// The verdict of a continuous replay as a cell's text and class: `confirmed` (`good`),
/// `not confirmed` (`bad`), `replay failed` (`bad`), or a dash when none was run.
pub(super) fn verdict(entry: &ReportEntry) -> (&'static str, Option<&'static str>) {
    match &entry.continuous {
        None => ("—", None),
        Some(Err(_)) => ("replay failed", Some("bad")),
        Some(Ok(r)) if r.confirmed => ("confirmed", Some("good")),
        Some(Ok(_)) => ("not confirmed", Some("bad")),
    }
}

/// The simulator replay's deviation: the number, a dash, or why a Hermite–Simpson plan has
/// none.
fn simulator_deviation(entry: &ReportEntry) -> String {
    match entry.replay_deviation {
        Some(d) => num(d),
        None if entry.replay.is_none() && is_hermite_simpson(&entry.solution) => "none (HS)".into(),
        None => "—".into(),
    }
}

/// Whether a plan was transcribed with Hermite–Simpson (PROBLEM.md §9).
pub(super) fn is_hermite_simpson(sol: &SolutionFile) -> bool {
    sol.params.scheme == crate::ocp::Scheme::HermiteSimpson
}

/// The three cells of the continuous replay: largest |Δθ| (rad), largest centre distance
/// (m), verdict; each deviation shaded `warn` past its tolerance, the verdict `bad` unless
/// confirmed.
fn continuous_cells(entry: &ReportEntry) -> String {
    let (angle, center) = match &entry.continuous {
        Some(Ok(r)) => {
            let a = max_angle(r);
            (
                cell(&num(a), warn(a > r.tolerances.angle)),
                cell(
                    &num(r.deviation.center),
                    warn(r.deviation.center > r.tolerances.center),
                ),
            )
        }
        _ => (cell("—", None), cell("—", None)),
    };
    let (text, class) = verdict(entry);
    [angle, center, cell(text, class)].concat()
}

/// The cells that the summary row and a section's facts share: status, iterations, cost,
/// max constraint violation, dual infeasibility, solve time, simulator replay deviation,
/// lowest point in flight, smallest λy in stance, largest |λx|/λy, largest torques,
/// angular momentum spread in flight, then the continuous replay's largest |Δθ|, largest
/// centre distance and verdict.
pub(super) fn fact_cells(entry: &ReportEntry) -> Result<String, PlotError> {
    let sol = &entry.solution;
    let s = &sol.solver;
    let d = diagnostics(sol)?;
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
        cell(
            &escape_html(s.status.as_str()),
            (!status_ok(sol)).then_some("bad"),
        ),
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
        cell(&simulator_deviation(entry), None),
        cell(
            &lowest_text,
            warn(lowest.is_some_and(|p| p.height < -SHADE_TOL)),
        ),
        cell(
            &opt(d.min_stance_lambda_y),
            warn(d.min_stance_lambda_y.is_some_and(|l| l < -SHADE_TOL)),
        ),
        cell(
            &opt(d.max_friction_ratio),
            warn(d.max_friction_ratio.is_some_and(|r| r > mu + SHADE_TOL)),
        ),
        cell(&torque_text, warn(over_limit)),
        cell(
            &spread.map_or_else(|| "—".into(), |r| format!("{:.2}%", 100.0 * r)),
            None,
        ),
        continuous_cells(entry),
    ]
    .concat())
}

/// The diagnostics of a solution's trajectory, recomputed from it.
pub(super) fn diagnostics(sol: &SolutionFile) -> Result<crate::ocp::Diagnostics, PlotError> {
    crate::io::diagnostics_of(sol).map_err(|source| PlotError::Solution {
        which: "solution".into(),
        source,
    })
}

/// Header cells matching [`fact_cells`] (the second header row, under [`FACT_GROUPS`]).
pub(super) const FACT_HEADERS: &str = "<th>status</th><th>iterations</th><th>cost</th>\
<th>max constraint violation</th><th>dual infeasibility</th><th>solve time [s]</th>\
<th>simulator replay deviation</th><th>lowest point in flight [m]</th>\
<th>smallest λy in stance [N]</th><th>largest |λx|/λy in stance</th>\
<th>largest |torque| [N·m]</th><th>angular momentum spread in flight</th>\
<th>max |Δθ| [rad]</th><th>max centre distance [m]</th><th>verdict</th>";

/// The first header row over [`FACT_HEADERS`], after a first column spanning both rows:
/// the solve, the signs of an unphysical motion (PROBLEM.md §6), the continuous replay
/// (§9).
pub(super) const FACT_GROUPS: &str = "<th colspan=\"7\">solve</th>\
<th colspan=\"5\">physical? (PROBLEM.md §6)</th><th colspan=\"3\">continuous replay (§9)</th>";

/// The summary table's row of an entry, its name linking to its section.
pub(super) fn summary_row(entry: &ReportEntry, sub: &str) -> Result<String, PlotError> {
    Ok(format!(
        "<tr><td><a href=\"#task-{sub}\">{task}</a></td>{cells}</tr>\n",
        task = escape_html(&entry.solution.task),
        cells = fact_cells(entry)?,
    ))
}

/// Header cells matching [`replay_cells`].
pub(super) const REPLAY_HEADERS: &str = "<th>transcription</th><th>actuation</th>\
<th>cost</th><th>max |Δθ1| [rad]</th><th>max |Δθ2| [rad]</th>\
<th>max centre distance [m]</th><th>foot height at touch-down [m]</th>\
<th>smallest λy in the replay [N]</th><th>largest |λx| − μλy in the replay [N]</th>\
<th>continuous replay</th>";

/// One plan's row of a motion's replay table: transcription, actuation, the plan's cost,
/// then its continuous replay's largest |Δθ1|, |Δθ2| (rad) and centre distance (m), the
/// foot's height at each touch-down (m), the replay's smallest λy and largest friction-cone
/// excess (N) and the verdict. Deviations past the tolerances of the verdict are shaded
/// `warn`, as is a ground that pulls by more than its force tolerance and a force outside
/// the cone by more; a foot more than the centre tolerance off the ground at touch-down
/// too.
pub(super) fn replay_cells(entry: &ReportEntry) -> String {
    let sol = &entry.solution;
    let mut cells = vec![
        cell(sol.params.scheme.name(), None),
        cell(&escape_html(&sol.params.actuation), None),
        cell(&opt(sol.solver.cost), None),
    ];
    match &entry.continuous {
        Some(Ok(r)) => {
            let t = &r.tolerances;
            let dev = &r.deviation;
            cells.push(cell(&num(dev.theta1), warn(dev.theta1 > t.angle)));
            cells.push(cell(&num(dev.theta2), warn(dev.theta2 > t.angle)));
            cells.push(cell(&num(dev.center), warn(dev.center > t.center)));
            let feet: Vec<String> = r.landings.iter().map(|l| num(l.foot_height)).collect();
            let off_ground = r.landings.iter().any(|l| l.foot_height.abs() > t.center);
            cells.push(cell(
                &if feet.is_empty() {
                    "—".into()
                } else {
                    feet.join(", ")
                },
                warn(off_ground),
            ));
            let ly = r.min_stance_lambda_y.map(|m| m.value);
            cells.push(cell(&opt(ly), warn(ly.is_some_and(|l| l < -t.force))));
            let excess = r.friction.and_then(|f| f.max_excess).map(|e| e.value);
            cells.push(cell(
                &opt(excess),
                warn(excess.is_some_and(|e| e > t.force)),
            ));
        }
        _ => cells.extend((0..6).map(|_| cell("—", None))),
    }
    let (text, class) = verdict(entry);
    cells.push(cell(text, class));
    cells.concat()
}
