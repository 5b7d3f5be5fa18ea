//! The library's end-to-end jobs, above the layers they combine: simulate a task, replay a
//! solution file's controls, and (with [`crate::solver`]) solve a task into a solution file.
//! The CLI only parses arguments, calls these and prints.

use serde::{Deserialize, Serialize};

use crate::io::{SolutionFile, SolverRecord, Trajectory, solution_file, task_of};
use crate::model::{Control, quantities};
use crate::ocp::cost::trajectory_cost;
use crate::ocp::{Task, residuals};
use crate::sim::{Rollout, SimError, SimOptions, simulate};

/// Why a job failed.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// Simulation failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A file could not be read or is invalid.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
    /// The task is invalid.
    #[error(transparent)]
    Ocp(#[from] crate::ocp::OcpError),
}

/// A simulation and the facts a user wants to see about it.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The rollout.
    pub rollout: Rollout,
    /// The §7 file of the rollout (solver name `simulator`, status `simulated`).
    pub file: SolutionFile,
    /// Total energy at the first knot, J.
    pub energy_start: f64,
    /// Total energy at the last knot, J.
    pub energy_end: f64,
    /// Largest |λ| component over the steps, N.
    pub max_force: f64,
}

/// Rolls `task` out from its x_init with `controls` (N−1 rows) and records it in a §7 file
/// whose reference is the task's reference.
pub fn simulate_task(task: &Task, controls: &[Control]) -> Result<Simulation, PipelineError> {
    task.validate()?;
    // The simulator integrates implicit Euler, whatever the task's transcription: the
    // rollout is recorded as such.
    let task = &Task {
        scheme: crate::ocp::Scheme::ImplicitEuler,
        ..task.clone()
    };
    let rollout = simulate(
        &task.params,
        task.actuation,
        &task.x_init,
        &task.modes,
        controls,
        &SimOptions::default(),
    )?;
    let traj = Trajectory {
        x: rollout.x.clone(),
        u: rollout.u.clone(),
        lambda: rollout.lambda.clone(),
        x_mid: Vec::new(),
        nu: Vec::new(),
    };
    let res = residuals::evaluate(task, &traj);
    // The simulator satisfies dynamics, contact and the initial state; a goal is not its
    // business, so its violation is not reported as a constraint violation.
    let violation = res.dynamics.max(res.contact).max(res.initial);
    let record = SolverRecord {
        name: "simulator".into(),
        status: crate::io::RecordStatus::Simulated,
        iterations: Some(rollout.newton_iterations),
        solve_seconds: None,
        cost: Some(trajectory_cost(task, &traj.x, &traj.u)),
        max_constraint_violation: Some(violation),
        dual_infeasibility: None,
    };
    let file = solution_file(task, &traj, record);
    let p = &task.params;
    let energy_start = quantities::total_energy(p, &rollout.x[0]);
    let energy_end = rollout
        .x
        .last()
        .map_or(energy_start, |x| quantities::total_energy(p, x));
    let max_force = rollout.lambda.iter().map(|l| l.amax()).fold(0.0, f64::max);
    Ok(Simulation {
        rollout,
        file,
        energy_start,
        energy_end,
        max_force,
    })
}

/// Replays the controls and modes of a solution file through the simulator from its
/// x_init, with its parameters.
pub fn replay(file: &SolutionFile) -> Result<Simulation, PipelineError> {
    let task = task_of(file)?;
    let controls: Vec<Control> = file.u.iter().map(|u| Control::from(*u)).collect();
    simulate_task(&task, &controls)
}

/// The constraint tolerance `hopper` solves to by default. PROBLEM.md §4 asks for 1e-8; this
/// is stricter so that the simulator's replay of a solution's controls reproduces its states
/// to 1e-6 even on the flips, whose flight amplifies residuals about 10⁵-fold. It costs at
/// most one more Newton step.
pub const DEFAULT_CONSTR_VIOL_TOL: f64 = 1e-11;

