//! Benchmark of the native interior-point solver on the stage-structured pendulum
//! swing-up (tests/solver_common/pendulum.rs) at 100, 400 and 1,600 knots: time per
//! converged solve from the cold start, and time per interior-point iteration. Both
//! should grow linearly with the number of knots (the KKT matrix is block-banded). Also
//! one KKT factorization with each KKT solver.
//!
//! `cargo bench --bench solver_ocp`

#[path = "../tests/solver_common/pendulum.rs"]
mod pendulum;

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hopper::solver::SolveStatus;
use hopper::solver::ipm::kkt::{FactorizationKind, FaerLdlt, KktSolver, SparseLdl};
use hopper::solver::ipm::{IpmOptions, IpmSolver};
use pendulum::Pendulum;

const KNOTS: [usize; 3] = [100, 400, 1600];

fn problem(knots: usize) -> Pendulum {
    let mut p = Pendulum::new(knots, 4.0);
    p.u_max = 20.0;
    p
}

fn bench_solve(c: &mut Criterion) {
    let mut group = c.benchmark_group("pendulum_solve");
    group.sample_size(20);
    for knots in KNOTS {
        let p = problem(knots);
        let mut solver: IpmSolver = IpmSolver::new(&p, IpmOptions::default()).expect("valid");
        let r = solver.solve(&p, None, None).expect("matching");
        assert_eq!(r.status, SolveStatus::Converged, "{knots} knots");
        eprintln!(
            "pendulum {knots} knots: {} variables, {} constraints, {} iterations",
            r.x.len(),
            r.y.len(),
            r.iterations
        );
        group.bench_with_input(BenchmarkId::from_parameter(knots), &p, |b, p| {
            b.iter(|| black_box(solver.solve(p, None, None).expect("matching")))
        });
    }
    group.finish();
}

fn bench_iteration(c: &mut Criterion) {
    let mut group = c.benchmark_group("pendulum_per_iteration");
    group.sample_size(20);
    for knots in KNOTS {
        let p = problem(knots);
        let mut solver: IpmSolver = IpmSolver::new(&p, IpmOptions::default()).expect("valid");
        group.bench_with_input(BenchmarkId::from_parameter(knots), &p, |b, p| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let t = Instant::now();
                    let r = black_box(solver.solve(p, None, None).expect("matching"));
                    total += t.elapsed() / r.iterations.max(1) as u32;
                }
                total
            })
        });
    }
    group.finish();
}

fn bench_factorization(c: &mut Criterion) {
    // One numeric LDLᵀ factorization of a KKT matrix of the problem's structure: the
    // default SparseLdl against faer's simplicial and supernodal factorizations.
    let mut group = c.benchmark_group("pendulum_kkt_factor");
    group.sample_size(30);
    for knots in KNOTS {
        let p = problem(knots);
        let solver: IpmSolver = IpmSolver::new(&p, IpmOptions::default()).expect("valid");
        let pattern = solver.kkt_pattern().clone();
        // A quasi-definite matrix of this structure: unit primal diagonal, small
        // off-diagonal entries, −1e-8 on the dual diagonal.
        let mut values = vec![0.01; pattern.nnz()];
        for (i, &slot) in pattern.diag_slots().iter().enumerate() {
            values[slot] = if pattern.dual_rows()[i] { -1e-8 } else { 1.0 };
        }
        let mut sparse = SparseLdl::new(&pattern).expect("analysis");
        group.bench_with_input(BenchmarkId::new("SparseLdl", knots), &values, |b, v| {
            b.iter(|| black_box(sparse.factor(v).expect("length")))
        });
        for kind in [FactorizationKind::Simplicial, FactorizationKind::Supernodal] {
            let mut ldlt = FaerLdlt::with_kind(&pattern, kind).expect("analysis");
            group.bench_with_input(
                BenchmarkId::new(format!("Faer{kind:?}"), knots),
                &values,
                |b, v| b.iter(|| black_box(ldlt.factor(v).expect("length"))),
            );
        }
    }
    group.finish();
}

criterion_group!(benches, bench_solve, bench_iteration, bench_factorization);
criterion_main!(benches);
