//! Where each knot's and step's variables sit in the NLP's decision vector.
//!
//! Stage-interleaved: `[x_0, u_0, λ_0, e_0, x_1, u_1, λ_1, e_1, …, x_{N−1}]`, so that every
//! step's variables are contiguous and the KKT matrix is banded in this order. `e_k` are a
//! transcription's extra variables of step k (none for implicit Euler; the collocation
//! state, accelerations and velocity correction of Hermite–Simpson, see
//! `ocp::constraints::hermite_simpson`).

use crate::model::{Control, Force, State};

/// Variables per step block before the extras: a state (8), controls (2), a contact force
/// (2).
pub const STAGE: usize = 12;

/// Index arithmetic of the decision vector for N knots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Number of knots N (≥ 2).
    pub knots: usize,
    /// Variables per step: [`STAGE`] plus the transcription's extras.
    pub stride: usize,
}

impl Layout {
    /// The layout of an N-knot problem without extra variables (implicit Euler).
    pub fn new(knots: usize) -> Self {
        Self::with_extras(knots, 0)
    }

    /// The layout of an N-knot problem with `extras` more variables per step.
    pub fn with_extras(knots: usize, extras: usize) -> Self {
        Self {
            knots,
            stride: STAGE + extras,
        }
    }

    /// Index of the first extra variable of step k.
    pub fn extra(&self, k: usize) -> usize {
        self.stride * k + STAGE
    }

    /// Number of steps N − 1.
    pub fn steps(&self) -> usize {
        self.knots - 1
    }

    /// Number of decision variables `stride (N − 1) + 8`.
    pub fn num_variables(&self) -> usize {
        self.stride * self.steps() + 8
    }

    /// Index of the first component of the state of knot k.
    pub fn x(&self, k: usize) -> usize {
        self.stride * k
    }

    /// Index of the first control of step k.
    pub fn u(&self, k: usize) -> usize {
        self.stride * k + 8
    }

    /// Index of λx of step k.
    pub fn lambda(&self, k: usize) -> usize {
        self.stride * k + 10
    }

    /// Global index of step variable `z` (see [`crate::model::step::var`]) of step k.
    pub fn step_var(&self, k: usize, z: usize) -> usize {
        match z {
            0..8 => self.x(k) + z,
            8..16 => self.x(k + 1) + z - 8,
            16..18 => self.u(k) + z - 16,
            _ => self.lambda(k) + z - 18,
        }
    }

    /// The state of knot k read from the decision vector `w`.
    pub fn state(&self, w: &[f64], k: usize) -> State {
        State::from_column_slice(&w[self.x(k)..self.x(k) + 8])
    }

    /// The controls of step k read from `w`.
    pub fn control(&self, w: &[f64], k: usize) -> Control {
        Control::from_column_slice(&w[self.u(k)..self.u(k) + 2])
    }

    /// The contact force of step k read from `w`.
    pub fn force(&self, w: &[f64], k: usize) -> Force {
        Force::from_column_slice(&w[self.lambda(k)..self.lambda(k) + 2])
    }

    /// Writes a trajectory into a decision vector of length [`num_variables`](Self::num_variables).
    pub fn pack(&self, x: &[State], u: &[Control], lambda: &[Force], w: &mut [f64]) {
        for (k, xk) in x.iter().enumerate() {
            w[self.x(k)..self.x(k) + 8].copy_from_slice(xk.as_slice());
        }
        for (k, uk) in u.iter().enumerate() {
            w[self.u(k)..self.u(k) + 2].copy_from_slice(uk.as_slice());
        }
        for (k, lk) in lambda.iter().enumerate() {
            w[self.lambda(k)..self.lambda(k) + 2].copy_from_slice(lk.as_slice());
        }
    }
}

/// Pushes the lower-triangle position of the symmetric entry `(i, j)`.
pub(crate) fn lower(i: usize, j: usize) -> (usize, usize) {
    if i >= j { (i, j) } else { (j, i) }
}
