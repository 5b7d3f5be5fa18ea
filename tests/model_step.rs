//! Exact derivatives of the implicit-Euler step and of the contact conditions against
//! central finite differences at random points, and their sparsity patterns.

#![allow(clippy::needless_range_loop)]

use hopper::model::contact::{pin_jacobian, pin_residual, pin_weighted_hessian};
use hopper::model::step::{
    ImplicitEuler, STEP_VARS, StepPoint, Transcription, jacobian_pattern, var,
};
use hopper::model::{Actuation, Control, Force, Params, State};
use nalgebra::{SVector, Vector2};
use proptest::prelude::*;

type Z = SVector<f64, STEP_VARS>;

fn split(z: &Z) -> (State, State, Control, Force) {
    (
        z.fixed_rows::<8>(var::XK).into(),
        z.fixed_rows::<8>(var::XK1).into(),
        z.fixed_rows::<2>(var::U).into(),
        z.fixed_rows::<2>(var::LAMBDA).into(),
    )
}

fn residual(scheme: &ImplicitEuler, z: &Z) -> State {
    let (x, x1, u, l) = split(z);
    scheme.residual(&StepPoint {
        x: &x,
        x_next: &x1,
        u: &u,
        lambda: &l,
    })
}

fn z_strategy() -> impl Strategy<Value = Z> {
    prop::collection::vec(-3.0..3.0f64, STEP_VARS).prop_map(|v| {
        let mut z = Z::from_column_slice(&v);
        z[var::LAMBDA] *= 10.0;
        z[var::LAMBDA + 1] *= 10.0;
        z
    })
}

const EPS: f64 = 1e-6;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn step_jacobian_matches_finite_differences(
        z in z_strategy(), h in 0.001..0.05f64, actuation in prop::sample::select(Actuation::ALL.to_vec()),
    ) {
        let p = Params::default().with_time_step(h);
        let scheme = ImplicitEuler::new(&p, actuation);
        let (x, x1, u, l) = split(&z);
        let jac = scheme.jacobian(&StepPoint { x: &x, x_next: &x1, u: &u, lambda: &l });
        let pattern = jacobian_pattern(&actuation.input_matrix());
        for j in 0..STEP_VARS {
            let mut zp = z;
            let mut zm = z;
            zp[j] += EPS;
            zm[j] -= EPS;
            let fd = (residual(&scheme, &zp) - residual(&scheme, &zm)) / (2.0 * EPS);
            for i in 0..8 {
                prop_assert!((fd[i] - jac[(i, j)]).abs() < 1e-7, "∂r{i}/∂z{j}: fd {} exact {}", fd[i], jac[(i, j)]);
                if !pattern.contains(&(i, j)) {
                    prop_assert!(fd[i].abs() < 1e-9 && jac[(i, j)] == 0.0, "({i},{j}) outside the pattern is nonzero");
                }
            }
        }
    }

    #[test]
    fn step_hessian_matches_finite_differences_and_its_pattern(
        z in z_strategy(), y in prop::array::uniform8(-2.0..2.0f64), h in 0.001..0.05f64,
        actuation in prop::sample::select(Actuation::ALL.to_vec()),
    ) {
        let p = Params::default().with_time_step(h);
        let scheme = ImplicitEuler::new(&p, actuation);
        let y = State::from(y);
        let (x, x1, u, l) = split(&z);
        let hess = scheme.weighted_hessian(&StepPoint { x: &x, x_next: &x1, u: &u, lambda: &l }, &y);
        let grad = |z: &Z| {
            let (x, x1, u, l) = split(z);
            scheme.jacobian(&StepPoint { x: &x, x_next: &x1, u: &u, lambda: &l }).transpose() * y
        };
        let pattern = scheme.hessian_pattern();
        for j in 0..STEP_VARS {
            let mut zp = z;
            let mut zm = z;
            zp[j] += EPS;
            zm[j] -= EPS;
            let fd = (grad(&zp) - grad(&zm)) / (2.0 * EPS);
            for i in 0..STEP_VARS {
                prop_assert!((fd[i] - hess[(i, j)]).abs() < 1e-6, "H[{i},{j}]: fd {} exact {}", fd[i], hess[(i, j)]);
                prop_assert_eq!(hess[(i, j)], hess[(j, i)]);
                let (r, c) = if i >= j { (i, j) } else { (j, i) };
                if fd[i].abs() > 1e-9 {
                    prop_assert!(pattern.contains(&(r, c)), "nonzero ({r},{c}) missing from the pattern");
                }
                if !pattern.contains(&(r, c)) {
                    prop_assert_eq!(hess[(i, j)], 0.0);
                }
            }
        }
    }

    #[test]
    fn contact_derivatives_match_finite_differences(z in z_strategy(), mu in prop::array::uniform2(-5.0..5.0f64)) {
        let p = Params { l1: 1.3, ..Params::default() };
        let (x, x1, _, _) = split(&z);
        let mu = Vector2::from(mu);
        let jac = pin_jacobian(&p, &x, &x1);
        let c = |z: &Z| { let (x, x1, _, _) = split(z); pin_residual(&p, &x, &x1) };
        let g = |z: &Z| { let (x, x1, _, _) = split(z); pin_jacobian(&p, &x, &x1).transpose() * mu };
        let (h_k, h_k1) = pin_weighted_hessian(&p, &x, &x1, &mu);
        for j in 0..STEP_VARS {
            let mut zp = z;
            let mut zm = z;
            zp[j] += EPS;
            zm[j] -= EPS;
            let fd = (c(&zp) - c(&zm)) / (2.0 * EPS);
            for i in 0..2 {
                prop_assert!((fd[i] - jac[(i, j)]).abs() < 1e-8);
            }
            let fdh = (g(&zp) - g(&zm)) / (2.0 * EPS);
            for i in 0..STEP_VARS {
                let exact = match (i, j) {
                    (a, b) if a == b && a == var::XK + 2 => h_k,
                    (a, b) if a == b && a == var::THETA1_NEXT => h_k1,
                    _ => 0.0,
                };
                prop_assert!((fdh[i] - exact).abs() < 1e-7, "contact H[{i},{j}] fd {} exact {exact}", fdh[i]);
            }
        }
    }
}
