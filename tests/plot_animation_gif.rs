//! The animated GIF: decodes with the expected frame count, size and delay, and moves.

mod plot_support;

use std::fs::File;

use hopper::plot::PlotError;
use hopper::plot::animation_gif::{
    END_HOLD_MS, GifOptions, write_animation_gif, write_animation_gifs_on_one_scale,
};
use plot_support::{back_flip, out_dir, vertical_hop};

/// Decodes every frame and composes it onto the canvas (frames store only the rectangle
/// that changed, to be kept): (width, height, full frames as RGBA buffers, delays in
/// 10 ms units).
fn decode(path: &std::path::Path) -> (u16, u16, Vec<Vec<u8>>, Vec<u16>) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(File::open(path).unwrap()).unwrap();
    let (w, h) = (dec.width(), dec.height());
    let (wu, hu) = (usize::from(w), usize::from(h));
    let mut canvas = vec![0u8; 4 * wu * hu];
    let mut frames = Vec::new();
    let mut delays = Vec::new();
    while let Some(frame) = dec.read_next_frame().unwrap() {
        let (left, top) = (usize::from(frame.left), usize::from(frame.top));
        let (fw, fh) = (usize::from(frame.width), usize::from(frame.height));
        assert!(left + fw <= wu && top + fh <= hu, "frame outside the image");
        if frames.is_empty() {
            assert_eq!((fw, fh), (wu, hu), "the first frame must cover the image");
        }
        assert_eq!(frame.dispose, gif::DisposalMethod::Keep);
        for y in 0..fh {
            let src = &frame.buffer[4 * y * fw..4 * (y + 1) * fw];
            let at = 4 * ((top + y) * wu + left);
            canvas[at..at + 4 * fw].copy_from_slice(src);
        }
        frames.push(canvas.clone());
        delays.push(frame.delay);
    }
    (w, h, frames, delays)
}

#[test]
fn gif_has_one_frame_per_stride_plus_mode_changes_and_real_time_delays() {
    let sol = vertical_hop(); // 40 knots: stance 0–9, flight 10–29, stance 30–39
    let dir = out_dir("gif");
    let opts = GifOptions {
        width: 360,
        frame_stride: 3,
        speed: 0.5,
    };
    let info = write_animation_gif(&sol, &dir.join("animation.gif"), &opts).unwrap();
    // Knots 0, 3, …, 39, and 9, 10, 11 (take-off) and 29, 30, 31 (landing).
    let mut expected: Vec<usize> = (0..14).map(|i| 3 * i).collect();
    expected.extend([9, 10, 11, 29, 30, 31]);
    expected.sort_unstable();
    expected.dedup();
    assert_eq!(info.frame_knots, expected);
    // Each frame lasts until the next one's knot: 0.01 s per knot at half speed = 20 ms per
    // knot; the last frame is held.
    let want: Vec<u32> = info
        .frame_knots
        .windows(2)
        .map(|w| 20 * (w[1] - w[0]) as u32)
        .chain([END_HOLD_MS])
        .collect();
    assert_eq!(info.frame_delays_ms, want);
    let (w, h, frames, delays) = decode(&info.path);
    assert_eq!(frames.len(), expected.len());
    assert_eq!((u32::from(w), u32::from(h)), (info.width, info.height));
    assert_eq!(info.width, 360);
    assert!((180..=600).contains(&info.height), "height {}", info.height);
    let stored: Vec<u32> = delays.iter().map(|&d| 10 * u32::from(d)).collect();
    assert_eq!(stored, want);
    // The leg moves: the apex frame differs from the first one, and so does every frame
    // from the one before it (the clock and the leg change).
    let apex = expected.iter().position(|&k| k == 21).unwrap();
    assert_ne!(frames[0], frames[apex]);
    for i in 1..frames.len() {
        assert_ne!(
            frames[i - 1],
            frames[i],
            "frame {i} repeats frame {}",
            i - 1
        );
    }
    let size = std::fs::metadata(&info.path).unwrap().len();
    eprintln!("GIF {}×{}, {} frames, {} bytes", w, h, frames.len(), size);
}

