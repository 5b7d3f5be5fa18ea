//! The `extern "C"` callbacks that IPOPT calls during `IpoptSolve`, and the context they
//! share.
//!
//! Safety at the boundary:
//! - `user_data` is always a pointer to a [`CallbackContext`] that outlives the
//!   `IpoptSolve` call ([`super::problem::Problem::solve`] takes it by reference). IPOPT
//!   calls back only on the thread that called `IpoptSolve`, and never re-entrantly, so
//!   the context's interior mutability ([`Cell`], [`RefCell`]) is never contended.
//! - Every pointer is checked for null and every dimension against the NLP's before a
//!   slice is formed; a mismatch makes the callback return `FALSE`.
//! - No panic crosses into C: each callback body runs under [`catch_unwind`]. A panic or an
//!   [`EvalError`](crate::solver::EvalError) of the NLP returns `FALSE`, which IPOPT treats
//!   as a failed evaluation (it shortens the step, or stops with `Invalid_Number_Detected`);
//!   the first such failure is kept in the context for the report.
//! - Nothing is allocated in a callback except the message of a failure.

use std::cell::{Cell, RefCell};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::ffi::{Bool, FALSE, Index, Number, TRUE, UserDataPtr};
use crate::solver::{EvalError, Nlp};

/// Everything the callbacks need: the problem, its sparsity patterns in IPOPT's index type
/// (built once), and what the solve reports back.
pub(super) struct CallbackContext<'a> {
    nlp: &'a dyn Nlp,
    n: usize,
    m: usize,
    jacobian_rows: Vec<Index>,
    jacobian_cols: Vec<Index>,
    /// Entries of the NLP's own Jacobian pattern; IPOPT may get one more, an explicit zero
    /// at (0, 0), because it refuses an empty Jacobian when m > 0.
    jacobian_nlp_len: usize,
    hessian_rows: Vec<Index>,
    hessian_cols: Vec<Index>,
    iterations: Cell<usize>,
    first_failure: RefCell<Option<String>>,
}

impl<'a> CallbackContext<'a> {
    /// A context for `nlp` with the given patterns, already checked and converted to
    /// IPOPT's index type by the caller.
    pub(super) fn new(
        nlp: &'a dyn Nlp,
        jacobian: (Vec<Index>, Vec<Index>),
        jacobian_nlp_len: usize,
        hessian: (Vec<Index>, Vec<Index>),
    ) -> Self {
        Self {
            nlp,
            n: nlp.num_variables(),
            m: nlp.num_constraints(),
            jacobian_rows: jacobian.0,
            jacobian_cols: jacobian.1,
            jacobian_nlp_len,
            hessian_rows: hessian.0,
            hessian_cols: hessian.1,
            iterations: Cell::new(0),
            first_failure: RefCell::new(None),
        }
    }

    /// The highest iteration number the intermediate callback saw (IPOPT's count,
    /// restoration iterations included).
    pub(super) fn iterations(&self) -> usize {
        self.iterations.get()
    }

    /// The first evaluation failure or panic during the solve, if any.
    pub(super) fn take_failure(&self) -> Option<String> {
        self.first_failure.borrow_mut().take()
    }

    fn record_failure(&self, message: String) {
        let mut slot = self.first_failure.borrow_mut();
        if slot.is_none() {
            *slot = Some(message);
        }
    }

    /// Runs `body`, turning an error or a panic into `FALSE`.
    fn guarded(&self, what: &str, body: impl FnOnce() -> Result<(), EvalError>) -> Bool {
        match catch_unwind(AssertUnwindSafe(body)) {
            Ok(Ok(())) => TRUE,
            Ok(Err(error)) => {
                self.record_failure(format!("{what}: {error}"));
                FALSE
            }
            Err(payload) => {
                self.record_failure(format!("{what}: panicked: {}", panic_message(&*payload)));
                FALSE
            }
        }
    }
}

/// The text of a panic payload, where it has one.
pub(super) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(text) = payload.downcast_ref::<&str>() {
        (*text).to_string()
    } else if let Some(text) = payload.downcast_ref::<String>() {
        text.clone()
    } else {
        "a non-string panic payload".to_string()
    }
}

/// A context from IPOPT's `user_data`, or `None` if it is null.
///
/// # Safety
/// `user_data` must be null or the pointer [`super::problem::Problem::solve`] passed.
unsafe fn context<'c>(user_data: UserDataPtr) -> Option<&'c CallbackContext<'c>> {
    // SAFETY: by the contract above it points to a live context, only read through `&`.
    unsafe { user_data.cast::<CallbackContext<'c>>().as_ref() }
}

