//! The time-series figure of one solution: position of link 1's centre, link angles (with
//! the reference dashed), contact forces and torques, stance phases shaded.

use std::path::{Path, PathBuf};

use crate::io::SolutionFile;
use crate::plot::PlotError;
use crate::plot::markup::headline;
use crate::plot::panels::{self, Curve, FigureSpec, Panel, RenderedSvg, Stroke};
use crate::plot::series::{checked, final_time, knot_series, stance_intervals, step_series};
use crate::plot::style::{BLUE, BROWN, CYAN, GREEN, ORANGE, PINK, PURPLE, RED};

/// File stem of the figure that [`write_figures`] writes.
pub const TRAJECTORY_STEM: &str = "trajectory";

/// Writes `dir/trajectory.svg` and `dir/trajectory.png` (900 × 970 px) for `sol`, creating
/// `dir`, and returns their paths (SVG first).
///
/// Four panels over time t (s): x and y of link 1's centre (m); θ1 and θ2 (rad, from +y,
/// counter-clockwise positive); the contact force λx, λy on the foot (N); the torques τ1, τ2
/// (τa, τk with the knee actuation; N·m). The reference trajectory is overlaid dashed on the first two; forces and torques
/// are drawn constant over their step. Stance phases are shaded, and the title carries the
/// task, solver status, iterations and cost.
///
/// # Errors
/// [`PlotError::Solution`] if `sol` fails [`SolutionFile::validate`]; [`PlotError::Write`]
/// or [`PlotError::Draw`] if an output cannot be written.
pub fn write_figures(sol: &SolutionFile, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    checked(sol, "solution")?;
    let (_, paths) = panels::write_svg_and_png(&trajectory_spec(sol), dir, TRAJECTORY_STEM)?;
    Ok(paths)
}

/// The trajectory figure as SVG text with its panel geometry (for the HTML player).
pub(crate) fn render_trajectory_svg(sol: &SolutionFile) -> Result<RenderedSvg, PlotError> {
    checked(sol, "solution")?;
    panels::render_svg(
        &trajectory_spec(sol),
        Path::new(&format!("{TRAJECTORY_STEM}.svg")),
    )
}

fn curve(
    label: &str,
    points: Vec<(f64, f64)>,
    color: plotters::style::RGBColor,
    stroke: Stroke,
) -> Curve {
    Curve {
        label: label.to_string(),
        points,
        color,
        stroke,
    }
}

fn trajectory_spec(sol: &SolutionFile) -> FigureSpec {
    let (x, r) = (&sol.x, &sol.reference);
    let state_panel =
        |caption: &str, y_desc: &str, comps: [(usize, &str, plotters::style::RGBColor); 2]| Panel {
            caption: caption.to_string(),
            y_desc: y_desc.to_string(),
            curves: comps
                .iter()
                .flat_map(|&(i, name, color)| {
                    [
                        curve(name, knot_series(sol, x, i), color, Stroke::Solid),
                        curve(
                            &format!("{name} ref."),
                            knot_series(sol, r, i),
                            color,
                            Stroke::Dashed,
                        ),
                    ]
                })
                .collect(),
        };
    let step_panel = |caption: &str,
                      y_desc: &str,
                      rows: &[[f64; 2]],
                      comps: [(&str, plotters::style::RGBColor); 2]| Panel {
        caption: caption.to_string(),
        y_desc: y_desc.to_string(),
        curves: comps
            .iter()
            .enumerate()
            .map(|(i, &(name, color))| curve(name, step_series(sol, rows, i), color, Stroke::Solid))
            .collect(),
    };
    let panels = vec![
        state_panel(
            "centre of link 1",
            "position [m]",
            [(0, "x", BLUE), (1, "y", ORANGE)],
        ),
        state_panel(
            "link angles (from +y, counter-clockwise)",
            "angle [rad]",
            [(2, "θ1", GREEN), (3, "θ2", PURPLE)],
        ),
        step_panel(
            "contact force on the foot",
            "force [N]",
            &sol.lambda,
            [("λx", RED), ("λy", CYAN)],
        ),
        step_panel("torques", "torque [N·m]", &sol.u, {
            let [a, b] = crate::model::Actuation::from_name(&sol.params.actuation)
                .unwrap_or_default()
                .control_names();
            [(a, BROWN), (b, PINK)]
        }),
    ];
    FigureSpec {
        title: headline(sol),
        x_start: 0.0,
        t_end: final_time(sol),
        x_desc: "t [s]".into(),
        stance: stance_intervals(sol),
        size: panels::figure_size(panels.len()),
        panels,
    }
}
