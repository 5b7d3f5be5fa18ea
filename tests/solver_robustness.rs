//! Robustness of the native solver with its defaults from perturbed initial guesses (the
//! multi-start of `hopper solve TASK --starts N --sigma 0.1 --seed S`: states perturbed by
//! 10% of 1 + |r|, random controls): at least 99% of the starts converge on every paper task.
//!
//! The perturbed guesses are deterministic (seeded), and so is the solver, so every run
//! sees the same starts and the same outcomes; the bound leaves room for one start in 100
//! to end elsewhere on another platform's floating point. Measured with the defaults
//! (README, Performance, 2026-12-25): 200 / 200 on every paper task over seeds 1 and 2
//! (with the inertia test alone in place of the default curvature test: dynamics and back
//! flip 199 / 200; without the line search's filter reset as well: 200, 200, 198, 199).

use hopper::app::multistart::{MultiStartOptions, solve_multistart};
use hopper::app::pipeline::{Backend, default_native_options};
use hopper::ocp::tasks::builtin;

/// Converged starts of `name` from `starts` starts with seed `seed` (start 0 is the
/// reference).
fn converged(name: &str, seed: u64, starts: usize) -> usize {
    let task = builtin(name).expect("a built-in task");
    let backend = Backend::native(default_native_options());
    let options = MultiStartOptions {
        starts,
        seed,
        sigma: 0.1,
    };
    solve_multistart(&task, &backend, &options, &|_| {})
        .expect("valid task and options")
        .converged()
}

fn assert_robust(name: &str, seeds: &[u64]) {
    let starts = 100;
    let total: usize = seeds.iter().map(|&s| converged(name, s, starts)).sum();
    let all = starts * seeds.len();
    assert!(
        100 * total >= 99 * all,
        "{name}: {total} of {all} perturbed starts converged (seeds {seeds:?})"
    );
}

#[test]
fn the_flips_converge_from_99_percent_of_perturbed_starts() {
    assert_robust("back-flip", &[1, 2]);
    assert_robust("front-flip", &[1, 2]);
}

#[test]
fn the_pure_dynamics_task_converges_from_99_percent_of_perturbed_starts() {
    assert_robust("dynamics", &[1, 2]);
}

#[test]
fn the_hops_converge_from_99_percent_of_perturbed_starts() {
    assert_robust("vertical-hop", &[1]);
    assert_robust("forward-hop", &[1]);
}
