//! IPOPT on problems with known solutions.
#![cfg(feature = "ipopt")]

mod common;

use approx::assert_relative_eq;
use common::derivatives;
use common::problems::{Duplicated, EqualityQp, Hs071, Infeasible, Rosenbrock};
use hopper::solver::ipopt::{
    ApplicationReturnStatus, IpoptOptions, IpoptSolver, MuStrategy, solve_ipopt,
};
use hopper::solver::{EvalError, Nlp, SolveResult, SolveStatus, SparsityPattern};
use nalgebra::{DMatrix, DVector};
use std::borrow::Cow;

/// ‖∇f + Jᵀy − z_L + z_U‖∞ computed here, independently of the backend.
fn dual_residual(nlp: &dyn Nlp, result: &SolveResult) -> f64 {
    let mut residual = vec![0.0; nlp.num_variables()];
    nlp.gradient(&result.x, &mut residual).unwrap();
    let pattern = nlp.jacobian_structure();
    let mut values = vec![0.0; pattern.len()];
    nlp.jacobian_values(&result.x, &mut values).unwrap();
    for ((&row, &col), &value) in pattern.rows.iter().zip(&pattern.cols).zip(&values) {
        residual[col] += value * result.y[row];
    }
    residual
        .iter()
        .zip(result.z_lower.iter().zip(&result.z_upper))
        .map(|(r, (zl, zu))| (r - zl + zu).abs())
        .fold(0.0, f64::max)
}

fn assert_converged(result: &SolveResult) {
    assert_eq!(result.status, SolveStatus::Converged, "{result:?}");
    assert!(result.max_constraint_violation <= 1e-8, "{result:?}");
    assert!(result.dual_infeasibility <= 1e-6, "{result:?}");
    assert!(result.iterations > 0);
    assert!(result.solve_seconds > 0.0);
}

#[test]
fn test_problems_have_exact_derivatives() {
    let problems: [(&dyn Nlp, &[f64], &[f64]); 5] = [
        (&Hs071::default(), &[1.3, 4.1, 3.7, 1.9], &[-0.7, 0.3]),
        (&Rosenbrock, &[-0.8, 1.7], &[]),
        (
            &EqualityQp::example(),
            &[0.3, -1.0, 2.0, 0.5, -0.2],
            &[1.5, -2.0],
        ),
        (&Infeasible, &[0.4, -1.3], &[0.8, -0.5]),
        (
            &Duplicated {
                inner: Hs071::default(),
            },
            &[2.0, 3.0, 1.5, 4.0],
            &[0.2, 1.1],
        ),
    ];
    for (nlp, x, y) in problems {
        let deviation = derivatives::check(nlp, x, 1.7, y, 1e-6);
        assert!(deviation.max() < 1e-6, "{deviation:?}");
    }
}

#[test]
fn hs071_reaches_the_known_optimum() {
    let nlp = Hs071::default();
    let result = solve_ipopt(&nlp, &IpoptOptions::default()).unwrap();
    assert_converged(&result);
    assert_relative_eq!(
        result.objective,
        Hs071::OPTIMAL_OBJECTIVE,
        max_relative = 1e-8
    );
    for (xi, expected) in result.x.iter().zip(Hs071::OPTIMAL_X) {
        assert_relative_eq!(*xi, expected, epsilon = 1e-6);
    }
}

/// IPOPT's `mult_g` is y of L = f + yᵀg without a change of sign: the product constraint
/// is active at its lower bound, so y₀ < 0, and the dual residual computed here in this
/// crate's convention vanishes. x1 sits on its lower bound with z_L,1 > 0.
#[test]
fn hs071_multipliers_follow_the_crate_sign_convention() {
    let nlp = Hs071::default();
    let result = solve_ipopt(&nlp, &IpoptOptions::default()).unwrap();
    assert_converged(&result);
    assert!(result.y[0] < -0.1, "y = {:?}", result.y);
    assert!(result.z_lower[0] > 0.1, "z_L = {:?}", result.z_lower);
    assert!(result.z_upper.iter().all(|&z| (0.0..1e-6).contains(&z)));
    let residual = dual_residual(&nlp, &result);
    assert!(residual <= 1e-6, "residual {residual}");
    // The opposite sign of y leaves a residual of the size of the multipliers.
    let mut flipped = result.clone();
    flipped.y.iter_mut().for_each(|y| *y = -*y);
    assert!(dual_residual(&nlp, &flipped) > 0.1);
}

