//! An owned `IpoptProblem`: created with the NLP's bounds and pattern sizes, given its
//! options, solved, and freed on every path by [`Drop`].

use std::ffi::CString;
use std::ptr::NonNull;

use super::callbacks::{self, CallbackContext};
use super::error::IpoptError;
use super::ffi;
use super::options::{OptionValue, RawOption};

/// IPOPT's index style for C (0-based) row and column indices.
const C_INDEX_STYLE: ffi::Index = 0;

/// The problem's bounds, as IPOPT takes them (copied by `CreateIpoptProblem`).
pub(super) struct Bounds {
    /// Variable lower bounds x_L (n).
    pub x_lower: Vec<f64>,
    /// Variable upper bounds x_U (n).
    pub x_upper: Vec<f64>,
    /// Constraint lower bounds g_L (m).
    pub g_lower: Vec<f64>,
    /// Constraint upper bounds g_U (m).
    pub g_upper: Vec<f64>,
}

/// The final iterate that `IpoptSolve` writes.
pub(super) struct Iterate {
    /// Primal point (n); holds the initial point on input.
    pub x: Vec<f64>,
    /// Constraint multipliers (m).
    pub y: Vec<f64>,
    /// Lower-bound multipliers (n).
    pub z_lower: Vec<f64>,
    /// Upper-bound multipliers (n).
    pub z_upper: Vec<f64>,
}

/// An `IpoptProblem` that this value owns and frees.
pub(super) struct Problem {
    raw: NonNull<ffi::IpoptProblemInfo>,
}

impl Problem {
    /// Calls `CreateIpoptProblem` with every callback of [`callbacks`] and installs the
    /// intermediate callback.
    ///
    /// # Errors
    /// [`IpoptError::TooLarge`] if a size does not fit `Index`, [`IpoptError::CreateFailed`]
    /// if IPOPT returns null.
    pub(super) fn create(
        bounds: &mut Bounds,
        nele_jac: usize,
        nele_hess: usize,
    ) -> Result<Self, IpoptError> {
        let n = bounds.x_lower.len();
        let m = bounds.g_lower.len();
        let index = |what, value: usize| {
            ffi::Index::try_from(value).map_err(|_| IpoptError::TooLarge { what, value })
        };
        // SAFETY: the four arrays have the lengths n, n, m, m announced; IPOPT copies them
        // and keeps no pointer. The callbacks have the C interface's signatures.
        let raw = unsafe {
            ffi::CreateIpoptProblem(
                index("num_variables", n)?,
                bounds.x_lower.as_mut_ptr(),
                bounds.x_upper.as_mut_ptr(),
                index("num_constraints", m)?,
                bounds.g_lower.as_mut_ptr(),
                bounds.g_upper.as_mut_ptr(),
                index("jacobian nonzeros", nele_jac)?,
                index("hessian nonzeros", nele_hess)?,
                C_INDEX_STYLE,
                Some(callbacks::eval_f),
                Some(callbacks::eval_g),
                Some(callbacks::eval_grad_f),
                Some(callbacks::eval_jac_g),
                Some(callbacks::eval_h),
            )
        };
        let raw = NonNull::new(raw).ok_or(IpoptError::CreateFailed { n, m, nele_jac })?;
        let problem = Self { raw };
        // SAFETY: a live problem and a callback with the C interface's signature.
        unsafe {
            ffi::SetIntermediateCallback(problem.raw.as_ptr(), Some(callbacks::intermediate))
        };
        Ok(problem)
    }

    /// Sets one option.
    ///
    /// # Errors
    /// [`IpoptError::InvalidOption`] for a NUL byte in the name or value,
    /// [`IpoptError::OptionRejected`] if IPOPT refuses it.
    pub(super) fn set_option(&mut self, option: &RawOption) -> Result<(), IpoptError> {
        let nul = |_| IpoptError::InvalidOption {
            name: option.name.clone(),
            reason: "contains a NUL byte".to_string(),
        };
        let name = CString::new(option.name.as_str()).map_err(nul)?;
        let accepted = match &option.value {
            // SAFETY: a live problem and NUL-terminated strings that IPOPT only reads
            // (the C prototypes lack `const`).
            OptionValue::Int(value) => unsafe {
                ffi::AddIpoptIntOption(self.raw.as_ptr(), name.as_ptr().cast_mut(), *value)
            },
            OptionValue::Num(value) => unsafe {
                ffi::AddIpoptNumOption(self.raw.as_ptr(), name.as_ptr().cast_mut(), *value)
            },
            OptionValue::Str(value) => {
                let value = CString::new(value.as_str()).map_err(nul)?;
                // SAFETY: as above.
                unsafe {
                    ffi::AddIpoptStrOption(
                        self.raw.as_ptr(),
                        name.as_ptr().cast_mut(),
                        value.as_ptr().cast_mut(),
                    )
                }
            }
        };
        if accepted == ffi::FALSE {
            return Err(IpoptError::OptionRejected {
                name: option.name.clone(),
                value: option.value.to_string(),
            });
        }
        Ok(())
    }

    /// Makes IPOPT also write its log to `path` at `print_level`.
    ///
    /// # Errors
    /// [`IpoptError::OutputFile`] if the path has a NUL byte or cannot be opened.
    pub(super) fn open_output_file(
        &mut self,
        path: &str,
        print_level: i32,
    ) -> Result<(), IpoptError> {
        let error = || IpoptError::OutputFile {
            path: path.to_string(),
        };
        let file_name = CString::new(path).map_err(|_| error())?;
        // SAFETY: a live problem and a NUL-terminated string that IPOPT only reads.
        let opened = unsafe {
            ffi::OpenIpoptOutputFile(
                self.raw.as_ptr(),
                file_name.as_ptr().cast_mut(),
                print_level,
            )
        };
        if opened == ffi::FALSE {
            return Err(error());
        }
        Ok(())
    }

    /// Runs `IpoptSolve` from `iterate.x`, writing the final iterate into `iterate`, and
    /// returns IPOPT's raw status code.
    ///
    /// The vectors of `iterate` must have the problem's dimensions (n, m, n, n) and
    /// `context` must describe the same problem; both are checked by the caller, and the
    /// callbacks check every dimension IPOPT passes them again.
    pub(super) fn solve(&mut self, iterate: &mut Iterate, context: &CallbackContext<'_>) -> i32 {
        let user_data: ffi::UserDataPtr = std::ptr::from_ref(context).cast_mut().cast();
        // SAFETY: a live problem; `x`, `z_lower`, `z_upper` hold n and `y` holds m
        // numbers; `g` and `obj_val` may be null. `user_data` points to `context`, which
        // outlives the call and which the callbacks only read through `&`.
        unsafe {
            ffi::IpoptSolve(
                self.raw.as_ptr(),
                iterate.x.as_mut_ptr(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                iterate.y.as_mut_ptr(),
                iterate.z_lower.as_mut_ptr(),
                iterate.z_upper.as_mut_ptr(),
                user_data,
            )
        }
    }
}

impl Drop for Problem {
    fn drop(&mut self) {
        // SAFETY: the problem was created by `CreateIpoptProblem` and is freed only here.
        unsafe { ffi::FreeIpoptProblem(self.raw.as_ptr()) };
    }
}
