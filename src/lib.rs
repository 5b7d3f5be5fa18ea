//! # hopper
//!
//! Trajectory optimization of hops and flips for a planar two-link (RR) robot leg.
//!
//! The data flows one way, and each module knows nothing of those that use it:
//!
//! ```text
//! model   parameters, kinematics, M, C, f and their exact derivatives; actuations
//!  ├─> sim      implicit-Euler hybrid simulator; continuous RK4 replay
//!  └─> ocp      tasks, task files and schedules; transcriptions into a sparse NLP ─┐
//!                                                                                   ├─> nlp
//!      solver   interior point over the `Nlp` trait; IPOPT as a second backend ───┘   the NLP
//!                                                                                      trait and
//! io      solution JSON / CSV                            (uses model, ocp)             its result
//! replay  a plan's controls on the continuous leg        (uses io, sim, ocp)
//! plot    figures, animations, the report page, sweeps   (uses io, replay)
//! app     jobs: solve, simulate, verify, report, bench, multi-start, sweep (uses all)
//! ```
//!
//! `ocp` and `solver` meet only in `nlp`: the transcription implements the trait, the
//! solvers consume it. The `hopper` binary (`src/cli`) parses arguments, calls `app` and
//! prints.
//!
//! The model, the simulator and the optimization problem are those of the project's
//! PROBLEM.md: generalized coordinates `q = [x, y, θ1, θ2]` (centre of mass of link 1 in
//! metres, absolute link angles from +y in radians, counter-clockwise positive), state
//! `[q; q̇]`, controls `u = [τ1, τ2]` in N·m and contact force `λ = [λx, λy]` in N.
#![warn(missing_docs)]

pub mod app;
pub mod io;
pub mod model;
pub mod nlp;
pub mod ocp;
pub mod plot;
pub mod replay;
pub mod sim;
pub mod solver;
