//! Constraint rows built from small residual blocks evaluated at "points": each block is a
//! model residual with exact derivatives ([`LocalModel`]: the inverse dynamics or a
//! velocity jump, the pinned-foot dynamics, the foot's velocity) or a linear combination,
//! whose local variables are linear images of the decision vector (`local_i = Σ c · w[g]`).
//! The block's local Jacobian and Hessian map to global entries through those images, so
//! one piece of code serves every point of a transcription (Hermite–Simpson's knot,
//! collocation and end points, its velocity jumps and its pinned-foot contact forces).

use nalgebra::{SMatrix, Vector2, Vector4};

use crate::model::Control;
use crate::model::inverse_dynamics::{
    FootVelocity, InverseDynamics, PINNED_VARS, POINT_VARS, PinnedInverseDynamics, Point, col,
    foot_col,
};
use crate::nlp::SparsityPattern;
use crate::ocp::constraints::ConstraintFamily;
use crate::ocp::layout::lower;

/// The most local variables of any model.
const MAX_VARS: usize = POINT_VARS;
/// The most rows of any model.
const MAX_ROWS: usize = 4;

/// A dense local Jacobian (row-major, rows × vars used).
type LocalJacobian = [[f64; MAX_VARS]; MAX_ROWS];
/// A dense local Hessian (vars × vars used, symmetric).
type LocalHessian = [[f64; MAX_VARS]; MAX_VARS];

/// A residual of a few local variables with exact first and second derivatives.
pub(crate) trait LocalModel: Send + Sync {
    /// Number of rows (≤ 4).
    fn rows(&self) -> usize;
    /// Number of local variables (≤ 16).
    fn vars(&self) -> usize;
    /// The residual at `z` into `out` (`rows()` entries).
    fn residual(&self, z: &[f64], out: &mut [f64]);
    /// The Jacobian at `z`.
    fn jacobian(&self, z: &[f64], out: &mut LocalJacobian);
    /// The Hessian of `yᵀ r` at `z`.
    fn hessian(&self, z: &[f64], y: &[f64], out: &mut LocalHessian);
    /// The Jacobian entries that may be nonzero.
    fn jacobian_pattern(&self) -> Vec<(usize, usize)>;
    /// The lower-triangle Hessian entries that may be nonzero.
    fn hessian_pattern(&self) -> Vec<(usize, usize)>;
}

fn copy_into<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>, out: &mut [[f64; MAX_VARS]]) {
    for i in 0..R {
        for j in 0..C {
            out[i][j] = m[(i, j)];
        }
    }
}

fn id_point(v: &[f64]) -> Point {
    Point {
        q: Vector4::new(v[0], v[1], v[2], v[3]),
        v: Vector4::new(v[4], v[5], v[6], v[7]),
        a: Vector4::new(v[8], v[9], v[10], v[11]),
        u: Control::new(v[12], v[13]),
        lambda: Vector2::new(v[14], v[15]),
    }
}

fn array<const N: usize>(z: &[f64]) -> [f64; N] {
    std::array::from_fn(|i| z[i])
}

impl LocalModel for InverseDynamics {
    fn rows(&self) -> usize {
        4
    }
    fn vars(&self) -> usize {
        POINT_VARS
    }
    fn residual(&self, z: &[f64], out: &mut [f64]) {
        out.copy_from_slice(InverseDynamics::residual(self, &id_point(z)).as_slice());
    }
    fn jacobian(&self, z: &[f64], out: &mut LocalJacobian) {
        copy_into(&InverseDynamics::jacobian(self, &id_point(z)), out);
    }
    fn hessian(&self, z: &[f64], y: &[f64], out: &mut LocalHessian) {
        let y = Vector4::new(y[0], y[1], y[2], y[3]);
        copy_into(&self.weighted_hessian(&id_point(z), &y), out);
    }
    fn jacobian_pattern(&self) -> Vec<(usize, usize)> {
        InverseDynamics::jacobian_pattern(self)
    }
    fn hessian_pattern(&self) -> Vec<(usize, usize)> {
        InverseDynamics::hessian_pattern(self).to_vec()
    }
}

