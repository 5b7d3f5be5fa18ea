//! Settings of the continuous replay.

use crate::sim::SimError;

/// Settings of [`replay_continuous`](super::replay_continuous).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousOptions {
    /// RK4 substeps per time step h (≥ 1). PROBLEM.md §9: 20.
    pub substeps: usize,
    /// Baumgarte stabilization rate ω of the pinned foot's constraint, s⁻¹ (finite, ≥ 0):
    /// the foot's drift from its pin obeys `ë + 2ω ė + ω² e = 0` (critically damped).
    /// PROBLEM.md §9: 50 s⁻¹.
    pub baumgarte_omega: f64,
}

impl Default for ContinuousOptions {
    /// PROBLEM.md §9: 20 substeps per h, ω = 50 s⁻¹.
    fn default() -> Self {
        Self {
            substeps: 20,
            baumgarte_omega: 50.0,
        }
    }
}

impl ContinuousOptions {
    /// Checks that `substeps ≥ 1` and that `baumgarte_omega` is finite and non-negative;
    /// the error names the option.
    pub fn validate(&self) -> Result<(), SimError> {
        if self.substeps == 0 {
            return Err(SimError::InvalidOption {
                name: "substeps",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        if !self.baumgarte_omega.is_finite() || self.baumgarte_omega < 0.0 {
            return Err(SimError::InvalidOption {
                name: "baumgarte_omega",
                value: self.baumgarte_omega,
                reason: "must be finite and non-negative",
            });
        }
        Ok(())
    }
}
