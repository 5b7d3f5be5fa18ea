//! The continuous replay of PROBLEM.md §9: the integrator (pinned foot, impact, RK4 order)
//! and the comparison of a plan with its replay.

#![allow(clippy::needless_range_loop)]

use hopper::app::pipeline::{Backend, default_native_options, solve_task};
use hopper::io::{SolutionFile, diagnostics_of};
use hopper::model::dynamics::{foot_velocity, impact, join_state};
use hopper::model::{Actuation, Control, Mode, Params, State, kinematics, quantities};
use hopper::ocp::tasks;
use hopper::replay::{REPLAY_SOLVER_NAME, replay_file};
use hopper::sim::continuous::{StepDynamics, stance_dynamics};
use hopper::sim::{ContinuousOptions, ContinuousReplay, SimError, replay_continuous};
use nalgebra::{Vector2, Vector4};

fn coords(x: &State) -> Vector4<f64> {
    x.fixed_rows::<4>(0).into()
}

fn solved(name: &str) -> SolutionFile {
    let task = tasks::builtin(name).unwrap();
    let outcome = solve_task(&task, &Backend::native(default_native_options()), None).unwrap();
    assert_eq!(outcome.file.solver.status, "converged");
    outcome.file
}

/// Torques that vary from step to step, N·m.
fn wavy_controls(steps: usize, scale: f64) -> Vec<Control> {
    (0..steps)
        .map(|k| {
            let t = k as f64;
            scale * Control::new((0.3 * t).sin(), -0.7 * (0.17 * t).cos())
        })
        .collect()
}

fn replay(
    params: &Params,
    actuation: Actuation,
    x0: &State,
    modes: &[Mode],
    u: &[Control],
    substeps: usize,
) -> ContinuousReplay {
    let options = ContinuousOptions {
        substeps,
        ..Default::default()
    };
    replay_continuous(params, actuation, x0, modes, u, &options).unwrap()
}

/// Angular momentum about the point `p` (kg·m²/s): about the centre of mass plus that of
/// the whole mass moving with the centre of mass.
fn angular_momentum_about(params: &Params, x: &State, p: &Vector2<f64>) -> f64 {
    let c = kinematics::center_of_mass(params, &coords(x));
    let momentum = quantities::linear_momentum(params, x);
    let r = c - p;
    quantities::angular_momentum_about_com(params, x) + r[0] * momentum[1] - r[1] * momentum[0]
}

#[test]
fn a_plan_made_of_its_own_replay_replays_exactly() {
    let plan = solved("vertical-hop");
    let options = ContinuousOptions::default();
    let first = replay_file(&plan, &options).unwrap();
    // PROBLEM.md §9: the implicit-Euler hop does not hold up on the continuous leg.
    assert!(first.deviation.theta2 > 0.05, "{:?}", first.deviation);
    assert!(!first.confirmed);
    let replayed = &first.replayed;
    replayed.validate().unwrap();
    assert_eq!(replayed.solver.name, REPLAY_SOLVER_NAME);
    assert_eq!(replayed.solver.status, "simulated");
    assert_eq!(
        replayed.diagnostics,
        Some(diagnostics_of(replayed).unwrap())
    );

    let mut own = plan.clone();
    own.x = replayed.x.clone();
    let second = replay_file(&own, &options).unwrap();
    let d = second.deviation;
    assert!(
        d.theta1 <= 1e-12 && d.theta2 <= 1e-12 && d.center <= 1e-12,
        "{d:?}"
    );
    assert_eq!(second.landings.len(), 1);
    assert_eq!(second.landings[0].knot, 50);
    assert!(second.landings[0].deviation.center <= 1e-12);
    assert!(second.confirmed, "{:#?}", second.lines());
    assert_eq!(second.verdict(), "confirmed");
    assert_eq!(second.replayed.x, replayed.x);
}

#[test]
fn the_pinned_foot_stays_on_its_pin_at_every_substep() {
    let task = tasks::builtin("dynamics").unwrap();
    let u = wavy_controls(task.num_steps(), 8.0);
    let substeps = 20;
    let r = replay(
        &task.params,
        task.actuation,
        &task.x_init,
        &task.modes,
        &u,
        substeps,
    );
    let pin = kinematics::foot(&task.params, &coords(&task.x_init));
    for (k, step) in r.steps.iter().enumerate() {
        assert_eq!(step.dynamics, StepDynamics::Stance);
        assert_eq!(step.pin, Some(pin));
        assert_eq!(step.lambda.len(), substeps + 1, "step {k}");
        assert!(
            step.max_pin_drift <= 1e-6,
            "step {k}: {}",
            step.max_pin_drift
        );
    }
    assert!(r.max_pin_drift() <= 1e-6);
    // the torques do move the leg: the test is not of a leg at rest
    let swing =
        r.x.iter()
            .map(|x| (x[3] - task.x_init[3]).abs())
            .fold(0.0, f64::max);
    assert!(swing > 0.1, "θ2 swings by {swing} rad");
}

