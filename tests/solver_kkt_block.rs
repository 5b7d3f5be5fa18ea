//! The stage-structured KKT solver `BlockLdl`: on random block-tridiagonal KKT matrices
//! (random stage sizes and sparsity, definite or indefinite primal block, −D dual block,
//! some singular) it counts the inertia of `SparseLdl` and of a dense eigenvalue count and
//! solves to the dense solution; it refuses patterns without stages or with a coupling
//! between stages more than one apart; and on every built-in task under both schemes the
//! transcription's stage structure is accepted and `BlockLdl` agrees with `SparseLdl` on
//! the KKT matrix at the initial point.

#[path = "kkt_common/hopper_kkt.rs"]
mod hopper_kkt;

use hopper::ocp::{HopperNlp, Scheme};
use hopper::solver::Nlp;
use hopper::solver::ipm::kkt::{
    AutoKkt, BlockLdl, FaerLdlt, Inertia, KktError, KktPattern, KktSolver, PivotingFallback,
    SparseLdl,
};
use hopper::solver::ipm::{IpmOptions, IpmSolver};
use hopper_kkt::{kkt_at_initial_point, task_names, task_nlp};
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use proptest::prelude::*;

#[path = "rng_support/lcg.rs"]
mod lcg;
use lcg::Lcg;

/// How a random case is made singular (or not).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Singular {
    No,
    /// One row without any entry (zero diagonal).
    EmptyRow,
    /// A dual row that duplicates another one of its stage, both with D = 0.
    DuplicateConstraint,
}

/// A random stage-structured KKT matrix.
struct Case {
    pattern: KktPattern,
    values: Vec<f64>,
    dense: DMatrix<f64>,
    dim: usize,
}

/// Builds a KKT-shaped matrix `[[H, Jᵀ], [J, −D]]` whose rows fall into stages of the given
/// sizes: H couples primal rows of the same or neighbouring stages (indefinite when
/// `indefinite`), J couples every dual row to primal rows of its own or the next stage,
/// D ≥ 0 diagonal (zero on about half the rows). Rows are numbered in a random order, so
/// that stages are not contiguous (in an NLP the variables come before the constraints).
fn random_case(sizes: &[usize], seed: u64, indefinite: bool, singular: Singular) -> Case {
    let mut rng = Lcg(seed);
    // Stage and kind of every logical row (stage order).
    let mut stage = Vec::new();
    let mut dual = Vec::new();
    for (s, &size) in sizes.iter().enumerate() {
        for q in 0..size {
            stage.push(s);
            // At least one primal row per stage, about 40% duals.
            dual.push(q > 0 && rng.unit() < 0.4);
        }
    }
    let dim = stage.len();
    let primal_of =
        |s: usize| -> Vec<usize> { (0..dim).filter(|&i| stage[i] == s && !dual[i]).collect() };
    let empty = (singular == Singular::EmptyRow).then(|| rng.below(dim));
    let density = 0.15 + 0.5 * rng.unit();
    // Entries (row, col, value) between logical rows.
    let mut list: Vec<(usize, usize, f64)> = Vec::new();
    for a in 0..dim {
        if Some(a) == empty {
            continue;
        }
        if dual[a] {
            let mut candidates = primal_of(stage[a]);
            if stage[a] + 1 < sizes.len() {
                candidates.extend(primal_of(stage[a] + 1));
            }
            candidates.retain(|&b| Some(b) != empty);
            if !candidates.is_empty() {
                for _ in 0..1 + rng.below(candidates.len().min(4)) {
                    let b = candidates[rng.below(candidates.len())];
                    list.push((a, b, 2.0 * rng.next()));
                }
            }
            let d = if rng.unit() < 0.5 { 0.0 } else { rng.unit() };
            list.push((a, a, -d));
        } else {
            let diag = if indefinite {
                2.0 * rng.next()
            } else {
                0.2 + 2.0 * rng.unit()
            };
            list.push((a, a, diag));
            for b in a + 1..dim {
                if !dual[b]
                    && Some(b) != empty
                    && stage[b] <= stage[a] + 1
                    && rng.unit() < 0.5 * density
                {
                    list.push((a, b, 0.5 * rng.next()));
                }
            }
        }
    }
    if singular == Singular::DuplicateConstraint {
        // Two dual rows of one stage with the same entries and D = 0: rank deficient.
        let duals: Vec<usize> = (0..dim).filter(|&i| dual[i] && Some(i) != empty).collect();
        let pair = duals.iter().find_map(|&a| {
            duals
                .iter()
                .find(|&&b| b != a && stage[b] == stage[a])
                .map(|&b| (a, b))
        });
        if let Some((a, b)) = pair {
            list.retain(|&(r, c, _)| r != b && c != b && !(r == a && c == a));
            let copies: Vec<(usize, usize, f64)> = list
                .iter()
                .filter(|&&(r, c, _)| r == a || c == a)
                .map(|&(r, c, v)| (b, if r == a { c } else { r }, v))
                .collect();
            list.extend(copies);
            list.push((a, a, 0.0));
            list.push((b, b, 0.0));
        }
    }
    // A random numbering of the rows.
    let mut index: Vec<usize> = (0..dim).collect();
    for i in (1..dim).rev() {
        index.swap(i, rng.below(i + 1));
    }
    let mut dense = DMatrix::zeros(dim, dim);
    let mut entries = Vec::with_capacity(list.len());
    for &(a, b, v) in &list {
        let (r, c) = (index[a], index[b]);
        entries.push((r, c));
        dense[(r, c)] += v;
        if r != c {
            dense[(c, r)] += v;
        }
    }
    let mut dual_flags = vec![false; dim];
    let mut stages = vec![0; dim];
    for a in 0..dim {
        dual_flags[index[a]] = dual[a];
        stages[index[a]] = stage[a];
    }
    let (pattern, slots) =
        KktPattern::from_entries(dim, &entries, dual_flags).expect("valid entries");
    let pattern = pattern.with_stages(stages).expect("one stage per row");
    let mut values = vec![0.0; pattern.nnz()];
    for (&s, &(_, _, v)) in slots.iter().zip(&list) {
        values[s] += v;
    }
    Case {
        pattern,
        values,
        dense,
        dim,
    }
}

