//! Task files (PROBLEM.md §8): the reference and goal rule for any number of flights, the
//! round trip of every built-in through `task show`, the shipped examples, and one clear
//! error, with line and column, for every kind of bad file.

use std::f64::consts::{FRAC_PI_4, TAU};
use std::process::Command;

use hopper::model::{Mode, State};
use hopper::ocp::task_file::{self, TaskFileError, parse, to_toml};
use hopper::ocp::tasks::{self, BUILTIN_TASKS, PHYSICAL_TASKS, builtin, definition};

fn all_builtins() -> impl Iterator<Item = &'static str> {
    BUILTIN_TASKS.into_iter().chain(PHYSICAL_TASKS)
}

/// PROBLEM.md §5's reference, written out from its text for one stance–flight–stance
/// schedule: x_init before the flight, the flight rule with k0 the last stance knot before
/// it and k1 the first after it, x_goal (velocities zero) after it.
fn section5_reference(
    x_init: &State,
    [before, flight, after]: [usize; 3],
    (apex, distance, rotation): (f64, f64, f64),
    h: f64,
) -> Vec<State> {
    let mut goal = *x_init;
    goal[0] += distance;
    goal[2] += rotation;
    goal[3] += rotation;
    let (k0, k1) = (before as f64 - 1.0, (before + flight) as f64);
    let dt = (k1 - k0) * h;
    (0..before + flight + after)
        .map(|k| {
            if k < before {
                *x_init
            } else if k < before + flight {
                let s = (k as f64 - k0) / (k1 - k0);
                let mut r = *x_init;
                r[0] += distance * s;
                r[1] += apex * 4.0 * s * (1.0 - s);
                r[2] += rotation * s;
                r[3] += rotation * s;
                r[4] = distance / dt;
                r[5] = apex * 4.0 * (1.0 - 2.0 * s) / dt;
                r[6] = rotation / dt;
                r[7] = rotation / dt;
                r
            } else {
                goal
            }
        })
        .collect()
}

