//! Application jobs that run many solves: multi-start ([`multistart`]) and parameter
//! sweeps ([`sweep`]), in parallel over all cores.

pub mod multistart;
pub mod sweep;