/// The inertia of a dense symmetric matrix and its smallest and largest |eigenvalue|.
fn dense_inertia(a: &DMatrix<f64>) -> (Inertia, f64, f64) {
    let eig = SymmetricEigen::new(a.clone());
    let mut inertia = Inertia::default();
    let (mut min_abs, mut max_abs) = (f64::INFINITY, 0.0f64);
    for &l in eig.eigenvalues.iter() {
        min_abs = min_abs.min(l.abs());
        max_abs = max_abs.max(l.abs());
        if l > 0.0 {
            inertia.positive += 1;
        } else {
            inertia.negative += 1;
        }
    }
    (inertia, min_abs, max_abs)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn block_ldl_matches_sparse_ldl_and_the_dense_reference(
        sizes in prop::collection::vec(1usize..=12, 1..7),
        seed in any::<u64>(),
        indefinite in any::<bool>(),
        kind in 0usize..6,
    ) {
        let singular = match kind {
            0 => Singular::EmptyRow,
            1 => Singular::DuplicateConstraint,
            _ => Singular::No,
        };
        let case = random_case(&sizes, seed, indefinite, singular);
        let mut block = BlockLdl::new(&case.pattern).expect("stage-structured pattern");
        let mut sparse = SparseLdl::new(&case.pattern).expect("analysis");
        let ib = block.factor(&case.values).expect("right length");
        let is = sparse.factor(&case.values).expect("right length");
        let (dense, min_abs, max_abs) = dense_inertia(&case.dense);
        let well_conditioned = min_abs > 1e-7 * max_abs.max(1.0);
        if well_conditioned {
            prop_assert_eq!(ib, dense, "BlockLdl against the dense eigenvalues");
            prop_assert_eq!(is, dense, "SparseLdl against the dense eigenvalues");
        } else if singular != Singular::No {
            // Exactly singular by construction: both count the same, regularized, inertia.
            prop_assert_eq!(ib, is, "BlockLdl against SparseLdl on a singular matrix");
        }
        if singular == Singular::EmptyRow {
            prop_assert!(ib.zero >= 1, "an empty row counts as a zero eigenvalue: {:?}", ib);
        }
        prop_assert_eq!(ib.positive + ib.negative + ib.zero, case.dim);
        if well_conditioned {
            let mut rng = Lcg(seed ^ 0x9e37_79b9);
            let b = DVector::from_fn(case.dim, |_, _| rng.next());
            let mut x = b.as_slice().to_vec();
            let ratio = block.solve(&mut x).expect("factored");
            let reference = case.dense.clone().lu().solve(&b).expect("nonsingular");
            let x = DVector::from_column_slice(&x);
            let error = (&x - &reference).amax();
            let residual = (&case.dense * &x - &b).amax();
            let cond = max_abs / min_abs;
            prop_assert!(
                error <= 1e-11 * cond * (1.0 + reference.amax()),
                "solution error {:e} (cond {:e}, residual {:e}, ratio {:e})",
                error, cond, residual, ratio
            );
            let k_max = case.dense.amax();
            prop_assert!(
                residual <= 1e-12 * (b.amax() + k_max * x.amax()),
                "residual {:e} (|b| {:e}, |K| {:e}, |x| {:e})",
                residual, b.amax(), k_max, x.amax()
            );
            // Same direction as SparseLdl's.
            let mut y = b.as_slice().to_vec();
            sparse.solve(&mut y).expect("factored");
            let y = DVector::from_column_slice(&y);
            prop_assert!((&x - &y).amax() <= 1e-11 * cond * (1.0 + y.amax()));
        }
    }
}

