//! The `plot`, `animate` and `report` commands and `solve --plot --animate`, run as the
//! binary: exit statuses, messages, and the files they write (decoded and parsed).

mod plot_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Instant;

use hopper::io::SolutionFile;
use plot_support::{assert_self_contained, decode_png, out_dir, parse_svg, references};

/// Runs the binary with `args`.
fn hopper(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hopper"))
        .args(args)
        .output()
        .expect("cannot run hopper")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn path_arg(p: &Path) -> &str {
    p.to_str().expect("test paths are UTF-8")
}

/// Frame count and size of a GIF.
fn gif_frames(path: &Path) -> (u16, u16, usize) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut dec = gif::DecodeOptions::new().read_info(file).unwrap();
    let (w, h) = (dec.width(), dec.height());
    let mut n = 0;
    while dec.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    (w, h, n)
}

/// Solves `task` quietly into `dir` and returns the path of its solution file.
fn solved(task: &str, dir: &Path, extra: &[&str]) -> PathBuf {
    let mut args = vec!["solve", task, "--out", path_arg(dir), "-q"];
    args.extend_from_slice(extra);
    let out = hopper(&args);
    assert!(out.status.success(), "solve failed: {}", text(&out.stderr));
    dir.join(task).join("solution.json")
}

/// Largest |a − b| over every knot and state component.
fn deviation(a: &SolutionFile, b: &SolutionFile) -> f64 {
    a.x.iter()
        .flatten()
        .zip(b.x.iter().flatten())
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

const TASKS: [&str; 5] = [
    "dynamics",
    "vertical-hop",
    "forward-hop",
    "front-flip",
    "back-flip",
];

/// The physical tasks (PROBLEM.md §6), each with its paper counterpart.
const PHYSICAL: [(&str, &str); 4] = [
    ("vertical-hop-physical", "vertical-hop"),
    ("forward-hop-physical", "forward-hop"),
    ("back-flip-physical", "back-flip"),
    ("front-flip-physical", "front-flip"),
];

/// Every task of the report: the paper's and the physical ones.
fn all_tasks() -> Vec<&'static str> {
    TASKS
        .iter()
        .copied()
        .chain(PHYSICAL.iter().map(|p| p.0))
        .collect()
}

/// The printed summary line of `task` (its first word is the task's name).
fn summary_line<'a>(stdout: &'a str, task: &str) -> &'a str {
    stdout
        .lines()
        .find(|l| l.split_whitespace().next() == Some(task) && l.contains(" status "))
        .unwrap_or_else(|| panic!("no summary line for {task}: {stdout}"))
}

/// The summary-table row of `task` (the first table of the page).
fn summary_row<'a>(html: &'a str, task: &str) -> &'a str {
    let table = &html[..html.find("</table>").unwrap()];
    let start = table
        .find(&format!(">{task}</a></td>"))
        .unwrap_or_else(|| panic!("no summary row for {task}"));
    &table[start..start + table[start..].find("</tr>").unwrap()]
}

