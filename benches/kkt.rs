//! Benchmark of one KKT factorization and one solve (with its iterative refinement) by
//! each KKT solver, on the reduced KKT matrix of the back-flip (100 knots, implicit Euler,
//! dimension 2199) and of the physical back-flip (Hermite–Simpson, dimension 9446) at the
//! task's initial point (tests/kkt_common/hopper_kkt.rs: Hessian and Jacobian there,
//! Σ + δ_w on the primal diagonal, −δ_c on equalities).
//!
//! `cargo bench --bench kkt`

#[path = "../tests/kkt_common/hopper_kkt.rs"]
mod hopper_kkt;

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hopper::ocp::Scheme;
use hopper::solver::ipm::kkt::{BlockLdl, FaerLdlt, KktSolver, SparseLdl};
use hopper_kkt::{Kkt, kkt_at_initial_point, task_nlp};

const MATRICES: [(&str, Scheme); 2] = [
    ("back-flip", Scheme::ImplicitEuler),
    ("back-flip-physical", Scheme::HermiteSimpson),
];

fn matrix(name: &str, scheme: Scheme) -> Kkt {
    kkt_at_initial_point(&task_nlp(name, scheme), 1e-8, 1e-8)
}

/// Factor and solve benchmarks of solver `K` on `kkt`.
fn bench_solver<K: KktSolver>(c: &mut Criterion, label: &str, name: &str, kkt: &Kkt) {
    let mut solver = K::new(&kkt.pattern).expect("analysis");
    let inertia = solver.factor(&kkt.values).expect("length");
    assert_eq!(inertia.zero, 0, "{label} on {name}: {inertia:?}");
    let samples = if kkt.pattern.dim() > 5000 { 20 } else { 60 };
    let mut group = c.benchmark_group(format!("kkt_factor/{name}"));
    group.sample_size(samples);
    group.bench_function(BenchmarkId::from_parameter(label), |b| {
        b.iter(|| black_box(solver.factor(black_box(&kkt.values)).expect("length")))
    });
    group.finish();
    solver.factor(&kkt.values).expect("length");
    let rhs: Vec<f64> = (0..kkt.pattern.dim())
        .map(|i| ((i * 37 % 101) as f64) / 50.0 - 1.0)
        .collect();
    let mut x = rhs.clone();
    let mut group = c.benchmark_group(format!("kkt_solve/{name}"));
    group.sample_size(samples);
    group.bench_function(BenchmarkId::from_parameter(label), |b| {
        b.iter(|| {
            x.copy_from_slice(&rhs);
            black_box(solver.solve(&mut x).expect("factored"))
        })
    });
    group.finish();
}

fn bench_kkt(c: &mut Criterion) {
    for (name, scheme) in MATRICES {
        let kkt = matrix(name, scheme);
        let sparse = SparseLdl::new(&kkt.pattern).expect("analysis");
        let mut block = BlockLdl::new(&kkt.pattern).expect("stage structure");
        block.factor(&kkt.values).expect("length");
        eprintln!(
            "{name} ({}): dim {}, nnz {}, nnz(L) SparseLdl {} ({} multiply-adds); BlockLdl {} stages of ≤ {} \
             unknowns, border ≤ {}, {} multiply-adds, {} 2×2 pivots",
            scheme.name(),
            kkt.pattern.dim(),
            kkt.pattern.nnz(),
            sparse.factor_len(),
            sparse.update_count(),
            block.num_stages(),
            block.max_stage_dim(),
            block.max_border_dim(),
            block.update_count(),
            block.two_by_two_pivots()
        );
        bench_solver::<SparseLdl>(c, "SparseLdl", name, &kkt);
        bench_solver::<FaerLdlt>(c, "FaerLdlt", name, &kkt);
        bench_solver::<BlockLdl>(c, "BlockLdl", name, &kkt);
    }
}

criterion_group!(benches, bench_kkt);
criterion_main!(benches);
