//! The leg as an animated GIF: both links to scale with equal axis units, foot, knee and hip,
//! the ground, the contact force as an arrow (one body weight = half a leg length), the centre
//! of mass trace and a time stamp.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::io::SolutionFile;
use crate::plot::PlotError;
use crate::plot::font::{self, FAMILY};
use crate::plot::kinematics::Point;
use crate::plot::markup::num;
use crate::plot::panels::ensure_parent;
use crate::plot::scene::Scene;
use crate::plot::series::checked;
use crate::plot::style::{FAINT, INK, LINK1, LINK2, ORANGE, RED, TICK_SIZE};

/// File name that the report uses for the GIF.
pub const GIF_FILE: &str = "animation.gif";

/// How to render the GIF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GifOptions {
    /// Image width, px (160 ..= 1600). The height follows from the scene's aspect ratio.
    pub width: u32,
    /// Knots per frame (≥ 1): frames show knots 0, s, 2s, … and always the last knot.
    pub frame_stride: usize,
    /// Playback speed relative to real time (> 0; 0.5 = half speed).
    pub speed: f64,
}

impl Default for GifOptions {
    /// 420 px wide, every 4th knot, half speed (at h = 0.01 s: 80 ms per frame).
    fn default() -> Self {
        GifOptions {
            width: 420,
            frame_stride: 4,
            speed: 0.5,
        }
    }
}

impl GifOptions {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), PlotError> {
        let bad = |field: &str, reason: String| PlotError::Option {
            field: field.to_string(),
            reason,
        };
        if !(160..=1600).contains(&self.width) {
            return Err(bad(
                "width",
                format!("must be 160 ..= 1600 px, found {}", self.width),
            ));
        }
        if self.frame_stride == 0 {
            return Err(bad("frame_stride", "must be at least 1".into()));
        }
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return Err(bad(
                "speed",
                format!("must be positive, found {}", self.speed),
            ));
        }
        Ok(())
    }
}

/// What [`write_animation_gif`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct GifAnimation {
    /// The GIF file.
    pub path: PathBuf,
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// Knot shown by each frame, in order.
    pub frame_knots: Vec<usize>,
    /// Delay between frames as stored in the GIF, ms (a multiple of 10).
    pub frame_delay_ms: u32,
}

/// The knots that frames show: `0, s, 2s, …` and the last knot `n − 1`.
fn frame_knots(n: usize, stride: usize) -> Vec<usize> {
    let mut ks: Vec<usize> = (0..n).step_by(stride).collect();
    if ks.last() != Some(&(n - 1)) {
        ks.push(n - 1);
    }
    ks
}

/// Maps world coordinates (m, y up) to pixels (y down) with one scale for both axes.
struct PixelMap {
    scale: f64,
    x0: f64,
    y0: f64,
    view: [f64; 4],
}

impl PixelMap {
    fn px(&self, p: Point) -> (i32, i32) {
        (
            (self.x0 + (p[0] - self.view[0]) * self.scale).round() as i32,
            (self.y0 - (p[1] - self.view[2]) * self.scale).round() as i32,
        )
    }
}

/// Height of the text strip above the scene, px.
const HEADER: u32 = 46;

