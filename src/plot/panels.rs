//! Stacked time-series panels with stance shading and a legend beside each, drawn on any
//! plotters backend; the shared engine of [`figures`](super::figures) and
//! [`compare`](super::compare).

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::Serialize;

use crate::plot::PlotError;
use crate::plot::font::{self, FAMILY};
use crate::plot::markup::tick;
use crate::plot::series::padded_range;
use crate::plot::style::{
    CURVE_WIDTH, DASH, INK, LABEL_SIZE, STANCE_ALPHA, TICK_SIZE, TITLE_SIZE, WIDE_ALPHA, WIDE_WIDTH,
};

/// One curve of a panel.
pub(crate) struct Curve {
    /// Legend text.
    pub label: String,
    /// `(t, value)` points, t in s.
    pub points: Vec<(f64, f64)>,
    /// Stroke colour.
    pub color: RGBColor,
    /// How the curve is stroked.
    pub stroke: Stroke,
}

/// How a curve is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stroke {
    /// A solid line.
    Solid,
    /// A dashed line (references, simulator replays).
    Dashed,
    /// A wide translucent line, so that a dashed curve drawn on top stays visible where
    /// the two coincide (the solver under the simulator).
    Wide,
    /// A solid line with a dot at every point (a sweep's grid points).
    Markers,
}

/// One panel: a caption, the unit-bearing y-axis description and its curves.
pub(crate) struct Panel {
    /// Caption above the panel.
    pub caption: String,
    /// Y-axis description with unit, e.g. `position [m]`.
    pub y_desc: String,
    /// The curves.
    pub curves: Vec<Curve>,
}

/// A whole figure: title, panels stacked top to bottom over a common time axis.
pub(crate) struct FigureSpec {
    /// Title line.
    pub title: String,
    /// Left end of the horizontal axis (0 for time).
    pub x_start: f64,
    /// Time of the last knot, s (the time axis is `[x_start, t_end]`); the right end of
    /// the horizontal axis in general.
    pub t_end: f64,
    /// Description of the horizontal axis with unit (`t [s]`).
    pub x_desc: String,
    /// Stance intervals to shade, s.
    pub stance: Vec<(f64, f64)>,
    /// The panels.
    pub panels: Vec<Panel>,
    /// Size in px.
    pub size: (u32, u32),
}

/// Where a panel's plotting area lies in the figure, in px from the figure's top-left
/// corner, and which time span it shows; the HTML player draws its time cursor from this.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(crate) struct PanelGeometry {
    /// Time at the left edge, s.
    pub t0: f64,
    /// Time at the right edge, s.
    pub t1: f64,
    /// Left edge, px.
    pub left: i32,
    /// Right edge, px.
    pub right: i32,
    /// Top edge, px.
    pub top: i32,
    /// Bottom edge, px.
    pub bottom: i32,
}

/// A figure rendered as SVG text, with its panel geometry.
pub(crate) struct RenderedSvg {
    /// The SVG document.
    pub svg: String,
    /// One entry per panel, top to bottom.
    pub geometry: Vec<PanelGeometry>,
}

/// Height of one panel, px.
pub(crate) const PANEL_HEIGHT: u32 = 230;
/// Width of a figure, px.
pub(crate) const FIGURE_WIDTH: u32 = 900;

/// The size of a figure of `panels` stacked panels, px.
pub(crate) fn figure_size(panels: usize) -> (u32, u32) {
    (FIGURE_WIDTH, 50 + PANEL_HEIGHT * panels as u32)
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    spec: &FigureSpec,
) -> Result<Vec<PanelGeometry>, DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let body = root.titled(&spec.title, (FAMILY, TITLE_SIZE).into_font().color(&INK))?;
    let rows = body.split_evenly((spec.panels.len().max(1), 1));
    let mut geometry = Vec::with_capacity(spec.panels.len());
    let x0 = spec.x_start;
    let t_end = if spec.t_end > x0 {
        spec.t_end
    } else {
        x0 + 1.0
    };
    let x_span = t_end - x0;
    for (area, panel) in rows.iter().zip(&spec.panels) {
        let (w, _) = area.dim_in_pixel();
        let legend_w = 170.min(w / 4);
        let (plot_area, legend_area) = area.split_horizontally(w - legend_w);
        let y = padded_range(
            panel
                .curves
                .iter()
                .flat_map(|c| c.points.iter().map(|p| &p.1)),
        );
        let y_span = y.end - y.start;
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(&panel.caption, (FAMILY, LABEL_SIZE).into_font().color(&INK))
            .margin(6)
            .margin_right(14)
            .x_label_area_size(40)
            .y_label_area_size(78)
            .build_cartesian_2d(x0..t_end, y.clone())?;
        chart
            .configure_mesh()
            .x_desc(&spec.x_desc)
            .y_desc(&panel.y_desc)
            .label_style((FAMILY, TICK_SIZE).into_font().color(&INK))
            .axis_desc_style((FAMILY, LABEL_SIZE).into_font().color(&INK))
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(RGBColor(240, 240, 240))
            .x_labels(10)
            .y_labels(6)
            .max_light_lines(4)
            .x_label_formatter(&|v| tick(*v, x_span))
            .y_label_formatter(&|v| tick(*v, y_span))
            .draw()?;
        chart.draw_series(spec.stance.iter().map(|&(a, b)| {
            Rectangle::new([(a, y.start), (b, y.end)], BLACK.mix(STANCE_ALPHA).filled())
        }))?;
        for c in &panel.curves {
            let points = c.points.iter().copied();
            match c.stroke {
                Stroke::Solid => {
                    let style = c.color.stroke_width(CURVE_WIDTH);
                    chart.draw_series(LineSeries::new(points, style))?;
                }
                Stroke::Wide => {
                    let style = c.color.mix(WIDE_ALPHA).stroke_width(WIDE_WIDTH);
                    chart.draw_series(LineSeries::new(points, style))?;
                }
                Stroke::Dashed => {
                    let style = c.color.stroke_width(CURVE_WIDTH);
                    chart.draw_series(DashedLineSeries::new(points, DASH.0, DASH.1, style))?;
                }
                Stroke::Markers => {
                    let style = c.color.stroke_width(CURVE_WIDTH);
                    chart.draw_series(LineSeries::new(points.clone(), style))?;
                    chart.draw_series(points.map(|p| Circle::new(p, 4, c.color.filled())))?;
                }
            }
        }
        let (left, top) = chart.backend_coord(&(x0, y.end));
        let (right, bottom) = chart.backend_coord(&(t_end, y.start));
        geometry.push(PanelGeometry {
            t0: x0,
            t1: t_end,
            left,
            right,
            top,
            bottom,
        });
        draw_legend(&legend_area, panel, !spec.stance.is_empty())?;
    }
    root.present()?;
    Ok(geometry)
}

