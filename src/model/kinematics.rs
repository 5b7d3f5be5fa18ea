//! Positions of the leg's points and the foot Jacobian (PROBLEM.md §1).
//!
//! `q = [x, y, θ1, θ2]`: (x, y) is the centre of mass of link 1 in the world frame (m, y up,
//! ground at y = 0); θ1, θ2 are the absolute angles of the links from the +y axis (rad,
//! counter-clockwise positive). The unit vector from a link's lower end to its upper end is
//! `e(θ) = (−sin θ, cos θ)`.

use nalgebra::{Matrix2x4, Vector2, Vector4};

use crate::model::Params;

/// Generalized coordinates `[x, y, θ1, θ2]` (m, m, rad, rad).
pub type Coords = Vector4<f64>;

/// A point in the world plane, m.
pub type Point = Vector2<f64>;

/// Unit vector from a link's lower end to its upper end at absolute angle `theta` (rad).
pub fn link_direction(theta: f64) -> Point {
    Point::new(-theta.sin(), theta.cos())
}

/// The foot (lower end of link 1): `(x + ½l1 sin θ1, y − ½l1 cos θ1)`.
pub fn foot(p: &Params, q: &Coords) -> Point {
    Point::new(q[0], q[1]) - 0.5 * p.l1 * link_direction(q[2])
}

/// The knee (upper end of link 1): `(x − ½l1 sin θ1, y + ½l1 cos θ1)`.
pub fn knee(p: &Params, q: &Coords) -> Point {
    Point::new(q[0], q[1]) + 0.5 * p.l1 * link_direction(q[2])
}

/// The centre of mass of link 2: knee + ½l2 e(θ2).
pub fn link2_center(p: &Params, q: &Coords) -> Point {
    knee(p, q) + 0.5 * p.l2 * link_direction(q[3])
}

/// The hip (upper end of link 2): knee + l2 e(θ2).
pub fn hip(p: &Params, q: &Coords) -> Point {
    knee(p, q) + p.l2 * link_direction(q[3])
}

/// The centre of mass of the whole leg, m.
pub fn center_of_mass(p: &Params, q: &Coords) -> Point {
    (p.m1 * Point::new(q[0], q[1]) + p.m2 * link2_center(p, q)) / p.total_mass()
}

/// The foot Jacobian `J_f = ∂p_f/∂q = [[1, 0, ½l1 cos θ1, 0], [0, 1, ½l1 sin θ1, 0]]`.
pub fn foot_jacobian(p: &Params, q: &Coords) -> Matrix2x4<f64> {
    let a = 0.5 * p.l1;
    let (s1, c1) = q[2].sin_cos();
    Matrix2x4::new(1.0, 0.0, a * c1, 0.0, 0.0, 1.0, a * s1, 0.0)
}

/// The Jacobian of link 2's centre, `∂p_2/∂q` (used for its velocity `ṗ_2 = J_2 q̇`).
pub fn link2_center_jacobian(p: &Params, q: &Coords) -> Matrix2x4<f64> {
    let (a, b) = (0.5 * p.l1, 0.5 * p.l2);
    let (s1, c1) = q[2].sin_cos();
    let (s2, c2) = q[3].sin_cos();
    Matrix2x4::new(1.0, 0.0, -a * c1, -b * c2, 0.0, 1.0, -a * s1, -b * s2)
}
