//! Every option of PROBLEM.md §6 on both solvers, each in a case where it binds: the
//! paper's optimum violates it, the optimum with it moves (a higher cost), the constraint is
//! active at the solution (within 1e-6 of its bound) and its multiplier there has the sign
//! of an active bound in the convention of `hopper::solver::nlp`
//! (`L = f + yᵀg − z_Lᵀ(x − x_L) + z_Uᵀ(x − x_U)`: y ≤ 0 at an active lower row bound,
//! y ≥ 0 at an active upper one, z_L, z_U > 0 at an active variable bound).
//!
//! The native solver runs always; IPOPT with `--features ipopt`.

#![allow(clippy::needless_range_loop)]

use hopper::app::pipeline::{Backend, SolveOutcome, default_native_options, solve_task};
use hopper::model::{Actuation, Mode};
use hopper::ocp::tasks::builtin;
use hopper::ocp::{HopperNlp, Task, TaskOptions};
use hopper::solver::SolveStatus;

/// A bound counts as active within this distance (m, N, N·m or rad).
const ACTIVE: f64 = 1e-6;
/// An active constraint's multiplier must be at least this large in magnitude.
const MULTIPLIER: f64 = 1e-6;

fn backends() -> Vec<Backend> {
    #[allow(unused_mut)]
    let mut b = vec![Backend::native(default_native_options())];
    #[cfg(feature = "ipopt")]
    b.push(Backend::Ipopt(
        hopper::app::pipeline::default_ipopt_options(),
    ));
    b
}

fn hop() -> Task {
    builtin("vertical-hop").expect("built-in vertical hop")
}

fn with(options: TaskOptions) -> Task {
    Task { options, ..hop() }
}

/// Solves `task`, asserts convergence and a verified file, returns the outcome and the NLP.
fn solve(task: &Task, backend: &Backend) -> (SolveOutcome, HopperNlp) {
    let label = format!("{} ({}, {:?})", task.name, backend.name(), task.options);
    let outcome = solve_task(task, backend, None).expect("solve runs");
    assert_eq!(
        outcome.result.status,
        SolveStatus::Converged,
        "{label}: {} after {} iterations",
        outcome.result.status,
        outcome.result.iterations
    );
    let report =
        hopper::app::verify::verify(&outcome.file, Default::default()).expect("verifiable");
    assert!(report.passed(), "{label}: verify {:?}", report.checks());
    let nlp = HopperNlp::new(task.clone()).expect("valid task");
    (outcome, nlp)
}

fn cost(o: &SolveOutcome) -> f64 {
    o.file.solver.cost.expect("cost recorded")
}

/// The paper's vertical hop on `backend`: the reference that every option must move.
fn paper(backend: &Backend) -> SolveOutcome {
    solve(&hop(), backend).0
}

/// Rows `(first, count)` of the constraint family `name`.
fn block(nlp: &HopperNlp, name: &str) -> (usize, usize) {
    nlp.constraint_blocks()
        .into_iter()
        .find(|b| b.0 == name)
        .map(|b| (b.1, b.2))
        .unwrap_or_else(|| panic!("family {name} present"))
}

fn assert_moves(name: &str, base: &SolveOutcome, with: &SolveOutcome) {
    assert!(
        cost(with) > cost(base) * (1.0 + 1e-3),
        "{name}: cost {} is not above the paper's {}",
        cost(with),
        cost(base)
    );
}

#[test]
fn unilateral_contact_binds() {
    for backend in backends() {
        let base = paper(&backend);
        let d = base.file.diagnostics.as_ref().expect("diagnostics");
        assert!(
            d.min_stance_lambda_y.expect("stance") < -100.0,
            "paper pulls"
        );
        let task = with(TaskOptions {
            unilateral: true,
            ..Default::default()
        });
        let (o, nlp) = solve(&task, &backend);
        assert_moves("unilateral", &base, &o);
        let l = nlp.layout();
        let mut active = 0;
        for k in 0..l.steps() {
            if task.modes[k + 1] != Mode::Stance {
                continue;
            }
            let j = l.lambda(k) + 1;
            let ly = o.result.x[j];
            assert!(ly >= -1e-9, "λy = {ly} at step {k}");
            if ly <= ACTIVE {
                active += 1;
                assert!(
                    o.result.z_lower[j] >= MULTIPLIER,
                    "{}: z_L = {} at the active λy ≥ 0 of step {k}",
                    backend.name(),
                    o.result.z_lower[j]
                );
            }
        }
        assert!(active > 0, "{}: λy ≥ 0 active somewhere", backend.name());
    }
}

