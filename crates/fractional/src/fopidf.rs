//! The FOPIDF law `G(s) = K_P + K_I s^{−λ} + K_D s^μ N/(s^λf + N)` (docs/control.md §2.1) as one
//! type whose step returns the three branch outputs separately, so that time-varying gains
//! (the fuzzy scheduler's) can multiply them at each step without disturbing the operators'
//! memory.

use crate::branches::{Branches, Gains};
use crate::error::{FracError, check_order, check_positive};
use crate::integer::IntegerPidf;
use crate::operator::{FracOperator, Method};
use crate::sampling::Sampling;
use crate::spec::{FractionalOperator, OperatorSpec, Start};

/// Orders and filter coefficient of the FOPIDF law. With the `serde` feature it reads and
/// writes itself as the keys `lambda`, `mu`, `lambda_f`, `n`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct FopidfOrders {
    /// integral order λ, (0, 1]
    pub lambda: f64,
    /// derivative order μ, (0, 1]
    pub mu: f64,
    /// filter order λf, (0, 1]
    pub lambda_f: f64,
    /// filter coefficient N, s^−λf (> 0)
    pub n: f64,
}

impl FopidfOrders {
    /// The paper's FOPID / Fuzzy-FOPIDF orders (λ = 0.85, μ = 0.5, λf = 0.75) with N = 100.
    pub const PAPER: Self = Self {
        lambda: 0.85,
        mu: 0.5,
        lambda_f: 0.75,
        n: 100.0,
    };
    /// The integer-order PID with first-order derivative filter, N = 100.
    pub const INTEGER: Self = Self {
        lambda: 1.0,
        mu: 1.0,
        lambda_f: 1.0,
        n: 100.0,
    };

    /// Checks the orders (in (0, 1]) and N (finite, > 0).
    pub fn validated(self) -> Result<Self, FracError> {
        check_order("lambda", self.lambda)?;
        check_order("mu", self.mu)?;
        check_order("lambda_f", self.lambda_f)?;
        check_positive("n", self.n)?;
        Ok(self)
    }

    /// λ = μ = λf = 1: the classical PID with a first-order derivative filter.
    pub fn is_integer(&self) -> bool {
        self.lambda == 1.0 && self.mu == 1.0 && self.lambda_f == 1.0
    }
}

/// The FOPIDF operators (integral and derivative branch) acting on one error signal.
///
/// # Example
/// ```
/// use fractrack_fractional::{Fopidf, FopidfOrders, Gains, Method, Sampling, Start};
/// let mut law = Fopidf::new(FopidfOrders::PAPER, Start::Bumpless, Sampling::new(1e-3)?, Method::Soe)?;
/// let b = law.step(0.2);
/// assert_eq!(b.proportional, 0.2);
/// assert_eq!(b.integral, 0.0); // the integral starts from rest
/// assert_eq!(b.derivative, 0.0); // bumpless: no kick on e(0)
/// let u = b.combine(&Gains::TABLE_III);
/// assert!((u - 2.0).abs() < 1e-12);
/// # Ok::<(), fractrack_fractional::FracError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Fopidf {
    core: Core,
}

#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)]
enum Core {
    Fractional {
        integral: FracOperator,
        derivative: FracOperator,
    },
    Integer(IntegerPidf),
}

impl Fopidf {
    /// Builds the law. `start` applies to the derivative branch: [`Start::Bumpless`] is the
    /// controller's rule (it acts on e − e(0)); [`Start::Rest`] gives the zero-history
    /// transfer-function response.
    ///
    /// With λ = μ = λf = 1 the law *is* the classical PID with filtered derivative, and it is
    /// discretised exactly as docs/control.md §2.1 prescribes for the PID presets ([`IntegerPidf`]:
    /// trapezoidal integral, backward Euler), whatever `method`; use
    /// [`Fopidf::with_fractional_operators`] to run the fractional machinery at order 1.
    pub fn new(
        orders: FopidfOrders,
        start: Start,
        sampling: Sampling,
        method: Method,
    ) -> Result<Self, FracError> {
        let o = orders.validated()?;
        if o.is_integer() {
            let pid = IntegerPidf::new(o.n, sampling.dt())?.with_start(start);
            return Ok(Self {
                core: Core::Integer(pid),
            });
        }
        Self::with_fractional_operators(o, start, sampling, method)
    }