/// A legend in the strip right of a panel: a line sample and the label per curve, and the
/// stance swatch.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    stance: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let font = (FAMILY, TICK_SIZE)
        .into_font()
        .color(&INK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let row = 22;
    let mut y = 44;
    for c in &panel.curves {
        let style = c.color.stroke_width(CURVE_WIDTH + 1);
        match c.stroke {
            Stroke::Solid => area.draw(&PathElement::new(vec![(4, y), (40, y)], style))?,
            Stroke::Wide => area.draw(&PathElement::new(
                vec![(4, y), (40, y)],
                c.color.mix(WIDE_ALPHA).stroke_width(WIDE_WIDTH),
            ))?,
            Stroke::Dashed => {
                for (a, b) in [(4, 14), (19, 29), (34, 40)] {
                    area.draw(&PathElement::new(vec![(a, y), (b, y)], style))?;
                }
            }
            Stroke::Markers => {
                area.draw(&PathElement::new(vec![(4, y), (40, y)], style))?;
                area.draw(&Circle::new((22, y), 4, c.color.filled()))?;
            }
        }
        area.draw(&Text::new(c.label.clone(), (48, y), font.clone()))?;
        y += row;
    }
    if stance {
        area.draw(&Rectangle::new(
            [(4, y - 7), (40, y + 7)],
            BLACK.mix(STANCE_ALPHA).filled(),
        ))?;
        area.draw(&Text::new("stance", (48, y), font))?;
    }
    Ok(())
}

/// Renders `spec` as an SVG document; `name` is used in error messages.
pub(crate) fn render_svg(spec: &FigureSpec, name: &Path) -> Result<RenderedSvg, PlotError> {
    font::ensure_registered()?;
    let mut svg = String::new();
    let geometry = {
        let root = SVGBackend::with_string(&mut svg, spec.size).into_drawing_area();
        draw_figure(&root, spec).map_err(|e| PlotError::draw(name, e))?
    };
    Ok(RenderedSvg { svg, geometry })
}

/// Renders `spec` as a PNG file at `path`.
pub(crate) fn write_png(spec: &FigureSpec, path: &Path) -> Result<(), PlotError> {
    font::ensure_registered()?;
    ensure_parent(path)?;
    let root = BitMapBackend::new(path, spec.size).into_drawing_area();
    draw_figure(&root, spec).map_err(|e| PlotError::draw(path, e))?;
    Ok(())
}

/// Writes `dir/<stem>.svg` and `dir/<stem>.png`; returns the rendered SVG and both paths.
pub(crate) fn write_svg_and_png(
    spec: &FigureSpec,
    dir: &Path,
    stem: &str,
) -> Result<(RenderedSvg, Vec<PathBuf>), PlotError> {
    let svg_path = dir.join(format!("{stem}.svg"));
    let png_path = dir.join(format!("{stem}.png"));
    let rendered = render_svg(spec, &svg_path)?;
    crate::io::write_text(&svg_path, &rendered.svg)?;
    write_png(spec, &png_path)?;
    Ok((rendered, vec![svg_path, png_path]))
}

/// Creates the parent directory of `path`.
pub(crate) fn ensure_parent(path: &Path) -> Result<(), PlotError> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|source| crate::io::IoError::Write {
            path: parent.to_path_buf(),
            source,
        })?;
    }
    Ok(())
}
