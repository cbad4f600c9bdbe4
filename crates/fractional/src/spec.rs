//! The operator trait ([`FractionalOperator`]), what an operator computes ([`OperatorSpec`]),
//! how a derivative treats the input at t = 0 ([`Start`]), and the input offset of the bumpless
//! start (`Offset`): shared by every realisation (SOE, Oustaloup, Grünwald–Letnikov) and by the
//! run-time dispatch over them.

use crate::error::{FracError, check_order, check_positive};

/// A causal linear operator stepped at a fixed sampling period given at construction.
///
/// `step` takes the input sample `u(t_k)` (in the caller's unit) and returns the output
/// `y(t_k)` at the same instant; the k-th call is t_k = k·dt, the first call t = 0. Zero initial
/// history: the input is taken as 0 before t = 0.
pub trait FractionalOperator {
    /// One sample in, one sample out. Never allocates, never panics, bounded time. A non-finite
    /// input makes the state non-finite until [`FractionalOperator::reset`].
    fn step(&mut self, u: f64) -> f64;
    /// Back to the state at construction (t = 0, zero history).
    fn reset(&mut self);
}

/// How a derivative-type operator treats the input's value at t = 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Start {
    /// Zero initial history (Riemann–Liouville, transfer-function semantics): a first sample
    /// u(0) ≠ 0 is a step at t = 0, which a derivative answers with `u(0) t^{−μ}/Γ(1−μ)`.
    /// At t = 0 itself, where that is infinite, the SOE method outputs its average over the
    /// first interval, `u(0) dt^{−μ}/Γ(2−μ)` (Grünwald–Letnikov: `u(0) dt^{−μ}`); a kernel that
    /// is finite at 0+ (the derivative branch with λf ≥ μ) outputs its value there.
    #[default]
    Rest,
    /// Bumpless (Caputo-like): the history is the first sample, i.e. the operator acts on
    /// `u(t) − u(0)`.
    Bumpless,
}

/// What an operator computes. Orders must lie in (0, 1], `n` must be finite and > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OperatorSpec {
    /// Fractional integral `I^λ = s^{−λ}`.
    Integral {
        /// order λ
        order: f64,
    },
    /// Fractional derivative `D^μ = s^μ`.
    Derivative {
        /// order μ
        order: f64,
        /// zero history or bumpless
        start: Start,
    },
    /// Fractional low-pass filter `N/(s^λf + N)`, i.e. `D^λf y + N y = N w`.
    Filter {
        /// order λf
        order: f64,
        /// filter coefficient N, s^−λf
        n: f64,
    },
    /// The FOPIDF derivative branch `s^μ · N/(s^λf + N)`.
    FilteredDerivative {
        /// derivative order μ
        mu: f64,
        /// filter order λf
        lambda_f: f64,
        /// filter coefficient N, s^−λf
        n: f64,
        /// zero history or bumpless
        start: Start,
    },
}

impl OperatorSpec {
    /// Checks every parameter (orders in (0, 1], N finite and > 0).
    pub fn validated(self) -> Result<Self, FracError> {
        match self {
            OperatorSpec::Integral { order } => {
                check_order("lambda", order)?;
            }
            OperatorSpec::Derivative { order, .. } => {
                check_order("mu", order)?;
            }
            OperatorSpec::Filter { order, n } => {
                check_order("lambda_f", order)?;
                check_positive("n", n)?;
            }
            OperatorSpec::FilteredDerivative {
                mu, lambda_f, n, ..
            } => {
                check_order("mu", mu)?;
                check_order("lambda_f", lambda_f)?;
                check_positive("n", n)?;
            }
        }
        Ok(self)
    }

    /// Whether the operator differentiates (and so has a [`Start`]).
    pub fn start(&self) -> Option<Start> {
        match *self {
            OperatorSpec::Derivative { start, .. }
            | OperatorSpec::FilteredDerivative { start, .. } => Some(start),
            _ => None,
        }
    }
}

/// Input offset for the bumpless start of value-driven realisations (u − u(0)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Offset {
    enabled: bool,
    started: bool,
    u0: f64,
}

impl Offset {
    pub(crate) fn new(start: Option<Start>) -> Self {
        Self {
            enabled: start == Some(Start::Bumpless),
            started: false,
            u0: 0.0,
        }
    }

    #[inline]
    pub(crate) fn apply(&mut self, u: f64) -> f64 {
        if !self.enabled {
            return u;
        }
        if !self.started {
            self.started = true;
            self.u0 = u;
        }
        u - self.u0
    }

    pub(crate) fn reset(&mut self) {
        self.started = false;
        self.u0 = 0.0;
    }
}