/// A slice of `len` numbers at `ptr`; `None` if `ptr` is null while `len > 0`.
///
/// # Safety
/// A non-null `ptr` must point to `len` valid numbers for the lifetime `'s`.
unsafe fn numbers<'s>(ptr: *const Number, len: usize) -> Option<&'s [Number]> {
    if len == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: non-null and, by the contract, `len` valid numbers.
        Some(unsafe { std::slice::from_raw_parts(ptr, len) })
    }
}

/// The mutable counterpart of [`numbers`].
///
/// # Safety
/// A non-null `ptr` must point to `len` valid numbers, not aliased, for the lifetime `'s`.
unsafe fn numbers_mut<'s, T>(ptr: *mut T, len: usize) -> Option<&'s mut [T]> {
    if len == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: non-null and, by the contract, `len` valid, unaliased elements.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, len) })
    }
}

fn dimension_matches(given: Index, expected: usize) -> bool {
    usize::try_from(given).is_ok_and(|given| given == expected)
}

fn bad_call(what: &str) -> EvalError {
    EvalError(format!("IPOPT called {what} with unexpected arguments"))
}

/// `Eval_F_CB`: the objective f(x).
///
/// # Safety
/// Called by IPOPT with `x` of length `n`, `obj_value` writable and the context of
/// [`super::problem::Problem::solve`] as `user_data`.
pub(super) unsafe extern "C" fn eval_f(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    obj_value: *mut Number,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: IPOPT passes back our `user_data`.
    let Some(ctx) = (unsafe { context(user_data) }) else {
        return FALSE;
    };
    ctx.guarded("objective", || {
        if !dimension_matches(n, ctx.n) || obj_value.is_null() {
            return Err(bad_call("eval_f"));
        }
        // SAFETY: IPOPT's `x` holds `n` numbers, checked equal to the NLP's.
        let x = unsafe { numbers(x, ctx.n) }.ok_or_else(|| bad_call("eval_f"))?;
        let value = ctx.nlp.objective(x)?;
        // SAFETY: checked non-null; IPOPT provides a writable number.
        unsafe { obj_value.write(value) };
        Ok(())
    })
}

/// `Eval_Grad_F_CB`: the gradient ∇f(x).
///
/// # Safety
/// Called by IPOPT with `x` and `grad_f` of length `n` and our context as `user_data`.
pub(super) unsafe extern "C" fn eval_grad_f(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    grad_f: *mut Number,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: IPOPT passes back our `user_data`.
    let Some(ctx) = (unsafe { context(user_data) }) else {
        return FALSE;
    };
    ctx.guarded("gradient", || {
        if !dimension_matches(n, ctx.n) {
            return Err(bad_call("eval_grad_f"));
        }
        // SAFETY: both arrays hold `n` numbers; IPOPT's `grad_f` is distinct from `x`.
        let x = unsafe { numbers(x, ctx.n) }.ok_or_else(|| bad_call("eval_grad_f"))?;
        let grad = unsafe { numbers_mut(grad_f, ctx.n) }.ok_or_else(|| bad_call("eval_grad_f"))?;
        ctx.nlp.gradient(x, grad)
    })
}

/// `Eval_G_CB`: the constraints g(x).
///
/// # Safety
/// Called by IPOPT with `x` of length `n`, `g` of length `m` and our context.
pub(super) unsafe extern "C" fn eval_g(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    m: Index,
    g: *mut Number,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: IPOPT passes back our `user_data`.
    let Some(ctx) = (unsafe { context(user_data) }) else {
        return FALSE;
    };
    ctx.guarded("constraints", || {
        if !dimension_matches(n, ctx.n) || !dimension_matches(m, ctx.m) {
            return Err(bad_call("eval_g"));
        }
        // SAFETY: `x` holds `n` and `g` holds `m` numbers, distinct arrays.
        let x = unsafe { numbers(x, ctx.n) }.ok_or_else(|| bad_call("eval_g"))?;
        let g = unsafe { numbers_mut(g, ctx.m) }.ok_or_else(|| bad_call("eval_g"))?;
        ctx.nlp.constraints(x, g)
    })
}

