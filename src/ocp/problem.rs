//! The transcribed task as an NLP ([`crate::nlp::Nlp`]).
//!
//! Decision vector: [`Layout`]. Constraints, in this row order: the initial state, then per
//! family over all steps: dynamics, contact, zero controls (pure-dynamics task), the goal,
//! and the inequality families of the task's options (foot clearance, friction cone, knee
//! range). Unilateral contact is a bound `λ_y ≥ 0` on the contact force of every step into
//! stance, a torque limit a bound on every control, and the knee actuation's ankle torque is
//! fixed to zero on every step into flight. Structures are built once in
//! [`HopperNlp::new`]; evaluation allocates nothing proportional to N beyond what it fills.

use crate::model::step::{ImplicitEuler, jacobian_pattern};
use crate::model::{Control, Force, State};
use crate::nlp::{EvalError, Nlp, SparsityPattern, StageStructure};
use crate::ocp::constraints::hermite_simpson::{self, HermiteSimpson, var as hs_var};
use crate::ocp::constraints::{
    ConstraintFamily, Contact, Dynamics, FootClearance, FrictionCone, GoalState, InitialState,
    KneeRange, ZeroControls,
};
use crate::ocp::cost::TrackingCost;
use crate::ocp::layout::Layout;
use crate::ocp::{OcpError, Scheme, StepKind, Task, Trajectory};
use std::borrow::Cow;

/// The time step the NLP's objective is scaled to, s: PROBLEM.md §1's h. The objective is the
/// §4 cost times `h / REFERENCE_TIME_STEP` ([`HopperNlp::cost_scale`]).
///
/// The §4 cost is a plain sum over the knots, so the same motion on a grid F times finer
/// costs about F times as much, and the multipliers of its constraints grow with it (and
/// with the finer grid's sensitivities): on the vertical hop stretched 16× (1,200 knots) the
/// foot pin's multiplier at take-off reached 3e7 after the first step, the Hessian of the
/// Lagrangian was dominated by it, and the native solver needed 68 iterations (at 4,800
/// knots it did not converge in 500). Weighting every knot by its share of time keeps the
/// objective a time integral in units of the reference step, so that the cost no longer
/// inflates the multipliers as N grows, and leaves every task at h = 0.01 s exactly as it
/// was (scale 1). Solvers see this scaled objective; a caller that judges a solve by §4's
/// criteria scales the dual and complementarity tolerances by the same factor and divides
/// the dual residual by it (as `hopper`'s jobs do).
pub const REFERENCE_TIME_STEP: f64 = 0.01;

/// A family with its place in the constraint vector and in the value arrays.
struct Placed {
    family: Box<dyn ConstraintFamily>,
    row0: usize,
    jac0: usize,
    jac_len: usize,
    hess0: usize,
    hess_len: usize,
}

/// A task transcribed into a sparse NLP.
pub struct HopperNlp {
    task: Task,
    layout: Layout,
    cost: TrackingCost,
    families: Vec<Placed>,
    num_constraints: usize,
    jacobian: SparsityPattern,
    hessian: SparsityPattern,
    cost_hessian_len: usize,
    initial: Vec<f64>,
    /// Whether the Hermite–Simpson pinned-foot forces λ_c are transcribed.
    pinned_forces: bool,
    /// The objective's factor on the §4 cost, h / [`REFERENCE_TIME_STEP`].
    cost_scale: f64,
}

/// Global indices of λx of every pinned-foot force λ_c (three per stance step).
fn pinned_force_indices(task: &Task, layout: &Layout) -> Vec<usize> {
    (0..layout.steps())
        .filter(|&k| task.step_kind(k) == StepKind::Stance)
        .flat_map(|k| {
            (0..3).map(move |j| hermite_simpson::pinned_point(layout, k, j) + hs_var::PINNED_FORCE)
        })
        .collect()
}

