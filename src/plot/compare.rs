//! Two trajectories on the same knots overlaid: solver vs simulator (the paper's Fig. 3, an
//! optimized trajectory and the implicit-Euler simulator's replay of its own controls), and
//! plan vs continuous replay (PROBLEM.md §9, the same controls on the continuous leg).

use std::path::{Path, PathBuf};

use plotters::style::RGBColor;

use crate::io::SolutionFile;
use crate::plot::PlotError;
use crate::plot::markup::num;
use crate::plot::panels::{self, Curve, FigureSpec, Panel, Stroke};
use crate::plot::series::{checked, final_time, knot_series, stance_intervals, step_series};
use crate::plot::style::{BLUE, CYAN, GREEN, ORANGE, PURPLE, RED};

/// File stem of the figure that [`write_solver_vs_simulator`] writes.
pub const COMPARE_STEM: &str = "solver_vs_simulator";

/// File stem of the figure that [`write_plan_vs_replay`] writes.
pub const REPLAY_STEM: &str = "replay";

/// What an overlay calls its figure and its two trajectories.
struct Overlay {
    /// File stem.
    stem: &'static str,
    /// Title after the task name.
    title: &'static str,
    /// Legend names of the first (wide) and second (dashed) trajectory.
    names: [&'static str; 2],
}

const SOLVER_VS_SIMULATOR: Overlay = Overlay {
    stem: COMPARE_STEM,
    title: "solver vs simulator",
    names: ["solver", "simulator"],
};

const PLAN_VS_REPLAY: Overlay = Overlay {
    stem: REPLAY_STEM,
    title: "plan vs continuous replay",
    names: ["plan", "replay"],
};

/// Writes `dir/solver_vs_simulator.svg` and `.png` (900 × 740 px), creating `dir`, and
/// returns their paths (SVG first).
///
/// `sol` is the optimizer's trajectory, `replay` the simulator's rollout of `sol`'s controls
/// from the same initial state (same knots, modes and time step). Three panels over t (s):
/// x, y of link 1's centre (m); θ1, θ2 (rad); λx, λy (N); the solver wide and translucent,
/// the simulator dashed on top, each panel captioned with the largest absolute difference of its curves.
///
/// # Errors
/// [`PlotError::Solution`] if either file fails validation; [`PlotError::Mismatch`] if they
/// differ in knot count, modes or time step; [`PlotError::Write`] / [`PlotError::Draw`] if
/// an output cannot be written.
pub fn write_solver_vs_simulator(
    sol: &SolutionFile,
    replay: &SolutionFile,
    dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    write_overlay(sol, replay, dir, &SOLVER_VS_SIMULATOR)
}

/// Writes `dir/replay.svg` and `.png` (900 × 740 px), creating `dir`, and returns their
/// paths (SVG first).
///
/// `plan` is a planned trajectory, `replay` the continuous replay of its controls
/// (PROBLEM.md §9, [`crate::replay`]) on the same knots, modes and time step. The panels
/// are those of [`write_solver_vs_simulator`]: x, y of link 1's centre (m); θ1, θ2 (rad);
/// λx, λy (N, constant over each step); stance shaded; the plan wide and translucent, the
/// replay dashed on top, each panel captioned with the largest absolute difference.
///
/// # Errors
/// As [`write_solver_vs_simulator`].
pub fn write_plan_vs_replay(
    plan: &SolutionFile,
    replay: &SolutionFile,
    dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    write_overlay(plan, replay, dir, &PLAN_VS_REPLAY)
}

fn write_overlay(
    sol: &SolutionFile,
    replay: &SolutionFile,
    dir: &Path,
    overlay: &Overlay,
) -> Result<Vec<PathBuf>, PlotError> {
    checked(sol, "solution")?;
    checked(replay, "replay")?;
    check_same_grid(sol, replay)?;
    let spec = compare_spec(sol, replay, overlay);
    let (_, paths) = panels::write_svg_and_png(&spec, dir, overlay.stem)?;
    Ok(paths)
}

fn check_same_grid(sol: &SolutionFile, replay: &SolutionFile) -> Result<(), PlotError> {
    let mismatch = |field: &str, reason: String| PlotError::Mismatch {
        field: field.to_string(),
        reason,
    };
    if sol.num_knots() != replay.num_knots() {
        return Err(mismatch(
            "modes",
            format!("{} knots vs {} knots", sol.num_knots(), replay.num_knots()),
        ));
    }
    if let Some(k) = (0..sol.num_knots()).find(|&k| sol.modes[k] != replay.modes[k]) {
        return Err(mismatch("modes", format!("knot {k} differs")));
    }
    let (h, hr) = (sol.params.h, replay.params.h);
    if (h - hr).abs() > 1e-12 * h.abs().max(1.0) {
        return Err(mismatch("params.h", format!("{h} s vs {hr} s")));
    }
    Ok(())
}

/// Largest |a − b| over matching points.
fn max_gap(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p.1 - q.1).abs())
        .fold(0.0, f64::max)
}

/// One quantity of a comparison panel: name, colour, points of the first and of the second
/// trajectory.
type Pair<'a> = (&'a str, RGBColor, Vec<(f64, f64)>, Vec<(f64, f64)>);

fn pair_panel(
    caption: &str,
    y_desc: &str,
    unit: &str,
    names: [&str; 2],
    series: [Pair<'_>; 2],
) -> Panel {
    let gap = series
        .iter()
        .map(|(_, _, a, b)| max_gap(a, b))
        .fold(0.0, f64::max);
    let mut curves = Vec::with_capacity(4);
    for (name, color, solver, sim) in series {
        curves.push(Curve {
            label: format!("{name} {}", names[0]),
            points: solver,
            color,
            stroke: Stroke::Wide,
        });
        curves.push(Curve {
            label: format!("{name} {}", names[1]),
            points: sim,
            color,
            stroke: Stroke::Dashed,
        });
    }
    Panel {
        caption: format!(
            "{caption} — max |{} − {}| = {} {unit}",
            names[0],
            names[1],
            num(gap)
        ),
        y_desc: y_desc.to_string(),
        curves,
    }
}

fn compare_spec(sol: &SolutionFile, replay: &SolutionFile, overlay: &Overlay) -> FigureSpec {
    let names = overlay.names;
    let q = |f: &SolutionFile, i| knot_series(f, &f.x, i);
    let l = |f: &SolutionFile, i| step_series(f, &f.lambda, i);
    let panels = vec![
        pair_panel(
            "centre of link 1",
            "position [m]",
            "m",
            names,
            [
                ("x", BLUE, q(sol, 0), q(replay, 0)),
                ("y", ORANGE, q(sol, 1), q(replay, 1)),
            ],
        ),
        pair_panel(
            "link angles",
            "angle [rad]",
            "rad",
            names,
            [
                ("θ1", GREEN, q(sol, 2), q(replay, 2)),
                ("θ2", PURPLE, q(sol, 3), q(replay, 3)),
            ],
        ),
        pair_panel(
            "contact force on the foot",
            "force [N]",
            "N",
            names,
            [
                ("λx", RED, l(sol, 0), l(replay, 0)),
                ("λy", CYAN, l(sol, 1), l(replay, 1)),
            ],
        ),
    ];
    FigureSpec {
        title: format!("{} — {}", sol.task, overlay.title),
        x_start: 0.0,
        t_end: final_time(sol),
        x_desc: "t [s]".into(),
        stance: stance_intervals(sol),
        size: panels::figure_size(panels.len()),
        panels,
    }
}
