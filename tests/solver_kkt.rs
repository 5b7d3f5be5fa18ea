//! The KKT linear solver: inertia counted from faer's LDLᵀ against a dense eigenvalue
//! count, and solutions against the dense matrix.

use hopper::solver::ipm::kkt::{
    FactorizationKind, FaerLdlt, Inertia, KktPattern, KktSolver, LuSolve, SparseLdl,
};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

#[path = "rng_support/lcg.rs"]
mod lcg;
use lcg::Lcg;

/// A random KKT-shaped matrix [H Jᵀ; J −D]: sparse symmetric H (indefinite when
/// `shift < 0`), sparse J, D ≥ 0 diagonal. Returns coordinate entries (duplicates
/// included) and the dense matrix.
fn random_kkt(
    rng: &mut Lcg,
    n: usize,
    m: usize,
    shift: f64,
    couplings: usize,
) -> (Vec<(usize, usize)>, Vec<f64>, DMatrix<f64>) {
    let dim = n + m;
    let mut entries = Vec::new();
    let mut values = Vec::new();
    let mut dense = DMatrix::zeros(dim, dim);
    let mut add =
        |r: usize, c: usize, v: f64, entries: &mut Vec<(usize, usize)>, values: &mut Vec<f64>| {
            entries.push((r, c));
            values.push(v);
            dense[(r, c)] += v;
            if r != c {
                dense[(c, r)] += v;
            }
        };
    for j in 0..n {
        add(
            j,
            j,
            1.0 + shift * (rng.next() + 1.0),
            &mut entries,
            &mut values,
        );
    }
    for _ in 0..couplings {
        let (r, c) = (rng.below(n), rng.below(n));
        add(r.max(c), r.min(c), rng.next(), &mut entries, &mut values);
    }
    for i in 0..m {
        // Every row of J couples to a few variables; entries given in the upper triangle
        // to exercise both orientations.
        for _ in 0..3 + couplings / (4 * n) {
            let j = rng.below(n);
            if rng.next() > 0.0 {
                add(n + i, j, rng.next() * 2.0, &mut entries, &mut values);
            } else {
                add(j, n + i, rng.next() * 2.0, &mut entries, &mut values);
            }
        }
        let d = if rng.next() > 0.0 {
            0.0
        } else {
            0.5 * (rng.next() + 1.0)
        };
        add(n + i, n + i, -d, &mut entries, &mut values);
    }
    (entries, values, dense)
}

/// The KKT pattern of n primal and m dual rows from `random_kkt`'s entries, and its values
/// in the pattern's slot order.
fn assemble(n: usize, m: usize, entries: &[(usize, usize)], raw: &[f64]) -> (KktPattern, Vec<f64>) {
    let dual = (0..n + m).map(|k| k >= n).collect();
    let (pattern, slots) = KktPattern::from_entries(n + m, entries, dual).expect("valid entries");
    let mut values = vec![0.0; pattern.nnz()];
    for (s, v) in slots.iter().zip(raw) {
        values[*s] += v;
    }
    (pattern, values)
}

fn dense_inertia(a: &DMatrix<f64>) -> (Inertia, f64) {
    let eig = SymmetricEigen::new(a.clone());
    let mut inertia = Inertia::default();
    let mut min_abs = f64::INFINITY;
    for &l in eig.eigenvalues.iter() {
        min_abs = min_abs.min(l.abs());
        if l > 0.0 {
            inertia.positive += 1;
        } else {
            inertia.negative += 1;
        }
    }
    (inertia, min_abs)
}

/// Factors with solver `K`, compares the inertia and the solution of `K x = b`.
fn check<K: KktSolver>(
    pattern: &KktPattern,
    values: &[f64],
    dense: &DMatrix<f64>,
    b: &DVector<f64>,
    inertia: Inertia,
    case: usize,
) {
    let mut solver = K::new(pattern).expect("analysis");
    let counted = solver.factor(values).expect("right length");
    assert_eq!(counted, inertia, "{solver:?}, case {case}");
    let mut x = b.as_slice().to_vec();
    let ratio = solver.solve(&mut x).expect("factored");
    let residual = dense * DVector::from_column_slice(&x) - b;
    assert!(
        residual.amax() <= 1e-9 * (1.0 + b.amax()),
        "case {case}: residual {} (reported ratio {ratio:e})",
        residual.amax()
    );
}

