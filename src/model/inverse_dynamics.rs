//! The equations of motion in residual (inverse-dynamics) form, with exact first and second
//! derivatives:
//!
//! ```text
//!     dynamics:  r = M(q) a + C(q, v) − B u − J_f(q)ᵀ λ          (4, N·m and N)
//!     impulse:   r = M(q) a − J_f(q)ᵀ λ
//! ```
//!
//! The dynamics form is zero exactly when `a = M⁻¹(B u + J_fᵀ λ − C)` is the acceleration
//! of §1; with `a` as a decision variable it lets a transcription use the continuous dynamics
//! `f = [v; a]` without `M⁻¹` (PROBLEM.md §9). The impulse form is a velocity jump
//! `M (v⁺ − v⁻) = J_fᵀ Λ` with `a = v⁺ − v⁻` and `λ = Λ` (an impact or a projection onto
//! the pinned foot's constraint).
//!
//! Derivatives are with respect to the 16 point variables `[q (4), v (4), a (4), u (2),
//! λ (2)]` ([`col`]). Shorthands as in [`crate::model::dynamics`].

use nalgebra::{SMatrix, Vector2, Vector4};

use crate::model::dynamics::{Coefficients, Trig, bias, contact_generalized_force, mass_matrix};
use crate::model::{Control, Force, InputMatrix};

/// Number of point variables `[q, v, a, u, λ]`.
pub const POINT_VARS: usize = 16;

/// Column offsets of the point variables.
pub mod col {
    /// q = [x, y, θ1, θ2].
    pub const Q: usize = 0;
    /// θ1.
    pub const THETA1: usize = 2;
    /// θ2.
    pub const THETA2: usize = 3;
    /// v = q̇.
    pub const V: usize = 4;
    /// θ̇1.
    pub const OMEGA1: usize = 6;
    /// θ̇2.
    pub const OMEGA2: usize = 7;
    /// a (accelerations, or a velocity jump in the impulse form).
    pub const A: usize = 8;
    /// u.
    pub const U: usize = 12;
    /// λ (a contact force, or an impulse in the impulse form).
    pub const LAMBDA: usize = 14;
}

/// Jacobian of the 4 residuals with respect to the 16 point variables.
pub type PointJacobian = SMatrix<f64, 4, POINT_VARS>;

/// Symmetric Hessian of `yᵀ r` (16 × 16, both triangles).
pub type PointHessian = SMatrix<f64, POINT_VARS, POINT_VARS>;

/// Which residual: with the bias and input terms, or the bare impulse balance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// `M a + C − B u − J_fᵀ λ`.
    Dynamics,
    /// `M a − J_fᵀ λ` (v and u do not enter).
    Impulse,
}

/// The arguments of one residual evaluation.
#[derive(Debug, Clone, Copy)]
pub struct Point {
    /// Coordinates `[x, y, θ1, θ2]`.
    pub q: Vector4<f64>,
    /// Velocities.
    pub v: Vector4<f64>,
    /// Accelerations (or velocity jump).
    pub a: Vector4<f64>,
    /// Controls, N·m.
    pub u: Control,
    /// Contact force (or impulse), N (or N·s).
    pub lambda: Force,
}

/// The residual with its model constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InverseDynamics {
    /// Model constants.
    pub coefficients: Coefficients,
    /// Input matrix B.
    pub input: InputMatrix,
    /// Dynamics or impulse form.
    pub form: Form,
}

impl InverseDynamics {
    /// The residual r (4).
    pub fn residual(&self, p: &Point) -> Vector4<f64> {
        let k = &self.coefficients;
        let t = Trig::new(p.q[2], p.q[3]);
        let mut r = mass_matrix(k, &t) * p.a - contact_generalized_force(k, &t, &p.lambda);
        if self.form == Form::Dynamics {
            r += bias(k, &t, p.v[2], p.v[3]) - self.input * p.u;
        }
        r
    }

