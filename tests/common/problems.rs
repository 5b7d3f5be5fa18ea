//! Small reference problems with exact derivatives, in the form of `hopper::solver::Nlp`,
//! shared by the tests of every NLP backend:
//!
//! - [`Hs071`]: Hock–Schittkowski 71, bounds, one inequality and one equality; f* = 17.0140173.
//! - [`Rosenbrock`]: the banana valley, unconstrained; minimum 0 at (1, 1).
//! - [`EqualityQp`]: a strictly convex QP with linear equalities, solvable by its KKT system.
//! - [`Infeasible`]: a disc and a half-plane that do not meet.
//! - wrappers: [`Duplicated`] (every sparse entry split in two, to test summation) and
//!   [`Failing`] (evaluations that fail or panic).

use hopper::solver::{EvalError, Nlp, SparsityPattern};
use std::borrow::Cow;

/// Every lower-triangle position (row ≥ col) of an n × n matrix, row by row.
fn dense_lower_triangle(n: usize) -> SparsityPattern {
    let mut pattern = SparsityPattern::with_capacity(n * (n + 1) / 2);
    for row in 0..n {
        for col in 0..=row {
            pattern.push(row, col);
        }
    }
    pattern
}

/// Index of (row, col), row ≥ col, in [`dense_lower_triangle`].
fn lower_index(row: usize, col: usize) -> usize {
    row * (row + 1) / 2 + col
}

/// Hock–Schittkowski problem 71 (the example of IPOPT's documentation):
///
/// ```text
///     min  x1 x4 (x1 + x2 + x3) + x3
///     s.t. x1 x2 x3 x4 ≥ 25
///          x1² + x2² + x3² + x4² = 40
///          1 ≤ x ≤ 5,       x⁰ = (1, 5, 5, 1)
/// ```
///
/// Optimum f* = 17.0140173 at x* ≈ (1, 4.7429996, 3.8211500, 1.3794083), with x1 on its
/// lower bound. With `fix_x1` the bounds of x1 are [1, 1]: the same optimum, with x1 a
/// fixed variable.
#[derive(Debug, Clone, Copy, Default)]
pub struct Hs071 {
    /// Fix x1 at 1 instead of bounding it by [1, 5].
    pub fix_x1: bool,
}

impl Hs071 {
    /// The known optimal objective value.
    pub const OPTIMAL_OBJECTIVE: f64 = 17.014_017_3;
    /// The known optimum (to 8 digits).
    pub const OPTIMAL_X: [f64; 4] = [1.0, 4.742_999_6, 3.821_150_0, 1.379_408_3];
}

impl Nlp for Hs071 {
    fn num_variables(&self) -> usize {
        4
    }

    fn num_constraints(&self) -> usize {
        2
    }

    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(1.0);
        upper.fill(5.0);
        if self.fix_x1 {
            upper[0] = 1.0;
        }
    }

    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&[25.0, 40.0]);
        upper.copy_from_slice(&[f64::INFINITY, 40.0]);
    }

    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[1.0, 5.0, 5.0, 1.0]);
    }

    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }

    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        grad[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
        grad[1] = x[0] * x[3];
        grad[2] = x[0] * x[3] + 1.0;
        grad[3] = x[0] * (x[0] + x[1] + x[2]);
        Ok(())
    }

    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[0] * x[1] * x[2] * x[3];
        g[1] = x.iter().map(|xi| xi * xi).sum();
        Ok(())
    }

    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let mut pattern = SparsityPattern::with_capacity(8);
            for row in 0..2 {
                for col in 0..4 {
                    pattern.push(row, col);
                }
            }
            pattern
        })
    }

    fn jacobian_values(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        values[0] = x[1] * x[2] * x[3];
        values[1] = x[0] * x[2] * x[3];
        values[2] = x[0] * x[1] * x[3];
        values[3] = x[0] * x[1] * x[2];
        for col in 0..4 {
            values[4 + col] = 2.0 * x[col];
        }
        Ok(())
    }

    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned(dense_lower_triangle(4))
    }

    fn hessian_values(
        &self,
        x: &[f64],
        objective_factor: f64,
        y: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let s = objective_factor;
        let h = lower_index;
        values.fill(0.0);
        // σ ∇²f
        values[h(0, 0)] += s * 2.0 * x[3];
        values[h(1, 0)] += s * x[3];
        values[h(2, 0)] += s * x[3];
        values[h(3, 0)] += s * (2.0 * x[0] + x[1] + x[2]);
        values[h(3, 1)] += s * x[0];
        values[h(3, 2)] += s * x[0];
        // y₀ ∇²(x1 x2 x3 x4)
        values[h(1, 0)] += y[0] * x[2] * x[3];
        values[h(2, 0)] += y[0] * x[1] * x[3];
        values[h(2, 1)] += y[0] * x[0] * x[3];
        values[h(3, 0)] += y[0] * x[1] * x[2];
        values[h(3, 1)] += y[0] * x[0] * x[2];
        values[h(3, 2)] += y[0] * x[0] * x[1];
        // y₁ ∇²(Σ xᵢ²)
        for i in 0..4 {
            values[h(i, i)] += y[1] * 2.0;
        }
        Ok(())
    }
}

