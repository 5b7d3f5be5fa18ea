//! The transcribed task as an NLP ([`crate::solver::Nlp`]).
//!
//! Decision vector: [`Layout`]. Constraints, in this row order: the initial state, then per
//! family over all steps: dynamics, contact, zero controls (pure-dynamics task), the goal,
//! and the inequality families of the task's options (foot clearance, friction cone, knee
//! range). Unilateral contact is a bound `λ_y ≥ 0` on the contact force of every step into
//! stance, a torque limit a bound on every control, and the knee actuation's ankle torque is
//! fixed to zero on every step into flight. Structures are built once in
//! [`HopperNlp::new`]; evaluation allocates nothing proportional to N beyond what it fills.

use crate::model::step::{ImplicitEuler, jacobian_pattern};
use crate::model::{Control, Force, Mode, State};
use crate::ocp::constraints::{
    ConstraintFamily, Contact, Dynamics, FootClearance, FrictionCone, GoalState, InitialState,
    KneeRange, ZeroControls,
};
use crate::ocp::cost::TrackingCost;
use crate::ocp::layout::Layout;
use crate::ocp::{OcpError, Task};
use crate::solver::{EvalError, Nlp, SparsityPattern};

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
}

impl HopperNlp {
    /// Transcribes `task` (validated first). The initial point is the reference for the
    /// states, zero controls and zero contact forces.
    pub fn new(task: Task) -> Result<Self, OcpError> {
        task.validate()?;
        let layout = Layout::new(task.num_knots());
        let scheme = ImplicitEuler::new(&task.params, task.actuation);
        let mut families: Vec<Box<dyn ConstraintFamily>> = vec![
            Box::new(InitialState {
                layout,
                x_init: task.x_init,
            }),
            Box::new(Dynamics {
                layout,
                scheme,
                jacobian_pattern: jacobian_pattern(&scheme.input),
            }),
            Box::new(Contact {
                layout,
                params: task.params,
                modes: task.modes.clone(),
            }),
        ];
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
            families.push(Box::new(FrictionCone::new(layout, mu, &task.modes)));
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
        Ok(Self {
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

    /// The task this problem was built from.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The decision-vector layout.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Replaces the initial point (for warm starts): states, controls and forces as rows.
    pub fn set_initial_trajectory(&mut self, x: &[State], u: &[Control], lambda: &[Force]) {
        self.layout.pack(x, u, lambda, &mut self.initial);
    }

    /// Splits a decision vector into states (N), controls (N−1) and contact forces (N−1).
    pub fn unpack(&self, w: &[f64]) -> (Vec<State>, Vec<Control>, Vec<Force>) {
        let l = &self.layout;
        (
            (0..l.knots).map(|k| l.state(w, k)).collect(),
            (0..l.steps()).map(|k| l.control(w, k)).collect(),
            (0..l.steps()).map(|k| l.force(w, k)).collect(),
        )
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
        for k in 0..l.steps() {
            let arrival = task.modes[k + 1];
            if task.options.unilateral && arrival == Mode::Stance {
                lower[l.lambda(k) + 1] = 0.0;
            }
            if let Some(limit) = task.options.torque_limit {
                for (i, t) in limit.into_iter().enumerate() {
                    lower[l.u(k) + i] = -t;
                    upper[l.u(k) + i] = t;
                }
            }
            if let (Mode::Flight, Some(i)) = (arrival, task.actuation.ground_only_control()) {
                lower[l.u(k) + i] = 0.0;
                upper[l.u(k) + i] = 0.0;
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
        let f = self.cost.value(&self.task, x);
        if f.is_finite() {
            Ok(f)
        } else {
            Err(EvalError("non-finite objective".into()))
        }
    }

    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        self.cost.gradient(&self.task, x, grad);
        Self::check_finite(grad, "objective gradient")
    }

    fn constraints(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        for p in &self.families {
            p.family
                .values(x, &mut g[p.row0..p.row0 + p.family.num_rows()]);
        }
        Self::check_finite(g, "constraint value")
    }

    fn jacobian_structure(&self) -> SparsityPattern {
        self.jacobian.clone()
    }

    fn jacobian_values(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        for p in &self.families {
            p.family
                .jacobian_values(x, &mut values[p.jac0..p.jac0 + p.jac_len]);
        }
        Self::check_finite(values, "constraint Jacobian entry")
    }

    fn hessian_structure(&self) -> SparsityPattern {
        self.hessian.clone()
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
            objective_factor,
            &mut values[..self.cost_hessian_len],
        );
        for p in &self.families {
            let rows = p.row0..p.row0 + p.family.num_rows();
            p.family
                .hessian_values(x, &y[rows], &mut values[p.hess0..p.hess0 + p.hess_len]);
        }
        Self::check_finite(values, "Hessian entry")
    }
}
