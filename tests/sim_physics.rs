//! Physics of the implicit-Euler hybrid simulator: what it conserves, what it dissipates,
//! and how it converges as the step shrinks.

#![allow(clippy::needless_range_loop)]

use hopper::model::step::{StepPoint, explicit_residual};
use hopper::model::{Actuation, Control, Mode, Params, State, kinematics, quantities};
use hopper::ocp::tasks;
use hopper::sim::{Rollout, SimError, SimOptions, simulate};
use nalgebra::Vector4;

fn coords(x: &State) -> Vector4<f64> {
    x.fixed_rows::<4>(0).into()
}

/// Knot 0 in stance, then free flight for `steps` steps from `x0`, u = 0.
fn fly(params: &Params, x0: &State, steps: usize) -> Rollout {
    let mut modes = vec![Mode::Flight; steps + 1];
    modes[0] = Mode::Stance;
    let u = vec![Control::zeros(); steps];
    simulate(
        params,
        Actuation::Seed,
        x0,
        &modes,
        &u,
        &SimOptions::default(),
    )
    .unwrap()
}

/// Pinned foot for `steps` steps, u = 0.
fn hang(params: &Params, x0: &State, steps: usize) -> Rollout {
    let modes = vec![Mode::Stance; steps + 1];
    let u = vec![Control::zeros(); steps];
    simulate(
        params,
        Actuation::Seed,
        x0,
        &modes,
        &u,
        &SimOptions::default(),
    )
    .unwrap()
}

/// The standing leg thrown upwards with a spin, its foot just leaving the ground.
fn thrown() -> State {
    let mut x = tasks::standing_state();
    x[4] = 0.3;
    x[5] = 2.0;
    x[6] = 3.0;
    x[7] = -2.0;
    x
}

#[test]
fn dynamics_rollout_satisfies_the_step_equations_with_the_foot_pinned() {
    let task = tasks::builtin("dynamics").unwrap();
    let u = vec![Control::zeros(); task.num_steps()];
    let r = simulate(
        &task.params,
        task.actuation,
        &task.x_init,
        &task.modes,
        &u,
        &SimOptions::default(),
    )
    .unwrap();
    assert_eq!(r.x.len(), 70);
    for k in 0..69 {
        let s = StepPoint {
            x: &r.x[k],
            x_next: &r.x[k + 1],
            u: &u[k],
            lambda: &r.lambda[k],
        };
        let res = explicit_residual(&task.params, task.actuation, &s).unwrap();
        assert!(res.amax() <= 1e-10, "step {k}: residual {}", res.amax());
    }
    for (k, x) in r.x.iter().enumerate() {
        let foot = kinematics::foot(&task.params, &coords(x));
        assert!(foot.norm() <= 1e-10, "knot {k}: foot at {foot}");
    }
    assert!(r.max_newton_residual <= 1e-12);
    // the leg actually moves (it starts with link 2 horizontal)
    assert!((r.x[69][3] - r.x[0][3]).abs() > 0.1);
}

#[test]
fn flight_linear_momentum_changes_by_gravity_to_second_order_per_step() {
    // Implicit Euler in generalized coordinates is not a variational integrator: the
    // momentum balance holds per step up to O(h²) (terms ∝ h·Δω). Show the per-step
    // deviation from −m·g·h shrinking quadratically, and the deviation over a fixed time
    // linearly.
    let x0 = thrown();
    let mut worst = Vec::new();
    for &h in &[0.01, 0.005, 0.0025] {
        let p = Params::default().with_time_step(h);
        let steps = (0.3 / h).round() as usize;
        let r = fly(&p, &x0, steps);
        let mut per_step: f64 = 0.0;
        for k in 0..steps {
            let dp = quantities::linear_momentum(&p, &r.x[k + 1])
                - quantities::linear_momentum(&p, &r.x[k]);
            let expected = nalgebra::Vector2::new(0.0, -p.total_mass() * p.g * h);
            per_step = per_step.max((dp - expected).amax());
        }
        let total =
            quantities::linear_momentum(&p, &r.x[steps]) - quantities::linear_momentum(&p, &x0);
        let expected_total = -p.total_mass() * p.g * h * steps as f64;
        let total_err = (total[0]).abs().max((total[1] - expected_total).abs());
        println!("h = {h}: per-step deviation {per_step:.3e}, over 0.3 s {total_err:.3e}");
        worst.push((per_step, total_err));
    }
    for w in worst.windows(2) {
        assert!(
            w[1].0 < 0.3 * w[0].0,
            "per-step deviation must shrink ~4x per halving: {worst:?}"
        );
        assert!(
            w[1].1 < 0.6 * w[0].1,
            "deviation over a fixed time must shrink ~2x: {worst:?}"
        );
    }
}

#[test]
fn flight_angular_momentum_error_shrinks_linearly_with_h() {
    let x0 = thrown();
    let mut errors = Vec::new();
    for &h in &[0.01, 0.005, 0.0025, 0.00125] {
        let p = Params::default().with_time_step(h);
        let steps = (0.3 / h).round() as usize;
        let r = fly(&p, &x0, steps);
        let l0 = quantities::angular_momentum_about_com(&p, &x0);
        let err =
            r.x.iter()
                .map(|x| (quantities::angular_momentum_about_com(&p, x) - l0).abs())
                .fold(0.0, f64::max);
        println!("h = {h}: max |ΔL_com| = {err:.3e} (L0 = {l0:.3})");
        errors.push(err);
    }
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            ratio > 1.6,
            "error must shrink at least linearly: {errors:?}"
        );
    }
}

