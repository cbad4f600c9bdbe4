//! One run of a study through the run API (`fractrack_sim::study::Run`), as a [`RunRecord`],
//! and the representative runs' time series of a finished study: what `fractrack study` and
//! the Python package's `fractrack.study` run.

use std::fs;
use std::path::{Path, PathBuf};

use fractrack_results::metric::{METRICS, Metric};
use fractrack_results::study_metric;
use std::sync::atomic::AtomicBool;

use fractrack_sim::SimError;
use fractrack_sim::scenario::BuiltScenario;
use fractrack_sim::study::{Run, RunOutput};
use fractrack_sim::termination::Termination;
use fractrack_sim::trajectory_table::TrajectoryTables;

use crate::aggregate::StudyStats;
use crate::error::StudyError;
use crate::plan::{Plan, RunSpec};
use crate::scenario_api;

mod lagged;
use crate::record::RunRecord;
use crate::study_file::Timeseries;
pub use crate::timeseries_options::TimeseriesOptions;
use fractrack_results::study::Status;
use fractrack_results::writer::WriteError;

/// Builds a run's scenario with the time-series options `ts`; the error is the run's failure
/// message.
pub fn build(spec: &RunSpec, ts: &TimeseriesOptions) -> Result<BuiltScenario, String> {
    let mut scenario = spec.parse().map_err(|e| e.to_string())?;
    ts.apply(&mut scenario);
    scenario.build().map_err(|e| e.to_string())
}

/// The record of a run from its outcome; `None` for a run a cancel flag interrupted (it is
/// not recorded: a resumed study runs it again).
pub fn record(spec: &RunSpec, out: Result<RunOutput, String>) -> Option<RunRecord> {
    Some(match out {
        Err(message) => RunRecord {
            run: spec.run,
            status: Status::Failed,
            metrics: vec![None; METRICS.len()],
            message,
            scheduler_idle: false,
            gain_warnings: Vec::new(),
        },
        Ok(out) => {
            let values = |m: &Metric| out.metrics.as_ref().and_then(|x| m.of(x));
            let gain_warnings = out.gain_warnings().iter().map(|w| w.kind()).collect();
            let (status, message) = match out.termination {
                Termination::Finished => (Status::Ok, String::new()),
                Termination::Diverged { reason, .. } => (Status::Diverged, reason),
                Termination::Interrupted { .. } => return None,
            };
            let mut metrics: Vec<Option<f64>> = METRICS.iter().map(values).collect();
            if let Some(path) = &out.path {
                metrics.extend(study_metric::path_values(Some(path)));
            }
            RunRecord {
                run: spec.run,
                status,
                metrics,
                message,
                scheduler_idle: out.scheduler_idle,
                gain_warnings,
            }
        }
    })
}

/// How a study runs each run: the trajectory tables its runs share, and the cancel flag that
/// stops them (a run it stops is not recorded).
#[derive(Debug, Clone, Copy, Default)]
pub struct RunContext<'a> {
    /// the study's trajectory tables, shared by its runs
    pub tables: Option<&'a TrajectoryTables>,
    /// once set, stops the runs
    pub cancel: Option<&'a AtomicBool>,
}

