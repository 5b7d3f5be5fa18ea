//! The implicit-Euler hybrid simulator (in progress).
