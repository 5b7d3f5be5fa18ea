//! Multi-start: the task solved from its reference and from perturbed initial guesses in
//! parallel, the best converged solution kept, and the distinct local minima counted.
//!
//! Start 0 is the reference guess of PROBLEM.md §4. Start i > 0 perturbs it with Gaussian
//! noise of relative size σ: every state component of knots 1 … N−1 by σ·(1 + |r|)·ξ (x_0
//! stays x_init, which the constraints fix), every control by σ·U·ξ with U the task's torque
//! limit (50 N·m without one), the forces left at zero. The noise of start i comes from its
//! own ChaCha8 stream of the seed, so the starts are the same whatever the number of threads
//! and the order in which they finish.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::app::pipeline::{
    Backend, InitialGuess, SolveError, SolveOutcome, SolveSummary, TaskSolver,
};
use crate::model::Control;
use crate::ocp::Task;

/// Control scale of the perturbation without a torque limit, N·m.
pub const DEFAULT_CONTROL_SCALE: f64 = 50.0;

/// Two converged costs within this relative distance are the same local minimum.
pub const SAME_MINIMUM_RELATIVE: f64 = 1e-6;

/// How to multi-start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultiStartOptions {
    /// Number of starts (≥ 1), the reference included.
    pub starts: usize,
    /// Seed of the perturbations.
    pub seed: u64,
    /// Relative size σ (≥ 0) of the perturbations.
    pub sigma: f64,
}

impl Default for MultiStartOptions {
    fn default() -> Self {
        Self {
            starts: 1,
            seed: 0,
            sigma: 0.05,
        }
    }
}

/// One start's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartRecord {
    /// Start index (0: the reference guess).
    pub start: usize,
    /// Its solve.
    #[serde(flatten)]
    pub solve: SolveSummary,
    /// Index into [`MultiStartOutcome::minima`] of the minimum it converged to.
    pub minimum: Option<usize>,
}

/// A distinct local minimum found by the converged starts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LocalMinimum {
    /// Its cost (of the first start that found it).
    pub cost: f64,
    /// How many starts converged to it.
    pub count: usize,
    /// The first start that found it.
    pub first_start: usize,
}

/// What a multi-start found.
#[derive(Debug, Clone)]
pub struct MultiStartOutcome {
    /// Every start, in start order.
    pub starts: Vec<StartRecord>,
    /// The distinct minima of the converged starts, cheapest first.
    pub minima: Vec<LocalMinimum>,
    /// The start whose solution is kept: the cheapest converged one, or start 0 if none
    /// converged.
    pub best_start: usize,
    /// The kept solution.
    pub best: SolveOutcome,
}

impl MultiStartOutcome {
    /// Number of converged starts.
    pub fn converged(&self) -> usize {
        self.starts.iter().filter(|s| s.solve.converged()).count()
    }
}

