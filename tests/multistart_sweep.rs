//! Multi-start (`hopper solve --starts`) and parameter sweeps (`hopper sweep`).

use std::process::Command;

use hopper::app::multistart::{MultiStartOptions, perturbed_guess, solve_multistart};
use hopper::app::pipeline::{Backend, InitialGuess, default_native_options};
use hopper::app::sweep::{self, Target, coordinates, neighbour, parse_axis};
use hopper::ocp::tasks::{builtin, definition};
use hopper::solver::SolveStatus;

fn hopper(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hopper"))
        .args(args)
        .output()
        .expect("the hopper binary runs")
}

#[test]
fn perturbed_guesses_are_deterministic_and_start_0_is_the_reference() {
    let task = builtin("back-flip").unwrap();
    let o = MultiStartOptions {
        starts: 4,
        seed: 7,
        sigma: 0.05,
    };
    assert_eq!(
        perturbed_guess(&task, &o, 0),
        InitialGuess::reference(&task)
    );
    let a = perturbed_guess(&task, &o, 3);
    assert_eq!(a, perturbed_guess(&task, &o, 3));
    assert_ne!(a, perturbed_guess(&task, &o, 2));
    assert_ne!(
        a,
        perturbed_guess(&task, &MultiStartOptions { seed: 8, ..o }, 3)
    );
    // x_0 stays x_init; the noise has the size asked for.
    assert_eq!(a.x[0], task.x_init);
    let r = &task.reference;
    let rel: Vec<f64> = (1..r.len())
        .flat_map(|k| (0..8).map(move |i| (k, i)))
        .map(|(k, i)| (a.x[k][i] - r[k][i]) / (1.0 + r[k][i].abs()))
        .collect();
    let rms = (rel.iter().map(|v| v * v).sum::<f64>() / rel.len() as f64).sqrt();
    assert!((rms - 0.05).abs() < 0.005, "rms {rms}");
    assert!(a.lambda.iter().all(|l| l.iter().all(|v| *v == 0.0)));
    assert!(a.u.iter().any(|u| u.iter().any(|v| *v != 0.0)));
}

/// The front flip has several local minima; 16 starts find the lowest the reference guess
/// reaches (27,751.14), keep it, and count the others, the same on every run.
#[test]
fn front_flip_multistart_keeps_the_lowest_minimum_and_counts_the_others() {
    let task = builtin("front-flip").unwrap();
    let backend = Backend::native(default_native_options());
    let o = MultiStartOptions {
        starts: 16,
        seed: 0,
        sigma: 0.05,
    };
    let ms = solve_multistart(&task, &backend, &o, &|_| {}).unwrap();
    assert_eq!(ms.starts.len(), 16);
    assert!(ms.converged() >= 12, "{:?}", ms.starts);
    let best = ms.best.file.solver.cost.unwrap();
    assert!((best - 27_751.142_371).abs() < 1e-3, "{best}");
    assert_eq!(ms.best.result.status, SolveStatus::Converged);
    assert!(ms.minima.len() >= 2, "{:?}", ms.minima);
    assert!(ms.minima.windows(2).all(|w| w[0].cost < w[1].cost));
    assert_eq!(
        ms.minima.iter().map(|m| m.count).sum::<usize>(),
        ms.converged()
    );
    for s in &ms.starts {
        let m = s.minimum.map(|i| &ms.minima[i]);
        assert_eq!(m.is_some(), s.solve.converged());
        if let Some(m) = m {
            assert!((s.solve.cost - m.cost).abs() <= 1e-6 * m.cost);
        }
    }
    // Deterministic: the same seed gives the same starts, whatever the threads did.
    let again = solve_multistart(&task, &backend, &o, &|_| {}).unwrap();
    let key = |v: &[hopper::app::multistart::StartRecord]| -> Vec<(SolveStatus, usize, u64)> {
        v.iter()
            .map(|s| (s.solve.status, s.solve.iterations, s.solve.cost.to_bits()))
            .collect()
    };
    assert_eq!(key(&ms.starts), key(&again.starts));
}

