//! `TaskSolver`: one transcription and one solver (structure analysed, memory allocated
//! once), solved from many guesses, gives every time the result of a fresh solve from the
//! same guess, to the bit; and it rejects a guess of the wrong size as a fresh solve does.

use hopper::app::multistart::{MultiStartOptions, perturbed_guess};
use hopper::app::pipeline::{
    Backend, InitialGuess, SolveError, SolveOutcome, TaskSolver, default_native_options,
    solve_task_from,
};
use hopper::ocp::tasks;

/// Asserts that two outcomes are the same solve: status, iterations, and every primal and
/// dual value to the bit.
fn assert_same(label: &str, reused: &SolveOutcome, fresh: &SolveOutcome) {
    let (a, b) = (&reused.result, &fresh.result);
    assert_eq!(a.status, b.status, "{label}: status");
    assert_eq!(a.iterations, b.iterations, "{label}: iterations");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.x), bits(&b.x), "{label}: x");
    assert_eq!(bits(&a.y), bits(&b.y), "{label}: y");
    assert_eq!(
        a.objective.to_bits(),
        b.objective.to_bits(),
        "{label}: objective"
    );
}

#[test]
fn a_reused_task_solver_gives_the_fresh_solves_to_the_bit() {
    let backend = Backend::native(default_native_options());
    for name in ["dynamics", "vertical-hop", "back-flip"] {
        let task = tasks::builtin(name).expect("built-in task");
        let options = MultiStartOptions {
            starts: 8,
            seed: 3,
            sigma: 0.1,
        };
        let mut solver = TaskSolver::new(&task, &backend).expect("valid task");
        // Perturbed starts, the reference in between (the reference's initial point must be
        // restored after a perturbed one), and a start again after the reference.
        for start in [5, 0, 2, 7] {
            let guess = (start > 0).then(|| perturbed_guess(&task, &options, start));
            let reused = solver.solve(guess.as_ref(), None).expect("solve");
            let fresh = solve_task_from(&task, &backend, guess.as_ref(), None).expect("solve");
            assert_same(&format!("{name} start {start}"), &reused, &fresh);
        }
    }
}

#[test]
fn a_task_solver_rejects_a_guess_of_the_wrong_size() {
    let backend = Backend::native(default_native_options());
    let task = tasks::builtin("vertical-hop").expect("built-in task");
    let mut solver = TaskSolver::new(&task, &backend).expect("valid task");
    let mut guess = InitialGuess::reference(&task);
    guess.u.pop();
    let err = solver.solve(Some(&guess), None).expect_err("a short guess");
    assert!(matches!(err, SolveError::Guess(_)), "{err:?}");
    // The solver is still usable, and still gives the reference solve.
    let reused = solver.solve(None, None).expect("solve");
    let fresh = solve_task_from(&task, &backend, None, None).expect("solve");
    assert_same("vertical-hop after a rejected guess", &reused, &fresh);
}