/// `Eval_Jac_G_CB`: the structure of ∂g/∂x when `values` is null (copied from the pattern
/// cached in the context), its values at `x` otherwise.
///
/// # Safety
/// Called by IPOPT with `nele_jac` as given to `CreateIpoptProblem`, `i_row`/`j_col`
/// writable in the structure call, `x` (length `n`) and `values` (length `nele_jac`) in the
/// value call, and our context.
pub(super) unsafe extern "C" fn eval_jac_g(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    m: Index,
    nele_jac: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: IPOPT passes back our `user_data`.
    let Some(ctx) = (unsafe { context(user_data) }) else {
        return FALSE;
    };
    ctx.guarded("jacobian", || {
        let len = ctx.jacobian_rows.len();
        if !dimension_matches(n, ctx.n)
            || !dimension_matches(m, ctx.m)
            || !dimension_matches(nele_jac, len)
        {
            return Err(bad_call("eval_jac_g"));
        }
        if values.is_null() {
            // SAFETY: in the structure call both index arrays hold `nele_jac` entries.
            let rows = unsafe { numbers_mut(i_row, len) }.ok_or_else(|| bad_call("eval_jac_g"))?;
            let cols = unsafe { numbers_mut(j_col, len) }.ok_or_else(|| bad_call("eval_jac_g"))?;
            rows.copy_from_slice(&ctx.jacobian_rows);
            cols.copy_from_slice(&ctx.jacobian_cols);
            return Ok(());
        }
        // SAFETY: in the value call `x` holds `n` and `values` holds `nele_jac` numbers.
        let x = unsafe { numbers(x, ctx.n) }.ok_or_else(|| bad_call("eval_jac_g"))?;
        let values = unsafe { numbers_mut(values, len) }.ok_or_else(|| bad_call("eval_jac_g"))?;
        let (own, padding) = values.split_at_mut(ctx.jacobian_nlp_len);
        padding.fill(0.0);
        ctx.nlp.jacobian_values(x, own)
    })
}

/// `Eval_H_CB`: the structure of the lower triangle of the Hessian of the Lagrangian when
/// `values` is null, the values of `σ∇²f + Σ λᵢ∇²gᵢ` otherwise.
///
/// # Safety
/// As [`eval_jac_g`], with `lambda` of length `m` in the value call.
pub(super) unsafe extern "C" fn eval_h(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    obj_factor: Number,
    m: Index,
    lambda: *mut Number,
    _new_lambda: Bool,
    nele_hess: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: IPOPT passes back our `user_data`.
    let Some(ctx) = (unsafe { context(user_data) }) else {
        return FALSE;
    };
    ctx.guarded("hessian", || {
        let len = ctx.hessian_rows.len();
        if !dimension_matches(n, ctx.n)
            || !dimension_matches(m, ctx.m)
            || !dimension_matches(nele_hess, len)
        {
            return Err(bad_call("eval_h"));
        }
        if values.is_null() {
            // SAFETY: in the structure call both index arrays hold `nele_hess` entries.
            let rows = unsafe { numbers_mut(i_row, len) }.ok_or_else(|| bad_call("eval_h"))?;
            let cols = unsafe { numbers_mut(j_col, len) }.ok_or_else(|| bad_call("eval_h"))?;
            rows.copy_from_slice(&ctx.hessian_rows);
            cols.copy_from_slice(&ctx.hessian_cols);
            return Ok(());
        }
        // SAFETY: in the value call `x` holds `n`, `lambda` `m` and `values` `nele_hess`
        // numbers, all distinct arrays.
        let x = unsafe { numbers(x, ctx.n) }.ok_or_else(|| bad_call("eval_h"))?;
        let y = unsafe { numbers(lambda, ctx.m) }.ok_or_else(|| bad_call("eval_h"))?;
        let values = unsafe { numbers_mut(values, len) }.ok_or_else(|| bad_call("eval_h"))?;
        ctx.nlp.hessian_values(x, obj_factor, y, values)
    })
}

/// `Intermediate_CB`: records the iteration count; never asks IPOPT to stop.
///
/// # Safety
/// Called by IPOPT with our context as `user_data`.
pub(super) unsafe extern "C" fn intermediate(
    _alg_mod: Index,
    iter_count: Index,
    _obj_value: Number,
    _inf_pr: Number,
    _inf_du: Number,
    _mu: Number,
    _d_norm: Number,
    _regularization_size: Number,
    _alpha_du: Number,
    _alpha_pr: Number,
    _ls_trials: Index,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: IPOPT passes back our `user_data`.
    if let Some(ctx) = unsafe { context(user_data) } {
        let iteration = usize::try_from(iter_count).unwrap_or(0);
        ctx.iterations.set(ctx.iterations.get().max(iteration));
    }
    TRUE
}
