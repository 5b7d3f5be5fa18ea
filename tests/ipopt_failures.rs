//! IPOPT on problems that cannot be solved, and inputs that cannot be handed to it.
#![cfg(feature = "ipopt")]

mod common;

use common::problems::{Failing, Failure, Hs071, Infeasible, Rosenbrock};
use hopper::solver::ipopt::{
    ApplicationReturnStatus, IpoptError, IpoptOptions, IpoptSolver, OptionValue, solve_ipopt,
};
use hopper::solver::{EvalError, Nlp, SolveStatus, SparsityPattern};
use std::borrow::Cow;

#[test]
fn infeasible_problem_is_reported_infeasible() {
    let solver = IpoptSolver::new(IpoptOptions::default()).unwrap();
    let outcome = solver.solve_detailed(&Infeasible).unwrap();
    assert_eq!(
        outcome.result.status,
        SolveStatus::Infeasible,
        "{outcome:?}"
    );
    assert_eq!(
        outcome.ipopt_status,
        ApplicationReturnStatus::InfeasibleProblemDetected
    );
    // The disc and the half plane are 3/√2 − 1 apart; the final point cannot be feasible.
    assert!(outcome.result.max_constraint_violation > 0.1);
}

#[test]
fn objective_that_always_fails_is_not_converged() {
    let nlp = Failing {
        inner: Hs071::default(),
        failure: Failure::ObjectiveEverywhere,
    };
    let solver = IpoptSolver::new(IpoptOptions::default()).unwrap();
    let outcome = solver.solve_detailed(&nlp).unwrap();
    assert_eq!(
        outcome.result.status,
        SolveStatus::NumericalFailure,
        "{outcome:?}"
    );
    assert!(outcome.result.objective.is_nan());
    let failure = outcome.evaluation_failure.unwrap();
    assert!(failure.contains("objective is undefined"), "{failure}");
}

#[test]
fn panicking_gradient_is_caught_and_not_converged() {
    let nlp = Failing {
        inner: Rosenbrock,
        failure: Failure::GradientPanics,
    };
    let solver = IpoptSolver::new(IpoptOptions::default()).unwrap();
    let outcome = solver.solve_detailed(&nlp).unwrap();
    assert_eq!(
        outcome.result.status,
        SolveStatus::NumericalFailure,
        "{outcome:?}"
    );
    let failure = outcome.evaluation_failure.unwrap();
    assert!(failure.contains("a gradient that panics"), "{failure}");
    // The process is still healthy: the next solve works.
    let result = solve_ipopt(&Rosenbrock, &IpoptOptions::default()).unwrap();
    assert_eq!(result.status, SolveStatus::Converged);
}

#[test]
fn unreachable_minimum_behind_failing_evaluations_is_not_converged() {
    // Rosenbrock's minimum (1, 1) lies where the problem cannot be evaluated.
    let nlp = Failing {
        inner: Rosenbrock,
        failure: Failure::Beyond { limit: 0.5 },
    };
    let options = IpoptOptions {
        max_iter: 200,
        ..IpoptOptions::default()
    };
    let outcome = IpoptSolver::new(options)
        .unwrap()
        .solve_detailed(&nlp)
        .unwrap();
    assert_ne!(outcome.result.status, SolveStatus::Converged, "{outcome:?}");
    assert!(outcome.result.x[0] <= 0.5);
    assert!(outcome.evaluation_failure.is_some());
}

#[test]
fn invalid_settings_are_typed_errors_naming_the_field() {
    let cases = [
        IpoptOptions {
            tol: -1.0,
            ..IpoptOptions::default()
        },
        IpoptOptions {
            dual_inf_tol: f64::NAN,
            ..IpoptOptions::default()
        },
        IpoptOptions {
            print_level: 13,
            ..IpoptOptions::default()
        },
        IpoptOptions {
            bound_relax_factor: -1e-9,
            ..IpoptOptions::default()
        },
        IpoptOptions::default().with_option(
            "hessian_approximation",
            OptionValue::Str("limited-memory".into()),
        ),
        IpoptOptions::default().with_option("bad name", OptionValue::Int(1)),
    ];
    let names = [
        "tol",
        "dual_inf_tol",
        "print_level",
        "bound_relax_factor",
        "hessian_approximation",
        "bad name",
    ];
    for (options, expected) in cases.into_iter().zip(names) {
        match IpoptSolver::new(options) {
            Err(IpoptError::InvalidOption { name, .. }) => assert_eq!(name, expected),
            other => panic!("{expected}: expected InvalidOption, got {other:?}"),
        }
    }
}

