//! `hopper replay` end to end: the report it prints, the files it writes, its exit status.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use hopper::io::SolutionFile;
use hopper::replay::REPLAY_SOLVER_NAME;

fn hopper(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hopper"))
        .args(args)
        .output()
        .expect("the hopper binary runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hopper-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Solves vertical-hop into `dir` and returns its solution file.
fn solve_vertical_hop(dir: &Path) -> PathBuf {
    let out = hopper(&[
        "solve",
        "vertical-hop",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let file = dir.join("vertical-hop/solution.json");
    assert!(file.is_file());
    file
}

fn check_figure(dir: &Path) {
    let svg = std::fs::read_to_string(dir.join("replay.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    assert!(svg.contains("plan vs continuous replay"));
    assert!(svg.contains("θ1 replay"));
    let png = image::open(dir.join("replay.png")).unwrap();
    assert_eq!((png.width(), png.height()), (900, 740));
}

#[test]
fn replay_of_a_solved_hop_reports_writes_and_exits_by_its_verdict() {
    let dir = temp_dir("replay");
    let file = solve_vertical_hop(&dir);
    let out = hopper(&["replay", file.to_str().unwrap()]);
    let stdout = text(&out.stdout);
    let code = out.status.code();
    assert!(
        code == Some(0) || code == Some(1),
        "{code:?}: {}",
        text(&out.stderr)
    );
    for needle in [
        "all knots",
        "|Δθ1|",
        "|Δcentre|",
        "landing @50",
        "foot at touch-down",
        "spread of L about the CoM",
        "min stance λy",
    ] {
        assert!(stdout.contains(needle), "no {needle:?} in\n{stdout}");
    }
    // no friction cone in the paper's task
    assert!(!stdout.contains("friction cone"), "{stdout}");
    let verdict = stdout.lines().last().unwrap_or_default();
    match verdict {
        "confirmed" => assert_eq!(code, Some(0)),
        "not confirmed" => assert_eq!(code, Some(1)),
        other => panic!("last line {other:?}"),
    }
    // PROBLEM.md §9: the implicit-Euler hop is 0.05–1.5 rad off on the continuous leg
    assert_eq!(verdict, "not confirmed");

    let plan_dir = dir.join("vertical-hop");
    let replayed = SolutionFile::read(&plan_dir.join("replay.json")).unwrap();
    assert_eq!(replayed.solver.name, REPLAY_SOLVER_NAME);
    assert_eq!(replayed.solver.status, "simulated");
    let plan = SolutionFile::read(&file).unwrap();
    assert_eq!(replayed.modes, plan.modes);
    assert_eq!(replayed.x[0], plan.x_init);
    assert_ne!(replayed.x[74], plan.x[74]);
    check_figure(&plan_dir);

    // --out DIR, and the replay of the replay confirms it
    let other = dir.join("again");
    let replay_json = plan_dir.join("replay.json");
    let out = hopper(&[
        "replay",
        replay_json.to_str().unwrap(),
        "--out",
        other.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    assert_eq!(text(&out.stdout).lines().last(), Some("confirmed"));
    check_figure(&other);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_exits_2_with_one_message() {
    let dir = temp_dir("replay-bad");
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.json");
    let out = hopper(&["replay", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.starts_with("error:") && stderr.contains("missing.json"),
        "{stderr}"
    );
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(out.stdout.is_empty());

    let invalid = dir.join("invalid.json");
    std::fs::write(&invalid, "{\"format\": \"hopper-solution/1\"}").unwrap();
    let out = hopper(&["replay", invalid.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).starts_with("error:"));
    assert!(!dir.join("replay.json").exists());

    let file = solve_vertical_hop(&dir);
    let out = hopper(&["replay", file.to_str().unwrap(), "--substeps", "0"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("substeps"), "{stderr}");
    let out = hopper(&["replay", file.to_str().unwrap(), "--baumgarte-omega", "-3"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("baumgarte_omega"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}
