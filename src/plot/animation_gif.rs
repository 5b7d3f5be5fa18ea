//! The leg as an animated GIF: both links to scale with equal axis units, foot, knee and hip,
//! the ground, the contact force as an arrow (one body weight = a quarter of a leg length),
//! the centre-of-mass trace, the time, mode and foot height.
//!
//! Frames are drawn with plotters into one RGB buffer and encoded with the `gif` crate in one
//! fixed palette (`plot::palette`): each frame stores only the rectangle that
//! changed since the previous one, with its own delay, so that the frames around take-off
//! and landing can be shown without changing the timing.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::io::SolutionFile;
use crate::plot::PlotError;
use crate::plot::font::{self, FAMILY};
use crate::plot::kinematics::Point;
use crate::plot::markup::num;
use crate::plot::palette::Palette;
use crate::plot::panels::ensure_parent;
use crate::plot::scene::{Scene, Support};
use crate::plot::series::checked;
use crate::plot::style::{FAINT, GROUND, HATCH, INK, LINK1, LINK2, ORANGE, RED, TICK_SIZE};

/// File name that the report uses for the GIF.
pub const GIF_FILE: &str = "animation.gif";

/// How long the last frame is held before the animation loops, ms.
pub const END_HOLD_MS: u32 = 1000;

/// How to render the GIF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GifOptions {
    /// Image width, px (160 ..= 1600). The height follows from the scene's aspect ratio.
    pub width: u32,
    /// Knots per frame (≥ 1): frames show knots 0, s, 2s, …, the knots on either side of
    /// every change of contact mode (take-off and landing) and the last knot.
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
    /// How long each frame is shown, ms, as stored in the GIF (multiples of 10, at least
    /// 20, since browsers slow down shorter delays): the time to the next frame's knot at
    /// the chosen speed, rounded so that the rounding errors do not add up; the last frame
    /// is held [`END_HOLD_MS`].
    pub frame_delays_ms: Vec<u32>,
}

/// The knots that frames show: `0, s, 2s, …`, the knots around every mode change
/// (`k − 1`, `k` and `k + 1` where `modes[k] ≠ modes[k − 1]`: the last knot of a phase, the
/// first of the next and, after a landing, the step after the impact) and the last knot
/// `n − 1`, ascending.
fn frame_knots<M: PartialEq>(modes: &[M], stride: usize) -> Vec<usize> {
    let n = modes.len();
    let mut ks: Vec<usize> = (0..n).step_by(stride).collect();
    for k in 1..n {
        if modes[k] != modes[k - 1] {
            ks.extend([k - 1, k, (k + 1).min(n - 1)]);
        }
    }
    ks.push(n.saturating_sub(1));
    ks.sort_unstable();
    ks.dedup();
    ks
}

