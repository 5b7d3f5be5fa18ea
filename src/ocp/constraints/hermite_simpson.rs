//! The separated Hermite–Simpson transcription of PROBLEM.md §9, as constraint families over
//! the extra variables of every step ([`var`]):
//!
//! ```text
//!     accelerations  M(q) a + C(q, v) − B u_k − J_f(q)ᵀ λ̂_k = 0   at x_k, z_k, x̃_{k+1}
//!     collocation    z_k − ½(x_k + x̃_{k+1}) − (h/8)(f_k − f̃_{k+1})          = 0
//!                    x̃_{k+1} − x_k − (h/6)(f_k + 4 f_z + f̃_{k+1})           = 0
//!     end_velocity   into flight:  v_{k+1} − ṽ_{k+1}                          = 0
//!                    stance step:  M(q_{k+1})(v_{k+1} − ṽ_{k+1}) − J_fᵀ ν_k    = 0,  J_f v_{k+1} = 0
//!                    landing:      M(q_{k+1})(v_{k+1} − ṽ_{k+1}) − h J_fᵀ λ_k  = 0,  J_f v_{k+1} = 0
//!     pinned_force   M a(α) + C − B u_k − J_fᵀ λ_c = 0   at x_k, z_k, x_{k+1} of every stance
//!                    step (when unilateral contact or friction bind λ_c), a(α) the
//!                    acceleration with angular part α and zero foot acceleration
//! ```
//!
//! with `x̃_{k+1} = (q_{k+1}, ṽ_{k+1})`, `f = [v; a]` (the acceleration variables stand for
//! M⁻¹(…), so that no M⁻¹ appears and the exact Hessian stays cheap), `λ̂_k = λ_k` on a stance
//! step and 0 on a flown one (into flight, or the landing). The collocation rows are linear.

use crate::model::Params;
use crate::model::inverse_dynamics::{
    FootVelocity, Form, InverseDynamics, PINNED_VARS, PinnedInverseDynamics, pinned_col,
};
use crate::model::{Actuation, Mode};
use crate::ocp::StepKind;
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::constraints::points::{Block, IdImages, Image, PointFamily, plain};
use crate::ocp::layout::Layout;

/// Offsets of a step's extra variables (from [`Layout::extra`]).
pub mod var {
    /// Collocation state z_k (8).
    pub const Z: usize = 0;
    /// End velocity before the correction, ṽ_{k+1} (4).
    pub const V_TILDE: usize = 8;
    /// Velocity correction ν_k (2), N·s.
    pub const NU: usize = 12;
    /// Accelerations at x_k (4).
    pub const A_START: usize = 14;
    /// Accelerations at z_k (4).
    pub const A_MID: usize = 18;
    /// Accelerations at x̃_{k+1} (4).
    pub const A_END: usize = 22;
    /// Extras without the pinned-foot contact forces.
    pub const BASE: usize = 26;
    /// First of three pinned-foot points `[α (2), λ_c (2)]` (at x_k, z_k, x_{k+1}): the
    /// angular accelerations and the contact force of the pinned foot.
    pub const PINNED: usize = 26;
    /// Variables per pinned-foot point.
    pub const PINNED_POINT: usize = 4;
    /// λ_c within a pinned-foot point.
    pub const PINNED_FORCE: usize = 2;
    /// Extras with the pinned-foot contact forces.
    pub const WITH_PINNED: usize = 38;
}

/// Number of extra variables per step: with or without the pinned-foot forces.
pub fn extras(pinned_forces: bool) -> usize {
    if pinned_forces {
        var::WITH_PINNED
    } else {
        var::BASE
    }
}

/// What the families need to know of the task.
pub(crate) struct HermiteSimpson<'a> {
    pub(crate) layout: Layout,
    pub(crate) params: &'a Params,
    pub(crate) actuation: Actuation,
    pub(crate) modes: &'a [Mode],
}

/// The state of a point: global indices of its 8 components.
#[derive(Clone, Copy)]
struct StatePoint {
    q: [usize; 4],
    v: [usize; 4],
}

