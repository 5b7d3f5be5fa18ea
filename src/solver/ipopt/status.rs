//! IPOPT's return codes and how they map onto [`SolveStatus`].
//!
//! IPOPT's own verdict is not taken on trust. A reported success is accepted only when the
//! final point passes [`super::recheck`]'s unscaled checks; the mapping is a pure function
//! ([`map_status`]) of IPOPT's code and those checks so that it can be tested without a solve.
//!
//! | IPOPT status | [`SolveStatus`] |
//! |---|---|
//! | `Solve_Succeeded`, `Solved_To_Acceptable_Level`, `Feasible_Point_Found` | `Converged` if verified, else `NumericalFailure` |
//! | `Maximum_Iterations_Exceeded`, `Maximum_CpuTime_Exceeded` | `MaxIterations` |
//! | `Infeasible_Problem_Detected` | `Infeasible` |
//! | `Restoration_Failed` | `Infeasible` if the final point violates the constraints by more than `constr_viol_tol`, else `NumericalFailure` |
//! | every other code | `NumericalFailure` |
//!
//! Why: `Infeasible_Problem_Detected` means the restoration phase converged to a stationary
//! point of the constraint violation that is not feasible, which is what `Infeasible` names.
//! `Restoration_Failed` only says that the restoration phase could not find a point the filter
//! accepts; that happens at infeasible points and at feasible ones alike (a filter that blocks
//! progress near a degenerate solution), so the final violation decides. With the acceptable
//! tolerances set equal to the strict ones (see [`super::options`]) an "acceptable" stop can
//! only happen at a point that also meets the strict tolerances; it is still verified.

use crate::solver::SolveStatus;

/// IPOPT's `enum ApplicationReturnStatus` (`coin/IpReturnCodes_inc.h`), with the values of
/// Ipopt 3.11.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ApplicationReturnStatus {
    /// `Solve_Succeeded` (0): the strict tolerances are met, in IPOPT's own measures.
    SolveSucceeded,
    /// `Solved_To_Acceptable_Level` (1): the acceptable tolerances are met.
    SolvedToAcceptableLevel,
    /// `Infeasible_Problem_Detected` (2): converged to a point of locally minimal infeasibility.
    InfeasibleProblemDetected,
    /// `Search_Direction_Becomes_Too_Small` (3).
    SearchDirectionBecomesTooSmall,
    /// `Diverging_Iterates` (4): the primal iterates grew beyond `diverging_iterates_tol`.
    DivergingIterates,
    /// `User_Requested_Stop` (5): the intermediate callback returned false.
    UserRequestedStop,
    /// `Feasible_Point_Found` (6): a square problem's feasible point was found.
    FeasiblePointFound,
    /// `Maximum_Iterations_Exceeded` (−1).
    MaximumIterationsExceeded,
    /// `Restoration_Failed` (−2).
    RestorationFailed,
    /// `Error_In_Step_Computation` (−3).
    ErrorInStepComputation,
    /// `Maximum_CpuTime_Exceeded` (−4).
    MaximumCpuTimeExceeded,
    /// `Not_Enough_Degrees_Of_Freedom` (−10).
    NotEnoughDegreesOfFreedom,
    /// `Invalid_Problem_Definition` (−11).
    InvalidProblemDefinition,
    /// `Invalid_Option` (−12).
    InvalidOption,
    /// `Invalid_Number_Detected` (−13): an evaluation returned false, NaN or ±∞.
    InvalidNumberDetected,
    /// `Unrecoverable_Exception` (−100).
    UnrecoverableException,
    /// `NonIpopt_Exception_Thrown` (−101).
    NonIpoptExceptionThrown,
    /// `Insufficient_Memory` (−102).
    InsufficientMemory,
    /// `Internal_Error` (−199).
    InternalError,
    /// A value this interface does not know (from a different IPOPT version).
    Unknown(i32),
}

impl ApplicationReturnStatus {
    /// Decodes the integer that `IpoptSolve` returns.
    pub fn from_raw(code: i32) -> Self {
        use ApplicationReturnStatus::*;
        match code {
            0 => SolveSucceeded,
            1 => SolvedToAcceptableLevel,
            2 => InfeasibleProblemDetected,
            3 => SearchDirectionBecomesTooSmall,
            4 => DivergingIterates,
            5 => UserRequestedStop,
            6 => FeasiblePointFound,
            -1 => MaximumIterationsExceeded,
            -2 => RestorationFailed,
            -3 => ErrorInStepComputation,
            -4 => MaximumCpuTimeExceeded,
            -10 => NotEnoughDegreesOfFreedom,
            -11 => InvalidProblemDefinition,
            -12 => InvalidOption,
            -13 => InvalidNumberDetected,
            -100 => UnrecoverableException,
            -101 => NonIpoptExceptionThrown,
            -102 => InsufficientMemory,
            -199 => InternalError,
            other => Unknown(other),
        }
    }

