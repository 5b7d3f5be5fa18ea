//! The leg as a self-contained interactive HTML page: an inline SVG of the leg driven by
//! inline JavaScript (play/pause, a time slider, playback speed) beside the trajectory
//! figure with a cursor at the current time. No external resource of any kind.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::io::SolutionFile;
use crate::plot::PlotError;
use crate::plot::figures::render_trajectory_svg;
use crate::plot::kinematics::Point;
use crate::plot::markup::{escape_html, headline, json_for_script};
use crate::plot::panels::PanelGeometry;
use crate::plot::scene::{Scene, Support};
use crate::plot::series::checked;

/// File name that the report uses for the player page.
pub const HTML_FILE: &str = "animation.html";

/// The player's script, shared by every page that holds players.
pub(crate) const PLAYER_JS: &str = include_str!("assets/player.js");
/// The player's style sheet.
pub(crate) const PLAYER_CSS: &str = include_str!("assets/player.css");

/// The per-player data read by `player.js`.
#[derive(Serialize)]
struct PlayerData<'a> {
    task: &'a str,
    h: f64,
    autoplay: bool,
    t: Vec<f64>,
    stance: Vec<bool>,
    foot: Vec<Point>,
    knee: Vec<Point>,
    hip: Vec<Point>,
    com: Vec<Point>,
    arrow: Vec<Point>,
    clipped: Vec<bool>,
    force: Vec<Point>,
    weight: f64,
    panels: &'a [PanelGeometry],
}

