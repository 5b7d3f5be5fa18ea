//! The native interior-point solver on a stage-structured optimal-control problem: a
//! damped pendulum swing-up by implicit Euler (tests/solver_common/pendulum.rs).
// Index loops over the problem's vectors read like the formulas they check.
#![allow(clippy::needless_range_loop)]

#[path = "solver_common/pendulum.rs"]
mod pendulum;

use hopper::solver::Nlp;
use hopper::solver::SolveStatus;
use hopper::solver::ipm::{IpmOptions, IpmSolver, IterationRecord, WarmStart};
use pendulum::Pendulum;

fn solve(p: &Pendulum) -> (hopper::solver::SolveResult, Vec<IterationRecord>) {
    let mut solver: IpmSolver = IpmSolver::new(p, IpmOptions::default()).expect("valid");
    let mut log = Vec::new();
    let r = solver
        .solve(p, None, Some(&mut |rec: &IterationRecord| log.push(*rec)))
        .expect("matching");
    if std::env::var_os("HOPPER_SHOW_LOG").is_some() {
        println!("{}", IterationRecord::HEADER);
        for rec in &log {
            println!("{rec}");
        }
    }
    (r, log)
}

#[test]
fn pendulum_swing_up_converges_to_the_strict_tolerance() {
    // (knots, horizon in s, torque limit in N·m): both limits are below m g l = 9.81 N·m.
    for (knots, horizon, u_max) in [(50, 4.0, 6.0), (200, 5.0, 4.0)] {
        let mut p = Pendulum::new(knots, horizon);
        p.u_max = u_max;
        let (r, _) = solve(&p);
        assert_eq!(r.status, SolveStatus::Converged, "{knots} knots");
        assert!(r.max_constraint_violation <= 1e-8);
        assert!(r.dual_infeasibility <= 1e-6);
        // Check the result independently: constraints and bounds at x.
        let mut g = vec![0.0; p.num_constraints()];
        p.constraints(&r.x, &mut g).expect("evaluates");
        let (mut gl, mut gu) = (g.clone(), g.clone());
        p.constraint_bounds(&mut gl, &mut gu);
        for i in 0..g.len() {
            assert!(
                (g[i] - gl[i]).abs() <= 1e-8,
                "row {i}: {} vs {}",
                g[i],
                gl[i]
            );
        }
        let n = p.num_variables();
        let (mut xl, mut xu) = (vec![0.0; n], vec![0.0; n]);
        p.variable_bounds(&mut xl, &mut xu);
        let mut active = 0;
        for j in 0..n {
            assert!(r.x[j] >= xl[j] - 1e-8 && r.x[j] <= xu[j] + 1e-8);
            if xu[j] - r.x[j] < 1e-6 || r.x[j] - xl[j] < 1e-6 {
                active += 1;
            }
        }
        // The torque limit (4 N·m < m g l) forces the pendulum to pump: the limit is hit.
        assert!(active > 0, "{knots} knots: expected active torque limits");
        // Dual residual recomputed from the problem's own derivatives.
        let mut grad = vec![0.0; n];
        p.gradient(&r.x, &mut grad).expect("evaluates");
        let jp = p.jacobian_structure();
        let mut jv = vec![0.0; jp.len()];
        p.jacobian_values(&r.x, &mut jv).expect("evaluates");
        for k in 0..jp.len() {
            grad[jp.cols[k]] += jv[k] * r.y[jp.rows[k]];
        }
        for j in 0..n {
            let res = grad[j] - r.z_lower[j] + r.z_upper[j];
            assert!(res.abs() <= 1e-6, "dual residual {res} at {j}");
        }
    }
}

#[test]
fn pendulum_warm_start_from_a_perturbed_solution() {
    let p = Pendulum::new(100, 4.0);
    let mut solver: IpmSolver = IpmSolver::new(&p, IpmOptions::default()).expect("valid");
    let cold = solver.solve(&p, None, None).expect("matching");
    assert_eq!(cold.status, SolveStatus::Converged);
    let x: Vec<f64> = cold.x.iter().map(|v| v * 1.001).collect();
    let opts = IpmOptions {
        mu_init: 1e-4,
        ..IpmOptions::default()
    };
    solver.set_options(opts).expect("valid");
    let warm = WarmStart {
        x: &x,
        y: Some(&cold.y),
        z_lower: Some(&cold.z_lower),
        z_upper: Some(&cold.z_upper),
        v_lower: None,
        v_upper: None,
    };
    let r = solver.solve(&p, Some(warm), None).expect("matching");
    assert_eq!(r.status, SolveStatus::Converged);
    assert!((r.objective - cold.objective).abs() <= 1e-6 * (1.0 + cold.objective.abs()));
    assert!(
        r.iterations < cold.iterations,
        "{} vs {}",
        r.iterations,
        cold.iterations
    );
}