impl LocalModel for PinnedInverseDynamics {
    fn rows(&self) -> usize {
        4
    }
    fn vars(&self) -> usize {
        PINNED_VARS
    }
    fn residual(&self, z: &[f64], out: &mut [f64]) {
        out.copy_from_slice(PinnedInverseDynamics::residual(self, &array(z)).as_slice());
    }
    fn jacobian(&self, z: &[f64], out: &mut LocalJacobian) {
        copy_into(&PinnedInverseDynamics::jacobian(self, &array(z)), out);
    }
    fn hessian(&self, z: &[f64], y: &[f64], out: &mut LocalHessian) {
        let y = Vector4::new(y[0], y[1], y[2], y[3]);
        copy_into(&self.weighted_hessian(&array(z), &y), out);
    }
    fn jacobian_pattern(&self) -> Vec<(usize, usize)> {
        PinnedInverseDynamics::jacobian_pattern(self)
    }
    fn hessian_pattern(&self) -> Vec<(usize, usize)> {
        PinnedInverseDynamics::hessian_pattern(self)
    }
}

fn foot_args(v: &[f64]) -> (f64, [f64; 3]) {
    (
        v[foot_col::THETA1],
        [v[foot_col::VX], v[foot_col::VY], v[foot_col::VTHETA1]],
    )
}

impl LocalModel for FootVelocity {
    fn rows(&self) -> usize {
        2
    }
    fn vars(&self) -> usize {
        4
    }
    fn residual(&self, z: &[f64], out: &mut [f64]) {
        let (t, v) = foot_args(z);
        out.copy_from_slice(FootVelocity::residual(self, t, v).as_slice());
    }
    fn jacobian(&self, z: &[f64], out: &mut LocalJacobian) {
        let (t, v) = foot_args(z);
        copy_into(&FootVelocity::jacobian(self, t, v), out);
    }
    fn hessian(&self, z: &[f64], y: &[f64], out: &mut LocalHessian) {
        let (t, v) = foot_args(z);
        copy_into(&self.weighted_hessian(t, v, &Vector2::new(y[0], y[1])), out);
    }
    fn jacobian_pattern(&self) -> Vec<(usize, usize)> {
        (0..2).flat_map(|r| (0..4).map(move |c| (r, c))).collect()
    }
    fn hessian_pattern(&self) -> Vec<(usize, usize)> {
        FootVelocity::hessian_pattern(self).to_vec()
    }
}

/// The global image of one local variable: `Σ coefficient · w[index]` (empty: zero).
pub(crate) type Image = Vec<(usize, f64)>;

/// A residual block.
pub(crate) enum Block {
    /// A [`LocalModel`] over images of the decision vector.
    Model {
        model: Box<dyn LocalModel>,
        images: Vec<Image>,
        /// The model's Jacobian and Hessian patterns, computed once.
        jacobian_pattern: Vec<(usize, usize)>,
        hessian_pattern: Vec<(usize, usize)>,
    },
    /// Linear rows: `(local row, global column, coefficient)` entries (no constant).
    Linear {
        rows: usize,
        entries: Vec<(usize, usize, f64)>,
    },
}

impl Block {
    /// A block of `model` whose local variable `i` is `images[i]`.
    pub(crate) fn model(model: impl LocalModel + 'static, images: Vec<Image>) -> Self {
        debug_assert_eq!(images.len(), model.vars());
        Block::Model {
            jacobian_pattern: model.jacobian_pattern(),
            hessian_pattern: model.hessian_pattern(),
            model: Box::new(model),
            images,
        }
    }

    /// An inverse-dynamics block of `model` over the images `images`.
    pub(crate) fn inverse_dynamics(model: InverseDynamics, images: IdImages) -> Self {
        Self::model(model, images.into_images())
    }