    /// Positions `(row, col)` that [`jacobian`](Self::jacobian) may fill with nonzeros.
    pub fn jacobian_pattern(&self) -> Vec<(usize, usize)> {
        use col::*;
        // Columns of a (and, in the dynamics form, of the rates in C) per row: M has
        // M_xy = M_yx = 0.
        let a_cols: [&[usize]; 4] = [&[0, 2, 3], &[1, 2, 3], &[0, 1, 2, 3], &[0, 1, 2, 3]];
        let lambda_cols: [&[usize]; 4] = [&[0], &[1], &[0, 1], &[]];
        let mut pattern = Vec::with_capacity(48);
        for i in 0..4 {
            pattern.extend([(i, THETA1), (i, THETA2)]);
            if self.form == Form::Dynamics {
                let rates: &[usize] = match i {
                    0 | 1 => &[OMEGA1, OMEGA2],
                    2 => &[OMEGA2],
                    _ => &[OMEGA1],
                };
                pattern.extend(rates.iter().map(|&c| (i, c)));
            }
            pattern.extend(a_cols[i].iter().map(|&j| (i, A + j)));
            if self.form == Form::Dynamics {
                pattern.extend(
                    (0..2)
                        .filter(|&j| self.input[(i, j)] != 0.0)
                        .map(|j| (i, U + j)),
                );
            }
            pattern.extend(lambda_cols[i].iter().map(|&j| (i, LAMBDA + j)));
        }
        pattern
    }

    /// The Jacobian (4 × 16).
    pub fn jacobian(&self, p: &Point) -> PointJacobian {
        use col::*;
        let k = &self.coefficients;
        let t = Trig::new(p.q[2], p.q[3]);
        let a = &p.a;
        let (lx, ly) = (p.lambda[0], p.lambda[1]);
        let mut jac = PointJacobian::zeros();
        // ∂(M a)/∂θ and −∂(J_fᵀ λ)/∂θ
        let mut d_t1 = Vector4::new(
            k.ma * t.s1 * a[2],
            -k.ma * t.c1 * a[2],
            k.ma * t.s1 * a[0]
                - k.ma * t.c1 * a[1]
                - k.p * t.s12 * a[3]
                - k.a * (-t.s1 * lx + t.c1 * ly),
            -k.p * t.s12 * a[2],
        );
        let mut d_t2 = Vector4::new(
            k.mb * t.s2 * a[3],
            -k.mb * t.c2 * a[3],
            k.p * t.s12 * a[3],
            k.mb * t.s2 * a[0] - k.mb * t.c2 * a[1] + k.p * t.s12 * a[2],
        );
        let m = mass_matrix(k, &t);
        for i in 0..4 {
            for j in 0..4 {
                jac[(i, A + j)] = m[(i, j)];
            }
        }
        if self.form == Form::Dynamics {
            let (o1, o2) = (p.v[2], p.v[3]);
            d_t1 += Vector4::new(
                k.ma * t.c1 * o1 * o1,
                k.ma * t.s1 * o1 * o1,
                k.p * t.c12 * o2 * o2 - k.ma * k.g * t.c1,
                -k.p * t.c12 * o1 * o1,
            );
            d_t2 += Vector4::new(
                k.mb * t.c2 * o2 * o2,
                k.mb * t.s2 * o2 * o2,
                -k.p * t.c12 * o2 * o2,
                k.p * t.c12 * o1 * o1 - k.mb * k.g * t.c2,
            );
            let d_o1 = Vector4::new(
                2.0 * k.ma * t.s1 * o1,
                -2.0 * k.ma * t.c1 * o1,
                0.0,
                -2.0 * k.p * t.s12 * o1,
            );
            let d_o2 = Vector4::new(
                2.0 * k.mb * t.s2 * o2,
                -2.0 * k.mb * t.c2 * o2,
                2.0 * k.p * t.s12 * o2,
                0.0,
            );
            for i in 0..4 {
                jac[(i, OMEGA1)] = d_o1[i];
                jac[(i, OMEGA2)] = d_o2[i];
                for j in 0..2 {
                    jac[(i, U + j)] = -self.input[(i, j)];
                }
            }
        }
        for i in 0..4 {
            jac[(i, THETA1)] = d_t1[i];
            jac[(i, THETA2)] = d_t2[i];
        }
        jac[(0, LAMBDA)] = -1.0;
        jac[(1, LAMBDA + 1)] = -1.0;
        jac[(2, LAMBDA)] = -k.a * t.c1;
        jac[(2, LAMBDA + 1)] = -k.a * t.s1;
        jac
    }