/// Runs `spec`: in memory (metrics only) without `dir`, with the full outputs of `fractrack
/// run` in `dir` (created, time series as `ts` says) with it; `cx.cancel`, once set, stops
/// the run, which is then not recorded (`Ok(None)`).
///
/// A run is `failed` only for what the run itself did (a scenario that cannot be built, an
/// error of the simulation). Outputs that cannot be written — a full disk, a directory in the
/// way — are the study's error ([`StudyError::RunOutput`], naming the file and the operating
/// system's error): the run is not recorded, so that `--resume` runs it again once the cause
/// is gone.
pub fn run_record(
    spec: &RunSpec,
    dir: Option<&Path>,
    cx: RunContext<'_>,
    ts: &TimeseriesOptions,
) -> Result<Option<RunRecord>, StudyError> {
    let mut scenario = match spec.parse() {
        Ok(s) => s,
        Err(e) => return Ok(record(spec, Err(e.to_string()))),
    };
    ts.apply(&mut scenario);
    if scenario_api::is_lagged(&scenario) {
        return lagged::run_record(spec, &scenario, dir, cx);
    }
    let built = match scenario.build() {
        Ok(b) => b,
        Err(e) => return Ok(record(spec, Err(e.to_string()))),
    };
    let mut run = Run::of(&built);
    if let Some(tables) = cx.tables {
        run = run.tables(tables);
    }
    if let Some(flag) = cx.cancel {
        run = run.cancel_on(flag);
    }
    if let Some(dir) = dir {
        fs::create_dir_all(dir).map_err(|source| StudyError::RunOutput {
            run: spec.run,
            source: Box::new(SimError::from(WriteError::new(dir, source))),
        })?;
        run = run.into_dir(dir);
    }
    match run.execute() {
        Err(source @ SimError::Output(_)) => Err(StudyError::RunOutput {
            run: spec.run,
            source: Box::new(source),
        }),
        out => Ok(record(spec, out.map_err(|e| e.to_string()))),
    }
}

/// One run in memory (metrics only).
pub fn run_metrics(spec: &RunSpec) -> RunRecord {
    match run_record(
        spec,
        None,
        RunContext::default(),
        &TimeseriesOptions::default(),
    ) {
        Ok(Some(r)) => r,
        Ok(None) => unreachable_interrupt(spec),
        // a run in memory writes nothing; an error is the run's
        Err(e) => record(spec, Err(e.to_string())).unwrap_or_else(|| unreachable_interrupt(spec)),
    }
}

/// One run with the full outputs of `fractrack run` in `dir`, time series as `ts` says; an
/// output that cannot be written is an error ([`run_record`]).
pub fn run_full(
    spec: &RunSpec,
    dir: &Path,
    ts: &TimeseriesOptions,
) -> Result<RunRecord, StudyError> {
    Ok(run_record(spec, Some(dir), RunContext::default(), ts)?
        .unwrap_or_else(|| unreachable_interrupt(spec)))
}

/// The record of a run without a cancel flag that says it was interrupted (it cannot be):
/// a failed run, so that nothing panics.
fn unreachable_interrupt(spec: &RunSpec) -> RunRecord {
    RunRecord {
        run: spec.run,
        status: Status::Failed,
        metrics: vec![None; METRICS.len()],
        message: "interrupted without a cancel flag".to_owned(),
        scheduler_idle: false,
        gain_warnings: Vec::new(),
    }
}

/// Where run `run`'s outputs go in a study directory: `DIR/runs/K`.
pub fn run_dir(out: &Path, run: u64) -> PathBuf {
    out.join("runs").join(run.to_string())
}

/// The statistics (`summary.csv`, `ranking.csv`) of a complete study directory and, when
/// `[study] timeseries = "representative"`, the representative runs' outputs under
/// `DIR/runs/K/` (time series as `ts` says), in parallel on the current rayon pool.
pub fn finish<'p>(
    plan: &'p Plan,
    out: &Path,
    ts: &TimeseriesOptions,
) -> Result<StudyStats<'p>, StudyError> {
    let stats = crate::output::finalize(plan, out)?;
    if plan.study().timeseries == Timeseries::Representative {
        use rayon::prelude::*;
        let reps: Vec<u64> = stats.representative().iter().flatten().copied().collect();
        reps.par_iter()
            .try_for_each(|&k| -> Result<(), StudyError> {
                let spec = plan.run(k).ok_or_else(|| StudyError::Representative {
                    run: k,
                    message: "not a run of the study".to_owned(),
                })?;
                let r = run_full(&spec, &run_dir(out, k), ts)?;
                if r.status == Status::Ok {
                    Ok(())
                } else {
                    Err(StudyError::Representative {
                        run: k,
                        message: r.message,
                    })
                }
            })?;
    }
    Ok(stats)
}