/// The initial guess of the Hermite–Simpson extras from the states already in `w`: the
/// collocation state halfway between the knots, ṽ_{k+1} = v_{k+1}, zero accelerations and
/// corrections, and the weight (m1 + m2) g as the pinned foot's vertical force.
fn initial_extras(task: &Task, layout: &Layout, pinned_forces: bool, w: &mut [f64]) {
    let weight = task.params.total_mass() * task.params.g;
    for k in 0..layout.steps() {
        let (x0, x1, e) = (layout.x(k), layout.x(k + 1), layout.extra(k));
        for i in 0..8 {
            w[e + hs_var::Z + i] = 0.5 * (w[x0 + i] + w[x1 + i]);
        }
        for i in 0..4 {
            w[e + hs_var::V_TILDE + i] = w[x1 + 4 + i];
        }
        if pinned_forces && task.step_kind(k) == StepKind::Stance {
            for j in 0..3 {
                w[hermite_simpson::pinned_point(layout, k, j) + hs_var::PINNED_FORCE + 1] = weight;
            }
        }
    }
}

impl HopperNlp {
    /// Transcribes `task` (validated first). The initial point is the reference for the
    /// states, zero controls and zero contact forces.
    pub fn new(task: Task) -> Result<Self, OcpError> {
        task.validate()?;
        let pinned_forces = task.scheme == Scheme::HermiteSimpson
            && (task.options.unilateral || task.options.friction.is_some());
        let layout = match task.scheme {
            Scheme::ImplicitEuler => Layout::new(task.num_knots()),
            Scheme::HermiteSimpson => {
                Layout::with_extras(task.num_knots(), hermite_simpson::extras(pinned_forces))
            }
        };
        let mut families: Vec<Box<dyn ConstraintFamily>> = vec![Box::new(InitialState {
            layout,
            x_init: task.x_init,
        })];
        match task.scheme {
            Scheme::ImplicitEuler => {
                let scheme = ImplicitEuler::new(&task.params, task.actuation);
                families.push(Box::new(Dynamics {
                    layout,
                    scheme,
                    jacobian_pattern: jacobian_pattern(&scheme.input),
                }));
            }
            Scheme::HermiteSimpson => {
                let hs = HermiteSimpson {
                    layout,
                    params: &task.params,
                    actuation: task.actuation,
                    modes: &task.modes,
                };
                families.push(hs.accelerations());
                families.push(hs.collocation());
                families.push(hs.end_velocity());
                if pinned_forces {
                    families.push(hs.pinned_force());
                }
            }
        }
        families.push(Box::new(Contact::new(
            layout,
            task.params,
            &task.modes,
            task.scheme == Scheme::HermiteSimpson,
        )));
        if task.zero_controls {
            families.push(Box::new(ZeroControls { layout }));
        }
        if let Some(goal) = &task.goal {
            families.push(Box::new(GoalState {
                layout,
                goal: goal.clone(),
            }));
        }
        if task.options.foot_clearance {
            families.push(Box::new(FootClearance::new(
                layout,
                task.params.l1,
                &task.modes,
            )));
        }
        if let Some(mu) = task.options.friction {
            let pinned = if pinned_forces {
                pinned_force_indices(&task, &layout)
            } else {
                Vec::new()
            };
            families.push(Box::new(FrictionCone::new(layout, mu, &task.modes, pinned)));
        }
        if let Some(range) = task.options.knee_range {
            families.push(Box::new(KneeRange { layout, range }));
        }

        let cost = TrackingCost::new(layout);
        let mut jacobian = SparsityPattern::default();
        let mut hessian = SparsityPattern::default();
        cost.hessian_structure(&mut hessian);
        let cost_hessian_len = hessian.len();
        let mut placed = Vec::with_capacity(families.len());
        let mut row0 = 0;
        for family in families {
            let (jac0, hess0) = (jacobian.len(), hessian.len());
            family.jacobian_structure(row0, &mut jacobian);
            family.hessian_structure(&mut hessian);
            let rows = family.num_rows();
            placed.push(Placed {
                row0,
                jac0,
                jac_len: jacobian.len() - jac0,
                hess0,
                hess_len: hessian.len() - hess0,
                family,
            });
            row0 += rows;
        }

        let mut initial = vec![0.0; layout.num_variables()];
        layout.pack(&task.reference, &[], &[], &mut initial);
        if task.scheme == Scheme::HermiteSimpson {
            initial_extras(&task, &layout, pinned_forces, &mut initial);
        }
        Ok(Self {
            cost_scale: task.params.h / REFERENCE_TIME_STEP,
            pinned_forces,
            task,
            layout,
            cost,
            families: placed,
            num_constraints: row0,
            jacobian,
            hessian,
            cost_hessian_len,
            initial,
        })
    }

