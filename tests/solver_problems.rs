//! The native interior-point solver on small problems with known solutions.
// Dense index loops over tiny vectors read like the formulas they check.
#![allow(clippy::needless_range_loop)]

use hopper::solver::ipm::{
    IpmError, IpmOptions, IpmSolver, IterationRecord, MuStrategy, StepKind, WarmStart,
};
use hopper::solver::{EvalError, Nlp, SolveResult, SolveStatus, SparsityPattern};
use nalgebra::{DMatrix, DVector};
use std::borrow::Cow;

#[path = "rng_support/lcg.rs"]
mod lcg;
use lcg::Lcg;

type ScalarFn = dyn Fn(&[f64]) -> f64;
type VectorFn = dyn Fn(&[f64], &mut [f64]);
type HessianFn = dyn Fn(&[f64], f64, &[f64], &mut [f64]);

/// A problem given by closures over dense derivative rules (test helper).
struct Problem {
    n: usize,
    m: usize,
    x_l: Vec<f64>,
    x_u: Vec<f64>,
    g_l: Vec<f64>,
    g_u: Vec<f64>,
    x0: Vec<f64>,
    f: Box<ScalarFn>,
    grad: Box<VectorFn>,
    g: Box<VectorFn>,
    jac: SparsityPattern,
    jac_v: Box<VectorFn>,
    hess: SparsityPattern,
    hess_v: Box<HessianFn>,
}

impl Nlp for Problem {
    fn num_variables(&self) -> usize {
        self.n
    }
    fn num_constraints(&self) -> usize {
        self.m
    }
    fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        l.copy_from_slice(&self.x_l);
        u.copy_from_slice(&self.x_u);
    }
    fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        l.copy_from_slice(&self.g_l);
        u.copy_from_slice(&self.g_u);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x0);
    }
    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        Ok((self.f)(x))
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        (self.grad)(x, g);
        Ok(())
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        (self.g)(x, g);
        Ok(())
    }
    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Borrowed(&self.jac)
    }
    fn jacobian_values(&self, x: &[f64], v: &mut [f64]) -> Result<(), EvalError> {
        (self.jac_v)(x, v);
        Ok(())
    }
    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Borrowed(&self.hess)
    }
    fn hessian_values(&self, x: &[f64], s: f64, y: &[f64], v: &mut [f64]) -> Result<(), EvalError> {
        (self.hess_v)(x, s, y, v);
        Ok(())
    }
}

fn pattern(entries: &[(usize, usize)]) -> SparsityPattern {
    let mut p = SparsityPattern::default();
    for &(r, c) in entries {
        p.push(r, c);
    }
    p
}

fn dense_pattern(rows: usize, cols: usize) -> SparsityPattern {
    let mut p = SparsityPattern::default();
    for r in 0..rows {
        for c in 0..cols {
            p.push(r, c);
        }
    }
    p
}

fn lower_pattern(n: usize) -> SparsityPattern {
    let mut p = SparsityPattern::default();
    for r in 0..n {
        for c in 0..=r {
            p.push(r, c);
        }
    }
    p
}

fn solve_logged(nlp: &dyn Nlp, options: IpmOptions) -> (SolveResult, Vec<IterationRecord>) {
    let mut solver: IpmSolver = IpmSolver::new(nlp, options).expect("valid problem");
    let mut log = Vec::new();
    let result = solver
        .solve(nlp, None, Some(&mut |r: &IterationRecord| log.push(*r)))
        .expect("matching problem");
    if std::env::var_os("HOPPER_SHOW_LOG").is_some() {
        println!("{}", IterationRecord::HEADER);
        for rec in &log {
            println!("{rec}");
        }
        println!("status {}", result.status);
    }
    (result, log)
}

/// The data of an equality-constrained QP.
struct Qp {
    q: DMatrix<f64>,
    c: DVector<f64>,
    a: DMatrix<f64>,
    b: DVector<f64>,
}

/// min ½ xᵀQx + cᵀx s.t. A x = b, Q positive definite, no bounds.
fn equality_qp(seed: u64, x0: Vec<f64>) -> (Problem, Qp) {
    let (n, m) = (6, 3);
    let mut rng = Lcg(seed);
    let b_mat = DMatrix::from_fn(n, n, |_, _| rng.next());
    let q = &b_mat * b_mat.transpose() + DMatrix::identity(n, n);
    let c = DVector::from_fn(n, |_, _| rng.next());
    let a = DMatrix::from_fn(m, n, |_, _| rng.next());
    let b = DVector::from_fn(m, |_, _| rng.next());
    let data = Qp { q, c, a, b };
    let (q1, q2, q3) = (data.q.clone(), data.q.clone(), data.q.clone());
    let (c1, c2) = (data.c.clone(), data.c.clone());
    let (a1, a2) = (data.a.clone(), data.a.clone());
    let p = Problem {
        n,
        m,
        x_l: vec![f64::NEG_INFINITY; n],
        x_u: vec![f64::INFINITY; n],
        g_l: data.b.iter().copied().collect(),
        g_u: data.b.iter().copied().collect(),
        x0,
        f: Box::new(move |x| {
            let x = DVector::from_column_slice(x);
            0.5 * (x.transpose() * &q1 * &x)[(0, 0)] + c1.dot(&x)
        }),
        grad: Box::new(move |x, g| {
            let r = &q2 * DVector::from_column_slice(x) + &c2;
            g.copy_from_slice(r.as_slice());
        }),
        g: Box::new(move |x, g| {
            let r = &a1 * DVector::from_column_slice(x);
            g.copy_from_slice(r.as_slice());
        }),
        jac: dense_pattern(m, n),
        jac_v: Box::new(move |_, v| {
            let mut k = 0;
            for i in 0..m {
                for j in 0..n {
                    v[k] = a2[(i, j)];
                    k += 1;
                }
            }
        }),
        hess: lower_pattern(n),
        hess_v: Box::new(move |_, s, _, v| {
            let mut k = 0;
            for r in 0..n {
                for c in 0..=r {
                    v[k] = s * q3[(r, c)];
                    k += 1;
                }
            }
        }),
    };
    (p, data)
}

