//! The mapping of IPOPT's return codes onto `SolveStatus`, as a table and in real solves.
#![cfg(feature = "ipopt")]

mod common;

use common::problems::{Hs071, Rosenbrock};
use hopper::solver::SolveStatus;
use hopper::solver::ipopt::{
    ApplicationReturnStatus as Ipopt, IpoptOptions, IpoptSolver, Verification, map_status,
};

/// Every code of `coin/IpReturnCodes_inc.h` (Ipopt 3.11) with its value.
const CODES: [(Ipopt, i32); 19] = [
    (Ipopt::SolveSucceeded, 0),
    (Ipopt::SolvedToAcceptableLevel, 1),
    (Ipopt::InfeasibleProblemDetected, 2),
    (Ipopt::SearchDirectionBecomesTooSmall, 3),
    (Ipopt::DivergingIterates, 4),
    (Ipopt::UserRequestedStop, 5),
    (Ipopt::FeasiblePointFound, 6),
    (Ipopt::MaximumIterationsExceeded, -1),
    (Ipopt::RestorationFailed, -2),
    (Ipopt::ErrorInStepComputation, -3),
    (Ipopt::MaximumCpuTimeExceeded, -4),
    (Ipopt::NotEnoughDegreesOfFreedom, -10),
    (Ipopt::InvalidProblemDefinition, -11),
    (Ipopt::InvalidOption, -12),
    (Ipopt::InvalidNumberDetected, -13),
    (Ipopt::UnrecoverableException, -100),
    (Ipopt::NonIpoptExceptionThrown, -101),
    (Ipopt::InsufficientMemory, -102),
    (Ipopt::InternalError, -199),
];

const VERIFIED: Verification = Verification {
    feasible: true,
    optimal: true,
};
const FEASIBLE_ONLY: Verification = Verification {
    feasible: true,
    optimal: false,
};
const INFEASIBLE: Verification = Verification {
    feasible: false,
    optimal: false,
};

#[test]
fn codes_round_trip() {
    for (status, code) in CODES {
        assert_eq!(Ipopt::from_raw(code), status);
        assert_eq!(status.code(), code);
    }
    assert_eq!(Ipopt::from_raw(42), Ipopt::Unknown(42));
    assert_eq!(Ipopt::Unknown(42).code(), 42);
    assert_eq!(Ipopt::RestorationFailed.to_string(), "Restoration_Failed");
}

#[test]
fn mapping_table() {
    for (status, _) in CODES {
        let expected = match status {
            Ipopt::SolveSucceeded | Ipopt::SolvedToAcceptableLevel | Ipopt::FeasiblePointFound => [
                SolveStatus::Converged,
                SolveStatus::NumericalFailure,
                SolveStatus::NumericalFailure,
            ],
            Ipopt::MaximumIterationsExceeded | Ipopt::MaximumCpuTimeExceeded => {
                [SolveStatus::MaxIterations; 3]
            }
            Ipopt::InfeasibleProblemDetected => [SolveStatus::Infeasible; 3],
            Ipopt::RestorationFailed => [
                SolveStatus::NumericalFailure,
                SolveStatus::NumericalFailure,
                SolveStatus::Infeasible,
            ],
            _ => [SolveStatus::NumericalFailure; 3],
        };
        let mapped = [VERIFIED, FEASIBLE_ONLY, INFEASIBLE].map(|check| map_status(status, check));
        assert_eq!(mapped, expected, "{status}");
    }
    assert_eq!(
        map_status(Ipopt::Unknown(7), VERIFIED),
        SolveStatus::NumericalFailure
    );
}

#[test]
fn success_claimed_by_ipopt_is_verified_against_our_tolerances() {
    // IPOPT stops at its own tolerances; ours are a hundred million times tighter on the
    // dual side, so the verification must overrule its "Solve_Succeeded".
    let options = IpoptOptions {
        dual_inf_tol: 1e-6,
        ..IpoptOptions::default()
    }
    .with_option("tol", hopper::solver::ipopt::OptionValue::Num(1e-2))
    .with_option("dual_inf_tol", hopper::solver::ipopt::OptionValue::Num(1e2))
    .with_option(
        "acceptable_dual_inf_tol",
        hopper::solver::ipopt::OptionValue::Num(1e2),
    );
    let solver = IpoptSolver::new(options).unwrap();
    let outcome = solver.solve_detailed(&Rosenbrock).unwrap();
    assert!(outcome.ipopt_status.claims_solution(), "{outcome:?}");
    assert!(outcome.result.dual_infeasibility > 1e-6, "{outcome:?}");
    assert_eq!(outcome.result.status, SolveStatus::NumericalFailure);
}

#[test]
fn iteration_limit_maps_to_max_iterations() {
    let options = IpoptOptions {
        max_iter: 3,
        ..IpoptOptions::default()
    };
    let outcome = IpoptSolver::new(options)
        .unwrap()
        .solve_detailed(&Hs071::default())
        .unwrap();
    assert_eq!(outcome.ipopt_status, Ipopt::MaximumIterationsExceeded);
    assert_eq!(outcome.result.status, SolveStatus::MaxIterations);
    assert_eq!(outcome.result.iterations, 3);
}

#[test]
fn converged_solve_counts_its_iterations() {
    let outcome = IpoptSolver::new(IpoptOptions::default())
        .unwrap()
        .solve_detailed(&Rosenbrock)
        .unwrap();
    assert_eq!(outcome.ipopt_status, Ipopt::SolveSucceeded);
    assert_eq!(outcome.result.status, SolveStatus::Converged);
    // IPOPT needs a few dozen Newton steps along the valley, never fewer than ten.
    assert!(
        (10..200).contains(&outcome.result.iterations),
        "{outcome:?}"
    );
}
