//! The animated scene shared by the GIF and the HTML player: the leg's points at every
//! knot, the contact-force arrow and a view box with equal axis units.

use crate::io::{ModeName, SolutionFile};
use crate::plot::kinematics::{LegPoints, Point, leg_points};
use crate::plot::series::force_at_knot;

/// Arrow length of one body weight (m1 + m2)·g, in leg lengths (l1 + l2): a quarter, so
/// that the 1–3 body weights of a stance phase show at a readable length beside the leg.
pub(crate) const ARROW_LEGS_PER_WEIGHT: f64 = 0.25;

/// Longest drawn force arrow, in leg lengths (three body weights); longer forces, such as
/// the landing impulses of 100 body weights and more, are clipped to it (and their magnitude
/// is printed), so that they do not set the size of the view.
pub(crate) const MAX_ARROW_LEGS: f64 = 0.75;

/// Which side of the ground line y = 0 the ground's material is drawn on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Support {
    /// Below the line: a floor (every task that stands on its foot).
    Below,
    /// Above the line: a ceiling, when the centre of mass is below y = 0 at every knot (the
    /// pure-dynamics task, hanging from its pinned foot).
    Above,
}

/// The leg at one knot.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    /// Time, s.
    pub t: f64,
    /// Whether the knot is in stance.
    pub stance: bool,
    /// Foot, knee, hip and centre of mass, m.
    pub pts: LegPoints,
    /// Contact force on the foot, N (see `series::force_at_knot`).
    pub force: [f64; 2],
}

/// Every frame of a solution and how to draw it.
#[derive(Debug, Clone)]
pub(crate) struct Scene {
    /// One frame per knot.
    pub frames: Vec<Frame>,
    /// Body weight (m1 + m2)·g, N.
    pub weight: f64,
    /// Arrow length per newton, m/N: one body weight is drawn a quarter of a leg length
    /// ((l1 + l2)/4) long.
    pub metres_per_newton: f64,
    /// Longest arrow, m.
    pub max_arrow: f64,
    /// View box `[x_min, x_max, y_min, y_max]`, m, holding every frame, arrow and the ground.
    pub view: [f64; 4],
    /// Where the ground's material is drawn.
    pub support: Support,
}

impl Scene {
    /// Builds the scene of a validated solution.
    pub(crate) fn new(sol: &SolutionFile) -> Self {
        let p = &sol.params;
        let leg = (p.l1 + p.l2).abs().max(1e-6);
        let weight = ((p.m1 + p.m2) * p.g).abs();
        let metres_per_newton = if weight > 0.0 {
            ARROW_LEGS_PER_WEIGHT * leg / weight
        } else {
            0.0
        };
        let frames: Vec<Frame> = sol
            .x
            .iter()
            .enumerate()
            .map(|(k, x)| Frame {
                t: sol.time(k),
                stance: sol.modes[k] == ModeName::Stance,
                pts: leg_points(p, &x[..4]),
                force: force_at_knot(sol, k),
            })
            .collect();
        let support = if frames.iter().all(|f| f.pts.com[1] < 0.0) {
            Support::Above
        } else {
            Support::Below
        };
        let mut scene = Scene {
            frames,
            support,
            weight,
            metres_per_newton,
            max_arrow: MAX_ARROW_LEGS * leg,
            view: [0.0; 4],
        };
        scene.view = scene.fit_view(0.12 * leg);
        scene
    }

    /// The arrow vector (m) of a force (N), clipped to [`Scene::max_arrow`]; `true` if clipped.
    pub(crate) fn arrow(&self, force: [f64; 2]) -> ([f64; 2], bool) {
        let v = [
            force[0] * self.metres_per_newton,
            force[1] * self.metres_per_newton,
        ];
        let len = v[0].hypot(v[1]);
        if len > self.max_arrow {
            let s = self.max_arrow / len;
            ([v[0] * s, v[1] * s], true)
        } else {
            (v, false)
        }
    }

    fn fit_view(&self, margin: f64) -> [f64; 4] {
        let mut b = [f64::INFINITY, f64::NEG_INFINITY, 0.0_f64, 0.0_f64];
        let mut grow = |p: Point| {
            b[0] = b[0].min(p[0]);
            b[1] = b[1].max(p[0]);
            b[2] = b[2].min(p[1]);
            b[3] = b[3].max(p[1]);
        };
        for f in &self.frames {
            for p in [f.pts.foot, f.pts.knee, f.pts.hip, f.pts.com] {
                grow(p);
            }
            let (a, _) = self.arrow(f.force);
            grow([f.pts.foot[0] + a[0], f.pts.foot[1] + a[1]]);
        }
        if !b[0].is_finite() {
            b[0] = -1.0;
            b[1] = 1.0;
        }
        [b[0] - margin, b[1] + margin, b[2] - margin, b[3] + margin]
    }
}