#[test]
fn equality_qp_converges_in_one_newton_step_from_any_start() {
    for (seed, start) in [(1u64, 0.0), (7, 5.0), (42, -30.0), (99, 1e3)] {
        let mut rng = Lcg(seed + 1000);
        let x0: Vec<f64> = (0..6).map(|_| start * (1.0 + rng.next())).collect();
        let (p, Qp { q, c, a, b }) = equality_qp(seed, x0);
        // Dense KKT solution: [Q Aᵀ; A 0] [x; y] = [−c; b].
        let (n, m) = (6, 3);
        let mut k = DMatrix::zeros(n + m, n + m);
        k.view_mut((0, 0), (n, n)).copy_from(&q);
        k.view_mut((0, n), (n, m)).copy_from(&a.transpose());
        k.view_mut((n, 0), (m, n)).copy_from(&a);
        let mut rhs = DVector::zeros(n + m);
        for j in 0..n {
            rhs[j] = -c[j];
        }
        for i in 0..m {
            rhs[n + i] = b[i];
        }
        let sol = k.lu().solve(&rhs).expect("nonsingular KKT");
        let (result, _) = solve_logged(&p, IpmOptions::default());
        assert_eq!(result.status, SolveStatus::Converged, "seed {seed}");
        assert_eq!(result.iterations, 1, "seed {seed}: one Newton step");
        for j in 0..n {
            assert!(
                (result.x[j] - sol[j]).abs() <= 1e-9 * (1.0 + sol[j].abs()),
                "x[{j}]"
            );
        }
        for i in 0..m {
            assert!(
                (result.y[i] - sol[n + i]).abs() <= 1e-8 * (1.0 + sol[n + i].abs()),
                "y[{i}]"
            );
        }
        assert!(result.max_constraint_violation <= 1e-8);
        assert!(result.dual_infeasibility <= 1e-6);
    }
}

fn hs071() -> Problem {
    Problem {
        n: 4,
        m: 2,
        x_l: vec![1.0; 4],
        x_u: vec![5.0; 4],
        g_l: vec![25.0, 40.0],
        g_u: vec![f64::INFINITY, 40.0],
        x0: vec![1.0, 5.0, 5.0, 1.0],
        f: Box::new(|x| x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]),
        grad: Box::new(|x, g| {
            g[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
            g[1] = x[0] * x[3];
            g[2] = x[0] * x[3] + 1.0;
            g[3] = x[0] * (x[0] + x[1] + x[2]);
        }),
        g: Box::new(|x, g| {
            g[0] = x[0] * x[1] * x[2] * x[3];
            g[1] = x.iter().map(|v| v * v).sum();
        }),
        jac: dense_pattern(2, 4),
        jac_v: Box::new(|x, v| {
            v[0] = x[1] * x[2] * x[3];
            v[1] = x[0] * x[2] * x[3];
            v[2] = x[0] * x[1] * x[3];
            v[3] = x[0] * x[1] * x[2];
            for j in 0..4 {
                v[4 + j] = 2.0 * x[j];
            }
        }),
        hess: lower_pattern(4),
        hess_v: Box::new(|x, s, y, v| {
            // Order: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3)
            v[0] = s * 2.0 * x[3] + 2.0 * y[1];
            v[1] = s * x[3] + y[0] * x[2] * x[3];
            v[2] = 2.0 * y[1];
            v[3] = s * x[3] + y[0] * x[1] * x[3];
            v[4] = y[0] * x[0] * x[3];
            v[5] = 2.0 * y[1];
            v[6] = s * (2.0 * x[0] + x[1] + x[2]) + y[0] * x[1] * x[2];
            v[7] = s * x[0] + y[0] * x[0] * x[2];
            v[8] = s * x[0] + y[0] * x[0] * x[1];
            v[9] = 2.0 * y[1];
        }),
    }
}

#[test]
fn hs071_reaches_the_known_optimum() {
    let p = hs071();
    let (r, log) = solve_logged(&p, IpmOptions::default());
    assert_eq!(r.status, SolveStatus::Converged);
    assert!(
        (r.objective - 17.014_017_3).abs() < 1e-6,
        "f = {}",
        r.objective
    );
    let x_star = [1.0, 4.743, 3.82115, 1.37941];
    for j in 0..4 {
        assert!((r.x[j] - x_star[j]).abs() < 1e-3, "x = {:?}", r.x);
    }
    assert!(r.max_constraint_violation <= 1e-8);
    assert!(r.dual_infeasibility <= 1e-6);
    // The product constraint is active at its lower bound: y < 0 in this sign convention;
    // x1 at its lower bound: z_L > 0.
    assert!(r.y[0] < 0.0 && r.z_lower[0] > 0.0);
    assert!(r.iterations < 30, "{} iterations", r.iterations);
    assert_eq!(log.len(), r.iterations + 1);
    // Dual residual of the result, recomputed here.
    let mut g = [0.0; 4];
    (p.grad)(&r.x, &mut g);
    let mut jv = [0.0; 8];
    (p.jac_v)(&r.x, &mut jv);
    for j in 0..4 {
        let res = g[j] + jv[j] * r.y[0] + jv[4 + j] * r.y[1] - r.z_lower[j] + r.z_upper[j];
        assert!(res.abs() <= 1e-6, "dual residual {res}");
    }
}

