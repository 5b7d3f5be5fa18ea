//! The paper's five tasks solved by the native interior-point method to the §4 tolerance,
//! the pure-dynamics optimum against the simulator, and the physical options.

use hopper::app::pipeline::{Backend, SolveOutcome, simulate_task, solve_task};
use hopper::io::trajectory_of;
use hopper::model::{Control, Mode, kinematics};
use hopper::ocp::tasks;
use hopper::solver::SolveStatus;
use hopper::solver::ipm::IpmOptions;

fn solve(task: &hopper::ocp::Task) -> SolveOutcome {
    let backend = Backend::native(IpmOptions::default());
    solve_task(task, &backend, None).expect("the task transcribes and the options are valid")
}

fn assert_converged(name: &str, o: &SolveOutcome) {
    assert_eq!(
        o.result.status,
        SolveStatus::Converged,
        "{name}: {:?}",
        o.result.status
    );
    // PROBLEM.md §4, judged on the §2 form of every condition
    assert!(
        o.residuals.max() <= 1e-8,
        "{name}: residuals {:?}",
        o.residuals
    );
    assert!(
        o.result.dual_infeasibility <= 1e-6,
        "{name}: dual {}",
        o.result.dual_infeasibility
    );
    assert_eq!(o.file.solver.status, "converged");
    assert_eq!(o.file.x.len(), o.file.modes.len());
}

#[test]
fn every_task_converges_to_the_strict_tolerance() {
    for name in tasks::BUILTIN_TASKS {
        let task = tasks::builtin(name).unwrap();
        let o = solve(&task);
        assert_converged(name, &o);
        // the goal holds on the components PROBLEM.md §4 constrains
        if let Some(goal) = &task.goal {
            let last = o.file.x.last().unwrap();
            for &i in &goal.components {
                assert!(
                    (last[i] - goal.state[i]).abs() <= 1e-8,
                    "{name}: goal component {i}"
                );
            }
        }
    }
}

#[test]
fn dynamics_optimum_equals_the_simulator_rollout() {
    let task = tasks::builtin("dynamics").unwrap();
    let o = solve(&task);
    assert_converged("dynamics", &o);
    let sim = simulate_task(&task, &vec![Control::zeros(); task.num_steps()]).unwrap();
    let traj = trajectory_of(&o.file);
    let mut worst: f64 = 0.0;
    for (a, b) in traj.x.iter().zip(&sim.rollout.x) {
        worst = worst.max((a - b).amax());
    }
    for (a, b) in traj.lambda.iter().zip(&sim.rollout.lambda) {
        worst = worst.max((a - b).amax() / 100.0); // N, against forces of order 50 N
    }
    assert!(worst <= 1e-8, "optimum and rollout differ by {worst:e}");
    assert!(traj.u.iter().all(|u| u.amax() <= 1e-12));
}

#[test]
fn hops_with_foot_clearance_and_unilateral_contact_converge_and_satisfy_both() {
    for name in ["vertical-hop", "forward-hop"] {
        let seed = solve(&tasks::builtin(name).unwrap());
        // the seed formulation's optimum digs the foot into the ground and pulls on it
        let p = tasks::builtin(name).unwrap().params;
        let lowest_foot = seed
            .file
            .x
            .iter()
            .map(|x| kinematics::foot(&p, &nalgebra::Vector4::new(x[0], x[1], x[2], x[3]))[1])
            .fold(f64::INFINITY, f64::min);
        let most_pull = seed
            .file
            .lambda
            .iter()
            .map(|l| l[1])
            .fold(f64::INFINITY, f64::min);
        assert!(
            lowest_foot < -0.05 && most_pull < -100.0,
            "{name}: foot {lowest_foot}, λy {most_pull}"
        );

        let mut task = tasks::builtin(name).unwrap();
        task.options.foot_clearance = true;
        task.options.unilateral = true;
        let o = solve(&task);
        assert_converged(name, &o);
        let traj = trajectory_of(&o.file);
        for (k, x) in traj.x.iter().enumerate() {
            if task.modes[k] == Mode::Flight {
                let q = nalgebra::Vector4::new(x[0], x[1], x[2], x[3]);
                let h = kinematics::foot(&task.params, &q)[1];
                assert!(h >= -1e-8, "{name}: foot at {h} m in flight knot {k}");
            }
        }
        for (k, l) in traj.lambda.iter().enumerate() {
            if task.modes[k + 1] == Mode::Stance {
                assert!(l[1] >= -1e-8, "{name}: λy = {} at step {k}", l[1]);
            }
        }
        assert!(o.file.options.foot_clearance);
        assert!(o.file.options.unilateral);
        assert!(o.file.solver.cost.unwrap() > seed.file.solver.cost.unwrap());
    }
}
