//! The figure of a parameter sweep: a few quantities (cost, iterations, diagnostics)
//! against the first swept parameter, one curve per combination of the others.
//!
//! It knows nothing of how the sweep was run: the caller hands it the panels as plain
//! points.

use std::path::{Path, PathBuf};

use crate::plot::PlotError;
use crate::plot::panels::{self, Curve, FigureSpec, Panel, Stroke};
use crate::plot::style::{BLUE, BROWN, CYAN, GREEN, ORANGE, PINK, PURPLE, RED};

/// File stem of the figure [`write_sweep_figure`] writes.
pub const SWEEP_STEM: &str = "sweep";

/// One quantity of the figure.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPanel {
    /// Caption.
    pub caption: String,
    /// Y-axis description with unit.
    pub y_desc: String,
    /// `(legend, points)` per curve; points `(parameter value, quantity)`.
    pub curves: Vec<(String, Vec<(f64, f64)>)>,
}

/// A whole sweep figure.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepFigure {
    /// Title line.
    pub title: String,
    /// The swept parameter on the horizontal axis, with unit.
    pub x_desc: String,
    /// The panels, top to bottom.
    pub panels: Vec<SweepPanel>,
}

const COLORS: [plotters::style::RGBColor; 8] =
    [BLUE, ORANGE, GREEN, RED, PURPLE, BROWN, PINK, CYAN];

/// Writes `dir/sweep.svg` and `dir/sweep.png` and returns their paths (SVG first).
///
/// # Errors
/// [`PlotError::Write`] or [`PlotError::Draw`] if an output cannot be written.
pub fn write_sweep_figure(figure: &SweepFigure, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let xs = figure
        .panels
        .iter()
        .flat_map(|p| p.curves.iter().flat_map(|c| c.1.iter().map(|q| q.0)))
        .filter(|x| x.is_finite());
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let (lo, hi) = if lo.is_finite() && hi > lo {
        let pad = 0.03 * (hi - lo);
        (lo - pad, hi + pad)
    } else if lo.is_finite() {
        (lo - 0.5, lo + 0.5)
    } else {
        (0.0, 1.0)
    };
    let panels: Vec<Panel> = figure
        .panels
        .iter()
        .map(|p| Panel {
            caption: p.caption.clone(),
            y_desc: p.y_desc.clone(),
            curves: p
                .curves
                .iter()
                .enumerate()
                .map(|(i, (label, points))| Curve {
                    label: label.clone(),
                    points: points
                        .iter()
                        .copied()
                        .filter(|q| q.0.is_finite() && q.1.is_finite())
                        .collect(),
                    color: COLORS[i % COLORS.len()],
                    stroke: Stroke::Markers,
                })
                .collect(),
        })
        .collect();
    let spec = FigureSpec {
        title: figure.title.clone(),
        x_start: lo,
        t_end: hi,
        x_desc: figure.x_desc.clone(),
        stance: Vec::new(),
        size: panels::figure_size(panels.len()),
        panels,
    };
    let (_, paths) = panels::write_svg_and_png(&spec, dir, SWEEP_STEM)?;
    Ok(paths)
}