#[test]
fn random_cases_cover_indefinite_singular_and_pivoting() {
    // The generator of the property test makes what it should: well-conditioned cases of
    // both kinds of primal block (with a wrong inertia for the barrier problem among
    // them), singular ones, and matrices on which BlockLdl needs 2×2 pivots.
    let mut rng = Lcg(99);
    let (mut nonsingular, mut indefinite, mut singular, mut two_by_two) = (0, 0, 0, 0);
    for case_no in 0..300 {
        let sizes: Vec<usize> = (0..1 + rng.below(6)).map(|_| 1 + rng.below(12)).collect();
        let kind = match case_no % 6 {
            0 => Singular::EmptyRow,
            1 => Singular::DuplicateConstraint,
            _ => Singular::No,
        };
        let case = random_case(&sizes, rng.0, case_no % 2 == 0, kind);
        let (dense, min_abs, max_abs) = dense_inertia(&case.dense);
        let primal = case.pattern.dual_rows().iter().filter(|&&d| !d).count();
        if min_abs > 1e-7 * max_abs.max(1.0) {
            nonsingular += 1;
            indefinite += usize::from(dense.positive != primal);
        } else if kind != Singular::No {
            singular += 1;
        }
        let mut block = BlockLdl::new(&case.pattern).expect("analysis");
        block.factor(&case.values).expect("length");
        two_by_two += usize::from(block.two_by_two_pivots() > 0);
    }
    assert!(nonsingular > 150, "{nonsingular} nonsingular cases");
    assert!(indefinite > 30, "{indefinite} cases with the wrong inertia");
    assert!(singular > 50, "{singular} singular cases");
    assert!(two_by_two > 100, "{two_by_two} cases with 2×2 pivots");
}

/// A pattern of three stages with the given extra entry and its stages.
fn three_stages(extra: (usize, usize)) -> KktPattern {
    // rows 0, 1: stage 0; 2, 3: stage 1; 4, 5: stage 2; odd rows dual.
    let mut entries = vec![(1, 0), (2, 1), (3, 2), (4, 3), (5, 4)];
    entries.push(extra);
    let dual = (0..6).map(|i| i % 2 == 1).collect();
    let (pattern, _) = KktPattern::from_entries(6, &entries, dual).expect("valid");
    pattern
        .with_stages(vec![0, 0, 1, 1, 2, 2])
        .expect("six stages")
}

