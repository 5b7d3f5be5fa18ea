//! Constraint rows built from small residual blocks evaluated at "points": each block is a
//! model residual (the inverse dynamics, the foot's velocity or acceleration) or a linear
//! combination, whose local variables are linear images of the decision vector
//! (`local_i = Σ c · w[g]`). The block's exact local Jacobian and Hessian map to global
//! entries through those images, so one piece of code serves every point of a
//! transcription (Hermite–Simpson's knot, collocation and end points, its velocity jumps
//! and its pinned-foot contact forces).

use nalgebra::{SMatrix, Vector2, Vector4};

use crate::model::Control;
use crate::model::inverse_dynamics::{
    FootRate, InverseDynamics, PINNED_VARS, POINT_VARS, PinnedInverseDynamics, Point, col, foot_col,
};
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::lower;
use crate::solver::SparsityPattern;

/// The global image of one local variable: `Σ coefficient · w[index]` (empty: zero).
pub(crate) type Image = Vec<(usize, f64)>;

/// A residual block.
pub(crate) enum Block {
    /// `M a + C − B u − J_fᵀ λ` or `M a − J_fᵀ λ` (4 rows) over the 16 local variables of
    /// [`col`].
    InverseDynamics {
        model: InverseDynamics,
        images: Box<[Image; POINT_VARS]>,
        /// The model's Jacobian pattern, computed once.
        pattern: Vec<(usize, usize)>,
    },
    /// The pinned-foot dynamics (4 rows) over the 14 local variables of
    /// [`pinned_col`](crate::model::inverse_dynamics::pinned_col).
    Pinned {
        model: PinnedInverseDynamics,
        images: Box<[Image; PINNED_VARS]>,
        /// The model's Jacobian and Hessian patterns, computed once.
        pattern: Vec<(usize, usize)>,
        hessian_pattern: Vec<(usize, usize)>,
    },
    /// `J_f s (+ J̇_f q̇)` (2 rows) over the 5 local variables of [`foot_col`].
    Foot { model: FootRate, images: [Image; 5] },
    /// Linear rows: `(local row, global column, coefficient)` entries (no constant).
    Linear {
        rows: usize,
        entries: Vec<(usize, usize, f64)>,
    },
}

fn gather<const L: usize>(images: &[Image; L], w: &[f64]) -> [f64; L] {
    std::array::from_fn(|i| images[i].iter().map(|&(g, c)| c * w[g]).sum())
}

fn id_point(v: &[f64; POINT_VARS]) -> Point {
    Point {
        q: Vector4::new(v[0], v[1], v[2], v[3]),
        v: Vector4::new(v[4], v[5], v[6], v[7]),
        a: Vector4::new(v[8], v[9], v[10], v[11]),
        u: Control::new(v[12], v[13]),
        lambda: Vector2::new(v[14], v[15]),
    }
}

fn foot_args(v: &[f64; 5]) -> (f64, f64, [f64; 3]) {
    (
        v[foot_col::THETA1],
        v[foot_col::OMEGA1],
        [v[foot_col::SX], v[foot_col::SY], v[foot_col::STHETA1]],
    )
}

impl Block {
    /// An inverse-dynamics block of `model` over the local-variable images `images`.
    pub(crate) fn inverse_dynamics(model: InverseDynamics, images: IdImages) -> Self {
        Block::InverseDynamics {
            pattern: model.jacobian_pattern(),
            images: images.into_images(),
            model,
        }
    }

    /// A pinned-foot block of `model` over the local-variable images `images`.
    pub(crate) fn pinned(model: PinnedInverseDynamics, images: [Image; PINNED_VARS]) -> Self {
        Block::Pinned {
            pattern: model.jacobian_pattern(),
            hessian_pattern: model.hessian_pattern(),
            images: Box::new(images),
            model,
        }
    }

    fn rows(&self) -> usize {
        match self {
            Block::InverseDynamics { .. } | Block::Pinned { .. } => 4,
            Block::Foot { .. } => 2,
            Block::Linear { rows, .. } => *rows,
        }
    }

    fn values(&self, w: &[f64], out: &mut [f64]) {
        match self {
            Block::InverseDynamics { model, images, .. } => {
                let r = model.residual(&id_point(&gather(images, w)));
                out.copy_from_slice(r.as_slice());
            }
            Block::Pinned { model, images, .. } => {
                let r = model.residual(&gather(images, w));
                out.copy_from_slice(r.as_slice());
            }
            Block::Foot { model, images } => {
                let (t, o, s) = foot_args(&gather(images, w));
                out.copy_from_slice(model.residual(t, o, s).as_slice());
            }
            Block::Linear { entries, .. } => {
                out.fill(0.0);
                for &(r, g, c) in entries {
                    out[r] += c * w[g];
                }
            }
        }
    }