    /// Lower-triangle positions `(row, col)` (row ≥ col) that
    /// [`weighted_hessian`](Self::weighted_hessian) may fill.
    pub fn hessian_pattern(&self) -> &'static [(usize, usize)] {
        use col::*;
        const T1: usize = THETA1;
        const T2: usize = THETA2;
        const COMMON: [(usize, usize); 13] = [
            (T2, T1),
            (T1, T1),
            (T2, T2),
            (A, T1),
            (A + 1, T1),
            (A + 2, T1),
            (A + 3, T1),
            (A, T2),
            (A + 1, T2),
            (A + 2, T2),
            (A + 3, T2),
            (LAMBDA, T1),
            (LAMBDA + 1, T1),
        ];
        const DYNAMICS: [(usize, usize); 19] = [
            (T2, T1),
            (T1, T1),
            (T2, T2),
            (A, T1),
            (A + 1, T1),
            (A + 2, T1),
            (A + 3, T1),
            (A, T2),
            (A + 1, T2),
            (A + 2, T2),
            (A + 3, T2),
            (LAMBDA, T1),
            (LAMBDA + 1, T1),
            (OMEGA1, T1),
            (OMEGA2, T1),
            (OMEGA1, T2),
            (OMEGA2, T2),
            (OMEGA1, OMEGA1),
            (OMEGA2, OMEGA2),
        ];
        match self.form {
            Form::Dynamics => &DYNAMICS,
            Form::Impulse => &COMMON,
        }
    }

    /// The Hessian of `yᵀ r` (16 × 16, symmetric).
    pub fn weighted_hessian(&self, p: &Point, y: &Vector4<f64>) -> PointHessian {
        use col::*;
        let k = &self.coefficients;
        let t = Trig::new(p.q[2], p.q[3]);
        let a = &p.a;
        let (lx, ly) = (p.lambda[0], p.lambda[1]);
        let (y0, y1, y2, y3) = (y[0], y[1], y[2], y[3]);
        let (ma, mb, pp, g, half) = (k.ma, k.mb, k.p, k.g, k.a);
        let (s1, c1, s2, c2, s12, c12) = (t.s1, t.c1, t.s2, t.c2, t.s12, t.c12);

        let mut h11 = y0 * ma * c1 * a[2]
            + y1 * ma * s1 * a[2]
            + y2 * (ma * c1 * a[0] + ma * s1 * a[1] - pp * c12 * a[3])
            - y3 * pp * c12 * a[2]
            + y2 * half * (c1 * lx + s1 * ly);
        let mut h22 = y0 * mb * c2 * a[3] + y1 * mb * s2 * a[3] - y2 * pp * c12 * a[3]
            + y3 * (mb * c2 * a[0] + mb * s2 * a[1] - pp * c12 * a[2]);
        let mut h12 = y2 * pp * c12 * a[3] + y3 * pp * c12 * a[2];
        let t1a = [
            y2 * ma * s1,
            -y2 * ma * c1,
            y0 * ma * s1 - y1 * ma * c1 - y3 * pp * s12,
            -y2 * pp * s12,
        ];
        let t2a = [
            y3 * mb * s2,
            -y3 * mb * c2,
            y3 * pp * s12,
            y0 * mb * s2 - y1 * mb * c2 + y2 * pp * s12,
        ];
        let mut hess = PointHessian::zeros();
        let mut set = |i: usize, j: usize, value: f64| {
            hess[(i, j)] = value;
            hess[(j, i)] = value;
        };
        if self.form == Form::Dynamics {
            let (o1, o2) = (p.v[2], p.v[3]);
            h11 += -y0 * ma * s1 * o1 * o1
                + y1 * ma * c1 * o1 * o1
                + y2 * (-pp * s12 * o2 * o2 + ma * g * s1)
                + y3 * pp * s12 * o1 * o1;
            h22 += -y0 * mb * s2 * o2 * o2 + y1 * mb * c2 * o2 * o2 - y2 * pp * s12 * o2 * o2
                + y3 * (pp * s12 * o1 * o1 + mb * g * s2);
            h12 += y2 * pp * s12 * o2 * o2 - y3 * pp * s12 * o1 * o1;
            set(
                THETA1,
                OMEGA1,
                2.0 * o1 * (y0 * ma * c1 + y1 * ma * s1 - y3 * pp * c12),
            );
            set(THETA1, OMEGA2, 2.0 * o2 * y2 * pp * c12);
            set(THETA2, OMEGA1, 2.0 * o1 * y3 * pp * c12);
            set(
                THETA2,
                OMEGA2,
                2.0 * o2 * (y0 * mb * c2 + y1 * mb * s2 - y2 * pp * c12),
            );
            set(
                OMEGA1,
                OMEGA1,
                2.0 * (y0 * ma * s1 - y1 * ma * c1 - y3 * pp * s12),
            );
            set(
                OMEGA2,
                OMEGA2,
                2.0 * (y0 * mb * s2 - y1 * mb * c2 + y2 * pp * s12),
            );
        }
        set(THETA1, THETA1, h11);
        set(THETA2, THETA2, h22);
        set(THETA1, THETA2, h12);
        for j in 0..4 {
            set(THETA1, A + j, t1a[j]);
            set(THETA2, A + j, t2a[j]);
        }
        set(THETA1, LAMBDA, y2 * half * s1);
        set(THETA1, LAMBDA + 1, -y2 * half * c1);
        hess
    }
}

