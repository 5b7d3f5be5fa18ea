//! The native primal-dual interior-point solver, in the manner of IPOPT (Wächter &
//! Biegler 2006, "On the implementation of an interior-point filter line-search algorithm
//! for large-scale nonlinear programming").
//!
//! It solves any [`Nlp`]
//!
//! ```text
//!     minimize f(x)   subject to   g_L ≤ g(x) ≤ g_U,   x_L ≤ x ≤ x_U
//! ```
//!
//! by adding a slack `s` for every inequality row (`g(x) − s = 0`, `g_L ≤ s ≤ g_U`) and
//! solving a sequence of barrier problems
//!
//! ```text
//!     minimize φ_μ(x, s) = f(x) − μ Σ ln(x − x_L) − μ Σ ln(x_U − x) − μ Σ ln(s − g_L) − …
//!     subject to c(x, s) = 0
//! ```
//!
//! for μ → 0 with Newton steps on the primal-dual optimality conditions. The pieces:
//!
//! - [`options`]: [`IpmOptions`] (IPOPT's names and defaults) and [`MuStrategy`].
//! - [`kkt`]: the [`KktSolver`](kkt::KktSolver) trait, the KKT sparsity structure, and
//!   two sparse LDLᵀ solvers with inertia counting: [`SparseLdl`](kkt::SparseLdl) (the
//!   default; all symbolic work done once) and [`FaerLdlt`](kkt::FaerLdlt) (faer's
//!   general factorization), selected by [`IpmSolver`]'s type parameter; and, for a
//!   pattern with the stage structure of an optimal control problem, the block-tridiagonal
//!   [`BlockLdl`](kkt::BlockLdl) with Bunch–Kaufman pivoting ([`AutoKkt`](kkt::AutoKkt)
//!   picks it where the pattern's stages allow, `IpmSolver<AutoKkt>`); and
//!   [`LuSolve`](kkt::LuSolve), an LDLᵀ's inertia with the directions of a sparse LU of the
//!   unregularized matrix, for KKT matrices whose regularized factorizations refine poorly;
//!   and [`BalancedLdl`](kkt::BalancedLdl), whose matrices with a Hessian perturbation δ_w
//!   are solved by a Ruiz-balanced `SparseLdl` (`hopper`'s default for implicit-Euler
//!   problems without inequalities).
//! - `solver`: [`IpmSolver`], the core iteration with its restoration phase.
//! - `barrier`: the barrier-parameter updates, IPOPT's monotone rule and its adaptive
//!   strategy ([`MuStrategy`]).
//! - `iteration`: the core iteration (Algorithm A) and its parts `init` (bound push,
//!   least-squares multipliers), `direction` (inertia correction, Algorithm IC) and
//!   `line_search` (fraction to the boundary, filter line search with switching condition,
//!   Armijo and second-order corrections); κ_σ safeguard of the bound multipliers. It
//!   reaches the restoration phase only through a narrow trait.
//! - `restoration`: the ℓ1 feasibility restoration phase, solved by the same iteration.
//! - `bounds`: the finite bounds of the variables and slacks walked as one list (distance,
//!   sign of the step, multiplier), which every part above uses.
//! - [`log`]: [`IterationRecord`], one row of IPOPT's iteration log.
//!
//! Sign convention (that of [`crate::nlp`]): `∇f + Jᵀy − z_L + z_U = 0` at a
//! solution, `z_L, z_U ≥ 0`; an inequality active at its upper bound has `y > 0`.
//!
//! Convergence is strict (the project's definition): unscaled ‖c‖∞ ≤ `constr_viol_tol`,
//! unscaled dual infeasibility ≤ `dual_inf_tol`, complementarity ≤ `compl_inf_tol`, and
//! IPOPT's scaled optimality error E₀ ≤ `tol`.
//!
//! ```no_run
//! # fn demo(nlp: &dyn hopper::solver::Nlp) -> Result<(), hopper::solver::ipm::IpmError> {
//! use hopper::solver::ipm::{IpmOptions, IpmSolver, IterationRecord};
//! let mut solver: IpmSolver = IpmSolver::new(nlp, IpmOptions::default())?;
//! println!("{}", IterationRecord::HEADER);
//! let result = solver.solve(nlp, None, Some(&mut |rec: &IterationRecord| println!("{rec}")))?;
//! println!("{} after {} iterations", result.status, result.iterations);
//! # Ok(()) }
//! ```

mod algebra;
mod assembly;
mod barrier;
mod bounds;
mod constants;
mod direction;
mod error;
mod filter;
mod init;
mod iterate;
mod iteration;
pub mod kkt;
mod line_search;
pub mod log;
pub mod options;
mod problem;
mod residuals;
mod restoration;
mod solver;
mod workspace;

pub use error::IpmError;
pub use log::{IterationRecord, StepKind};
pub use options::{IpmOptions, MuStrategy};
pub use solver::{IpmSolver, WarmStart};

use crate::solver::{Nlp, SolveResult};

/// Builds a solver for `nlp` and solves it once from its initial point, silently.
///
/// # Errors
/// [`IpmError`] for invalid options or an inconsistent problem structure.
pub fn solve(nlp: &dyn Nlp, options: &IpmOptions) -> Result<SolveResult, IpmError> {
    let mut solver: IpmSolver = IpmSolver::new(nlp, options.clone())?;
    solver.solve(nlp, None, None)
}
