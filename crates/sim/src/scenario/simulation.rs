//! `[simulation]`: timing and integrator.

use serde::{Deserialize, Serialize};

use super::kind::{split_kind, variant};
use crate::integrate::Dopri5Options;
use crate::run::{DEFAULT_DIVERGENCE_BOUND, IntegratorChoice};

/// `[simulation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationSection {
    /// run length `T`, s (required unless a trajectory gives a default)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// control period `dt_c` (zero-order hold), s; default 0.001
    pub dt: f64,
    /// a run whose position error exceeds this stops as diverged, m (default 100)
    pub divergence_bound: f64,
    /// write every `output_every`-th sample to the time series (and always the last); 1 =
    /// every control step (default)
    pub output_every: usize,
    /// how the plant is integrated over one control period
    pub integrator: IntegratorSpec,
}

impl Default for SimulationSection {
    fn default() -> Self {
        Self {
            duration: None,
            dt: 0.001,
            divergence_bound: DEFAULT_DIVERGENCE_BOUND,
            output_every: 1,
            integrator: IntegratorSpec::default(),
        }
    }
}

fn one() -> usize {
    1
}
fn d_rtol() -> f64 {
    Dopri5Options::default().rtol
}
fn d_atol() -> f64 {
    Dopri5Options::default().atol
}
fn d_hmin() -> f64 {
    Dopri5Options::default().h_min
}
fn d_hmax() -> f64 {
    Dopri5Options::default().h_max
}
fn d_maxsteps() -> usize {
    Dopri5Options::default().max_steps
}

/// `[simulation.integrator]`, tagged by `kind`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum IntegratorSpec {
    /// fixed-step RK4
    Rk4(Rk4Spec),
    /// adaptive Dormand–Prince 5(4)
    Dopri5(Dopri5Spec),
}

/// `kind = "rk4"`: fixed-step RK4 with `substeps` steps per control period.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rk4Spec {
    /// steps per control period (default 1)
    #[serde(default = "one")]
    pub substeps: usize,
}

/// `kind = "dopri5"`: adaptive Dormand–Prince 5(4), see [`Dopri5Options`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dopri5Spec {
    /// relative tolerance (default 1e-9)
    #[serde(default = "d_rtol")]
    pub rtol: f64,
    /// absolute tolerance (default 1e-12)
    #[serde(default = "d_atol")]
    pub atol: f64,
    /// smallest step, s (default 1e-12)
    #[serde(default = "d_hmin")]
    pub h_min: f64,
    /// largest step, s (default 0.1)
    #[serde(default = "d_hmax")]
    pub h_max: f64,
    /// step budget per control period (default 1e6)
    #[serde(default = "d_maxsteps")]
    pub max_steps: usize,
}

impl<'de> Deserialize<'de> for IntegratorSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (kind, rest) = split_kind(d)?;
        let section = "simulation.integrator";
        match kind.as_str() {
            "rk4" => Ok(IntegratorSpec::Rk4(variant(rest, section)?)),
            "dopri5" => Ok(IntegratorSpec::Dopri5(variant(rest, section)?)),
            other => Err(serde::de::Error::unknown_variant(other, &["rk4", "dopri5"])),
        }
    }
}

impl Default for IntegratorSpec {
    fn default() -> Self {
        IntegratorSpec::Rk4(Rk4Spec { substeps: 1 })
    }
}

impl IntegratorSpec {
    /// The executor's integrator choice.
    pub fn choice(&self) -> IntegratorChoice {
        match *self {
            IntegratorSpec::Rk4(Rk4Spec { substeps }) => IntegratorChoice::Rk4 { substeps },
            IntegratorSpec::Dopri5(Dopri5Spec {
                rtol,
                atol,
                h_min,
                h_max,
                max_steps,
            }) => IntegratorChoice::Dopri5(Dopri5Options {
                rtol,
                atol,
                h_min,
                h_max,
                max_steps,
            }),
        }
    }
}
