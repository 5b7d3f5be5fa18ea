//! Cross-check of the two NLP backends on the tasks of PROBLEM.md §5 (and on two of them
//! with the physical leg of §6): the native interior-point method and IPOPT, each with the
//! options `hopper solve` uses by default (constraint tolerance 1e-11), must both converge
//! to the §4 tolerance and find the same optimum — the same cost to 1e-6 (relative) and the
//! same trajectory to 1e-5. (With a constraint tolerance of only 1e-8 the physical back
//! flip's two optima differ by 1.7e-5 in x: its optimum is flat along some directions.)
//!
//! Trajectory distances are ∞-norms over every knot and component. States are compared in
//! their own units (m, rad, m/s, rad/s). Controls and contact forces, whose magnitudes
//! reach 60 N·m and 3,000 N at impacts, are compared in units of the leg's weight:
//! λ divided by (m1 + m2)·g = 19.62 N, u by (m1 + m2)·g·l1 = 19.62 N·m (the weight at one
//! link length).
//!
//! Convergence is checked here, independently of both backends: the §2-form residuals of
//! the trajectory ([`hopper::ocp::residuals`]) must be ≤ 1e-8, and ‖∇f + Jᵀy − z_L + z_U‖∞,
//! recomputed from the NLP at the returned x, y, z, ≤ 1e-6; the status must be
//! `converged`.
#![cfg(feature = "ipopt")]

use hopper::app::pipeline::{
    Backend, SolveOutcome, default_ipopt_options, default_native_options, solve_task,
};
use hopper::model::Actuation;
use hopper::ocp::tasks::builtin;
use hopper::ocp::{HopperNlp, Task, TaskOptions};
use hopper::solver::{Nlp, SolveResult, SolveStatus};

/// §4: largest constraint residual at convergence.
const PRIMAL_TOL: f64 = 1e-8;
/// §4: largest dual infeasibility at convergence.
const DUAL_TOL: f64 = 1e-6;
/// Relative agreement of the optimal costs.
const COST_TOL: f64 = 1e-6;
/// Agreement of the trajectories (∞-norm, scaled as the module documentation says).
const TRAJECTORY_TOL: f64 = 1e-5;

fn task(name: &str, actuation: Actuation, options: TaskOptions) -> Task {
    let mut task = builtin(name).unwrap_or_else(|| panic!("built-in task {name}"));
    task.actuation = actuation;
    task.options = options;
    task
}

/// Foot clearance and unilateral contact, as the paper's hops are cross-checked with.
fn clearance_unilateral(foot_clearance: bool, unilateral: bool) -> TaskOptions {
    TaskOptions {
        foot_clearance,
        unilateral,
        ..TaskOptions::default()
    }
}

/// ‖∇f + Jᵀy − z_L + z_U‖∞ at the result, from the NLP's own derivatives.
fn dual_infeasibility(nlp: &HopperNlp, result: &SolveResult) -> f64 {
    let mut residual = vec![0.0; nlp.num_variables()];
    nlp.gradient(&result.x, &mut residual)
        .expect("gradient at the final point");
    let pattern = nlp.jacobian_structure();
    let mut values = vec![0.0; pattern.len()];
    nlp.jacobian_values(&result.x, &mut values)
        .expect("Jacobian at the final point");
    for ((&row, &col), &value) in pattern.rows.iter().zip(&pattern.cols).zip(&values) {
        residual[col] += value * result.y[row];
    }
    residual
        .iter()
        .zip(result.z_lower.iter().zip(&result.z_upper))
        .map(|(r, (z_lower, z_upper))| (r - z_lower + z_upper).abs())
        .fold(0.0, f64::max)
}

fn assert_converged(name: &str, nlp: &HopperNlp, outcome: &SolveOutcome) {
    let r = &outcome.result;
    assert_eq!(
        r.status,
        SolveStatus::Converged,
        "{name}: status {} after {} iterations",
        r.status,
        r.iterations
    );
    let primal = outcome.residuals.max();
    assert!(
        primal <= PRIMAL_TOL,
        "{name}: residuals {:?}",
        outcome.residuals.named()
    );
    let dual = dual_infeasibility(nlp, r);
    assert!(dual <= DUAL_TOL, "{name}: dual infeasibility {dual:e}");
}

