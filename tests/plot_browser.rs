//! Headless-browser test of the HTML player and the report (Debian package `chromium`).
//!
//! Loads the pages from `file://` with `?t=<seconds>` (which the player applies exactly as a
//! slider move, through the slider's `input` event), dumps the DOM after the scripts ran and
//! checks: no console message at all, every player initialised, and the leg's drawing at the
//! knot of that time equal to PROBLEM.md §1's kinematics — and different at other times.
//! Playback is checked by loading the page without `?t` and holding its `load` event open
//! for a second of wall time.
//! Without a browser the test fails when `CI` is set and otherwise says it did not run.

mod plot_support;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use hopper::plot::animation_html::write_animation_html;
use hopper::plot::report_page::{ReportEntry, write_report};
use plot_support::{back_flip, leg, out_dir, vertical_hop};

/// The browser: `$HOPPER_CHROMIUM`, else the first of chromium / chromium-browser /
/// google-chrome on `PATH`.
fn find_browser() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("HOPPER_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|dir| {
            ["chromium", "chromium-browser", "google-chrome"].map(|name| dir.join(name))
        })
        .find(|p| p.is_file())
}

/// The browser, or `None` after saying why the test does not run (panics under CI).
fn browser_or_skip() -> Option<PathBuf> {
    let found = find_browser();
    if found.is_none() {
        if std::env::var_os("CI").is_some() {
            panic!("CI is set but no chromium was found (apt-get install -y chromium)");
        }
        // Written to the real stderr, past the test harness's output capture, so that it
        // shows in a normal `cargo test` run.
        let _ = writeln!(
            std::io::stderr(),
            "plot_browser: NOT RUN — no chromium on PATH (apt-get install -y chromium, \
             or set HOPPER_CHROMIUM); set CI=1 to make this a failure"
        );
    }
    found
}

/// Loads `page?t=<t>` headless and returns (dumped DOM, console lines from stderr).
fn dump(browser: &Path, page: &Path, t: f64, work: &Path) -> (String, Vec<String>) {
    dump_url(browser, page, &format!("?t={t}"), &[], work)
}

/// Loads `page<query>` headless with `extra` flags and returns (dumped DOM, console lines
/// from stderr). Output goes to files in `work` (a pipe would fill up and stall the browser).
/// One browser at a time: several headless Chromiums at once on a 2-core machine starve
/// each other of frames, and a virtual-time budget can then run out before the first one.
static ONE_BROWSER: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn dump_url(
    browser: &Path,
    page: &Path,
    query: &str,
    extra: &[&str],
    work: &Path,
) -> (String, Vec<String>) {
    let _one = ONE_BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let _ = std::fs::remove_dir_all(work);
    std::fs::create_dir_all(work).unwrap();
    let (out_path, err_path) = (work.join("dom.html"), work.join("stderr.txt"));
    let url = format!("file://{}{query}", page.canonicalize().unwrap().display());
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-quic",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .args(extra)
        .arg(format!(
            "--user-data-dir={}",
            work.join("profile").display()
        ))
        .arg("--dump-dom")
        .arg(&url)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path).unwrap())
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .expect("cannot start the browser");
    let deadline = Instant::now() + Duration::from_secs(90);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("browser did not finish within 90 s on {url}");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let stderr = std::fs::read_to_string(&err_path).unwrap();
    assert!(status.success(), "browser failed ({status}): {stderr}");
    let console = stderr
        .lines()
        .filter(|l| l.contains("CONSOLE"))
        .map(str::to_string)
        .collect();
    (std::fs::read_to_string(&out_path).unwrap(), console)
}

/// The `i`-th leg drawing of a dumped page: (link 1 line, link 2 line, com) coordinates.
fn drawn_leg(dom: &str, i: usize) -> ([f64; 4], [f64; 4], [f64; 2]) {
    let start = dom
        .match_indices("<svg class=\"hp-leg\"")
        .nth(i)
        .expect("no leg svg")
        .0;
    let end = start + dom[start..].find("</svg>").unwrap() + 6;
    let doc = roxmltree::Document::parse(&dom[start..end]).unwrap();
    let node = |class: &str| {
        doc.descendants()
            .find(|n| n.attribute("class") == Some(class))
            .unwrap_or_else(|| panic!("no {class}"))
    };
    let num = |n: roxmltree::Node, a: &str| -> f64 {
        n.attribute(a)
            .unwrap_or_else(|| panic!("{a} not set by the script"))
            .parse()
            .unwrap()
    };
    let line = |class: &str| {
        let n = node(class);
        [num(n, "x1"), num(n, "y1"), num(n, "x2"), num(n, "y2")]
    };
    let com = node("hp-com");
    (
        line("hp-link1"),
        line("hp-link2"),
        [num(com, "cx"), num(com, "cy")],
    )
}

