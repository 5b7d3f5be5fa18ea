//! Central finite differences of an `Nlp`, to check its exact derivatives in tests.

use hopper::solver::{Nlp, SparsityPattern};

/// The largest deviation found by [`check`], relative to max(1, |exact|) per entry.
#[derive(Debug, Clone, Copy)]
pub struct Deviation {
    /// ∇f against differences of f.
    pub gradient: f64,
    /// The Jacobian against differences of g.
    pub jacobian: f64,
    /// The Hessian of the Lagrangian against differences of σ∇f + Jᵀy.
    pub hessian: f64,
}

impl Deviation {
    /// The largest of the three.
    pub fn max(&self) -> f64 {
        self.gradient.max(self.jacobian).max(self.hessian)
    }
}

fn dense(pattern: &SparsityPattern, values: &[f64], rows: usize, cols: usize) -> Vec<Vec<f64>> {
    let mut matrix = vec![vec![0.0; cols]; rows];
    for ((&row, &col), &value) in pattern.rows.iter().zip(&pattern.cols).zip(values) {
        matrix[row][col] += value;
    }
    matrix
}

fn relative(exact: f64, approximate: f64) -> f64 {
    (exact - approximate).abs() / exact.abs().max(1.0)
}

fn gradient_of_lagrangian(nlp: &dyn Nlp, x: &[f64], sigma: f64, y: &[f64]) -> Vec<f64> {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let mut grad = vec![0.0; n];
    nlp.gradient(x, &mut grad).expect("gradient");
    grad.iter_mut().for_each(|value| *value *= sigma);
    let pattern = nlp.jacobian_structure();
    let mut values = vec![0.0; pattern.len()];
    nlp.jacobian_values(x, &mut values).expect("jacobian");
    let jacobian = dense(&pattern, &values, m, n);
    for (row, &yi) in jacobian.iter().zip(y) {
        for (gj, &jij) in grad.iter_mut().zip(row) {
            *gj += yi * jij;
        }
    }
    grad
}

/// Compares the exact derivatives of `nlp` at `x` with central differences of step
/// `step`, the Hessian with objective factor `sigma` and multipliers `y`.
pub fn check(nlp: &dyn Nlp, x: &[f64], sigma: f64, y: &[f64], step: f64) -> Deviation {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let mut gradient = vec![0.0; n];
    nlp.gradient(x, &mut gradient).expect("gradient");
    let jacobian_pattern = nlp.jacobian_structure();
    let mut values = vec![0.0; jacobian_pattern.len()];
    nlp.jacobian_values(x, &mut values).expect("jacobian");
    let jacobian = dense(&jacobian_pattern, &values, m, n);
    let hessian_pattern = nlp.hessian_structure();
    assert!(
        hessian_pattern
            .rows
            .iter()
            .zip(&hessian_pattern.cols)
            .all(|(row, col)| row >= col),
        "the Hessian pattern must be the lower triangle"
    );
    let mut values = vec![0.0; hessian_pattern.len()];
    nlp.hessian_values(x, sigma, y, &mut values)
        .expect("hessian");
    let lower = dense(&hessian_pattern, &values, n, n);
    let hessian = |i: usize, j: usize| if i >= j { lower[i][j] } else { lower[j][i] };

    let mut deviation = Deviation {
        gradient: 0.0,
        jacobian: 0.0,
        hessian: 0.0,
    };
    for j in 0..n {
        let mut plus = x.to_vec();
        let mut minus = x.to_vec();
        plus[j] += step;
        minus[j] -= step;
        let df = (nlp.objective(&plus).expect("objective")
            - nlp.objective(&minus).expect("objective"))
            / (2.0 * step);
        deviation.gradient = deviation.gradient.max(relative(gradient[j], df));

        let (mut g_plus, mut g_minus) = (vec![0.0; m], vec![0.0; m]);
        nlp.constraints(&plus, &mut g_plus).expect("constraints");
        nlp.constraints(&minus, &mut g_minus).expect("constraints");
        for i in 0..m {
            let dg = (g_plus[i] - g_minus[i]) / (2.0 * step);
            deviation.jacobian = deviation.jacobian.max(relative(jacobian[i][j], dg));
        }

        let l_plus = gradient_of_lagrangian(nlp, &plus, sigma, y);
        let l_minus = gradient_of_lagrangian(nlp, &minus, sigma, y);
        for i in 0..n {
            let dl = (l_plus[i] - l_minus[i]) / (2.0 * step);
            deviation.hessian = deviation.hessian.max(relative(hessian(i, j), dl));
        }
    }
    deviation
}