#[test]
fn counted_inertia_matches_dense_eigenvalues_and_solves_are_accurate() {
    let mut rng = Lcg(2024);
    let mut checked = 0;
    let mut indefinite_h = 0;
    for case in 0..300 {
        let n = 3 + rng.below(25);
        let m = 1 + rng.below(n.min(12));
        let shift = if case % 2 == 0 { 0.5 } else { -1.5 };
        let (entries, raw, dense) = random_kkt(&mut rng, n, m, shift, 2 * n);
        let (inertia, min_abs) = dense_inertia(&dense);
        if min_abs < 1e-6 {
            continue; // numerically singular: no reliable reference inertia
        }
        let (pattern, values) = assemble(n, m, &entries, &raw);
        if inertia.positive < n {
            indefinite_h += 1;
        }
        let b = DVector::from_fn(n + m, |_, _| rng.next());
        check::<FaerLdlt>(&pattern, &values, &dense, &b, inertia, case);
        check::<SparseLdl>(&pattern, &values, &dense, &b, inertia, case);
        check::<LuSolve>(&pattern, &values, &dense, &b, inertia, case);
        checked += 1;
    }
    assert!(checked > 200, "only {checked} nonsingular cases");
    assert!(
        indefinite_h > 50,
        "only {indefinite_h} cases with wrong inertia"
    );
}

#[test]
fn inertia_of_dense_kkt_matrices_supernodal_factorization() {
    // Fairly dense matrices through faer's supernodal factorization (forced).
    let mut rng = Lcg(77);
    let mut checked = 0;
    let mut supernodal = 0;
    for case in 0..20 {
        let (n, m) = (60 + rng.below(20), 10 + rng.below(20));
        let shift = if case % 2 == 0 { 0.5 } else { -1.5 };
        let (entries, raw, dense) = random_kkt(&mut rng, n, m, shift, n * n);
        let (inertia, min_abs) = dense_inertia(&dense);
        if min_abs < 1e-6 {
            continue;
        }
        let (pattern, values) = assemble(n, m, &entries, &raw);
        let mut solver =
            FaerLdlt::with_kind(&pattern, FactorizationKind::Supernodal).expect("analysis");
        supernodal += usize::from(solver.is_supernodal());
        assert_eq!(
            solver.factor(&values).expect("right length"),
            inertia,
            "case {case}"
        );
        let b = DVector::from_fn(n + m, |_, _| rng.next());
        check::<SparseLdl>(&pattern, &values, &dense, &b, inertia, case);
        let mut x = b.as_slice().to_vec();
        solver.solve(&mut x).expect("factored");
        let residual = &dense * DVector::from_column_slice(&x) - &b;
        assert!(
            residual.amax() <= 1e-8 * (1.0 + b.amax()),
            "case {case}: {}",
            residual.amax()
        );
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} nonsingular cases");
    assert!(
        supernodal >= 15,
        "only {supernodal} supernodal factorizations"
    );
}

#[test]
fn zero_pivot_is_reported_as_zero_inertia() {
    // [[0, 0], [0, 1]] with no dual rows: an exactly singular primal block.
    let entries = [(0, 0), (1, 1), (1, 0)];
    let (pattern, slots) =
        KktPattern::from_entries(2, &entries, vec![false, false]).expect("valid entries");
    let mut values = vec![0.0; pattern.nnz()];
    values[slots[1]] = 1.0;
    let mut solver = FaerLdlt::new(&pattern).expect("analysis");
    let inertia = solver.factor(&values).expect("right length");
    assert!(inertia.zero >= 1, "{inertia:?}");
    let mut rhs = vec![1.0, 1.0];
    assert!(solver.solve(&mut rhs).is_err());
    let mut solver = SparseLdl::new(&pattern).expect("analysis");
    let inertia = solver.factor(&values).expect("right length");
    assert!(inertia.zero >= 1, "{inertia:?}");
    assert!(solver.solve(&mut rhs).is_err());
}

#[test]
fn wrong_lengths_are_errors_not_panics() {
    let (pattern, _) =
        KktPattern::from_entries(2, &[(0, 0), (1, 1)], vec![false, true]).expect("valid entries");
    assert!(KktPattern::from_entries(2, &[(0, 2)], vec![false, true]).is_err());
    assert!(KktPattern::from_entries(2, &[(0, 1)], vec![false]).is_err());
    let mut solver = FaerLdlt::new(&pattern).expect("analysis");
    assert!(solver.factor(&[1.0]).is_err());
    assert!(solver.factor(&[1.0, -1.0]).is_ok());
    assert!(solver.solve(&mut [1.0]).is_err());
    let mut solver = SparseLdl::new(&pattern).expect("analysis");
    assert!(solver.factor(&[1.0]).is_err());
    assert!(solver.factor(&[1.0, -1.0]).is_ok());
    assert!(solver.solve(&mut [1.0]).is_err());
}

