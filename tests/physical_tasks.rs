//! The four physical tasks of PROBLEM.md §6 under the Hermite–Simpson transcription of §9:
//! built in with their options and schedules, solved from the reference guess, verified in
//! their own scheme, and confirmed by the continuous replay — while the implicit-Euler plan
//! of the same flip is not.
//!
//! Both solvers converge on all four (IPOPT with `--features ipopt`) to the same optima.

use hopper::app::pipeline::{Backend, default_native_options, solve_task};
use hopper::io::SolutionFile;
use hopper::model::{Actuation, Mode};
use hopper::ocp::tasks::{PHYSICAL_TASKS, builtin, paper_counterpart};
use hopper::ocp::{Scheme, Task, TaskOptions};
use hopper::replay::replay_file;
use hopper::sim::ContinuousOptions;
use hopper::solver::SolveStatus;

fn solved(task: &Task, backend: &Backend) -> SolutionFile {
    let outcome = solve_task(task, backend, None).expect("solve runs");
    assert_eq!(
        outcome.result.status,
        SolveStatus::Converged,
        "{} ({}): {} after {} iterations",
        task.name,
        backend.name(),
        outcome.result.status,
        outcome.result.iterations
    );
    outcome.file
}

/// Converged, verified in its own scheme, confirmed by the continuous replay; the file
/// carries the Hermite–Simpson arrays.
fn assert_real(file: &SolutionFile) {
    assert_eq!(file.params.scheme, Scheme::HermiteSimpson);
    assert_eq!(file.params.actuation, "knee");
    let n = file.num_knots();
    assert_eq!(file.x_mid.as_ref().map(Vec::len), Some(n - 1));
    assert_eq!(file.nu.as_ref().map(Vec::len), Some(n - 1));
    let report = hopper::app::verify::verify(file, Default::default()).expect("verifiable");
    assert!(report.passed(), "{}: {:?}", file.task, report.checks());
    assert!(
        report.replay_deviation.is_none(),
        "no implicit-Euler replay of a Hermite–Simpson plan"
    );
    let replay = replay_file(file, &ContinuousOptions::default()).expect("replays");
    assert!(replay.confirmed, "{}: {:?}", file.task, replay.lines());
    // The knee actuation conserves angular momentum in flight: the plan to the collocation
    // error, the replay to the integrator's.
    for flight in &replay.flights {
        assert!(flight.replay_spread < 1e-8, "{:?}", replay.flights);
        assert!(flight.plan_spread < 1e-4, "{:?}", replay.flights);
    }
}

#[test]
fn physical_tasks_are_built_in_as_problem_md_defines_them() {
    let schedules = [
        ("vertical-hop-physical", [40, 25, 25]),
        ("forward-hop-physical", [30, 25, 25]),
        ("back-flip-physical", [30, 50, 20]),
        ("front-flip-physical", [60, 50, 20]),
    ];
    assert_eq!(PHYSICAL_TASKS.len(), schedules.len());
    for (name, [before, flight, after]) in schedules {
        let task = builtin(name).expect("built in");
        assert_eq!(task.actuation, Actuation::Knee);
        assert_eq!(task.scheme, Scheme::HermiteSimpson);
        assert_eq!(task.options, TaskOptions::physical());
        assert_eq!(task.options.friction, Some(0.8));
        assert_eq!(task.options.torque_limit, Some([50.0, 50.0]));
        let mut modes = vec![Mode::Stance; before];
        modes.extend(vec![Mode::Flight; flight]);
        modes.extend(vec![Mode::Stance; after]);
        assert_eq!(task.modes, modes, "{name}");
        // Same motion as the paper task: same x_init and goal state.
        let paper = builtin(paper_counterpart(name).expect("paired")).expect("built in");
        assert_eq!(task.x_init, paper.x_init);
        let goal = task.goal.as_ref().expect("goal");
        assert_eq!(goal.state, paper.goal.as_ref().expect("goal").state);
    }
}

/// Stretching keeps a task's motion, actuation, scheme and options; factor 1 is the task.
#[test]
fn stretched_tasks_keep_their_leg_and_motion() {
    use hopper::ocp::tasks::{BUILTIN_TASKS, stretched};
    for name in BUILTIN_TASKS.iter().skip(1).chain(&PHYSICAL_TASKS) {
        assert_eq!(stretched(name, 1), builtin(name), "{name}");
        let task = builtin(name).expect("built in");
        let long = stretched(name, 3).expect("stretches");
        assert_eq!(long.num_knots(), 3 * task.num_knots());
        assert!((long.params.h - task.params.h / 3.0).abs() < 1e-15);
        assert_eq!(long.scheme, task.scheme);
        assert_eq!(long.actuation, task.actuation);
        assert_eq!(long.options, task.options);
        assert_eq!(long.x_init, task.x_init);
        assert_eq!(
            long.goal.as_ref().map(|g| g.state),
            task.goal.map(|g| g.state)
        );
        assert_eq!(long.name, format!("{name}-x3"));
    }
    assert!(stretched("dynamics", 2).is_none());
    assert!(stretched("back-flip", 0).is_none());
}