#[test]
fn coupling_of_stages_two_apart_is_refused() {
    let ok = three_stages((2, 0));
    assert!(BlockLdl::new(&ok).is_ok(), "neighbouring stages are fine");
    let far = three_stages((4, 1));
    match BlockLdl::new(&far) {
        Err(KktError::Analysis(reason)) => {
            assert!(
                reason.contains("stage 2") && reason.contains("stage 0"),
                "{reason}"
            )
        }
        other => panic!("expected an analysis error, got {other:?}"),
    }
    let auto = AutoKkt::new(&far).expect("falls back");
    assert!(!auto.is_staged());
    assert_eq!(auto.name(), "SparseLdl");
    assert!(matches!(auto.refusal(), Some(KktError::Analysis(_))));
    let auto = AutoKkt::new(&ok).expect("staged");
    assert!(auto.is_staged());
    assert_eq!(auto.name(), "BlockLdl");
    assert!(auto.refusal().is_none());
}

#[test]
fn pattern_without_stages_is_refused() {
    let entries = [(1, 0), (2, 1)];
    let (pattern, _) =
        KktPattern::from_entries(3, &entries, vec![false, true, false]).expect("valid");
    assert!(pattern.stages().is_none());
    assert!(matches!(
        BlockLdl::new(&pattern),
        Err(KktError::Analysis(_))
    ));
    assert!(!AutoKkt::new(&pattern).expect("general").is_staged());
    assert!(matches!(
        pattern.clone().with_stages(vec![0, 1]),
        Err(KktError::Dimension { .. })
    ));
}

#[test]
fn errors_and_refinement_shift() {
    let case = random_case(&[4, 6, 5, 3], 7, true, Singular::No);
    let mut block = BlockLdl::new(&case.pattern).expect("analysis");
    let mut rhs = vec![1.0; case.dim];
    assert_eq!(block.solve(&mut rhs), Err(KktError::NotFactored));
    assert!(matches!(
        block.factor(&case.values[1..]),
        Err(KktError::Dimension { .. })
    ));
    assert!(matches!(
        block.set_refinement_shift(&[0.0]),
        Err(KktError::Dimension { .. })
    ));
    let inertia = block.factor(&case.values).expect("length");
    assert_eq!(inertia.zero, 0);
    assert!(matches!(
        block.solve(&mut [0.0; 2]),
        Err(KktError::Dimension { .. })
    ));
    // Non-finite entries give zero eigenvalues, not a panic.
    for bad in [f64::NAN, f64::INFINITY] {
        for slot in [0, case.values.len() / 2, case.values.len() - 1] {
            let mut values = case.values.clone();
            values[slot] = bad;
            let inertia = block.factor(&values).expect("length");
            assert!(inertia.zero > 0, "{bad} at slot {slot}: {inertia:?}");
            assert_eq!(block.solve(&mut rhs), Err(KktError::NotFactored));
        }
    }
    block.factor(&case.values).expect("length");
    // With a shift the refinement solves (K + diag(shift)) v = rhs, as SparseLdl does.
    let shift: Vec<f64> = (0..case.dim).map(|i| 1e-3 * (1 + i % 3) as f64).collect();
    let mut sparse = SparseLdl::new(&case.pattern).expect("analysis");
    sparse.factor(&case.values).expect("length");
    block.set_refinement_shift(&shift).expect("length");
    sparse.set_refinement_shift(&shift).expect("length");
    let b: Vec<f64> = (0..case.dim).map(|i| (i as f64 * 0.37).sin()).collect();
    let (mut x, mut y) = (b.clone(), b.clone());
    block.solve(&mut x).expect("factored");
    sparse.solve(&mut y).expect("factored");
    let shifted = &case.dense + DMatrix::from_diagonal(&DVector::from_column_slice(&shift));
    let r = &shifted * DVector::from_column_slice(&x) - DVector::from_column_slice(&b);
    let diff = x
        .iter()
        .zip(&y)
        .map(|(a, c)| (a - c).abs())
        .fold(0.0, f64::max);
    assert!(r.amax() < 1e-3, "shifted residual {}", r.amax());
    assert!(
        diff < 1e-9,
        "BlockLdl and SparseLdl differ by {diff:e} with a shift"
    );
}