#[test]
fn report_solves_all_tasks_replays_them_and_says_where_the_page_is() {
    let dir = out_dir("cli_report");
    let start = Instant::now();
    let out = hopper(&["report", "--out", path_arg(&dir)]);
    let elapsed = start.elapsed();
    let stdout = text(&out.stdout);
    let stderr = text(&out.stderr);
    let index = dir.join("index.html");
    assert!(
        stdout.contains(&format!("report: {}", index.display())),
        "{stdout}\n{stderr}"
    );
    assert!(stdout.contains("open file://"), "{stdout}");
    let html = std::fs::read_to_string(&index).unwrap();
    assert_self_contained(&html);
    assert!(
        html.contains("Produced by `hopper report --out "),
        "no note"
    );
    // Every link of the page resolves to a file of the report.
    for r in references(&html) {
        let Some(v) = r.strip_prefix("href=").or_else(|| r.strip_prefix("src=")) else {
            continue;
        };
        if !v.starts_with('#') {
            assert!(dir.join(v).is_file(), "missing {v}");
        }
    }
    // Exit status 0 exactly when every task converged; otherwise 1, naming those that did
    // not (the native solver need not converge on every physical task).
    let mut unconverged = Vec::new();
    for task in all_tasks() {
        let sol = SolutionFile::read(&dir.join(task).join("solution.json")).unwrap();
        assert_eq!(sol.task, task);
        if sol.solver.status != "converged" {
            unconverged.push(task);
        }
    }
    if unconverged.is_empty() {
        assert!(out.status.success(), "{stdout}\n{stderr}");
    } else {
        assert_eq!(out.status.code(), Some(1), "{stdout}\n{stderr}");
        assert!(
            stderr.contains(&format!("not converged: {}", unconverged.join(", "))),
            "{stderr}"
        );
    }
    for task in TASKS {
        let sub = dir.join(task);
        // The dynamics task has its own section; the others sit in their motion's.
        let heading = if task == "dynamics" { "h2" } else { "h3" };
        assert!(html.contains(&format!("<{heading} id=\"task-{task}\">{task}</{heading}>")));
        let sol = SolutionFile::read(&sub.join("solution.json")).unwrap();
        assert_eq!(sol.task, task);
        assert_eq!(sol.solver.status, "converged", "{task}");
        let replay = SolutionFile::read(&sub.join("simulation.json")).unwrap();
        assert_eq!(replay.solver.status, "simulated");
        assert_eq!(
            replay.u, sol.u,
            "{task}: the replay must use the solution's controls"
        );
        // The printed deviation is the one recomputed here from the two files.
        let line = summary_line(&stdout, task);
        let printed: f64 = line
            .split("replay deviation ")
            .nth(1)
            .and_then(|v| v.split_whitespace().next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("no deviation in {line:?}"));
        let d = deviation(&sol, &replay);
        assert!(
            (printed - d).abs() <= 0.01 * d + 1e-300,
            "{task}: printed {printed}, recomputed {d}"
        );
        let (w, h, _) = decode_png(&sub.join("trajectory.png"));
        assert_eq!((w, h), (900, 970));
        decode_png(&sub.join("solver_vs_simulator.png"));
        let (_, svg_w, _) =
            parse_svg(&std::fs::read_to_string(sub.join("trajectory.svg")).unwrap());
        assert_eq!(svg_w, "900");
        let (gw, _, frames) = gif_frames(&sub.join("animation.gif"));
        assert_eq!(gw, 420);
        assert!(frames > 10, "{task}: {frames} frames");
        assert_self_contained(&std::fs::read_to_string(sub.join("animation.html")).unwrap());
    }
    // Every plan's continuous replay (PROBLEM.md §9): its files, and the verdict printed and
    // shown is the one recomputed here from the solution file.
    for task in all_tasks() {
        let sub = dir.join(task);
        let sol = SolutionFile::read(&sub.join("solution.json")).unwrap();
        let report =
            hopper::replay::replay_file(&sol, &hopper::sim::ContinuousOptions::default()).unwrap();
        let replayed = SolutionFile::read(&sub.join("replay.json")).unwrap();
        assert_eq!(replayed.solver.name, hopper::replay::REPLAY_SOLVER_NAME);
        assert_eq!(replayed.modes, sol.modes);
        decode_png(&sub.join("replay.png"));
        let (gw, _, frames) = gif_frames(&sub.join("replay.gif"));
        assert_eq!(gw, 420);
        assert!(frames > 10, "{task}: {frames} replay frames");
        let line = summary_line(&stdout, task);
        let (verdict, class) = if report.confirmed {
            ("continuous replay confirmed", "good\">confirmed")
        } else {
            ("continuous replay not confirmed", "bad\">not confirmed")
        };
        assert!(line.contains(verdict), "{task}: {line}");
        assert!(summary_row(&html, task).contains(class), "{task}");
        let printed: f64 = line
            .split("(|Δθ| ")
            .nth(1)
            .and_then(|v| v.split_whitespace().next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("no |Δθ| in {line:?}"));
        let d = report.deviation.theta1.max(report.deviation.theta2);
        assert!((printed - d).abs() <= 0.01 * d, "{task}: {printed} vs {d}");
    }
    // PROBLEM.md §9: the paper's flips do not hold up on the continuous leg.
    for task in ["front-flip", "back-flip"] {
        assert!(summary_line(&stdout, task).contains("continuous replay not confirmed"));
    }
    // The physical tasks: their own options and scheme, no simulator replay, each in one
    // section with its paper counterpart; a converged one is confirmed (§9).
    for (task, paper) in PHYSICAL {
        let sub = dir.join(task);
        let sol = SolutionFile::read(&sub.join("solution.json")).unwrap();
        assert_eq!(sol.params.scheme, hopper::ocp::Scheme::HermiteSimpson);
        assert_eq!(sol.params.actuation, "knee");
        assert_eq!(sol.options, hopper::ocp::TaskOptions::physical());
        assert!(!sub.join("simulation.json").exists());
        let line = summary_line(&stdout, task);
        assert!(
            line.contains("no simulator replay (hermite-simpson)"),
            "{line}"
        );
        if sol.solver.status == "converged" {
            assert!(line.contains("continuous replay confirmed"), "{line}");
        } else {
            assert!(summary_row(&html, task).contains("<td class=\"bad\">"));
        }
        let motion = &html[html
            .find(&format!("<section class=\"motion\" id=\"motion-{paper}\">"))
            .unwrap_or_else(|| panic!("no section for {paper}"))..];
        let motion = &motion[..motion.find("</section>").unwrap()];
        for t in [paper, task] {
            assert!(motion.contains(&format!("<h3 id=\"task-{t}\">{t}</h3>")));
            for gif in ["animation.gif", "replay.gif"] {
                assert!(
                    motion.contains(&format!("<img src=\"{t}/{gif}\"")),
                    "{t}/{gif}"
                );
            }
        }
    }
    eprintln!(
        "hopper report: {:.2} s in this profile",
        elapsed.as_secs_f64()
    );
}