/// The foot's velocity `J_f(θ1) v = [v_x + a c1 v_θ1, v_y + a s1 v_θ1]` (m/s, `a = ½ l1`),
/// with exact derivatives over the local variables of [`foot_col`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootVelocity {
    /// ½ l1, m.
    pub half_l1: f64,
}

/// Columns of a [`FootVelocity`] residual: `[θ1, v_x, v_y, v_θ1]`.
pub mod foot_col {
    /// θ1.
    pub const THETA1: usize = 0;
    /// v_x.
    pub const VX: usize = 1;
    /// v_y.
    pub const VY: usize = 2;
    /// v_θ1.
    pub const VTHETA1: usize = 3;
}

impl FootVelocity {
    /// The residual `J_f(θ1) v` for `v = [v_x, v_y, v_θ1]`.
    pub fn residual(&self, theta1: f64, v: [f64; 3]) -> Vector2<f64> {
        let (s1, c1) = theta1.sin_cos();
        let a = self.half_l1;
        Vector2::new(v[0] + a * c1 * v[2], v[1] + a * s1 * v[2])
    }

    /// The Jacobian (2 × 4) in the columns of [`foot_col`].
    pub fn jacobian(&self, theta1: f64, v: [f64; 3]) -> SMatrix<f64, 2, 4> {
        let (s1, c1) = theta1.sin_cos();
        let a = self.half_l1;
        SMatrix::<f64, 2, 4>::new(
            -a * s1 * v[2],
            1.0,
            0.0,
            a * c1,
            a * c1 * v[2],
            0.0,
            1.0,
            a * s1,
        )
    }

    /// The Hessian of `yᵀ r` (4 × 4, symmetric) in the columns of [`foot_col`].
    pub fn weighted_hessian(
        &self,
        theta1: f64,
        v: [f64; 3],
        y: &Vector2<f64>,
    ) -> SMatrix<f64, 4, 4> {
        use foot_col::*;
        let (s1, c1) = theta1.sin_cos();
        let a = self.half_l1;
        let mut h = SMatrix::<f64, 4, 4>::zeros();
        h[(THETA1, THETA1)] = y[0] * (-a * c1 * v[2]) + y[1] * (-a * s1 * v[2]);
        let t_v = -y[0] * a * s1 + y[1] * a * c1;
        h[(THETA1, VTHETA1)] = t_v;
        h[(VTHETA1, THETA1)] = t_v;
        h
    }

    /// Lower-triangle positions that [`weighted_hessian`](Self::weighted_hessian) may fill.
    pub fn hessian_pattern(&self) -> &'static [(usize, usize)] {
        use foot_col::*;
        &[(THETA1, THETA1), (VTHETA1, THETA1)]
    }
}

/// Number of variables of a pinned-foot point `[q (4), v (4), α (2), u (2), λ_c (2)]`.
pub const PINNED_VARS: usize = 14;

