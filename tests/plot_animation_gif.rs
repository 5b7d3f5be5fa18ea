//! The animated GIF: decodes with the expected frame count, size and delay, and moves.

mod plot_support;

use std::fs::File;

use hopper::plot::PlotError;
use hopper::plot::animation_gif::{GifOptions, write_animation_gif};
use plot_support::{back_flip, out_dir, vertical_hop};

/// Decodes every frame: (width, height, frames as RGBA buffers, delays in 10 ms units).
fn decode(path: &std::path::Path) -> (u16, u16, Vec<Vec<u8>>, Vec<u16>) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(File::open(path).unwrap()).unwrap();
    let (w, h) = (dec.width(), dec.height());
    let mut frames = Vec::new();
    let mut delays = Vec::new();
    while let Some(frame) = dec.read_next_frame().unwrap() {
        assert_eq!((frame.width, frame.height), (w, h), "partial frame");
        frames.push(frame.buffer.to_vec());
        delays.push(frame.delay);
    }
    (w, h, frames, delays)
}

#[test]
fn gif_has_one_frame_per_stride_plus_the_last_knot() {
    let sol = vertical_hop(); // 40 knots
    let dir = out_dir("gif");
    let opts = GifOptions {
        width: 360,
        frame_stride: 3,
        speed: 0.5,
    };
    let info = write_animation_gif(&sol, &dir.join("animation.gif"), &opts).unwrap();
    // Knots 0, 3, …, 39: 14 frames; 39 is a multiple of 3, so no extra last frame.
    let expected: Vec<usize> = (0..14).map(|i| 3 * i).collect();
    assert_eq!(info.frame_knots, expected);
    // 3 knots × 0.01 s / 0.5 speed = 60 ms.
    assert_eq!(info.frame_delay_ms, 60);
    let (w, h, frames, delays) = decode(&info.path);
    assert_eq!(frames.len(), 14);
    assert_eq!((u32::from(w), u32::from(h)), (info.width, info.height));
    assert_eq!(info.width, 360);
    assert!((180..=600).contains(&info.height), "height {}", info.height);
    assert!(delays.iter().all(|&d| d == 6), "{delays:?}");
    // The leg moves: the apex frame differs from the first one.
    assert_ne!(frames[0], frames[7]);
    let size = std::fs::metadata(&info.path).unwrap().len();
    eprintln!("GIF {}×{}, {} frames, {} bytes", w, h, frames.len(), size);
}

/// Saves frames side by side as one PNG next to the GIF, for a person to look at.
fn save_strip(path: &std::path::Path, w: u16, h: u16, frames: &[&Vec<u8>]) {
    let (w, h) = (u32::from(w), u32::from(h));
    let mut strip = image::RgbaImage::new(w * frames.len() as u32, h);
    for (i, f) in frames.iter().enumerate() {
        let img = image::RgbaImage::from_raw(w, h, f.to_vec()).unwrap();
        image::imageops::replace(&mut strip, &img, i64::from(w) * i as i64, 0);
    }
    strip.save(path).unwrap();
}

#[test]
fn default_gif_of_a_flip_stays_small() {
    let sol = back_flip(); // 100 knots, as the paper's flips
    let dir = out_dir("gif_flip");
    let info = write_animation_gif(&sol, &dir.join("flip.gif"), &GifOptions::default()).unwrap();
    // Knots 0, 4, …, 96 and the last knot 99.
    assert_eq!(info.frame_knots.len(), 26);
    assert_eq!(info.frame_knots.last(), Some(&99));
    let (w, h, frames, _) = decode(&info.path);
    assert_eq!(frames.len(), 26);
    save_strip(
        &dir.join("frames.png"),
        w,
        h,
        &[&frames[0], &frames[9], &frames[14], &frames[25]],
    );
    let size = std::fs::metadata(&info.path).unwrap().len();
    assert!(size < 2_000_000, "GIF is {size} bytes");
    eprintln!(
        "flip GIF {}×{}, {} frames, {size} bytes",
        info.width,
        info.height,
        frames.len()
    );
}

#[test]
fn bad_options_are_named() {
    let sol = vertical_hop();
    let path = out_dir("gif_bad").join("a.gif");
    for (opts, field) in [
        (
            GifOptions {
                width: 10,
                ..GifOptions::default()
            },
            "width",
        ),
        (
            GifOptions {
                frame_stride: 0,
                ..GifOptions::default()
            },
            "frame_stride",
        ),
        (
            GifOptions {
                speed: f64::NAN,
                ..GifOptions::default()
            },
            "speed",
        ),
    ] {
        let err = write_animation_gif(&sol, &path, &opts).unwrap_err();
        assert!(
            matches!(err, PlotError::Option { field: ref f, .. } if f == field),
            "{err}"
        );
    }
    assert!(!path.exists());
}
