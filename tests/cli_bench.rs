//! `hopper bench` end to end, kept small (`--repeat 1`, the 75-knot stretched hop): the
//! JSON shape, the tables and the argument errors. Nothing here asserts a time.

use std::process::{Command, Output};

use hopper::ocp::HopperNlp;
use hopper::ocp::tasks::{builtin, stretched_vertical_hop};
use hopper::solver::Nlp;
use serde_json::Value;

fn hopper(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hopper"))
        .args(args)
        .output()
        .expect("the hopper binary runs")
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The solvers of this build, by their names in the report.
fn solver_names() -> Vec<&'static str> {
    if cfg!(feature = "ipopt") {
        vec!["native-ipm", "ipopt"]
    } else {
        vec!["native-ipm"]
    }
}

fn small_json() -> Value {
    let out = hopper(&[
        "bench",
        "--tasks",
        "dynamics,vertical-hop",
        "--repeat",
        "2",
        "--scaling-factors",
        "1",
        "--scaling-repeat",
        "1",
        "--json",
        "--quiet",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).is_empty(),
        "--quiet prints nothing: {}",
        stderr(&out)
    );
    serde_json::from_str(&stdout(&out)).expect("stdout is one JSON document")
}

fn number(value: &Value, key: &str) -> f64 {
    value[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is a number in {value}"))
}

fn count(value: &Value, key: &str) -> usize {
    let n = value[key]
        .as_u64()
        .unwrap_or_else(|| panic!("`{key}` is a count in {value}"));
    usize::try_from(n).expect("fits usize")
}

/// The fields every solver entry has, with their consistency.
fn check_timing(timing: &Value, runs: usize) {
    assert_eq!(timing["status"], "converged", "{timing}");
    assert_eq!(timing["repeatable"], true, "{timing}");
    assert_eq!(count(timing, "runs"), runs);
    let iterations = count(timing, "iterations");
    assert!(iterations > 0, "{timing}");
    let (min, median, max) = (
        number(timing, "min_seconds"),
        number(timing, "median_seconds"),
        number(timing, "max_seconds"),
    );
    assert!(0.0 < min && min <= median && median <= max, "{timing}");
    let per_iteration = number(timing, "seconds_per_iteration");
    approx::assert_relative_eq!(
        per_iteration,
        median / iterations as f64,
        max_relative = 1e-12
    );
    assert!(number(timing, "cost").is_finite());
}

fn check_ratio(entry: &Value, solvers: &[Value]) {
    let ratio = &entry["native_over_ipopt"];
    if solvers.len() < 2 {
        assert!(ratio.is_null(), "{entry}");
        return;
    }
    let (native, ipopt) = (&solvers[0], &solvers[1]);
    approx::assert_relative_eq!(
        number(ratio, "time"),
        number(native, "median_seconds") / number(ipopt, "median_seconds"),
        max_relative = 1e-12
    );
    approx::assert_relative_eq!(
        number(ratio, "time_per_iteration"),
        number(native, "seconds_per_iteration") / number(ipopt, "seconds_per_iteration"),
        max_relative = 1e-12
    );
}

#[test]
fn json_report_has_the_documented_shape() {
    let json = small_json();
    assert_eq!(json["format"], "hopper-bench/1");
    assert!(json["debug_build"].is_boolean());
    assert!(count(&json, "available_parallelism") >= 1);
    assert_eq!(count(&json, "repeat"), 2);
    assert!(json["max_iter"].is_null());
    assert_eq!(json["linear_solver"], "auto");
    let names: Vec<&str> = json["solvers"]
        .as_array()
        .expect("solvers is a list")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert_eq!(names, solver_names());

    let tasks = json["tasks"].as_array().expect("tasks is a list");
    assert_eq!(tasks.len(), 2);
    for (entry, name) in tasks.iter().zip(["dynamics", "vertical-hop"]) {
        assert_eq!(entry["task"], name);
        let task = builtin(name).expect("built-in");
        assert_eq!(count(entry, "knots"), task.num_knots());
        assert_eq!(entry["actuation"], "seed");
        assert_eq!(entry["options"]["foot_clearance"], false);
        assert_eq!(entry["options"]["unilateral"], false);
        assert_eq!(entry["options"]["friction"], Value::Null);
        let solvers = entry["solvers"].as_array().expect("solvers is a list");
        let order: Vec<&str> = solvers
            .iter()
            .filter_map(|s| s["solver"].as_str())
            .collect();
        assert_eq!(order, solver_names());
        for timing in solvers {
            check_timing(timing, 2);
        }
        check_ratio(entry, solvers);
    }

    let scaling = &json["scaling"];
    assert_eq!(scaling["base_task"], "vertical-hop");
    assert_eq!(count(scaling, "repeat"), 1);
    let rows = scaling["rows"].as_array().expect("rows is a list");
    assert_eq!(rows.len(), 1);
    let row = &rows[0];
    let task = stretched_vertical_hop(1).expect("factor 1 exists");
    let nlp = HopperNlp::new(task.clone()).expect("valid task");
    assert_eq!(count(row, "factor"), 1);
    assert_eq!(count(row, "knots"), 75);
    assert_eq!(number(row, "h"), task.params.h);
    assert_eq!(count(row, "variables"), nlp.num_variables());
    assert_eq!(count(row, "constraints"), nlp.num_constraints());
    // Every solve holds at least the NLP's Jacobian pattern (two usize per entry) on the
    // Rust heap: the binary's counting allocator must have seen it.
    let pattern_bytes = 2 * std::mem::size_of::<usize>() * nlp.jacobian_structure().len();
    let solvers = row["solvers"].as_array().expect("solvers is a list");
    assert_eq!(solvers.len(), solver_names().len());
    for run in solvers {
        check_timing(run, 1);
        let heap = count(run, "peak_heap_bytes");
        assert!(heap >= pattern_bytes, "{heap} < {pattern_bytes}: {run}");
        let rss = &run["peak_rss_delta_bytes"];
        if cfg!(target_os = "linux") {
            assert!(rss.is_u64(), "{run}");
        } else {
            assert!(rss.is_null() || rss.is_u64(), "{run}");
        }
    }
    check_ratio(row, solvers);
}

#[test]
fn json_report_reads_back_into_the_library_type() {
    let json = small_json();
    let report: hopper::app::bench::BenchReport =
        serde_json::from_value(json.clone()).expect("the report's own type reads it");
    assert_eq!(report.tasks.len(), 2);
    assert_eq!(serde_json::to_value(&report).expect("serializes"), json);
}

#[test]
fn tables_show_every_task_solver_and_size() {
    let out = hopper(&[
        "bench",
        "--tasks",
        "forward-hop",
        "--repeat",
        "1",
        "--scaling-factors",
        "1",
        "--scaling-repeat",
        "1",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("Solve time: median of 1 solves"), "{text}");
    assert!(text.contains("median ms"), "{text}");
    assert!(text.contains("ms/iter"), "{text}");
    let task_rows: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("forward-hop"))
        .collect();
    assert_eq!(task_rows.len(), 1, "{text}");
    assert!(task_rows[0].contains("native-ipm") && task_rows[0].contains("converged"));
    for name in solver_names() {
        assert!(
            text.lines().filter(|l| l.contains(name)).count() >= 2,
            "{name} in both tables: {text}"
        );
    }
    assert_eq!(
        text.lines().filter(|l| l.contains("native/ipopt")).count(),
        if cfg!(feature = "ipopt") { 2 } else { 0 },
        "{text}"
    );
    assert!(text.contains("Scaling: vertical-hop stretched"), "{text}");
    assert!(
        text.contains("peak heap MiB") && text.contains("peak RSS Δ MiB"),
        "{text}"
    );
    let size_row = text
        .lines()
        .find(|l| l.trim_start().starts_with("75 "))
        .unwrap_or_else(|| panic!("a row for 75 knots: {text}"));
    assert!(size_row.contains("896"), "{size_row}");
    // progress goes to stderr, one line per measurement
    let progress = stderr(&out);
    assert_eq!(
        progress
            .lines()
            .filter(|l| l.starts_with("bench: "))
            .count(),
        2 * solver_names().len(),
        "{progress}"
    );
}

#[test]
fn no_scaling_skips_the_scaling_table() {
    let out = hopper(&[
        "bench",
        "--tasks",
        "dynamics",
        "--repeat",
        "1",
        "--no-scaling",
        "--solvers",
        "native",
        "-q",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("dynamics"), "{text}");
    assert!(!text.contains("Scaling"), "{text}");
    assert!(!text.contains("ipopt"), "{text}");

    let out = hopper(&[
        "bench",
        "--tasks",
        "dynamics",
        "--repeat",
        "1",
        "--no-scaling",
        "--json",
        "-q",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let json: Value = serde_json::from_str(&stdout(&out)).expect("JSON");
    assert!(json["scaling"].is_null(), "{json}");
}

#[test]
fn an_iteration_limit_shows_as_the_status_and_the_exit_code() {
    let out = hopper(&[
        "bench",
        "--tasks",
        "vertical-hop",
        "--repeat",
        "1",
        "--no-scaling",
        "--max-iter",
        "2",
        "--json",
        "-q",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("not converged"), "{}", stderr(&out));
    let json: Value = serde_json::from_str(&stdout(&out)).expect("JSON");
    assert_eq!(count(&json, "max_iter"), 2);
    for timing in json["tasks"][0]["solvers"].as_array().expect("solvers") {
        assert_eq!(timing["status"], "max_iterations", "{timing}");
        assert!(count(timing, "iterations") <= 2, "{timing}");
    }
}

#[test]
fn invalid_arguments_are_errors_that_name_them() {
    let cases: [(&[&str], &str); 4] = [
        (&["--repeat", "0"], "repeat"),
        (&["--scaling-factors", "0"], "scaling.factors"),
        (&["--tasks", "moon-walk"], "moon-walk"),
        (&["--tasks", "none", "--no-scaling"], "nothing to measure"),
    ];
    for (args, expected) in cases {
        let out = hopper(&[&["bench"], args].concat());
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(
            stderr(&out).contains(expected),
            "{args:?}: {}",
            stderr(&out)
        );
    }
    let out = hopper(&[
        "bench",
        "--solvers",
        "ipopt",
        "--tasks",
        "dynamics",
        "--repeat",
        "1",
        "--no-scaling",
        "-q",
    ]);
    if cfg!(feature = "ipopt") {
        assert!(out.status.success(), "{}", stderr(&out));
        assert!(!stdout(&out).contains("native-ipm"), "{}", stdout(&out));
    } else {
        assert_eq!(out.status.code(), Some(2));
        assert!(
            stderr(&out).contains("--features ipopt"),
            "{}",
            stderr(&out)
        );
    }
}
