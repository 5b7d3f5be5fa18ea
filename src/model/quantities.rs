//! Physical quantities of a state: energy, centre of mass, momenta.

use nalgebra::Vector2;

use crate::model::dynamics::{Coefficients, State, Trig, mass_matrix, split_state};
use crate::model::{Params, kinematics};

/// Kinetic energy `½ q̇ᵀ M(q) q̇`, J.
pub fn kinetic_energy(params: &Params, x: &State) -> f64 {
    let k = Coefficients::new(params);
    let t = Trig::new(x[2], x[3]);
    let (_, v) = split_state(x);
    0.5 * v.dot(&(mass_matrix(&k, &t) * v))
}

/// Potential energy `m1 g y + m2 g p2,y` (zero at y = 0), J.
pub fn potential_energy(params: &Params, x: &State) -> f64 {
    let (q, _) = split_state(x);
    let p2 = kinematics::link2_center(params, &q);
    params.g * (params.m1 * q[1] + params.m2 * p2[1])
}

/// Total mechanical energy T + V, J.
pub fn total_energy(params: &Params, x: &State) -> f64 {
    kinetic_energy(params, x) + potential_energy(params, x)
}

/// Velocity of the whole leg's centre of mass, m/s.
pub fn center_of_mass_velocity(params: &Params, x: &State) -> Vector2<f64> {
    linear_momentum(params, x) / params.total_mass()
}

/// Linear momentum `m1 ṗ1 + m2 ṗ2`, kg·m/s.
pub fn linear_momentum(params: &Params, x: &State) -> Vector2<f64> {
    let (q, v) = split_state(x);
    let p1_dot = Vector2::new(v[0], v[1]);
    let p2_dot = kinematics::link2_center_jacobian(params, &q) * v;
    params.m1 * p1_dot + params.m2 * p2_dot
}

/// Angular momentum about the whole leg's centre of mass (z component, counter-clockwise
/// positive), kg·m²/s: `Σᵢ mᵢ (pᵢ − c) × (ṗᵢ − ċ) + I1 θ̇1 + I2 θ̇2`.
pub fn angular_momentum_about_com(params: &Params, x: &State) -> f64 {
    let (q, v) = split_state(x);
    let c = kinematics::center_of_mass(params, &q);
    let c_dot = center_of_mass_velocity(params, x);
    let p1 = Vector2::new(q[0], q[1]);
    let p1_dot = Vector2::new(v[0], v[1]);
    let p2 = kinematics::link2_center(params, &q);
    let p2_dot = kinematics::link2_center_jacobian(params, &q) * v;
    let cross = |r: Vector2<f64>, w: Vector2<f64>| r[0] * w[1] - r[1] * w[0];
    params.m1 * cross(p1 - c, p1_dot - c_dot)
        + params.m2 * cross(p2 - c, p2_dot - c_dot)
        + params.i1 * v[2]
        + params.i2 * v[3]
}