#[test]
fn friction_cone_binds() {
    let mu = 0.3;
    for backend in backends() {
        let base = paper(&backend);
        let d = base.file.diagnostics.as_ref().expect("diagnostics");
        assert!(
            d.max_friction_ratio.expect("stance") > mu,
            "paper leaves the cone"
        );
        let task = with(TaskOptions {
            friction: Some(mu),
            ..Default::default()
        });
        let (o, nlp) = solve(&task, &backend);
        assert_moves("friction", &base, &o);
        let (row0, rows) = block(&nlp, "friction");
        let mut g = vec![0.0; hopper::solver::Nlp::num_constraints(&nlp)];
        hopper::solver::Nlp::constraints(&nlp, &o.result.x, &mut g).expect("evaluates");
        let mut active = 0;
        for r in row0..row0 + rows {
            assert!(g[r] >= -1e-9, "cone row {r} = {}", g[r]);
            if g[r] <= ACTIVE {
                active += 1;
                assert!(
                    o.result.y[r] <= -MULTIPLIER,
                    "{}: y = {} at active cone row {r}",
                    backend.name(),
                    o.result.y[r]
                );
            }
        }
        assert!(active > 0, "{}: cone active somewhere", backend.name());
        let ratio = o
            .file
            .diagnostics
            .as_ref()
            .and_then(|d| d.max_friction_ratio);
        assert!(ratio.expect("stance") <= mu + 1e-9);
    }
}

#[test]
fn foot_clearance_binds() {
    for backend in backends() {
        let base = paper(&backend);
        let d = base.file.diagnostics.as_ref().expect("diagnostics");
        assert!(
            d.min_flight_foot_height.expect("flight") < -0.1,
            "paper digs in"
        );
        let task = with(TaskOptions {
            foot_clearance: true,
            ..Default::default()
        });
        let (o, nlp) = solve(&task, &backend);
        assert_moves("foot clearance", &base, &o);
        let (row0, rows) = block(&nlp, "foot_clearance");
        let mut g = vec![0.0; hopper::solver::Nlp::num_constraints(&nlp)];
        hopper::solver::Nlp::constraints(&nlp, &o.result.x, &mut g).expect("evaluates");
        let active: Vec<usize> = (row0..row0 + rows).filter(|&r| g[r] <= ACTIVE).collect();
        assert!(!active.is_empty(), "{}: clearance active", backend.name());
        for r in active {
            assert!(
                o.result.y[r] <= -MULTIPLIER,
                "{}: y = {} at active clearance row {r}",
                backend.name(),
                o.result.y[r]
            );
        }
        let h = o
            .file
            .diagnostics
            .as_ref()
            .and_then(|d| d.min_flight_foot_height);
        assert!(h.expect("flight") >= -1e-9);
    }
}

#[test]
fn torque_limit_binds() {
    let limit = [10.0, 50.0];
    for backend in backends() {
        let base = paper(&backend);
        let d = base.file.diagnostics.as_ref().expect("diagnostics");
        assert!(d.max_abs_torque[0] > limit[0], "paper exceeds the limit");
        let task = with(TaskOptions {
            torque_limit: Some(limit),
            ..Default::default()
        });
        let (o, nlp) = solve(&task, &backend);
        assert_moves("torque limit", &base, &o);
        let l = nlp.layout();
        let mut active = 0;
        for k in 0..l.steps() {
            for i in 0..2 {
                let j = l.u(k) + i;
                let u = o.result.x[j];
                assert!(u.abs() <= limit[i] + 1e-9, "u{i} = {u} at step {k}");
                if u >= limit[i] - ACTIVE {
                    active += 1;
                    assert!(o.result.z_upper[j] >= MULTIPLIER, "z_U at step {k}");
                }
                if u <= -limit[i] + ACTIVE {
                    active += 1;
                    assert!(o.result.z_lower[j] >= MULTIPLIER, "z_L at step {k}");
                }
            }
        }
        assert!(active > 0, "{}: limit active somewhere", backend.name());
    }
}

#[test]
fn knee_range_binds() {
    let range = [1.4, 1.62];
    for backend in backends() {
        let base = paper(&backend);
        let d = base.file.diagnostics.as_ref().expect("diagnostics");
        assert!(d.knee_angle[0] < range[0] && d.knee_angle[1] > range[1]);
        let task = with(TaskOptions {
            knee_range: Some(range),
            ..Default::default()
        });
        let (o, nlp) = solve(&task, &backend);
        assert_moves("knee range", &base, &o);
        let (row0, rows) = block(&nlp, "knee_range");
        let mut g = vec![0.0; hopper::solver::Nlp::num_constraints(&nlp)];
        hopper::solver::Nlp::constraints(&nlp, &o.result.x, &mut g).expect("evaluates");
        let (mut lower, mut upper) = (0, 0);
        for r in row0..row0 + rows {
            assert!(g[r] >= range[0] - 1e-9 && g[r] <= range[1] + 1e-9);
            if g[r] <= range[0] + ACTIVE {
                lower += 1;
                assert!(
                    o.result.y[r] <= -MULTIPLIER,
                    "y = {} at lower",
                    o.result.y[r]
                );
            }
            if g[r] >= range[1] - ACTIVE {
                upper += 1;
                assert!(
                    o.result.y[r] >= MULTIPLIER,
                    "y = {} at upper",
                    o.result.y[r]
                );
            }
        }
        assert!(
            lower > 0 && upper > 0,
            "both ends active ({lower}, {upper})"
        );
    }
}

