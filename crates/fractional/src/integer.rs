//! The integer-order discretisation of docs/control.md §2.1 used by the PID and Fuzzy-PID presets
//! (h = dt, w_k = e_k − e_0):
//!
//! ```text
//! I_0 = 0,   I_k = I_{k−1} + h (e_k + e_{k−1}) / 2                  (trapezoidal integral)
//! F_0 = 0,   F_k = (F_{k−1} + N (w_k − w_{k−1})) / (1 + N h)        (N s/(s + N), backward Euler)
//! ```

use crate::branches::Branches;
use crate::error::{FracError, check_positive};
use crate::spec::{FractionalOperator, Start};

/// Trapezoidal integral `I_k = I_{k−1} + h (e_k + e_{k−1})/2`, `I_0 = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrapezoidalIntegral {
    /// h/2, s
    half_h: f64,
    acc: f64,
    prev: Option<f64>,
}

impl TrapezoidalIntegral {
    /// Step `dt` (s, finite, > 0).
    pub fn new(dt: f64) -> Result<Self, FracError> {
        Ok(Self {
            half_h: check_positive("dt", dt)? * 0.5,
            acc: 0.0,
            prev: None,
        })
    }
}

impl FractionalOperator for TrapezoidalIntegral {
    #[inline]
    fn step(&mut self, e: f64) -> f64 {
        if let Some(p) = self.prev {
            // h/2 once at construction: the same bits as h · 0.5 · (e + p)
            self.acc += self.half_h * (e + p);
        }
        self.prev = Some(e);
        self.acc
    }

    fn reset(&mut self) {
        self.acc = 0.0;
        self.prev = None;
    }
}

/// Filtered derivative `N s/(s + N)` by backward Euler on the backward difference of
/// `w_k = e_k − e_0` (bumpless, the default): `F_k = (F_{k−1} + N (w_k − w_{k−1}))/(1 + N h)`,
/// `F_0 = 0`; with [`Start::Rest`], `w_k = e_k` and `w_{−1} = 0` (zero history, so
/// `F_0 = N e_0/(1 + N h)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BackwardEulerDerivative {
    n: f64,
    /// 1 + N h
    denominator: f64,
    f: f64,
    prev: Option<f64>,
    start: Start,
}

impl BackwardEulerDerivative {
    /// Filter coefficient `n` (rad/s, finite, > 0), step `dt` (s, finite, > 0).
    pub fn new(n: f64, dt: f64) -> Result<Self, FracError> {
        let (n, h) = (check_positive("n", n)?, check_positive("dt", dt)?);
        Ok(Self {
            n,
            denominator: 1.0 + n * h,
            f: 0.0,
            prev: None,
            start: Start::Bumpless,
        })
    }

    /// Bumpless (default) or zero-history start.
    pub fn with_start(self, start: Start) -> Self {
        Self { start, ..self }
    }
}

impl FractionalOperator for BackwardEulerDerivative {
    #[inline]
    fn step(&mut self, e: f64) -> f64 {
        // w_k − w_{k−1} = e_k − e_{k−1}; at k = 0: 0 (bumpless) or e_0 (zero history)
        let dw = match (self.prev, self.start) {
            (Some(p), _) => e - p,
            (None, Start::Bumpless) => 0.0,
            (None, Start::Rest) => e,
        };
        self.f = (self.f + self.n * dw) / self.denominator;
        self.prev = Some(e);
        self.f
    }

    fn reset(&mut self) {
        self.f = 0.0;
        self.prev = None;
    }
}

/// The classical discrete PID with filtered derivative, returning the three branches like
/// [`crate::Fopidf`].
///
/// # Example
/// ```
/// use fractrack_fractional::{Gains, IntegerPidf};
/// let mut pid = IntegerPidf::new(100.0, 1e-3)?;
/// let b0 = pid.step(1.0);
/// let b1 = pid.step(1.0);
/// assert_eq!((b0.integral, b0.derivative), (0.0, 0.0));
/// assert!((b1.integral - 1e-3).abs() < 1e-15);
/// assert!((b1.combine(&Gains::TABLE_III) - (10.0 + 1.5e-3)).abs() < 1e-12);
/// # Ok::<(), fractrack_fractional::FracError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegerPidf {
    integral: TrapezoidalIntegral,
    derivative: BackwardEulerDerivative,
}

impl IntegerPidf {
    /// Filter coefficient `n` (rad/s), step `dt` (s).
    pub fn new(n: f64, dt: f64) -> Result<Self, FracError> {
        Ok(Self {
            integral: TrapezoidalIntegral::new(dt)?,
            derivative: BackwardEulerDerivative::new(n, dt)?,
        })
    }

    /// Bumpless (default, docs/control.md) or zero-history start of the derivative branch.
    pub fn with_start(self, start: Start) -> Self {
        Self {
            derivative: self.derivative.with_start(start),
            ..self
        }
    }

    /// One error sample in, the three branches out.
    #[inline]
    pub fn step(&mut self, e: f64) -> Branches {
        self.step_with_integrand(e, e)
    }

    /// As [`IntegerPidf::step`], with the trapezoidal integral fed `integrand` instead of `e`
    /// (conditional integration: see [`crate::Fopidf::step_with_integrand`]).
    #[inline]
    pub fn step_with_integrand(&mut self, e: f64, integrand: f64) -> Branches {
        Branches {
            proportional: e,
            integral: self.integral.step(integrand),
            derivative: self.derivative.step(e),
        }
    }

    /// Back to the state at construction.
    pub fn reset(&mut self) {
        self.integral.reset();
        self.derivative.reset();
    }
}