#[test]
fn hopper_stage_structure_follows_the_knots() {
    for scheme in [Scheme::ImplicitEuler, Scheme::HermiteSimpson] {
        let nlp = task_nlp("forward-hop", scheme);
        let st = nlp.stage_structure().expect("stage-interleaved");
        let layout = *nlp.layout();
        assert_eq!(st.variable_stage.len(), nlp.num_variables());
        assert_eq!(st.constraint_stage.len(), nlp.num_constraints());
        assert_eq!(st.num_stages(), layout.knots);
        for k in 0..layout.knots {
            for i in 0..8 {
                assert_eq!(st.variable_stage[layout.x(k) + i], k, "{scheme:?} x_{k}");
            }
        }
        for k in 0..layout.steps() {
            assert_eq!(st.variable_stage[layout.u(k)], k);
            assert_eq!(st.variable_stage[layout.lambda(k) + 1], k);
            if scheme == Scheme::HermiteSimpson {
                assert_eq!(st.variable_stage[layout.extra(k)], k);
                assert_eq!(st.variable_stage[layout.x(k + 1) - 1], k);
            }
        }
        // Initial state rows in the first stage, goal rows in the last, the dynamics of
        // step k in stage k.
        for (name, row0, len) in nlp.constraint_blocks() {
            let rows = &st.constraint_stage[row0..row0 + len];
            match name {
                "initial" => assert!(rows.iter().all(|&s| s == 0), "{name}"),
                "goal" => assert!(rows.iter().all(|&s| s == layout.knots - 1), "{name}"),
                "dynamics" => {
                    for (q, &s) in rows.iter().enumerate() {
                        assert_eq!(s, q / 8, "dynamics row {q}");
                    }
                }
                _ => assert!(rows.iter().all(|&s| s < layout.knots)),
            }
        }
        assert_eq!(
            st.kkt_stages().len(),
            nlp.num_variables() + nlp.num_constraints()
        );
    }
}

#[test]
fn every_builtin_task_is_block_tridiagonal_and_block_ldl_agrees_with_sparse_ldl() {
    for scheme in [Scheme::ImplicitEuler, Scheme::HermiteSimpson] {
        for name in task_names() {
            let nlp = task_nlp(name, scheme);
            let case = format!("{name} under {scheme:?}");
            // Realistic barrier-like diagonals: δ_w on free variables, 1 + δ_w on bounded
            // ones, −δ_c on equalities.
            for (delta_w, delta_c) in [(1e-8, 1e-8), (1e-4, 1e-8)] {
                let kkt = kkt_at_initial_point(&nlp, delta_w, delta_c);
                let p = &kkt.pattern;
                let stages = p.stages().expect("stages");
                for j in 0..p.dim() {
                    for &i in &p.row_idx()[p.col_ptr()[j]..p.col_ptr()[j + 1]] {
                        assert!(
                            stages[i].abs_diff(stages[j]) <= 1,
                            "{case}: entry ({i}, {j}) couples stages {} and {}",
                            stages[i],
                            stages[j]
                        );
                    }
                }
                let mut block = BlockLdl::new(p).unwrap_or_else(|e| panic!("{case}: {e}"));
                assert_eq!(block.num_stages(), nlp.layout().knots, "{case}");
                assert!(
                    block.max_border_dim() <= 8,
                    "{case}: border {}",
                    block.max_border_dim()
                );
                let mut sparse = SparseLdl::new(p).expect("analysis");
                // Both refined to the floor of double precision, so that the directions
                // compared are the matrix's own to within its conditioning (by default
                // both stop at a relative residual of 10⁻¹², which on these matrices
                // leaves them up to 4·10⁻⁸ apart).
                block.set_refinement_tolerance(Some(0.0));
                sparse.set_refinement_tolerance(Some(0.0));
                let ib = block.factor(&kkt.values).expect("length");
                let is = sparse.factor(&kkt.values).expect("length");
                assert_eq!(ib, is, "{case}, δ_w = {delta_w}");
                assert_eq!(ib.zero, 0, "{case}");
                let b: Vec<f64> = (0..p.dim())
                    .map(|i| ((i * 37 % 101) as f64) / 50.0 - 1.0)
                    .collect();
                let (mut x, mut y) = (b.clone(), b.clone());
                let rb = block.solve(&mut x).expect("factored");
                let rs = sparse.solve(&mut y).expect("factored");
                assert!(
                    rb <= 1e-12,
                    "{case}: BlockLdl residual ratio {rb:e} (SparseLdl {rs:e})"
                );
                let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let diff = x
                    .iter()
                    .zip(&y)
                    .fold(0.0f64, |m, (a, c)| m.max((a - c).abs()));
                assert!(
                    diff <= 1e-8 * scale,
                    "{case}: directions differ by {diff:e} (|x| {scale:e})"
                );
            }
            assert!(
                AutoKkt::new(&kkt_at_initial_point(&nlp, 1e-8, 1e-8).pattern)
                    .expect("analysis")
                    .is_staged()
            );
        }
    }
}

