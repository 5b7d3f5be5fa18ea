//! IPOPT (Wächter & Biegler 2006) as a second NLP backend, through its C interface.
//!
//! Available with the cargo feature `ipopt`, which links the system library found by
//! pkg-config (package `ipopt`; Debian: `apt-get install coinor-libipopt-dev pkg-config`,
//! Ipopt 3.11.9 with MUMPS). The FFI is hand-written against `coin/IpStdCInterface.h`.
//!
//! ```no_run
//! # fn demo(nlp: &dyn hopper::solver::Nlp) -> Result<(), hopper::solver::ipopt::IpoptError> {
//! use hopper::solver::ipopt::{IpoptOptions, solve_ipopt};
//! let result = solve_ipopt(nlp, &IpoptOptions::default())?;
//! println!("{} after {} iterations, f = {}", result.status, result.iterations, result.objective);
//! # Ok(()) }
//! ```
//!
//! The problem is handed over as IPOPT's TNLP with exactly the conventions of
//! [`crate::nlp`]: the same Lagrangian L = f + yᵀg − z_Lᵀ(x − x_L) + z_Uᵀ(x − x_U)
//! (IPOPT's `mult_g`, `mult_x_L`, `mult_x_U` are y, z_L, z_U without a change of sign),
//! 0-based (C style) triplets, the lower triangle of the Hessian, always exact second
//! derivatives. The patterns are read once per solve and copied into IPOPT on request.
//!
//! IPOPT's verdict is checked: the final point is evaluated again, unscaled, in this
//! crate's measures ([`recheck`]), and the status is mapped as [`status`] documents.
//! Option choices that differ from IPOPT's defaults are listed in [`options`].
//!
//! What Ipopt 3.11.9 (Debian's) does that a caller would not expect, measured here:
//! - With its default `bound_relax_factor` 1e-8 it reports `Solve_Succeeded` at points that
//!   violate inequality constraints by up to 1e-8 · |bound| (HS071: 5e-8 and, with x1
//!   fixed, 2.5e-7), more than `constr_viol_tol` = 1e-8. A smaller factor is not enough:
//!   an active inequality ends on its relaxed bound, and its complementarity against the
//!   true bound is multiplier × relaxation (the hops with foot clearance: 9.2e-6 at 1e-9).
//!   Hence [`IpoptOptions::bound_relax_factor`] is 0 unless set.
//! - For fixed variables (x_L = x_U, removed by `fixed_variable_treatment make_parameter`)
//!   it returns `mult_x_L` = `mult_x_U` = 0; [`recheck`] recomputes them.
//! - It reads `ipopt.opt` from the working directory unless `option_file_name` is set to
//!   `""`, and prints a banner unless `sb` is `yes` (both set here). A rejected option is
//!   explained on stdout even at `print_level` 0.
//! - It accepts the Hessian in the lower, the upper or a mix of both triangles (identical
//!   iterates with MUMPS); this backend still rejects entries above the diagonal, which
//!   the [`Nlp`](crate::solver::Nlp) contract excludes.
//! - MUMPS is not thread-safe (IPOPT's maintainers, coin-or/Ipopt#733; only 3.14 and later
//!   serialize MUMPS calls themselves), so solves are serialized by a process-wide lock.

mod callbacks;
pub mod error;
mod ffi;
pub mod options;
mod problem;
pub mod recheck;
mod solver;
pub mod status;

pub use error::IpoptError;
pub use options::{IpoptOptions, MuStrategy, OptionValue, RawOption};
pub use solver::{IpoptOutcome, IpoptSolver, solve_ipopt};
pub use status::{ApplicationReturnStatus, Verification, map_status};
