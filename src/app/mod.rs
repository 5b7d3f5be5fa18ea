//! The application's jobs, above every layer they combine; the CLI only parses arguments,
//! calls these and prints.
//!
//! - [`pipeline`]: solve a task into a solution file, simulate a task, replay a file's
//!   controls through the simulator.
//! - [`verify`]: re-check a solution file independently (`hopper verify`).
//! - [`html_report`]: solve, replay and write the HTML report (`hopper report`).
//! - [`bench`](mod@bench): solve-time tables and the scaling study (`hopper bench`).
//! - [`multistart`]: many starts in parallel, the best kept (`hopper solve --starts`).
//! - [`sweep`]: a grid of parameter values in parallel (`hopper sweep`).

pub mod bench;
pub mod html_report;
pub mod multistart;
pub mod pipeline;
pub mod sweep;
pub mod verify;
