#[path = "../tests/kkt_common/hopper_kkt.rs"]
mod hopper_kkt;
use hopper::ocp::Scheme;
use hopper::solver::ipm::kkt::{KktSolver, SparseLdl};
use hopper_kkt::*;
use std::time::Instant;
fn main() {
    let kkt = kkt_at_initial_point(&task_nlp("back-flip", Scheme::ImplicitEuler), 1e-8, 1e-8);
    for (label, mut s) in [("one-pass", SparseLdl::new(&kkt.pattern).unwrap()), ("balanced", SparseLdl::balanced(&kkt.pattern).unwrap())] {
        let rhs: Vec<f64> = (0..kkt.pattern.dim()).map(|i| ((i * 37 % 101) as f64) / 50.0 - 1.0).collect();
        let mut best_f = f64::MAX; let mut best_s = f64::MAX; let mut chk = 0.0;
        for _ in 0..5 {
            let t = Instant::now();
            for _ in 0..300 { std::hint::black_box(s.factor(&kkt.values).unwrap()); }
            best_f = best_f.min(t.elapsed().as_secs_f64() / 300.0 * 1e6);
            let t = Instant::now();
            for _ in 0..300 { let mut x = rhs.clone(); s.solve(&mut x).unwrap(); chk = x.iter().sum::<f64>(); }
            best_s = best_s.min(t.elapsed().as_secs_f64() / 300.0 * 1e6);
        }
        println!("{label}: factor {best_f:.1} µs, solve {best_s:.1} µs, refinement steps {}, checksum {chk:e}", s.refinement_steps());
    }
}
