//! `hopper simulate` end to end: the files it writes and the errors it gives.

#![allow(clippy::needless_range_loop)]

use std::path::Path;
use std::process::Command;

use hopper::io::{SolutionFile, task_of, trajectory_of};
use hopper::model::{Mode, kinematics};
use hopper::ocp::residuals;

fn hopper(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hopper"))
        .args(args)
        .output()
        .expect("the hopper binary runs")
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hopper-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn simulate_dynamics_writes_a_valid_solution_file() {
    let dir = temp_dir("sim");
    let out = hopper(&["simulate", "dynamics", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("knots           70"), "{stdout}");
    let path = dir.join("dynamics/simulation.json");
    let file = SolutionFile::read(&path).unwrap();
    // the §7 shape, read as plain JSON as any other tool would
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for key in [
        "format",
        "task",
        "params",
        "modes",
        "x",
        "u",
        "lambda",
        "reference",
        "x_init",
        "x_goal",
        "weights",
        "solver",
    ] {
        assert!(json.get(key).is_some(), "missing {key}");
    }
    assert_eq!(json["x"].as_array().unwrap().len(), 70);
    assert_eq!(json["u"].as_array().unwrap().len(), 69);
    assert_eq!(json["lambda"].as_array().unwrap().len(), 69);
    assert!(json["x_goal"].is_null());
    assert_eq!(json["solver"]["name"], "simulator");
    assert_eq!(json["solver"]["status"], "simulated");
    assert_eq!(json["params"]["I1"], 1.0 / 12.0);
    assert_eq!(json["params"]["actuation"], "seed");
    assert_eq!(json["weights"]["QN"].as_array().unwrap().len(), 8);
    assert!(file.modes.iter().all(|m| *m == Mode::Stance));

    let task = task_of(&file).unwrap();
    let traj = trajectory_of(&file);
    let res = residuals::evaluate(&task, &traj);
    assert!(res.dynamics <= 1e-10, "{res:?}");
    assert!(
        res.contact <= 1e-10 && res.initial == 0.0 && res.controls == 0.0,
        "{res:?}"
    );
    for x in &traj.x {
        let foot = kinematics::foot(&task.params, &x.fixed_rows::<4>(0).into());
        assert!(foot.norm() <= 1e-10, "foot at {foot}");
    }

    // replaying its own controls reproduces it
    let replay_dir = dir.join("replay");
    let out = hopper(&[
        "simulate",
        "--controls",
        path.to_str().unwrap(),
        "--out",
        replay_dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let again = SolutionFile::read(&replay_dir.join("dynamics/simulation.json")).unwrap();
    assert_eq!(again.x, file.x);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_reports_bad_input_clearly() {
    let out = hopper(&["simulate", "no-such-task"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown task `no-such-task`"));

    let dir = temp_dir("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\"format\": \"hopper-solution/1\"}").unwrap();
    let out = hopper(&["simulate", "--controls", bad.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("cannot parse"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let missing = Path::new("/nonexistent/solution.json");
    let out = hopper(&["simulate", "--controls", missing.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read"));
    let _ = std::fs::remove_dir_all(&dir);
}
