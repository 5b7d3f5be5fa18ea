//! Time series taken from a solution file: time grid, stance intervals, step-wise signals
//! and axis ranges.

use std::ops::Range;

use crate::io::{ModeName, SolutionFile};
use crate::plot::PlotError;

/// Validates `sol`, naming it `which` in the error.
pub(crate) fn checked(sol: &SolutionFile, which: &str) -> Result<(), PlotError> {
    sol.validate().map_err(|source| PlotError::Solution {
        which: which.to_string(),
        source,
    })?;
    if !(sol.params.h.is_finite() && sol.params.h > 0.0) {
        return Err(PlotError::Solution {
            which: which.to_string(),
            source: crate::io::IoError::Invalid {
                field: "params.h".into(),
                reason: format!(
                    "time step must be positive and finite, found {}",
                    sol.params.h
                ),
            },
        });
    }
    Ok(())
}

/// Time of the last knot, s.
pub(crate) fn final_time(sol: &SolutionFile) -> f64 {
    sol.time(sol.num_knots().saturating_sub(1))
}

/// `(t_k, x_k[component])` for every knot.
pub(crate) fn knot_series(
    sol: &SolutionFile,
    rows: &[[f64; 8]],
    component: usize,
) -> Vec<(f64, f64)> {
    rows.iter()
        .enumerate()
        .map(|(k, r)| (sol.time(k), r[component]))
        .collect()
}

/// A per-step signal drawn constant over each step `[t_k, t_{k+1}]`.
pub(crate) fn step_series(
    sol: &SolutionFile,
    rows: &[[f64; 2]],
    component: usize,
) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(2 * rows.len());
    for (k, r) in rows.iter().enumerate() {
        out.push((sol.time(k), r[component]));
        out.push((sol.time(k + 1), r[component]));
    }
    out
}

/// Time intervals (s) of the stance phases: each run of stance knots `a..=b` covers
/// `[t_a − h/2, t_b + h/2]`, clipped to `[0, t_{N−1}]`.
pub(crate) fn stance_intervals(sol: &SolutionFile) -> Vec<(f64, f64)> {
    let h = sol.params.h;
    let end = final_time(sol);
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    let n = sol.modes.len();
    for k in 0..=n {
        let stance = k < n && sol.modes[k] == ModeName::Stance;
        match (stance, start) {
            (true, None) => start = Some(k),
            (false, Some(a)) => {
                let t0 = (sol.time(a) - 0.5 * h).max(0.0);
                let t1 = (sol.time(k - 1) + 0.5 * h).min(end);
                out.push((t0, t1));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// The contact force (N) drawn at knot `k`: that of the step arriving at `k`
/// (`λ_{k−1}`, which holds the foot at knot k), and `λ_0` at knot 0.
pub(crate) fn force_at_knot(sol: &SolutionFile, k: usize) -> [f64; 2] {
    let step = k.saturating_sub(1);
    sol.lambda.get(step).copied().unwrap_or([0.0, 0.0])
}

/// An axis range that holds every value of `values` with a 6 % margin; never empty.
pub(crate) fn padded_range<'a>(values: impl IntoIterator<Item = &'a f64>) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return -1.0..1.0;
    }
    let span = hi - lo;
    let pad = if span > 1e-9 * (1.0 + lo.abs().max(hi.abs())) {
        0.06 * span
    } else {
        0.1 * lo.abs().max(1.0)
    };
    (lo - pad)..(hi + pad)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padded_range_holds_values_and_is_never_empty() {
        let r = padded_range(&[1.0, 3.0]);
        assert!(r.start < 1.0 && r.end > 3.0);
        let flat = padded_range(&[0.0, 0.0]);
        assert!(flat.start < 0.0 && flat.end > 0.0);
        let none = padded_range(&[]);
        assert!(none.start < none.end);
    }
}