fn cursor_x(dom: &str) -> f64 {
    let i = dom.find("class=\"hp-cursor\"").expect("no cursor");
    let tag_start = dom[..i].rfind('<').unwrap();
    let tag = &dom[tag_start..tag_start + dom[tag_start..].find('>').unwrap()];
    let v = tag
        .split("x1=\"")
        .nth(1)
        .expect("cursor x1")
        .split('"')
        .next()
        .unwrap();
    v.parse().unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-5
}

#[test]
fn player_draws_the_leg_of_the_slider_time_without_console_errors() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let sol = vertical_hop();
    let dir = out_dir("browser_player");
    let page = write_animation_html(&sol, &dir.join("animation.html")).unwrap();
    let mut seen = Vec::new();
    for (t, k) in [(0.0, 0), (0.15, 15), (0.304, 30)] {
        let (dom, console) = dump(&browser, &page, t, &dir.join("chromium"));
        assert!(
            console.is_empty(),
            "console output at t = {t}: {console:#?}"
        );
        assert!(
            dom.contains("data-ready=\"1\""),
            "player did not initialise at t = {t}"
        );
        assert!(
            dom.contains(&format!("data-knot=\"{k}\"")),
            "wrong knot at t = {t}"
        );
        let (l1, l2, com) = drawn_leg(&dom, 0);
        let [foot, knee, hip, c] = leg(&sol, k);
        let want1 = [foot[0], foot[1], knee[0], knee[1]];
        let want2 = [knee[0], knee[1], hip[0], hip[1]];
        for i in 0..4 {
            assert!(
                close(l1[i], want1[i]) && close(l2[i], want2[i]),
                "t = {t}: {l1:?} {l2:?}"
            );
        }
        assert!(
            close(com[0], c[0]) && close(com[1], c[1]),
            "t = {t}: com {com:?}"
        );
        seen.push((l2, cursor_x(&dom)));
    }
    // Moving the slider moves the leg and the figure's time cursor.
    assert_ne!(seen[0].0, seen[1].0);
    assert!(
        seen[0].1 < seen[1].1 && seen[1].1 < seen[2].1,
        "cursor x {:?}",
        seen
    );
}

/// A copy of `page` whose `load` event waits for an image read from a named pipe, which a
/// thread fills after `hold` of wall time: `--dump-dom` dumps at `load`, and without the
/// hold that is before the browser has drawn more than a frame or two. (A virtual-time
/// budget does not help: animation frames follow the wall clock, and virtual time skips
/// ahead while the page waits for them.)
fn held_copy(page: &Path, dir: &Path, hold: Duration) -> PathBuf {
    let pipe = dir.join("hold.svg");
    let _ = std::fs::remove_file(&pipe);
    let made = Command::new("mkfifo").arg(&pipe).status().expect("mkfifo");
    assert!(made.success(), "mkfifo {}", pipe.display());
    let html = std::fs::read_to_string(page).unwrap();
    let held = html.replacen(
        "</body>",
        "<img src=\"hold.svg\" alt=\"\" width=\"1\" height=\"1\"></body>",
        1,
    );
    assert_ne!(held, html, "no </body> in {}", page.display());
    let copy = dir.join("held.html");
    std::fs::write(&copy, held).unwrap();
    std::thread::spawn(move || {
        std::thread::sleep(hold);
        // Opening for writing waits for the browser to open the pipe for reading.
        if let Ok(mut w) = std::fs::OpenOptions::new().write(true).open(&pipe) {
            let _ =
                w.write_all(br#"<svg xmlns="http://www.w3.org/2000/svg" width="1" height="1"/>"#);
        }
    });
    copy
}

/// The value of `data-<name>` on the first element that carries it.
fn data_attr<T: std::str::FromStr>(dom: &str, name: &str) -> Option<T> {
    dom.split(&format!("data-{name}=\""))
        .nth(1)
        .and_then(|r| r.split('"').next())
        .and_then(|v| v.parse().ok())
}

#[test]
fn player_page_plays_on_its_own() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let sol = vertical_hop();
    let dir = out_dir("browser_autoplay");
    let page = write_animation_html(&sol, &dir.join("animation.html")).unwrap();
    // Without ?t the page starts playing. Hold it open for a second of wall time, and
    // longer if the browser drew fewer than five frames in it (a loaded machine).
    let mut seen = None;
    for hold in [1.0, 2.0, 4.0] {
        let held = held_copy(&page, &dir, Duration::from_secs_f64(hold));
        let (dom, console) = dump_url(&browser, &held, "", &[], &dir.join("chromium"));
        assert!(console.is_empty(), "console output: {console:#?}");
        assert!(dom.contains("class=\"hp-play\">Pause<"), "not playing");
        let frames: usize = data_attr(&dom, "frames").unwrap_or(0);
        seen = Some((dom, frames));
        if frames >= 5 {
            break;
        }
    }
    let (dom, frames) = seen.unwrap();
    assert!(
        frames >= 5,
        "the player drew {frames} frames in 1, 2 and 4 s of wall time"
    );
    // The playback clock ran (the loop restarts it at 0 after the last knot), and the knot
    // shown is the clock's.
    let time: f64 = data_attr(&dom, "time").expect("no data-time");
    let knot: usize = data_attr(&dom, "knot").expect("no data-knot");
    let h = sol.params.h;
    let t_end = (sol.x.len() - 1) as f64 * h;
    assert!((0.0..=t_end + 1e-9).contains(&time), "clock {time} s");
    assert_eq!(knot, (time / h).round() as usize, "clock {time} s");
    let (l1, _, _) = drawn_leg(&dom, 0);
    let [foot, knee, ..] = leg(&sol, knot);
    assert!(
        close(l1[0], foot[0]) && close(l1[3], knee[1]),
        "knot {knot}: {l1:?}"
    );
}

