//! The filter of the line search: pairs (θ, φ) of constraint violation and barrier
//! objective that a trial point must improve upon in at least one coordinate.

/// Filter entries, already shifted by IPOPT's margins γ_θ, γ_φ. Capacity is reserved when
/// the solver is built.
#[derive(Debug, Clone, Default)]
pub(crate) struct Filter {
    entries: Vec<(f64, f64)>,
}

impl Filter {
    /// An empty filter with room for `capacity` entries.
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            entries: Vec::with_capacity(capacity),
        }
    }

    /// Removes all entries (after a barrier-parameter update).
    pub fn clear(&mut self) {
        self.entries.clear();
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