#[test]
fn composed_frames_show_the_red_stance_foot_exactly_in_stance() {
    // Every knot of a short hop. Frames after the first store only what changed, so a
    // rectangle that missed the old foot would leave red behind in the flight frames.
    let sol = plot_support::hop("short", 3, 4, 3, 0.2, 0.0);
    let dir = out_dir("gif_rects");
    let opts = GifOptions {
        width: 200,
        frame_stride: 1,
        speed: 1.0,
    };
    let info = write_animation_gif(&sol, &dir.join("all.gif"), &opts).unwrap();
    assert_eq!(info.frame_knots, (0..10).collect::<Vec<_>>());
    let (_, _, frames, _) = decode(&info.path);
    for (frame, &k) in frames.iter().zip(&info.frame_knots) {
        let red = frame
            .chunks_exact(4)
            .filter(|p| p[0] > 180 && p[1] < 90 && p[2] < 90)
            .count();
        let stance = sol.modes[k] == hopper::io::ModeName::Stance;
        assert_eq!(red > 20, stance, "knot {k}: {red} red pixels");
    }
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
    // Knots 0, 4, …, 96, the last knot 99, and 29, 30, 31 and 79, 80, 81 around take-off
    // and landing (80 is on the stride).
    assert_eq!(info.frame_knots.len(), 26 + 5);
    assert_eq!(info.frame_knots.last(), Some(&99));
    for k in [29, 30, 31, 79, 80, 81] {
        assert!(info.frame_knots.contains(&k), "knot {k} missing");
    }
    let (w, h, frames, _) = decode(&info.path);
    assert_eq!(frames.len(), 31);
    save_strip(
        &dir.join("frames.png"),
        w,
        h,
        &[&frames[0], &frames[10], &frames[16], &frames[30]],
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

#[test]
fn gifs_on_one_scale_share_their_size_and_draw_each_motion_unchanged_otherwise() {
    let (hop, flip) = (vertical_hop(), back_flip());
    let dir = out_dir("gif_one_scale");
    let opts = GifOptions::default();
    let own = [
        write_animation_gif(&hop, &dir.join("hop.gif"), &opts).unwrap(),
        write_animation_gif(&flip, &dir.join("flip.gif"), &opts).unwrap(),
    ];
    assert_ne!(
        own[0].height, own[1].height,
        "the two scenes differ in shape"
    );
    let (hop_path, flip_path) = (dir.join("hop-joint.gif"), dir.join("flip-joint.gif"));
    let joint = write_animation_gifs_on_one_scale(
        &[(&hop, hop_path.as_path()), (&flip, flip_path.as_path())],
        &opts,
    )
    .unwrap();
    assert_eq!(joint.len(), 2);
    assert_eq!(
        (joint[0].width, joint[0].height),
        (joint[1].width, joint[1].height)
    );
    for (j, o) in joint.iter().zip(&own) {
        assert_eq!(j.frame_knots, o.frame_knots);
        assert_eq!(j.frame_delays_ms, o.frame_delays_ms);
        let (w, h, frames, _) = decode(&j.path);
        assert_eq!((u32::from(w), u32::from(h)), (j.width, j.height));
        assert_eq!(frames.len(), j.frame_knots.len());
    }
    // The shared view is neither scene's own.
    assert!(joint.iter().zip(&own).any(|(j, o)| j.height != o.height));
    // An invalid solution writes nothing.
    let mut bad = hop.clone();
    bad.x.pop();
    let none = dir.join("none.gif");
    assert!(matches!(
        write_animation_gifs_on_one_scale(&[(&hop, none.as_path()), (&bad, none.as_path())], &opts),
        Err(PlotError::Solution { .. })
    ));
    assert!(!none.exists());
}