#[test]
fn report_initialises_every_player_without_console_errors() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let dir = out_dir("browser_report");
    let (hop, flip) = (vertical_hop(), back_flip());
    let entries = vec![
        ReportEntry {
            solution: hop.clone(),
            replay: None,
            replay_deviation: None,
            continuous: None,
            notes: Vec::new(),
        },
        ReportEntry {
            solution: flip.clone(),
            replay: Some(flip.clone()),
            replay_deviation: Some(0.0),
            continuous: None,
            notes: Vec::new(),
        },
    ];
    let index = write_report(&dir, &entries, "").unwrap();
    let (dom, console) = dump(&browser, &index, 0.2, &dir.join("chromium"));
    assert!(console.is_empty(), "console output: {console:#?}");
    assert_eq!(dom.matches("data-ready=\"1\"").count(), 2);
    assert_eq!(dom.matches("data-knot=\"20\"").count(), 2);
    for (i, sol) in [&hop, &flip].into_iter().enumerate() {
        let (_, l2, _) = drawn_leg(&dom, i);
        let [_, knee, hip, _] = leg(sol, 20);
        assert!(
            close(l2[0], knee[0]) && close(l2[3], hip[1]),
            "player {i}: {l2:?}"
        );
    }
}

/// The `<figure>` elements of the `i`-th animation row of a dumped page, as the browser
/// parsed them: the `src` of each image (or `None` for a placeholder).
fn gif_row(dom: &str, i: usize) -> Vec<Option<String>> {
    let start = dom
        .match_indices("<div class=\"gif-row\">")
        .nth(i)
        .expect("no animation row")
        .0;
    let row = &dom[start..start + dom[start..].find("<table").expect("no table after the row")];
    row.split("<figure>")
        .skip(1)
        .map(|fig| {
            fig.split("<img src=\"")
                .nth(1)
                .and_then(|r| r.split('"').next())
                .map(str::to_string)
        })
        .collect()
}