/// max over rows and components of |a − b| / scale.
fn distance<const D: usize>(a: &[[f64; D]], b: &[[f64; D]], scale: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(ra, rb)| ra.iter().zip(rb).map(|(x, y)| (x - y).abs() / scale))
        .fold(0.0, f64::max)
}

fn cross_check(name: &str, foot_clearance: bool, unilateral: bool) {
    cross_check_task(task(
        name,
        Actuation::Seed,
        clearance_unilateral(foot_clearance, unilateral),
    ));
}

fn cross_check_task(task: Task) {
    let label = format!(
        "{} (actuation {}, options {:?})",
        task.name,
        task.actuation.name(),
        task.options
    );
    let nlp = HopperNlp::new(task.clone()).expect("valid task");
    let native = solve_task(&task, &Backend::native(default_native_options()), None)
        .expect("native solve runs");
    let ipopt = solve_task(&task, &Backend::Ipopt(default_ipopt_options()), None)
        .expect("IPOPT solve runs");
    assert_converged(&format!("{label}, native"), &nlp, &native);
    assert_converged(&format!("{label}, IPOPT"), &nlp, &ipopt);

    let cost = |o: &SolveOutcome| o.file.solver.cost.expect("solved files record the cost");
    let (native_cost, ipopt_cost) = (cost(&native), cost(&ipopt));
    let relative = (native_cost - ipopt_cost).abs() / ipopt_cost.abs().max(1.0);
    assert!(
        relative <= COST_TOL,
        "{label}: cost native {native_cost:.9} vs IPOPT {ipopt_cost:.9} (relative {relative:.1e})"
    );

    let p = &task.params;
    let force_scale = p.total_mass() * p.g;
    let torque_scale = force_scale * p.l1;
    let (a, b) = (&native.file, &ipopt.file);
    let distances = [
        ("x", distance(&a.x, &b.x, 1.0)),
        ("u / (m g l1)", distance(&a.u, &b.u, torque_scale)),
        ("λ / (m g)", distance(&a.lambda, &b.lambda, force_scale)),
    ];
    for (what, d) in distances {
        assert!(
            d <= TRAJECTORY_TOL,
            "{label}: {what} differs by {d:.2e} (all: {distances:?})"
        );
    }
}

#[test]
fn dynamics() {
    cross_check("dynamics", false, false);
}

#[test]
fn vertical_hop() {
    cross_check("vertical-hop", false, false);
}

#[test]
fn forward_hop() {
    cross_check("forward-hop", false, false);
}

#[test]
fn front_flip() {
    cross_check("front-flip", false, false);
}

#[test]
fn back_flip() {
    cross_check("back-flip", false, false);
}

#[test]
fn vertical_hop_with_foot_clearance_and_unilateral_contact() {
    cross_check("vertical-hop", true, true);
}

#[test]
fn forward_hop_with_foot_clearance_and_unilateral_contact() {
    cross_check("forward-hop", true, true);
}

#[test]
fn vertical_hop_with_foot_clearance() {
    cross_check("vertical-hop", true, false);
}

#[test]
fn vertical_hop_with_unilateral_contact() {
    cross_check("vertical-hop", false, true);
}

#[test]
fn forward_hop_with_foot_clearance() {
    cross_check("forward-hop", true, false);
}

#[test]
fn forward_hop_with_unilateral_contact() {
    cross_check("forward-hop", false, true);
}

/// PROBLEM.md §6's physical leg on the paper's back flip: knee actuation, unilateral
/// contact, μ = 0.8, foot clearance, |τ| ≤ 50 N·m (IPOPT: cost 25359.4797).
#[test]
fn back_flip_physical_leg() {
    cross_check_task(task("back-flip", Actuation::Knee, TaskOptions::physical()));
}

/// The same options on the forward hop (IPOPT: cost 6823.9358).
#[test]
fn forward_hop_physical_leg() {
    cross_check_task(task(
        "forward-hop",
        Actuation::Knee,
        TaskOptions::physical(),
    ));
}