#[test]
fn the_reference_rule_reproduces_section_5_for_every_builtin() {
    let x_init = State::from([
        -0.5 * FRAC_PI_4.sin(),
        0.5 * FRAC_PI_4.cos(),
        FRAC_PI_4,
        -FRAC_PI_4,
        0.0,
        0.0,
        0.0,
        0.0,
    ]);
    type Case = (&'static str, [usize; 3], (f64, f64, f64));
    let cases: [Case; 8] = [
        ("vertical-hop", [25, 25, 25], (0.2, 0.0, 0.0)),
        ("forward-hop", [25, 25, 25], (0.1, 0.15, 0.0)),
        ("front-flip", [30, 50, 20], (0.375, 0.0, -TAU)),
        ("back-flip", [30, 50, 20], (0.375, 0.0, TAU)),
        ("vertical-hop-physical", [40, 25, 25], (0.2, 0.0, 0.0)),
        ("forward-hop-physical", [30, 25, 25], (0.1, 0.15, 0.0)),
        ("back-flip-physical", [30, 50, 20], (0.375, 0.0, TAU)),
        ("front-flip-physical", [60, 50, 20], (0.375, 0.0, -TAU)),
    ];
    for (name, knots, motion) in cases {
        let task = builtin(name).unwrap();
        let expected = section5_reference(&x_init, knots, motion, 0.01);
        // Exactly: the same operations in the same order.
        assert_eq!(task.reference, expected, "{name}");
        let goal = task.goal.as_ref().unwrap();
        assert_eq!(goal.state, *expected.last().unwrap(), "{name}");
        assert_eq!(goal.components, vec![0, 2, 3, 6, 7], "{name}");
    }
    let dynamics = builtin("dynamics").unwrap();
    assert!(dynamics.reference.iter().all(|r| *r == dynamics.x_init));
    assert!(dynamics.goal.is_none() && dynamics.zero_controls);
}

#[test]
fn task_show_round_trips_every_builtin_exactly() {
    for name in all_builtins() {
        let def = definition(name).unwrap();
        let text = to_toml(&def);
        let back = parse(&text, name).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        assert_eq!(back, def, "{name}");
        // The task (and so the NLP and its optimum) is the built-in's, bit for bit.
        assert_eq!(back.task().unwrap(), builtin(name).unwrap(), "{name}");
    }
}

/// `task show` prints what the library writes, and solving the printed file gives the
/// built-in's optimum to the last digit (two tasks solved end to end; the other seven
/// define equal tasks, checked above).
#[test]
fn a_shown_file_solves_to_the_builtins_optimum() {
    let dir = scratch_dir("taskshow");
    for name in ["vertical-hop", "dynamics"] {
        let out = hopper(&["task", "show", name]);
        assert!(out.status.success());
        let text = String::from_utf8(out.stdout).unwrap();
        assert_eq!(text, to_toml(&definition(name).unwrap()));
        let file = dir.join(format!("{name}.toml"));
        std::fs::write(&file, &text).unwrap();
        let mut costs = Vec::new();
        for (spec, sub) in [(file.to_str().unwrap(), "file"), (name, "builtin")] {
            let out_dir = dir.join(sub);
            let out = hopper(&["solve", spec, "-q", "--out", out_dir.to_str().unwrap()]);
            assert!(out.status.success(), "{spec}: {out:?}");
            let json = out_dir.join(name).join("solution.json");
            let sol = hopper::io::SolutionFile::read(&json).unwrap();
            costs.push((sol.solver.cost.unwrap(), sol.x));
        }
        assert_eq!(costs[0], costs[1], "{name}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn several_flights_chain_their_poses() {
    let text = r#"
format = "hopper-task/1"
name = "hop-then-flip"
[[phase]]
mode = "stance"
knots = 3
[[phase]]
mode = "flight"
knots = 4
apex = 0.2
distance = 0.1
[[phase]]
mode = "stance"
knots = 2
[[phase]]
mode = "flight"
knots = 3
apex = 0.3
rotation = 1.5
[[phase]]
mode = "stance"
knots = 2
"#;
    let def = parse(text, "t.toml").unwrap();
    let task = def.task().unwrap();
    assert_eq!(task.num_knots(), 14);
    let x0 = tasks::standing_state();
    let r = &task.reference;
    // Before any flight: x_init.
    assert_eq!(r[0], x0);
    assert_eq!(r[2], x0);
    // Between the flights: P_1 = x_init with x + 0.1, velocities zero.
    let mut p1 = x0;
    p1[0] += 0.1;
    assert_eq!(r[7], p1);
    assert_eq!(r[8], p1);
    // First flight, k0 = 2, k1 = 7: at k = 3, s = 1/5.
    let s = 0.2;
    assert!((r[3][0] - (x0[0] + 0.1 * s)).abs() < 1e-15);
    assert!((r[3][1] - (x0[1] + 0.2 * 4.0 * s * (1.0 - s))).abs() < 1e-15);
    assert!((r[3][4] - 0.1 / 0.05).abs() < 1e-12);
    // Second flight from P_1, k0 = 8, k1 = 12: at k = 10, s = 1/2 (the apex).
    assert!((r[10][1] - (p1[1] + 0.3)).abs() < 1e-15);
    assert!((r[10][2] - (p1[2] + 0.75)).abs() < 1e-15);
    assert!((r[10][3] - (p1[3] + 0.75)).abs() < 1e-15);
    assert!(r[10][5].abs() < 1e-12);
    assert!((r[10][6] - 1.5 / 0.04).abs() < 1e-12);
    // After the last flight: P_2, and the goal is P_2 on the reduced components.
    let mut p2 = p1;
    p2[2] += 1.5;
    p2[3] += 1.5;
    assert_eq!(r[12], p2);
    assert_eq!(r[13], p2);
    let goal = task.goal.unwrap();
    assert_eq!(goal.state, p2);
    assert_eq!(goal.components, vec![0, 2, 3, 6, 7]);
    assert_eq!(task.modes[3], Mode::Flight);
    assert_eq!(task.modes[7], Mode::Stance);
}

#[test]
fn a_last_flight_without_goal_is_referenced_to_the_knot_after_it() {
    let text = r#"
format = "hopper-task/1"
name = "jump-off"
goal = false
[[phase]]
mode = "stance"
knots = 5
[[phase]]
mode = "flight"
knots = 5
apex = 0.5
"#;
    let task = parse(text, "t.toml").unwrap().task().unwrap();
    assert!(task.goal.is_none());
    // k0 = 4, k1 = N = 10: the last knot (k = 9) is at s = 5/6.
    let s: f64 = 5.0 / 6.0;
    let y0 = tasks::standing_state()[1];
    assert!((task.reference[9][1] - (y0 + 0.5 * 4.0 * s * (1.0 - s))).abs() < 1e-15);
}

/// PROBLEM.md §8's own example writes `x_init` under `[model]` and `goal`, `zero_controls`
/// under `[options]` (that is where TOML puts them); it must read as meant.
#[test]
fn the_example_of_problem_md_reads_as_meant() {
    let text = r#"
format = "hopper-task/1"
name = "double-hop"                 # letters, digits and '-'; names the output folder
description = "Two vertical hops in a row"

[model]                             # §1: m1, m2, l1, l2, I1, I2, g, h; and the actuation
h = 0.01
actuation = "knee"                  # "seed" (default) or "knee" (§6)
scheme = "hermite-simpson"          # "implicit-euler" (default) or "hermite-simpson" (§9)

x_init = [-0.35355339059327373, 0.35355339059327373, 0.7853981633974483, -0.7853981633974483,
          0.0, 0.0, 0.0, 0.0]       # default: §5's x_init

[[phase]]                           # phases in order; the first must be a stance phase
mode = "stance"
knots = 40
[[phase]]
mode = "flight"
knots = 25
apex = 0.2                          # m; a flight phase's motion, each default 0
distance = 0.0                      # m along x
rotation = 0.0                      # rad, added to both link angles
[[phase]]
mode = "stance"
knots = 25
# ... more phases: a second flight, a last stance

[weights]                           # diagonals; default Q = QN = 4·I8, R = I2
Q = [4, 4, 4, 4, 4, 4, 4, 4]
R = [1, 1]
QN = [4, 4, 4, 4, 4, 4, 4, 4]

[options]                           # §6, names as in the solution file; default all off
unilateral = true
friction = 0.8
foot_clearance = true
torque_limit = [50, 50]
# knee_range = [0.0, 3.0]

goal = true                         # default true: a goal at the last knot (the §4 rule)
zero_controls = false               # default false: u = 0 at every step (the dynamics task)
"#;
    let def = parse(text, "problem.toml").unwrap();
    assert_eq!(def.name, "double-hop");
    assert_eq!(def.num_knots(), 90);
    assert_eq!(def.x_init[1], 0.35355339059327373);
    assert!(def.goal && !def.zero_controls);
    assert_eq!(def.options.friction, Some(0.8));
    assert_eq!(def.options.torque_limit, Some([50.0, 50.0]));
    // The same motion as the built-in vertical-hop-physical.
    let builtin = definition("vertical-hop-physical").unwrap();
    assert_eq!(def.phases, builtin.phases);
    assert_eq!(def.options, builtin.options);
}

/// A fresh directory of this test process for the test named `tag` (removed by the test).
fn scratch_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hopper-test-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn hopper(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hopper"))
        .args(args)
        .output()
        .expect("the hopper binary runs")
}

/// Every shipped example solves (exit 0) and its solution file verifies.
#[test]
fn every_example_task_solves_and_verifies() {
    let dir = scratch_dir("examples");
    let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/tasks");
    let mut files: Vec<_> = std::fs::read_dir(&examples)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 4, "{files:?}");
    for file in &files {
        let def = task_file::read(file).unwrap_or_else(|e| panic!("{e}"));
        assert!(!def.description.is_empty(), "{}", file.display());
        let out = hopper(&[
            "solve",
            file.to_str().unwrap(),
            "-q",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}: {out:?}", file.display());
        let json = dir.join(&def.name).join("solution.json");
        let sol = hopper::io::SolutionFile::read(&json).unwrap();
        assert_eq!(sol.description.as_deref(), Some(def.description.as_str()));
        let v = hopper(&["verify", json.to_str().unwrap()]);
        assert!(v.status.success(), "{}: {v:?}", file.display());
    }
    std::fs::remove_dir_all(&dir).ok();
}

const GOOD: &str = r#"format = "hopper-task/1"
name = "t"
[model]
m1 = 1.0
[[phase]]
mode = "stance"
knots = 10
[[phase]]
mode = "flight"
knots = 10
apex = 0.2
[[phase]]
mode = "stance"
knots = 10
[options]
friction = 0.8
torque_limit = [50, 50]
knee_range = [0.5, 2.5]
"#;

/// The error of `GOOD` with `from` replaced by `to`.
fn error_of(from: &str, to: &str) -> TaskFileError {
    assert!(GOOD.contains(from), "{from}");
    let text = GOOD.replacen(from, to, 1);
    match parse(&text, "bad.toml") {
        Ok(def) => panic!("accepted `{to}`: {def:?}"),
        Err(e) => e,
    }
}

#[test]
fn the_good_file_is_good() {
    parse(GOOD, "good.toml").unwrap().task().unwrap();
}

#[test]
fn every_bad_input_is_one_message_with_line_column_field_and_reason() {
    // (replace, with, line, column, field, part of the reason)
    let cases: &[(&str, &str, usize, usize, &str, &str)] = &[
        (
            "m1 = 1.0",
            "m1 = 1.0\nmass = 3",
            5,
            1,
            "model.mass",
            "unknown field",
        ),
        (
            "m1 = 1.0",
            "m1 = \"heavy\"",
            4,
            6,
            "model.m1",
            "expected f64",
        ),
        ("m1 = 1.0", "m1 = nan", 4, 6, "model.m1", "finite"),
        ("m1 = 1.0", "m1 = inf", 4, 6, "model.m1", "finite"),
        ("m1 = 1.0", "m1 = -1.0", 4, 6, "model.m1", "> 0"),
        ("m1 = 1.0", "h = 0.0", 4, 5, "model.h", "> 0"),
        (
            "mode = \"stance\"\nknots = 10\n[[phase]]",
            "mode = \"flight\"\nknots = 10\n[[phase]]",
            5,
            1,
            "phase[0]",
            "first phase must be a stance",
        ),
        (
            "knots = 10\napex",
            "knots = 0\napex",
            10,
            9,
            "phase[1].knots",
            "at least 1 knot",
        ),
        (
            "knots = 10\n[options]",
            "knots = 10\n[[phase]]\nmode = \"flight\"\nknots = 5\n[options]",
            15,
            1,
            "goal",
            "last phase is a flight",
        ),
        (
            "friction = 0.8",
            "friction = 0.0",
            16,
            12,
            "options.friction",
            "> 0",
        ),
        (
            "friction = 0.8",
            "friction = -0.5",
            16,
            12,
            "options.friction",
            "> 0",
        ),
        (
            "torque_limit = [50, 50]",
            "torque_limit = [50, 0]",
            17,
            16,
            "options.torque_limit",
            "> 0",
        ),
        (
            "torque_limit = [50, 50]",
            "torque_limit = [50]",
            17,
            16,
            "options.torque_limit",
            "expected 2 numbers",
        ),
        (
            "knee_range = [0.5, 2.5]",
            "knee_range = [2.5, 0.5]",
            18,
            14,
            "options.knee_range",
            "lo < hi",
        ),
        (
            "m1 = 1.0",
            "m1 = 1.0\nx_init = [0, 0.2, 0, 0, 0, 0, 0, 0]",
            5,
            10,
            "x_init",
            "must be on the ground",
        ),
        (
            "name = \"t\"",
            "name = \"my task\"",
            2,
            8,
            "name",
            "letters, digits",
        ),
        (
            "format = \"hopper-task/1\"",
            "format = \"hopper-task/2\"",
            1,
            10,
            "format",
            "hopper-task/1",
        ),
        (
            "mode = \"stance\"",
            "mode = \"standing\"",
            6,
            8,
            "phase[0].mode",
            "unknown variant",
        ),
        (
            "knots = 10\n[options]",
            "knots = 10\n[[phase]]\nmode = \"stance\"\nknots = 3\n[options]",
            15,
            1,
            "phase[3]",
            "merge",
        ),
        (
            "knots = 10\n[[phase]]\nmode = \"flight\"",
            "knots = 10\napex = 1.0\n[[phase]]\nmode = \"flight\"",
            8,
            8,
            "phase[0].apex",
            "flight phase",
        ),
        (
            "knots = 10\napex",
            "knots = -3\napex",
            10,
            9,
            "phase[1].knots",
            "invalid value",
        ),
    ];
    for &(from, to, line, column, field, reason) in cases {
        let e = error_of(from, to);
        let text = e.to_string();
        assert_eq!(
            (e.line, e.column, e.field.as_str()),
            (line, column, field),
            "`{to}`: {text}"
        );
        assert!(e.reason.contains(reason), "`{to}`: {text}");
        assert!(
            text.starts_with(&format!("bad.toml:{line}:{column}: {field}: ")),
            "{text}"
        );
        assert!(!text.contains('\n'), "one line: {text:?}");
    }
}

#[test]
fn more_knots_than_memory_allows_is_refused_with_the_estimate() {
    let e = error_of("knots = 10\napex", "knots = 1000000000000\napex");
    assert_eq!(e.field, "phase");
    assert!(e.reason.contains("1000000000020 knots need about"), "{e}");
    assert!(e.reason.contains("available"), "{e}");
    // The check itself, with a known budget.
    let def = parse(GOOD, "good.toml").unwrap();
    assert!(def.check_memory(Some(1 << 20)).is_err());
    assert!(def.check_memory(Some(1 << 40)).is_ok());
    assert!(def.check_memory(None).is_ok());
}

#[test]
fn a_bad_file_exits_with_status_2_and_one_line() {
    let dir = scratch_dir("badtask");
    let file = dir.join("bad.toml");
    std::fs::write(&file, GOOD.replacen("friction = 0.8", "friction = -1", 1)).unwrap();
    for cmd in [
        &["solve"][..],
        &["simulate"],
        &["task", "check"],
        &["task", "show"],
    ] {
        let mut args = cmd.to_vec();
        args.push(file.to_str().unwrap());
        let out = hopper(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("bad.toml:16:12: options.friction:"), "{err}");
    }
    let out = hopper(&["solve", dir.join("missing.toml").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read the task file"));
    std::fs::remove_dir_all(&dir).ok();
}

/// A well-formed task that no leg can do (a back flip with |τ| ≤ 1 N·m) is not an input
/// error: it is solved, ends `infeasible` with exit status 1, and its last iterate is
/// written with that status.
#[test]
fn an_impossible_task_is_solved_to_an_honest_infeasible() {
    let dir = scratch_dir("impossible");
    let mut def = definition("back-flip").unwrap();
    def.name = "weak-back-flip".into();
    def.options.torque_limit = Some([1.0, 1.0]);
    let file = dir.join("weak.toml");
    std::fs::write(&file, to_toml(&def)).unwrap();
    let out = hopper(&[
        "solve",
        file.to_str().unwrap(),
        "-q",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let sol = hopper::io::SolutionFile::read(&dir.join("weak-back-flip/solution.json")).unwrap();
    assert_eq!(sol.solver.status, hopper::io::RecordStatus::Infeasible);
    assert!(sol.u.iter().flatten().all(|u| u.abs() <= 1.0 + 1e-9));
    std::fs::remove_dir_all(&dir).ok();
}

/// `simulate` and `report --tasks` take task files as `solve` does.
#[test]
fn simulate_and_report_take_task_files() {
    let dir = scratch_dir("filejobs");
    let mut def = definition("dynamics").unwrap();
    def.name = "short-pendulum".into();
    def.description = "the pure-dynamics check, 20 knots".into();
    def.phases[0].knots = 20;
    let file = dir.join("short.toml");
    std::fs::write(&file, to_toml(&def)).unwrap();
    let out = hopper(&[
        "simulate",
        file.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{out:?}");
    let sim = hopper::io::SolutionFile::read(&dir.join("short-pendulum/simulation.json")).unwrap();
    assert_eq!(sim.x.len(), 20);
    let report = dir.join("report");
    let out = hopper(&[
        "report",
        "--tasks",
        &format!("{},vertical-hop", file.display()),
        "--out",
        report.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{out:?}");
    let index = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(index.contains("short-pendulum"));
    assert!(index.contains("the pure-dynamics check, 20 knots"));
    assert!(report.join("short-pendulum/solution.json").exists());
    assert!(!report.join("back-flip").exists());
    std::fs::remove_dir_all(&dir).ok();
}