/// `hopper`'s κ_n of the objective-scaled curvature test
/// ([`IpmOptions::neg_curv_test_relative`](crate::solver::ipm::IpmOptions::neg_curv_test_relative)),
/// which runs on the problems without inequalities (the paper's tasks): α_n = the cost's
/// weakest curvature (R = 1 on the controls, times the cost scale h/0.01). From the
/// reference guesses the five paper tasks take 7 / 7 / 8 / 11 / 13 iterations with it
/// against 7 / 7 / 8 / 18 / 43, to the same minima; from 500 perturbed starts each (σ 0.1,
/// seeds 1–5) the back flip converges from 499 instead of 494, in a mean of 65 iterations
/// instead of 104, the others from as many as before (README, Performance).
pub const DEFAULT_NEG_CURV_TEST_RELATIVE: f64 = 1.0;

/// The native solver's options as `hopper solve` uses them by default: IPOPT's defaults with
/// [`DEFAULT_CONSTR_VIOL_TOL`], IPOPT's adaptive barrier update
/// ([`MuStrategy::Adaptive`](crate::solver::ipm::MuStrategy::Adaptive)) and the curvature
/// test of [`DEFAULT_NEG_CURV_TEST_RELATIVE`] on problems without inequalities. The paper's tasks
/// have no bounds, so the barrier strategy does not change them; the Hermite–Simpson
/// physical tasks take 78 / 23 / 25 / 111 iterations with it (and [`LinearSolver::Auto`]'s
/// LU solves) against the monotone rule's 426 / 414 / 49 / 559 (with `SparseLdl`), and
/// IPOPT's 854 / 26 / 77 / 345 with its own default (README, Performance).
pub fn default_native_options() -> crate::solver::ipm::IpmOptions {
    crate::solver::ipm::IpmOptions {
        constr_viol_tol: DEFAULT_CONSTR_VIOL_TOL,
        mu_strategy: crate::solver::ipm::MuStrategy::Adaptive,
        neg_curv_test_relative: DEFAULT_NEG_CURV_TEST_RELATIVE,
        ..Default::default()
    }
}

/// IPOPT's options as `hopper solve --solver ipopt` uses them by default (silent), with
/// [`DEFAULT_CONSTR_VIOL_TOL`] and, as the native solver's, the adaptive barrier update
/// (`mu_strategy adaptive`): on the physical tasks it takes 118 / 23 / 25 / 126 iterations
/// against its monotone rule's 854 / 26 / 77 / 345, to the native solver's optima.
#[cfg(feature = "ipopt")]
pub fn default_ipopt_options() -> crate::solver::ipopt::IpoptOptions {
    crate::solver::ipopt::IpoptOptions {
        constr_viol_tol: DEFAULT_CONSTR_VIOL_TOL,
        mu_strategy: crate::solver::ipopt::MuStrategy::Adaptive,
        ..Default::default()
    }
}

/// The KKT linear solver of the native interior-point method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LinearSolver {
    /// By the problem (the default): [`LuSolve`](Self::LuSolve) under Hermite–Simpson,
    /// whose nearly dependent foot-pin rows stall the regularized factorizations'
    /// refinement, and under implicit Euler where the problem has inequalities (variable
    /// bounds or inequality rows: the physical options of PROBLEM.md §6), whose first
    /// directions the regularized factorizations already miss (knee actuation with friction:
    /// ‖Δx‖∞ 121 where the Newton step has 241); [`BalancedLdl`](Self::BalancedLdl) for
    /// the implicit-Euler problems without inequalities (the paper's tasks), where it is
    /// accurate enough at a third of the LU's cost per iteration and with linear memory (the
    /// paper tasks converge from ≥ 99% of perturbed starts with it, from 96.5–98.5% with
    /// `SparseLdl`; README, Performance).
    #[default]
    Auto,
    /// [`SparseLdl`](crate::solver::ipm::kkt::SparseLdl): sparse LDLᵀ in a fixed AMD order,
    /// no pivoting (the fastest per iteration; the implicit-Euler default before
    /// `BalancedLdl`).
    SparseLdl,
    /// [`PivotingFallback`](crate::solver::ipm::kkt::PivotingFallback): `SparseLdl`, and the
    /// stage-wise Bunch–Kaufman pivoting of `BlockLdl` on the matrices where it breaks down.
    PivotingFallback,
    /// [`BlockLdl`](crate::solver::ipm::kkt::BlockLdl) on every matrix (through
    /// [`AutoKkt`](crate::solver::ipm::kkt::AutoKkt): `SparseLdl` where the problem has no
    /// stage structure).
    BlockLdl,
    /// [`LuSolve`](crate::solver::ipm::kkt::LuSolve): `PivotingFallback`'s inertia, and
    /// the directions of a sparse LU with partial pivoting of the unregularized matrix
    /// (accurate where the static regularization's refinement stalls, as on the
    /// Hermite–Simpson tasks; several times the time per iteration).
    LuSolve,
    /// [`BalancedLdl`](crate::solver::ipm::kkt::BalancedLdl): `SparseLdl`, and the
    /// directions of the matrices with a Hessian perturbation δ_w from a second `SparseLdl`
    /// under Ruiz's equilibration (accurate where δ_w unbalances the one-pass scaling).
    BalancedLdl,
}

