//! The filter of the line search: pairs (θ, φ) of constraint violation and barrier
//! objective that a trial point must improve upon in at least one coordinate.

/// Filter entries, already shifted by IPOPT's margins γ_θ, γ_φ. Capacity is reserved when
/// the solver is built.
#[derive(Debug, Clone, Default)]
pub(crate) struct Filter {
    entries: Vec<(f64, f64)>,
    /// Whether the last trial point rejected was rejected by the filter (rather than by
    /// the test against the current iterate).
    last_rejection_by_filter: bool,
    /// Successive line searches whose accepted point came after a rejection by the filter.
    rejections_in_a_row: usize,
    /// Resets by the heuristic since the solve began.
    resets: usize,
}

impl Filter {
    /// An empty filter with room for `capacity` entries.
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            entries: Vec::with_capacity(capacity),
            last_rejection_by_filter: false,
            rejections_in_a_row: 0,
            resets: 0,
        }
    }

    /// Removes all entries (after a barrier-parameter update) and the count of the reset
    /// heuristic.
    pub fn clear(&mut self) {
        self.entries.clear();
        self.last_rejection_by_filter = false;
        self.rejections_in_a_row = 0;
    }

    /// Empties the filter for a new solve, the count of its resets included.
    pub fn restart(&mut self) {
        self.clear();
        self.resets = 0;
    }

    /// Records a rejected trial point: by the filter, or by the test against the current
    /// iterate.
    pub fn note_rejection(&mut self, by_filter: bool) {
        self.last_rejection_by_filter = by_filter;
    }

    /// Records an accepted trial point, and clears the filter if this is the `trigger`-th
    /// line search in a row whose last rejection was the filter's and fewer than
    /// `max_resets` resets have happened since [`restart`](Self::restart) (IPOPT's filter
    /// reset heuristic, `FilterLSAcceptor::CheckAcceptabilityOfTrialPoint`, with its
    /// `filter_reset_trigger` and `max_filter_resets`; a `trigger` of 0 disables it).
    /// Returns whether it cleared the filter.
    pub fn note_acceptance(&mut self, trigger: usize, max_resets: usize) -> bool {
        let mut reset = false;
        if trigger > 0 && self.resets < max_resets {
            if self.last_rejection_by_filter {
                self.rejections_in_a_row += 1;
                if self.rejections_in_a_row >= trigger {
                    self.clear();
                    self.resets += 1;
                    reset = true;
                }
            } else {
                self.rejections_in_a_row = 0;
            }
        }
        self.last_rejection_by_filter = false;
        reset
    }

    /// Whether (θ, φ) is acceptable: strictly better than every entry in θ or in φ.
    pub fn acceptable(&self, theta: f64, phi: f64) -> bool {
        self.entries.iter().all(|&(t, p)| theta < t || phi < p)
    }

    /// Adds an entry and drops those it dominates.
    pub fn add(&mut self, theta: f64, phi: f64) {
        self.entries.retain(|&(t, p)| t < theta || p < phi);
        self.entries.push((theta, phi));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A filter holding one entry that blocks (θ, φ) = (1, 1).
    fn blocking() -> Filter {
        let mut f = Filter::with_capacity(4);
        f.add(0.5, 0.5);
        f
    }

    /// One line search: `by_filter` trial points refused by the filter (then, if
    /// `by_iterate`, one refused by the current-iterate test), then an accepted one;
    /// returns whether it cleared the filter (trigger 5, at most 2 resets).
    fn line_search(f: &mut Filter, by_filter: usize, by_iterate: bool) -> bool {
        for _ in 0..by_filter {
            f.note_rejection(true);
        }
        if by_iterate {
            f.note_rejection(false);
        }
        f.note_acceptance(5, 2)
    }

    #[test]
    fn five_line_searches_in_a_row_ended_by_the_filter_clear_it() {
        let mut f = blocking();
        for _ in 0..4 {
            assert!(!line_search(&mut f, 1, false));
            assert!(!f.acceptable(1.0, 1.0));
        }
        assert!(line_search(&mut f, 2, false));
        assert!(f.acceptable(1.0, 1.0), "the fifth clears the filter");
    }

    #[test]
    fn a_line_search_not_ended_by_the_filter_restarts_the_count() {
        let mut f = blocking();
        for _ in 0..4 {
            assert!(!line_search(&mut f, 1, false));
        }
        // Accepted at its first trial point: the count starts again.
        assert!(!line_search(&mut f, 0, false));
        for _ in 0..4 {
            assert!(!line_search(&mut f, 1, false));
        }
        // The last rejection was the current-iterate test's, not the filter's.
        assert!(!line_search(&mut f, 3, true));
        assert!(!f.acceptable(1.0, 1.0));
        for _ in 0..4 {
            assert!(!line_search(&mut f, 1, false));
        }
        assert!(line_search(&mut f, 1, false));
    }

    #[test]
    fn resets_stop_at_the_limit_until_the_next_solve() {
        let mut f = blocking();
        let mut resets = 0;
        for _ in 0..30 {
            if line_search(&mut f, 1, false) {
                resets += 1;
                f.add(0.5, 0.5);
            }
        }
        assert_eq!(resets, 2, "max_resets = 2");
        // A barrier update clears the filter but not the count of resets.
        f.clear();
        f.add(0.5, 0.5);
        assert!((0..10).all(|_| !line_search(&mut f, 1, false)));
        f.restart();
        f.add(0.5, 0.5);
        assert_eq!((0..5).filter(|_| line_search(&mut f, 1, false)).count(), 1);
    }

    #[test]
    fn a_zero_trigger_disables_the_heuristic() {
        let mut f = blocking();
        for _ in 0..20 {
            f.note_rejection(true);
            assert!(!f.note_acceptance(0, 5));
        }
        assert!(!f.acceptable(1.0, 1.0));
    }
}