/// Rounds to 1e-6 (µm, µrad, µN) to keep the embedded data short.
fn r6(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

fn r6p(p: Point) -> Point {
    [r6(p[0]), r6(p[1])]
}

/// Writes the player page of `sol` to `path` (creating its directory) and returns `path`.
///
/// The page plays the motion at the chosen speed (starting on load), and honours the URL
/// parameter `?t=<seconds>`, which shows that time paused, exactly as moving the slider does.
///
/// # Errors
/// [`PlotError::Solution`] if `sol` is invalid; [`PlotError::Draw`] / [`PlotError::Write`]
/// if the page cannot be rendered or written.
pub fn write_animation_html(sol: &SolutionFile, path: &Path) -> Result<PathBuf, PlotError> {
    let body = player_fragment(sol, 0, true)?;
    let title = escape_html(&headline(sol));
    let page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{title}</title>\n<style>\nbody {{ margin: 16px; background: #fafafa; }}\n\
         h1 {{ font-family: \"DejaVu Sans\", Verdana, sans-serif; font-size: 20px; }}\n\
         {PLAYER_CSS}</style>\n</head>\n<body>\n<h1>{title}</h1>\n{body}\n\
         <script>\n{PLAYER_JS}</script>\n</body>\n</html>\n"
    );
    crate::io::write_text(path, &page)?;
    Ok(path.to_path_buf())
}

/// The HTML of one player (without the script and style, which a page includes once).
/// `index` makes element ids unique when a page holds several players.
pub(crate) fn player_fragment(
    sol: &SolutionFile,
    index: usize,
    autoplay: bool,
) -> Result<String, PlotError> {
    checked(sol, "solution")?;
    let figure = render_trajectory_svg(sol)?;
    let scene = Scene::new(sol);
    let frames = &scene.frames;
    let arrows: Vec<([f64; 2], bool)> = frames.iter().map(|f| scene.arrow(f.force)).collect();
    let data = PlayerData {
        task: &sol.task,
        h: sol.params.h,
        autoplay,
        t: frames.iter().map(|f| r6(f.t)).collect(),
        stance: frames.iter().map(|f| f.stance).collect(),
        foot: frames.iter().map(|f| r6p(f.pts.foot)).collect(),
        knee: frames.iter().map(|f| r6p(f.pts.knee)).collect(),
        hip: frames.iter().map(|f| r6p(f.pts.hip)).collect(),
        com: frames.iter().map(|f| r6p(f.pts.com)).collect(),
        arrow: arrows.iter().map(|a| r6p(a.0)).collect(),
        clipped: arrows.iter().map(|a| a.1).collect(),
        force: frames.iter().map(|f| r6p(f.force)).collect(),
        weight: scene.weight,
        panels: &figure.geometry,
    };
    let json =
        serde_json::to_string(&data).map_err(|e| PlotError::draw(Path::new(HTML_FILE), e))?;
    let [x0, x1, y0, y1] = scene.view;
    let leg = (sol.params.l1 + sol.params.l2).abs().max(1e-6);
    let joint_r = 0.022 * leg;
    let head = 0.05 * leg;
    let trace_all: Vec<String> = frames
        .iter()
        .map(|f| format!("{},{}", r6(f.pts.com[0]), r6(f.pts.com[1])))
        .collect();
    let svg_fig = strip_xml_prolog(&figure.svg);
    let gh = 10.0 * (y1 - y0) + y0.abs().max(y1.abs());
    let gy = match scene.support {
        Support::Below => 0.0,
        Support::Above => -gh,
    };
    let n = frames.len();
    let speeds = [0.1, 0.25, 0.5, 1.0, 2.0]
        .iter()
        .map(|&s| {
            let sel = if s == 0.5 { " selected" } else { "" };
            format!("<option value=\"{s}\"{sel}>{s}×</option>")
        })
        .collect::<String>();
    Ok(format!(
        r##"<div class="hopper-player" id="hopper-player-{index}">
<div class="hp-stage">
<svg class="hp-leg" xmlns="http://www.w3.org/2000/svg" viewBox="{vx} {vy} {vw} {vh}" width="440" height="{ph}" role="img" aria-label="animation of the leg, {task}">
<defs><marker id="hp-arrow-{index}" markerUnits="userSpaceOnUse" markerWidth="{head}" markerHeight="{head}" viewBox="0 0 10 10" refX="8" refY="5" orient="auto"><path d="M0,0 L10,5 L0,10 z" fill="#ff7f0e"/></marker></defs>
<rect class="hp-ground" x="{gx0}" y="{gy}" width="{gw}" height="{gh}"/>
<line class="hp-surface" x1="{gx0}" y1="0" x2="{gx1}" y2="0"/>
<g transform="scale(1,-1)">
<polyline class="hp-trace-all" points="{trace_all}"/>
<polyline class="hp-trace" points=""/>
<line class="hp-force" marker-end="url(#hp-arrow-{index})"/>
<line class="hp-link1"/>
<line class="hp-link2"/>
<circle class="hp-knee" r="{joint_r}"/>
<circle class="hp-hip" r="{joint_r}"/>
<circle class="hp-foot" r="{joint_r}"/>
<circle class="hp-com" r="{com_r}"/>
</g>
</svg>
<div class="hp-readout"></div>
<div class="hp-controls"><button type="button" class="hp-play">Play</button><input type="range" class="hp-slider" min="0" max="{last}" step="1" value="0" aria-label="knot"><label>speed <select class="hp-speed">{speeds}</select></label></div>
<div class="hp-readout-note">arrow: contact force on the foot, one body weight (m1+m2)g = a quarter of the leg length (l1+l2)/4, clipped at three; orange: centre-of-mass trace; red foot: stance</div>
</div>
<div class="hp-figure">{svg_fig}</div>
<script type="application/json" class="hp-data">{json}</script>
</div>"##,
        vx = r6(x0),
        vy = r6(-y1),
        vw = r6(x1 - x0),
        vh = r6(y1 - y0),
        ph = ((440.0 * (y1 - y0) / (x1 - x0)).round() as i64).clamp(150, 900),
        // The ground strip reaches well past the view box on the support side (SVG y is
        // −world y).
        gh = r6(gh),
        gy = r6(gy),
        gx0 = r6(x0 - 10.0 * (x1 - x0)),
        gx1 = r6(x1 + 10.0 * (x1 - x0)),
        gw = r6(21.0 * (x1 - x0)),
        task = escape_html(&sol.task),
        joint_r = r6(joint_r),
        com_r = r6(0.8 * joint_r),
        head = r6(head),
        trace_all = trace_all.join(" "),
        last = n.saturating_sub(1),
        json = json_for_script(&json),
    ))
}

/// The SVG element without an XML declaration, for inlining into HTML.
fn strip_xml_prolog(svg: &str) -> &str {
    let s = svg.trim_start();
    if s.starts_with("<?xml") {
        match s.find("?>") {
            Some(end) => s[end + 2..].trim_start(),
            None => s,
        }
    } else {
        s
    }
}