/// IPOPT's adaptive barrier update reaches the same optimum, with μ chosen by the
/// quality function: not the monotone rule's sequence, and not monotone itself.
#[test]
fn hs071_with_the_adaptive_barrier_update() {
    let p = hs071();
    let adaptive = IpmOptions {
        mu_strategy: MuStrategy::Adaptive,
        ..IpmOptions::default()
    };
    let (r, log) = solve_logged(&p, adaptive);
    assert_eq!(r.status, SolveStatus::Converged);
    assert!(
        (r.objective - 17.014_017_3).abs() < 1e-6,
        "f = {}",
        r.objective
    );
    assert!(r.iterations < 30, "{} iterations", r.iterations);
    let (_, monotone) = solve_logged(&p, IpmOptions::default());
    let mus = |log: &[IterationRecord]| log.iter().map(|r| r.mu).collect::<Vec<_>>();
    let (a, m) = (mus(&log), mus(&monotone));
    assert_ne!(a, m, "adaptive μ {a:?}");
    assert!(m.windows(2).all(|w| w[1] <= w[0]), "monotone μ {m:?}");
    // The oracle's μ = σ · (average complementarity) is not tied to a decreasing sequence.
    assert!(a.windows(2).any(|w| w[1] > w[0]), "adaptive μ {a:?}");
}

/// Without bounds there is no complementarity to balance: the adaptive update follows the
/// monotone rule (the same log), and the QP still takes one Newton step; Rosenbrock too.
#[test]
fn adaptive_barrier_update_without_bounds_is_the_monotone_rule() {
    let options = IpmOptions {
        mu_strategy: MuStrategy::Adaptive,
        ..IpmOptions::default()
    };
    let (p, _) = equality_qp(7, vec![0.5; 6]);
    let (r, log) = solve_logged(&p, options.clone());
    assert_eq!(r.status, SolveStatus::Converged);
    assert_eq!(r.iterations, 1);
    assert_eq!(log, solve_logged(&p, IpmOptions::default()).1);
    let p = rosenbrock();
    let (r, log) = solve_logged(&p, options);
    assert_eq!(r.status, SolveStatus::Converged);
    assert_eq!(log, solve_logged(&p, IpmOptions::default()).1);
}

/// An unconstrained problem in two variables with the Hessian entries `hess` (test helper).
fn unconstrained(
    x0: [f64; 2],
    f: Box<ScalarFn>,
    grad: Box<VectorFn>,
    hess: SparsityPattern,
    hess_v: Box<HessianFn>,
) -> Problem {
    Problem {
        n: 2,
        m: 0,
        x_l: vec![f64::NEG_INFINITY; 2],
        x_u: vec![f64::INFINITY; 2],
        g_l: vec![],
        g_u: vec![],
        x0: x0.to_vec(),
        f,
        grad,
        g: Box::new(|_, _| {}),
        jac: SparsityPattern::default(),
        jac_v: Box::new(|_, _| {}),
        hess,
        hess_v,
    }
}

fn rosenbrock() -> Problem {
    unconstrained(
        [-1.2, 1.0],
        Box::new(|x| 100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2)),
        Box::new(|x, g| {
            g[0] = -400.0 * x[0] * (x[1] - x[0] * x[0]) - 2.0 * (1.0 - x[0]);
            g[1] = 200.0 * (x[1] - x[0] * x[0]);
        }),
        lower_pattern(2),
        Box::new(|x, s, _, v| {
            v[0] = s * (1200.0 * x[0] * x[0] - 400.0 * x[1] + 2.0);
            v[1] = s * (-400.0 * x[0]);
            v[2] = s * 200.0;
        }),
    )
}

#[test]
fn rosenbrock_from_the_classic_start() {
    let p = rosenbrock();
    let (r, log) = solve_logged(&p, IpmOptions::default());
    assert_eq!(r.status, SolveStatus::Converged);
    assert!(
        (r.x[0] - 1.0).abs() < 1e-6 && (r.x[1] - 1.0).abs() < 1e-6,
        "{:?}",
        r.x
    );
    assert!(r.dual_infeasibility <= 1e-6);
    // The start has an indefinite Hessian direction somewhere on the way: the solver
    // must have taken more than one step.
    assert!(log.len() > 3);
}

#[test]
fn least_squares_multipliers_fit_the_slack_of_an_inequality_row() {
    // min x² s.t. x ≥ 1 (a row with a slack s ≥ 1) from x₀ = 2, s₀ = 2, v₀ = 1: the
    // estimate minimizes ‖∇ₓL‖² + ‖∇ₛL‖² = (4 + y)² + (−1 − y)², so y = −2.5 and the
    // initial dual infeasibility is 1.5 (IPOPT's `LeastSquareMults`); with the slack's
    // right-hand side of the wrong sign it fitted y = −1.5, a dual infeasibility of 2.5.
    let p = Problem {
        n: 1,
        m: 1,
        x_l: vec![f64::NEG_INFINITY],
        x_u: vec![f64::INFINITY],
        g_l: vec![1.0],
        g_u: vec![f64::INFINITY],
        x0: vec![2.0],
        f: Box::new(|x| x[0] * x[0]),
        grad: Box::new(|x, g| g[0] = 2.0 * x[0]),
        g: Box::new(|x, g| g[0] = x[0]),
        jac: pattern(&[(0, 0)]),
        jac_v: Box::new(|_, v| v[0] = 1.0),
        hess: lower_pattern(1),
        hess_v: Box::new(|_, s, _, v| v[0] = 2.0 * s),
    };
    let (r, log) = solve_logged(&p, IpmOptions::default());
    assert!(
        (log[0].inf_du - 1.5).abs() < 1e-12,
        "initial dual infeasibility {}",
        log[0].inf_du
    );
    assert_eq!(r.status, SolveStatus::Converged);
    assert!((r.x[0] - 1.0).abs() < 1e-8, "{:?}", r.x);
}