#[test]
fn hs071_with_a_fixed_variable_reports_its_multiplier() {
    let nlp = Hs071 { fix_x1: true };
    let result = solve_ipopt(&nlp, &IpoptOptions::default()).unwrap();
    assert_converged(&result);
    assert_eq!(result.x[0], 1.0);
    assert_relative_eq!(
        result.objective,
        Hs071::OPTIMAL_OBJECTIVE,
        max_relative = 1e-8
    );
    assert!(dual_residual(&nlp, &result) <= 1e-6);
    assert!(result.z_lower[0] > 0.1, "z_L = {:?}", result.z_lower);
}

#[test]
fn rosenbrock_reaches_its_minimum() {
    let result = solve_ipopt(&Rosenbrock, &IpoptOptions::default()).unwrap();
    assert_converged(&result);
    assert!(result.objective < 1e-12, "{result:?}");
    for xi in &result.x {
        assert_relative_eq!(*xi, 1.0, epsilon = 1e-6);
    }
    assert!(result.y.is_empty());
}

#[test]
fn equality_qp_matches_its_kkt_solution() {
    let qp = EqualityQp::example();
    let (n, m) = (qp.q.len(), qp.b.len());
    let mut kkt = DMatrix::zeros(n + m, n + m);
    let mut rhs = DVector::zeros(n + m);
    for i in 0..n {
        for j in 0..n {
            kkt[(i, j)] = qp.p[i][j];
        }
        rhs[i] = -qp.q[i];
    }
    for i in 0..m {
        for j in 0..n {
            kkt[(n + i, j)] = qp.a[i][j];
            kkt[(j, n + i)] = qp.a[i][j];
        }
        rhs[n + i] = qp.b[i];
    }
    let solution = kkt.lu().solve(&rhs).unwrap();

    let result = solve_ipopt(&qp, &IpoptOptions::default()).unwrap();
    assert_converged(&result);
    for i in 0..n {
        assert_relative_eq!(result.x[i], solution[i], epsilon = 1e-8);
    }
    for i in 0..m {
        assert_relative_eq!(result.y[i], solution[n + i], epsilon = 1e-7);
    }
}

#[test]
fn duplicated_entries_are_summed() {
    let options = IpoptOptions::default();
    let plain = solve_ipopt(&Hs071::default(), &options).unwrap();
    let split = solve_ipopt(
        &Duplicated {
            inner: Hs071::default(),
        },
        &options,
    )
    .unwrap();
    assert_converged(&split);
    for (a, b) in plain.x.iter().zip(&split.x) {
        assert_relative_eq!(*a, *b, epsilon = 1e-9);
    }
    let qp = solve_ipopt(
        &Duplicated {
            inner: EqualityQp::example(),
        },
        &options,
    )
    .unwrap();
    let reference = solve_ipopt(&EqualityQp::example(), &options).unwrap();
    assert_converged(&qp);
    for (a, b) in qp.x.iter().zip(&reference.x) {
        assert_relative_eq!(*a, *b, epsilon = 1e-9);
    }
}

#[test]
fn adaptive_mu_also_converges() {
    let options = IpoptOptions {
        mu_strategy: MuStrategy::Adaptive,
        ..IpoptOptions::default()
    };
    let result = solve_ipopt(&Hs071::default(), &options).unwrap();
    assert_converged(&result);
    assert_relative_eq!(
        result.objective,
        Hs071::OPTIMAL_OBJECTIVE,
        max_relative = 1e-8
    );
}

#[test]
fn detailed_outcome_reports_ipopt_status_and_checks() {
    let solver = IpoptSolver::new(IpoptOptions::default()).unwrap();
    let outcome = solver.solve_detailed(&Hs071::default()).unwrap();
    assert_eq!(
        outcome.ipopt_status,
        ApplicationReturnStatus::SolveSucceeded
    );
    assert!(outcome.complementarity <= 1e-6);
    assert!(outcome.multiplier_sign_violation <= 1e-6);
    assert_eq!(outcome.evaluation_failure, None);
    // The same solver solves again, with the same result.
    let again = solver.solve(&Hs071::default()).unwrap();
    assert_eq!(again.x, outcome.result.x);
}

