//! Robustness of the native solver with its defaults on the physical tasks (PROBLEM.md §6,
//! Hermite–Simpson, `lu-solve`) from perturbed initial guesses: the starts of `hopper solve
//! TASK --starts N --sigma 0.1 --seed S` (states perturbed by 10% of 1 + |r|, controls
//! normal with a standard deviation of 10% of the torque limits), several starts from each
//! of several seeds.
//!
//! Every start converges on every physical task, which is what "at least 99%" means for
//! the [`STARTS`] × [`SEEDS`] starts a task gets here (one failure would be 90%). These
//! solves take 100–900 iterations of 20–40 ms each, so the test covers 10 starts per
//! task; README's *Robustness* section has the measurement over 100 starts per task
//! (seeds 1–5, starts 1–20, the CLI's multi-start): 100 / 100 / 99 / 100 on the vertical
//! hop, the forward hop, the back flip and the front flip, the one failure being start 8
//! of seed 2 on the back flip, outside the starts taken here.
//!
//! Two more starts are ones that converge only through the local-infeasibility fallbacks
//! (README, *Local infeasibility*): back-flip start 9 of seed 1 needs the monotone restart
//! (without it, `infeasible` after 541 iterations; with it, 749 iterations to the task's
//! minimum), front-flip start 9 of seed 1 the restoration phase's second attempt (436).
//!
//! The guesses are deterministic (seeded), and so is the solver.

use hopper::app::multistart::{MultiStartOptions, perturbed_guess};
use hopper::app::pipeline::{Backend, default_native_options, solve_task_from};
use hopper::ocp::tasks::{PHYSICAL_TASKS, builtin};
use rayon::prelude::*;

/// Seeds of the perturbations.
const SEEDS: [u64; 5] = [1, 2, 3, 4, 5];
/// Perturbed starts per seed (starts 1..=STARTS; start 0 would be the reference guess).
const STARTS: usize = 2;
/// Starts (task, seed, start) that only the fallbacks rescue.
const RESCUED: [(&str, u64, usize); 2] =
    [("back-flip-physical", 1, 9), ("front-flip-physical", 1, 9)];

#[test]
fn every_physical_task_converges_from_every_perturbed_start() {
    let backend = Backend::native(default_native_options());
    let runs: Vec<(&str, u64, usize)> = PHYSICAL_TASKS
        .iter()
        .flat_map(|&name| {
            SEEDS
                .iter()
                .flat_map(move |&seed| (1..=STARTS).map(move |start| (name, seed, start)))
        })
        .chain(RESCUED)
        .collect();
    // One parallel pass over every task's starts (they differ in cost by 10×).
    let failures: Vec<String> = runs
        .par_iter()
        .filter_map(|&(name, seed, start)| {
            let task = builtin(name).expect("a built-in task");
            let options = MultiStartOptions {
                starts: start + 1,
                seed,
                sigma: 0.1,
            };
            let guess = perturbed_guess(&task, &options, start);
            let summary = solve_task_from(&task, &backend, Some(&guess), None)
                .expect("a valid task and guess")
                .summary();
            (!summary.converged()).then(|| {
                format!(
                    "{name} seed {seed} start {start}: {:?} after {} iterations",
                    summary.status, summary.iterations
                )
            })
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} perturbed starts failed: {failures:#?}",
        failures.len(),
        runs.len()
    );
}
