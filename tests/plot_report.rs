//! The report: index.html, every file it links exists, nothing external.

mod plot_support;

use hopper::plot::report::{ReportEntry, write_report};
use plot_support::{
    assert_self_contained, back_flip, decode_png, inline_svgs, out_dir, references, vertical_hop,
};

fn dynamics() -> hopper::io::SolutionFile {
    let mut sol = plot_support::hop("dynamics", 30, 0, 0, 0.0, 0.0);
    sol.x_goal = None;
    sol.solver.iterations = None;
    sol
}

#[test]
fn report_holds_every_task_and_links_only_local_files_that_exist() {
    let dyn_sol = dynamics();
    let mut replay = dyn_sol.clone();
    replay.solver.status = "simulated".into();
    replay.x[10][2] += 1e-9;
    let mut flip = back_flip();
    let mut options = std::collections::BTreeMap::new();
    options.insert("unilateral".to_string(), serde_json::Value::Bool(true));
    flip.options = Some(options);
    let entries = vec![
        ReportEntry {
            solution: dyn_sol,
            replay: Some(replay),
            replay_deviation: Some(1e-9),
        },
        ReportEntry {
            solution: vertical_hop(),
            replay: None,
            replay_deviation: None,
        },
        ReportEntry {
            solution: flip,
            replay: None,
            replay_deviation: None,
        },
        // The same task twice gets its own directory.
        ReportEntry {
            solution: vertical_hop(),
            replay: None,
            replay_deviation: None,
        },
    ];
    let dir = out_dir("report");
    let index = write_report(&dir, &entries).unwrap();
    assert_eq!(index, dir.join("index.html"));
    let html = std::fs::read_to_string(&index).unwrap();
    assert_self_contained(&html);

    // One player per entry, with unique marker ids.
    assert_eq!(
        html.matches("<div class=\"hopper-player\" id=\"hopper-player-")
            .count(),
        4
    );
    for i in 0..4 {
        assert!(html.contains(&format!("id=\"hp-arrow-{i}\"")));
    }
    for svg in inline_svgs(&html) {
        roxmltree::Document::parse(svg).unwrap();
    }
    // Facts: status, iterations, cost, residuals, time, deviation; a dash where absent.
    for needle in [
        "converged",
        "123.4",
        "1.000e-10",
        "1.000e-9",
        "0.004000",
        "—",
        "hopper — results",
        "actuation: seed; h = 0.01 s; 100 knots; options: unilateral = true",
    ] {
        assert!(html.contains(needle), "report lacks {needle:?}");
    }
    // Every referenced file exists, relative to the report directory.
    let mut linked = 0;
    for r in references(&html) {
        let Some(v) = r.strip_prefix("href=").or_else(|| r.strip_prefix("src=")) else {
            continue;
        };
        if v.starts_with('#') {
            continue;
        }
        assert!(dir.join(v).is_file(), "missing {v}");
        linked += 1;
    }
    // 4 tasks × (player, gif, png, svg) + dynamics: compare PNG link and SVG image.
    assert_eq!(linked, 4 * 4 + 2);
    for sub in ["dynamics", "vertical-hop", "back-flip", "vertical-hop-2"] {
        for f in [
            "trajectory.svg",
            "trajectory.png",
            "animation.gif",
            "animation.html",
        ] {
            assert!(dir.join(sub).join(f).is_file(), "{sub}/{f}");
        }
        let (w, h, _) = decode_png(&dir.join(sub).join("trajectory.png"));
        assert_eq!((w, h), (900, 970));
        assert_self_contained(
            &std::fs::read_to_string(dir.join(sub).join("animation.html")).unwrap(),
        );
    }
    assert!(dir.join("dynamics/solver_vs_simulator.svg").is_file());
    assert!(!dir.join("vertical-hop/solver_vs_simulator.svg").exists());
    eprintln!("index.html: {} bytes", html.len());
}

#[test]
fn an_empty_report_is_still_a_page() {
    let dir = out_dir("report_empty");
    let index = write_report(&dir, &[]).unwrap();
    assert!(std::fs::read_to_string(index).unwrap().contains("No tasks"));
}
