//! The primal-dual iterate of the interior-point method (and, with the same shape, a
//! search direction).

use super::algebra::{inf_norm, l1_norm};
use super::problem::Layout;

/// Primal-dual point: variables, slacks, constraint multipliers and bound multipliers.
///
/// Bound multipliers are stored compactly, one per finite bound, in the order of the
/// layout's index lists (`x_lower`, `x_upper`, `s_lower`, `s_upper`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Iterate {
    /// Variables x (n).
    pub x: Vec<f64>,
    /// Slacks s of the inequality rows (ns).
    pub s: Vec<f64>,
    /// Constraint multipliers y (m).
    pub y: Vec<f64>,
    /// Multipliers of the finite lower variable bounds.
    pub zl: Vec<f64>,
    /// Multipliers of the finite upper variable bounds.
    pub zu: Vec<f64>,
    /// Multipliers of the finite lower slack bounds.
    pub vl: Vec<f64>,
    /// Multipliers of the finite upper slack bounds.
    pub vu: Vec<f64>,
}

impl Iterate {
    /// A zero point of the layout's shape.
    pub fn zeros(layout: &Layout) -> Self {
        Self {
            x: vec![0.0; layout.n],
            s: vec![0.0; layout.ns()],
            y: vec![0.0; layout.m],
            zl: vec![0.0; layout.x_lower.len()],
            zu: vec![0.0; layout.x_upper.len()],
            vl: vec![0.0; layout.s_lower.len()],
            vu: vec![0.0; layout.s_upper.len()],
        }
    }

    /// `self.(x, s) = base.(x, s) + alpha · dir.(x, s)`.
    pub fn set_primal_step(&mut self, base: &Self, alpha: f64, dir: &Self) {
        axpy_into(&mut self.x, &base.x, alpha, &dir.x);
        axpy_into(&mut self.s, &base.s, alpha, &dir.s);
    }

    /// `self.y = base.y + alpha · dir.y`.
    pub fn set_y_step(&mut self, base: &Self, alpha: f64, dir: &Self) {
        axpy_into(&mut self.y, &base.y, alpha, &dir.y);
    }

    /// `self.(zl, zu, vl, vu) = base.(…) + alpha · dir.(…)`.
    pub fn set_bound_mult_step(&mut self, base: &Self, alpha: f64, dir: &Self) {
        axpy_into(&mut self.zl, &base.zl, alpha, &dir.zl);
        axpy_into(&mut self.zu, &base.zu, alpha, &dir.zu);
        axpy_into(&mut self.vl, &base.vl, alpha, &dir.vl);
        axpy_into(&mut self.vu, &base.vu, alpha, &dir.vu);
    }

    /// Copies every component of `other` (same shape) without allocating.
    pub fn copy_from(&mut self, other: &Self) {
        self.x.copy_from_slice(&other.x);
        self.s.copy_from_slice(&other.s);
        self.y.copy_from_slice(&other.y);
        self.zl.copy_from_slice(&other.zl);
        self.zu.copy_from_slice(&other.zu);
        self.vl.copy_from_slice(&other.vl);
        self.vu.copy_from_slice(&other.vu);
    }

    /// ‖(x, s)‖∞ of a direction.
    pub fn primal_inf_norm(&self) -> f64 {
        inf_norm(&self.x).max(inf_norm(&self.s))
    }

    /// Sum of the absolute values of all bound multipliers, and their count.
    pub fn bound_mult_l1(&self) -> (f64, usize) {
        let sum = l1_norm(&self.zl) + l1_norm(&self.zu) + l1_norm(&self.vl) + l1_norm(&self.vu);
        (sum, self.bound_count())
    }

    /// Number of finite bounds of variables and slacks (one multiplier each).
    pub fn bound_count(&self) -> usize {
        self.zl.len() + self.zu.len() + self.vl.len() + self.vu.len()
    }
}

fn axpy_into(out: &mut [f64], base: &[f64], alpha: f64, dir: &[f64]) {
    for ((o, b), d) in out.iter_mut().zip(base).zip(dir) {
        *o = b + alpha * d;
    }
}