/// The Rosenbrock function f = (1 − x1)² + 100 (x2 − x1²)², no constraints, from the
/// classic start (−1.2, 1). Minimum f = 0 at (1, 1).
#[derive(Debug, Clone, Copy, Default)]
pub struct Rosenbrock;

impl Nlp for Rosenbrock {
    fn num_variables(&self) -> usize {
        2
    }

    fn num_constraints(&self) -> usize {
        0
    }

    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(f64::NEG_INFINITY);
        upper.fill(f64::INFINITY);
    }

    fn constraint_bounds(&self, _lower: &mut [f64], _upper: &mut [f64]) {}

    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[-1.2, 1.0]);
    }

    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        Ok((1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2))
    }

    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        let valley = x[1] - x[0] * x[0];
        grad[0] = -2.0 * (1.0 - x[0]) - 400.0 * x[0] * valley;
        grad[1] = 200.0 * valley;
        Ok(())
    }

    fn constraints(&self, _x: &[f64], _g: &mut [f64]) -> Result<(), EvalError> {
        Ok(())
    }

    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned(SparsityPattern::default())
    }

    fn jacobian_values(&self, _x: &[f64], _values: &mut [f64]) -> Result<(), EvalError> {
        Ok(())
    }

    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned(dense_lower_triangle(2))
    }

    fn hessian_values(
        &self,
        x: &[f64],
        objective_factor: f64,
        _y: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        values[0] = objective_factor * (2.0 - 400.0 * x[1] + 1200.0 * x[0] * x[0]);
        values[1] = objective_factor * (-400.0 * x[0]);
        values[2] = objective_factor * 200.0;
        Ok(())
    }
}

/// The QP `min ½ xᵀP x + qᵀx  s.t.  A x = b` with P symmetric positive definite and A of
/// full row rank, so that its unique solution is that of the KKT system
/// `[P Aᵀ; A 0] [x; y] = [−q; b]` (y in the sign convention L = f + yᵀ(Ax − b)).
/// Only the nonzeros of P (lower triangle) and A are in the patterns.
#[derive(Debug, Clone, PartialEq)]
pub struct EqualityQp {
    /// P, dense, n × n, symmetric.
    pub p: Vec<Vec<f64>>,
    /// q (n).
    pub q: Vec<f64>,
    /// A, dense, m × n.
    pub a: Vec<Vec<f64>>,
    /// b (m).
    pub b: Vec<f64>,
    /// The initial point (n).
    pub start: Vec<f64>,
}

impl EqualityQp {
    /// A fixed instance with n = 5, m = 2: P diagonally dominant with off-diagonal
    /// couplings, A with one structural zero.
    pub fn example() -> Self {
        Self {
            p: vec![
                vec![4.0, 1.0, 0.0, 0.5, 0.0],
                vec![1.0, 5.0, 1.0, 0.0, 0.0],
                vec![0.0, 1.0, 6.0, 1.0, 0.5],
                vec![0.5, 0.0, 1.0, 3.0, 1.0],
                vec![0.0, 0.0, 0.5, 1.0, 4.0],
            ],
            q: vec![1.0, -2.0, 0.5, 3.0, -1.0],
            a: vec![
                vec![1.0, 1.0, 1.0, 1.0, 1.0],
                vec![1.0, -1.0, 2.0, 0.0, 3.0],
            ],
            b: vec![1.0, 2.0],
            start: vec![0.0; 5],
        }
    }

