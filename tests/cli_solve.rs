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
