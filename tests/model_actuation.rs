//! The two actuation models of PROBLEM.md §1 and §6 and angular momentum in flight: with
//! the knee actuation the continuous flight dynamics conserve angular momentum about the
//! centre of mass exactly, whatever the controls; with the seed actuation it changes at the
//! rate τ1 + τ2. The simulator's flight steps change it only by the integrator's error.

use hopper::model::dynamics::accelerations;
use hopper::model::{Actuation, Control, Force, Mode, Params, State, quantities};
use hopper::ocp::tasks::standing_state;
use hopper::sim::{SimOptions, simulate};
use nalgebra::SVector;
use num_dual::{Dual64, DualNum};
use proptest::prelude::*;

/// Angular momentum about the whole leg's centre of mass, written from PROBLEM.md §1's
/// points over z = [q; q̇] (generic, for exact time derivatives by dual numbers).
fn angular_momentum<D: DualNum<Primitive = f64> + Copy>(p: &Params, z: &SVector<D, 8>) -> D {
    let (a, b) = (0.5 * p.l1, 0.5 * p.l2);
    let (x, y, t1, t2) = (z[0], z[1], z[2], z[3]);
    let (xd, yd, w1, w2) = (z[4], z[5], z[6], z[7]);
    let p2 = [
        x - t1.sin() * a - t2.sin() * b,
        y + t1.cos() * a + t2.cos() * b,
    ];
    let v2 = [
        xd - t1.cos() * w1 * a - t2.cos() * w2 * b,
        yd - t1.sin() * w1 * a - t2.sin() * w2 * b,
    ];
    let mt = p.m1 + p.m2;
    let c = [
        (x * p.m1 + p2[0] * p.m2) / mt,
        (y * p.m1 + p2[1] * p.m2) / mt,
    ];
    let cd = [
        (xd * p.m1 + v2[0] * p.m2) / mt,
        (yd * p.m1 + v2[1] * p.m2) / mt,
    ];
    let cross = |r: [D; 2], v: [D; 2]| r[0] * v[1] - r[1] * v[0];
    cross([x - c[0], y - c[1]], [xd - cd[0], yd - cd[1]]) * p.m1
        + cross([p2[0] - c[0], p2[1] - c[1]], [v2[0] - cd[0], v2[1] - cd[1]]) * p.m2
        + w1 * p.i1
        + w2 * p.i2
}

/// dL/dt along the free (flight, λ = 0) dynamics at `x` with controls `u`, exactly: L at
/// `x + ε ẋ` with a dual ε.
fn angular_momentum_rate(p: &Params, actuation: Actuation, x: &State, u: &Control) -> f64 {
    let qdd = accelerations(p, actuation, x, u, &Force::zeros()).expect("M is regular");
    let mut z = SVector::<Dual64, 8>::zeros();
    for i in 0..8 {
        let rate = if i < 4 { x[i + 4] } else { qdd[i - 4] };
        z[i] = Dual64::new(x[i], rate);
    }
    angular_momentum(p, &z).eps
}

fn state_strategy() -> impl Strategy<Value = State> {
    prop::array::uniform8(-4.0..4.0f64).prop_map(State::from)
}

fn control_strategy() -> impl Strategy<Value = Control> {
    prop::array::uniform2(-60.0..60.0f64).prop_map(Control::from)
}