#[test]
fn duplicated_equality_constraint_converges() {
    // min (x0 − 1)² + (x1 − 2)² + x2²  s.t.  x0 + x1 + x2 = 1 (twice), 2x0 + 2x1 + 2x2 = 2.
    let p = Problem {
        n: 3,
        m: 3,
        x_l: vec![f64::NEG_INFINITY; 3],
        x_u: vec![f64::INFINITY; 3],
        g_l: vec![1.0, 1.0, 2.0],
        g_u: vec![1.0, 1.0, 2.0],
        x0: vec![3.0, -1.0, 0.5],
        f: Box::new(|x| (x[0] - 1.0).powi(2) + (x[1] - 2.0).powi(2) + x[2] * x[2]),
        grad: Box::new(|x, g| {
            g[0] = 2.0 * (x[0] - 1.0);
            g[1] = 2.0 * (x[1] - 2.0);
            g[2] = 2.0 * x[2];
        }),
        g: Box::new(|x, g| {
            let s = x[0] + x[1] + x[2];
            g[0] = s;
            g[1] = s;
            g[2] = 2.0 * s;
        }),
        jac: dense_pattern(3, 3),
        jac_v: Box::new(|_, v| {
            v[..6].fill(1.0);
            v[6..].fill(2.0);
        }),
        hess: pattern(&[(0, 0), (1, 1), (2, 2)]),
        hess_v: Box::new(|_, s, _, v| v.fill(2.0 * s)),
    };
    let (r, _) = solve_logged(&p, IpmOptions::default());
    assert_eq!(r.status, SolveStatus::Converged);
    // Projection of (1, 2, 0) onto the plane Σx = 1: subtract (3 − 1)/3 from each.
    let expect = [1.0 - 2.0 / 3.0, 2.0 - 2.0 / 3.0, -2.0 / 3.0];
    for j in 0..3 {
        assert!((r.x[j] - expect[j]).abs() < 1e-7, "{:?}", r.x);
    }
    // Multipliers are not unique but must stay bounded and satisfy stationarity.
    assert!(r.y.iter().all(|y| y.abs() < 1e3), "{:?}", r.y);
    assert!(r.dual_infeasibility <= 1e-6);
}

/// min x² subject to x² + 1 = 0 (infeasible), from x = 2.
fn infeasible_equality() -> Problem {
    Problem {
        n: 1,
        m: 1,
        x_l: vec![f64::NEG_INFINITY],
        x_u: vec![f64::INFINITY],
        g_l: vec![0.0],
        g_u: vec![0.0],
        x0: vec![2.0],
        f: Box::new(|x| x[0] * x[0]),
        grad: Box::new(|x, g| g[0] = 2.0 * x[0]),
        g: Box::new(|x, g| g[0] = x[0] * x[0] + 1.0),
        jac: pattern(&[(0, 0)]),
        jac_v: Box::new(|x, v| v[0] = 2.0 * x[0]),
        hess: pattern(&[(0, 0)]),
        hess_v: Box::new(|_, s, y, v| v[0] = 2.0 * s + 2.0 * y[0]),
    }
}

#[test]
fn infeasible_equality_stops_as_infeasible() {
    let p = infeasible_equality();
    let (r, _) = solve_logged(&p, IpmOptions::default());
    assert_eq!(r.status, SolveStatus::Infeasible);
    assert!(r.iterations < 200, "{} iterations", r.iterations);
    assert!(r.max_constraint_violation >= 0.99);
}

/// x0 + x1 ≥ 1 and x0 + x1 ≤ 0 as two rows, x ≥ 0 (infeasible), min x0 + 2 x1.
fn contradictory_inequalities() -> Problem {
    Problem {
        n: 2,
        m: 2,
        x_l: vec![0.0; 2],
        x_u: vec![f64::INFINITY; 2],
        g_l: vec![1.0, f64::NEG_INFINITY],
        g_u: vec![f64::INFINITY, 0.0],
        x0: vec![0.3, 0.3],
        f: Box::new(|x| x[0] + 2.0 * x[1]),
        grad: Box::new(|_, g| {
            g[0] = 1.0;
            g[1] = 2.0;
        }),
        g: Box::new(|x, g| {
            g[0] = x[0] + x[1];
            g[1] = x[0] + x[1];
        }),
        jac: dense_pattern(2, 2),
        jac_v: Box::new(|_, v| v.fill(1.0)),
        hess: SparsityPattern::default(),
        hess_v: Box::new(|_, _, _, _| {}),
    }
}

#[test]
fn contradictory_inequalities_stop_as_infeasible() {
    let p = contradictory_inequalities();
    let (r, _) = solve_logged(&p, IpmOptions::default());
    assert_eq!(r.status, SolveStatus::Infeasible);
    assert!(r.iterations < 500, "{} iterations", r.iterations);
}

/// With the adaptive update, a restoration phase that converges to a minimizer of the
/// infeasibility is solved a second time from its point of entry (the slacks' multipliers
/// then IPOPT's), and a solve that still ends infeasible restarts once from its starting
/// point with the monotone rule; neither happens with the monotone rule, nor the restart
/// without `monotone_restart`.
#[test]
fn a_locally_infeasible_adaptive_solve_retries_and_restarts_with_the_monotone_rule() {
    let p = contradictory_inequalities();
    let adaptive = IpmOptions {
        mu_strategy: MuStrategy::Adaptive,
        ..IpmOptions::default()
    };
    let restarts = |log: &[IterationRecord]| {
        log.iter()
            .filter(|r| r.step_kind == StepKind::Restart)
            .count()
    };
    // The first record of every restoration attempt is its point of entry.
    let attempts = |log: &[IterationRecord]| {
        log.iter()
            .filter(|r| r.restoration && r.step_kind == StepKind::Initial)
            .count()
    };
    let (r, log) = solve_logged(&p, adaptive.clone());
    assert_eq!(r.status, SolveStatus::Infeasible);
    assert_eq!(restarts(&log), 1);
    let k = log
        .iter()
        .position(|r| r.step_kind == StepKind::Restart)
        .expect("a restart");
    // The restart is the starting point again, numbered on from the first solve, whose
    // last restoration phase took two attempts.
    assert_eq!(log[k].objective, log[0].objective);
    assert_eq!(log[k].inf_pr, log[0].inf_pr);
    assert!(log[k].iter >= log[k - 1].iter);
    assert_eq!(
        attempts(&log[..k]) % 2,
        0,
        "two attempts per failed restoration"
    );
    assert!(attempts(&log[..k]) >= 2);
    assert_eq!(r.iterations, log.last().expect("records").iter);

    let (r, log) = solve_logged(
        &p,
        IpmOptions {
            monotone_restart: false,
            ..adaptive
        },
    );
    assert_eq!(r.status, SolveStatus::Infeasible);
    assert_eq!(restarts(&log), 0);
    assert_eq!(attempts(&log), 2);

    let (r, log) = solve_logged(&p, IpmOptions::default());
    assert_eq!(r.status, SolveStatus::Infeasible);
    assert_eq!(restarts(&log), 0);
}