    fn rows(&self) -> usize {
        match self {
            Block::Model { model, .. } => model.rows(),
            Block::Linear { rows, .. } => *rows,
        }
    }

    fn values(&self, w: &[f64], out: &mut [f64]) {
        match self {
            Block::Model { model, images, .. } => {
                model.residual(&gather(images, w), out);
            }
            Block::Linear { entries, .. } => {
                out.fill(0.0);
                for &(r, g, c) in entries {
                    out[r] += c * w[g];
                }
            }
        }
    }

    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern) {
        match self {
            Block::Model {
                images,
                jacobian_pattern,
                ..
            } => {
                for &(r, c) in jacobian_pattern {
                    for &(g, _) in &images[c] {
                        pattern.push(row0 + r, g);
                    }
                }
            }
            Block::Linear { entries, .. } => {
                for &(r, g, _) in entries {
                    pattern.push(row0 + r, g);
                }
            }
        }
    }

    /// Fills the Jacobian values in the order of the structure; returns how many.
    fn jacobian_values(&self, w: &[f64], out: &mut [f64]) -> usize {
        let mut e = 0;
        match self {
            Block::Model {
                model,
                images,
                jacobian_pattern,
                ..
            } => {
                let mut jac = [[0.0; MAX_VARS]; MAX_ROWS];
                model.jacobian(&gather(images, w), &mut jac);
                for &(r, c) in jacobian_pattern {
                    for &(_, coef) in &images[c] {
                        out[e] = coef * jac[r][c];
                        e += 1;
                    }
                }
            }
            Block::Linear { entries, .. } => {
                for &(_, _, coef) in entries {
                    out[e] = coef;
                    e += 1;
                }
            }
        }
        e
    }

    fn hessian_structure(&self, pattern: &mut SparsityPattern) {
        if let Block::Model {
            images,
            hessian_pattern,
            ..
        } = self
        {
            for &(a, b) in hessian_pattern {
                for &(ga, _) in &images[a] {
                    for &(gb, _) in &images[b] {
                        let (r, c) = lower(ga, gb);
                        pattern.push(r, c);
                    }
                }
            }
        }
    }

    /// Fills `Σ yᵢ ∇²rᵢ` in the order of the structure; returns how many values.
    fn hessian_values(&self, w: &[f64], y: &[f64], out: &mut [f64]) -> usize {
        let Block::Model {
            model,
            images,
            hessian_pattern,
            ..
        } = self
        else {
            return 0;
        };
        let mut hess = [[0.0; MAX_VARS]; MAX_VARS];
        model.hessian(&gather(images, w), y, &mut hess);
        let mut e = 0;
        for &(a, b) in hessian_pattern {
            for &(ga, ca) in &images[a] {
                for &(gb, cb) in &images[b] {
                    // An off-diagonal local entry whose two images meet on the diagonal
                    // contributes twice there (once per triangle).
                    let twice = if a != b && ga == gb { 2.0 } else { 1.0 };
                    out[e] = twice * ca * cb * hess[a][b];
                    e += 1;
                }
            }
        }
        e
    }
}

/// The local values `Σ c · w[g]` of every image (at most [`MAX_VARS`]).
fn gather(images: &[Image], w: &[f64]) -> [f64; MAX_VARS] {
    let mut z = [0.0; MAX_VARS];
    for (zi, image) in z.iter_mut().zip(images) {
        *zi = image.iter().map(|&(g, c)| c * w[g]).sum();
    }
    z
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
    /// The 16 images in the order of [`col`].
    pub(crate) fn into_images(self) -> Vec<Image> {
        let mut images: Vec<Image> = vec![Vec::new(); POINT_VARS];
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
        images
    }
}

/// Plain images `w[start + i]` of `N` consecutive variables.
pub(crate) fn plain<const N: usize>(start: usize) -> [Image; N] {
    std::array::from_fn(|i| vec![(start + i, 1.0)])
}
