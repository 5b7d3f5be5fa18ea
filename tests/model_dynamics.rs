//! The closed-form M(q) and C(q, q̇) against automatic differentiation of the Lagrangian
//! written directly from PROBLEM.md §1, plus the basic properties of M.

#![allow(clippy::needless_range_loop)]

use approx::assert_relative_eq;
use hopper::model::dynamics::{
    Coefficients, Trig, accelerations, bias, contact_generalized_force, mass_matrix,
};
use hopper::model::{Actuation, Control, Force, Params, State, kinematics, quantities};
use nalgebra::{SVector, Vector2, Vector4};
use num_dual::{Dual2SVec64, DualNum, hessian};
use proptest::prelude::*;

/// L = T − V with T and V exactly as PROBLEM.md §1 writes them (velocities of the link
/// centres by hand from their positions), over z = [q; q̇].
fn lagrangian<D: DualNum<Primitive = f64> + Copy>(p: &Params, z: &SVector<D, 8>) -> D {
    let (a, b) = (0.5 * p.l1, 0.5 * p.l2);
    let (x, y, t1, t2) = (z[0], z[1], z[2], z[3]);
    let (xd, yd, w1, w2) = (z[4], z[5], z[6], z[7]);
    // p2 = (x − a sin θ1 − b sin θ2, y + a cos θ1 + b cos θ2)
    let p2y = y + t1.cos() * a + t2.cos() * b;
    let p2xd = xd - t1.cos() * w1 * a - t2.cos() * w2 * b;
    let p2yd = yd - t1.sin() * w1 * a - t2.sin() * w2 * b;
    let kinetic = (xd * xd + yd * yd) * (0.5 * p.m1)
        + w1 * w1 * (0.5 * p.i1)
        + (p2xd * p2xd + p2yd * p2yd) * (0.5 * p.m2)
        + w2 * w2 * (0.5 * p.i2);
    let potential = y * (p.m1 * p.g) + p2y * (p.m2 * p.g);
    let _ = x;
    kinetic - potential
}

fn params_strategy() -> impl Strategy<Value = Params> {
    (
        0.2..3.0f64,
        0.2..3.0f64,
        0.3..2.0f64,
        0.3..2.0f64,
        0.5..2.0f64,
        0.5..2.0f64,
    )
        .prop_map(|(m1, m2, l1, l2, f1, f2)| Params {
            m1,
            m2,
            l1,
            l2,
            i1: f1 * m1 * l1 * l1 / 12.0,
            i2: f2 * m2 * l2 * l2 / 12.0,
            g: 9.81,
            h: 0.01,
        })
}

fn state_strategy() -> impl Strategy<Value = State> {
    prop::array::uniform8(-4.0..4.0f64).prop_map(State::from)
}

