//! `BalancedLdl`: `PivotingFallback`'s inertia always, its solves of the matrices without a
//! Hessian perturbation (bit for bit), and on the matrices with one the Ruiz-balanced
//! factorization's solves, which agree with the pivoted LU's where the one-pass scaling's
//! do not.

#[path = "kkt_common/hopper_kkt.rs"]
mod hopper_kkt;

use hopper::ocp::Scheme;
use hopper::solver::ipm::kkt::{BalancedLdl, KktSolver, LuSolve, PivotingFallback, SparseLdl};
use hopper_kkt::{Kkt, kkt_at_initial_point, task_names, task_nlp};

/// A right-hand side with entries of both signs and of the size of a residual.
fn rhs(dim: usize) -> Vec<f64> {
    (0..dim)
        .map(|i| ((i * 37 % 101) as f64) / 50.0 - 1.0)
        .collect()
}

/// The solutions of `kkt` by `BalancedLdl` (told `delta_w`) and by `PivotingFallback` (the
/// one-pass `SparseLdl` on these matrices), after checking that both count the same
/// inertia.
fn solve_both(kkt: &Kkt, delta_w: f64) -> (BalancedLdl, Vec<f64>, Vec<f64>) {
    let mut balanced = BalancedLdl::new(&kkt.pattern).expect("analysis");
    let mut sparse = PivotingFallback::new(&kkt.pattern).expect("analysis");
    balanced.set_hessian_perturbation(delta_w);
    let ib = balanced.factor(&kkt.values).expect("length");
    let is = sparse.factor(&kkt.values).expect("length");
    assert_eq!(ib, is, "the inertia is PivotingFallback's");
    let b = rhs(kkt.pattern.dim());
    let (mut xb, mut xs) = (b.clone(), b);
    balanced.solve(&mut xb).expect("factored");
    sparse.solve(&mut xs).expect("factored");
    (balanced, xb, xs)
}

/// Largest difference relative to the largest entry of `reference`.
fn relative_error(x: &[f64], reference: &[f64]) -> f64 {
    let scale = reference.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    x.iter()
        .zip(reference)
        .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()))
        / scale
}

#[test]
fn without_a_hessian_perturbation_it_is_the_pivoting_fallback() {
    for name in task_names() {
        let kkt = kkt_at_initial_point(&task_nlp(name, Scheme::ImplicitEuler), 0.0, 1e-8);
        let (balanced, xb, xs) = solve_both(&kkt, 0.0);
        assert_eq!(xb, xs, "{name}");
        assert_eq!(balanced.balanced_solves(), 0, "{name}");
    }
}

#[test]
fn with_a_large_hessian_perturbation_it_solves_as_the_pivoted_lu() {
    // The back flip's KKT matrix at its initial point with δ_w = 10⁴ (the size δ_w reaches
    // from perturbed starts): the primal rows' one-pass scale is set by δ_w.
    let nlp = task_nlp("back-flip", Scheme::ImplicitEuler);
    let delta_w = 1e4;
    let kkt = kkt_at_initial_point(&nlp, delta_w, 0.0);
    let (balanced, xb, xs) = solve_both(&kkt, delta_w);
    assert_eq!(balanced.balanced_solves(), 1);
    assert_eq!(balanced.balanced_failures(), 0);
    let mut lu = LuSolve::new(&kkt.pattern).expect("analysis");
    lu.factor(&kkt.values).expect("length");
    let mut xl = rhs(kkt.pattern.dim());
    lu.solve(&mut xl).expect("factored");
    // Measured: 1.3e-7 balanced, 0.96 one-pass (the case is one where it matters).
    let (eb, es) = (relative_error(&xb, &xl), relative_error(&xs, &xl));
    assert!(
        eb <= 1e-6,
        "balanced: relative error {eb:e} (one-pass {es:e})"
    );
    assert!(es >= 1e-2, "one-pass: relative error {es:e}");
}

#[test]
fn a_refinement_shift_set_before_the_lazy_factorization_holds() {
    // The inertia correction sets the shift (δ_c kept out of the direction) between the
    // factorization and the first solve, which is when the balanced factorization is made:
    // the solve must be the same as with the shift set after that factorization.
    let nlp = task_nlp("front-flip", Scheme::ImplicitEuler);
    let (delta_w, delta_c) = (1e2, 1e-6);
    let kkt = kkt_at_initial_point(&nlp, delta_w, delta_c);
    let shift: Vec<f64> = (0..kkt.pattern.dim())
        .map(|i| if i >= kkt.n { delta_c } else { 0.0 })
        .collect();
    let b = rhs(kkt.pattern.dim());
    let solve = |shift_first: bool, shift: &[f64]| {
        let mut balanced = BalancedLdl::new(&kkt.pattern).expect("analysis");
        balanced.set_hessian_perturbation(delta_w);
        balanced.factor(&kkt.values).expect("length");
        if shift_first {
            balanced.set_refinement_shift(shift).expect("length");
        } else {
            let mut first = b.clone();
            balanced.solve(&mut first).expect("factored");
            balanced.set_refinement_shift(shift).expect("length");
        }
        let mut x = b.clone();
        balanced.solve(&mut x).expect("factored");
        assert_eq!(balanced.balanced_solves(), if shift_first { 1 } else { 2 });
        x
    };
    let before = solve(true, &shift);
    assert_eq!(before, solve(false, &shift));
    assert_ne!(
        before,
        solve(true, &vec![0.0; shift.len()]),
        "the shift matters"
    );
}