impl LinearSolver {
    /// The name `--linear-solver` takes (`auto` for [`Auto`](Self::Auto)).
    pub fn name(self) -> &'static str {
        match self {
            LinearSolver::Auto => "auto",
            LinearSolver::SparseLdl => "sparse-ldl",
            LinearSolver::PivotingFallback => "pivoting-fallback",
            LinearSolver::BlockLdl => "block-ldl",
            LinearSolver::LuSolve => "lu-solve",
            LinearSolver::BalancedLdl => "balanced-ldl",
        }
    }
}

/// Which NLP solver runs, with its options.
#[derive(Debug, Clone)]
pub enum Backend {
    /// The native interior-point method (`native-ipm`) with its KKT linear solver.
    Native(crate::solver::ipm::IpmOptions, LinearSolver),
    /// The system IPOPT library (`ipopt`, cargo feature `ipopt`).
    #[cfg(feature = "ipopt")]
    Ipopt(crate::solver::ipopt::IpoptOptions),
}

impl Backend {
    /// The native interior-point method with `options` and the default linear solver.
    pub fn native(options: crate::solver::ipm::IpmOptions) -> Self {
        Backend::Native(options, LinearSolver::default())
    }

    /// The name written in solution files (`solver.name`).
    pub fn name(&self) -> &'static str {
        match self {
            Backend::Native(..) => "native-ipm",
            #[cfg(feature = "ipopt")]
            Backend::Ipopt(_) => "ipopt",
        }
    }
}

/// Why a solve could not be carried out at all (numerical outcomes are statuses instead).
#[derive(Debug, thiserror::Error)]
pub enum SolveError {
    /// The task is invalid.
    #[error(transparent)]
    Task(#[from] crate::ocp::OcpError),
    /// The initial guess does not fit the task.
    #[error("invalid initial guess: {0}")]
    Guess(String),
    /// The native solver rejected its options or the problem structure.
    #[error(transparent)]
    Native(#[from] crate::solver::ipm::IpmError),
    /// IPOPT rejected its options or the problem.
    #[cfg(feature = "ipopt")]
    #[error(transparent)]
    Ipopt(#[from] crate::solver::ipopt::IpoptError),
}

/// The figures of merit of one solve, as the jobs tabulate them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolveSummary {
    /// How the solve ended.
    pub status: crate::solver::SolveStatus,
    /// Solver iterations.
    pub iterations: usize,
    /// Cost of PROBLEM.md §4 at the final iterate.
    pub cost: f64,
    /// Largest residual of the §2/§4 conditions at the final iterate.
    pub max_constraint_violation: f64,
    /// ‖∇f + Jᵀy − z‖∞ at the final iterate.
    pub dual_infeasibility: f64,
    /// Wall time of the solve, s.
    pub solve_seconds: f64,
}

impl SolveSummary {
    /// Whether the solve converged.
    pub fn converged(&self) -> bool {
        self.status == crate::solver::SolveStatus::Converged
    }
}

/// A solved task.
#[derive(Debug, Clone)]
pub struct SolveOutcome {
    /// The solver's result on the NLP.
    pub result: crate::solver::SolveResult,
    /// The §7 file (status and residuals of the final iterate, whatever the status).
    pub file: SolutionFile,
    /// The residuals of the trajectory in the form of PROBLEM.md §2/§4.
    pub residuals: residuals::Residuals,
    /// Wall time from the built task to the final iterate (NLP construction, structure
    /// analysis and every iteration; no printing, no files), s.
    pub solve_seconds: f64,
}

impl SolveOutcome {
    /// The solve's figures of merit.
    pub fn summary(&self) -> SolveSummary {
        SolveSummary {
            status: self.result.status,
            iterations: self.result.iterations,
            cost: self.file.solver.cost.unwrap_or(f64::NAN),
            max_constraint_violation: self.residuals.max(),
            dual_infeasibility: self.result.dual_infeasibility,
            solve_seconds: self.solve_seconds,
        }
    }
}

/// An initial guess of the primal trajectory (N states, N−1 controls and forces); the
/// transcription derives its other variables (Hermite–Simpson's extras) from it.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialGuess {
    /// States x_0 … x_{N−1}.
    pub x: Vec<crate::model::State>,
    /// Controls u_0 … u_{N−2}.
    pub u: Vec<Control>,
    /// Contact forces λ_0 … λ_{N−2}.
    pub lambda: Vec<crate::model::Force>,
}

impl InitialGuess {
    /// The guess of PROBLEM.md §4: the reference for x, u = λ = 0.
    pub fn reference(task: &Task) -> Self {
        let steps = task.num_steps();
        Self {
            x: task.reference.clone(),
            u: vec![Control::zeros(); steps],
            lambda: vec![crate::model::Force::zeros(); steps],
        }
    }