    fn n(&self) -> usize {
        self.q.len()
    }
}

impl Nlp for EqualityQp {
    fn num_variables(&self) -> usize {
        self.n()
    }

    fn num_constraints(&self) -> usize {
        self.b.len()
    }

    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(f64::NEG_INFINITY);
        upper.fill(f64::INFINITY);
    }

    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&self.b);
        upper.copy_from_slice(&self.b);
    }

    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.start);
    }

    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        let mut value = 0.0;
        for (i, row) in self.p.iter().enumerate() {
            let px: f64 = row.iter().zip(x).map(|(pij, xj)| pij * xj).sum();
            value += 0.5 * x[i] * px + self.q[i] * x[i];
        }
        Ok(value)
    }

    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        for (i, row) in self.p.iter().enumerate() {
            grad[i] = row.iter().zip(x).map(|(pij, xj)| pij * xj).sum::<f64>() + self.q[i];
        }
        Ok(())
    }

    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        for (gi, row) in g.iter_mut().zip(&self.a) {
            *gi = row.iter().zip(x).map(|(aij, xj)| aij * xj).sum();
        }
        Ok(())
    }

    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let mut pattern = SparsityPattern::default();
            for (i, row) in self.a.iter().enumerate() {
                for (j, &aij) in row.iter().enumerate() {
                    if aij != 0.0 {
                        pattern.push(i, j);
                    }
                }
            }
            pattern
        })
    }

    fn jacobian_values(&self, _x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        let nonzeros = self.a.iter().flatten().filter(|&&aij| aij != 0.0);
        for (value, &aij) in values.iter_mut().zip(nonzeros) {
            *value = aij;
        }
        Ok(())
    }

    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let mut pattern = SparsityPattern::default();
            for (i, row) in self.p.iter().enumerate() {
                for (j, &pij) in row.iter().enumerate().take(i + 1) {
                    if pij != 0.0 {
                        pattern.push(i, j);
                    }
                }
            }
            pattern
        })
    }

    fn hessian_values(
        &self,
        _x: &[f64],
        objective_factor: f64,
        _y: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let lower = self
            .p
            .iter()
            .enumerate()
            .flat_map(|(i, row)| row.iter().take(i + 1))
            .filter(|&&pij| pij != 0.0);
        for (value, &pij) in values.iter_mut().zip(lower) {
            *value = objective_factor * pij;
        }
        Ok(())
    }
}

/// Two constraints that cannot hold together: the unit disc x1² + x2² ≤ 1 and the half
/// plane x1 + x2 ≥ 3 (its nearest point is at distance 3/√2 − 1 ≈ 1.12 from the disc).
/// Objective (x1 − 2)² + (x2 − 2)², start (0.5, 0).
#[derive(Debug, Clone, Copy, Default)]
pub struct Infeasible;

impl Nlp for Infeasible {
    fn num_variables(&self) -> usize {
        2
    }

    fn num_constraints(&self) -> usize {
        2
    }

    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(f64::NEG_INFINITY);
        upper.fill(f64::INFINITY);
    }

    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&[f64::NEG_INFINITY, 3.0]);
        upper.copy_from_slice(&[1.0, f64::INFINITY]);
    }

    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[0.5, 0.0]);
    }

    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        Ok((x[0] - 2.0).powi(2) + (x[1] - 2.0).powi(2))
    }

    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        grad[0] = 2.0 * (x[0] - 2.0);
        grad[1] = 2.0 * (x[1] - 2.0);
        Ok(())
    }

    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[0] * x[0] + x[1] * x[1];
        g[1] = x[0] + x[1];
        Ok(())
    }

    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let mut pattern = SparsityPattern::with_capacity(4);
            for (row, col) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                pattern.push(row, col);
            }
            pattern
        })
    }

    fn jacobian_values(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        values.copy_from_slice(&[2.0 * x[0], 2.0 * x[1], 1.0, 1.0]);
        Ok(())
    }

    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned({
            let mut pattern = SparsityPattern::with_capacity(2);
            pattern.push(0, 0);
            pattern.push(1, 1);
            pattern
        })
    }

    fn hessian_values(
        &self,
        _x: &[f64],
        objective_factor: f64,
        y: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let diagonal = 2.0 * objective_factor + 2.0 * y[0];
        values.fill(diagonal);
        Ok(())
    }
}