#[test]
fn nonconvex_problem_uses_inertia_correction() {
    // min −(x0² + 2x1² + 3x2²) on the unit sphere: minimum −3 at x2 = ±1.
    let p = Problem {
        n: 3,
        m: 1,
        x_l: vec![f64::NEG_INFINITY; 3],
        x_u: vec![f64::INFINITY; 3],
        g_l: vec![1.0],
        g_u: vec![1.0],
        x0: vec![0.6, 0.6, 0.5],
        f: Box::new(|x| -(x[0] * x[0] + 2.0 * x[1] * x[1] + 3.0 * x[2] * x[2])),
        grad: Box::new(|x, g| {
            g[0] = -2.0 * x[0];
            g[1] = -4.0 * x[1];
            g[2] = -6.0 * x[2];
        }),
        g: Box::new(|x, g| g[0] = x.iter().map(|v| v * v).sum()),
        jac: dense_pattern(1, 3),
        jac_v: Box::new(|x, v| {
            for j in 0..3 {
                v[j] = 2.0 * x[j];
            }
        }),
        hess: pattern(&[(0, 0), (1, 1), (2, 2)]),
        hess_v: Box::new(|_, s, y, v| {
            v[0] = -2.0 * s + 2.0 * y[0];
            v[1] = -4.0 * s + 2.0 * y[0];
            v[2] = -6.0 * s + 2.0 * y[0];
        }),
    };
    let (r, log) = solve_logged(&p, IpmOptions::default());
    assert_eq!(r.status, SolveStatus::Converged);
    assert!((r.objective + 3.0).abs() < 1e-8, "f = {}", r.objective);
    assert!((r.x[2].abs() - 1.0).abs() < 1e-6);
    assert!(
        log.iter().any(|rec| rec.regularization.is_some()),
        "the Hessian is indefinite on the tangent space at the start: δ_w must be used"
    );
}

/// min x0²/2 − x1²/2 + x1⁴/4 from (1, 0.1): a saddle at 0, minima at x1 = ±1. At the
/// start W = diag(1, −0.97) has the wrong inertia, but the Newton step d = −W⁻¹∇f has
/// positive curvature, dᵀWd = 0.980 ‖d‖².
fn saddle() -> Problem {
    scaled_saddle(1.0)
}

/// [`saddle`]'s objective times `c > 0`: the same minima and Newton steps, W = c·diag(1,
/// −0.97), dᵀWd = 0.980 c ‖d‖².
fn scaled_saddle(c: f64) -> Problem {
    unconstrained(
        [1.0, 0.1],
        Box::new(move |x| c * (0.5 * x[0] * x[0] - 0.5 * x[1] * x[1] + 0.25 * x[1].powi(4))),
        Box::new(move |x, g| {
            g[0] = c * x[0];
            g[1] = c * (-x[1] + x[1].powi(3));
        }),
        pattern(&[(0, 0), (1, 1)]),
        Box::new(move |x, s, _, v| {
            v[0] = c * s;
            v[1] = c * s * (-1.0 + 3.0 * x[1] * x[1]);
        }),
    )
}

#[test]
fn objective_scaled_curvature_test_follows_the_objective_and_skips_inequalities() {
    // The first step's record: whether the first factorization's direction was kept.
    let first = |p: &Problem, options: IpmOptions| {
        let (r, log) = solve_logged(p, options);
        assert_eq!(r.status, SolveStatus::Converged);
        (log[1].regularization, log[1].factorizations)
    };
    let relative = |kappa: f64| IpmOptions {
        neg_curv_test_relative: kappa,
        ..IpmOptions::default()
    };
    // The weakest curvature of f at the start is W₀₀ = c, so α_n = κ c against the
    // direction's 0.980 c: kept below κ = 0.980 and rejected above it, whatever c.
    for c in [1e-2, 1.0, 1e2] {
        let p = scaled_saddle(c);
        assert_eq!(first(&p, relative(0.9)), (None, 1), "c = {c}");
        let (reg, facs) = first(&p, relative(1.1));
        assert!(reg.is_some() && facs >= 2, "c = {c}");
    }
    // An absolute α_n does not follow the objective: 0.9 rejects the direction at c = 0.01.
    let absolute = IpmOptions {
        neg_curv_test_tol: 0.9,
        ..IpmOptions::default()
    };
    let (reg, facs) = first(&scaled_saddle(1e-2), absolute.clone());
    assert!(reg.is_some() && facs >= 2);
    // Where both are set the absolute α_n decides: 0.9 keeps the direction at c = 1 that
    // κ = 1.1 alone rejects.
    let both = IpmOptions {
        neg_curv_test_relative: 1.1,
        ..absolute
    };
    assert_eq!(first(&saddle(), both), (None, 1));
    // A problem with a (far, inactive) bound has inequalities: the relative test is off and
    // the step needs δ_w as with the inertia test alone.
    let mut bounded = saddle();
    bounded.x_l[0] = -10.0;
    let (reg, facs) = first(&bounded, relative(0.9));
    assert!(reg.is_some() && facs >= 2);
    assert!(matches!(
        IpmSolver::<hopper::solver::ipm::kkt::SparseLdl>::new(&saddle(), relative(f64::NAN)),
        Err(IpmError::InvalidOption {
            name: "neg_curv_test_relative",
            ..
        })
    ));
}

