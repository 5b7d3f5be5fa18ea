//! The tables of `hopper::bench` from a report built by hand: what each cell shows.

use hopper::app::bench::{
    BENCH_FORMAT, BenchReport, Ratio, ScalingReport, ScalingRow, ScalingRun, SolverTiming,
    TaskBench, scaling_table, task_table,
};
use hopper::ocp::TaskOptions;

fn timing(solver: &str, iterations: usize, median_seconds: f64) -> SolverTiming {
    SolverTiming {
        solver: solver.to_string(),
        status: "converged".to_string(),
        iterations,
        cost: 5537.699388,
        repeatable: true,
        runs: 3,
        median_seconds,
        min_seconds: median_seconds * 0.9,
        max_seconds: median_seconds * 1.2,
        seconds_per_iteration: (iterations > 0).then(|| median_seconds / iterations as f64),
        steady_seconds_per_iteration: (iterations > 1)
            .then(|| 0.8 * median_seconds / iterations as f64),
        factorizations: Some(iterations + 2),
        resolve_median_seconds: (solver == "native-ipm").then_some(0.75 * median_seconds),
    }
}

fn report() -> BenchReport {
    let native = timing("native-ipm", 8, 0.008);
    let ipopt = timing("ipopt", 4, 0.032);
    let ratio = Ratio::of(&native, &ipopt);
    let mut unrepeatable = timing("native-ipm", 44, 0.044);
    unrepeatable.repeatable = false;
    unrepeatable.status = "max_iterations".to_string();
    BenchReport {
        format: BENCH_FORMAT.to_string(),
        debug_build: true,
        available_parallelism: 2,
        solvers: vec!["native-ipm".into(), "ipopt".into()],
        repeat: 3,
        max_iter: None,
        linear_solver: "auto".into(),
        tasks: vec![
            TaskBench {
                task: "vertical-hop".into(),
                knots: 75,
                actuation: "seed".into(),
                options: TaskOptions {
                    foot_clearance: true,
                    unilateral: true,
                    ..TaskOptions::default()
                },
                solvers: vec![native.clone(), ipopt.clone()],
                native_over_ipopt: ratio,
            },
            TaskBench {
                task: "front-flip".into(),
                knots: 100,
                actuation: "seed".into(),
                options: TaskOptions::default(),
                solvers: vec![unrepeatable],
                native_over_ipopt: None,
            },
        ],
        scaling: Some(ScalingReport {
            base_task: "vertical-hop".into(),
            repeat: 3,
            rows: vec![ScalingRow {
                factor: 4,
                knots: 300,
                h: 0.0025,
                variables: 3596,
                constraints: 3003,
                solvers: vec![
                    ScalingRun {
                        timing: native,
                        peak_heap_bytes: Some(3 * 1024 * 1024),
                        peak_rss_delta_bytes: None,
                    },
                    ScalingRun {
                        timing: ipopt,
                        peak_heap_bytes: Some(512 * 1024),
                        peak_rss_delta_bytes: Some(6 * 1024 * 1024),
                    },
                ],
                native_over_ipopt: ratio,
            }],
        }),
    }
}

#[test]
fn ratio_is_native_over_ipopt() {
    let ratio = Ratio::of(&timing("native-ipm", 8, 0.008), &timing("ipopt", 4, 0.032))
        .expect("a positive IPOPT time");
    assert_eq!(ratio.time, 0.25);
    assert_eq!(ratio.time_per_iteration, Some(0.125));
    assert_eq!(
        Ratio::of(&timing("native-ipm", 8, 0.008), &timing("ipopt", 0, 0.0)),
        None
    );
}

#[test]
fn task_table_cells() {
    let text = task_table(&report());
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].contains("median of 3 solves"), "{text}");
    let hop = lines
        .iter()
        .find(|l| l.starts_with("vertical-hop +fc+uni"))
        .unwrap_or_else(|| panic!("{text}"));
    for cell in [
        "native-ipm",
        "converged",
        " 8 ",
        "8.000",
        "6.000",
        "1.000",
        "5537.699388",
    ] {
        assert!(hop.contains(cell), "`{cell}` in `{hop}`");
    }
    // The re-solve column holds 6.000 (native) and `-` (IPOPT), after the median.
    let header = lines
        .iter()
        .find(|l| l.starts_with("task "))
        .unwrap_or_else(|| panic!("{text}"));
    let column = |line: &str, name: &str| {
        let end = header.find(name).map(|i| i + name.len());
        end.and_then(|e| line.get(..e))
            .and_then(|l| l.split_whitespace().last())
            .map(str::to_string)
    };
    assert_eq!(
        column(hop, "re-solve ms").as_deref(),
        Some("6.000"),
        "{text}"
    );
    let ipopt = lines
        .iter()
        .find(|l| l.contains("ipopt ") && !l.contains("native"))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(
        ipopt.starts_with(' '),
        "task name only on its first row: `{ipopt}`"
    );
    for cell in ["32.000", "8.000"] {
        assert!(ipopt.contains(cell), "`{cell}` in `{ipopt}`");
    }
    assert_eq!(column(ipopt, "re-solve ms").as_deref(), Some("-"), "{text}");
    let ratio = lines
        .iter()
        .find(|l| l.contains("native/ipopt"))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(
        ratio.contains("0.250") && ratio.contains("0.125"),
        "{ratio}"
    );
    let flip = lines
        .iter()
        .find(|l| l.starts_with("front-flip "))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(
        flip.contains("max_iterations") && flip.contains("44!"),
        "{flip}"
    );
    assert!(text.contains("! the repetitions"), "{text}");
    assert_eq!(
        lines.iter().filter(|l| l.contains("native/ipopt")).count(),
        1,
        "no ratio without IPOPT: {text}"
    );
}

#[test]
fn scaling_table_cells() {
    let report = report();
    let text = scaling_table(report.scaling.as_ref().expect("scaling"));
    let native = text
        .lines()
        .find(|l| l.trim_start().starts_with("300 "))
        .unwrap_or_else(|| panic!("{text}"));
    for cell in ["3596", "native-ipm", "3.00", "-"] {
        assert!(native.contains(cell), "`{cell}` in `{native}`");
    }
    let ipopt = text
        .lines()
        .find(|l| l.contains(" ipopt "))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(ipopt.contains("0.50*") && ipopt.contains("6.00"), "{ipopt}");
    assert!(text.contains("* Rust allocations only"), "{text}");
}

#[test]
fn display_warns_of_a_debug_build_and_holds_both_tables() {
    let text = report().to_string();
    assert!(text.starts_with("warning: unoptimized"), "{text}");
    assert!(
        text.contains("Solve time:") && text.contains("Scaling:"),
        "{text}"
    );
    let mut release = report();
    release.debug_build = false;
    release.scaling = None;
    let text = release.to_string();
    assert!(
        !text.contains("warning") && !text.contains("Scaling:"),
        "{text}"
    );
}