    /// Local Jacobian entries `(row, local col)` and the images of the columns.
    fn for_jacobian_pattern(&self, mut visit: impl FnMut(usize, &Image)) {
        match self {
            Block::InverseDynamics {
                images, pattern, ..
            } => {
                for &(r, c) in pattern {
                    visit(r, &images[c]);
                }
            }
            Block::Pinned {
                images, pattern, ..
            } => {
                for &(r, c) in pattern {
                    visit(r, &images[c]);
                }
            }
            Block::Foot { images, model } => {
                let cols: &[usize] = if model.acceleration {
                    &[0, 1, 2, 3, 4]
                } else {
                    &[0, 2, 3, 4]
                };
                for r in 0..2 {
                    for &c in cols {
                        visit(r, &images[c]);
                    }
                }
            }
            Block::Linear { .. } => {}
        }
    }

    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        if let Block::Linear { entries, .. } = self {
            for &(r, g, _) in entries {
                pattern.push(row0 + r, g);
            }
            return;
        }
        self.for_jacobian_pattern(|r, image| {
            for &(g, _) in image {
                pattern.push(row0 + r, g);
            }
        });
    }

    /// Fills the Jacobian values in the order of [`jacobian_structure`](Self::jacobian_structure),
    /// returning how many were written.
    fn jacobian_values(&self, w: &[f64], out: &mut [f64]) -> usize {
        let mut e = 0;
        let mut write = |value: f64| {
            out[e] = value;
            e += 1;
        };
        match self {
            Block::InverseDynamics {
                model,
                images,
                pattern,
            } => {
                let jac = model.jacobian(&id_point(&gather(images, w)));
                for &(r, c) in pattern {
                    for &(_, coef) in &images[c] {
                        write(coef * jac[(r, c)]);
                    }
                }
            }
            Block::Pinned {
                model,
                images,
                pattern,
                ..
            } => {
                let jac = model.jacobian(&gather(images, w));
                for &(r, c) in pattern {
                    for &(_, coef) in &images[c] {
                        write(coef * jac[(r, c)]);
                    }
                }
            }
            Block::Foot { model, images } => {
                let (t, o, s) = foot_args(&gather(images, w));
                let jac = model.jacobian(t, o, s);
                let cols: &[usize] = if model.acceleration {
                    &[0, 1, 2, 3, 4]
                } else {
                    &[0, 2, 3, 4]
                };
                for r in 0..2 {
                    for &c in cols {
                        for &(_, coef) in &images[c] {
                            write(coef * jac[(r, c)]);
                        }
                    }
                }
            }
            Block::Linear { entries, .. } => {
                for &(_, _, coef) in entries {
                    write(coef);
                }
            }
        }
        e
    }

    fn hessian_local_pattern(&self) -> &[(usize, usize)] {
        match self {
            Block::InverseDynamics { model, .. } => model.hessian_pattern(),
            Block::Pinned {
                hessian_pattern, ..
            } => hessian_pattern,
            Block::Foot { model, .. } => model.hessian_pattern(),
            Block::Linear { .. } => &[],
        }
    }

    fn images(&self) -> &[Image] {
        match self {
            Block::InverseDynamics { images, .. } => &images[..],
            Block::Pinned { images, .. } => &images[..],
            Block::Foot { images, .. } => &images[..],
            Block::Linear { .. } => &[],
        }
    }

    fn hessian_structure(&self, pattern: &mut SparsityPattern) {
        let images = self.images();
        for &(a, b) in self.hessian_local_pattern() {
            for &(ga, _) in &images[a] {
                for &(gb, _) in &images[b] {
                    let (r, c) = lower(ga, gb);
                    pattern.push(r, c);
                }
            }
        }
    }

    /// Fills `Σ yᵢ ∇²rᵢ` in the order of [`hessian_structure`](Self::hessian_structure),
    /// returning how many values were written.
    fn hessian_values(&self, w: &[f64], y: &[f64], out: &mut [f64]) -> usize {
        let mut e = 0;
        let mut emit = |images: &[Image], h: &dyn Fn(usize, usize) -> f64| {
            for &(a, b) in self.hessian_local_pattern() {
                let value = h(a, b);
                for &(ga, ca) in &images[a] {
                    for &(gb, cb) in &images[b] {
                        // An off-diagonal local entry whose two images meet on the
                        // diagonal contributes twice there (once per triangle).
                        let twice = if a != b && ga == gb { 2.0 } else { 1.0 };
                        out[e] = twice * ca * cb * value;
                        e += 1;
                    }
                }
            }
        };
        match self {
            Block::InverseDynamics { model, images, .. } => {
                let yv = Vector4::new(y[0], y[1], y[2], y[3]);
                let hess = model.weighted_hessian(&id_point(&gather(images, w)), &yv);
                emit(&images[..], &|a, b| hess[(a, b)]);
            }
            Block::Pinned { model, images, .. } => {
                let yv = Vector4::new(y[0], y[1], y[2], y[3]);
                let hess = model.weighted_hessian(&gather(images, w), &yv);
                emit(&images[..], &|a, b| hess[(a, b)]);
            }
            Block::Foot { model, images } => {
                let (t, o, s) = foot_args(&gather(images, w));
                let hess: SMatrix<f64, 5, 5> =
                    model.weighted_hessian(t, o, s, &Vector2::new(y[0], y[1]));
                emit(&images[..], &|a, b| hess[(a, b)]);
            }
            Block::Linear { .. } => {}
        }
        e
    }
}

