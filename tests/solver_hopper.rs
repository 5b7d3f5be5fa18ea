//! The native interior-point solver on the hopper's own tasks (src/ocp): strict
//! convergence, the lower of the known local minima, and (with `--features ipopt`) the
//! same optimum as IPOPT.

use hopper::ocp::HopperNlp;
use hopper::ocp::tasks::builtin;
use hopper::solver::ipm::{IpmOptions, IpmSolver};
use hopper::solver::{Nlp, SolveResult, SolveStatus};

fn native(name: &str) -> (HopperNlp, SolveResult) {
    let task = builtin(name).expect("built-in task");
    let nlp = HopperNlp::new(task).expect("valid task");
    let mut solver: IpmSolver = IpmSolver::new(&nlp, IpmOptions::default()).expect("valid");
    let r = solver.solve(&nlp, None, None).expect("matching");
    (nlp, r)
}

fn check_strict(nlp: &HopperNlp, r: &SolveResult, name: &str) {
    assert_eq!(r.status, SolveStatus::Converged, "{name}");
    assert!(r.max_constraint_violation <= 1e-8, "{name}");
    assert!(r.dual_infeasibility <= 1e-6, "{name}");
    // Constraint residual recomputed from the problem.
    let mut g = vec![0.0; nlp.num_constraints()];
    nlp.constraints(&r.x, &mut g).expect("evaluates");
    let (mut gl, mut gu) = (g.clone(), g.clone());
    nlp.constraint_bounds(&mut gl, &mut gu);
    let worst = g
        .iter()
        .zip(gl.iter().zip(&gu))
        .map(|(v, (l, u))| (l - v).max(v - u).max(0.0))
        .fold(0.0f64, f64::max);
    assert!(worst <= 1e-8, "{name}: recomputed violation {worst:e}");
}

#[test]
fn hops_converge_strictly() {
    for name in ["dynamics", "vertical-hop", "forward-hop"] {
        let (nlp, r) = native(name);
        check_strict(&nlp, &r, name);
        assert!(r.iterations <= 30, "{name}: {} iterations", r.iterations);
    }
}

#[test]
fn front_flip_finds_the_lower_local_minimum() {
    // Two local minima are known from the reference start: cost ≈ 2.78e4 (the one IPOPT
    // with an exact Hessian finds) and ≈ 3.99e4.
    let (nlp, r) = native("front-flip");
    check_strict(&nlp, &r, "front-flip");
    assert!(r.objective < 3.0e4, "front-flip cost {}", r.objective);
}

#[cfg(feature = "ipopt")]
#[test]
fn same_optimum_as_ipopt() {
    use hopper::solver::ipopt::{IpoptOptions, solve_ipopt};
    for name in ["vertical-hop", "back-flip"] {
        let (nlp, r) = native(name);
        check_strict(&nlp, &r, name);
        let reference = solve_ipopt(&nlp, &IpoptOptions::default()).expect("IPOPT runs");
        assert_eq!(reference.status, SolveStatus::Converged, "{name}: IPOPT");
        let rel = (r.objective - reference.objective).abs() / reference.objective.abs();
        assert!(
            rel <= 1e-7,
            "{name}: {} vs IPOPT {}",
            r.objective,
            reference.objective
        );
    }
}

/// The vertical hop stretched `factor` times, solved by the native solver through the
/// pipeline as `hopper solve --stretch` does; asserts convergence within the 30
/// iterations.
fn stretched_vertical_hop(
    factor: usize,
) -> (hopper::ocp::Task, hopper::app::pipeline::SolveOutcome) {
    use hopper::app::pipeline::{Backend, default_native_options, solve_task};
    let task = hopper::ocp::tasks::definition("vertical-hop")
        .expect("built-in")
        .stretched(factor)
        .task()
        .expect("valid task");
    let outcome =
        solve_task(&task, &Backend::native(default_native_options()), None).expect("solve runs");
    assert_eq!(outcome.result.status, SolveStatus::Converged, "×{factor}");
    assert!(
        outcome.result.iterations <= 30,
        "×{factor}: {} iterations",
        outcome.result.iterations
    );
    (task, outcome)
}