    /// The factor of the NLP's objective on the §4 cost: h / [`REFERENCE_TIME_STEP`] (1 for
    /// every built-in task). The NLP's multipliers are those of the §4 problem times this
    /// factor, and so is its dual residual ∇f + Jᵀy − z.
    pub fn cost_scale(&self) -> f64 {
        self.cost_scale
    }

    /// The task this problem was built from.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The decision-vector layout.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Replaces the initial point (for warm starts): states, controls and forces as rows.
    /// Under Hermite–Simpson the extras are derived from the states as for the reference.
    pub fn set_initial_trajectory(&mut self, x: &[State], u: &[Control], lambda: &[Force]) {
        self.layout.pack(x, u, lambda, &mut self.initial);
        if self.task.scheme == Scheme::HermiteSimpson {
            initial_extras(
                &self.task,
                &self.layout,
                self.pinned_forces,
                &mut self.initial,
            );
        }
    }

    /// Replaces the whole initial decision vector by `w` (one value per NLP variable, in
    /// the layout's order; what [`Nlp::initial_point`] gave before, to restore it). A
    /// vector of another length leaves the initial point as it is and returns `false`.
    pub fn set_initial_point(&mut self, w: &[f64]) -> bool {
        if w.len() != self.initial.len() {
            return false;
        }
        self.initial.copy_from_slice(w);
        true
    }

    /// Splits a decision vector into states (N), controls (N−1), contact forces (N−1) and,
    /// under Hermite–Simpson, collocation states and velocity corrections (N−1 each).
    pub fn unpack(&self, w: &[f64]) -> Trajectory {
        let l = &self.layout;
        let hs = self.task.scheme == Scheme::HermiteSimpson;
        let extras = if hs { l.steps() } else { 0 };
        Trajectory {
            x: (0..l.knots).map(|k| l.state(w, k)).collect(),
            u: (0..l.steps()).map(|k| l.control(w, k)).collect(),
            lambda: (0..l.steps()).map(|k| l.force(w, k)).collect(),
            x_mid: (0..extras)
                .map(|k| State::from_column_slice(&w[l.extra(k) + hs_var::Z..][..8]))
                .collect(),
            nu: (0..extras)
                .map(|k| Force::from_column_slice(&w[l.extra(k) + hs_var::NU..][..2]))
                .collect(),
        }
    }

    /// `(family name, first row, number of rows)` of every constraint family.
    pub fn constraint_blocks(&self) -> Vec<(&'static str, usize, usize)> {
        self.families
            .iter()
            .map(|p| (p.family.name(), p.row0, p.family.num_rows()))
            .collect()
    }

    fn check_finite(values: &[f64], what: &str) -> Result<(), EvalError> {
        if values.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(EvalError(format!("non-finite {what}")))
        }
    }
}

impl Nlp for HopperNlp {
    fn num_variables(&self) -> usize {
        self.layout.num_variables()
    }