#[test]
fn a_report_with_a_paper_task_beside_its_physical_one_renders_every_player_and_row() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let dir = out_dir("browser_report_pairs");
    let options = hopper::sim::ContinuousOptions::default();
    let (hop, flip) = (vertical_hop(), back_flip());
    let physical = plot_support::replay_confirmed(&flip, "back-flip-physical");
    let replay = |sol: &hopper::io::SolutionFile| {
        Some(Ok(hopper::replay::replay_file(sol, &options).unwrap()))
    };
    let entries = vec![
        ReportEntry {
            solution: hop.clone(),
            replay: None,
            replay_deviation: None,
            continuous: Some(Err("no replay <here>".into())),
            notes: Vec::new(),
        },
        ReportEntry {
            solution: physical.clone(),
            replay: None,
            replay_deviation: None,
            continuous: replay(&physical),
            notes: Vec::new(),
        },
        ReportEntry {
            solution: flip.clone(),
            replay: Some(flip.clone()),
            replay_deviation: Some(0.0),
            continuous: replay(&flip),
            notes: Vec::new(),
        },
    ];
    let index = write_report(&dir, &entries, "").unwrap();
    let (dom, console) = dump(&browser, &index, 0.2, &dir.join("chromium"));
    assert!(console.is_empty(), "console output: {console:#?}");
    assert_eq!(dom.matches("data-ready=\"1\"").count(), 3);
    assert_eq!(dom.matches("data-knot=\"20\"").count(), 3);
    // Page order: the hop, then the flips' section with the paper's plan first.
    for (i, sol) in [&hop, &flip, &physical].into_iter().enumerate() {
        let (l1, l2, com) = drawn_leg(&dom, i);
        let [foot, knee, hip, c] = leg(sol, 20);
        let want = [
            foot[0], foot[1], knee[0], knee[1], hip[0], hip[1], c[0], c[1],
        ];
        let got = [l1[0], l1[1], l1[2], l1[3], l2[2], l2[3], com[0], com[1]];
        for (g, w) in got.iter().zip(&want) {
            assert!(close(*g, *w), "player {i}: drawn {got:?}, want {want:?}");
        }
    }
    // The row of animations survived the browser's parser: four figures, four images.
    assert_eq!(dom.matches("<div class=\"gif-row\">").count(), 1);
    let row = gif_row(&dom, 0);
    let want: Vec<Option<String>> = [
        "back-flip/animation.gif",
        "back-flip/replay.gif",
        "back-flip-physical/animation.gif",
        "back-flip-physical/replay.gif",
    ]
    .iter()
    .map(|s| Some(s.to_string()))
    .collect();
    assert_eq!(row, want);
    for gif in want.iter().flatten() {
        assert!(dir.join(gif).is_file(), "{gif}");
    }
    assert!(dom.contains("could not be carried out: no replay &lt;here&gt;"));
}

#[test]
fn the_report_of_the_command_plays_every_real_solution() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let dir = out_dir("browser_cli_report");
    let out = Command::new(env!("CARGO_BIN_EXE_hopper"))
        .args(["report", "--out"])
        .arg(&dir)
        .output()
        .expect("cannot run hopper");
    // Exit status 1 says that a solve did not converge (the report is written all the
    // same), and only that.
    // In the page's order: the dynamics task, then each paper task and its physical
    // counterpart (the solves need not all converge: the page shows every plan).
    let tasks = [
        "dynamics",
        "vertical-hop",
        "vertical-hop-physical",
        "forward-hop",
        "forward-hop-physical",
        "front-flip",
        "front-flip-physical",
        "back-flip",
        "back-flip-physical",
    ];
    let all_converged = tasks.iter().all(|t| {
        hopper::io::SolutionFile::read(&dir.join(t).join("solution.json"))
            .is_ok_and(|s| s.solver.status == "converged")
    });
    assert_eq!(
        out.status.code(),
        Some(if all_converged { 0 } else { 1 }),
        "hopper report failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    // t = 0.49 s: knot 49, the last flight knot of the paper's hops (foot below the ground);
    // every task has more knots.
    let (dom, console) = dump(
        &browser,
        &dir.join("index.html"),
        0.49,
        &dir.join("chromium"),
    );
    assert!(console.is_empty(), "console output: {console:#?}");
    assert_eq!(dom.matches("data-ready=\"1\"").count(), tasks.len());
    assert_eq!(dom.matches("data-knot=\"49\"").count(), tasks.len());
    // Four motions, each with its row of four animations, every one of them written.
    assert_eq!(dom.matches("<div class=\"gif-row\">").count(), 4);
    for (i, pair) in tasks[1..].chunks(2).enumerate() {
        let want: Vec<Option<String>> = pair
            .iter()
            .flat_map(|t| [format!("{t}/animation.gif"), format!("{t}/replay.gif")])
            .map(Some)
            .collect();
        assert_eq!(gif_row(&dom, i), want);
        for gif in want.iter().flatten() {
            assert!(dir.join(gif).is_file(), "{gif}");
        }
    }
    for (i, task) in tasks.iter().enumerate() {
        let sol = hopper::io::SolutionFile::read(&dir.join(task).join("solution.json")).unwrap();
        let (l1, l2, com) = drawn_leg(&dom, i);
        let [foot, knee, hip, c] = leg(&sol, 49);
        let want = [
            foot[0], foot[1], knee[0], knee[1], hip[0], hip[1], c[0], c[1],
        ];
        let got = [l1[0], l1[1], l1[2], l1[3], l2[2], l2[3], com[0], com[1]];
        for (g, w) in got.iter().zip(&want) {
            assert!(close(*g, *w), "{task}: drawn {got:?}, want {want:?}");
        }
    }
}
