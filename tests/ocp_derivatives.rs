//! The NLP's gradient, Jacobian and Hessian of the Lagrangian against central finite
//! differences at random points, and their structures against every nonzero that finite
//! differences find.

#![allow(clippy::needless_range_loop)]

use hopper::ocp::{HopperNlp, tasks};
use hopper::solver::Nlp;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

const EPS: f64 = 1e-6;

/// Dense matrix from triplets (test only; the problems here are small).
fn densify(rows: usize, cols: usize, ri: &[usize], ci: &[usize], v: &[f64]) -> Vec<Vec<f64>> {
    let mut m = vec![vec![0.0; cols]; rows];
    for ((&r, &c), &x) in ri.iter().zip(ci).zip(v) {
        m[r][c] += x;
    }
    m
}

fn check(nlp: &HopperNlp, w: &[f64], y: &[f64], sigma: f64) {
    let n = nlp.num_variables();
    let m = nlp.num_constraints();
    let mut grad = vec![0.0; n];
    nlp.gradient(w, &mut grad).unwrap();
    let js = nlp.jacobian_structure();
    let mut jv = vec![0.0; js.len()];
    nlp.jacobian_values(w, &mut jv).unwrap();
    let jac = densify(m, n, &js.rows, &js.cols, &jv);
    let hs = nlp.hessian_structure();
    assert!(
        hs.rows.iter().zip(&hs.cols).all(|(r, c)| r >= c),
        "Hessian entries must be lower-triangle"
    );
    let mut hv = vec![0.0; hs.len()];
    nlp.hessian_values(w, sigma, y, &mut hv).unwrap();
    let hess = densify(n, n, &hs.rows, &hs.cols, &hv);
    let mut in_jac = vec![vec![false; n]; m];
    for (&r, &c) in js.rows.iter().zip(&js.cols) {
        in_jac[r][c] = true;
    }
    let mut in_hess = vec![vec![false; n]; n];
    for (&r, &c) in hs.rows.iter().zip(&hs.cols) {
        in_hess[r][c] = true;
    }
    // ∇_w of σ f + yᵀ g, from the exact gradient and Jacobian
    let lagrangian_gradient = |w: &[f64]| -> Vec<f64> {
        let mut g = vec![0.0; n];
        nlp.gradient(w, &mut g).unwrap();
        let mut v = vec![0.0; js.len()];
        nlp.jacobian_values(w, &mut v).unwrap();
        let mut out: Vec<f64> = g.iter().map(|gi| sigma * gi).collect();
        for ((&r, &c), &x) in js.rows.iter().zip(&js.cols).zip(&v) {
            out[c] += y[r] * x;
        }
        out
    };
    let mut gp = vec![0.0; m];
    let mut gm = vec![0.0; m];
    for j in 0..n {
        let mut wp = w.to_vec();
        let mut wm = w.to_vec();
        wp[j] += EPS;
        wm[j] -= EPS;
        let fd_f = (nlp.objective(&wp).unwrap() - nlp.objective(&wm).unwrap()) / (2.0 * EPS);
        assert!(
            (fd_f - grad[j]).abs() < 1e-6 * (1.0 + grad[j].abs()),
            "gradient[{j}]: fd {fd_f} exact {}",
            grad[j]
        );
        nlp.constraints(&wp, &mut gp).unwrap();
        nlp.constraints(&wm, &mut gm).unwrap();
        for i in 0..m {
            let fd = (gp[i] - gm[i]) / (2.0 * EPS);
            assert!(
                (fd - jac[i][j]).abs() < 1e-6,
                "J[{i},{j}]: fd {fd} exact {}",
                jac[i][j]
            );
            if fd.abs() > 1e-8 {
                assert!(in_jac[i][j], "J[{i},{j}] = {fd} is not in the structure");
            }
        }
        let lp = lagrangian_gradient(&wp);
        let lm = lagrangian_gradient(&wm);
        for i in 0..n {
            let fd = (lp[i] - lm[i]) / (2.0 * EPS);
            let (r, c) = if i >= j { (i, j) } else { (j, i) };
            let exact = hess[r][c];
            assert!(
                (fd - exact).abs() < 1e-5 * (1.0 + exact.abs()),
                "H[{r},{c}]: fd {fd} exact {exact}"
            );
            if fd.abs() > 1e-7 {
                assert!(in_hess[r][c], "H[{r},{c}] = {fd} is not in the structure");
            }
        }
    }
}

