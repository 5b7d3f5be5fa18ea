//! A stage-structured optimal-control test problem: swing-up of a damped pendulum by
//! implicit Euler over N knots, written against the `Nlp` trait only.
//!
//! Knot k has (θ_k, ω_k) (rad, rad/s), step k has the torque u_k (N·m, |u| ≤ u_max).
//! Variables are ordered per stage: [θ0, ω0, u0, θ1, ω1, u1, …, θ_{N−1}, ω_{N−1}].
//!
//! ```text
//!   minimize   Σ_k ½ h u_k²  + Σ_k ½ h q ω_k²
//!   subject to θ_{k+1} − θ_k − h ω_{k+1} = 0
//!              ω_{k+1} − ω_k − h (u_k − a sin θ_{k+1} − b ω_{k+1}) = 0
//!              θ_0 = 0, ω_0 = 0, θ_{N−1} = π, ω_{N−1} = 0
//! ```
#![allow(dead_code)]

use hopper::solver::{EvalError, Nlp, SparsityPattern};
use std::borrow::Cow;

/// The pendulum swing-up problem.
#[derive(Debug, Clone)]
pub struct Pendulum {
    /// Number of knots N.
    pub knots: usize,
    /// Time step h = T / (N − 1) in s.
    pub h: f64,
    /// g / l in 1/s².
    pub a: f64,
    /// Damping in 1/s.
    pub b: f64,
    /// Weight of the velocity cost.
    pub q: f64,
    /// Torque limit in N·m.
    pub u_max: f64,
}

impl Pendulum {
    /// Swing-up in `horizon` seconds over `knots` knots.
    pub fn new(knots: usize, horizon: f64) -> Self {
        Self {
            knots,
            h: horizon / (knots - 1) as f64,
            a: 9.81,
            b: 0.1,
            q: 0.01,
            u_max: 4.0,
        }
    }

    fn th(&self, k: usize) -> usize {
        3 * k
    }
    fn om(&self, k: usize) -> usize {
        3 * k + 1
    }
    fn u(&self, k: usize) -> usize {
        3 * k + 2
    }
    /// Number of steps N − 1.
    pub fn steps(&self) -> usize {
        self.knots - 1
    }
}

impl Nlp for Pendulum {
    fn num_variables(&self) -> usize {
        3 * self.knots - 1
    }
    fn num_constraints(&self) -> usize {
        2 * self.steps() + 4
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(f64::NEG_INFINITY);
        upper.fill(f64::INFINITY);
        for k in 0..self.steps() {
            lower[self.u(k)] = -self.u_max;
            upper[self.u(k)] = self.u_max;
        }
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(0.0);
        upper.fill(0.0);
        let m = self.num_constraints();
        lower[m - 2] = std::f64::consts::PI;
        upper[m - 2] = std::f64::consts::PI;
    }
    fn initial_point(&self, x: &mut [f64]) {
        let n = self.knots;
        let t = self.h * (n - 1) as f64;
        for k in 0..n {
            let s = k as f64 / (n - 1) as f64;
            x[self.th(k)] = std::f64::consts::PI * s;
            x[self.om(k)] = std::f64::consts::PI / t;
            if k + 1 < n {
                x[self.u(k)] = 0.0;
            }
        }
    }
    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        let mut f = 0.0;
        for k in 0..self.steps() {
            f += 0.5 * self.h * x[self.u(k)].powi(2);
        }
        for k in 0..self.knots {
            f += 0.5 * self.h * self.q * x[self.om(k)].powi(2);
        }
        Ok(f)
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        grad.fill(0.0);
        for k in 0..self.steps() {
            grad[self.u(k)] = self.h * x[self.u(k)];
        }
        for k in 0..self.knots {
            grad[self.om(k)] = self.h * self.q * x[self.om(k)];
        }
        Ok(())
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        let h = self.h;
        for k in 0..self.steps() {
            let (t0, w0, u) = (x[self.th(k)], x[self.om(k)], x[self.u(k)]);
            let (t1, w1) = (x[self.th(k + 1)], x[self.om(k + 1)]);
            g[2 * k] = t1 - t0 - h * w1;
            g[2 * k + 1] = w1 - w0 - h * (u - self.a * t1.sin() - self.b * w1);
        }
        let m = self.num_constraints();
        g[m - 4] = x[self.th(0)];
        g[m - 3] = x[self.om(0)];
        g[m - 2] = x[self.th(self.knots - 1)];
        g[m - 1] = x[self.om(self.knots - 1)];
        Ok(())
    }
    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let mut p = SparsityPattern::with_capacity(7 * self.steps() + 4);
            for k in 0..self.steps() {
                let r = 2 * k;
                p.push(r, self.th(k + 1));
                p.push(r, self.th(k));
                p.push(r, self.om(k + 1));
                p.push(r + 1, self.om(k + 1));
                p.push(r + 1, self.om(k));
                p.push(r + 1, self.u(k));
                p.push(r + 1, self.th(k + 1));
            }
            let m = self.num_constraints();
            p.push(m - 4, self.th(0));
            p.push(m - 3, self.om(0));
            p.push(m - 2, self.th(self.knots - 1));
            p.push(m - 1, self.om(self.knots - 1));
            p
        })
    }
    fn jacobian_values(&self, x: &[f64], v: &mut [f64]) -> Result<(), EvalError> {
        let h = self.h;
        let mut i = 0;
        for k in 0..self.steps() {
            let t1 = x[self.th(k + 1)];
            v[i] = 1.0;
            v[i + 1] = -1.0;
            v[i + 2] = -h;
            v[i + 3] = 1.0 + h * self.b;
            v[i + 4] = -1.0;
            v[i + 5] = -h;
            v[i + 6] = h * self.a * t1.cos();
            i += 7;
        }
        v[i..i + 4].fill(1.0);
        Ok(())
    }
    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let mut p = SparsityPattern::with_capacity(2 * self.knots + self.steps());
            for k in 0..self.steps() {
                p.push(self.u(k), self.u(k));
            }
            for k in 0..self.knots {
                p.push(self.om(k), self.om(k));
            }
            for k in 0..self.steps() {
                p.push(self.th(k + 1), self.th(k + 1));
            }
            p
        })
    }
    fn hessian_values(
        &self,
        x: &[f64],
        sigma: f64,
        y: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        let h = self.h;
        let mut i = 0;
        for _ in 0..self.steps() {
            v[i] = sigma * h;
            i += 1;
        }
        for _ in 0..self.knots {
            v[i] = sigma * h * self.q;
            i += 1;
        }
        for k in 0..self.steps() {
            let t1 = x[self.th(k + 1)];
            v[i] = -y[2 * k + 1] * h * self.a * t1.sin();
            i += 1;
        }
        Ok(())
    }
}
