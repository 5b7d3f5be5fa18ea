//! How the two controls `u` (N·m) enter the equations of motion: `B u`, a generalized force
//! on `q = [x, y, θ1, θ2]` (PROBLEM.md §1 and §6).

use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};

use crate::model::{Control, Mode};

/// The 4×2 input matrix B mapping `u` to generalized forces.
pub type InputMatrix = SMatrix<f64, 4, 2>;

/// An actuation model: which generalized forces the controls produce.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Actuation {
    /// The paper's Eq. 13 (PROBLEM.md §1): `u = [τ1, τ2]` act directly on the absolute angles
    /// θ1 and θ2, `B = [[0,0],[0,0],[1,0],[0,1]]`. This lets the leg change its angular
    /// momentum in flight, which no real leg can do.
    #[default]
    Seed,
    /// A physical leg (PROBLEM.md §6): `u = [τa, τk]`, τk a motor at the knee acting between
    /// the links, τa an ankle torque from the ground onto link 1:
    /// `B u = [0, 0, τa − τk, τk]`, and τa = 0 on every step into a flight knot (the ankle has
    /// nothing to push on). Angular momentum about the centre of mass is then conserved in
    /// flight.
    Knee,
}

impl Actuation {
    /// Every actuation model, in the order of [`Actuation::name`]'s documentation.
    pub const ALL: [Actuation; 2] = [Actuation::Seed, Actuation::Knee];

    /// The input matrix B (constant in q for every model here).
    pub fn input_matrix(self) -> InputMatrix {
        match self {
            Actuation::Seed => InputMatrix::new(0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0),
            Actuation::Knee => InputMatrix::new(0.0, 0.0, 0.0, 0.0, 1.0, -1.0, 0.0, 1.0),
        }
    }

    /// The name written in solution files (`params.actuation`): `seed` or `knee`.
    pub fn name(self) -> &'static str {
        match self {
            Actuation::Seed => "seed",
            Actuation::Knee => "knee",
        }
    }

    /// Parses a name written by [`Actuation::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.name() == name)
    }

    /// The symbols of the two controls, for labels: `[τ1, τ2]` or `[τa, τk]`.
    pub fn control_names(self) -> [&'static str; 2] {
        match self {
            Actuation::Seed => ["τ1", "τ2"],
            Actuation::Knee => ["τa", "τk"],
        }
    }

    /// The control that exists only while the foot is on the ground (must be zero on every
    /// step into a flight knot): the ankle torque τa (index 0) of the knee actuation; none
    /// for the seed actuation.
    pub fn ground_only_control(self) -> Option<usize> {
        match self {
            Actuation::Seed => None,
            Actuation::Knee => Some(0),
        }
    }

    /// The controls that act on a step into a knot of mode `arrival`: `u` itself, except
    /// that a ground-only control ([`ground_only_control`](Self::ground_only_control)) is
    /// zero on a step into flight.
    pub fn effective_control(self, u: &Control, arrival: Mode) -> Control {
        let mut out = *u;
        if let (Mode::Flight, Some(i)) = (arrival, self.ground_only_control()) {
            out[i] = 0.0;
        }
        out
    }
}
