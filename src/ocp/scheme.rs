//! The transcription scheme of the dynamics (PROBLEM.md §2 and §9) and the kinds of steps a
//! mode schedule makes.

use serde::{Deserialize, Serialize};

use crate::model::Mode;

/// How the dynamics are discretized over a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// Backward Euler, first order (PROBLEM.md §2; the paper's).
    #[default]
    ImplicitEuler,
    /// Separated Hermite–Simpson with collocation states, flown landing steps ending in a
    /// plastic impact and a velocity projection in stance (PROBLEM.md §9).
    HermiteSimpson,
}

impl Scheme {
    /// Every scheme.
    pub const ALL: [Scheme; 2] = [Scheme::ImplicitEuler, Scheme::HermiteSimpson];

    /// The name used in solution files (`params.scheme`) and task files.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::ImplicitEuler => "implicit-euler",
            Scheme::HermiteSimpson => "hermite-simpson",
        }
    }

    /// Parses a name written by [`Scheme::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Whether the leg flies during a step of this kind (no contact force acts inside it,
    /// and the knee actuation's ankle torque is zero): every step into flight, and under
    /// Hermite–Simpson also the landing step, which is flown and ends in an impact.
    pub fn flown(self, kind: StepKind) -> bool {
        match kind {
            StepKind::Flight => true,
            StepKind::Landing => self == Scheme::HermiteSimpson,
            StepKind::Stance => false,
        }
    }
}

/// What a step does, from the modes of the knots it joins.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepKind {
    /// Into a flight knot: λ = 0.
    Flight,
    /// From a stance knot into a stance knot: the foot pinned.
    Stance,
    /// From a flight knot into a stance knot: the touch-down.
    Landing,
}

impl StepKind {
    /// The kind of step k of the schedule `modes` (k + 1 < modes.len()).
    pub fn of(modes: &[Mode], k: usize) -> Self {
        match (modes[k], modes[k + 1]) {
            (_, Mode::Flight) => StepKind::Flight,
            (Mode::Flight, Mode::Stance) => StepKind::Landing,
            (Mode::Stance, Mode::Stance) => StepKind::Stance,
        }
    }

    /// Whether the step arrives at a stance knot.
    pub fn into_stance(self) -> bool {
        self != StepKind::Flight
    }
}
