//! Solve times of the NLP backends on the transcribed tasks (the NLP is built once, outside
//! the timing; `hopper bench` times the whole task-to-solution path instead).
//!
//! - `solve/native/TASK`, `solve/ipopt/TASK` (feature `ipopt`): a full solve of each of
//!   the five tasks from the reference initial guess, default options.
//! - `stretched/native/full/KNOTS`: full native solves of the vertical hop stretched to 75
//!   and 300 knots (h shrunk so the motion is the same); 1,200 knots only with
//!   `HOPPER_BENCH_LARGE=1`, because the native solver currently needs over a thousand
//!   iterations there (a minute per solve).
//! - `stretched/native/8-iterations/KNOTS`: the first 8 iterations (`max_iter` 8; every size
//!   needs more) at 75, 300 and 1,200 knots: the cost of an iteration as N grows,
//!   whatever the iteration count.
//!
//! Short settings (10 samples, 2 s of measurement) keep `cargo bench --bench solve` to
//! about a minute on a 2-core machine. Before each benchmark one solve's status and
//! iteration count are printed to stderr, so that a benchmark of a failing solve is seen.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hopper::ocp::HopperNlp;
use hopper::ocp::tasks::{BUILTIN_TASKS, builtin, stretched_vertical_hop};
use hopper::solver::SolveResult;
use hopper::solver::ipm::{self, IpmOptions};

fn nlp(task: Option<hopper::ocp::Task>, what: &str) -> HopperNlp {
    let task = task.unwrap_or_else(|| panic!("no task {what}"));
    HopperNlp::new(task).unwrap_or_else(|error| panic!("{what}: {error}"))
}

fn native(nlp: &HopperNlp, options: &IpmOptions) -> SolveResult {
    ipm::solve(nlp, options).unwrap_or_else(|error| panic!("native solve: {error}"))
}

#[cfg(feature = "ipopt")]
fn ipopt(nlp: &HopperNlp) -> SolveResult {
    use hopper::solver::ipopt::{IpoptOptions, solve_ipopt};
    solve_ipopt(nlp, &IpoptOptions::default()).unwrap_or_else(|error| panic!("IPOPT: {error}"))
}

fn announce(id: &str, result: &SolveResult) {
    eprintln!(
        "{id}: {} after {} iterations",
        result.status, result.iterations
    );
}

fn tasks(c: &mut Criterion) {
    let options = IpmOptions::default();
    let mut group = c.benchmark_group("solve");
    for name in BUILTIN_TASKS {
        let problem = nlp(builtin(name), name);
        announce(&format!("solve/native/{name}"), &native(&problem, &options));
        group.bench_with_input(BenchmarkId::new("native", name), &problem, |b, p| {
            b.iter(|| native(black_box(p), &options))
        });
        #[cfg(feature = "ipopt")]
        {
            announce(&format!("solve/ipopt/{name}"), &ipopt(&problem));
            group.bench_with_input(BenchmarkId::new("ipopt", name), &problem, |b, p| {
                b.iter(|| ipopt(black_box(p)))
            });
        }
    }
    group.finish();
}

fn stretched(c: &mut Criterion) {
    let large = std::env::var_os("HOPPER_BENCH_LARGE").is_some_and(|v| v == "1");
    let mut group = c.benchmark_group("stretched/native");
    let full = IpmOptions::default();
    let full_factors: &[usize] = if large { &[1, 4, 16] } else { &[1, 4] };
    for &factor in full_factors {
        let problem = nlp(stretched_vertical_hop(factor), "stretched vertical hop");
        let knots = 75 * factor;
        announce(
            &format!("stretched/native/full/{knots}"),
            &native(&problem, &full),
        );
        group.bench_with_input(BenchmarkId::new("full", knots), &problem, |b, p| {
            b.iter(|| native(black_box(p), &full))
        });
    }
    let capped = IpmOptions {
        max_iter: 8,
        ..IpmOptions::default()
    };
    for factor in [1, 4, 16] {
        let problem = nlp(stretched_vertical_hop(factor), "stretched vertical hop");
        let knots = 75 * factor;
        announce(
            &format!("stretched/native/8-iterations/{knots}"),
            &native(&problem, &capped),
        );
        group.bench_with_input(BenchmarkId::new("8-iterations", knots), &problem, |b, p| {
            b.iter(|| native(black_box(p), &capped))
        });
    }
    group.finish();
}

fn short() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

criterion_group! {
    name = benches;
    config = short();
    targets = tasks, stretched
}
criterion_main!(benches);
