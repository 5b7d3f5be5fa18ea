//! The leg's points from its generalized coordinates, for drawing: an adapter from the
//! solution file's parameters to [`crate::model::kinematics`] (PROBLEM.md §1).

use crate::io::ParamsRecord;
use crate::model::kinematics::{self, Coords};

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
/// `params`. A leg of zero total mass (which `validate` of the model rejects) puts its centre
/// of mass midway between the link centres instead of dividing by zero.
pub(crate) fn leg_points(params: &ParamsRecord, q: &[f64]) -> LegPoints {
    let p = params.params();
    let c = Coords::new(q[0], q[1], q[2], q[3]);
    let arr = |v: kinematics::Point| [v[0], v[1]];
    let com = if p.total_mass() > 0.0 {
        arr(kinematics::center_of_mass(&p, &c))
    } else {
        let p2 = kinematics::link2_center(&p, &c);
        [0.5 * (q[0] + p2[0]), 0.5 * (q[1] + p2[1])]
    };
    LegPoints {
        foot: arr(kinematics::foot(&p, &c)),
        knee: arr(kinematics::knee(&p, &c)),
        hip: arr(kinematics::hip(&p, &c)),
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
            scheme: Default::default(),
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
