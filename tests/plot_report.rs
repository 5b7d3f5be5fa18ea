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
    flip.solver.status = "max_iterations".into();
    flip.options.unilateral = true;
    let entries = vec![
        ReportEntry {
            solution: dyn_sol,
            replay: Some(replay),
            replay_deviation: Some(1e-9),
            continuous: None,
            notes: Vec::new(),
        },
        ReportEntry {
            solution: vertical_hop(),
            replay: None,
            replay_deviation: None,
            continuous: None,
            notes: Vec::new(),
        },
        ReportEntry {
            solution: flip.clone(),
            replay: None,
            replay_deviation: None,
            continuous: None,
            notes: Vec::new(),
        },
        // The same task twice gets its own directory.
        ReportEntry {
            solution: vertical_hop(),
            replay: None,
            replay_deviation: None,
            continuous: None,
            notes: Vec::new(),
        },
    ];
    let dir = out_dir("report");
    let index = write_report(&dir, &entries, "made by <a test>").unwrap();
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
        "<p class=\"note\">made by &lt;a test&gt;</p>",
        // The status of a solve that did not converge is flagged.
        "<td class=\"bad\">max_iterations</td>",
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
    // 4 tasks × (player, gif, png, svg, solution) + dynamics: compare PNG link, SVG image
    // and the replay's file.
    assert_eq!(linked, 4 * 5 + 3);
    // The data files are the solutions themselves.
    let written = hopper::io::SolutionFile::read(&dir.join("back-flip/solution.json")).unwrap();
    // (serde_json's default parser may be one ulp off on some numbers.)
    assert!(written.task == flip.task && written.modes == flip.modes);
    assert!(written.solver == flip.solver && written.options == flip.options);
    let gap = written
        .x
        .iter()
        .flatten()
        .zip(flip.x.iter().flatten())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(gap < 1e-14, "x differs by {gap}");
    let replayed = hopper::io::SolutionFile::read(&dir.join("dynamics/simulation.json")).unwrap();
    assert_eq!(replayed.solver.status, "simulated");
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
    let index = write_report(&dir, &[], "").unwrap();
    assert!(std::fs::read_to_string(index).unwrap().contains("No tasks"));
}

/// The cells of the summary-table row of `task` (the first table of the page).
fn summary_cells(html: &str, task: &str) -> Vec<String> {
    let table = &html[..html.find("</table>").unwrap()];
    let row_start = table
        .find(&format!(">{task}</a></td>"))
        .unwrap_or_else(|| panic!("no summary row for {task}"));
    let row = &table[row_start..table[row_start..].find("</tr>").unwrap() + row_start];
    row.split("<td")
        .skip(1)
        .map(|c| c.split("</td>").next().unwrap().to_string())
        .collect()
}

#[test]
fn signs_of_an_unphysical_motion_are_measured_and_flagged() {
    // A hop whose leg dips below the ground in flight and whose ground pulls in stance.
    let mut sol = vertical_hop();
    let sink = 0.6; // more than the 0.2 m apex: the flight foot goes below y = 0
    for (x, m) in sol.x.iter_mut().zip(&sol.modes) {
        if *m == hopper::io::ModeName::Flight {
            x[1] -= sink;
        }
    }
    sol.lambda[35][1] = -321.5;
    // Outside a μ = 0.8 cone (the report's reference where a task has no friction option),
    // and a torque beyond the reference 50 N·m limit.
    sol.lambda[36] = [300.0, 100.0];
    sol.u[3][0] = 80.0;
    // Independently of the crate: the lowest of foot, knee and hip over the flight knots.
    let (mut lowest, mut which) = (f64::INFINITY, "");
    for k in (0..sol.num_knots()).filter(|&k| sol.modes[k] == hopper::io::ModeName::Flight) {
        let [foot, knee, hip, _] = plot_support::leg(&sol, k);
        for (p, name) in [(foot, "foot"), (knee, "knee"), (hip, "hip")] {
            if p[1] < lowest {
                (lowest, which) = (p[1], name);
            }
        }
    }
    assert!(lowest < 0.0 && which == "foot");
    let clean = vertical_hop();
    let entries = vec![
        ReportEntry {
            solution: sol.clone(),
            replay: None,
            replay_deviation: None,
            continuous: None,
            notes: vec!["The simulator could not replay <this>.".into()],
        },
        ReportEntry {
            solution: {
                let mut c = clean.clone();
                c.task = "clean-hop".into();
                c
            },
            replay: None,
            replay_deviation: None,
            continuous: None,
            notes: Vec::new(),
        },
    ];
    let dir = out_dir("report_physicality");
    let html = std::fs::read_to_string(write_report(&dir, &entries, "").unwrap()).unwrap();
    let cells = summary_cells(&html, "vertical-hop");
    assert_eq!(cells.len(), 15, "{cells:?}");
    // status … replay deviation, then lowest point, smallest λy, |λx|/λy, torques, L spread,
    // then the continuous replay's |Δθ|, centre distance and verdict.
    let (low, ly, ratio, torque) = (7, 8, 9, 10);
    let shown: f64 = cells[low]
        .trim_start_matches(" class=\"warn\">")
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(cells[low].starts_with(" class=\"warn\">"), "{cells:?}");
    assert!(cells[low].ends_with("(foot)"), "{cells:?}");
    assert!(
        (shown - lowest).abs() < 1e-3 * lowest.abs(),
        "{shown} vs {lowest}"
    );
    assert_eq!(cells[ly], " class=\"warn\">-321.5");
    assert_eq!(cells[ratio], " class=\"warn\">3.000", "{cells:?}");
    assert!(
        cells[torque].starts_with(" class=\"warn\">τ1 80.00"),
        "{cells:?}"
    );
    // The clean hop: its flight foot is lifted, its ground pushes inside the cone, its
    // torques are small; nothing is flagged.
    let cells = summary_cells(&html, "clean-hop");
    for c in [low, ly, ratio, torque] {
        assert!(cells[c].starts_with('>'), "{cells:?}");
    }
    assert!(!cells[low][1..].starts_with('-') && !cells[ly][1..].starts_with('-'));
    // With the task's own limits the same forces and torques are allowed.
    let mut allowed = sol.clone();
    allowed.task = "allowed-hop".into();
    allowed.options.friction = Some(4.0);
    allowed.options.torque_limit = Some([100.0, 100.0]);
    let dir = out_dir("report_physicality_limits");
    let entry = ReportEntry {
        solution: allowed,
        replay: None,
        replay_deviation: None,
        continuous: None,
        notes: Vec::new(),
    };
    let limits = std::fs::read_to_string(write_report(&dir, &[entry], "").unwrap()).unwrap();
    let cells = summary_cells(&limits, "allowed-hop");
    assert!(
        cells[ratio].starts_with('>') && cells[torque].starts_with('>'),
        "{cells:?}"
    );
    // Notes are shown, escaped, in their task's section only.
    assert_eq!(html.matches("class=\"remark\"").count(), 1);
    assert!(html.contains("The simulator could not replay &lt;this&gt;."));
}