    /// The states, controls and forces of a solution file (to start from a solved
    /// neighbour); `None` if its sizes are not those of `task`.
    pub fn from_file(file: &SolutionFile, task: &Task) -> Option<Self> {
        let traj = crate::io::trajectory_of(file);
        let guess = Self {
            x: traj.x,
            u: traj.u,
            lambda: traj.lambda,
        };
        guess.check(task).ok().map(|()| guess)
    }

    /// Checks that the guess has the task's N states and N − 1 controls and forces.
    fn check(&self, task: &Task) -> Result<(), SolveError> {
        let (n, steps) = (task.num_knots(), task.num_steps());
        if self.x.len() != n || self.u.len() != steps || self.lambda.len() != steps {
            return Err(SolveError::Guess(format!(
                "the initial guess has {} states, {} controls and {} forces; the task needs {n}, {steps} and {steps}",
                self.x.len(),
                self.u.len(),
                self.lambda.len()
            )));
        }
        Ok(())
    }
}

/// Transcribes `task` and solves it with `backend`; `log` receives the native solver's
/// iteration records (IPOPT prints its own log when its `print_level` asks for it).
pub fn solve_task(
    task: &Task,
    backend: &Backend,
    log: Option<&mut dyn FnMut(&crate::solver::ipm::IterationRecord)>,
) -> Result<SolveOutcome, SolveError> {
    solve_task_from(task, backend, None, log)
}

/// [`solve_task`] from the initial guess `guess` instead of the reference (`None`: the
/// reference).
///
/// # Errors
/// As [`solve_task`], and [`SolveError::Guess`] if the guess's sizes are not the task's.
pub fn solve_task_from(
    task: &Task,
    backend: &Backend,
    guess: Option<&InitialGuess>,
    log: Option<&mut dyn FnMut(&crate::solver::ipm::IterationRecord)>,
) -> Result<SolveOutcome, SolveError> {
    let start = std::time::Instant::now();
    TaskSolver::new(task, backend)?.solve_since(start, guess, log)
}

/// The native solver of a [`TaskSolver`], by KKT linear solver (boxed: the solvers differ
/// in size by kilobytes).
#[derive(Debug)]
enum NativeSolver {
    SparseLdl(Box<crate::solver::ipm::IpmSolver<crate::solver::ipm::kkt::SparseLdl>>),
    BalancedLdl(Box<crate::solver::ipm::IpmSolver<crate::solver::ipm::kkt::BalancedLdl>>),
    LuSolve(Box<crate::solver::ipm::IpmSolver<crate::solver::ipm::kkt::LuSolve>>),
    PivotingFallback(Box<crate::solver::ipm::IpmSolver<crate::solver::ipm::kkt::PivotingFallback>>),
    BlockLdl(Box<crate::solver::ipm::IpmSolver<crate::solver::ipm::kkt::AutoKkt>>),
}

impl NativeSolver {
    /// The solver of `linear` for `nlp` (`lu`: the problem is one that `Auto` gives the LU's
    /// directions, see [`LinearSolver::Auto`]), its structure analysed.
    fn new(
        nlp: &crate::ocp::HopperNlp,
        options: crate::solver::ipm::IpmOptions,
        linear: LinearSolver,
        lu: bool,
    ) -> Result<Self, SolveError> {
        use crate::solver::ipm::IpmSolver;
        Ok(match (linear, lu) {
            (LinearSolver::SparseLdl, _) => {
                Self::SparseLdl(Box::new(IpmSolver::new(nlp, options)?))
            }
            (LinearSolver::BalancedLdl, _) | (LinearSolver::Auto, false) => {
                Self::BalancedLdl(Box::new(IpmSolver::new(nlp, options)?))
            }
            (LinearSolver::LuSolve, _) | (LinearSolver::Auto, true) => {
                Self::LuSolve(Box::new(IpmSolver::new(nlp, options)?))
            }
            (LinearSolver::PivotingFallback, _) => {
                Self::PivotingFallback(Box::new(IpmSolver::new(nlp, options)?))
            }
            (LinearSolver::BlockLdl, _) => Self::BlockLdl(Box::new(IpmSolver::new(nlp, options)?)),
        })
    }