/// The vertical hop on a 16× finer grid (1,200 knots, h = 0.625 ms): the NLP's objective is
/// the §4 cost weighted by h / 0.01 s, so that its multipliers do not grow with the grid.
/// Unweighted, the native solver did not converge in 500 iterations (the take-off pin's
/// multiplier reached 3e7 after one step); weighted it converges in 13, to the optimum IPOPT
/// 3.11 finds on the unweighted problem (101,984.681938 in 11 iterations).
#[test]
fn the_stretched_vertical_hop_converges_with_the_time_weighted_cost() {
    let (task, outcome) = stretched_vertical_hop(16);
    let nlp = HopperNlp::new(task).expect("valid task");
    assert!((nlp.cost_scale() - 1.0 / 16.0).abs() < 1e-15);
    let record = &outcome.file.solver;
    let cost = record.cost.expect("cost");
    assert!((cost - 101_984.681_938).abs() < 1e-3, "cost {cost}");
    // The NLP's objective is the weighted cost; the file reports the §4 cost and the §4
    // problem's dual residual, which meets PROBLEM.md's 1e-6.
    assert!((outcome.result.objective - cost / 16.0).abs() < 1e-6 * cost);
    let dual = record.dual_infeasibility.expect("dual residual");
    assert!(dual <= 1e-6, "dual residual {dual:e}");
    assert!((dual - 16.0 * outcome.result.dual_infeasibility).abs() <= 1e-12 + 1e-9 * dual);
}

/// The vertical hop on a 64× finer grid (4,800 knots, 57,596 variables): with the weighted
/// cost and the static dual regularization scaled by (h / 0.01 s)², the native solver
/// converges within the 30 iterations (21 measured; IPOPT 3.11: 18) to
/// IPOPT's optimum (417,537.5997). With the regularization at its default 1e-10 it took 38,
/// converging only linearly: refinement could not remove a regularization larger than the
/// smallest eigenvalues of the KKT matrix's dual block.
#[test]
fn the_vertical_hop_converges_at_4800_knots() {
    let (_, outcome) = stretched_vertical_hop(64);
    let cost = outcome.file.solver.cost.expect("cost");
    assert!((cost - 417_537.599_7).abs() < 1e-6 * cost, "cost {cost}");
}

/// At the reference time step the objective is the §4 cost itself.
#[test]
fn built_in_tasks_have_the_unweighted_cost() {
    for name in ["vertical-hop", "back-flip", "back-flip-physical"] {
        let nlp = HopperNlp::new(builtin(name).expect("built-in")).expect("valid");
        assert_eq!(nlp.cost_scale(), 1.0, "{name}");
    }
}

/// The iteration targets of the solver (issue 10) from the reference guesses, with
/// `hopper solve`'s default options (the objective-scaled curvature test among them):
/// the pure-dynamics task and the hops in ≤ 10 iterations, the front flip in ≤ 20 and the
/// back flip in ≤ 25, each to the lowest minimum known from its reference guess. The
/// counts measured: 7 / 7 / 8 / 11 / 13 (with the inertia test alone 7 / 7 / 8 / 18 / 43).
#[test]
fn paper_tasks_meet_the_iteration_targets() {
    use hopper::app::pipeline::{Backend, default_native_options, solve_task};
    let cases = [
        ("dynamics", 10, 2770.064991),
        ("vertical-hop", 10, 5537.699381),
        ("forward-hop", 10, 5724.579997),
        ("front-flip", 20, 27751.142371),
        ("back-flip", 25, 21613.838657),
    ];
    let backend = Backend::native(default_native_options());
    for (name, limit, cost) in cases {
        let task = builtin(name).expect("built-in task");
        let outcome = solve_task(&task, &backend, None).expect("solve runs");
        assert_eq!(outcome.result.status, SolveStatus::Converged, "{name}");
        let its = outcome.result.iterations;
        assert!(its <= limit, "{name}: {its} iterations (target {limit})");
        let found = outcome
            .file
            .solver
            .cost
            .expect("a converged solve has a cost");
        assert!(
            (found - cost).abs() <= 1e-6 * cost,
            "{name}: cost {found}, the reference's minimum is {cost}"
        );
    }
}
