//! `[simulation]`: timing and integrator.

use serde::{Deserialize, Serialize};

use crate::run::{DEFAULT_DIVERGENCE_BOUND, IntegratorChoice};
use fractrack_results::signal::TimeseriesFormat;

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
    /// the time series' file format: `"csv"` (`timeseries.csv`, the default) or `"parquet"`
    /// (`timeseries.parquet`), docs/timeseries.md
    pub timeseries_format: TimeseriesFormat,
    /// how the plant is integrated over one control period (`[simulation.integrator]`,
    /// `kind = "rk4"` with `substeps` (default 1), or `kind = "dopri5"` with the
    /// [`Dopri5Options`](crate::integrate::Dopri5Options) keys)
    #[serde(with = "super::kind")]
    pub integrator: IntegratorChoice,
    /// lift the work budget ([`WORK_BUDGET_SUBSTEPS`](super::WORK_BUDGET_SUBSTEPS) integration
    /// steps, [`WORK_BUDGET_GL`](super::WORK_BUDGET_GL) Grünwald–Letnikov memory terms) that a
    /// scenario is otherwise refused beyond, before any work (default false)
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub allow_expensive: bool,
}

impl Default for SimulationSection {
    fn default() -> Self {
        Self {
            duration: None,
            dt: 0.001,
            divergence_bound: DEFAULT_DIVERGENCE_BOUND,
            output_every: 1,
            timeseries_format: TimeseriesFormat::Csv,
            integrator: IntegratorChoice::default(),
            allow_expensive: false,
        }
    }
}