#[test]
fn the_hanging_leg_conserves_energy_without_torques() {
    let task = tasks::builtin("dynamics").unwrap();
    let u = vec![Control::zeros(); task.num_steps()];
    let r = replay(
        &task.params,
        task.actuation,
        &task.x_init,
        &task.modes,
        &u,
        20,
    );
    let e0 = quantities::total_energy(&task.params, &r.x[0]);
    for (k, x) in r.x.iter().enumerate() {
        let e = quantities::total_energy(&task.params, x);
        assert!((e - e0).abs() <= 1e-8, "knot {k}: {e} vs {e0} J");
    }
}

#[test]
fn a_leg_standing_straight_up_at_rest_carries_its_weight() {
    let params = Params::default();
    // both links vertical, link 1's centre ½ l1 above the foot at the origin
    let x = State::from([0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let pinned = stance_dynamics(
        &params,
        Actuation::Seed,
        &x,
        &Control::zeros(),
        &Vector2::zeros(),
        50.0,
    )
    .unwrap();
    let weight = params.total_mass() * params.g;
    assert!(pinned.lambda[0].abs() <= 1e-12, "{}", pinned.lambda);
    assert!(
        (pinned.lambda[1] - weight).abs() <= 1e-12,
        "{}",
        pinned.lambda
    );
    assert!(pinned.qdd.amax() <= 1e-12, "{}", pinned.qdd);
}

#[test]
fn the_impact_conserves_angular_momentum_about_the_foot_and_stops_it() {
    let params = Params::default();
    let mut x = tasks::standing_state();
    for (i, (height, v)) in [
        (0.0, [0.4, -2.0, 3.0, -1.0]),
        (0.05, [-0.3, -1.5, -4.0, 2.5]),
        (-0.2, [1.0, -3.0, 6.0, 6.5]),
    ]
    .into_iter()
    .enumerate()
    {
        x[1] = tasks::standing_state()[1] + height;
        x[2] += 0.3 * i as f64;
        x[3] -= 0.2 * i as f64;
        for j in 0..4 {
            x[4 + j] = v[j];
        }
        let foot = kinematics::foot(&params, &coords(&x));
        let (v_after, impulse) = impact(&params, &x).unwrap();
        let after = join_state(&coords(&x), &v_after);
        let before_l = angular_momentum_about(&params, &x, &foot);
        let after_l = angular_momentum_about(&params, &after, &foot);
        assert!(
            (after_l - before_l).abs() <= 1e-12 * before_l.abs().max(1.0),
            "case {i}: {before_l} -> {after_l}"
        );
        let foot_v = foot_velocity(&params, &after);
        assert!(
            foot_v.amax() <= 1e-12,
            "case {i}: foot still moves {foot_v}"
        );
        // the impulse changes the momentum of the whole leg
        let dp =
            quantities::linear_momentum(&params, &after) - quantities::linear_momentum(&params, &x);
        assert!((dp - impulse).amax() <= 1e-12, "case {i}");
        // plastic: kinetic energy is lost, never gained
        let (t0, t1) = (
            quantities::kinetic_energy(&params, &x),
            quantities::kinetic_energy(&params, &after),
        );
        assert!(t1 < t0, "case {i}: {t0} -> {t1} J");
    }
}

#[test]
fn rk4_error_shrinks_as_the_fourth_power_of_the_substep() {
    // a fast-spinning flight with strong torques over long steps (h = 0.04 s), so that the
    // error at 80 substeps stays far above round-off (measured: 1.4e-5, 9.4e-7, 6.1e-8)
    let params = Params::default().with_time_step(0.04);
    let steps = 6;
    let mut modes = vec![Mode::Flight; steps + 1];
    modes[0] = Mode::Stance;
    let mut x0 = tasks::standing_state();
    x0[4] = 0.5;
    x0[5] = 3.0;
    x0[6] = 6.0;
    x0[7] = -4.0;
    let u = wavy_controls(steps, 20.0);
    let end = |substeps| {
        *replay(&params, Actuation::Seed, &x0, &modes, &u, substeps)
            .x
            .last()
            .unwrap()
    };
    let reference = end(2560);
    let errors: Vec<f64> = [20, 40, 80]
        .iter()
        .map(|&s| (end(s) - reference).amax())
        .collect();
    assert!(
        errors[2] > 1e-11,
        "errors {errors:?} too close to round-off"
    );
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(ratio >= 12.0, "errors {errors:?}: ratio {ratio}");
    }
}

#[test]
fn the_knee_leg_conserves_angular_momentum_in_flight_without_its_ankle() {
    let task = tasks::builtin("vertical-hop").unwrap();
    let u = wavy_controls(task.num_steps(), 10.0);
    let r = replay(
        &task.params,
        Actuation::Knee,
        &task.x_init,
        &task.modes,
        &u,
        20,
    );
    // steps 24..49 are flown (take-off at the last stance knot 24, landing into knot 50)
    for k in 24..50 {
        let expected = if k == 49 {
            StepDynamics::Landing
        } else {
            StepDynamics::Flight
        };
        assert_eq!(r.steps[k].dynamics, expected, "step {k}");
        assert_eq!(r.u[k][0], 0.0, "τa acts on flown step {k}");
        assert_eq!(r.u[k][1], u[k][1]);
        assert!(r.steps[k].lambda.is_empty());
    }
    assert_eq!(r.u[10], u[10]);
    let momenta: Vec<f64> = (24..50)
        .map(|k| quantities::angular_momentum_about_com(&task.params, &r.x[k]))
        .collect();
    let spread = momenta.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
        - momenta.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    assert!(spread <= 1e-9, "spread {spread} kg·m²/s of {momenta:?}");
    assert!(momenta[0].abs() > 1e-3, "the leg flies without rotating");
    // one touch-down at knot 50, pinned on the ground below where the foot came down
    assert_eq!(r.touchdowns.len(), 1);
    let td = r.touchdowns[0];
    assert_eq!(td.knot, 50);
    let foot = kinematics::foot(&task.params, &coords(&td.x_before));
    assert_eq!(td.foot_height, foot[1]);
    assert_eq!(td.pin, Vector2::new(foot[0], 0.0));
    assert_eq!(r.steps[50].pin, Some(td.pin));
    assert!(foot_velocity(&task.params, &td.x_before).amax() > 0.1);
    assert!(foot_velocity(&task.params, &r.x[50]).amax() <= 1e-12);
    // the file's force of the landing step is the impulse spread over the step
    let forces = r.step_forces();
    assert_eq!(forces[49], td.impulse / task.params.h);
    assert_eq!(forces[30], Vector2::zeros());
    assert_eq!(forces[60], r.steps[60].lambda_end());
}

#[test]
fn invalid_options_and_schedules_are_typed_errors() {
    let task = tasks::builtin("vertical-hop").unwrap();
    let u = vec![Control::zeros(); task.num_steps()];
    let run = |modes: &[Mode], u: &[Control], options: ContinuousOptions| {
        replay_continuous(
            &task.params,
            task.actuation,
            &task.x_init,
            modes,
            u,
            &options,
        )
    };
    let bad_option = |options: ContinuousOptions| match run(&task.modes, &u, options) {
        Err(SimError::InvalidOption { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    let d = ContinuousOptions::default();
    assert_eq!(
        bad_option(ContinuousOptions { substeps: 0, ..d }),
        "substeps"
    );
    for omega in [-1.0, f64::NAN, f64::INFINITY] {
        let options = ContinuousOptions {
            baumgarte_omega: omega,
            ..d
        };
        assert_eq!(bad_option(options), "baumgarte_omega");
    }
    assert!(matches!(
        run(&task.modes, &u[1..], d),
        Err(SimError::Schedule(_))
    ));
    let mut flying = task.modes.clone();
    flying[0] = Mode::Flight;
    assert!(matches!(run(&flying, &u, d), Err(SimError::Schedule(_))));
    let mut nan = u.clone();
    nan[3][1] = f64::NAN;
    match run(&task.modes, &nan, d) {
        Err(SimError::NonFinite { what }) => assert_eq!(what, "u[3]"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_hermite_simpson_plan_of_the_physical_leg_is_confirmed() {
    // PROBLEM.md §9: the physical tasks, planned by Hermite–Simpson, hold up on the
    // continuous leg (measured here: 5e-6 rad, 1.5e-6 m)
    let plan = solved("vertical-hop-physical");
    assert!(plan.x_mid.is_some());
    let report = replay_file(&plan, &ContinuousOptions::default()).unwrap();
    assert!(report.confirmed, "{:#?}", report.lines());
    let d = report.deviation;
    assert!(
        d.theta1 <= 1e-3 && d.theta2 <= 1e-3 && d.center <= 1e-3,
        "{d:?}"
    );
    assert!(report.force_checked);
    let friction = report.friction.expect("the task has friction");
    assert_eq!(friction.mu, 0.8);
    assert!(friction.max_excess.unwrap().value <= 1.0);
    assert!(report.min_stance_lambda_y.unwrap().value >= -1.0);
    let flight = report.flights[0];
    assert!(flight.replay_spread <= 1e-9, "{flight:?}");
    assert!(report.lines().iter().any(|l| l.contains("friction cone")));
    // the replayed file carries no collocation arrays and reads back
    let replayed = &report.replayed;
    assert!(replayed.x_mid.is_none() && replayed.nu.is_none());
    replayed.validate().unwrap();
    let again = replay_file(replayed, &ContinuousOptions::default()).unwrap();
    assert!(again.deviation.theta1 <= 1e-12 && again.confirmed);
}