#[test]
fn physical_back_flip_is_real_and_its_implicit_euler_twin_is_not() {
    let backend = Backend::native(default_native_options());
    let task = builtin("back-flip-physical").expect("built in");
    let file = solved(&task, &backend);
    assert_real(&file);
    // PROBLEM.md §9's measurement: within 0.007 rad and 2.5 mm.
    let replay = replay_file(&file, &ContinuousOptions::default()).expect("replays");
    assert!(replay.deviation.theta1.max(replay.deviation.theta2) < 0.01);
    assert!(replay.deviation.center < 0.003);

    // The same task under implicit Euler: it solves, but its plan is an artefact of the
    // integrator and the real leg does not follow it.
    let ie = Task {
        scheme: Scheme::ImplicitEuler,
        ..task
    };
    let ie_file = solved(&ie, &backend);
    let ie_replay = replay_file(&ie_file, &ContinuousOptions::default()).expect("replays");
    assert!(!ie_replay.confirmed, "{:?}", ie_replay.lines());
    assert!(ie_replay.deviation.theta1.max(ie_replay.deviation.theta2) > 0.5);
}

/// On the physical back flip the monotone rule with `SparseLdl` and the adaptive barrier
/// update (the default) with the pivoting fallback or with the LU solves (the default) all
/// reach the same optimum, and the plans are real.
#[test]
fn physical_back_flip_with_either_barrier_update() {
    use hopper::app::pipeline::LinearSolver;
    use hopper::solver::ipm::MuStrategy;
    let task = builtin("back-flip-physical").expect("built in");
    let monotone = Backend::Native(
        hopper::solver::ipm::IpmOptions {
            mu_strategy: MuStrategy::Monotone,
            ..default_native_options()
        },
        LinearSolver::SparseLdl,
    );
    let monotone = solve_task(&task, &monotone, None).expect("solve runs");
    assert_eq!(monotone.result.status, SolveStatus::Converged);
    for linear in [LinearSolver::PivotingFallback, LinearSolver::LuSolve] {
        let adaptive = Backend::Native(
            hopper::solver::ipm::IpmOptions {
                mu_strategy: MuStrategy::Adaptive,
                ..default_native_options()
            },
            linear,
        );
        let outcome = solve_task(&task, &adaptive, None).expect("solve runs");
        assert_eq!(outcome.result.status, SolveStatus::Converged, "{linear:?}");
        let (a, m) = (outcome.result.objective, monotone.result.objective);
        assert!(
            (a - m).abs() <= 1e-6 * m,
            "{linear:?}: adaptive {a} vs monotone {m}"
        );
        assert_real(&outcome.file);
    }
}

#[test]
fn physical_hops_and_front_flip_are_real() {
    let backend = Backend::native(default_native_options());
    for name in [
        "vertical-hop-physical",
        "forward-hop-physical",
        "front-flip-physical",
    ] {
        let file = solved(&builtin(name).expect("built in"), &backend);
        assert_real(&file);
    }
}

/// IPOPT on all four, and the same optimum as the native solver.
#[cfg(feature = "ipopt")]
#[test]
fn ipopt_plans_of_all_four_are_real_and_agree_with_native() {
    let ipopt = Backend::Ipopt(hopper::app::pipeline::default_ipopt_options());
    let native = Backend::native(default_native_options());
    for name in PHYSICAL_TASKS {
        let task = builtin(name).expect("built in");
        let file = solved(&task, &ipopt);
        assert_real(&file);
        let other = solved(&task, &native);
        let (a, b) = (file.solver.cost.unwrap(), other.solver.cost.unwrap());
        assert!(
            (a - b).abs() <= 1e-6 * a.abs(),
            "{name}: IPOPT {a} vs native {b}"
        );
        let dx = file
            .x
            .iter()
            .zip(&other.x)
            .flat_map(|(p, q)| p.iter().zip(q).map(|(u, v)| (u - v).abs()))
            .fold(0.0, f64::max);
        assert!(dx < 1e-4, "{name}: trajectories differ by {dx}");
    }
}
