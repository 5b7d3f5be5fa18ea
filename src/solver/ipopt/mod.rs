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
//! [`crate::solver::nlp`]: the same Lagrangian L = f + yᵀg − z_Lᵀ(x − x_L) + z_Uᵀ(x − x_U)
//! (IPOPT's `mult_g`, `mult_x_L`, `mult_x_U` are y, z_L, z_U without a change of sign),
//! 0-based (C style) triplets, the lower triangle of the Hessian, always exact second
//! derivatives. The patterns are read once per solve and copied into IPOPT on request.
//!
//! IPOPT's verdict is checked: the final point is evaluated again, unscaled, in this
//! crate's measures ([`verify`]), and the status is mapped as [`status`] documents.
//! Option choices that differ from IPOPT's defaults are listed in [`options`].

mod callbacks;
pub mod error;
mod ffi;
pub mod options;
mod problem;
mod solver;
pub mod status;
pub mod verify;

pub use error::IpoptError;
pub use options::{IpoptOptions, MuStrategy, OptionValue, RawOption};
pub use solver::{IpoptOutcome, IpoptSolver, solve_ipopt};
pub use status::{ApplicationReturnStatus, Verification, map_status};