    /// As [`Fopidf::new`], but always with the fractional operators of `method`, also at order 1.
    pub fn with_fractional_operators(
        orders: FopidfOrders,
        start: Start,
        sampling: Sampling,
        method: Method,
    ) -> Result<Self, FracError> {
        let o = orders.validated()?;
        let integral =
            FracOperator::new(OperatorSpec::Integral { order: o.lambda }, sampling, method)?;
        let derivative = FracOperator::new(
            OperatorSpec::FilteredDerivative {
                mu: o.mu,
                lambda_f: o.lambda_f,
                n: o.n,
                start,
            },
            sampling,
            method,
        )?;
        Ok(Self {
            core: Core::Fractional {
                integral,
                derivative,
            },
        })
    }

    /// One error sample `e(t_k)` in, the three branch outputs at t_k out.
    #[inline]
    pub fn step(&mut self, e: f64) -> Branches {
        self.step_with_integrand(e, e)
    }

    /// As [`Fopidf::step`], but the integral branch integrates `integrand` instead of `e`: the
    /// hook for conditional integration (docs/control.md §2: while a channel saturates with the error
    /// of the same sign, the controller passes `integrand = 0`, freezing the integrator's input).
    #[inline]
    pub fn step_with_integrand(&mut self, e: f64, integrand: f64) -> Branches {
        match &mut self.core {
            Core::Fractional {
                integral,
                derivative,
            } => Branches {
                proportional: e,
                integral: integral.step(integrand),
                derivative: derivative.step(e),
            },
            Core::Integer(pid) => pid.step_with_integrand(e, integrand),
        }
    }

    /// Back to the state at construction.
    pub fn reset(&mut self) {
        match &mut self.core {
            Core::Fractional {
                integral,
                derivative,
            } => {
                integral.reset();
                derivative.reset();
            }
            Core::Integer(pid) => pid.reset(),
        }
    }
}

/// The FOPIDF law with fixed gains: `step(e)` returns `K_P e + K_I I^λ[e] + K_D F[e]`.
///
/// # Example
/// ```
/// use fractrack_fractional::{FopidfLaw, FopidfOrders, FractionalOperator, Gains, Method, Sampling, Start};
/// let mut law = FopidfLaw::new(FopidfOrders::PAPER, Gains::TABLE_III, Start::Rest, Sampling::new(1e-3)?, Method::Soe)?;
/// let u0 = law.step(1.0);
/// assert!((u0 - 10.0).abs() < 1e-9); // K_P at t = 0: integral and filtered derivative start at 0
/// # Ok::<(), fractrack_fractional::FracError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FopidfLaw {
    core: Fopidf,
    gains: Gains,
}

impl FopidfLaw {
    /// See [`Fopidf::new`]; the gains are checked to be finite.
    pub fn new(
        orders: FopidfOrders,
        gains: Gains,
        start: Start,
        sampling: Sampling,
        method: Method,
    ) -> Result<Self, FracError> {
        let gains = Gains::new(gains.kp, gains.ki, gains.kd)?;
        Ok(Self {
            core: Fopidf::new(orders, start, sampling, method)?,
            gains,
        })
    }

    /// The branch outputs and the combined output of one step.
    #[inline]
    pub fn step_branches(&mut self, e: f64) -> (Branches, f64) {
        let b = self.core.step(e);
        (b, b.combine(&self.gains))
    }
}

impl FractionalOperator for FopidfLaw {
    #[inline]
    fn step(&mut self, e: f64) -> f64 {
        self.step_branches(e).1
    }

    fn reset(&mut self) {
        self.core.reset();
    }
}
