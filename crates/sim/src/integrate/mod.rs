//! ODE integrators: fixed-step classical Runge–Kutta 4 ([`Rk4`], the default) and adaptive
//! Dormand–Prince 5(4) with error control ([`Dopri5`]).
//!
//! Both work on any fixed-size state that implements [`OdeState`] (the plants' states, plain
//! `[f64; N]` arrays, test states with extra quadrature entries) and on a right-hand side given
//! as a closure `f(t, y, dy)`. They are allocation-free per step: every stage lives on the stack.
//!
//! # Example
//! ```
//! use fractrack_sim::integrate::Rk4;
//! // y' = -y, y(0) = 1
//! let mut y = [1.0_f64];
//! let mut f = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = -y[0];
//! for k in 0..100 {
//!     Rk4::step(&mut f, k as f64 * 0.01, 0.01, &mut y);
//! }
//! assert!((y[0] - (-1.0_f64).exp()).abs() < 1e-9);
//! ```

mod dopri5;
mod rk4;

pub use dopri5::{Dopri5, Dopri5Options, Dopri5Stats};
pub use rk4::Rk4;

use crate::error::SimError;

/// A fixed-size state vector the integrators can work on.
pub trait OdeState: Copy {
    /// The all-zero state.
    fn zeros() -> Self;
    /// The entries as a slice.
    fn as_slice(&self) -> &[f64];
    /// The entries as a mutable slice.
    fn as_mut_slice(&mut self) -> &mut [f64];
    /// The name of entry `index`, used in error messages.
    fn name(index: usize) -> &'static str {
        let _ = index;
        "state"
    }
    /// The name of entry `index` of this state (for states whose layout is chosen at run
    /// time, such as [`AnyState`](crate::plant::AnyState)); by default [`OdeState::name`].
    fn entry_name(&self, index: usize) -> &'static str {
        Self::name(index)
    }
}

/// A state of the same shape as `y` with every entry zero: the integrators' stage buffers.
#[inline(always)]
pub fn zeros_like<S: OdeState>(y: &S) -> S {
    let mut z = *y;
    z.as_mut_slice().fill(0.0);
    z
}

impl<const N: usize> OdeState for [f64; N] {
    fn zeros() -> Self {
        [0.0; N]
    }
    #[inline(always)]
    fn as_slice(&self) -> &[f64] {
        self
    }
    #[inline(always)]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }
}

/// `Err(NonFiniteState)` naming the first NaN or infinite entry of `y`, found at time `t`.
#[inline]
pub fn check_finite<S: OdeState>(y: &S, t: f64) -> Result<(), SimError> {
    // one sum first: finite whenever every entry is (unless it overflows, which the search
    // below then clears), NaN or infinite whenever one is
    let sum: f64 = y.as_slice().iter().sum();
    if sum.is_finite() {
        return Ok(());
    }
    match y.as_slice().iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(SimError::NonFiniteState {
            time: t,
            quantity: y.entry_name(i),
        }),
    }
}

/// `out = y + h * Σ coef_j k_j` over the given stages.
#[inline(always)]
pub(crate) fn combine<S: OdeState>(out: &mut S, y: &S, h: f64, terms: &[(f64, &S)]) {
    *out = *y;
    let o = out.as_mut_slice();
    for (c, k) in terms {
        let hc = h * c;
        for (oi, ki) in o.iter_mut().zip(k.as_slice()) {
            *oi += hc * ki;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_finite_names_the_first_bad_entry_and_passes_huge_finite_states() {
        assert!(check_finite(&[1.0, -2.0, 3.0], 0.0).is_ok());
        // finite entries whose sum overflows
        assert!(check_finite(&[f64::MAX, f64::MAX, 1.0], 0.0).is_ok());
        for (y, i) in [
            ([1.0, f64::NAN, f64::INFINITY], 1),
            ([f64::INFINITY, f64::NEG_INFINITY, 0.0], 0),
            ([0.0, 1.0, f64::NEG_INFINITY], 2),
        ] {
            match check_finite(&y, 2.5) {
                Err(SimError::NonFiniteState { time, .. }) => assert_eq!(time, 2.5, "{i}"),
                other => panic!("{other:?}"),
            }
        }
        let mut s = crate::plant::SlipState::default();
        s.0[12] = f64::NAN;
        match check_finite(&s, 1.0) {
            Err(SimError::NonFiniteState { quantity, .. }) => assert_eq!(quantity, "theta_dot_r"),
            other => panic!("{other:?}"),
        }
    }
}
