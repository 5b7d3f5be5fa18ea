//! How the two controls `u = [τ1, τ2]` (N·m) enter the equations of motion: `B u`, a
//! generalized force on `q = [x, y, θ1, θ2]`.

use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};

/// The 4×2 input matrix B mapping `u` to generalized forces.
pub type InputMatrix = SMatrix<f64, 4, 2>;

/// An actuation model: which generalized forces the controls produce.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Actuation {
    /// The paper's Eq. 13 (PROBLEM.md §1): τ1 and τ2 act directly on the absolute angles θ1
    /// and θ2, `B = [[0,0],[0,0],[1,0],[0,1]]`. This lets the leg change its angular momentum
    /// in flight, which no real leg can do.
    #[default]
    Seed,
}

impl Actuation {
    /// The input matrix B (constant in q for every model here).
    pub fn input_matrix(self) -> InputMatrix {
        match self {
            Actuation::Seed => InputMatrix::new(0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0),
        }
    }

    /// The name written in solution files (`params.actuation`).
    pub fn name(self) -> &'static str {
        match self {
            Actuation::Seed => "seed",
        }
    }

    /// Parses a name written by [`Actuation::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "seed" => Some(Actuation::Seed),
            _ => None,
        }
    }
}
