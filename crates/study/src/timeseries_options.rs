//! The time-series options a front-end gives every run of a study (`--format`,
//! `--output-every`).

use fractrack_results::signal::TimeseriesFormat;
use fractrack_sim::scenario::Scenario;

/// Time-series options given for every run of a study from outside its files (the command
/// line's `--format` and `--output-every`): each, when set, replaces the run scenario's
/// `simulation.timeseries_format` or `simulation.output_every`. They change what a run writes,
/// never its metrics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TimeseriesOptions {
    /// the time-series file format, or the scenario's own
    pub format: Option<TimeseriesFormat>,
    /// write every K-th control step (and always the last), or the scenario's own
    pub output_every: Option<usize>,
}

impl TimeseriesOptions {
    /// Sets the options that are given on `scenario`.
    pub fn apply(&self, scenario: &mut Scenario) {
        if let Some(format) = self.format {
            scenario.simulation.timeseries_format = format;
        }
        if let Some(k) = self.output_every {
            scenario.simulation.output_every = k;
        }
    }
}