#[test]
fn block_ldl_pivots_where_a_fixed_order_meets_a_zero_pivot() {
    // Without δ_w the KKT matrix of the pure-dynamics task under Hermite–Simpson has, in a
    // fixed pivot order, pivots that the static regularization does not keep from zero;
    // BlockLdl's 2×2 pivots factor it, with the inertia of faer's differently ordered LDLᵀ.
    let nlp = task_nlp("dynamics", Scheme::HermiteSimpson);
    let kkt = kkt_at_initial_point(&nlp, 0.0, 1e-8);
    let mut block = BlockLdl::new(&kkt.pattern).expect("stage structure");
    let mut faer = FaerLdlt::new(&kkt.pattern).expect("analysis");
    // Refined to the floor of double precision (see above).
    block.set_refinement_tolerance(Some(0.0));
    faer.set_refinement_tolerance(Some(0.0));
    let ib = block.factor(&kkt.values).expect("length");
    let iff = faer.factor(&kkt.values).expect("length");
    assert_eq!(ib.zero, 0);
    assert_eq!(ib, iff);
    assert!(block.two_by_two_pivots() > 0);
    let b: Vec<f64> = (0..kkt.pattern.dim()).map(|i| (i as f64).cos()).collect();
    let (mut x, mut y) = (b.clone(), b.clone());
    assert!(block.solve(&mut x).expect("factored") <= 1e-12);
    faer.solve(&mut y).expect("factored");
    let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = x
        .iter()
        .zip(&y)
        .fold(0.0f64, |m, (a, c)| m.max((a - c).abs()));
    assert!(diff <= 1e-8 * scale, "{diff:e} against |x| {scale:e}");
}

#[test]
fn ipm_solver_passes_the_problems_stages_to_its_kkt_pattern() {
    // The solver's assembly carries the NLP's stages (variables', then constraints'), so
    // that `IpmSolver<AutoKkt>` can take `BlockLdl`.
    let nlp = task_nlp("vertical-hop", Scheme::ImplicitEuler);
    let solver: IpmSolver = IpmSolver::new(&nlp, IpmOptions::default()).expect("valid");
    let declared = nlp
        .stage_structure()
        .expect("the hopper's NLP declares its stages");
    assert_eq!(
        solver.kkt_pattern().stages(),
        Some(declared.kkt_stages().as_slice())
    );
    let staged: IpmSolver<AutoKkt> = IpmSolver::new(&nlp, IpmOptions::default()).expect("valid");
    assert_eq!(
        staged.kkt_pattern().stages().map(<[usize]>::len),
        Some(nlp.num_variables() + nlp.num_constraints())
    );
}

