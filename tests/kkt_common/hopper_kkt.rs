//! A realistic reduced KKT matrix of a transcribed task, assembled from the public `Nlp`
//! methods the way the interior-point solver's assembly does it (src/solver/ipm/assembly.rs):
//! fixed variables and free rows decoupled, Hessian and Jacobian at the initial point with
//! small nonzero multipliers, `Σ + δ_w` on the primal diagonal (Σ = 1 on bounded variables),
//! `−D_c` on the dual diagonal (−δ_c on equalities, −1 on inequalities and free rows). The
//! pattern carries the stage structure of the problem.
#![allow(dead_code)]

use hopper::ocp::{HopperNlp, Scheme, tasks};
use hopper::solver::Nlp;
use hopper::solver::ipm::kkt::KktPattern;

/// Names of every built-in task (those `hopper tasks` lists).
pub fn task_names() -> Vec<&'static str> {
    tasks::BUILTIN_TASKS
        .iter()
        .chain(tasks::PHYSICAL_TASKS.iter())
        .copied()
        .collect()
}

/// The built-in task `name` transcribed under `scheme`.
pub fn task_nlp(name: &str, scheme: Scheme) -> HopperNlp {
    let mut task = tasks::builtin(name).expect("built-in task");
    task.scheme = scheme;
    HopperNlp::new(task).expect("valid task")
}

/// A KKT matrix: the pattern (with stages) and its values in slot order.
pub struct Kkt {
    pub pattern: KktPattern,
    pub values: Vec<f64>,
    pub n: usize,
    pub m: usize,
}

/// The KKT matrix of `nlp` at its initial point (see the module doc).
pub fn kkt_at_initial_point(nlp: &dyn Nlp, delta_w: f64, delta_c: f64) -> Kkt {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let (mut xl, mut xu) = (vec![0.0; n], vec![0.0; n]);
    nlp.variable_bounds(&mut xl, &mut xu);
    let (mut gl, mut gu) = (vec![0.0; m], vec![0.0; m]);
    nlp.constraint_bounds(&mut gl, &mut gu);
    let fixed: Vec<bool> = (0..n).map(|j| xl[j] == xu[j]).collect();
    let free: Vec<bool> = (0..m)
        .map(|i| gl[i] == f64::NEG_INFINITY && gu[i] == f64::INFINITY)
        .collect();
    let mut x = vec![0.0; n];
    nlp.initial_point(&mut x);
    let y: Vec<f64> = (0..m).map(|i| 0.1 * ((i as f64) * 0.7).sin()).collect();
    let hess = nlp.hessian_structure();
    let mut hv = vec![0.0; hess.len()];
    nlp.hessian_values(&x, 1.0, &y, &mut hv)
        .expect("Hessian at the initial point");
    let jac = nlp.jacobian_structure();
    let mut jv = vec![0.0; jac.len()];
    nlp.jacobian_values(&x, &mut jv)
        .expect("Jacobian at the initial point");

    let mut entries = Vec::new();
    let mut raw = Vec::new();
    for ((&r, &c), &v) in hess.rows.iter().zip(&hess.cols).zip(&hv) {
        if !fixed[r] && !fixed[c] {
            entries.push((r, c));
            raw.push(v);
        }
    }
    for ((&i, &j), &v) in jac.rows.iter().zip(&jac.cols).zip(&jv) {
        if !fixed[j] && !free[i] {
            entries.push((n + i, j));
            raw.push(v);
        }
    }
    let dual = (0..n + m).map(|k| k >= n).collect();
    let (pattern, slots) = KktPattern::from_entries(n + m, &entries, dual).expect("entries");
    let stages = nlp.stage_structure().expect("stage structure").kkt_stages();
    let pattern = pattern.with_stages(stages).expect("one stage per row");
    let mut values = vec![0.0; pattern.nnz()];
    for (&s, &v) in slots.iter().zip(&raw) {
        values[s] += v;
    }
    let diag = pattern.diag_slots();
    for j in 0..n {
        values[diag[j]] += if fixed[j] {
            1.0
        } else if xl[j].is_finite() || xu[j].is_finite() {
            1.0 + delta_w
        } else {
            delta_w
        };
    }
    for i in 0..m {
        values[diag[n + i]] -= if free[i] || gl[i] != gu[i] {
            1.0
        } else {
            delta_c
        };
    }
    Kkt {
        pattern,
        values,
        n,
        m,
    }
}
