//! # hopper
//!
//! Trajectory optimization of hops and flips for a planar two-link (RR) robot leg.
//!
//! The data flows one way, and each layer knows nothing of those above it:
//!
//! ```text
//! model  (parameters, kinematics, M, C, f and their exact derivatives)
//!   -> sim    (implicit-Euler hybrid simulator; continuous RK4 replay)
//!   -> ocp    (a task: knots, modes, reference, weights -> a sparse NLP)
//!   -> solver (interior point behind the `Nlp` trait; IPOPT as a second backend)
//!   -> io     (solution JSON / CSV)
//!   -> plot   (figures, animation, report)
//! ```
//!
//! The model, the simulator and the optimization problem are those of the project's
//! PROBLEM.md: generalized coordinates `q = [x, y, θ1, θ2]` (centre of mass of link 1 in
//! metres, absolute link angles from +y in radians, counter-clockwise positive), state
//! `[q; q̇]`, controls `u = [τ1, τ2]` in N·m and contact force `λ = [λx, λy]` in N.
#![warn(missing_docs)]

pub mod app;
pub mod bench;
pub mod io;
pub mod model;
pub mod ocp;
pub mod pipeline;
pub mod plot;
pub mod replay;
pub mod report;
pub mod sim;
pub mod solver;
pub mod verify;
