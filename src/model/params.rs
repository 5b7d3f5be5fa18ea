//! Physical parameters of the leg and the time step.

use serde::{Deserialize, Serialize};

use crate::model::ModelError;

/// Physical parameters of the planar RR leg (SI units) and the integration time step.
///
/// Link 1 is the lower link (it ends in the foot), link 2 the upper one; they are joined at
/// the knee. Inertias are about each link's own centre of mass. Gravity acts along −y.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Mass of link 1, kg.
    pub m1: f64,
    /// Mass of link 2, kg.
    pub m2: f64,
    /// Length of link 1, m.
    pub l1: f64,
    /// Length of link 2, m.
    pub l2: f64,
    /// Inertia of link 1 about its centre of mass, kg·m².
    pub i1: f64,
    /// Inertia of link 2 about its centre of mass, kg·m².
    pub i2: f64,
    /// Gravitational acceleration (along −y), m/s².
    pub g: f64,
    /// Time step of the implicit-Euler discretization, s.
    pub h: f64,
}

impl Default for Params {
    /// PROBLEM.md §1: 1 kg and 1 m links, uniform-rod inertias m·l²/12, g = 9.81 m/s²,
    /// h = 0.01 s (100 Hz).
    fn default() -> Self {
        Self {
            m1: 1.0,
            m2: 1.0,
            l1: 1.0,
            l2: 1.0,
            i1: 1.0 / 12.0,
            i2: 1.0 / 12.0,
            g: 9.81,
            h: 0.01,
        }
    }
}

impl Params {
    /// Checks that masses, lengths, inertias and the time step are finite and positive and
    /// that gravity is finite and non-negative.
    pub fn validate(&self) -> Result<(), ModelError> {
        let positive = [
            ("m1", self.m1),
            ("m2", self.m2),
            ("l1", self.l1),
            ("l2", self.l2),
            ("I1", self.i1),
            ("I2", self.i2),
            ("h", self.h),
        ];
        for (name, value) in positive {
            if !value.is_finite() || value <= 0.0 {
                return Err(ModelError::InvalidParameter {
                    name,
                    value,
                    reason: "must be finite and positive",
                });
            }
        }
        if !self.g.is_finite() || self.g < 0.0 {
            return Err(ModelError::InvalidParameter {
                name: "g",
                value: self.g,
                reason: "must be finite and non-negative",
            });
        }
        Ok(())
    }

    /// Total mass m1 + m2, kg.
    pub fn total_mass(&self) -> f64 {
        self.m1 + self.m2
    }

    /// The same parameters with another time step `h` (s).
    pub fn with_time_step(mut self, h: f64) -> Self {
        self.h = h;
        self
    }
}
