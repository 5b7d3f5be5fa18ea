//! Solver vs simulator (the paper's Fig. 3): an optimized trajectory overlaid with the
//! simulator's replay of its own controls.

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
    checked(sol, "solution")?;
    checked(replay, "replay")?;
    check_same_grid(sol, replay)?;
    let (_, paths) = panels::write_svg_and_png(&compare_spec(sol, replay), dir, COMPARE_STEM)?;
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

/// One quantity of a comparison panel: name, colour, solver points, simulator points.
type Pair<'a> = (&'a str, RGBColor, Vec<(f64, f64)>, Vec<(f64, f64)>);

fn pair_panel(caption: &str, y_desc: &str, unit: &str, series: [Pair<'_>; 2]) -> Panel {
    let gap = series
        .iter()
        .map(|(_, _, a, b)| max_gap(a, b))
        .fold(0.0, f64::max);
    let mut curves = Vec::with_capacity(4);
    for (name, color, solver, sim) in series {
        curves.push(Curve {
            label: format!("{name} solver"),
            points: solver,
            color,
            stroke: Stroke::Wide,
        });
        curves.push(Curve {
            label: format!("{name} simulator"),
            points: sim,
            color,
            stroke: Stroke::Dashed,
        });
    }
    Panel {
        caption: format!("{caption} — max |solver − simulator| = {} {unit}", num(gap)),
        y_desc: y_desc.to_string(),
        curves,
    }
}

fn compare_spec(sol: &SolutionFile, replay: &SolutionFile) -> FigureSpec {
    let q = |f: &SolutionFile, i| knot_series(f, &f.x, i);
    let l = |f: &SolutionFile, i| step_series(f, &f.lambda, i);
    let panels = vec![
        pair_panel(
            "centre of link 1",
            "position [m]",
            "m",
            [
                ("x", BLUE, q(sol, 0), q(replay, 0)),
                ("y", ORANGE, q(sol, 1), q(replay, 1)),
            ],
        ),
        pair_panel(
            "link angles",
            "angle [rad]",
            "rad",
            [
                ("θ1", GREEN, q(sol, 2), q(replay, 2)),
                ("θ2", PURPLE, q(sol, 3), q(replay, 3)),
            ],
        ),
        pair_panel(
            "contact force on the foot",
            "force [N]",
            "N",
            [
                ("λx", RED, l(sol, 0), l(replay, 0)),
                ("λy", CYAN, l(sol, 1), l(replay, 1)),
            ],
        ),
    ];
    FigureSpec {
        title: format!("{} — solver vs simulator", sol.task),
        t_end: final_time(sol),
        stance: stance_intervals(sol),
        size: panels::figure_size(panels.len()),
        panels,
    }
}