/// Writes the animation of `sol` to `path` (creating its directory) and returns what it
/// wrote. The scene is drawn to scale (equal metres per pixel on both axes), the view box
/// holding every frame; stance frames draw the foot as a red square, flight frames as a
/// black dot.
///
/// # Errors
/// [`PlotError::Option`] for out-of-range options, [`PlotError::Solution`] if `sol` is
/// invalid, [`PlotError::Draw`] / [`PlotError::Write`] if the file cannot be written.
pub fn write_animation_gif(
    sol: &SolutionFile,
    path: &Path,
    options: &GifOptions,
) -> Result<GifAnimation, PlotError> {
    options.validate()?;
    checked(sol, "solution")?;
    font::ensure_registered()?;
    ensure_parent(path)?;
    let scene = Scene::new(sol);
    let [x_min, x_max, y_min, y_max] = scene.view;
    let (dx, dy) = ((x_max - x_min).max(1e-6), (y_max - y_min).max(1e-6));
    let width = options.width;
    let scene_h = ((f64::from(width) * dy / dx).round() as u32).clamp(width / 2, width * 3 / 2);
    let height = scene_h + HEADER;
    let scale = (f64::from(width) / dx).min(f64::from(scene_h) / dy);
    let map = PixelMap {
        scale,
        x0: 0.5 * (f64::from(width) - dx * scale),
        y0: f64::from(HEADER) + 0.5 * (f64::from(scene_h) + dy * scale),
        view: scene.view,
    };
    let knots = frame_knots(scene.frames.len(), options.frame_stride);
    let delay_ms = (options.frame_stride as f64 * sol.params.h / options.speed * 1000.0)
        .round()
        .clamp(20.0, 10_000.0) as u32;
    let stored_delay = delay_ms.div_ceil(10).max(2) * 10;
    let root = BitMapBackend::gif(path, (width, height), stored_delay)
        .map_err(|e| PlotError::draw(path, e))?
        .into_drawing_area();
    for &k in &knots {
        draw_frame(&root, &scene, &map, sol, k).map_err(|e| PlotError::draw(path, e))?;
        root.present().map_err(|e| PlotError::draw(path, e))?;
    }
    Ok(GifAnimation {
        path: path.to_path_buf(),
        width,
        height,
        frame_knots: knots,
        frame_delay_ms: stored_delay,
    })
}

