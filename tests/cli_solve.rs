//! `hopper solve` and `hopper verify` end to end.

use std::process::Command;

use hopper::io::SolutionFile;
use hopper::ocp::tasks::BUILTIN_TASKS;

fn hopper(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hopper"))
        .args(args)
        .output()
        .expect("the hopper binary runs")
}

#[test]
fn solve_all_writes_verified_solution_files() {
    let dir = std::env::temp_dir().join(format!("hopper-test-solve-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = hopper(&["solve", "all", "--out", dir.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // the IPOPT-style iteration table
    assert!(stdout.contains(
        "iter    objective    inf_pr   inf_du lg(mu)  ||d||  lg(rg) alpha_du alpha_pr  ls"
    ));
    for name in BUILTIN_TASKS {
        let json = dir.join(name).join("solution.json");
        let file = SolutionFile::read(&json).unwrap();
        assert_eq!(file.solver.name, "native-ipm");
        assert_eq!(file.solver.status, "converged");
        assert!(file.solver.max_constraint_violation.unwrap() <= 1e-8);
        assert!(file.solver.dual_infeasibility.unwrap() <= 1e-6);
        assert!(file.solver.solve_seconds.unwrap() > 0.0);
        let csv = std::fs::read_to_string(dir.join(name).join("trajectory.csv")).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), file.num_knots() + 1, "{name}");
        assert!(lines[0].starts_with("t,mode,x,y,theta1,theta2"));
        assert_eq!(lines[1].split(',').count(), 14);
        let v = hopper(&["verify", json.to_str().unwrap()]);
        let vout = String::from_utf8_lossy(&v.stdout);
        assert!(v.status.success(), "{name}: {vout}");
        assert!(vout.contains("verified"));
    }
    // a tampered file fails verification with exit status 1
    let json = dir.join("vertical-hop/solution.json");
    let mut file = SolutionFile::read(&json).unwrap();
    file.x[40][1] += 1e-3;
    let bad = dir.join("tampered.json");
    file.write(&bad).unwrap();
    let v = hopper(&["verify", bad.to_str().unwrap()]);
    assert_eq!(v.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&v.stdout).contains("FAIL"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn solve_rejects_what_it_cannot_do() {
    let out = hopper(&["solve", "moon-landing"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown task `moon-landing`"));
    let out = hopper(&["solve", "vertical-hop", "--tol=-1"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("tol"));
    #[cfg(not(feature = "ipopt"))]
    {
        let out = hopper(&["solve", "vertical-hop", "--solver", "ipopt"]);
        assert!(String::from_utf8_lossy(&out.stderr).contains("--features ipopt"));
    }
    let out = hopper(&[
        "solve",
        "vertical-hop",
        "--no-monotone-restart",
        "--mu-strategy",
        "monotone",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("adaptive barrier update"));
    let out = hopper(&[
        "solve",
        "vertical-hop",
        "--max-iter",
        "2",
        "-q",
        "--out",
        std::env::temp_dir()
            .join("hopper-maxiter")
            .to_str()
            .unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "an unconverged solve exits 1");
    assert!(String::from_utf8_lossy(&out.stdout).contains("max_iterations"));
}

/// The physical leg of PROBLEM.md §6 from the command line: the back flip with knee
/// actuation, unilateral contact, μ = 0.8, foot clearance and |τ| ≤ 50 N·m converges to
/// IPOPT's optimum (25359.4797, measured with IPOPT 3.11) and verifies; the file records
/// every option and the diagnostics, and they show the constraints hold.
#[test]
fn physical_back_flip_converges_and_records_options_and_diagnostics() {
    let dir = std::env::temp_dir().join(format!("hopper-test-physical-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = hopper(&[
        "solve",
        "back-flip",
        "--actuation",
        "knee",
        "--unilateral",
        "--friction",
        "0.8",
        "--foot-clearance",
        "--torque-limit",
        "50",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(stdout.contains("lowest in flight"), "{stdout}");
    assert!(stdout.contains("max |τa|"), "{stdout}");
    let json = dir.join("back-flip/solution.json");
    let text = std::fs::read_to_string(&json).unwrap();
    let raw: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(raw["params"]["actuation"], "knee");
    let o = &raw["options"];
    assert_eq!(o["unilateral"], true);
    assert_eq!(o["friction"], 0.8);
    assert_eq!(o["foot_clearance"], true);
    assert_eq!(o["torque_limit"], serde_json::json!([50.0, 50.0]));
    assert_eq!(o["knee_range"], serde_json::Value::Null);
    let file = SolutionFile::read(&json).unwrap();
    let cost = file.solver.cost.unwrap();
    assert!((cost - 25359.4797).abs() < 1e-3, "cost {cost}");
    let d = file.diagnostics.as_ref().expect("diagnostics");
    assert!(d.min_flight_foot_height.unwrap() >= -1e-9);
    assert!(d.min_stance_lambda_y.unwrap() >= -1e-9);
    assert!(d.max_friction_ratio.unwrap() <= 0.8 + 1e-9);
    assert!(d.max_abs_torque.iter().all(|t| *t <= 50.0 + 1e-9));
    assert_eq!(d.flights.len(), 1);
    assert_eq!(d.flights[0].take_off_knot, 29);
    assert_eq!(d.flights[0].landing_knot, Some(80));
    let v = hopper(&["verify", json.to_str().unwrap()]);
    let vout = String::from_utf8_lossy(&v.stdout);
    assert!(v.status.success(), "{vout}");
    for check in ["unilateral", "friction", "torque_limit", "ankle_in_flight"] {
        assert!(vout.contains(check), "{vout}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Out-of-domain physical options: exit status 2 and one message naming the flag.
#[test]
fn bad_physical_options_are_refused() {
    for (args, flag) in [
        (&["--friction", "0"][..], "--friction"),
        (&["--friction", "nan"][..], "--friction"),
        (&["--torque-limit", "-5"][..], "--torque-limit"),
        (&["--torque-limit", "10,x"][..], "--torque-limit"),
        (&["--knee-range", "2,1"][..], "--knee-range"),
        (&["--knee-range", "1"][..], "--knee-range"),
        (&["--actuation", "ankle"][..], "--actuation"),
    ] {
        let mut all = vec!["solve", "vertical-hop"];
        all.extend_from_slice(args);
        let out = hopper(&all);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(flag), "{args:?}: {stderr}");
    }
}

/// Printing into a closed pipe (`hopper solve all | head -1`) ends the program quietly, as
/// other command-line tools do, never with a panic.
#[test]
fn a_closed_output_pipe_is_not_a_panic() {
    let dir = std::env::temp_dir().join(format!("hopper-test-pipe-{}", std::process::id()));
    let mut child = Command::new(env!("CARGO_BIN_EXE_hopper"))
        .args(["solve", "vertical-hop", "--out", dir.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the hopper binary runs");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("waits");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.status.success());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A missing file is one message, naming the file, with its cause once.
#[test]
fn a_missing_file_is_one_clear_message() {
    let out = hopper(&["verify", "/nonexistent/solution.json"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("cannot read /nonexistent/solution.json"),
        "{stderr}"
    );
    assert_eq!(stderr.matches("os error 2").count(), 1, "{stderr}");
}

/// `--stretch F`: the same hop with every phase F times as long and h / F, written as
/// TASK-xF; refused for the pure-dynamics task and for F = 0.
#[test]
fn stretch_solves_the_same_motion_on_a_finer_grid() {
    let dir = std::env::temp_dir().join(format!("hopper-test-stretch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = hopper(&[
        "solve",
        "vertical-hop",
        "--stretch",
        "4",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let file = SolutionFile::read(&dir.join("vertical-hop-x4/solution.json")).unwrap();
    assert_eq!(file.num_knots(), 300);
    assert!((file.params.h - 0.0025).abs() < 1e-15);
    assert_eq!(file.solver.status, "converged");
    for args in [
        &["solve", "dynamics", "--stretch", "2"][..],
        &["solve", "vertical-hop", "--stretch", "0"][..],
    ] {
        let out = hopper(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("stretch"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--linear-solver` picks the native solver's KKT factorization: every choice solves the
/// vertical hop to the same optimum, and it is refused with `--solver ipopt`.
#[test]
fn linear_solver_choices_reach_the_same_optimum() {
    let dir = std::env::temp_dir().join(format!("hopper-test-linear-{}", std::process::id()));
    let costs: Vec<f64> = ["sparse-ldl", "pivoting-fallback", "block-ldl", "lu-solve"]
        .into_iter()
        .map(|choice| vertical_hop_cost(&dir, &["--linear-solver", choice]))
        .collect();
    for c in &costs {
        assert!((c - costs[0]).abs() <= 1e-8 * costs[0], "{costs:?}");
    }
    let out = hopper(&[
        "solve",
        "vertical-hop",
        "--solver",
        "ipopt",
        "--linear-solver",
        "block-ldl",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("--linear-solver is the native solver's")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--mu-strategy` chooses the barrier update of the native solver too (IPOPT's adaptive
/// update by default): the vertical hop reaches the same optimum with either.
#[test]
fn adaptive_barrier_update_from_the_cli() {
    let dir = std::env::temp_dir().join(format!("hopper-test-mu-{}", std::process::id()));
    let costs: Vec<f64> = ["monotone", "adaptive"]
        .into_iter()
        .map(|strategy| vertical_hop_cost(&dir, &["--mu-strategy", strategy]))
        .collect();
    assert!((costs[1] - costs[0]).abs() <= 1e-8 * costs[0], "{costs:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Solves the vertical hop with `options` into a directory of `dir` named after them,
/// checks that it converged and returns its cost.
fn vertical_hop_cost(dir: &std::path::Path, options: &[&str]) -> f64 {
    let out_dir = dir.join(options.join("_"));
    let mut args = vec![
        "solve",
        "vertical-hop",
        "-q",
        "--out",
        out_dir.to_str().unwrap(),
    ];
    args.extend_from_slice(options);
    let out = hopper(&args);
    assert!(
        out.status.success(),
        "{options:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file = SolutionFile::read(&out_dir.join("vertical-hop").join("solution.json")).unwrap();
    assert_eq!(file.solver.status, "converged", "{options:?}");
    file.solver.cost.unwrap()
}
