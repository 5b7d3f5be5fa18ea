//! Cost of one simulator step and of the step derivatives the optimizer evaluates.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hopper::model::step::{ImplicitEuler, StepPoint, Transcription};
use hopper::model::{Actuation, Control, Force, Mode, Params, State};
use hopper::ocp::tasks;
use hopper::sim::simulate_step;

fn bench(c: &mut Criterion) {
    let params = Params::default();
    let scheme = ImplicitEuler::new(&params, Actuation::Seed);
    let x = tasks::hanging_state();
    let u = Control::zeros();
    for (name, mode) in [
        ("sim_step/stance", Mode::Stance),
        ("sim_step/flight", Mode::Flight),
    ] {
        c.bench_function(name, |b| {
            b.iter(|| {
                simulate_step(
                    &params,
                    &scheme,
                    0,
                    black_box(&x),
                    &u,
                    mode,
                    (x, Force::zeros()),
                    1e-12,
                    50,
                )
            })
        });
    }
    let x1 = State::from([0.01, -0.49, 3.15, 1.6, 0.1, 0.2, 0.5, -0.3]);
    let lambda = Force::new(1.0, 20.0);
    let point = StepPoint {
        x: &x,
        x_next: &x1,
        u: &u,
        lambda: &lambda,
    };
    let y = State::from([0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.7, -0.8]);
    c.bench_function("step/residual", |b| {
        b.iter(|| scheme.residual(black_box(&point)))
    });
    c.bench_function("step/jacobian", |b| {
        b.iter(|| scheme.jacobian(black_box(&point)))
    });
    c.bench_function("step/weighted_hessian", |b| {
        b.iter(|| scheme.weighted_hessian(black_box(&point), black_box(&y)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