/// With a refinement shift, a solve refines against the factored matrix plus the shift:
/// factoring `K − δ I` on the dual rows and shifting by `+δ` solves `K` itself (the
/// regularization that the factorization needed is kept out of the solution).
#[test]
fn refinement_shift_solves_the_unshifted_matrix() {
    fn shifted<K: KktSolver>(
        pattern: &KktPattern,
        values: &[f64],
        dense: &DMatrix<f64>,
        b: &DVector<f64>,
        n: usize,
    ) -> f64 {
        let delta = 1e-4;
        let mut regularized = values.to_vec();
        for (i, &slot) in pattern.diag_slots().iter().enumerate() {
            if i >= n {
                regularized[slot] -= delta;
            }
        }
        let mut solver = K::new(pattern).expect("analysis");
        solver.factor(&regularized).expect("right length");
        let shift: Vec<f64> = (0..pattern.dim())
            .map(|i| if i >= n { delta } else { 0.0 })
            .collect();
        solver.set_refinement_shift(&shift).expect("right length");
        let mut x = b.as_slice().to_vec();
        solver.solve(&mut x).expect("factored");
        (dense * DVector::from_column_slice(&x) - b).amax()
    }
    let mut rng = Lcg(99);
    let mut checked = 0;
    for _ in 0..40 {
        let n = 6 + rng.below(10);
        let m = 1 + rng.below(n / 2);
        let (entries, raw, dense) = random_kkt(&mut rng, n, m, 0.5, 2 * n);
        let (_, min_abs) = dense_inertia(&dense);
        if min_abs < 1e-3 {
            continue;
        }
        let (pattern, values) = assemble(n, m, &entries, &raw);
        let b = DVector::from_fn(n + m, |_, _| rng.next());
        for residual in [
            shifted::<SparseLdl>(&pattern, &values, &dense, &b, n),
            shifted::<FaerLdlt>(&pattern, &values, &dense, &b, n),
            shifted::<LuSolve>(&pattern, &values, &dense, &b, n),
        ] {
            assert!(residual <= 1e-9 * (1.0 + b.amax()), "residual {residual:e}");
        }
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} cases");
}

/// Two nearly dependent constraint rows (a singular value ~2e-6 of J, so the dual block's
/// smallest eigenvalue, ~4e-12, lies below the static regularization 1e-10): the
/// regularized factorization's refinement converges at a rate near 1 and stops early (85%
/// relative error, measured), the LU of the unregularized matrix solves it to rounding
/// times the condition number (2e-5).
#[test]
fn lu_solve_is_accurate_where_the_regularization_is_not() {
    let (n, m) = (4, 2);
    let eps = 3e-6;
    let mut entries = Vec::new();
    let mut raw = Vec::new();
    for j in 0..n {
        entries.push((j, j));
        raw.push(1.0 + j as f64);
    }
    // J = [[1, 1, 0, 0], [1, 1 + eps, 0, 0]] (rows n, n + 1); both also touch x2.
    for (r, c, v) in [
        (n, 0, 1.0),
        (n, 1, 1.0),
        (n, 2, 0.5),
        (n + 1, 0, 1.0),
        (n + 1, 1, 1.0 + eps),
        (n + 1, 2, 0.5),
    ] {
        entries.push((r, c));
        raw.push(v);
    }
    let (pattern, values) = assemble(n, m, &entries, &raw);
    let mut dense = DMatrix::zeros(n + m, n + m);
    for (&(r, c), &v) in entries.iter().zip(&raw) {
        dense[(r, c)] = v;
        dense[(c, r)] = v;
    }
    let b = DVector::from_fn(n + m, |i, _| 1.0 + i as f64);
    let exact = dense.clone().lu().solve(&b).expect("nonsingular");
    let error = |x: &[f64]| (DVector::from_column_slice(x) - &exact).amax() / exact.amax();
    let solve = |solver: &mut dyn FnMut(&mut [f64])| {
        let mut x = b.as_slice().to_vec();
        solver(&mut x);
        x
    };
    let mut lu = LuSolve::new(&pattern).expect("analysis");
    assert_eq!(
        lu.factor(&values).expect("right length"),
        Inertia {
            positive: n,
            negative: m,
            zero: 0
        }
    );
    let x_lu = solve(&mut |x| {
        lu.solve(x).expect("factored");
    });
    let mut ldl = SparseLdl::new(&pattern).expect("analysis");
    ldl.factor(&values).expect("right length");
    let x_ldl = solve(&mut |x| {
        ldl.solve(x).expect("factored");
    });
    // The matrix's condition number is ~1e11: the LU's error is rounding times that.
    assert!(
        error(&x_lu) < 1e-3,
        "LuSolve: relative error {:e}",
        error(&x_lu)
    );
    assert!(
        error(&x_lu) < 1e-3 * error(&x_ldl),
        "LuSolve {:e} vs SparseLdl {:e}",
        error(&x_lu),
        error(&x_ldl)
    );
}