/// A family of constraint rows made of [`Block`]s, in order; every row an equality to zero.
pub(crate) struct PointFamily {
    pub(crate) name: &'static str,
    pub(crate) blocks: Vec<Block>,
}

impl ConstraintFamily for PointFamily {
    fn name(&self) -> &'static str {
        self.name
    }
    fn num_rows(&self) -> usize {
        self.blocks.iter().map(Block::rows).sum()
    }
    fn values(&self, w: &[f64], out: &mut [f64]) {
        let mut r = 0;
        for b in &self.blocks {
            let n = b.rows();
            b.values(w, &mut out[r..r + n]);
            r += n;
        }
    }
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        let mut r = row0;
        for b in &self.blocks {
            b.jacobian_structure(r, pattern);
            r += b.rows();
        }
    }
    fn jacobian_values(&self, w: &[f64], out: &mut [f64]) {
        let mut e = 0;
        for b in &self.blocks {
            e += b.jacobian_values(w, &mut out[e..]);
        }
    }
    fn hessian_structure(&self, pattern: &mut SparsityPattern) {
        for b in &self.blocks {
            b.hessian_structure(pattern);
        }
    }
    fn hessian_values(&self, w: &[f64], y: &[f64], out: &mut [f64]) {
        let (mut r, mut e) = (0, 0);
        for b in &self.blocks {
            let n = b.rows();
            e += b.hessian_values(w, &y[r..r + n], &mut out[e..]);
            r += n;
        }
    }
}

/// Images of the local variables `[q, v, a, u, λ]` of an inverse-dynamics block.
pub(crate) struct IdImages {
    /// q: global indices of x, y, θ1, θ2.
    pub(crate) q: [usize; 4],
    /// v: images of the four velocities.
    pub(crate) v: [Image; 4],
    /// a: images of the four accelerations (or velocity jumps).
    pub(crate) a: [Image; 4],
    /// u: global indices of the two controls, if they enter.
    pub(crate) u: Option<[usize; 2]>,
    /// λ: images of the two force components.
    pub(crate) lambda: [Image; 2],
}

impl IdImages {
    pub(crate) fn into_images(self) -> Box<[Image; POINT_VARS]> {
        let mut images: [Image; POINT_VARS] = std::array::from_fn(|_| Vec::new());
        for i in 0..4 {
            images[col::Q + i] = vec![(self.q[i], 1.0)];
        }
        for (i, v) in self.v.into_iter().enumerate() {
            images[col::V + i] = v;
        }
        for (i, a) in self.a.into_iter().enumerate() {
            images[col::A + i] = a;
        }
        if let Some(u) = self.u {
            images[col::U] = vec![(u[0], 1.0)];
            images[col::U + 1] = vec![(u[1], 1.0)];
        }
        for (i, l) in self.lambda.into_iter().enumerate() {
            images[col::LAMBDA + i] = l;
        }
        Box::new(images)
    }
}

/// Plain images `w[start + i]` of `N` consecutive variables.
pub(crate) fn plain<const N: usize>(start: usize) -> [Image; N] {
    std::array::from_fn(|i| vec![(start + i, 1.0)])
}
