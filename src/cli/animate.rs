//! `hopper animate`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use hopper::io::SolutionFile;
use hopper::plot::animation_gif::{GIF_FILE, GifOptions, write_animation_gif};
use hopper::plot::animation_html::{HTML_FILE, write_animation_html};

/// Animate a solution file: an animated GIF and a self-contained HTML player (play/pause,
/// time slider, speed; `?t=<seconds>` in the URL shows that instant).
#[derive(Debug, Args)]
pub struct AnimateArgs {
    /// The solution file (hopper-solution/1 JSON), e.g. out/back-flip/solution.json.
    pub file: PathBuf,
    /// Output directory (default: the file's directory). Writes animation.gif and
    /// animation.html; existing files of those names are replaced.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub gif: GifArgs,
}

/// How the GIF is rendered (shared with `hopper solve --animate`).
#[derive(Debug, Clone, Args)]
pub struct GifArgs {
    /// GIF width, px (160 to 1600); the height follows the scene's aspect ratio.
    #[arg(long, value_name = "PX", default_value_t = GifOptions::default().width)]
    pub gif_width: u32,
    /// Knots per GIF frame (frames show knots 0, N, 2N, … and the last).
    #[arg(long, value_name = "N", default_value_t = GifOptions::default().frame_stride)]
    pub gif_stride: usize,
    /// GIF playback speed relative to real time (0.5 = half speed).
    #[arg(long, value_name = "FACTOR", default_value_t = GifOptions::default().speed)]
    pub gif_speed: f64,
}

impl GifArgs {
    /// The GIF options these arguments describe.
    pub fn options(&self) -> GifOptions {
        GifOptions {
            width: self.gif_width,
            frame_stride: self.gif_stride,
            speed: self.gif_speed,
        }
    }
}

/// Writes `dir/animation.gif` and `dir/animation.html` for `sol` and returns their paths.
pub fn write_animations(
    sol: &SolutionFile,
    dir: &Path,
    gif: &GifOptions,
) -> anyhow::Result<Vec<PathBuf>> {
    let gif = write_animation_gif(sol, &dir.join(GIF_FILE), gif)?;
    let html = write_animation_html(sol, &dir.join(HTML_FILE))?;
    Ok(vec![gif.path, html])
}

/// Reads the file, animates, prints what was written.
pub fn run(args: &AnimateArgs) -> anyhow::Result<ExitCode> {
    let options = args.gif.options();
    options.validate()?;
    let sol = SolutionFile::read(&args.file)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| super::plot::dir_of(&args.file));
    let paths = write_animations(&sol, &dir, &options)
        .with_context(|| format!("animating {}", args.file.display()))?;
    for p in paths {
        println!("wrote {}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}
