//! Solver vs simulator figure.

mod plot_support;

use hopper::plot::PlotError;
use hopper::plot::compare::write_solver_vs_simulator;
use plot_support::{decode_png, out_dir, parse_svg, vertical_hop};

#[test]
fn comparison_overlays_the_replay_and_states_the_largest_gap() {
    let sol = vertical_hop();
    let mut replay = sol.clone();
    replay.solver.status = hopper::io::RecordStatus::Simulated;
    // Drift the replay's θ2 linearly to 0.02 rad at the end, and λy by 1.5 N on one step.
    let n = replay.x.len();
    for (k, row) in replay.x.iter_mut().enumerate() {
        row[3] += 0.02 * k as f64 / (n - 1) as f64;
    }
    replay.lambda[3][1] -= 1.5;
    let dir = out_dir("compare");
    let paths = write_solver_vs_simulator(&sol, &replay, &dir).unwrap();
    assert_eq!(
        paths,
        vec![
            dir.join("solver_vs_simulator.svg"),
            dir.join("solver_vs_simulator.png")
        ]
    );
    let (text, w, h) = parse_svg(&std::fs::read_to_string(&paths[0]).unwrap());
    assert_eq!((w.as_str(), h.as_str()), ("900", "740"));
    assert!(
        text.contains("vertical-hop — solver vs simulator"),
        "{text}"
    );
    assert!(text.contains("max |solver − simulator| = 0 m"), "{text}");
    assert!(
        text.contains("max |solver − simulator| = 0.02000 rad"),
        "{text}"
    );
    assert!(
        text.contains("max |solver − simulator| = 1.500 N"),
        "{text}"
    );
    assert!(
        text.contains("θ2 simulator") && text.contains("x solver"),
        "{text}"
    );
    let (pw, ph, colours) = decode_png(&paths[1]);
    assert_eq!((pw, ph), (900, 740));
    assert!(colours > 50);
}

#[test]
fn a_replay_on_other_knots_is_refused() {
    let sol = vertical_hop();
    let mut replay = sol.clone();
    replay.modes.pop();
    replay.x.pop();
    replay.reference.pop();
    replay.u.pop();
    replay.lambda.pop();
    let err = write_solver_vs_simulator(&sol, &replay, &out_dir("compare_bad")).unwrap_err();
    assert!(
        matches!(err, PlotError::Mismatch { ref field, .. } if field == "modes"),
        "{err}"
    );

    let mut other_modes = sol.clone();
    other_modes.modes[12] = hopper::io::ModeName::Stance;
    let err = write_solver_vs_simulator(&sol, &other_modes, &out_dir("compare_bad2")).unwrap_err();
    assert!(err.to_string().contains("knot 12"), "{err}");
}