#[test]
fn pivoting_fallback_takes_block_ldl_only_where_sparse_ldl_breaks_down() {
    // The matrix of `block_ldl_pivots_where_a_fixed_order_meets_a_zero_pivot`: SparseLdl
    // meets a zero pivot, the fallback factors it with BlockLdl's inertia and solution.
    let nlp = task_nlp("dynamics", Scheme::HermiteSimpson);
    let kkt = kkt_at_initial_point(&nlp, 0.0, 1e-8);
    let mut sparse = SparseLdl::new(&kkt.pattern).expect("analysis");
    let mut block = BlockLdl::new(&kkt.pattern).expect("stage structure");
    let mut fallback = PivotingFallback::new(&kkt.pattern).expect("analysis");
    assert!(fallback.can_pivot());
    assert!(sparse.factor(&kkt.values).expect("length").zero > 0);
    let ib = block.factor(&kkt.values).expect("length");
    let inertia = fallback.factor(&kkt.values).expect("length");
    assert_eq!(inertia, ib);
    assert_eq!(inertia.zero, 0);
    assert!(fallback.pivoted());
    assert_eq!(fallback.fallbacks(), 1);
    let b: Vec<f64> = (0..kkt.pattern.dim()).map(|i| (i as f64).cos()).collect();
    let (mut x, mut y) = (b.clone(), b.clone());
    assert!(fallback.solve(&mut x).expect("factored") <= 1e-12);
    block.solve(&mut y).expect("factored");
    assert_eq!(x, y, "the fallback's solve is BlockLdl's");

    // With δ_w the fixed order does not break down: SparseLdl's factor and solve, and the
    // next factorization starts with SparseLdl again.
    let kkt = kkt_at_initial_point(&nlp, 1e-4, 1e-8);
    let is = sparse.factor(&kkt.values).expect("length");
    assert_eq!(is.zero, 0);
    assert_eq!(fallback.factor(&kkt.values).expect("length"), is);
    assert!(!fallback.pivoted());
    assert_eq!(fallback.fallbacks(), 1);
    let (mut x, mut y) = (b.clone(), b);
    let rf = fallback.solve(&mut x).expect("factored");
    let rs = sparse.solve(&mut y).expect("factored");
    assert_eq!((x, rf), (y, rs), "the fallback's solve is SparseLdl's");
}

#[test]
fn pivoting_fallback_without_stages_is_sparse_ldl() {
    let nlp = task_nlp("vertical-hop", Scheme::ImplicitEuler);
    let kkt = kkt_at_initial_point(&nlp, 1e-4, 1e-8);
    let plain = KktPattern::from_entries(
        kkt.pattern.dim(),
        &(0..kkt.pattern.dim())
            .flat_map(|j| {
                let (p, r) = (kkt.pattern.col_ptr(), kkt.pattern.row_idx());
                (p[j]..p[j + 1]).map(move |s| (r[s], j))
            })
            .collect::<Vec<_>>(),
        kkt.pattern.dual_rows().to_vec(),
    )
    .expect("valid")
    .0;
    let fallback = PivotingFallback::new(&plain).expect("analysis");
    assert!(!fallback.can_pivot());
}

#[test]
fn ipm_solver_with_the_fallback_solves_a_physical_task() {
    // Forward-hop-physical with the monotone rule: SparseLdl's breakdowns make the inertia
    // correction add δ_c (410 iterations); with the fallback the matrix is perturbed only
    // where BlockLdl also needs it, and the same optimum is reached in 44. (With the adaptive
    // update the fallback's path ends in a restoration phase that does not return: README,
    // Performance.)
    let nlp = HopperNlp::new(hopper::ocp::tasks::builtin("forward-hop-physical").expect("task"))
        .expect("valid");
    let options = IpmOptions {
        mu_strategy: hopper::solver::ipm::MuStrategy::Monotone,
        ..hopper::app::pipeline::default_native_options()
    };
    let mut solver: IpmSolver<PivotingFallback> = IpmSolver::new(&nlp, options).expect("valid");
    let result = solver.solve(&nlp, None, None).expect("structure");
    assert_eq!(result.status, hopper::solver::SolveStatus::Converged);
    assert!(result.iterations <= 100, "{} iterations", result.iterations);
    assert!(
        (result.objective - 7326.710789).abs() < 1e-5,
        "{}",
        result.objective
    );
}