/// Column offsets of the pinned-foot point variables.
pub mod pinned_col {
    /// q.
    pub const Q: usize = 0;
    /// v.
    pub const V: usize = 4;
    /// α = [θ̈1, θ̈2], the angular accelerations.
    pub const ALPHA: usize = 8;
    /// u.
    pub const U: usize = 10;
    /// λ_c, the contact force of the pinned foot.
    pub const LAMBDA: usize = 12;
}

/// Jacobian of a pinned-foot residual (4 × 14).
pub type PinnedJacobian = SMatrix<f64, 4, PINNED_VARS>;
/// Hessian of `yᵀ r` of a pinned-foot residual (14 × 14).
pub type PinnedHessian = SMatrix<f64, PINNED_VARS, PINNED_VARS>;

/// The dynamics of a leg whose foot is pinned (PROBLEM.md §9), in residual form over the
/// angular accelerations α and the contact force λ_c:
///
/// ```text
///     r = M(q) a(q, q̇, α) + C(q, q̇) − B u − J_f(q)ᵀ λ_c,
///     a = [−½l1 (c1 α1 − s1 θ̇1²), −½l1 (s1 α1 + c1 θ̇1²), α1, α2]
/// ```
///
/// where `a` is the acceleration whose foot acceleration `J_f a + J̇_f q̇` is zero. Zero
/// exactly when `(a, λ_c)` solve `[M −J_fᵀ; J_f 0][q̈; λ_c] = [B u − C; −J̇_f q̇]`. Writing the
/// foot's acceleration into `a` (rather than as rows of its own) keeps the KKT block of
/// every point a small saddle of four unknowns and four rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinnedInverseDynamics {
    /// The inverse dynamics in [`Form::Dynamics`].
    pub dynamics: InverseDynamics,
}

impl PinnedInverseDynamics {
    fn split(&self, z: &[f64; PINNED_VARS]) -> (Point, [f64; 3]) {
        use pinned_col::*;
        let half = self.dynamics.coefficients.a;
        let (s1, c1) = z[Q + 2].sin_cos();
        let w = z[V + 2];
        let alpha1 = z[ALPHA];
        let a = Vector4::new(
            -half * (c1 * alpha1 - s1 * w * w),
            -half * (s1 * alpha1 + c1 * w * w),
            alpha1,
            z[ALPHA + 1],
        );
        (
            Point {
                q: Vector4::new(z[Q], z[Q + 1], z[Q + 2], z[Q + 3]),
                v: Vector4::new(z[V], z[V + 1], z[V + 2], z[V + 3]),
                a,
                u: Control::new(z[U], z[U + 1]),
                lambda: Force::new(z[LAMBDA], z[LAMBDA + 1]),
            },
            [s1, c1, w],
        )
    }

    /// `P = ∂(q, v, a, u, λ)/∂z` (16 × 14) at `z`.
    fn chain(&self, z: &[f64; PINNED_VARS], [s1, c1, w]: [f64; 3]) -> SMatrix<f64, 16, 14> {
        let half = self.dynamics.coefficients.a;
        let alpha1 = z[pinned_col::ALPHA];
        let mut p = SMatrix::<f64, 16, 14>::zeros();
        for i in 0..8 {
            p[(i, i)] = 1.0;
        }
        // a_x, a_y through θ1, θ̇1, α1
        p[(col::A, col::THETA1)] = half * (s1 * alpha1 + c1 * w * w);
        p[(col::A, col::OMEGA1)] = 2.0 * half * s1 * w;
        p[(col::A, pinned_col::ALPHA)] = -half * c1;
        p[(col::A + 1, col::THETA1)] = -half * (c1 * alpha1 - s1 * w * w);
        p[(col::A + 1, col::OMEGA1)] = -2.0 * half * c1 * w;
        p[(col::A + 1, pinned_col::ALPHA)] = -half * s1;
        p[(col::A + 2, pinned_col::ALPHA)] = 1.0;
        p[(col::A + 3, pinned_col::ALPHA + 1)] = 1.0;
        for i in 0..4 {
            p[(col::U + i, pinned_col::U + i)] = 1.0;
        }
        p
    }

    /// The residual (4).
    pub fn residual(&self, z: &[f64; PINNED_VARS]) -> Vector4<f64> {
        self.dynamics.residual(&self.split(z).0)
    }