#[test]
fn the_one_pass_factorization_refines_to_a_hundredth_of_the_static_regularization() {
    // The one-pass `SparseLdl` stops refining at a relative residual of 10⁻² δ_d (10⁻¹² at
    // the default δ_d), not at the floor of double precision: fewer steps to a direction
    // that agrees with the floor's to the matrix's conditioning; with δ_d scaled down (the
    // fine grids) the target falls with it, to the floor.
    let nlp = task_nlp("back-flip", Scheme::ImplicitEuler);
    let kkt = kkt_at_initial_point(&nlp, 0.0, 1e-8);
    let b = rhs(kkt.pattern.dim());
    let solve = |delta_d: Option<f64>, tolerance: Option<f64>| {
        let mut ldl = SparseLdl::new(&kkt.pattern).expect("analysis");
        if let Some(d) = delta_d {
            ldl.set_dual_regularization(d);
        }
        ldl.set_refinement_tolerance(tolerance);
        let inertia = ldl.factor(&kkt.values).expect("length");
        assert_eq!(inertia.zero, 0);
        let mut x = b.clone();
        let ratio = ldl.solve(&mut x).expect("factored");
        (x, ratio, ldl.refinement_steps())
    };
    let (x_rule, ratio_rule, steps_rule) = solve(None, None);
    let (x_floor, ratio_floor, steps_floor) = solve(None, Some(0.0));
    assert!(ratio_rule <= 1e-12, "ratio {ratio_rule:e}");
    assert!(
        ratio_floor <= ratio_rule,
        "{ratio_floor:e} against {ratio_rule:e}"
    );
    assert!(
        steps_rule < steps_floor,
        "{steps_rule} refinement steps by the rule, {steps_floor} to the floor"
    );
    // Measured: a relative residual of 2.2·10⁻¹³ after one step against 4.9·10⁻¹⁶ after two,
    // and directions 4.9·10⁻⁶ apart: this matrix (δ_w = 0 at the initial point) amplifies
    // the residual by about 10⁷, as an inexact Newton step may.
    let error = relative_error(&x_rule, &x_floor);
    assert!(
        error <= 1e-4,
        "the rule's direction is {error:e} from the floor's"
    );
    // The target follows δ_d: at δ_d = 10⁻⁸ it is 10⁻¹⁰, and refinement stops there (measured:
    // 4.9·10⁻¹¹ after 3 steps, where the floor takes 10) rather than at a fixed 10⁻¹².
    let (_, ratio_large, steps_large) = solve(Some(1e-8), None);
    let (_, _, steps_large_floor) = solve(Some(1e-8), Some(0.0));
    assert!(
        ratio_large <= 1e-10 && ratio_large > 1e-12,
        "δ_d = 1e-8: ratio {ratio_large:e}"
    );
    assert!(steps_large < steps_large_floor);
}

#[test]
fn with_a_hessian_perturbation_of_1e_4_and_more_a_wrong_balanced_inertia_is_the_verdict() {
    // With δ_w ≥ 10⁻⁴ the balanced factorization comes first; where its inertia is not the
    // wanted one it is the answer (no one-pass factorization), where it is, the one-pass
    // inertia decides. Either way the inertia is PivotingFallback's on these matrices.
    let nlp = task_nlp("back-flip", Scheme::ImplicitEuler);
    let wanted = |kkt: &Kkt| hopper::solver::ipm::kkt::Inertia {
        positive: kkt.n,
        negative: kkt.m,
        zero: 0,
    };
    for delta_w in [1e-3, 1e2] {
        // The reference matrix: the wanted inertia, confirmed by the one-pass factorization.
        let kkt = kkt_at_initial_point(&nlp, delta_w, 0.0);
        let (balanced, _, _) = solve_both(&kkt, delta_w);
        assert_eq!(balanced.balanced_verdicts(), 0, "δ_w = {delta_w}");
        // A primal diagonal entry made strongly negative (the first, by row, that gives the
        // matrix a negative eigenvalue too many: a variable the constraints leave free),
        // which the balanced factorization then reports alone.
        let mut fallback = PivotingFallback::new(&kkt.pattern).expect("analysis");
        let wrong = (0..kkt.n)
            .step_by(7)
            .map(|j| {
                let mut values = kkt.values.clone();
                values[kkt.pattern.diag_slots()[j]] -= 1e6;
                values
            })
            .find(|values| fallback.factor(values).expect("length") != wanted(&kkt))
            .expect("a free variable");
        let ip = fallback.factor(&wrong).expect("length");
        let mut ldl = BalancedLdl::new(&kkt.pattern).expect("analysis");
        ldl.set_hessian_perturbation(delta_w);
        let ib = ldl.factor(&wrong).expect("length");
        assert_eq!(ib, ip, "δ_w = {delta_w}");
        assert_eq!(ldl.balanced_verdicts(), 1, "δ_w = {delta_w}");
    }
    // Below 10⁻⁴ the one-pass factorization gives every inertia.
    let kkt = kkt_at_initial_point(&nlp, 1e-5, 0.0);
    let mut fallback = PivotingFallback::new(&kkt.pattern).expect("analysis");
    let mut ldl = BalancedLdl::new(&kkt.pattern).expect("analysis");
    ldl.set_hessian_perturbation(1e-5);
    let mut wrong_seen = false;
    for j in (0..kkt.n).step_by(7) {
        let mut values = kkt.values.clone();
        values[kkt.pattern.diag_slots()[j]] -= 1e6;
        let ib = ldl.factor(&values).expect("length");
        assert_eq!(ib, fallback.factor(&values).expect("length"));
        wrong_seen |= ib != wanted(&kkt);
    }
    assert!(wrong_seen);
    assert_eq!(ldl.balanced_verdicts(), 0);
}