#[test]
fn concurrent_solves_are_serialized_and_correct() {
    let handles: Vec<_> = (0..4)
        .map(|k| {
            std::thread::spawn(move || {
                if k % 2 == 0 {
                    solve_ipopt(&Hs071::default(), &IpoptOptions::default())
                } else {
                    solve_ipopt(&Infeasible, &IpoptOptions::default())
                }
            })
        })
        .collect();
    for (k, handle) in handles.into_iter().enumerate() {
        let result = handle.join().unwrap().unwrap();
        if k % 2 == 0 {
            assert_converged(&result);
            assert_relative_eq!(
                result.objective,
                Hs071::OPTIMAL_OBJECTIVE,
                max_relative = 1e-8
            );
        } else {
            assert_eq!(result.status, SolveStatus::Infeasible);
        }
    }
}

/// `min ½k(x0 + 1)² + ½(x1 − 2)²  s.t.  g(x) = x0 ≥ 0` as a constraint (not a bound), with
/// a stiff k = 1e4: the solution is (0, 2) with y = −k, the shape of the hops' foot
/// clearance at touchdown (multiplier ≈ 9e3).
struct StiffInequality;

impl StiffInequality {
    const K: f64 = 1e4;
}

impl Nlp for StiffInequality {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(f64::NEG_INFINITY);
        upper.fill(f64::INFINITY);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower[0] = 0.0;
        upper[0] = f64::INFINITY;
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[1.0, 0.0]);
    }
    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        Ok(0.5 * Self::K * (x[0] + 1.0).powi(2) + 0.5 * (x[1] - 2.0).powi(2))
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        grad[0] = Self::K * (x[0] + 1.0);
        grad[1] = x[1] - 2.0;
        Ok(())
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[0];
        Ok(())
    }
    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let mut pattern = SparsityPattern::default();
            pattern.push(0, 0);
            pattern
        })
    }
    fn jacobian_values(&self, _x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        values[0] = 1.0;
        Ok(())
    }
    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let mut pattern = SparsityPattern::default();
            pattern.push(0, 0);
            pattern.push(1, 1);
            pattern
        })
    }
    fn hessian_values(
        &self,
        _x: &[f64],
        objective_factor: f64,
        _y: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        values[0] = objective_factor * Self::K;
        values[1] = objective_factor;
        Ok(())
    }
}

/// A relaxed inequality ends on its relaxed bound: at `bound_relax_factor` 1e-9 the point
/// is 1e-9 outside g ≥ 0, within `constr_viol_tol`, but its complementarity against the
/// true bound is |y| · 1e-9 = 1e-5 > `compl_inf_tol`, and the verification refuses it.
/// The default (no relaxation) converges with y = −k.
#[test]
fn active_inequality_with_a_large_multiplier_converges_without_bound_relaxation() {
    let solver = IpoptSolver::new(IpoptOptions::default()).unwrap();
    let outcome = solver.solve_detailed(&StiffInequality).unwrap();
    assert_converged(&outcome.result);
    assert!(outcome.complementarity <= 1e-6, "{outcome:?}");
    assert!(outcome.result.x[0] >= 0.0, "{outcome:?}");
    assert_relative_eq!(
        outcome.result.y[0],
        -StiffInequality::K,
        max_relative = 1e-6
    );
    assert_relative_eq!(outcome.result.x[1], 2.0, epsilon = 1e-8);

    let relaxed = IpoptSolver::new(IpoptOptions {
        bound_relax_factor: 1e-9,
        ..IpoptOptions::default()
    })
    .unwrap()
    .solve_detailed(&StiffInequality)
    .unwrap();
    assert_eq!(
        relaxed.ipopt_status,
        ApplicationReturnStatus::SolveSucceeded
    );
    assert!(
        relaxed.result.max_constraint_violation <= 1e-8,
        "{relaxed:?}"
    );
    assert!(relaxed.complementarity > 1e-6, "{relaxed:?}");
    assert_eq!(relaxed.result.status, SolveStatus::NumericalFailure);
}
