//! The report: index.html, every file it links exists, nothing external.

mod plot_support;

use hopper::plot::report_page::{ReportEntry, write_report};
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
    replay.solver.status = hopper::io::RecordStatus::Simulated;
    replay.x[10][2] += 1e-9;
    let mut flip = back_flip();
    flip.solver.status = hopper::io::RecordStatus::MaxIterations;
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

/// The text between `start` (included) and the next `end` after it.
fn between<'a>(html: &'a str, start: &str, end: &str) -> &'a str {
    let i = html
        .find(start)
        .unwrap_or_else(|| panic!("no {start:?} in the page"));
    let j = html[i..].find(end).map_or(html.len(), |j| i + j);
    &html[i..j]
}

/// Width and height of a GIF.
fn gif_size(path: &std::path::Path) -> (u16, u16) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let dec = gif::DecodeOptions::new().read_info(file).unwrap();
    (dec.width(), dec.height())
}

/// Parses the number a cell starts with (after its class and `>`).
fn cell_number(cell: &str) -> f64 {
    let text = &cell[cell.find('>').unwrap() + 1..];
    text.parse()
        .unwrap_or_else(|_| panic!("not a number: {cell:?}"))
}

#[test]
fn physical_tasks_sit_beside_their_paper_counterparts_with_their_replays() {
    use hopper::replay::replay_file;
    use hopper::sim::ContinuousOptions;
    let options = ContinuousOptions::default();
    // The paper's back flip, not dynamically consistent: its replay is not confirmed.
    let flip = back_flip();
    let flip_replay = replay_file(&flip, &options).unwrap();
    assert!(!flip_replay.confirmed);
    // Physical plans made of their own replays: confirmed.
    let physical = plot_support::replay_confirmed(&flip, "back-flip-physical");
    let physical_replay = replay_file(&physical, &options).unwrap();
    assert!(physical_replay.confirmed, "{:#?}", physical_replay.lines());
    let front = plot_support::hop("front-flip", 30, 50, 20, 0.375, -std::f64::consts::TAU);
    let mut front_physical = plot_support::replay_confirmed(&front, "front-flip-physical");
    front_physical.solver.status = hopper::io::RecordStatus::MaxIterations;
    let front_physical_replay = replay_file(&front_physical, &options).unwrap();
    let lone_physical = plot_support::replay_confirmed(&vertical_hop(), "forward-hop-physical");
    let lone_replay = replay_file(&lone_physical, &options).unwrap();
    let entry = |solution, continuous, notes: Vec<String>| ReportEntry {
        solution,
        replay: None,
        replay_deviation: None,
        continuous,
        notes,
    };
    let entries = vec![
        entry(dynamics(), None, Vec::new()),
        // Its counterpart comes later: the pair is shown here, paper first.
        entry(
            front_physical.clone(),
            Some(Ok(front_physical_replay)),
            vec!["The solver stopped without converging (max_iterations).".into()],
        ),
        ReportEntry {
            replay: Some(flip.clone()),
            replay_deviation: Some(0.0),
            ..entry(flip.clone(), Some(Ok(flip_replay.clone())), Vec::new())
        },
        entry(
            vertical_hop(),
            Some(Err("the replay blew up <at step 3>".into())),
            Vec::new(),
        ),
        entry(
            physical.clone(),
            Some(Ok(physical_replay.clone())),
            Vec::new(),
        ),
        entry(front.clone(), None, Vec::new()),
        // No forward-hop: it stands alone.
        entry(lone_physical, Some(Ok(lone_replay)), Vec::new()),
    ];
    let dir = out_dir("report_pairs");
    let html = std::fs::read_to_string(write_report(&dir, &entries, "").unwrap()).unwrap();
    assert_self_contained(&html);
    for svg in inline_svgs(&html) {
        roxmltree::Document::parse(svg).unwrap();
    }

    // Page order: dynamics, the front flips (at the first one's place), the back flips, the
    // vertical hop, the lone physical hop; the summary table in the same order.
    let order = [
        "dynamics",
        "front-flip",
        "front-flip-physical",
        "back-flip",
        "back-flip-physical",
        "vertical-hop",
        "forward-hop-physical",
    ];
    let at = |needle: String| {
        html.find(&needle)
            .unwrap_or_else(|| panic!("no {needle:?}"))
    };
    let sections: Vec<usize> = order
        .iter()
        .map(|t| at(format!("id=\"task-{t}\">{t}</h")))
        .collect();
    assert!(sections.windows(2).all(|w| w[0] < w[1]), "{sections:?}");
    let summary = &html[..html.find("</table>").unwrap()];
    let rows: Vec<usize> = order
        .iter()
        .map(|t| summary.find(&format!(">{t}</a></td>")).unwrap())
        .collect();
    assert!(rows.windows(2).all(|w| w[0] < w[1]), "{rows:?}");
    // Paired plans are third-level sections inside their motion's; the others second-level.
    for t in ["dynamics", "vertical-hop", "forward-hop-physical"] {
        assert!(
            html.contains(&format!("<h2 id=\"task-{t}\">{t}</h2>")),
            "{t}"
        );
    }
    assert_eq!(html.matches("<section class=\"motion\"").count(), 2);
    for (paper, phys) in [
        ("back-flip", "back-flip-physical"),
        ("front-flip", "front-flip-physical"),
    ] {
        let section = between(
            &html,
            &format!("<section class=\"motion\" id=\"motion-{paper}\">"),
            "</section>",
        );
        for t in [paper, phys] {
            assert!(
                section.contains(&format!("<h3 id=\"task-{t}\">{t}</h3>")),
                "{t}"
            );
        }
        // The four animations in a row: the paper's plan, its replay, the physical plan, its
        // replay — one scale, so one size.
        let row = between(section, "<div class=\"gif-row\">", "</div>\n<table");
        let gifs: Vec<&str> = references(row)
            .iter()
            .filter_map(|r| r.strip_prefix("src="))
            .map(|s| &row[row.find(s).unwrap()..][..s.len()])
            .collect();
        let want = [
            format!("{paper}/animation.gif"),
            format!("{paper}/replay.gif"),
            format!("{phys}/animation.gif"),
            format!("{phys}/replay.gif"),
        ];
        if paper == "back-flip" {
            assert_eq!(gifs, want, "{row}");
            let sizes: Vec<(u16, u16)> = want.iter().map(|g| gif_size(&dir.join(g))).collect();
            assert!(sizes.iter().all(|s| *s == sizes[0]), "{sizes:?}");
            assert_eq!(sizes[0].0, 420);
        } else {
            // The paper's front flip has no replay: a placeholder says so.
            assert_eq!(gifs, [&want[0], &want[2], &want[3]], "{row}");
            assert!(row.contains("No continuous replay was run."), "{row}");
        }
        assert_eq!(row.matches("<figcaption>").count(), 4, "{row}");
        assert!(row.contains("<b>paper's plan</b>") && row.contains("<b>physical plan</b>"));
    }
    // Captions and the replay table of the back flip: the verdicts, shaded.
    let back = between(
        &html,
        "<section class=\"motion\" id=\"motion-back-flip\">",
        "</section>",
    );
    assert!(
        back.contains("<b>its continuous replay</b>: <span class=\"bad\">not confirmed</span>")
    );
    assert!(back.contains("<b>its continuous replay</b>: <span class=\"good\">confirmed</span>"));
    let table = between(back, "<table class=\"facts replays\">", "</table>");
    let replay_row = |t: &str| -> Vec<String> {
        let row = between(table, &format!(">{t}</a></td>"), "</tr>");
        row.split("<td")
            .skip(1)
            .map(|c| c.split("</td>").next().unwrap().to_string())
            .collect()
    };
    let paper_row = replay_row("back-flip");
    assert_eq!(paper_row.len(), 10, "{paper_row:?}");
    assert_eq!(paper_row[0], ">implicit-euler");
    assert_eq!(paper_row[9], " class=\"bad\">not confirmed");
    let d = flip_replay.deviation;
    for (i, want) in [(3, d.theta1), (4, d.theta2), (5, d.center)] {
        let shown = cell_number(&paper_row[i]);
        assert!(
            (shown - want).abs() <= 1e-3 * want.abs(),
            "{i}: {shown} vs {want}"
        );
    }
    assert!(
        paper_row[4].starts_with(" class=\"warn\">"),
        "{paper_row:?}"
    );
    let phys_row = replay_row("back-flip-physical");
    assert_eq!(phys_row[0], ">hermite-simpson");
    assert_eq!(phys_row[9], " class=\"good\">confirmed");
    // Its deviations are inside the tolerances (a synthetic plan: its ground pulls, which
    // is shaded, but it claims no unilateral contact, so the verdict does not check it).
    assert!(
        phys_row[3..6].iter().all(|c| c.starts_with('>')),
        "{phys_row:?}"
    );
    assert!(phys_row[7].starts_with(" class=\"warn\">-"), "{phys_row:?}");

    // The summary's continuous-replay columns: max |Δθ|, centre, verdict; shaded.
    let cells = summary_cells(&html, "back-flip");
    assert_eq!(cells.len(), 15, "{cells:?}");
    let (angle, center, verdict) = (12, 13, 14);
    assert_eq!(cells[verdict], " class=\"bad\">not confirmed");
    assert!(cells[angle].starts_with(" class=\"warn\">"), "{cells:?}");
    let shown = cell_number(&cells[angle]);
    let want = d.theta1.max(d.theta2);
    assert!((shown - want).abs() <= 1e-3 * want, "{shown} vs {want}");
    assert!((cell_number(&cells[center]) - d.center).abs() <= 1e-3 * d.center);
    assert_eq!(cells[6], ">0", "the simulator replay's deviation");
    let cells = summary_cells(&html, "back-flip-physical");
    assert_eq!(cells[verdict], " class=\"good\">confirmed");
    assert!(cells[angle].starts_with('>') && cells[center].starts_with('>'));
    assert_eq!(cells[6], ">none (HS)", "{cells:?}");
    let cells = summary_cells(&html, "vertical-hop");
    assert_eq!(cells[verdict], " class=\"bad\">replay failed");
    assert_eq!(
        (cells[angle].as_str(), cells[center].as_str()),
        (">—", ">—")
    );
    assert_eq!(summary_cells(&html, "dynamics")[verdict], ">—");
    // A plan that did not converge is shown as such, in the table, the caption and a note.
    let cells = summary_cells(&html, "front-flip-physical");
    assert_eq!(cells[0], " class=\"bad\">max_iterations");
    assert!(html.contains("<span class=\"bad\">max_iterations (not converged)</span>"));
    assert!(html.contains("The solver stopped without converging (max_iterations)."));
    // Why a replay failed, and why a Hermite–Simpson plan has no simulator replay.
    assert!(html.contains("could not be carried out: the replay blew up &lt;at step 3&gt;"));
    let phys_section = between(&html, "<h3 id=\"task-back-flip-physical\">", "</section>");
    assert!(phys_section.contains("No simulator replay: the simulator integrates implicit Euler"));
    // The replay's own report, escaped, and its figure.
    let lines = physical_replay.lines().join("\n");
    assert!(lines.contains("continuous replay, RK4 20 substeps"));
    assert!(phys_section.contains(&format!(
        "<pre class=\"replay\">{}</pre>",
        lines.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
    )));
    assert!(phys_section.contains("<img src=\"back-flip-physical/replay.svg\""));

    // One player per entry, each with its own ids.
    assert_eq!(
        html.matches("<div class=\"hopper-player\" id=\"hopper-player-")
            .count(),
        entries.len()
    );
    for i in 0..entries.len() {
        assert_eq!(html.matches(&format!("id=\"hp-arrow-{i}\"")).count(), 1);
    }
    // Every linked file exists.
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
    // Per entry: player, GIF, figure PNG and SVG, solution; the back flip's simulator replay:
    // compare PNG, SVG and JSON; per continuous replay (four ran): the replay SVG, PNG, GIF
    // and JSON; and the motions' rows: the back flips' four GIFs, the front flips' three.
    assert_eq!(linked, 7 * 5 + 3 + 4 * 4 + 4 + 3);
    // The files are those of the replays.
    for (sub, report) in [
        ("back-flip", &flip_replay),
        ("back-flip-physical", &physical_replay),
    ] {
        let written = hopper::io::SolutionFile::read(&dir.join(sub).join("replay.json")).unwrap();
        assert_eq!(written.solver, report.replayed.solver);
        assert_eq!(written.solver.status, "simulated");
        // (serde_json's default parser may be one ulp off on some numbers.)
        let gap = written
            .x
            .iter()
            .flatten()
            .zip(report.replayed.x.iter().flatten())
            .chain(
                written
                    .u
                    .iter()
                    .flatten()
                    .zip(report.replayed.u.iter().flatten()),
            )
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(gap < 1e-12, "{sub}: replay.json differs by {gap}");
        decode_png(&dir.join(sub).join("replay.png"));
        let (texts, _, _) = plot_support::parse_svg(
            &std::fs::read_to_string(dir.join(sub).join("replay.svg")).unwrap(),
        );
        assert!(texts.contains("plan vs continuous replay"), "{texts}");
    }
    assert!(!dir.join("vertical-hop/replay.json").exists());
    assert!(!dir.join("front-flip/replay.gif").exists());
    // A task on its own keeps its own scale.
    assert!(dir.join("forward-hop-physical/replay.gif").is_file());
}
