//! Trajectory optimization problems (in progress).