    /// The Jacobian (4 × 14).
    pub fn jacobian(&self, z: &[f64; PINNED_VARS]) -> PinnedJacobian {
        let (point, trig) = self.split(z);
        self.dynamics.jacobian(&point) * self.chain(z, trig)
    }

    /// The Hessian of `yᵀ r` (14 × 14, symmetric): `Pᵀ H P + Σ_i (yᵀ ∂r/∂a_i) ∇²a_i`.
    pub fn weighted_hessian(&self, z: &[f64; PINNED_VARS], y: &Vector4<f64>) -> PinnedHessian {
        use pinned_col::ALPHA;
        let (point, trig @ [s1, c1, w]) = self.split(z);
        let p = self.chain(z, trig);
        let mut h = p.transpose() * self.dynamics.weighted_hessian(&point, y) * p;
        let g = self.dynamics.jacobian(&point).transpose() * y;
        let (gx, gy) = (g[col::A], g[col::A + 1]);
        let half = self.dynamics.coefficients.a;
        let alpha1 = z[ALPHA];
        let (t, o) = (col::THETA1, col::OMEGA1);
        // ∇²a_x and ∇²a_y over (θ1, θ̇1, α1)
        let tt = gx * half * (c1 * alpha1 - s1 * w * w) + gy * half * (s1 * alpha1 + c1 * w * w);
        let to = gx * 2.0 * half * c1 * w + gy * 2.0 * half * s1 * w;
        let ta = gx * half * s1 - gy * half * c1;
        let oo = gx * 2.0 * half * s1 - gy * 2.0 * half * c1;
        h[(t, t)] += tt;
        h[(t, o)] += to;
        h[(o, t)] += to;
        h[(t, ALPHA)] += ta;
        h[(ALPHA, t)] += ta;
        h[(o, o)] += oo;
        h
    }

    /// Positions `(row, col)` that [`jacobian`](Self::jacobian) may fill.
    pub fn jacobian_pattern(&self) -> Vec<(usize, usize)> {
        let structure = self.structural_chain();
        let mut out = Vec::new();
        let id = self.dynamics.jacobian_pattern();
        for r in 0..4 {
            for c in 0..PINNED_VARS {
                if id.iter().any(|&(i, j)| i == r && structure[(j, c)]) {
                    out.push((r, c));
                }
            }
        }
        out
    }

    /// Lower-triangle positions that [`weighted_hessian`](Self::weighted_hessian) may fill.
    pub fn hessian_pattern(&self) -> Vec<(usize, usize)> {
        let structure = self.structural_chain();
        let mut full = [[false; 16]; 16];
        for &(i, j) in self.dynamics.hessian_pattern() {
            full[i][j] = true;
            full[j][i] = true;
        }
        let mut out = Vec::new();
        for a in 0..PINNED_VARS {
            for b in 0..=a {
                let chained = (0..16)
                    .any(|i| structure[(i, a)] && (0..16).any(|j| full[i][j] && structure[(j, b)]));
                let curvature = {
                    let in_a =
                        |c: usize| c == col::THETA1 || c == col::OMEGA1 || c == pinned_col::ALPHA;
                    in_a(a)
                        && in_a(b)
                        && !(a == pinned_col::ALPHA && b == pinned_col::ALPHA)
                        && !(a == pinned_col::ALPHA && b == col::OMEGA1)
                };
                if chained || curvature {
                    out.push((a, b));
                }
            }
        }
        out
    }

    /// Which entries of the chain matrix P can be nonzero.
    fn structural_chain(&self) -> SMatrix<bool, 16, 14> {
        let mut s = SMatrix::<bool, 16, 14>::from_element(false);
        for i in 0..8 {
            s[(i, i)] = true;
        }
        for r in [col::A, col::A + 1] {
            s[(r, col::THETA1)] = true;
            s[(r, col::OMEGA1)] = true;
            s[(r, pinned_col::ALPHA)] = true;
        }
        s[(col::A + 2, pinned_col::ALPHA)] = true;
        s[(col::A + 3, pinned_col::ALPHA + 1)] = true;
        for i in 0..4 {
            s[(col::U + i, pinned_col::U + i)] = true;
        }
        s
    }
}