#[test]
fn curvature_test_keeps_a_direction_of_positive_curvature() {
    let p = saddle();
    let first = |alpha: f64| {
        let options = IpmOptions {
            neg_curv_test_tol: alpha,
            ..IpmOptions::default()
        };
        let (_, log) = solve_logged(&p, options);
        log[1]
    };
    // Inertia alone (the default): the first step needs δ_w, found on a second
    // factorization at least.
    let plain = first(0.0);
    assert!(plain.regularization.is_some() && plain.factorizations >= 2);
    // Zavala–Chiang with α_n below the direction's curvature ratio 0.980: the first
    // factorization's direction is kept.
    let kept = first(0.9);
    assert_eq!((kept.regularization, kept.factorizations), (None, 1));
    // With α_n above it the direction is rejected and δ_w found as without the test.
    let rejected = first(1.1);
    assert!(rejected.regularization.is_some() && rejected.factorizations >= 2);
    let bad = IpmOptions {
        neg_curv_test_tol: -1.0,
        ..IpmOptions::default()
    };
    assert!(matches!(
        IpmSolver::<hopper::solver::ipm::kkt::SparseLdl>::new(&p, bad),
        Err(IpmError::InvalidOption {
            name: "neg_curv_test_tol",
            ..
        })
    ));
}

/// A KKT solver that refuses every matrix after its first `good` factorizations with a
/// structural error (as a dimension mismatch or a failed analysis would).
#[derive(Debug)]
struct Refusing {
    inner: hopper::solver::ipm::kkt::SparseLdl,
    good: usize,
}

impl hopper::solver::ipm::kkt::KktSolver for Refusing {
    fn new(
        pattern: &hopper::solver::ipm::kkt::KktPattern,
    ) -> Result<Self, hopper::solver::ipm::kkt::KktError> {
        Ok(Self {
            inner: hopper::solver::ipm::kkt::SparseLdl::new(pattern)?,
            good: 3,
        })
    }
    fn factor(
        &mut self,
        values: &[f64],
    ) -> Result<hopper::solver::ipm::kkt::Inertia, hopper::solver::ipm::kkt::KktError> {
        if self.good == 0 {
            return Err(hopper::solver::ipm::kkt::KktError::Analysis(
                "refused for the test".into(),
            ));
        }
        self.good -= 1;
        self.inner.factor(values)
    }
    fn solve(&mut self, rhs: &mut [f64]) -> Result<f64, hopper::solver::ipm::kkt::KktError> {
        self.inner.solve(rhs)
    }
    fn set_refinement_shift(
        &mut self,
        shift: &[f64],
    ) -> Result<(), hopper::solver::ipm::kkt::KktError> {
        self.inner.set_refinement_shift(shift)
    }
}

#[test]
fn a_kkt_solver_that_refuses_its_matrix_ends_the_solve() {
    // Not a singular matrix: no perturbation, no restoration phase, a numerical failure
    // at the iteration where it happened.
    let p = hs071();
    let mut solver: IpmSolver<Refusing> =
        IpmSolver::new(&p, IpmOptions::default()).expect("valid problem");
    let mut log = Vec::new();
    let r = solver
        .solve(&p, None, Some(&mut |rec: &IterationRecord| log.push(*rec)))
        .expect("matching problem");
    assert_eq!(r.status, SolveStatus::NumericalFailure);
    assert!(r.iterations <= 3, "{} iterations", r.iterations);
    assert!(log.iter().all(|rec| !rec.restoration));
}

#[test]
fn warm_start_from_the_solution_is_quick() {
    let p = hs071();
    let mut solver: IpmSolver = IpmSolver::new(&p, IpmOptions::default()).expect("valid");
    let cold = solver.solve(&p, None, None).expect("ok");
    assert_eq!(cold.status, SolveStatus::Converged);
    let opts = IpmOptions {
        mu_init: 1e-6,
        ..IpmOptions::default()
    };
    solver.set_options(opts).expect("valid");
    let warm = WarmStart {
        x: &cold.x,
        y: Some(&cold.y),
        z_lower: Some(&cold.z_lower),
        z_upper: Some(&cold.z_upper),
        v_lower: None,
        v_upper: None,
    };
    let again = solver.solve(&p, Some(warm), None).expect("ok");
    assert_eq!(again.status, SolveStatus::Converged);
    assert!(
        again.iterations < cold.iterations,
        "{} vs {}",
        again.iterations,
        cold.iterations
    );
    assert!((again.objective - cold.objective).abs() < 1e-7);
}