/// `inner` with every Jacobian and Hessian entry given twice, each time with half its
/// value: the same problem under the convention that entries at one position are summed.
#[derive(Debug, Clone)]
pub struct Duplicated<P> {
    /// The problem wrapped.
    pub inner: P,
}

fn doubled(pattern: SparsityPattern) -> SparsityPattern {
    let mut twice = SparsityPattern::with_capacity(2 * pattern.len());
    for _ in 0..2 {
        for (&row, &col) in pattern.rows.iter().zip(&pattern.cols) {
            twice.push(row, col);
        }
    }
    twice
}

fn halve_into_both(values: &mut [f64]) {
    let (first, second) = values.split_at_mut(values.len() / 2);
    for (a, b) in first.iter_mut().zip(second) {
        *a *= 0.5;
        *b = *a;
    }
}

impl<P: Nlp> Nlp for Duplicated<P> {
    fn num_variables(&self) -> usize {
        self.inner.num_variables()
    }
    fn num_constraints(&self) -> usize {
        self.inner.num_constraints()
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.inner.variable_bounds(lower, upper);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.inner.constraint_bounds(lower, upper);
    }
    fn initial_point(&self, x: &mut [f64]) {
        self.inner.initial_point(x);
    }
    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        self.inner.objective(x)
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        self.inner.gradient(x, grad)
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        self.inner.constraints(x, g)
    }
    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned(doubled(self.inner.jacobian_structure().into_owned()))
    }
    fn jacobian_values(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        let half = values.len() / 2;
        self.inner.jacobian_values(x, &mut values[..half])?;
        halve_into_both(values);
        Ok(())
    }
    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned(doubled(self.inner.hessian_structure().into_owned()))
    }
    fn hessian_values(
        &self,
        x: &[f64],
        objective_factor: f64,
        y: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let half = values.len() / 2;
        self.inner
            .hessian_values(x, objective_factor, y, &mut values[..half])?;
        halve_into_both(values);
        Ok(())
    }
}

/// How a [`Failing`] problem fails.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// The objective returns an `EvalError` at every point.
    ObjectiveEverywhere,
    /// The gradient panics at every point.
    GradientPanics,
    /// Every evaluation returns an `EvalError` where x₀ > `limit`, so a solution beyond
    /// it cannot be reached.
    Beyond {
        /// The largest x₀ at which the problem can be evaluated.
        limit: f64,
    },
}

/// `inner`, with evaluations that fail as `failure` says.
#[derive(Debug, Clone)]
pub struct Failing<P> {
    /// The problem wrapped.
    pub inner: P,
    /// How it fails.
    pub failure: Failure,
}

impl<P> Failing<P> {
    fn check(&self, x: &[f64]) -> Result<(), EvalError> {
        match self.failure {
            Failure::Beyond { limit } if x[0] > limit => Err(EvalError(format!(
                "x0 = {} is beyond the domain limit {limit}",
                x[0]
            ))),
            _ => Ok(()),
        }
    }
}

impl<P: Nlp> Nlp for Failing<P> {
    fn num_variables(&self) -> usize {
        self.inner.num_variables()
    }
    fn num_constraints(&self) -> usize {
        self.inner.num_constraints()
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.inner.variable_bounds(lower, upper);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.inner.constraint_bounds(lower, upper);
    }
    fn initial_point(&self, x: &mut [f64]) {
        self.inner.initial_point(x);
    }
    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        if self.failure == Failure::ObjectiveEverywhere {
            return Err(EvalError("the objective is undefined here".to_string()));
        }
        self.check(x)?;
        self.inner.objective(x)
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        if self.failure == Failure::GradientPanics {
            panic!("a gradient that panics");
        }
        self.check(x)?;
        self.inner.gradient(x, grad)
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        self.check(x)?;
        self.inner.constraints(x, g)
    }
    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        self.inner.jacobian_structure()
    }
    fn jacobian_values(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        self.check(x)?;
        self.inner.jacobian_values(x, values)
    }
    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        self.inner.hessian_structure()
    }
    fn hessian_values(
        &self,
        x: &[f64],
        objective_factor: f64,
        y: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        self.check(x)?;
        self.inner.hessian_values(x, objective_factor, y, values)
    }
}