/// The knee actuation: τa is fixed to zero on every step into flight (its bound multipliers
/// carry the force the ankle would need), the optimum is another one than the paper's, and
/// the solution file says `knee` and labels the controls τa, τk.
#[test]
fn knee_actuation_has_no_ankle_in_flight() {
    for backend in backends() {
        let base = paper(&backend);
        let task = Task {
            actuation: Actuation::Knee,
            ..hop()
        };
        let (o, nlp) = solve(&task, &backend);
        assert!((cost(&o) - cost(&base)).abs() > 1.0, "the optimum moves");
        let l = nlp.layout();
        let mut flight_steps = 0;
        for k in 0..l.steps() {
            if task.modes[k + 1] == Mode::Flight {
                flight_steps += 1;
                assert_eq!(o.result.x[l.u(k)], 0.0, "τa into flight at step {k}");
            }
        }
        assert!(flight_steps > 0);
        let stance_ankle = (0..l.steps())
            .filter(|&k| task.modes[k + 1] == Mode::Stance)
            .map(|k| o.result.x[l.u(k)].abs())
            .fold(0.0, f64::max);
        assert!(
            stance_ankle > 1.0,
            "the ankle works in stance ({stance_ankle})"
        );
        assert_eq!(o.file.params.actuation, "knee");
        let d = o.file.diagnostics.as_ref().expect("diagnostics");
        assert_eq!(d.controls, ["τa".to_string(), "τk".to_string()]);
    }
}

/// `verify` fails a file that violates an option it claims, and names the option.
#[test]
fn verify_fails_a_file_that_breaks_a_claimed_option() {
    let backend = Backend::native(default_native_options());
    let base = paper(&backend);
    let claims = [
        (
            "unilateral",
            TaskOptions {
                unilateral: true,
                ..Default::default()
            },
        ),
        (
            "friction",
            TaskOptions {
                friction: Some(0.3),
                ..Default::default()
            },
        ),
        (
            "foot_clearance",
            TaskOptions {
                foot_clearance: true,
                ..Default::default()
            },
        ),
        (
            "torque_limit",
            TaskOptions {
                torque_limit: Some([10.0, 50.0]),
                ..Default::default()
            },
        ),
        (
            "knee_range",
            TaskOptions {
                knee_range: Some([1.4, 1.62]),
                ..Default::default()
            },
        ),
    ];
    for (name, options) in claims {
        let mut file = base.file.clone();
        file.options = options;
        let report = hopper::app::verify::verify(&file, Default::default()).expect("verifiable");
        assert!(!report.passed(), "{name}: a violated claim passes");
        let failed: Vec<&str> = report
            .checks()
            .into_iter()
            .filter(|c| !c.3)
            .map(|c| c.0)
            .collect();
        assert!(failed.contains(&name), "{name}: failed checks {failed:?}");
    }
    let mut file = base.file.clone();
    file.params.actuation = "knee".into();
    let report = hopper::app::verify::verify(&file, Default::default()).expect("verifiable");
    let failed: Vec<&str> = report
        .checks()
        .into_iter()
        .filter(|c| !c.3)
        .map(|c| c.0)
        .collect();
    assert!(failed.contains(&"ankle_in_flight"), "failed {failed:?}");
}

/// Out-of-domain options are refused with an error naming the option.
#[test]
fn invalid_options_are_named() {
    let cases = [
        (
            "options.friction",
            TaskOptions {
                friction: Some(0.0),
                ..Default::default()
            },
        ),
        (
            "options.friction",
            TaskOptions {
                friction: Some(f64::NAN),
                ..Default::default()
            },
        ),
        (
            "options.torque_limit",
            TaskOptions {
                torque_limit: Some([10.0, -1.0]),
                ..Default::default()
            },
        ),
        (
            "options.knee_range",
            TaskOptions {
                knee_range: Some([1.0, 1.0]),
                ..Default::default()
            },
        ),
    ];
    for (field, options) in cases {
        let err = HopperNlp::new(with(options)).err().expect("refused");
        assert!(err.to_string().contains(field), "{err}");
    }
}

/// The physical leg under implicit Euler (the forward hop with all five options): the
/// regularized factorizations miss its first directions (‖Δx‖∞ 121 where the Newton step,
/// which IPOPT takes, has 241) and `balanced-ldl` takes 41 iterations; the default linear
/// solver takes the LU's directions for a problem with inequalities and follows IPOPT's
/// path, 24 iterations to the same optimum.
#[test]
fn the_default_linear_solver_follows_newton_on_the_physical_leg_under_implicit_euler() {
    let task = Task {
        actuation: Actuation::Knee,
        options: TaskOptions::physical(),
        ..builtin("forward-hop").expect("built-in forward hop")
    };
    let (o, _) = solve(&task, &Backend::native(default_native_options()));
    assert!(
        o.result.iterations <= 30,
        "{} iterations (IPOPT: 24)",
        o.result.iterations
    );
    assert!((cost(&o) - 6823.935805).abs() < 1e-5, "cost {}", cost(&o));
}