    fn num_constraints(&self) -> usize {
        self.num_constraints
    }

    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(f64::NEG_INFINITY);
        upper.fill(f64::INFINITY);
        let (task, l) = (&self.task, &self.layout);
        let fix = |lower: &mut [f64], upper: &mut [f64], j: usize| {
            lower[j] = 0.0;
            upper[j] = 0.0;
        };
        for k in 0..l.steps() {
            let kind = task.step_kind(k);
            if let Some(limit) = task.options.torque_limit {
                for (i, t) in limit.into_iter().enumerate() {
                    lower[l.u(k) + i] = -t;
                    upper[l.u(k) + i] = t;
                }
            }
            if let (true, Some(i)) = (task.flown(k), task.actuation.ground_only_control()) {
                fix(lower, upper, l.u(k) + i);
            }
            if task.scheme == Scheme::HermiteSimpson && kind != StepKind::Stance {
                // No velocity correction, and no pinned foot, outside a stance step.
                fix(lower, upper, l.extra(k) + hs_var::NU);
                fix(lower, upper, l.extra(k) + hs_var::NU + 1);
                if self.pinned_forces {
                    let first = hermite_simpson::pinned_point(l, k, 0);
                    for j in first..first + 3 * hs_var::PINNED_POINT {
                        fix(lower, upper, j);
                    }
                }
            }
            // With a friction cone, λy ≥ 0 is implied by its two rows (their sum is
            // 2μ λy ≥ 0); bounding λy as well would make three constraints active on two
            // variables wherever the force vanishes (at take-off), and the multipliers
            // non-unique.
            let unilateral = task.options.unilateral && task.options.friction.is_none();
            if unilateral && kind.into_stance() {
                lower[l.lambda(k) + 1] = 0.0;
                if self.pinned_forces && kind == StepKind::Stance {
                    for j in 0..3 {
                        lower[hermite_simpson::pinned_point(l, k, j) + hs_var::PINNED_FORCE + 1] =
                            0.0;
                    }
                }
            }
        }
    }

    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        for p in &self.families {
            let rows = p.row0..p.row0 + p.family.num_rows();
            p.family.bounds(&mut lower[rows.clone()], &mut upper[rows]);
        }
    }

    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.initial);
    }

    fn objective(&self, x: &[f64]) -> Result<f64, EvalError> {
        let f = self.cost_scale * self.cost.value(&self.task, x);
        if f.is_finite() {
            Ok(f)
        } else {
            Err(EvalError("non-finite objective".into()))
        }
    }

    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        self.cost.gradient(&self.task, x, grad);
        if self.cost_scale != 1.0 {
            grad.iter_mut().for_each(|g| *g *= self.cost_scale);
        }
        Self::check_finite(grad, "objective gradient")
    }

    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        for p in &self.families {
            p.family
                .values(x, &mut g[p.row0..p.row0 + p.family.num_rows()]);
        }
        Self::check_finite(g, "constraint value")
    }

    fn jacobian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Borrowed(&self.jacobian)
    }

    fn jacobian_values(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        for p in &self.families {
            p.family
                .jacobian_values(x, &mut values[p.jac0..p.jac0 + p.jac_len]);
        }
        Self::check_finite(values, "constraint Jacobian entry")
    }

    fn hessian_structure(&self) -> Cow<'_, SparsityPattern> {
        Cow::Borrowed(&self.hessian)
    }

    fn hessian_values(
        &self,
        x: &[f64],
        objective_factor: f64,
        y: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        self.cost.hessian_values(
            &self.task,
            objective_factor * self.cost_scale,
            &mut values[..self.cost_hessian_len],
        );
        for p in &self.families {
            let rows = p.row0..p.row0 + p.family.num_rows();
            p.family
                .hessian_values(x, &y[rows], &mut values[p.hess0..p.hess0 + p.hess_len]);
        }
        Self::check_finite(values, "Hessian entry")
    }

    fn stage_structure(&self) -> Option<StageStructure> {
        Some(crate::ocp::stages::stage_structure(
            &self.layout,
            self.num_constraints,
            &self.jacobian,
        ))
    }
}
