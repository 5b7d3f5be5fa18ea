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