/// The initial guess of start `start` (0: the reference).
pub fn perturbed_guess(task: &Task, options: &MultiStartOptions, start: usize) -> InitialGuess {
    let mut guess = InitialGuess::reference(task);
    if start == 0 || options.sigma == 0.0 {
        return guess;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    rng.set_stream(start as u64);
    let sigma = options.sigma;
    for x in guess.x.iter_mut().skip(1) {
        for v in x.iter_mut() {
            *v += sigma * (1.0 + v.abs()) * gaussian(&mut rng);
        }
    }
    let scale = task
        .options
        .torque_limit
        .unwrap_or([DEFAULT_CONTROL_SCALE; 2]);
    for u in &mut guess.u {
        *u = Control::new(
            sigma * scale[0] * gaussian(&mut rng),
            sigma * scale[1] * gaussian(&mut rng),
        );
    }
    guess
}

/// A standard normal sample (Box–Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    // Uniform in (0, 1]: 53 random bits, never 0.
    let uniform = |rng: &mut ChaCha8Rng| ((rng.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64;
    let (a, b) = (uniform(rng), uniform(rng));
    (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
}

/// Solves `task` from `options.starts` initial guesses, in parallel for the native solver
/// (one start per core; IPOPT's linear solver is not thread-safe, so its starts run one
/// after another), and keeps the cheapest converged solution. `progress` is called as
/// each start finishes (from the worker threads, in any order).
///
/// # Errors
/// [`SolveError`] if the task or the backend's options are invalid (then no start can
/// run); a start that does not converge is a record, not an error.
pub fn solve_multistart(
    task: &Task,
    backend: &Backend,
    options: &MultiStartOptions,
    progress: &(dyn Fn(&StartRecord) + Sync),
) -> Result<MultiStartOutcome, SolveError> {
    let starts = options.starts.max(1);
    // One transcription and one solver (its KKT structure analysed, its memory allocated)
    // per worker, reused for every start the worker takes: the results are those of fresh
    // solves (TaskSolver's contract), the set-up is paid once. Built here first, so that
    // an invalid task or backend is reported before any start runs.
    let first = TaskSolver::new(task, backend)?;
    let run = |solver: &mut TaskSolver,
               start: usize|
     -> Result<(StartRecord, SolveOutcome), SolveError> {
        let guess = perturbed_guess(task, options, start);
        let outcome = solver.solve(Some(&guess), None)?;
        let record = StartRecord {
            start,
            solve: outcome.summary(),
            minimum: None,
        };
        progress(&record);
        Ok((record, outcome))
    };
    let results: Vec<Result<(StartRecord, SolveOutcome), SolveError>> =
        if matches!(backend, Backend::Native(..)) {
            // The first worker to ask takes the solver built above; the others build theirs.
            let spare = std::sync::Mutex::new(Some(first));
            (0..starts)
                .into_par_iter()
                .map_init(
                    || {
                        let taken = spare.lock().ok().and_then(|mut s| s.take());
                        match taken {
                            Some(s) => Ok(s),
                            None => TaskSolver::new(task, backend),
                        }
                    },
                    |solver, start| match solver {
                        Ok(solver) => run(solver, start),
                        // Cannot happen (the same task and backend built above); reported
                        // as that construction's error would have been.
                        Err(_) => {
                            TaskSolver::new(task, backend).and_then(|mut s| run(&mut s, start))
                        }
                    },
                )
                .collect()
        } else {
            let mut solver = first;
            (0..starts).map(|start| run(&mut solver, start)).collect()
        };
    let mut records = Vec::with_capacity(starts);
    let mut outcomes = Vec::with_capacity(starts);
    for r in results {
        let (record, outcome) = r?;
        records.push(record);
        outcomes.push(outcome);
    }
    let minima = assign_minima(&mut records);
    let best_start = minima.first().map_or(0, |m| m.first_start);
    let best = outcomes.swap_remove(best_start);
    Ok(MultiStartOutcome {
        starts: records,
        minima,
        best_start,
        best,
    })
}

/// Groups the converged starts by cost (within [`SAME_MINIMUM_RELATIVE`]), cheapest first,
/// and records each start's minimum.
fn assign_minima(records: &mut [StartRecord]) -> Vec<LocalMinimum> {
    let mut order: Vec<usize> = (0..records.len())
        .filter(|&i| records[i].solve.converged() && records[i].solve.cost.is_finite())
        .collect();
    order.sort_by(|&a, &b| {
        records[a]
            .solve
            .cost
            .total_cmp(&records[b].solve.cost)
            .then(records[a].start.cmp(&records[b].start))
    });
    let mut minima: Vec<LocalMinimum> = Vec::new();
    for i in order {
        let cost = records[i].solve.cost;
        let same = minima.last().is_some_and(|m| {
            (cost - m.cost).abs() <= SAME_MINIMUM_RELATIVE * m.cost.abs().max(1.0)
        });
        if same {
            if let Some(m) = minima.last_mut() {
                m.count += 1;
                m.first_start = m.first_start.min(records[i].start);
            }
        } else {
            minima.push(LocalMinimum {
                cost,
                count: 1,
                first_start: records[i].start,
            });
        }
        records[i].minimum = Some(minima.len() - 1);
    }
    minima
}
