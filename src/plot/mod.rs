//! Figures, animations and the HTML report, rendered in pure Rust.
//!
//! Everything here only *renders* a [`SolutionFile`](crate::io::SolutionFile) (PROBLEM.md §7);
//! nothing solves or simulates. Text is drawn with the DejaVu Sans font compiled into the
//! binary (registered once with plotters), so no system font or library is needed, and every
//! HTML page is self-contained: no network resource of any kind.
//!
//! - [`figures`]: the time-series figure of one solution (`trajectory.svg` / `.png`).
//! - [`compare`]: solver vs simulator replay, the paper's Fig. 3
//!   (`solver_vs_simulator.svg` / `.png`); plan vs continuous replay (`replay.svg` / `.png`).
//! - [`animation_gif`]: the leg as an animated GIF (`animation.gif`).
//! - [`animation_html`]: the leg as an interactive HTML player (`animation.html`).
//! - [`report_page`]: `index.html` with all of the above for several tasks.
//! - [`sweep`]: cost and diagnostics against a swept parameter (`sweep.svg` / `.png`).
//!
//! Conventions: time `t_k = k·h` in s; a step's control and contact force (`u_k`, `λ_k`) are
//! drawn as constant over `[t_k, t_{k+1}]`; stance phases are shaded grey; angles in rad,
//! positions in m, forces in N, torques in N·m.

pub mod animation_gif;
pub mod animation_html;
pub mod compare;
mod error;
pub mod figures;
mod font;
mod kinematics;
mod markup;
mod palette;
mod panels;
pub mod report_page;
mod scene;
mod series;
mod style;
pub mod sweep;

pub use error::PlotError;