    /// One solve of `nlp` from its initial point.
    fn solve(
        &mut self,
        nlp: &crate::ocp::HopperNlp,
        log: Option<&mut dyn FnMut(&crate::solver::ipm::IterationRecord)>,
    ) -> Result<crate::solver::SolveResult, SolveError> {
        Ok(match self {
            Self::SparseLdl(s) => s.solve(nlp, None, log)?,
            Self::BalancedLdl(s) => s.solve(nlp, None, log)?,
            Self::LuSolve(s) => s.solve(nlp, None, log)?,
            Self::PivotingFallback(s) => s.solve(nlp, None, log)?,
            Self::BlockLdl(s) => s.solve(nlp, None, log)?,
        })
    }
}

/// A task transcribed once, with its solver built once (for the native solver: its KKT
/// structure analysed and its memory allocated), solved from as many initial guesses as
/// asked: what a multi-start, a benchmark's repeated solves and, later, warm-started
/// re-solves pay only once. Every solve gives the result of a fresh [`solve_task_from`]
/// from the same guess, to the bit (the native solver keeps no state from one solve to the
/// next that its iterates depend on; `tests/task_solver.rs`).
pub struct TaskSolver {
    task: Task,
    /// The backend's name in solution files.
    solver_name: &'static str,
    nlp: crate::ocp::HopperNlp,
    /// The transcription's own initial point (the reference guess).
    reference: Vec<f64>,
    /// The NLP's cost scale (see [`TaskSolver::new`]).
    scale: f64,
    engine: Engine,
}

/// What solves a [`TaskSolver`]'s NLP.
#[derive(Debug)]
enum Engine {
    /// The native solver, built once.
    Native(NativeSolver),
    /// IPOPT with the task's scaled options (it builds its problem on every solve).
    #[cfg(feature = "ipopt")]
    Ipopt(crate::solver::ipopt::IpoptOptions),
}

impl std::fmt::Debug for TaskSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TaskSolver")
            .field("task", &self.task.name)
            .field("solver", &self.solver_name)
            .field("engine", &self.engine)
            .finish_non_exhaustive()
    }
}