impl StatePoint {
    fn at(start: usize) -> Self {
        Self {
            q: std::array::from_fn(|i| start + i),
            v: std::array::from_fn(|i| start + 4 + i),
        }
    }
}

fn images(indices: [usize; 4]) -> [Image; 4] {
    indices.map(|g| vec![(g, 1.0)])
}

impl HermiteSimpson<'_> {
    fn dynamics_model(&self, form: Form) -> InverseDynamics {
        InverseDynamics {
            coefficients: crate::model::dynamics::Coefficients::new(self.params),
            input: self.actuation.input_matrix(),
            form,
        }
    }

    fn kind(&self, k: usize) -> StepKind {
        StepKind::of(self.modes, k)
    }

    /// The three points of step k: x_k, z_k and x̃_{k+1} = (q_{k+1}, ṽ_{k+1}).
    fn points(&self, k: usize) -> [StatePoint; 3] {
        let l = &self.layout;
        let e = l.extra(k);
        let end = StatePoint {
            q: StatePoint::at(l.x(k + 1)).q,
            v: std::array::from_fn(|i| e + var::V_TILDE + i),
        };
        [StatePoint::at(l.x(k)), StatePoint::at(e + var::Z), end]
    }

    /// `accelerations`: the inverse dynamics at the three points of every step.
    pub(crate) fn accelerations(&self) -> Box<dyn ConstraintFamily> {
        let l = &self.layout;
        let model = self.dynamics_model(Form::Dynamics);
        let mut blocks = Vec::with_capacity(3 * l.steps());
        for k in 0..l.steps() {
            let e = l.extra(k);
            let stance = self.kind(k) == StepKind::Stance;
            let lambda = if stance {
                plain::<2>(l.lambda(k))
            } else {
                [Vec::new(), Vec::new()]
            };
            let accel = [var::A_START, var::A_MID, var::A_END];
            for (point, a) in self.points(k).into_iter().zip(accel) {
                blocks.push(Block::inverse_dynamics(
                    model,
                    IdImages {
                        q: point.q,
                        v: images(point.v),
                        a: plain::<4>(e + a),
                        u: Some([l.u(k), l.u(k) + 1]),
                        lambda: lambda.clone(),
                    },
                ));
            }
        }
        Box::new(PointFamily {
            name: "accelerations",
            blocks,
        })
    }

    /// `collocation`: the two Hermite–Simpson defects of every step (16 linear rows).
    pub(crate) fn collocation(&self) -> Box<dyn ConstraintFamily> {
        let l = &self.layout;
        let h = self.params.h;
        let mut blocks = Vec::with_capacity(l.steps());
        for k in 0..l.steps() {
            let e = l.extra(k);
            let [start, mid, end] = self.points(k);
            // Global index of component i of a point's state, and of its rate f_i.
            let state = |p: &StatePoint, i: usize| if i < 4 { p.q[i] } else { p.v[i - 4] };
            let rate = |p: &StatePoint, accel: usize, i: usize| {
                if i < 4 { p.v[i] } else { e + accel + i - 4 }
            };
            let mut entries = Vec::with_capacity(16 * 6);
            for i in 0..8 {
                // z − ½ (x_k + x̃) − (h/8)(f_k − f̃)
                entries.push((i, e + var::Z + i, 1.0));
                entries.push((i, state(&start, i), -0.5));
                entries.push((i, state(&end, i), -0.5));
                entries.push((i, rate(&start, var::A_START, i), -h / 8.0));
                entries.push((i, rate(&end, var::A_END, i), h / 8.0));
                // x̃ − x_k − (h/6)(f_k + 4 f_z + f̃)
                let r = 8 + i;
                entries.push((r, state(&end, i), 1.0));
                entries.push((r, state(&start, i), -1.0));
                entries.push((r, rate(&start, var::A_START, i), -h / 6.0));
                entries.push((r, rate(&mid, var::A_MID, i), -4.0 * h / 6.0));
                entries.push((r, rate(&end, var::A_END, i), -h / 6.0));
            }
            blocks.push(Block::Linear { rows: 16, entries });
        }
        Box::new(PointFamily {
            name: "collocation",
            blocks,
        })
    }

    /// `end_velocity`: v_{k+1} from ṽ_{k+1}: equal into flight, projected onto the pinned
    /// foot's constraint by ν_k in stance, by the impact h λ_k at a landing.
    pub(crate) fn end_velocity(&self) -> Box<dyn ConstraintFamily> {
        let l = &self.layout;
        let h = self.params.h;
        let impulse_model = self.dynamics_model(Form::Impulse);
        let foot = FootVelocity {
            half_l1: 0.5 * self.params.l1,
        };
        let mut blocks = Vec::new();
        for k in 0..l.steps() {
            let e = l.extra(k);
            let next = StatePoint::at(l.x(k + 1));
            let jump: [Image; 4] =
                std::array::from_fn(|i| vec![(next.v[i], 1.0), (e + var::V_TILDE + i, -1.0)]);
            let impulse: [Image; 2] = match self.kind(k) {
                StepKind::Flight => {
                    let entries = (0..4)
                        .flat_map(|i| [(i, next.v[i], 1.0), (i, e + var::V_TILDE + i, -1.0)])
                        .collect();
                    blocks.push(Block::Linear { rows: 4, entries });
                    continue;
                }
                StepKind::Stance => plain::<2>(e + var::NU),
                StepKind::Landing => std::array::from_fn(|i| vec![(l.lambda(k) + i, h)]),
            };
            blocks.push(Block::inverse_dynamics(
                impulse_model,
                IdImages {
                    q: next.q,
                    v: std::array::from_fn(|_| Vec::new()),
                    a: jump,
                    u: None,
                    lambda: impulse,
                },
            ));
            blocks.push(Block::model(
                foot,
                vec![
                    vec![(next.q[2], 1.0)],
                    vec![(next.v[0], 1.0)],
                    vec![(next.v[1], 1.0)],
                    vec![(next.v[2], 1.0)],
                ],
            ));
        }
        Box::new(PointFamily {
            name: "end_velocity",
            blocks,
        })
    }

    /// `pinned_force`: the contact force λ_c that the pinned foot needs at x_k, z_k and
    /// x_{k+1} of every stance step (in a layout with [`extras`]`(true)`), from the
    /// pinned-foot dynamics over the angular accelerations α and λ_c.
    pub(crate) fn pinned_force(&self) -> Box<dyn ConstraintFamily> {
        let l = &self.layout;
        let model = PinnedInverseDynamics {
            dynamics: self.dynamics_model(Form::Dynamics),
        };
        let mut blocks = Vec::new();
        for k in (0..l.steps()).filter(|&k| self.kind(k) == StepKind::Stance) {
            let [start, mid, _] = self.points(k);
            let end = StatePoint::at(l.x(k + 1));
            for (j, point) in [start, mid, end].into_iter().enumerate() {
                let base = pinned_point(l, k, j);
                let mut images: [Image; PINNED_VARS] = std::array::from_fn(|_| Vec::new());
                for i in 0..4 {
                    images[pinned_col::Q + i] = vec![(point.q[i], 1.0)];
                    images[pinned_col::V + i] = vec![(point.v[i], 1.0)];
                }
                for i in 0..2 {
                    images[pinned_col::ALPHA + i] = vec![(base + i, 1.0)];
                    images[pinned_col::U + i] = vec![(l.u(k) + i, 1.0)];
                    images[pinned_col::LAMBDA + i] = vec![(base + var::PINNED_FORCE + i, 1.0)];
                }
                blocks.push(Block::model(model, images.to_vec()));
            }
        }
        Box::new(PointFamily {
            name: "pinned_force",
            blocks,
        })
    }
}

/// Global index of the first variable (a_c) of pinned-foot point `j` (0: x_k, 1: z_k,
/// 2: x_{k+1}) of step k.
pub(crate) fn pinned_point(layout: &Layout, k: usize, j: usize) -> usize {
    layout.extra(k) + var::PINNED + j * var::PINNED_POINT
}