fn random_points(nlp: &HopperNlp, cases: u32) {
    let n = nlp.num_variables();
    let m = nlp.num_constraints();
    let mut runner = TestRunner::new(Config {
        cases,
        ..Config::default()
    });
    let mut start = vec![0.0; n];
    nlp.initial_point(&mut start);
    let strategy = (
        prop::collection::vec(-0.5..0.5f64, n),
        prop::collection::vec(-2.0..2.0f64, m),
        0.1..2.0f64,
    );
    runner
        .run(&strategy, |(dw, y, sigma)| {
            let w: Vec<f64> = start.iter().zip(&dw).map(|(a, b)| a + b).collect();
            check(nlp, &w, &y, sigma);
            Ok(())
        })
        .unwrap();
}

/// A shortened hop (same schedule shape) keeps the dense checks fast.
fn short_hop(foot_clearance: bool, unilateral: bool) -> HopperNlp {
    let m = tasks::Maneuver {
        stance_before: 4,
        flight: 4,
        stance_after: 3,
        apex: 0.2,
        distance: 0.1,
        rotation: 1.0,
    };
    let mut task = m.task("short-hop", "test", hopper::model::Params::default());
    task.options.foot_clearance = foot_clearance;
    task.options.unilateral = unilateral;
    HopperNlp::new(task).unwrap()
}

#[test]
fn hop_derivatives_match_finite_differences() {
    random_points(&short_hop(false, false), 4);
}

#[test]
fn derivatives_with_physical_options_match_finite_differences() {
    random_points(&short_hop(true, true), 4);
}

/// The knee actuation with every option of PROBLEM.md §6 (friction cone, torque limits and
/// knee range as well as clearance and unilateral contact).
#[test]
fn derivatives_of_the_physical_leg_match_finite_differences() {
    let mut task = short_hop(true, true).task().clone();
    task.actuation = hopper::model::Actuation::Knee;
    task.options.friction = Some(0.8);
    task.options.torque_limit = Some([50.0, 40.0]);
    task.options.knee_range = Some([0.2, 2.5]);
    let nlp = HopperNlp::new(task).unwrap();
    let names: Vec<&str> = nlp.constraint_blocks().iter().map(|b| b.0).collect();
    for family in ["foot_clearance", "friction", "knee_range"] {
        assert!(names.contains(&family), "{names:?}");
    }
    random_points(&nlp, 4);
}

/// The Hermite–Simpson transcription (PROBLEM.md §9) on a short hop with a landing: the
/// collocation and acceleration rows, the flown landing's impact, the velocity projection
/// with ν, and (with unilateral contact and friction) the pinned-foot forces under the cone.
#[test]
fn hermite_simpson_derivatives_match_finite_differences() {
    for physical in [false, true] {
        let mut task = short_hop(physical, physical).task().clone();
        task.scheme = hopper::ocp::Scheme::HermiteSimpson;
        task.actuation = hopper::model::Actuation::Knee;
        if physical {
            task.options.friction = Some(0.8);
            task.options.torque_limit = Some([50.0, 40.0]);
        }
        let nlp = HopperNlp::new(task).unwrap();
        let names: Vec<&str> = nlp.constraint_blocks().iter().map(|b| b.0).collect();
        for family in ["accelerations", "collocation", "end_velocity"] {
            assert!(names.contains(&family), "{names:?}");
        }
        assert_eq!(names.contains(&"pinned_force"), physical, "{names:?}");
        random_points(&nlp, 4);
    }
}

#[test]
fn dynamics_task_derivatives_match_finite_differences() {
    let mut task = tasks::builtin("dynamics").unwrap();
    task.modes.truncate(8);
    task.reference.truncate(8);
    random_points(&HopperNlp::new(task).unwrap(), 4);
}

#[test]
fn every_builtin_task_transcribes_with_consistent_dimensions() {
    for name in tasks::BUILTIN_TASKS {
        let nlp = HopperNlp::new(tasks::builtin(name).unwrap()).unwrap();
        let n = nlp.num_variables();
        let m = nlp.num_constraints();
        let knots = nlp.task().num_knots();
        assert_eq!(n, 12 * (knots - 1) + 8, "{name}");
        let goal_rows = nlp.task().goal.as_ref().map_or(0, |g| g.components.len());
        let zero_u = if nlp.task().zero_controls {
            2 * (knots - 1)
        } else {
            0
        };
        assert_eq!(m, 8 + 10 * (knots - 1) + goal_rows + zero_u, "{name}");
        let js = nlp.jacobian_structure();
        assert!(js.rows.iter().all(|&r| r < m) && js.cols.iter().all(|&c| c < n));
        // the hops' and flips' goal leaves y, ẋ, ẏ free (PROBLEM.md §4)
        if name != "dynamics" {
            assert_eq!(goal_rows, 5, "{name}");
        }
    }
}