proptest! {
    #[test]
    fn mass_matrix_is_symmetric_positive_definite(p in params_strategy(), x in state_strategy()) {
        let m = mass_matrix(&Coefficients::new(&p), &Trig::new(x[2], x[3]));
        prop_assert!((m - m.transpose()).abs().max() == 0.0);
        let eig = m.symmetric_eigenvalues();
        prop_assert!(eig.min() > 0.0, "eigenvalues {eig}");
    }

    #[test]
    fn mass_matrix_and_bias_match_the_lagrangian(p in params_strategy(), x in state_strategy()) {
        let (_, grad, hess) = hessian(|z: SVector<Dual2SVec64<8>, 8>| lagrangian(&p, &z), &x);
        let k = Coefficients::new(&p);
        let t = Trig::new(x[2], x[3]);
        let m = mass_matrix(&k, &t);
        let c = bias(&k, &t, x[6], x[7]);
        let v = Vector4::new(x[4], x[5], x[6], x[7]);
        for i in 0..4 {
            // C_i = Σ_j ∂²L/∂q̇_i∂q_j q̇_j − ∂L/∂q_i
            let mut c_ad = -grad[i];
            for j in 0..4 {
                prop_assert!((m[(i, j)] - hess[(4 + i, 4 + j)]).abs() < 1e-12);
                c_ad += hess[(4 + i, j)] * v[j];
            }
            prop_assert!((c[i] - c_ad).abs() < 1e-10 * (1.0 + c_ad.abs()), "C[{i}] {} vs {}", c[i], c_ad);
        }
    }

    #[test]
    fn accelerations_satisfy_the_equations_of_motion(
        p in params_strategy(), x in state_strategy(),
        u in prop::array::uniform2(-10.0..10.0f64), l in prop::array::uniform2(-30.0..30.0f64),
    ) {
        let (u, l) = (Control::from(u), Force::from(l));
        let qdd = accelerations(&p, Actuation::Seed, &x, &u, &l).ok_or_else(|| TestCaseError::fail("singular M"))?;
        let k = Coefficients::new(&p);
        let t = Trig::new(x[2], x[3]);
        let lhs = mass_matrix(&k, &t) * qdd + bias(&k, &t, x[6], x[7]);
        let rhs = Actuation::Seed.input_matrix() * u + contact_generalized_force(&k, &t, &l);
        prop_assert!((lhs - rhs).abs().max() < 1e-9);
        // J_fᵀλ through the kinematics module
        let q = Vector4::new(x[0], x[1], x[2], x[3]);
        let jf = kinematics::foot_jacobian(&p, &q);
        prop_assert!((jf.transpose() * l - contact_generalized_force(&k, &t, &l)).abs().max() < 1e-12);
    }

    #[test]
    fn kinetic_energy_is_half_qdot_m_qdot_of_the_lagrangian(p in params_strategy(), x in state_strategy()) {
        // T = L + V with V from the kinematics
        let l = lagrangian(&p, &x);
        let e = quantities::kinetic_energy(&p, &x) - quantities::potential_energy(&p, &x);
        prop_assert!((l - e).abs() < 1e-10 * (1.0 + l.abs()));
    }
}

#[test]
fn kinematics_of_the_default_leg() {
    let p = Params::default();
    // x_init of PROBLEM.md §5: the foot at the origin, knee bent towards −x.
    let s = std::f64::consts::FRAC_PI_4;
    let q = Vector4::new(-0.5 * s.sin(), 0.5 * s.cos(), s, -s);
    let foot = kinematics::foot(&p, &q);
    assert!(foot.norm() < 1e-15, "foot {foot}");
    let knee = kinematics::knee(&p, &q);
    assert_relative_eq!(knee, Vector2::new(-s.sin(), s.cos()), epsilon = 1e-15);
    let hip = kinematics::hip(&p, &q);
    // link 2 leans back to +x from the knee at θ2 = −π/4
    assert_relative_eq!(hip, Vector2::new(0.0, 2.0 * s.cos()), epsilon = 1e-15);
    // foot Jacobian equals the finite difference of the foot position
    let eps = 1e-6;
    let jf = kinematics::foot_jacobian(&p, &q);
    for j in 0..4 {
        let mut qp = q;
        let mut qm = q;
        qp[j] += eps;
        qm[j] -= eps;
        let d = (kinematics::foot(&p, &qp) - kinematics::foot(&p, &qm)) / (2.0 * eps);
        assert_relative_eq!(d, jf.column(j).into_owned(), epsilon = 1e-9);
    }
}

#[test]
fn invalid_parameters_are_named() {
    let p = Params {
        m2: 0.0,
        ..Params::default()
    };
    let err = p.validate().expect_err("zero mass must be rejected");
    assert!(err.to_string().contains("m2"), "{err}");
    let p = Params {
        h: f64::NAN,
        ..Params::default()
    };
    assert!(
        p.validate()
            .expect_err("NaN step")
            .to_string()
            .contains("`h`")
    );
    assert!(Params::default().validate().is_ok());
}