    /// The integer value of the C enum.
    pub fn code(self) -> i32 {
        use ApplicationReturnStatus::*;
        match self {
            SolveSucceeded => 0,
            SolvedToAcceptableLevel => 1,
            InfeasibleProblemDetected => 2,
            SearchDirectionBecomesTooSmall => 3,
            DivergingIterates => 4,
            UserRequestedStop => 5,
            FeasiblePointFound => 6,
            MaximumIterationsExceeded => -1,
            RestorationFailed => -2,
            ErrorInStepComputation => -3,
            MaximumCpuTimeExceeded => -4,
            NotEnoughDegreesOfFreedom => -10,
            InvalidProblemDefinition => -11,
            InvalidOption => -12,
            InvalidNumberDetected => -13,
            UnrecoverableException => -100,
            NonIpoptExceptionThrown => -101,
            InsufficientMemory => -102,
            InternalError => -199,
            Unknown(code) => code,
        }
    }

    /// Whether IPOPT itself claims to have found a solution (subject to verification).
    pub fn claims_solution(self) -> bool {
        matches!(
            self,
            ApplicationReturnStatus::SolveSucceeded
                | ApplicationReturnStatus::SolvedToAcceptableLevel
                | ApplicationReturnStatus::FeasiblePointFound
        )
    }
}

impl std::fmt::Display for ApplicationReturnStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use ApplicationReturnStatus::*;
        let name = match self {
            SolveSucceeded => "Solve_Succeeded",
            SolvedToAcceptableLevel => "Solved_To_Acceptable_Level",
            InfeasibleProblemDetected => "Infeasible_Problem_Detected",
            SearchDirectionBecomesTooSmall => "Search_Direction_Becomes_Too_Small",
            DivergingIterates => "Diverging_Iterates",
            UserRequestedStop => "User_Requested_Stop",
            FeasiblePointFound => "Feasible_Point_Found",
            MaximumIterationsExceeded => "Maximum_Iterations_Exceeded",
            RestorationFailed => "Restoration_Failed",
            ErrorInStepComputation => "Error_In_Step_Computation",
            MaximumCpuTimeExceeded => "Maximum_CpuTime_Exceeded",
            NotEnoughDegreesOfFreedom => "Not_Enough_Degrees_Of_Freedom",
            InvalidProblemDefinition => "Invalid_Problem_Definition",
            InvalidOption => "Invalid_Option",
            InvalidNumberDetected => "Invalid_Number_Detected",
            UnrecoverableException => "Unrecoverable_Exception",
            NonIpoptExceptionThrown => "NonIpopt_Exception_Thrown",
            InsufficientMemory => "Insufficient_Memory",
            InternalError => "Internal_Error",
            Unknown(code) => return write!(f, "unknown IPOPT status {code}"),
        };
        f.write_str(name)
    }
}

/// What the unscaled checks of the final point found, as far as the status mapping needs it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Verification {
    /// Max constraint and bound violation ≤ `constr_viol_tol`.
    pub feasible: bool,
    /// Feasible, dual infeasibility ≤ `dual_inf_tol`, complementarity ≤ `compl_inf_tol`, and
    /// every evaluation at the final point succeeded.
    pub optimal: bool,
}

/// Maps IPOPT's return code and the verification of its final point onto [`SolveStatus`]
/// (the table in the [module documentation](self)).
pub fn map_status(status: ApplicationReturnStatus, verification: Verification) -> SolveStatus {
    use ApplicationReturnStatus::*;
    match status {
        SolveSucceeded | SolvedToAcceptableLevel | FeasiblePointFound => {
            if verification.optimal {
                SolveStatus::Converged
            } else {
                SolveStatus::NumericalFailure
            }
        }
        MaximumIterationsExceeded | MaximumCpuTimeExceeded => SolveStatus::MaxIterations,
        InfeasibleProblemDetected => SolveStatus::Infeasible,
        RestorationFailed => {
            if verification.feasible {
                SolveStatus::NumericalFailure
            } else {
                SolveStatus::Infeasible
            }
        }
        SearchDirectionBecomesTooSmall
        | DivergingIterates
        | UserRequestedStop
        | ErrorInStepComputation
        | NotEnoughDegreesOfFreedom
        | InvalidProblemDefinition
        | InvalidOption
        | InvalidNumberDetected
        | UnrecoverableException
        | NonIpoptExceptionThrown
        | InsufficientMemory
        | InternalError
        | Unknown(_) => SolveStatus::NumericalFailure,
    }
}
