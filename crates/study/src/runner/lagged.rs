//! A lagged-unicycle run of a study (docs/trackers.md §2, §6): built and run as `fractrack
//! run` builds and runs it ([`Scenario::build_tracker_run`]), its files (with a directory) the
//! ones `fractrack run` writes — `timeseries.csv` or `run.mcap`, `metrics.json` with the path
//! metrics, `scenario.toml` — and its record the nine path metrics after 13 empty run metrics
//! (the lagged unicycle has no reference trajectory and no torques).
//!
//! A tracker fault ends the run early: it is `diverged` (its metrics are those of what was
//! computed, and count as failed), the message naming the fault and its time.

use std::path::Path;

use fractrack_results::metric::METRICS;
use fractrack_results::signal::TimeseriesFormat;
use fractrack_results::study::Status;
use fractrack_results::study_metric;
use fractrack_results::writer::WriteError;
use fractrack_sim::SimError;
use fractrack_sim::scenario::Scenario;

use super::{RunContext, record};
use crate::error::StudyError;
use crate::plan::RunSpec;
use crate::record::RunRecord;

/// Runs `scenario` (a lagged unicycle) for `spec`: its record, `None` when the cancel flag was
/// set before it started (it is not recorded), an error when its outputs cannot be written.
pub(super) fn run_record(
    spec: &RunSpec,
    scenario: &Scenario,
    dir: Option<&Path>,
    cx: RunContext<'_>,
) -> Result<Option<RunRecord>, StudyError> {
    if cx
        .cancel
        .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
    {
        return Ok(None);
    }
    let built = match scenario.build_tracker_run() {
        Ok(b) => b,
        Err(e) => return Ok(record(spec, Err(e.to_string()))),
    };
    let out = match built.execute() {
        Ok(o) => o,
        Err(e) => return Ok(record(spec, Err(e.to_string()))),
    };
    let output_error = |source: SimError| StudyError::RunOutput {
        run: spec.run,
        source: Box::new(source),
    };
    if let Some(dir) = dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| output_error(SimError::from(WriteError::new(dir, e))))?;
        if scenario.simulation.timeseries_format == TimeseriesFormat::Mcap {
            fractrack_sim::mcap_tracker::write_run_mcap(&built, &out, dir)
        } else {
            fractrack_sim::tracking::output::write_run(&built, &out, dir)
        }
        .map_err(output_error)?;
    }
    let (status, message) = match out.fault {
        None => (Status::Ok, String::new()),
        Some((time, fault)) => (
            Status::Diverged,
            SimError::TrackerFailed { time, fault }.to_string(),
        ),
    };
    let mut metrics = vec![None; METRICS.len()];
    metrics.extend(study_metric::path_values(out.metrics.as_ref()));
    Ok(Some(RunRecord {
        run: spec.run,
        status,
        metrics,
        message,
        scheduler_idle: false,
        gain_warnings: Vec::new(),
    }))
}