#[test]
fn solve_starts_writes_the_kept_solution_and_the_table() {
    let dir = std::env::temp_dir().join(format!("hopper-test-starts-{}", std::process::id()));
    let out = hopper(&[
        "solve",
        "vertical-hop",
        "--starts",
        "4",
        "--seed",
        "3",
        "-q",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("starts converged"), "{text}");
    assert!(text.contains("distinct local minima"), "{text}");
    let table: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("vertical-hop/multistart.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(table["starts"].as_array().unwrap().len(), 4);
    assert_eq!(table["seed"], 3);
    let v = hopper(&[
        "verify",
        dir.join("vertical-hop/solution.json").to_str().unwrap(),
    ]);
    assert!(v.status.success(), "{v:?}");
    std::fs::remove_dir_all(&dir).ok();
    for bad in [
        &["--starts", "0"][..],
        &["--sigma", "-1"],
        &["--sigma", "nan"],
    ] {
        let mut args = vec!["solve", "vertical-hop"];
        args.extend_from_slice(bad);
        assert_eq!(hopper(&args).status.code(), Some(2), "{bad:?}");
    }
}

#[test]
fn sweep_axes_parse_and_refuse() {
    let a = parse_axis("apex=0.05:0.25:5").unwrap();
    assert_eq!(a.values, vec![0.05, 0.1, 0.15, 0.2, 0.25]);
    assert_eq!(
        a.target,
        Target::Flight {
            phase: None,
            field: "apex"
        }
    );
    let f = parse_axis("friction=0.3,0.5,0.8").unwrap();
    assert_eq!((f.target, f.values.len()), (Target::Friction, 3));
    assert_eq!(
        parse_axis("model.m2=2").unwrap().target,
        Target::Model("m2")
    );
    assert_eq!(
        parse_axis("phase[1].rotation=1,2").unwrap().target,
        Target::Flight {
            phase: Some(1),
            field: "rotation"
        }
    );
    for bad in [
        "apex",
        "wings=1,2",
        "apex=1:2",
        "apex=1:2:1",
        "apex=a,b",
        "apex=1:2:x",
        "apex=inf,1",
        "phase[x].apex=1",
    ] {
        assert!(parse_axis(bad).is_err(), "{bad}");
    }
    // A point whose task is invalid is refused before anything is solved.
    let def = definition("vertical-hop").unwrap();
    let e = sweep::grid(&def, &[parse_axis("friction=0.5,-1").unwrap()]).unwrap_err();
    assert!(e.to_string().contains("friction=-1"), "{e}");
    let e = sweep::grid(&def, &[parse_axis("phase[0].apex=0.1").unwrap()]).unwrap_err();
    assert!(e.to_string().contains("no flight phase 0"), "{e}");
}

#[test]
fn sweep_neighbours_are_one_step_back_along_the_last_moved_axis() {
    let axes = [
        parse_axis("apex=0.1,0.2,0.3").unwrap(),
        parse_axis("friction=0.5,0.8").unwrap(),
    ];
    assert_eq!(coordinates(&axes, 0), vec![0, 0]);
    assert_eq!(coordinates(&axes, 5), vec![2, 1]);
    assert_eq!(neighbour(&axes, 0), None);
    assert_eq!(neighbour(&axes, 1), Some(0)); // (0,1) <- (0,0)
    assert_eq!(neighbour(&axes, 2), Some(0)); // (1,0) <- (0,0)
    assert_eq!(neighbour(&axes, 5), Some(4)); // (2,1) <- (2,0)
}

#[test]
fn a_two_parameter_sweep_writes_its_table_figure_and_points() {
    let dir = std::env::temp_dir().join(format!("hopper-test-sweep-{}", std::process::id()));
    let out = hopper(&[
        "sweep",
        "vertical-hop",
        "--set",
        "apex=0.15:0.25:3",
        "--set",
        "m2=1,1.5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("6/6 points converged"), "{text}");
    // Not a terminal: plain progress lines.
    assert_eq!(
        text.lines().filter(|l| l.starts_with('[')).count(),
        6,
        "{text}"
    );
    let sweep_dir = dir.join("vertical-hop-sweep");
    let csv = std::fs::read_to_string(sweep_dir.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 7, "{csv}");
    assert!(lines[0].starts_with("point,apex,m2,status,iterations,cost"));
    assert!(
        lines[1].starts_with("0,0.15,1.0,converged,"),
        "{}",
        lines[1]
    );
    assert!(
        lines[6].starts_with("5,0.25,1.5,converged,"),
        "{}",
        lines[6]
    );
    let jsonl = std::fs::read_to_string(sweep_dir.join("sweep.jsonl")).unwrap();
    assert_eq!(jsonl.lines().count(), 6);
    for line in jsonl.lines() {
        let row: serde_json::Value = serde_json::from_str(line).unwrap();
        let sol = sweep_dir.join(row["solution"].as_str().unwrap());
        let v = hopper(&["verify", sol.to_str().unwrap()]);
        assert!(v.status.success(), "{line}: {v:?}");
        if row["point"] != 0 {
            assert_eq!(row["start"], "neighbour", "{line}");
        }
    }
    for f in ["sweep.svg", "sweep.png"] {
        assert!(
            std::fs::metadata(sweep_dir.join(f)).unwrap().len() > 1000,
            "{f}"
        );
    }
    // Each point is the task with its values: the heavier upper link costs more.
    let cost = |l: &str| -> f64 { l.split(',').nth(5).unwrap().parse().unwrap() };
    assert!(cost(lines[2]) > cost(lines[1]));
    std::fs::remove_dir_all(&dir).ok();
    for bad in [
        &["sweep", "vertical-hop", "--set", "wings=1,2"][..],
        &[
            "sweep",
            "vertical-hop",
            "--set",
            "apex=1,2",
            "--set",
            "apex=3",
        ],
        &["sweep", "vertical-hop", "--set", "friction=-1,1"],
        &["sweep", "vertical-hop"],
    ] {
        let out = hopper(bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}: {out:?}");
    }
}
