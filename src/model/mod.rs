//! The planar RR leg model (in progress).
