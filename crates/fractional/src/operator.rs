//! The operator trait, what an operator computes ([`OperatorSpec`]), how ([`Method`]), and the
//! run-time dispatch over the methods ([`FracOperator`], no `Box<dyn>`).

use crate::error::{FracError, check_order, check_positive};
use crate::oustaloup::{OustaloupBand, OustaloupOperator};
use crate::sampling::Sampling;
use crate::soe::SoeOperator;

#[cfg(feature = "alloc")]
use crate::grunwald::GlOperator;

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

/// How an operator is realised. With the `serde` feature it writes itself as the flat keys of
/// a scenario's `[controller]`: `method = "oustaloup"` ([`Method::name`]) beside the band's
/// `oustaloup_order`, `oustaloup_low`, `oustaloup_high`, or `method = "gl-short"` beside
/// `gl_memory` (reading that form needs `alloc` too).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(all(feature = "serde", feature = "alloc"), derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(tag = "method", rename_all = "kebab-case"))]
pub enum Method {
    /// Sum-of-exponentials history with a quadratic rule on the newest interval (default;
    /// fixed-size state, relative error ≲ 1e-8 on smooth inputs).
    #[default]
    Soe,
    /// Oustaloup's recursive approximation of `s^γ` on a frequency band, as a parallel sum of
    /// first-order sections (parity with MATLAB/FOMCON; ~1e-2).
    Oustaloup(OustaloupBand),
    /// Grünwald–Letnikov with the full memory of the run (`ceil(horizon/dt) + 1` samples,
    /// O(k) per step). Through [`FracOperator`] it needs the `alloc` feature (memory allocated
    /// at construction); without it, use [`crate::GlOperator::with_buffer`].
    Gl,
    /// Grünwald–Letnikov with a short memory of `memory` samples (as [`Method::Gl`]).
    GlShort {
        /// memory length L, samples (≥ 1)
        #[cfg_attr(feature = "serde", serde(rename = "gl_memory"))]
        memory: usize,
    },
}

impl Method {
    /// The method's name as the CLI spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Soe => "soe",
            Method::Oustaloup(_) => "oustaloup",
            Method::Gl => "gl",
            Method::GlShort { .. } => "gl-short",
        }
    }
}

/// An operator chosen at run time (by spec and method), dispatched without `Box<dyn>`.
///
/// # Example
/// ```
/// use fractrack_fractional::{FracOperator, FractionalOperator, Method, OperatorSpec, Sampling, Start};
/// let spec = OperatorSpec::Derivative { order: 0.5, start: Start::Rest };
/// let mut op = FracOperator::new(spec, Sampling::new(1e-3)?, Method::Soe)?;
/// // D^0.5 t = t^0.5 / Γ(1.5)
/// let mut y = 0.0;
/// for k in 0..=1000 {
///     y = op.step(k as f64 * 1e-3);
/// }
/// assert!((y - 1.0 / libm::tgamma(1.5)).abs() < 1e-8);
/// # Ok::<(), fractrack_fractional::FracError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum FracOperator {
    /// [`Method::Soe`]
    Soe(SoeOperator),
    /// [`Method::Oustaloup`]
    Oustaloup(OustaloupOperator),
    /// [`Method::Gl`] and [`Method::GlShort`]
    #[cfg(feature = "alloc")]
    Gl(GlOperator<alloc::vec::Vec<f64>>),
}

impl FracOperator {
    /// Builds `spec` with `method` for `sampling`; every parameter is checked here.
    pub fn new(spec: OperatorSpec, sampling: Sampling, method: Method) -> Result<Self, FracError> {
        match method {
            Method::Soe => Ok(FracOperator::Soe(SoeOperator::new(spec, sampling)?)),
            Method::Oustaloup(band) => Ok(FracOperator::Oustaloup(OustaloupOperator::new(
                spec, sampling, band,
            )?)),
            #[cfg(feature = "alloc")]
            Method::Gl => Ok(FracOperator::Gl(GlOperator::new(spec, sampling, None)?)),
            #[cfg(feature = "alloc")]
            Method::GlShort { memory } => Ok(FracOperator::Gl(GlOperator::new(
                spec,
                sampling,
                Some(memory),
            )?)),
            #[cfg(not(feature = "alloc"))]
            Method::Gl | Method::GlShort { .. } => {
                spec.validated()?;
                Err(FracError::Unavailable {
                    method: method.name(),
                    feature: "alloc",
                })
            }
        }
    }

    /// `I^λ` with `method`.
    pub fn integral(order: f64, sampling: Sampling, method: Method) -> Result<Self, FracError> {
        Self::new(OperatorSpec::Integral { order }, sampling, method)
    }

    /// `D^μ` with `method`.
    pub fn derivative(
        order: f64,
        start: Start,
        sampling: Sampling,
        method: Method,
    ) -> Result<Self, FracError> {
        Self::new(OperatorSpec::Derivative { order, start }, sampling, method)
    }

    /// `N/(s^λf + N)` with `method`.
    pub fn filter(
        order: f64,
        n: f64,
        sampling: Sampling,
        method: Method,
    ) -> Result<Self, FracError> {
        Self::new(OperatorSpec::Filter { order, n }, sampling, method)
    }
}

impl FractionalOperator for FracOperator {
    #[inline]
    fn step(&mut self, u: f64) -> f64 {
        match self {
            FracOperator::Soe(op) => op.step(u),
            FracOperator::Oustaloup(op) => op.step(u),
            #[cfg(feature = "alloc")]
            FracOperator::Gl(op) => op.step(u),
        }
    }

    fn reset(&mut self) {
        match self {
            FracOperator::Soe(op) => op.reset(),
            FracOperator::Oustaloup(op) => op.reset(),
            #[cfg(feature = "alloc")]
            FracOperator::Gl(op) => op.reset(),
        }
    }
}

impl FractionalOperator for SoeOperator {
    #[inline]
    fn step(&mut self, u: f64) -> f64 {
        SoeOperator::step(self, u)
    }
    fn reset(&mut self) {
        SoeOperator::reset(self)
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
