//! The leg's points from its generalized coordinates (PROBLEM.md §1), for drawing only.
//!
//! A private copy of the formulas until `hopper::model::kinematics` lands on main.

use crate::io::ParamsRecord;

/// A point in the world frame, m (y up, ground at y = 0).
pub(crate) type Point = [f64; 2];

/// Every point of the leg that a drawing needs, at one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LegPoints {
    /// Lower end of link 1.
    pub foot: Point,
    /// Joint between the links.
    pub knee: Point,
    /// Upper end of link 2.
    pub hip: Point,
    /// Centre of mass of the whole leg.
    pub com: Point,
}

/// The leg's points at `q = [x, y, θ1, θ2]` (m, m, rad, rad) with the masses and lengths of
/// `params`.
pub(crate) fn leg_points(params: &ParamsRecord, q: &[f64]) -> LegPoints {
    let (x, y, th1, th2) = (q[0], q[1], q[2], q[3]);
    let (s1, c1) = th1.sin_cos();
    let (s2, c2) = th2.sin_cos();
    let (hl1, l2) = (0.5 * params.l1, params.l2);
    let foot = [x + hl1 * s1, y - hl1 * c1];
    let knee = [x - hl1 * s1, y + hl1 * c1];
    let hip = [knee[0] - l2 * s2, knee[1] + l2 * c2];
    let p2 = [knee[0] - 0.5 * l2 * s2, knee[1] + 0.5 * l2 * c2];
    let mass = params.m1 + params.m2;
    let com = if mass > 0.0 {
        [
            (params.m1 * x + params.m2 * p2[0]) / mass,
            (params.m1 * y + params.m2 * p2[1]) / mass,
        ]
    } else {
        [0.5 * (x + p2[0]), 0.5 * (y + p2[1])]
    };
    LegPoints {
        foot,
        knee,
        hip,
        com,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> ParamsRecord {
        ParamsRecord {
            m1: 1.0,
            m2: 3.0,
            l1: 1.0,
            l2: 2.0,
            i1: 0.1,
            i2: 0.1,
            g: 9.81,
            h: 0.01,
            actuation: "seed".into(),
        }
    }

    #[test]
    fn links_have_their_lengths_and_com_lies_between_link_centres() {
        let p = params();
        let q = [0.3, 0.7, 0.4, -1.1];
        let pts = leg_points(&p, &q);
        let dist = |a: Point, b: Point| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        assert!((dist(pts.foot, pts.knee) - p.l1).abs() < 1e-12);
        assert!((dist(pts.knee, pts.hip) - p.l2).abs() < 1e-12);
        // Link 1's centre is the midpoint of foot and knee.
        assert!((0.5 * (pts.foot[0] + pts.knee[0]) - q[0]).abs() < 1e-12);
        // The whole centre of mass is 3/4 of the way from link 1's centre to link 2's.
        let p2 = [
            0.5 * (pts.knee[0] + pts.hip[0]),
            0.5 * (pts.knee[1] + pts.hip[1]),
        ];
        let expect = [q[0] + 0.75 * (p2[0] - q[0]), q[1] + 0.75 * (p2[1] - q[1])];
        assert!(dist(pts.com, expect) < 1e-12);
    }

    #[test]
    fn upright_link_points_up() {
        let pts = leg_points(&params(), &[0.0, 0.5, 0.0, 0.0]);
        assert!(pts.foot[1].abs() < 1e-12 && pts.knee[1] > 0.99 && pts.hip[1] > 2.99);
    }
}