/// Frame delays (ms, multiples of 10, ≥ 20) for frames at `knots`: frame i is shown until
/// the time of knot i+1 at `speed`, rounded to 10 ms on the cumulative clock.
fn frame_delays(knots: &[usize], h: f64, speed: f64) -> Vec<u32> {
    let cs = |k: usize| (k as f64 * h / speed * 100.0).round();
    let mut out: Vec<u32> = knots
        .windows(2)
        .map(|w| ((cs(w[1]) - cs(w[0])).clamp(2.0, 1000.0) as u32) * 10)
        .collect();
    out.push(END_HOLD_MS);
    out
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

/// How the text above the scene is laid out at an image width.
struct HeaderLayout {
    /// Two lines with the task name (from 400 px), or three shorter lines without it.
    wide: bool,
    /// Font size, px.
    font_px: u32,
    /// Line pitch, px.
    line_px: i32,
}

impl HeaderLayout {
    fn for_width(width: u32) -> Self {
        if width >= 400 {
            HeaderLayout {
                wide: true,
                font_px: TICK_SIZE,
                line_px: 19,
            }
        } else {
            HeaderLayout {
                wide: false,
                font_px: 12,
                line_px: 16,
            }
        }
    }

    /// Height of the text strip above the scene, px.
    fn height(&self) -> u32 {
        let lines = if self.wide { 2 } else { 3 };
        8 + lines * self.line_px as u32
    }
}

/// The smallest rectangle `(left, top, width, height)` in which `a` and `b` (RGB rows of
/// `width` px) differ, or a 1 × 1 rectangle at the origin if they are equal.
fn changed_rect(a: &[u8], b: &[u8], width: usize) -> (usize, usize, usize, usize) {
    let row = 3 * width;
    let height = a.len() / row.max(1);
    let (mut x0, mut x1, mut y0, mut y1) = (width, 0, height, 0);
    for y in 0..height {
        let (ra, rb) = (&a[y * row..(y + 1) * row], &b[y * row..(y + 1) * row]);
        if ra == rb {
            continue;
        }
        let first = (0..width).find(|&x| ra[3 * x..3 * x + 3] != rb[3 * x..3 * x + 3]);
        let last = (0..width)
            .rev()
            .find(|&x| ra[3 * x..3 * x + 3] != rb[3 * x..3 * x + 3]);
        if let (Some(f), Some(l)) = (first, last) {
            x0 = x0.min(f);
            x1 = x1.max(l);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if x0 > x1 {
        (0, 0, 1, 1)
    } else {
        (x0, y0, x1 - x0 + 1, y1 - y0 + 1)
    }
}

/// Writes the animation of `sol` to `path` (creating its directory) and returns what it
/// wrote. The scene is drawn to scale (equal metres per pixel on both axes), the view box
/// holding every frame; stance frames draw the foot as a red square, flight frames as a
/// black dot. The GIF loops forever.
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
    write_gif(sol, Scene::new(sol), path, options)
}

/// Writes the animations of several solutions, each to its path, as
/// [`write_animation_gif`] does, but on one scale: every GIF's view box holds every frame of
/// all of them, so that the GIFs have the same size and metres per pixel and can be
/// compared side by side (a plan and its replay, two plans of one motion). Returns what
/// each wrote, in order.
///
/// # Errors
/// As [`write_animation_gif`], for the first solution or file that fails; nothing is
/// written if a solution is invalid.
pub fn write_animation_gifs_on_one_scale(
    items: &[(&SolutionFile, &Path)],
    options: &GifOptions,
) -> Result<Vec<GifAnimation>, PlotError> {
    options.validate()?;
    for (sol, _) in items {
        checked(sol, "solution")?;
    }
    let scenes: Vec<Scene> = items.iter().map(|(sol, _)| Scene::new(sol)).collect();
    let view = scenes.iter().map(|s| s.view).reduce(|a, b| {
        [
            a[0].min(b[0]),
            a[1].max(b[1]),
            a[2].min(b[2]),
            a[3].max(b[3]),
        ]
    });
    items
        .iter()
        .zip(scenes)
        .map(|((sol, path), mut scene)| {
            if let Some(v) = view {
                scene.view = v;
            }
            write_gif(sol, scene, path, options)
        })
        .collect()
}

/// Draws and encodes the frames of a validated `sol` in `scene` (options validated).
fn write_gif(
    sol: &SolutionFile,
    scene: Scene,
    path: &Path,
    options: &GifOptions,
) -> Result<GifAnimation, PlotError> {
    font::ensure_registered()?;
    ensure_parent(path)?;
    let [x_min, x_max, y_min, y_max] = scene.view;
    let (dx, dy) = ((x_max - x_min).max(1e-6), (y_max - y_min).max(1e-6));
    let width = options.width;
    let scene_h = ((f64::from(width) * dy / dx).round() as u32).clamp(width / 2, width * 3 / 2);
    let header = HeaderLayout::for_width(width).height();
    let height = scene_h + header;
    let scale = (f64::from(width) / dx).min(f64::from(scene_h) / dy);
    let map = PixelMap {
        scale,
        x0: 0.5 * (f64::from(width) - dx * scale),
        y0: f64::from(header) + 0.5 * (f64::from(scene_h) + dy * scale),
        view: scene.view,
    };
    let knots = frame_knots(&sol.modes, options.frame_stride);
    let delays = frame_delays(&knots, sol.params.h, options.speed);
    let draw_err = |e: &dyn std::fmt::Display| PlotError::draw(path, e);
    let (w16, h16) = (
        u16::try_from(width).map_err(|e| draw_err(&e))?,
        u16::try_from(height).map_err(|e| draw_err(&e))?,
    );
    let file = File::create(path).map_err(|source| crate::io::IoError::Write {
        path: path.to_path_buf(),
        source,
    })?;
    let palette = Palette::new(
        &[WHITE, INK, FAINT, LINK1, LINK2, ORANGE, RED, GROUND, HATCH],
        [WHITE, GROUND],
    );
    let mut encoder = gif::Encoder::new(BufWriter::new(file), w16, h16, palette.rgb())
        .map_err(|e| draw_err(&e))?;
    encoder
        .set_repeat(gif::Repeat::Infinite)
        .map_err(|e| draw_err(&e))?;
    let len = 3 * width as usize * height as usize;
    let mut current = vec![0u8; len];
    let mut previous = vec![0u8; len];
    let mut patch = Vec::with_capacity(len / 3);
    for (i, (&k, &delay)) in knots.iter().zip(&delays).enumerate() {
        {
            let root =
                BitMapBackend::with_buffer(&mut current, (width, height)).into_drawing_area();
            draw_frame(&root, &scene, &map, sol, k).map_err(|e| draw_err(&e))?;
            root.present().map_err(|e| draw_err(&e))?;
        }
        let (left, top, pw, ph) = if i == 0 {
            (0, 0, width as usize, height as usize)
        } else {
            changed_rect(&previous, &current, width as usize)
        };
        patch.clear();
        for y in top..top + ph {
            let row = 3 * (y * width as usize + left);
            palette.map_into(&current[row..row + 3 * pw], &mut patch);
        }
        // The rectangle lies inside the u16-sized image, so its coordinates fit in u16.
        let frame = gif::Frame {
            left: left as u16,
            top: top as u16,
            width: pw as u16,
            height: ph as u16,
            delay: (delay / 10) as u16,
            dispose: gif::DisposalMethod::Keep,
            buffer: std::borrow::Cow::Borrowed(&patch),
            ..gif::Frame::default()
        };
        encoder.write_frame(&frame).map_err(|e| draw_err(&e))?;
        std::mem::swap(&mut current, &mut previous);
    }
    drop(encoder);
    Ok(GifAnimation {
        path: path.to_path_buf(),
        width,
        height,
        frame_knots: knots,
        frame_delays_ms: delays,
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
    // Ground: a shaded, hatched strip on the support side of y = 0, and its surface line.
    let (_, gy) = map.px([0.0, 0.0]);
    let (wi, hi) = (w as i32, h as i32);
    let (top, bottom) = match scene.support {
        Support::Below => (gy, hi),
        Support::Above => (HeaderLayout::for_width(w).height() as i32, gy),
    };
    root.draw(&Rectangle::new([(0, top), (wi, bottom)], GROUND.filled()))?;
    // 45° hatching, each line clipped to the strip by hand.
    let depth = bottom - top;
    if depth > 0 {
        for x in (-depth..wi).step_by(14) {
            let start = if x < 0 { (0, bottom + x) } else { (x, bottom) };
            let end = if x + depth > wi {
                (wi, top + (x + depth - wi))
            } else {
                (x + depth, top)
            };
            root.draw(&PathElement::new(vec![start, end], HATCH.stroke_width(1)))?;
        }
    }
    root.draw(&PathElement::new(
        vec![(0, gy), (wi, gy)],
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
    // Text: time, mode, foot height, force (and the task where it fits); scale bar.
    let layout = HeaderLayout::for_width(w);
    let font = (FAMILY, layout.font_px).into_font().color(&INK);
    let left = font.pos(Pos::new(HPos::Left, VPos::Top));
    let right = font.pos(Pos::new(HPos::Right, VPos::Top));
    let mode = if frame.stance { "stance" } else { "flight" };
    let time = format!("t = {:.2} s   {mode}", frame.t);
    // Rounded first, so that a foot on the ground shows no minus sign.
    let foot = format!(
        "foot y = {:.3} m",
        (frame.pts.foot[1] * 1e3).round() / 1e3 + 0.0
    );
    let f = frame.force[0].hypot(frame.force[1]);
    let in_weights = if scene.weight > 0.0 {
        f / scene.weight
    } else {
        0.0
    };
    // Below a micronewton the force is the solver's round-off of a zero (flight steps).
    let force = match (f < 1e-6, layout.wide, clipped) {
        (true, ..) => "|λ| < 1e-6 N".to_string(),
        (false, true, true) => format!("|λ| = {} N = {in_weights:.2} mg (arrow clipped)", num(f)),
        (false, true, false) => format!("|λ| = {} N = {in_weights:.2} mg", num(f)),
        (false, false, true) => format!("|λ| = {} N (clipped)", num(f)),
        (false, false, false) => format!("|λ| = {} N", num(f)),
    };
    let lines = if layout.wide {
        vec![format!("{time}   {foot}"), force]
    } else {
        vec![time, foot, force]
    };
    for (i, line) in lines.into_iter().enumerate() {
        let y = 6 + i as i32 * layout.line_px;
        root.draw(&Text::new(line, (8, y), left.clone()))?;
    }
    if layout.wide {
        root.draw(&Text::new(sol.task.clone(), (w as i32 - 8, 6), right))?;
    }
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
    fn frames_start_at_zero_end_at_the_last_knot_and_hold_mode_changes() {
        assert_eq!(frame_knots(&[0; 10], 4), vec![0, 4, 8, 9]);
        assert_eq!(frame_knots(&[0; 9], 4), vec![0, 4, 8]);
        assert_eq!(frame_knots(&[0; 3], 1), vec![0, 1, 2]);
        // Mode changes at knots 3 and 7: knots 2, 3, 4 and 6, 7, 8 join the stride.
        let modes = [0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 0];
        assert_eq!(frame_knots(&modes, 5), vec![0, 2, 3, 4, 5, 6, 7, 8, 10]);
        // A change at the last knot adds no knot past the end.
        assert_eq!(frame_knots(&[0, 0, 1], 5), vec![0, 1, 2]);
    }

    #[test]
    fn delays_follow_the_knot_clock_without_drift() {
        // h = 0.01 s at 1/3 speed: 3 cs per knot would be 3.33 ms... rounded on the clock.
        let d = frame_delays(&[0, 1, 2, 3, 6], 0.01, 0.3);
        // Clock: 0, 3.33, 6.67, 10, 20 cs -> 0, 3, 7, 10, 20.
        assert_eq!(d, vec![30, 40, 30, 100, END_HOLD_MS]);
        // Never below 20 ms.
        assert_eq!(frame_delays(&[0, 1], 0.01, 10.0), vec![20, END_HOLD_MS]);
    }

    #[test]
    fn changed_rect_is_the_bounding_box_of_differences() {
        let (w, h) = (5, 4);
        let a = vec![0u8; 3 * w * h];
        let mut b = a.clone();
        b[3 * (w + 1)] = 9; // (1, 1)
        b[3 * (2 * w + 3) + 2] = 9; // (3, 2)
        assert_eq!(changed_rect(&a, &b, w), (1, 1, 3, 2));
        assert_eq!(changed_rect(&a, &a, w), (0, 0, 1, 1));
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