#[test]
fn a_report_whose_tasks_do_not_converge_exits_1_and_is_written_all_the_same() {
    let dir = out_dir("cli_report_unconverged");
    // A physical-leg flag goes to every task, on top of the physical tasks' own options.
    let out = hopper(&[
        "report",
        "--out",
        path_arg(&dir),
        "--max-iter",
        "2",
        "--knee-range",
        "0,3",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("not converged: dynamics"), "{stderr}");
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let tasks = all_tasks();
    assert_eq!(
        html.matches("<td class=\"bad\">max_iterations</td>")
            .count(),
        2 * tasks.len(),
        "summary row and section of every task"
    );
    assert!(html.contains("The solver stopped without converging (max_iterations)"));
    assert!(
        html.contains("--knee-range 0,3 --max-iter 2"),
        "no command line"
    );
    for task in &tasks {
        let sol = SolutionFile::read(&dir.join(task).join("solution.json")).unwrap();
        assert_eq!(sol.solver.status, "max_iterations");
        assert_eq!(sol.options.knee_range, Some([0.0, 3.0]), "{task}");
    }
    for (task, _) in PHYSICAL {
        let sol = SolutionFile::read(&dir.join(task).join("solution.json")).unwrap();
        let want = hopper::ocp::TaskOptions {
            knee_range: Some([0.0, 3.0]),
            ..hopper::ocp::TaskOptions::physical()
        };
        assert_eq!(sol.options, want, "{task}");
        assert_eq!(sol.params.actuation, "knee");
        assert_eq!(sol.params.scheme, hopper::ocp::Scheme::HermiteSimpson);
    }
    let sol = SolutionFile::read(&dir.join("back-flip/solution.json")).unwrap();
    assert_eq!(sol.params.actuation, "seed");
    assert!(!sol.options.unilateral && sol.options.friction.is_none());
}

#[test]
fn report_help_names_the_physical_tasks_and_keeps_its_options() {
    let out = hopper(&["report", "--help"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let help = text(&out.stdout);
    for needle in [
        "physical",
        "continuous",
        "--out",
        "--solver",
        "--max-iter",
        "--unilateral",
        "--friction",
        "--scheme",
    ] {
        assert!(help.contains(needle), "no {needle:?} in\n{help}");
    }
}

#[test]
fn plot_writes_the_figures_next_to_the_file_or_into_out() {
    let dir = out_dir("cli_plot");
    let file = solved("forward-hop", &dir, &[]);
    let out = hopper(&["plot", path_arg(&file)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let here = dir.join("forward-hop");
    for f in [
        "trajectory.svg",
        "trajectory.png",
        "solver_vs_simulator.svg",
        "solver_vs_simulator.png",
    ] {
        assert!(here.join(f).is_file(), "{f}");
        assert!(
            stdout.contains(&here.join(f).display().to_string()),
            "{stdout}"
        );
    }
    let (texts, _, _) =
        parse_svg(&std::fs::read_to_string(here.join("solver_vs_simulator.svg")).unwrap());
    assert!(
        texts.contains("forward-hop — solver vs simulator"),
        "{texts}"
    );
    // --out elsewhere, without the replay.
    let other = dir.join("elsewhere");
    let out = hopper(&[
        "plot",
        path_arg(&file),
        "--out",
        path_arg(&other),
        "--no-replay",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(other.join("trajectory.png").is_file());
    assert!(!other.join("solver_vs_simulator.svg").exists());
    // A simulator file is not compared with itself.
    let sim_dir = dir.join("sim");
    let out = hopper(&[
        "simulate",
        "--controls",
        path_arg(&file),
        "--out",
        path_arg(&sim_dir),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let sim = sim_dir.join("forward-hop").join("simulation.json");
    let out = hopper(&["plot", path_arg(&sim)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(sim_dir.join("forward-hop/trajectory.svg").is_file());
    assert!(!sim_dir.join("forward-hop/solver_vs_simulator.svg").exists());
}

#[test]
fn animate_writes_the_gif_and_the_player_with_the_chosen_gif_options() {
    let dir = out_dir("cli_animate");
    let file = solved("vertical-hop", &dir, &["--foot-clearance", "--unilateral"]);
    let anim = dir.join("anim");
    let out = hopper(&[
        "animate",
        path_arg(&file),
        "--out",
        path_arg(&anim),
        "--gif-width",
        "240",
        "--gif-stride",
        "10",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let (w, _, frames) = gif_frames(&anim.join("animation.gif"));
    assert_eq!(w, 240);
    // 75 knots: 0, 10, …, 70, 74 and the knots around take-off (24, 25, 26) and landing
    // (49, 51; 50 is on the stride).
    assert_eq!(frames, 9 + 5);
    let html = std::fs::read_to_string(anim.join("animation.html")).unwrap();
    assert_self_contained(&html);
    assert!(html.contains("vertical-hop — converged"));
    // Next to the file by default.
    let out = hopper(&["animate", path_arg(&file)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(dir.join("vertical-hop/animation.gif").is_file());
    assert!(dir.join("vertical-hop/animation.html").is_file());
}

#[test]
fn solve_with_plot_and_animate_writes_everything_next_to_the_solution() {
    let dir = out_dir("cli_solve_plot");
    let out = hopper(&[
        "solve",
        "back-flip",
        "--out",
        path_arg(&dir),
        "-q",
        "--plot",
        "--animate",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let here = dir.join("back-flip");
    for f in [
        "solution.json",
        "trajectory.csv",
        "trajectory.svg",
        "trajectory.png",
        "solver_vs_simulator.svg",
        "solver_vs_simulator.png",
        "animation.gif",
        "animation.html",
    ] {
        assert!(here.join(f).is_file(), "{f}");
    }
    // Without the flags, only the solution and the CSV.
    let plain = dir.join("plain");
    let out = hopper(&["solve", "dynamics", "--out", path_arg(&plain), "-q"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let names: Vec<String> = std::fs::read_dir(plain.join("dynamics"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn bad_input_exits_2_with_a_message_that_names_it() {
    let dir = out_dir("cli_errors");
    let missing = dir.join("no-such.json");
    for cmd in ["plot", "animate"] {
        let out = hopper(&[cmd, path_arg(&missing)]);
        assert_eq!(out.status.code(), Some(2), "{cmd}");
        let stderr = text(&out.stderr);
        assert!(stderr.contains("no-such.json"), "{cmd}: {stderr}");
    }
    let broken = dir.join("broken.json");
    std::fs::write(&broken, "{\"format\": \"hopper-solution/1\"}").unwrap();
    let out = hopper(&["plot", path_arg(&broken)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("broken.json"));
    let file = dir.join("hop.json");
    plot_support::vertical_hop().write(&file).unwrap();
    let out = hopper(&["animate", path_arg(&file), "--gif-width", "10"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("width") && stderr.contains("160"),
        "{stderr}"
    );
    assert!(!dir.join("animation.gif").exists());
    #[cfg(not(feature = "ipopt"))]
    {
        let out = hopper(&[
            "report",
            "--out",
            path_arg(&dir.join("r")),
            "--solver",
            "ipopt",
        ]);
        assert_eq!(out.status.code(), Some(2));
        assert!(text(&out.stderr).contains("--features ipopt"));
        assert!(!dir.join("r").exists());
    }
}