impl TaskSolver {
    /// Transcribes `task` and builds `backend`'s solver for it.
    ///
    /// # Errors
    /// [`SolveError::Task`] for an invalid task, [`SolveError::Native`] for options the
    /// native solver rejects.
    pub fn new(task: &Task, backend: &Backend) -> Result<Self, SolveError> {
        use crate::solver::Nlp;
        let nlp = crate::ocp::HopperNlp::new(task.clone())?;
        let mut reference = vec![0.0; nlp.num_variables()];
        nlp.initial_point(&mut reference);
        // The NLP's objective is the §4 cost times `scale` (HopperNlp::cost_scale): its dual
        // residual and complementarity are the §4 problem's times `scale`, so their
        // tolerances are scaled alike and the §4 criteria are what a converged solve meets.
        // On a finer grid the smallest eigenvalues of the KKT matrix's dual block shrink like
        // h² (the foot pins against the collocation of the positions), below the native
        // solver's static regularization, which refinement then cannot remove: the
        // directions become inexact and the iterations converge only linearly (4,800
        // knots: 38 iterations, and none at 19,200). Scaled by scale², the regularization
        // stays below them.
        let scale = nlp.cost_scale();
        let engine = match backend {
            Backend::Native(options, linear) => {
                let options = crate::solver::ipm::IpmOptions {
                    dual_inf_tol: options.dual_inf_tol * scale,
                    compl_inf_tol: options.compl_inf_tol * scale,
                    static_dual_regularization: options.static_dual_regularization
                        * scale.min(1.0).powi(2),
                    ..options.clone()
                };
                // The task's physical options are what give the NLP its inequalities
                // (variable bounds and inequality rows; the knee actuation only fixes
                // variables).
                let lu = task.scheme == crate::ocp::Scheme::HermiteSimpson || task.options.any();
                Engine::Native(NativeSolver::new(&nlp, options, *linear, lu)?)
            }
            #[cfg(feature = "ipopt")]
            Backend::Ipopt(options) => Engine::Ipopt(crate::solver::ipopt::IpoptOptions {
                dual_inf_tol: options.dual_inf_tol * scale,
                compl_inf_tol: options.compl_inf_tol * scale,
                ..options.clone()
            }),
        };
        Ok(Self {
            task: task.clone(),
            solver_name: backend.name(),
            nlp,
            reference,
            scale,
            engine,
        })
    }

    /// The task.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// Solves the task from `guess` (`None`: the reference guess); `log` receives the
    /// native solver's iteration records. The outcome's `solve_seconds` is the time of this
    /// solve alone (the transcription and the solver's construction are not in it).
    ///
    /// # Errors
    /// [`SolveError::Guess`] if the guess's sizes are not the task's; the solvers' errors
    /// for a problem they reject.
    pub fn solve(
        &mut self,
        guess: Option<&InitialGuess>,
        log: Option<&mut dyn FnMut(&crate::solver::ipm::IterationRecord)>,
    ) -> Result<SolveOutcome, SolveError> {
        self.solve_since(std::time::Instant::now(), guess, log)
    }

    /// [`solve`](Self::solve) with `solve_seconds` measured from `start`.
    fn solve_since(
        &mut self,
        start: std::time::Instant,
        guess: Option<&InitialGuess>,
        log: Option<&mut dyn FnMut(&crate::solver::ipm::IterationRecord)>,
    ) -> Result<SolveOutcome, SolveError> {
        let (task, scale) = (&self.task, self.scale);
        match guess {
            Some(g) => {
                g.check(task)?;
                self.nlp.set_initial_trajectory(&g.x, &g.u, &g.lambda);
            }
            None => {
                // Its own initial point: always the right length.
                self.nlp.set_initial_point(&self.reference);
            }
        }
        let nlp = &self.nlp;
        let result = match &mut self.engine {
            Engine::Native(native) => native.solve(nlp, log)?,
            #[cfg(feature = "ipopt")]
            Engine::Ipopt(options) => {
                let _ = log;
                crate::solver::ipopt::solve_ipopt(nlp, options)?
            }
        };
        let solve_seconds = start.elapsed().as_secs_f64();
        let traj = nlp.unpack(&result.x);
        let res = residuals::evaluate(task, &traj);
        let record = SolverRecord {
            name: self.solver_name.into(),
            status: result.status.into(),
            iterations: Some(result.iterations),
            solve_seconds: Some(solve_seconds),
            cost: Some(trajectory_cost(task, &traj.x, &traj.u)),
            max_constraint_violation: Some(res.max()),
            dual_infeasibility: Some(result.dual_infeasibility / scale),
        };
        let file = solution_file(task, &traj, record);
        Ok(SolveOutcome {
            result,
            file,
            residuals: res,
            solve_seconds,
        })
    }
}