#[test]
fn structure_and_option_errors_are_typed() {
    let mut p = hs071();
    p.jac.rows[3] = 7;
    assert!(matches!(
        IpmSolver::<hopper::solver::ipm::kkt::FaerLdlt>::new(&p, IpmOptions::default()),
        Err(IpmError::Structure {
            what: "Jacobian",
            index: 3,
            ..
        })
    ));
    let mut p = hs071();
    p.hess.rows[1] = 0;
    p.hess.cols[1] = 1;
    assert!(matches!(
        IpmSolver::<hopper::solver::ipm::kkt::FaerLdlt>::new(&p, IpmOptions::default()),
        Err(IpmError::Structure {
            what: "Hessian",
            index: 1,
            ..
        })
    ));
    let mut p = hs071();
    p.x_l[2] = 6.0;
    assert!(matches!(
        IpmSolver::<hopper::solver::ipm::kkt::FaerLdlt>::new(&p, IpmOptions::default()),
        Err(IpmError::Bounds {
            what: "variable",
            index: 2,
            ..
        })
    ));
    let p = hs071();
    let o = IpmOptions {
        tol: -1.0,
        ..IpmOptions::default()
    };
    assert!(matches!(
        IpmSolver::<hopper::solver::ipm::kkt::FaerLdlt>::new(&p, o),
        Err(IpmError::InvalidOption { name: "tol", .. })
    ));
    for bad in [-1e-12, 1.0, f64::NAN] {
        let o = IpmOptions {
            static_dual_regularization: bad,
            ..IpmOptions::default()
        };
        assert!(matches!(
            IpmSolver::<hopper::solver::ipm::kkt::SparseLdl>::new(&p, o),
            Err(IpmError::InvalidOption {
                name: "static_dual_regularization",
                ..
            })
        ));
    }
    let mut s: IpmSolver = IpmSolver::new(&p, IpmOptions::default()).expect("valid");
    let short = [1.0; 3];
    let warm = WarmStart {
        x: &short,
        y: None,
        z_lower: None,
        z_upper: None,
        v_lower: None,
        v_upper: None,
    };
    assert!(matches!(
        s.solve(&p, Some(warm), None),
        Err(IpmError::Dimension { .. })
    ));
    let rosen_like = Problem { n: 5, ..hs071() };
    assert!(matches!(
        s.solve(&rosen_like, None, None),
        Err(IpmError::Dimension { .. })
    ));
}

#[test]
fn log_rows_are_formatted_as_ipopt_prints_them() {
    let rec = IterationRecord {
        iter: 1,
        restoration: false,
        objective: 1.7410406e+01,
        phase_objective: 1.7410406e+01,
        inf_pr: 8.38e-01,
        inf_du: 2.05e+01,
        mu: 10f64.powf(-0.3),
        d_norm: 7.97e-01,
        regularization: None,
        constraint_regularization: None,
        factorizations: 1,
        refinements: 2,
        alpha_du: 3.19e-01,
        alpha_pr: 1.0,
        step_kind: hopper::solver::ipm::StepKind::FType,
        ls: 1,
    };
    // IPOPT's columns, then lg(δ_c), the factorizations and the refinement steps of the
    // step.
    assert_eq!(
        rec.to_string(),
        "   1  1.7410406e+01 8.38e-01 2.05e+01  -0.3 7.97e-01    -  3.19e-01 1.00e+00f  1     -    1   2"
    );
    let rec = IterationRecord {
        iter: 12,
        restoration: true,
        regularization: Some(1e-4),
        constraint_regularization: Some(5.6e-11),
        factorizations: 3,
        refinements: 11,
        ..rec
    };
    assert_eq!(
        rec.to_string(),
        "  12r 1.7410406e+01 8.38e-01 2.05e+01  -0.3 7.97e-01  -4.0 3.19e-01 1.00e+00f  1  -10.3   3  11"
    );
    assert_eq!(
        IterationRecord::HEADER.len(),
        rec.to_string().len(),
        "the header lines up with the rows"
    );
}

/// min √(1 + (x − 2)²) with the objective undefined (an evaluation error) for x > 4.
/// Newton's step from x = 0.5 overshoots to ≈ 5.4, into the undefined region.
struct PseudoHuber {
    x0: f64,
}

impl Nlp for PseudoHuber {
    fn num_variables(&self) -> usize {
        1
    }
    fn num_constraints(&self) -> usize {
        0
    }
    fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        l[0] = f64::NEG_INFINITY;
        u[0] = f64::INFINITY;
    }
    fn constraint_bounds(&self, _: &mut [f64], _: &mut [f64]) {}
    fn initial_point(&self, x: &mut [f64]) {
        x[0] = self.x0;
    }
    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        if x[0] > 4.0 {
            return Err(EvalError(format!("undefined at x = {}", x[0])));
        }
        Ok((1.0 + (x[0] - 2.0).powi(2)).sqrt())
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        let d = x[0] - 2.0;
        g[0] = d / (1.0 + d * d).sqrt();
        Ok(())
    }
    fn constraints(&self, _: &[f64], _: &mut [f64]) -> Result<(), EvalError> {
        Ok(())
    }
    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned(SparsityPattern::default())
    }
    fn jacobian_values(&self, _: &[f64], _: &mut [f64]) -> Result<(), EvalError> {
        Ok(())
    }
    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Owned(pattern(&[(0, 0)]))
    }
    fn hessian_values(&self, x: &[f64], s: f64, _: &[f64], v: &mut [f64]) -> Result<(), EvalError> {
        let d = x[0] - 2.0;
        v[0] = s / (1.0 + d * d).powf(1.5);
        Ok(())
    }
}

#[test]
fn evaluation_errors_at_trial_points_shorten_the_step() {
    let p = PseudoHuber { x0: 0.5 };
    let (r, log) = solve_logged(&p, IpmOptions::default());
    assert_eq!(r.status, SolveStatus::Converged);
    assert!((r.x[0] - 2.0).abs() < 1e-6, "{:?}", r.x);
    // The first full step lands in the undefined region: it must have been cut back.
    assert!(log[1].alpha_pr < 1.0 && log[1].ls > 1, "{}", log[1]);
}

#[test]
fn evaluation_error_at_the_start_is_a_numerical_failure() {
    let p = PseudoHuber { x0: 5.0 };
    let (r, _) = solve_logged(&p, IpmOptions::default());
    assert_eq!(r.status, SolveStatus::NumericalFailure);
    assert_eq!(r.x, vec![5.0]);
    assert!(r.objective.is_nan() && r.dual_infeasibility.is_nan());
}