#[test]
fn stance_keeps_the_foot_fixed_and_dissipates_energy() {
    // Backward Euler on this nonlinear pendulum is dissipative but not strictly monotone
    // step by step at every h: at h = 0.01 (the project's step) the energy falls at every one
    // of 1,000 steps; at finer steps a few isolated steps gain up to ~2e-5 J (measured),
    // so there the energy is checked to fall over every 0.05 s window.
    let task = tasks::builtin("dynamics").unwrap();
    let mut decays = Vec::new();
    for &h in &[0.01, 0.005, 0.0025] {
        let p = Params::default().with_time_step(h);
        let steps = (10.0 / h).round() as usize; // 1,000 steps at h = 0.01
        let r = hang(&p, &task.x_init, steps);
        let foot0 = kinematics::foot(&p, &coords(&r.x[0]));
        let energy: Vec<f64> =
            r.x.iter()
                .map(|x| quantities::total_energy(&p, x))
                .collect();
        for (k, x) in r.x.iter().enumerate() {
            let drift = (kinematics::foot(&p, &coords(x)) - foot0).norm();
            assert!(
                drift <= 1e-10,
                "h = {h}, knot {k}: foot moved {drift:.3e} m"
            );
        }
        let window = (0.05 / h).round() as usize;
        for (k, e) in energy.windows(2).enumerate() {
            if h >= 0.01 {
                assert!(
                    e[1] < e[0],
                    "h = {h}, step {k}: energy rose from {} to {}",
                    e[0],
                    e[1]
                );
            } else {
                assert!(
                    e[1] - e[0] < 1e-4,
                    "h = {h}, step {k}: energy rose by {}",
                    e[1] - e[0]
                );
            }
        }
        for (k, pair) in energy
            .iter()
            .step_by(window)
            .collect::<Vec<_>>()
            .windows(2)
            .enumerate()
        {
            assert!(pair[1] < pair[0], "h = {h}: energy rose over window {k}");
        }
        let decay = energy[0] - energy[energy.len() - 1];
        println!("h = {h}: energy decay over 10 s = {decay:.4} J");
        assert!(decay > 0.0);
        decays.push(decay);
    }
    assert!(
        decays[1] < decays[0] && decays[2] < decays[1],
        "decay must shrink with h: {decays:?}"
    );
}

#[test]
fn rollout_converges_to_a_fine_step_reference_at_first_order() {
    let task = tasks::builtin("dynamics").unwrap();
    let t_end = 0.5;
    let reference = {
        let p = Params::default().with_time_step(1e-4);
        let r = hang(&p, &task.x_init, (t_end / 1e-4) as usize);
        *r.x.last().unwrap()
    };
    let mut errors = Vec::new();
    for &h in &[0.01, 0.005, 0.0025, 0.00125] {
        let p = Params::default().with_time_step(h);
        let r = hang(&p, &task.x_init, (t_end / h).round() as usize);
        let err = (r.x.last().unwrap() - reference).amax();
        println!("h = {h}: error at t = {t_end} s: {err:.3e}");
        errors.push(err);
    }
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (1.6..2.6).contains(&ratio),
            "first order means the error halves with h: {errors:?}"
        );
    }
}

#[test]
fn bad_inputs_are_clear_errors() {
    let task = tasks::builtin("dynamics").unwrap();
    let u = vec![Control::zeros(); task.num_steps()];
    let opts = SimOptions::default();
    let mut x = task.x_init;
    x[5] = f64::NAN;
    let e = simulate(&task.params, task.actuation, &x, &task.modes, &u, &opts).unwrap_err();
    assert!(matches!(e, SimError::NonFinite { .. }), "{e}");
    assert!(e.to_string().contains("x_init"), "{e}");

    let p = Params {
        m1: 0.0,
        ..task.params
    };
    let e = simulate(&p, task.actuation, &task.x_init, &task.modes, &u, &opts).unwrap_err();
    assert!(e.to_string().contains("m1"), "{e}");

    let mut modes = task.modes.clone();
    modes[0] = Mode::Flight;
    let e = simulate(
        &task.params,
        task.actuation,
        &task.x_init,
        &modes,
        &u,
        &opts,
    )
    .unwrap_err();
    assert!(e.to_string().contains("knot 0 must be in stance"), "{e}");

    let e = simulate(
        &task.params,
        task.actuation,
        &task.x_init,
        &task.modes,
        &u[1..],
        &opts,
    )
    .unwrap_err();
    assert!(matches!(e, SimError::Schedule(_)), "{e}");

    let mut lifted = task.x_init;
    lifted[1] += 0.1;
    let e = simulate(
        &task.params,
        task.actuation,
        &lifted,
        &task.modes,
        &u,
        &opts,
    )
    .unwrap_err();
    assert!(matches!(e, SimError::FootNotOnGround { .. }), "{e}");

    let mut u_bad = u.clone();
    u_bad[3][1] = f64::INFINITY;
    let e = simulate(
        &task.params,
        task.actuation,
        &task.x_init,
        &task.modes,
        &u_bad,
        &opts,
    )
    .unwrap_err();
    assert!(e.to_string().contains("u[3]"), "{e}");

    // a violent torque that Newton cannot follow within one iteration is an error, not a
    // silent wrong answer
    let tight = SimOptions {
        max_iter: 1,
        ..opts
    };
    let u_big = vec![Control::new(500.0, -500.0); task.num_steps()];
    let e = simulate(
        &task.params,
        task.actuation,
        &task.x_init,
        &task.modes,
        &u_big,
        &tight,
    )
    .unwrap_err();
    assert!(matches!(e, SimError::NewtonFailed { step: 0, .. }), "{e}");
}
