//! The constraint families of the transcription, each a small piece that owns its rows of
//! the constraint vector, its entries of the Jacobian and its entries of the Hessian of the
//! Lagrangian (TOWR's way: adding a constraint means adding a file).

mod clearance;
mod contact;
mod controls;
mod dynamics;
mod friction;
mod goal;
pub(crate) mod hermite_simpson;
mod initial;
mod knee_range;
mod points;

pub(crate) use clearance::FootClearance;
pub(crate) use contact::Contact;
pub(crate) use controls::ZeroControls;
pub(crate) use dynamics::Dynamics;
pub(crate) use friction::FrictionCone;
pub(crate) use goal::GoalState;
pub(crate) use initial::InitialState;
pub(crate) use knee_range::KneeRange;

use crate::nlp::SparsityPattern;

/// One family of constraints `g_L ≤ g(w) ≤ g_U` over the decision vector `w`.
///
/// Row indices are local (0 … `num_rows`); the problem offsets them. Jacobian and Hessian
/// structures are pushed once, in the order in which the value methods then fill their
/// slices. Hessian entries are lower-triangle global positions of `Σ yᵢ ∇²gᵢ`.
pub(crate) trait ConstraintFamily: Send + Sync {
    /// Name used in residual reports.
    fn name(&self) -> &'static str;
    /// Number of rows.
    fn num_rows(&self) -> usize;
    /// Row bounds; the default is equality to zero.
    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(0.0);
        upper.fill(0.0);
    }
    /// Row values at `w`.
    fn values(&self, w: &[f64], out: &mut [f64]);
    /// Pushes the Jacobian entries, rows offset by `row0`.
    fn jacobian_structure(&self, row0: usize, pattern: &mut SparsityPattern);
    /// Fills the Jacobian values in the order of the structure.
    fn jacobian_values(&self, w: &[f64], out: &mut [f64]);
    /// Pushes the Hessian entries (none for linear constraints).
    fn hessian_structure(&self, _pattern: &mut SparsityPattern) {}
    /// Fills the Hessian values of `Σ yᵢ ∇²gᵢ` for this family's multipliers `y`.
    fn hessian_values(&self, _w: &[f64], _y: &[f64], _out: &mut [f64]) {}
}
