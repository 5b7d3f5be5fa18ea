//! Raw declarations of IPOPT's C interface (`coin/IpStdCInterface.h`, Ipopt 3.11).
//!
//! In 3.11 `Number` is `double`, `Index`, `Int` and `Bool` are `int`. The return status is a
//! C `enum`, received here as a plain `c_int` (an unknown value must not become an invalid
//! Rust enum) and decoded by [`super::status::ApplicationReturnStatus::from_raw`].
//! Nothing in this module is safe to call directly; [`super::problem`] wraps it.

use std::ffi::{c_char, c_int, c_void};

/// `Number`: a double.
pub type Number = f64;
/// `Index`: a C int.
pub type Index = c_int;
/// `Int`: a C int.
pub type Int = c_int;
/// `Bool`: a C int, `TRUE` = 1, `FALSE` = 0.
pub type Bool = c_int;
/// `TRUE` of the C interface.
pub const TRUE: Bool = 1;
/// `FALSE` of the C interface.
pub const FALSE: Bool = 0;

/// Opaque `struct IpoptProblemInfo`.
#[repr(C)]
pub struct IpoptProblemInfo {
    _private: [u8; 0],
}

/// `IpoptProblem`: a pointer to the opaque problem.
pub type IpoptProblem = *mut IpoptProblemInfo;
/// `UserDataPtr`: passed unchanged to every callback.
pub type UserDataPtr = *mut c_void;

/// `Eval_F_CB`.
pub type EvalFCb = unsafe extern "C" fn(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    obj_value: *mut Number,
    user_data: UserDataPtr,
) -> Bool;

/// `Eval_Grad_F_CB`.
pub type EvalGradFCb = unsafe extern "C" fn(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    grad_f: *mut Number,
    user_data: UserDataPtr,
) -> Bool;

/// `Eval_G_CB`.
pub type EvalGCb = unsafe extern "C" fn(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    m: Index,
    g: *mut Number,
    user_data: UserDataPtr,
) -> Bool;

/// `Eval_Jac_G_CB`: structure wanted when `values` is null, values otherwise.
pub type EvalJacGCb = unsafe extern "C" fn(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    m: Index,
    nele_jac: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user_data: UserDataPtr,
) -> Bool;

/// `Eval_H_CB`: structure wanted when `values` is null, values otherwise.
pub type EvalHCb = unsafe extern "C" fn(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    obj_factor: Number,
    m: Index,
    lambda: *mut Number,
    new_lambda: Bool,
    nele_hess: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user_data: UserDataPtr,
) -> Bool;

/// `Intermediate_CB`: called once per iteration; returning `FALSE` stops IPOPT.
pub type IntermediateCb = unsafe extern "C" fn(
    alg_mod: Index,
    iter_count: Index,
    obj_value: Number,
    inf_pr: Number,
    inf_du: Number,
    mu: Number,
    d_norm: Number,
    regularization_size: Number,
    alpha_du: Number,
    alpha_pr: Number,
    ls_trials: Index,
    user_data: UserDataPtr,
) -> Bool;

unsafe extern "C" {
    /// Creates a problem; returns null when an input is invalid. Copies the bound arrays.
    pub fn CreateIpoptProblem(
        n: Index,
        x_l: *mut Number,
        x_u: *mut Number,
        m: Index,
        g_l: *mut Number,
        g_u: *mut Number,
        nele_jac: Index,
        nele_hess: Index,
        index_style: Index,
        eval_f: Option<EvalFCb>,
        eval_g: Option<EvalGCb>,
        eval_grad_f: Option<EvalGradFCb>,
        eval_jac_g: Option<EvalJacGCb>,
        eval_h: Option<EvalHCb>,
    ) -> IpoptProblem;

    /// Frees a problem made by [`CreateIpoptProblem`].
    pub fn FreeIpoptProblem(ipopt_problem: IpoptProblem);

    /// Sets a string option; `FALSE` if the keyword or value is invalid.
    pub fn AddIpoptStrOption(
        ipopt_problem: IpoptProblem,
        keyword: *mut c_char,
        val: *mut c_char,
    ) -> Bool;

    /// Sets a floating-point option; `FALSE` if the keyword or value is invalid.
    pub fn AddIpoptNumOption(
        ipopt_problem: IpoptProblem,
        keyword: *mut c_char,
        val: Number,
    ) -> Bool;

    /// Sets an integer option; `FALSE` if the keyword or value is invalid.
    pub fn AddIpoptIntOption(ipopt_problem: IpoptProblem, keyword: *mut c_char, val: Int) -> Bool;

    /// Opens a log file with its own print level; `FALSE` if it cannot be opened.
    pub fn OpenIpoptOutputFile(
        ipopt_problem: IpoptProblem,
        file_name: *mut c_char,
        print_level: Int,
    ) -> Bool;

    /// Installs (or with `None` removes) the per-iteration callback.
    pub fn SetIntermediateCallback(
        ipopt_problem: IpoptProblem,
        intermediate_cb: Option<IntermediateCb>,
    ) -> Bool;

    /// Runs the optimization. `x` is the start on input and the solution on output; the
    /// other output arrays may be null.
    pub fn IpoptSolve(
        ipopt_problem: IpoptProblem,
        x: *mut Number,
        g: *mut Number,
        obj_val: *mut Number,
        mult_g: *mut Number,
        mult_x_l: *mut Number,
        mult_x_u: *mut Number,
        user_data: UserDataPtr,
    ) -> c_int;
}