proptest! {
    #[test]
    fn generic_angular_momentum_is_the_model_one(x in state_strategy()) {
        let p = Params::default();
        let z: SVector<f64, 8> = x;
        let l: f64 = angular_momentum(&p, &z);
        prop_assert!((l - quantities::angular_momentum_about_com(&p, &x)).abs() < 1e-12);
    }

    #[test]
    fn knee_actuation_conserves_angular_momentum_in_flight(
        x in state_strategy(),
        u in control_strategy(),
    ) {
        let p = Params::default();
        // In flight the ankle torque is zero (PROBLEM.md §6), whatever u asks for.
        let flying = Actuation::Knee.effective_control(&u, Mode::Flight);
        prop_assert_eq!(flying, Control::new(0.0, u[1]));
        let rate = angular_momentum_rate(&p, Actuation::Knee, &x, &flying);
        prop_assert!(rate.abs() < 1e-12, "dL/dt = {rate:e} with u = {flying:?}");
        // The ankle torque, where the ground provides it, is the only external torque.
        let rate = angular_momentum_rate(&p, Actuation::Knee, &x, &u);
        prop_assert!((rate - u[0]).abs() < 1e-12 * (1.0 + u[0].abs()), "dL/dt = {rate} vs τa");
    }

    #[test]
    fn seed_actuation_changes_angular_momentum_by_the_torques(
        x in state_strategy(),
        u in control_strategy(),
    ) {
        let p = Params::default();
        let rate = angular_momentum_rate(&p, Actuation::Seed, &x, &u);
        let expected = u[0] + u[1];
        prop_assert!((rate - expected).abs() < 1e-12 * (1.0 + expected.abs()),
            "dL/dt = {rate} vs τ1 + τ2 = {expected}");
    }
}

/// A 0.2 s flight from a take-off state, simulated at time step `h` with a knee motor
/// swinging the links (and an ankle torque that the simulator must ignore in flight):
/// the spread of L over the flight.
fn flight_spread(h: f64, actuation: Actuation) -> (f64, Vec<Control>) {
    let p = Params::default().with_time_step(h);
    let steps = (0.2 / h).round() as usize;
    let mut modes = vec![Mode::Flight; steps + 1];
    modes[0] = Mode::Stance;
    let mut x = standing_state();
    x[5] = 2.0;
    x[6] = 1.5;
    x[7] = -0.5;
    let u: Vec<Control> = (0..steps)
        .map(|k| {
            let t = k as f64 * h;
            Control::new(7.0, 8.0 * (20.0 * t).sin())
        })
        .collect();
    let r = simulate(&p, actuation, &x, &modes, &u, &SimOptions::default()).expect("simulates");
    let l: Vec<f64> =
        r.x.iter()
            .map(|s| quantities::angular_momentum_about_com(&p, s))
            .collect();
    let max = l.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = l.iter().copied().fold(f64::INFINITY, f64::min);
    (max - min, r.u)
}

#[test]
fn simulated_knee_flight_changes_angular_momentum_only_by_integrator_error() {
    let spreads: Vec<f64> = [0.01, 0.005, 0.0025]
        .into_iter()
        .map(|h| flight_spread(h, Actuation::Knee).0)
        .collect();
    for pair in spreads.windows(2) {
        assert!(
            pair[1] < 0.7 * pair[0],
            "spread does not shrink with h: {spreads:?}"
        );
    }
    // The seed actuation's torques put in (τ1 + τ2)·T ≈ 7·0.2 = 1.4 kg·m²/s and more;
    // the knee's integrator error is far below that.
    let (seed, _) = flight_spread(0.0025, Actuation::Seed);
    assert!(seed > 1.0, "seed spread {seed}");
    assert!(spreads[2] < 0.05 * seed, "knee {spreads:?} vs seed {seed}");
}

#[test]
fn simulator_applies_no_ankle_torque_in_flight() {
    let (_, u) = flight_spread(0.01, Actuation::Knee);
    assert!(u.iter().all(|u| u[0] == 0.0), "τa acted in flight");
    assert!(u.iter().any(|u| u[1] != 0.0), "τk acts");
    let (_, u) = flight_spread(0.01, Actuation::Seed);
    assert!(u.iter().all(|u| u[0] == 7.0), "seed τ1 is applied as given");
}

#[test]
fn actuation_names_round_trip() {
    for a in Actuation::ALL {
        assert_eq!(Actuation::from_name(a.name()), Some(a));
    }
    assert_eq!(Actuation::from_name("ankle"), None);
    assert_eq!(Actuation::Knee.control_names(), ["τa", "τk"]);
}