fn draw_frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scene: &Scene,
    map: &PixelMap,
    sol: &SolutionFile,
    k: usize,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, h) = root.dim_in_pixel();
    root.fill(&WHITE)?;
    // Ground: a shaded strip below y = 0 with hatching and its surface line.
    let (_, gy) = map.px([0.0, 0.0]);
    let ground = RGBColor(232, 226, 214);
    root.draw(&Rectangle::new(
        [(0, gy), (w as i32, h as i32)],
        ground.filled(),
    ))?;
    // 45° hatching, each line clipped to the strip by hand.
    let (wi, hi) = (w as i32, h as i32);
    let depth = hi - gy;
    for x in (-depth..wi).step_by(14) {
        let start = if x < 0 { (0, hi + x) } else { (x, hi) };
        let end = if x + depth > wi {
            (wi, gy + (x + depth - wi))
        } else {
            (x + depth, gy)
        };
        root.draw(&PathElement::new(
            vec![start, end],
            RGBColor(200, 190, 170).stroke_width(1),
        ))?;
    }
    root.draw(&PathElement::new(
        vec![(0, gy), (w as i32, gy)],
        INK.stroke_width(2),
    ))?;
    // Centre-of-mass trace: whole motion faint, the past darker.
    let trace: Vec<(i32, i32)> = scene.frames.iter().map(|f| map.px(f.pts.com)).collect();
    root.draw(&PathElement::new(trace.clone(), FAINT.stroke_width(1)))?;
    root.draw(&PathElement::new(
        trace[..=k].to_vec(),
        ORANGE.mix(0.6).stroke_width(2),
    ))?;
    let frame = &scene.frames[k];
    let (foot, knee, hip, com) = (
        map.px(frame.pts.foot),
        map.px(frame.pts.knee),
        map.px(frame.pts.hip),
        map.px(frame.pts.com),
    );
    let link_w = (0.06 * map.scale).round().clamp(3.0, 14.0) as u32;
    root.draw(&PathElement::new(
        vec![foot, knee],
        LINK1.stroke_width(link_w),
    ))?;
    root.draw(&PathElement::new(
        vec![knee, hip],
        LINK2.stroke_width(link_w),
    ))?;
    let joint_r = link_w as i32 * 3 / 4 + 2;
    for p in [knee, hip] {
        root.draw(&Circle::new(p, joint_r, WHITE.filled()))?;
        root.draw(&Circle::new(p, joint_r, INK.stroke_width(2)))?;
    }
    if frame.stance {
        let r = joint_r;
        root.draw(&Rectangle::new(
            [(foot.0 - r, foot.1 - r), (foot.0 + r, foot.1 + r)],
            RED.filled(),
        ))?;
    } else {
        root.draw(&Circle::new(foot, joint_r, INK.filled()))?;
    }
    root.draw(&Circle::new(com, 5, WHITE.filled()))?;
    root.draw(&Circle::new(com, 5, ORANGE.stroke_width(3)))?;
    // Contact force arrow from the foot.
    let (arrow, clipped) = scene.arrow(frame.force);
    let alen = arrow[0].hypot(arrow[1]) * map.scale;
    if alen >= 3.0 {
        let tip = map.px([frame.pts.foot[0] + arrow[0], frame.pts.foot[1] + arrow[1]]);
        let (ux, uy) = (
            f64::from(tip.0 - foot.0) / alen,
            f64::from(tip.1 - foot.1) / alen,
        );
        let head = 12.0_f64.min(0.5 * alen);
        let base = (f64::from(tip.0) - ux * head, f64::from(tip.1) - uy * head);
        let side = (-uy * head * 0.45, ux * head * 0.45);
        let color = ORANGE.mix(0.9);
        root.draw(&PathElement::new(
            vec![foot, (base.0.round() as i32, base.1.round() as i32)],
            color.stroke_width(3),
        ))?;
        root.draw(&Polygon::new(
            vec![
                tip,
                (
                    (base.0 + side.0).round() as i32,
                    (base.1 + side.1).round() as i32,
                ),
                (
                    (base.0 - side.0).round() as i32,
                    (base.1 - side.1).round() as i32,
                ),
            ],
            color.filled(),
        ))?;
    }
    // Text: time, mode, force; task; scale bar.
    let font = (FAMILY, TICK_SIZE).into_font().color(&INK);
    let left = font.pos(Pos::new(HPos::Left, VPos::Top));
    let right = font.pos(Pos::new(HPos::Right, VPos::Top));
    let mode = if frame.stance { "stance" } else { "flight" };
    root.draw(&Text::new(
        format!("t = {:.2} s   {mode}", frame.t),
        (8, 6),
        left.clone(),
    ))?;
    let f = frame.force[0].hypot(frame.force[1]);
    let in_weights = if scene.weight > 0.0 {
        f / scene.weight
    } else {
        0.0
    };
    let clip_note = if clipped { " (arrow clipped)" } else { "" };
    root.draw(&Text::new(
        format!("|λ| = {} N = {:.2} mg{clip_note}", num(f), in_weights),
        (8, 25),
        left,
    ))?;
    root.draw(&Text::new(sol.task.clone(), (w as i32 - 8, 6), right))?;
    let bar_m = 0.5;
    let bar_px = (bar_m * map.scale).round() as i32;
    let (bx, by) = (w as i32 - 12 - bar_px, h as i32 - 10);
    root.draw(&Rectangle::new(
        [(bx - 6, by - 24), (bx + bar_px + 6, by + 7)],
        WHITE.mix(0.85).filled(),
    ))?;
    root.draw(&PathElement::new(
        vec![(bx, by), (bx + bar_px, by)],
        INK.stroke_width(2),
    ))?;
    for x in [bx, bx + bar_px] {
        root.draw(&PathElement::new(
            vec![(x, by - 4), (x, by + 4)],
            INK.stroke_width(2),
        ))?;
    }
    root.draw(&Text::new(
        format!("{bar_m} m"),
        (bx + bar_px / 2, by - 6),
        font.pos(Pos::new(HPos::Center, VPos::Bottom)),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_start_at_zero_and_end_at_the_last_knot() {
        assert_eq!(frame_knots(10, 4), vec![0, 4, 8, 9]);
        assert_eq!(frame_knots(9, 4), vec![0, 4, 8]);
        assert_eq!(frame_knots(3, 1), vec![0, 1, 2]);
    }

    #[test]
    fn options_out_of_range_are_named() {
        let o = GifOptions {
            frame_stride: 0,
            ..GifOptions::default()
        };
        assert!(
            matches!(o.validate(), Err(PlotError::Option { field, .. }) if field == "frame_stride")
        );
    }
}