#[test]
fn options_ipopt_rejects_are_typed_errors() {
    let cases = [
        ("no_such_option", OptionValue::Num(1.0)),
        ("max_iter", OptionValue::Str("many".into())),
        ("mu_strategy", OptionValue::Str("sideways".into())),
        ("tol", OptionValue::Num(-1.0)),
    ];
    for (name, value) in cases {
        let options = IpoptOptions::default().with_option(name, value);
        let solver = IpoptSolver::new(options).unwrap();
        match solver.solve(&Hs071::default()) {
            Err(IpoptError::OptionRejected { name: rejected, .. }) => assert_eq!(rejected, name),
            other => panic!("{name}: expected OptionRejected, got {other:?}"),
        }
    }
}

#[test]
fn raw_options_reach_ipopt() {
    let options = IpoptOptions::default().with_option("max_iter", OptionValue::Int(2));
    let result = solve_ipopt(&Hs071::default(), &options).unwrap();
    assert_eq!(result.status, SolveStatus::MaxIterations);
    assert_eq!(result.iterations, 2);
}

/// HS071 with a defect injected into its patterns or bounds.
struct Broken {
    defect: Defect,
}

#[derive(Clone, Copy, Debug)]
enum Defect {
    UpperTriangleHessian,
    JacobianColumnOutOfRange,
    CrossedBounds,
    NanBound,
}

impl Nlp for Broken {
    fn num_variables(&self) -> usize {
        4
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        Hs071::default().variable_bounds(lower, upper);
        match self.defect {
            Defect::CrossedBounds => lower[2] = 6.0,
            Defect::NanBound => upper[1] = f64::NAN,
            _ => {}
        }
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        Hs071::default().constraint_bounds(lower, upper);
    }
    fn initial_point(&self, x: &mut [f64]) {
        Hs071::default().initial_point(x);
    }
    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        Hs071::default().objective(x)
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        Hs071::default().gradient(x, grad)
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        Hs071::default().constraints(x, g)
    }
    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let mut pattern = Hs071::default().jacobian_structure().into_owned();
            if let Defect::JacobianColumnOutOfRange = self.defect {
                pattern.cols[5] = 4;
            }
            pattern
        })
    }
    fn jacobian_values(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        Hs071::default().jacobian_values(x, values)
    }
    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let mut pattern = Hs071::default().hessian_structure().into_owned();
            if let Defect::UpperTriangleHessian = self.defect {
                std::mem::swap(&mut pattern.rows, &mut pattern.cols);
            }
            pattern
        })
    }
    fn hessian_values(
        &self,
        x: &[f64],
        objective_factor: f64,
        y: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        Hs071::default().hessian_values(x, objective_factor, y, values)
    }
}

#[test]
fn malformed_problems_are_typed_errors() {
    let solve = |defect| solve_ipopt(&Broken { defect }, &IpoptOptions::default());
    assert!(matches!(
        solve(Defect::UpperTriangleHessian),
        Err(IpoptError::InvalidStructure {
            matrix: "hessian",
            ..
        })
    ));
    assert!(matches!(
        solve(Defect::JacobianColumnOutOfRange),
        Err(IpoptError::InvalidStructure {
            matrix: "jacobian",
            entry: 5,
            col: 4,
            ..
        })
    ));
    assert!(matches!(
        solve(Defect::CrossedBounds),
        Err(IpoptError::InvalidBounds {
            kind: "variable",
            index: 2,
            ..
        })
    ));
    assert!(matches!(
        solve(Defect::NanBound),
        Err(IpoptError::InvalidBounds {
            kind: "variable",
            index: 1,
            ..
        })
    ));
}

#[test]
fn unopenable_output_file_is_an_error() {
    let options = IpoptOptions {
        output_file: Some("/nonexistent-directory/ipopt.log".into()),
        ..IpoptOptions::default()
    };
    let result = solve_ipopt(&Hs071::default(), &options);
    assert!(
        matches!(result, Err(IpoptError::OutputFile { .. })),
        "{result:?}"
    );
}