#[test]
fn fixed_variables_and_free_rows() {
    // min (x0 − 1)² + (x1 − 2)² + x2·x0  s.t.  x0 + x1 ≤ 2, −∞ ≤ x0·x1 ≤ ∞ (free),
    // x2 fixed at 3. Optimum x = (−0.5, 2, 3) with the inequality inactive; the fixed
    // variable's multiplier is z_L − z_U = ∂f/∂x2 = x0 = −0.5.
    let p = Problem {
        n: 3,
        m: 2,
        x_l: vec![f64::NEG_INFINITY, f64::NEG_INFINITY, 3.0],
        x_u: vec![f64::INFINITY, f64::INFINITY, 3.0],
        g_l: vec![f64::NEG_INFINITY, f64::NEG_INFINITY],
        g_u: vec![2.0, f64::INFINITY],
        x0: vec![0.0, 0.0, 0.0],
        f: Box::new(|x| (x[0] - 1.0).powi(2) + (x[1] - 2.0).powi(2) + x[2] * x[0]),
        grad: Box::new(|x, g| {
            g[0] = 2.0 * (x[0] - 1.0) + x[2];
            g[1] = 2.0 * (x[1] - 2.0);
            g[2] = x[0];
        }),
        g: Box::new(|x, g| {
            g[0] = x[0] + x[1];
            g[1] = x[0] * x[1];
        }),
        jac: pattern(&[(0, 0), (0, 1), (1, 0), (1, 1)]),
        jac_v: Box::new(|x, v| {
            v[0] = 1.0;
            v[1] = 1.0;
            v[2] = x[1];
            v[3] = x[0];
        }),
        hess: pattern(&[(0, 0), (1, 1), (2, 0), (1, 0)]),
        hess_v: Box::new(|_, s, y, v| {
            v[0] = 2.0 * s;
            v[1] = 2.0 * s;
            v[2] = s;
            v[3] = y[1];
        }),
    };
    let (r, _) = solve_logged(&p, IpmOptions::default());
    assert_eq!(r.status, SolveStatus::Converged);
    let expect = [-0.5, 2.0, 3.0];
    for j in 0..3 {
        assert!((r.x[j] - expect[j]).abs() < 1e-6, "{:?}", r.x);
    }
    assert_eq!(r.x[2], 3.0, "a fixed variable stays exactly at its value");
    assert!(
        (r.z_upper[2] - 0.5).abs() < 1e-6 && r.z_lower[2] == 0.0,
        "{:?} {:?}",
        r.z_lower,
        r.z_upper
    );
    assert_eq!(r.y[1], 0.0, "a free row has no multiplier");
    assert!(r.y[0].abs() < 1e-6, "the inequality is inactive");
}

#[test]
fn hs071_with_the_faer_kkt_solver() {
    let p = hs071();
    let mut solver: IpmSolver<hopper::solver::ipm::kkt::FaerLdlt> =
        IpmSolver::new(&p, IpmOptions::default()).expect("valid");
    let r = solver.solve(&p, None, None).expect("matching");
    assert_eq!(r.status, SolveStatus::Converged);
    assert!(
        (r.objective - 17.014_017_3).abs() < 1e-6,
        "f = {}",
        r.objective
    );
}

/// IPOPT's lower safeguard on μ in the adaptive update (`adaptive_mu_safeguard_factor`):
/// at HS071's start the average primal infeasibility is 6 (at least 1), so it is its own
/// reference and the safeguard's bound is the factor itself. The oracle alone picks a
/// smaller μ; with the safeguard μ stays at or above the factor in the first iteration,
/// and the solve reaches the same optimum.
#[test]
fn adaptive_mu_safeguard_keeps_mu_up_while_infeasible() {
    let p = hs071();
    let with = |factor: f64| IpmOptions {
        mu_strategy: MuStrategy::Adaptive,
        adaptive_mu_safeguard_factor: factor,
        ..IpmOptions::default()
    };
    let (free, free_log) = solve_logged(&p, with(0.0));
    let (safe, safe_log) = solve_logged(&p, with(2.0));
    assert!(free_log[1].mu < 2.0, "oracle μ {}", free_log[1].mu);
    assert!(safe_log[1].mu >= 2.0, "safeguarded μ {}", safe_log[1].mu);
    for r in [&free, &safe] {
        assert_eq!(r.status, SolveStatus::Converged);
        assert!(
            (r.objective - 17.014_017_3).abs() < 1e-6,
            "f = {}",
            r.objective
        );
    }
    let bad = IpmOptions {
        adaptive_mu_safeguard_factor: -1.0,
        ..with(0.0)
    };
    assert!(bad.validate().is_err());
}

/// The restoration phase starts as IPOPT's `RestoIterateInitializer` does: μ_R = max(μ,
/// ‖c‖∞) of the point of entry, and p, n ≥ 0 with c − p + n = 0 and complementarity μ_R
/// against ρ: n = a + √(a² + μ_R c / 2ρ), a = (μ_R − ρ c) / 2ρ, p = c + n. On x² + 1 = 0 (one
/// row, so ‖c‖∞ = |c|) the first record of the phase, at x_R itself, shows μ_R and the ℓ1
/// objective ρ (p + n), and the original f and ‖c‖∞ of x_R.
#[test]
fn restoration_starts_from_its_own_barrier_parameter() {
    let p = infeasible_equality();
    let (_, log) = solve_logged(&p, IpmOptions::default());
    let k = log
        .iter()
        .position(|r| r.restoration)
        .expect("the restoration phase is entered");
    assert!(k > 0);
    let (entry, first) = (&log[k - 1], &log[k]);
    let (c, mu_r) = (entry.inf_pr, first.mu);
    assert_eq!(mu_r, entry.mu.max(c), "μ_R");
    let rho = 1000.0;
    let a = (mu_r - rho * c) / (2.0 * rho);
    let n = a + (a * a + mu_r * c / (2.0 * rho)).sqrt();
    let expected = rho * (c + 2.0 * n);
    assert!(
        (first.phase_objective - expected).abs() <= 1e-9 * expected,
        "ℓ1 objective {} against {expected} (c = {c}, μ_R = {mu_r}, μ = {})",
        first.phase_objective,
        entry.mu
    );
    // The log's f and inf_pr are the original problem's, at x_R itself.
    assert_eq!(
        (first.objective, first.inf_pr),
        (entry.objective, entry.inf_pr)
    );
}
