//! A trajectory as rows: what a transcription's decision vector holds, in the units of the
//! model.

use crate::model::{Control, Force, State};

/// A trajectory as rows: states (N), controls (N−1), contact forces (N−1).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// States at the knots.
    pub x: Vec<State>,
    /// Controls of the steps, N·m.
    pub u: Vec<Control>,
    /// Contact forces of the steps, N.
    pub lambda: Vec<Force>,
    /// Hermite–Simpson collocation states of the steps (empty for implicit Euler).
    pub x_mid: Vec<State>,
    /// Hermite–Simpson velocity corrections of the steps, N·s (empty for implicit Euler).
    pub nu: Vec<Force>,
}
