//! Classical fourth-order Runge–Kutta with a fixed step.

use crate::model::State;

/// One RK4 step of duration `dt` (s) of `ẋ = f(x)` from `x`; `f` may fail (a singular
/// system), and its first failure is returned.
pub(crate) fn rk4_step<E>(
    x: &State,
    dt: f64,
    f: &mut impl FnMut(&State) -> Result<State, E>,
) -> Result<State, E> {
    let k1 = f(x)?;
    let k2 = f(&(x + 0.5 * dt * k1))?;
    let k3 = f(&(x + 0.5 * dt * k2))?;
    let k4 = f(&(x + dt * k3))?;
    Ok(x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4))
}
