//! Whole runs with their outputs: what `fractrack run` and `fractrack paper` call.
//!
//! A [`Run`] of a [`BuiltScenario`] goes through the one executor with observers plugged in
//! from outside, each with its [`ObserverMode`]: the metrics ([`MetricsObserver`]), an
//! in-memory recorder of the signals asked for ([`SeriesRecorder`]), the time-series writer
//! ([`CsvWriter`] or [`ParquetWriter`]) when the run goes into a directory, and the caller's
//! own. Into a directory ([`Run::into_dir`]) it writes
//!
//! - `DIR/timeseries.csv`, `DIR/timeseries.parquet` or `DIR/run.mcap` (ROS 2 messages,
//!   [`crate::mcap_writer`]) (`simulation.timeseries_format`, [`TimeseriesFormat`]): [`CLOSED_LOOP_SIGNALS`] for a closed-loop run,
//!   [`OPEN_LOOP_SIGNALS`] for an open-loop one; one row per `simulation.output_every` control
//!   steps and always the last (the other format's file, if an earlier run left one, is
//!   removed: it does not describe this run);
//! - `DIR/metrics.json`: `{"runs": [{"trajectory", "controller", "metrics", "incomplete"?}]}`
//!   ([`metrics_json`]) — only for a run with a reference (closed loop, or open loop with a
//!   `[trajectory]`); a tracker's run under the path protocol adds the path metrics of
//!   docs/trackers.md §3 as top-level keys ([`metrics_json_with_path`]);
//! - `DIR/scenario.toml`: the scenario with every default filled in, which re-runs to
//!   byte-identical outputs.
//!
//! Each file is written through the one atomic writer ([`fractrack_results::writer`]). A run that
//! diverges still writes all three (series and metrics up to the divergence) and reports it in
//! [`RunOutput::termination`] and in the run's `"incomplete"` entry of `metrics.json`.
//!
//! A [`BuiltScenario`] is `Send + Sync` and every run starts from a fresh controller, so runs
//! may go in parallel (rayon) with results independent of the thread count.
//!
//! # Example
//! ```
//! use fractrack_control::Preset;
//! use fractrack_sim::observer::ObserverMode::Every;
//! use fractrack_results::signal::REPORT_SIGNALS;
//! use fractrack_sim::study::{Run, paper_scenario};
//! let mut s = paper_scenario("circle", Preset::FuzzyFopidf).unwrap();
//! s.simulation.duration = Some(0.5);
//! let out = Run::of(&s.build().unwrap()).record(&REPORT_SIGNALS, Every(10)).execute().unwrap();
//! assert!(out.termination.is_finished());
//! assert_eq!(out.series.len(), 51); // every 10th of 500 steps, and the last
//! let m = out.metrics.unwrap();
//! assert!(m.max_error >= 1.0); // the circle starts 1 m from the robot
//! ```

use std::io::Write;
use std::path::Path;

use crate::error::SimError;
use crate::gain_check::{GainCheck, GainWarning};
use crate::mcap_writer::McapWriter;
use crate::observer::SeriesRecorder;
use crate::observer::{
    CsvWriter, MetricsObserver, Moded, Observer, ObserverMode, SchedulerActivity,
};
use crate::parquet_writer::ParquetWriter;
use crate::run::ControlPolicy;
use crate::sample::Sample;
use crate::scenario::{BuiltScenario, ControllerSpec, Scenario, TrajectorySpec};
use crate::termination::{CANCEL_CHECK_EVERY, CancelCheck, Termination};
use crate::trajectory_table::TrajectoryTables;
use fractrack_control::Preset;
use fractrack_results::metric::Metrics;
use fractrack_results::metrics_json::{RunEntry, metrics_json};
use fractrack_results::path_metric::{PathMetrics, metrics_json_with_path};
use fractrack_results::signal::{
    CLOSED_LOOP_SIGNALS, OPEN_LOOP_SIGNALS, Series, Signal, TimeseriesFormat,
};
use fractrack_results::writer::AtomicFile;
use std::sync::atomic::AtomicBool;

/// The paper's five trajectories, in its order (docs/scenarios.md §1).
pub const PAPER_TRAJECTORIES: [&str; 5] = ["line", "l-shape", "sinusoid", "circle", "lemniscate"];

/// The paper's scenario for `trajectory` (one of [`PAPER_TRAJECTORIES`]) and `preset`: every
/// default (Table II robot, slip model, the trajectory's defaults and default duration, the
/// preset's parameters and the built-in scheduler, dt = 1 ms, RK4, no disturbances).
pub fn paper_scenario(trajectory: &str, preset: Preset) -> Result<Scenario, SimError> {
    let spec = TrajectorySpec::named(trajectory).ok_or_else(|| SimError::Build {
        section: "trajectory".to_owned(),
        message: format!(
            "unknown paper trajectory `{trajectory}` (expected one of {})",
            PAPER_TRAJECTORIES.join(", ")
        ),
    })?;
    Ok(Scenario {
        robot: Default::default(),
        trajectory: Some(spec),
        controller: Some(ControllerSpec::preset(preset)),
        tracker: None,
        simulation: Default::default(),
        disturbances: Default::default(),
        limits: Default::default(),
        sensing: Default::default(),
    })
}

/// What one run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// the trajectory's name (`circle`, …), if the run has one
    pub trajectory: Option<String>,
    /// the controller's kind (`fuzzy-fopidf`, …, `open-loop`)
    pub controller: String,
    /// the metrics (`None` without a reference); for an incomplete run, over the samples it has
    pub metrics: Option<Metrics>,
    /// how the run ended: to the end, diverged (its outputs are those of what was computed),
    /// or interrupted by a cancel flag (no file written)
    pub termination: Termination,
    /// the recorded series (empty unless [`Run::record`] asked for one)
    pub series: Series,
    /// number of samples the run computed (`n + 1` when complete)
    pub samples: usize,
    /// `true` if the controller has a gain scheduler and none of its rules fired at any
    /// sample ([`SchedulerActivity::idle`]): the run was a fixed-gain run
    pub scheduler_idle: bool,
    /// the control steps at the torque limit and the path's extent, for the warnings of
    /// [`RunOutput::gain_warnings`] (not in `metrics.json`)
    pub gain_check: GainCheck,
    /// the path metrics (docs/trackers.md §3) of a tracker run under the path protocol
    /// (top-level keys of `metrics.json`)
    pub path: Option<PathMetrics>,
}

impl RunOutput {
    /// The warnings that the run's gains do not suit its robot ([`crate::gain_check`]):
    /// most control steps at the torque limit, or a final error large against the path.
    pub fn gain_warnings(&self) -> Vec<GainWarning> {
        self.gain_check
            .warnings(self.metrics.as_ref().map(|m| m.final_error))
    }

    /// The run's entry of `metrics.json` (`None` without a reference).
    pub fn entry(&self) -> Option<RunEntry> {
        Some(RunEntry {
            trajectory: self.trajectory.clone()?,
            controller: self.controller.clone(),
            metrics: self.metrics,
            incomplete: self.termination.incomplete().map(str::to_owned),
            scheduler_idle: self.scheduler_idle,
        })
    }
}

/// One run of a [`BuiltScenario`] through the executor, in argmin's manner: observers plugged
/// in from outside with their [`ObserverMode`], optionally a [`Series`] recorded in memory,
/// optionally the output files written into a directory, then [`Run::execute`].
///
/// ```
/// use fractrack_control::Preset;
/// use fractrack_sim::observer::{ObserverMode::Every, Recorder};
/// use fractrack_results::signal::{self, REPORT_SIGNALS};
/// use fractrack_sim::study::{Run, paper_scenario};
/// let mut s = paper_scenario("line", Preset::Pid).unwrap();
/// s.simulation.duration = Some(0.1);
/// let built = s.build().unwrap();
/// let dir = tempfile::tempdir().unwrap();
/// let mut every = Recorder::default();
/// let out = Run::of(&built)
///     .observe(&mut every, Every(50))
///     .record(&REPORT_SIGNALS, Every(10))
///     .into_dir(dir.path())
///     .execute()
///     .unwrap();
/// assert_eq!(every.samples.len(), 3); // k = 0, 50, 100
/// assert_eq!(out.series.values(&signal::T).len(), 11);
/// assert!(dir.path().join("timeseries.csv").is_file());
/// ```
pub struct Run<'a> {
    built: &'a BuiltScenario,
    observers: Vec<Moded<&'a mut dyn Observer>>,
    record: Option<(&'a [Signal], ObserverMode)>,
    dir: Option<&'a Path>,
    cancel: Option<&'a AtomicBool>,
    tables: Option<&'a TrajectoryTables>,
    policy: Option<&'a mut dyn ControlPolicy>,
}

impl<'a> Run<'a> {
    /// A run of `built`: nothing observed, nothing recorded, no files (add them with the
    /// methods below).
    pub fn of(built: &'a BuiltScenario) -> Self {
        Self {
            built,
            observers: Vec::new(),
            record: None,
            dir: None,
            cancel: None,
            tables: None,
            policy: None,
        }
    }

    /// Computes the torques with `policy` instead of a fresh copy of the scenario's
    /// controller: a controller elsewhere (the ROS 2 simulated robot's, which asks a
    /// controller node for the kinematic command and runs the scenario's inner loop on it).
    /// The plant, the observers and the files are the scenario's as for any run, so a
    /// policy that computes the scenario's controller's numbers writes the same files.
    #[must_use]
    pub fn controlled_by(mut self, policy: &'a mut dyn ControlPolicy) -> Self {
        self.policy = Some(policy);
        self
    }

    /// Hands the samples `mode` admits to `observer` (a progress bar, a CSV writer, …).
    #[must_use]
    pub fn observe(mut self, observer: &'a mut dyn Observer, mode: ObserverMode) -> Self {
        self.observers.push(Moded {
            inner: observer,
            mode,
        });
        self
    }

    /// Records `signals` at the samples `mode` admits into [`RunOutput::series`].
    #[must_use]
    pub fn record(mut self, signals: &'a [Signal], mode: ObserverMode) -> Self {
        self.record = Some((signals, mode));
        self
    }

    /// Writes the run's files into `dir` (which must exist; see the module docs), every one
    /// atomically through [`fractrack_results::writer`]: the time series of every
    /// `simulation.output_every`-th sample and the last, in `simulation.timeseries_format`,
    /// the metrics, the filled-in scenario.
    #[must_use]
    pub fn into_dir(mut self, dir: &'a Path) -> Self {
        self.dir = Some(dir);
        self
    }

    /// Takes the trajectory's samples from `tables`, shared with the other runs it is handed
    /// to (a study's, a tuning's): the same numbers as a run that tabulates its own.
    #[must_use]
    pub fn tables(mut self, tables: &'a TrajectoryTables) -> Self {
        self.tables = Some(tables);
        self
    }

    /// Stops the run once `flag` is set (looked at every [`CANCEL_CHECK_EVERY`] samples):
    /// it then ends [`Termination::Interrupted`] and writes no file.
    #[must_use]
    pub fn cancel_on(mut self, flag: &'a AtomicBool) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// Runs it. A diverging run is not an error: see [`RunOutput::termination`] (its files are
    /// written too). An I/O error is an `Err` and leaves no file of this run behind.
    pub fn execute(mut self) -> Result<RunOutput, SimError> {
        let built = self.built;
        // every file is opened (and a directory in the way found) before the run
        let files = match self.dir {
            Some(dir) => Some(OutputFiles::create(built, dir)?),
            None => None,
        };
        let mut metrics = MetricsObserver::new(built.dt(), built.steps())?;
        let (signals, mode) = self.record.unwrap_or((&[], ObserverMode::Never));
        let mut series = Moded {
            inner: SeriesRecorder::new(signals),
            mode,
        };
        let mut cancel = self.cancel.map(|flag| Moded {
            inner: CancelCheck(flag),
            mode: ObserverMode::Every(CANCEL_CHECK_EVERY),
        });
        let mut count = Counter(0);
        let mut activity = SchedulerActivity::default();
        let mut gain_check = GainCheck {
            path_tracker: built
                .tracker_policy()
                .is_some_and(|t| !t.follows_time_reference()),
            ..GainCheck::default()
        };
        let (mut timeseries, rest) = match files {
            Some(OutputFiles { timeseries, rest }) => {
                let signals: &'static [Signal] = if built.is_closed_loop() {
                    &CLOSED_LOOP_SIGNALS
                } else {
                    &OPEN_LOOP_SIGNALS
                };
                let writer = match rest.format {
                    TimeseriesFormat::Csv => SeriesFile::Csv(CsvWriter::new(timeseries, signals)),
                    TimeseriesFormat::Parquet => {
                        SeriesFile::Parquet(ParquetWriter::new(timeseries, signals)?)
                    }
                    TimeseriesFormat::Mcap => SeriesFile::Mcap(Box::new(McapWriter::new(
                        timeseries,
                        built,
                        &rest.filled,
                    )?)),
                };
                let writer = Moded {
                    inner: writer,
                    mode: ObserverMode::Every(built.scenario().simulation.output_every),
                };
                (Some(writer), Some(rest))
            }
            None => (None, None),
        };
        let path;
        let result = {
            let mut observers: Vec<&mut dyn Observer> =
                vec![&mut metrics, &mut count, &mut activity, &mut gain_check];
            if series.mode != ObserverMode::Never {
                observers.push(&mut series);
            }
            if let Some(timeseries) = &mut timeseries {
                observers.push(timeseries);
            }
            for o in self.observers.iter_mut() {
                observers.push(o);
            }
            if let Some(c) = &mut cancel {
                observers.push(c);
            }
            let mut own;
            let policy: &mut dyn ControlPolicy = match self.policy.take() {
                Some(policy) => policy,
                None => {
                    own = built.controller_with(self.tables)?;
                    own.as_mut()
                }
            };
            let result = built.simulation.run(policy, &mut observers);
            path = policy.path_metrics();
            result
        };
        let termination = match result {
            Ok(_) => Termination::Finished,
            Err(SimError::Interrupted { time }) => Termination::Interrupted { time },
            Err(e) if e.is_divergence() => Termination::Diverged {
                time: e.time().unwrap_or(f64::NAN),
                reason: e.to_string(),
            },
            Err(e) => return Err(e),
        };
        let interrupted = matches!(termination, Termination::Interrupted { .. });
        let out = RunOutput {
            trajectory: built.trajectory_name().map(str::to_owned),
            controller: built.controller_name().to_owned(),
            metrics: if built.has_reference() {
                metrics.metrics()
            } else {
                None
            },
            termination,
            series: series.inner.series,
            samples: count.0,
            scheduler_idle: activity.idle(),
            gain_check,
            path,
        };
        if interrupted {
            // the temporaries are dropped (removed): no file of an interrupted run
            return Ok(out);
        }
        if let (Some(timeseries), Some(rest)) = (timeseries, rest) {
            let RestFiles {
                mut scenario,
                metrics: metrics_file,
                dir,
                filled,
                format,
            } = rest;
            scenario.write_all(filled.as_bytes())?;
            let entry = out.entry();
            let (metrics_file, metrics_text) = match (entry, metrics_file) {
                (Some(entry), Some(mut f)) => {
                    let runs = std::slice::from_ref(&entry);
                    let text = match &out.path {
                        Some(p) => metrics_json_with_path(runs, p),
                        None => metrics_json(runs),
                    };
                    f.write_all(text.as_bytes())?;
                    (Some(f), Some(text))
                }
                _ => (None, None),
            };
            timeseries
                .inner
                .into_file(metrics_text.as_deref())?
                .commit()?;
            scenario.commit()?;
            // an earlier run's files that do not describe this run (the other format's time
            // series; metrics.json of a run without a reference): only a file fractrack wrote
            // is removed (fractrack_results::manifest)
            for stale in other_formats(format) {
                fractrack_results::manifest::remove_if_ours(&dir.join(stale.file_name()))?;
            }
            match metrics_file {
                Some(f) => f.commit()?,
                None => {
                    fractrack_results::manifest::remove_if_ours(&dir.join(METRICS_FILE))?;
                }
            }
        }
        Ok(out)
    }
}

/// The files of a run into a directory, open under their temporaries (the time series, and
/// the rest, written after the run).
struct OutputFiles<'a> {
    timeseries: AtomicFile,
    rest: RestFiles<'a>,
}

struct RestFiles<'a> {
    scenario: AtomicFile,
    metrics: Option<AtomicFile>,
    dir: &'a Path,
    /// the filled-in scenario's TOML
    filled: String,
    /// the time series' format
    format: TimeseriesFormat,
}

/// The time-series file being written, in its format.
enum SeriesFile {
    Csv(CsvWriter<AtomicFile>),
    Parquet(ParquetWriter<AtomicFile>),
    /// boxed: the MCAP writer holds its chunk's state
    Mcap(Box<McapWriter<AtomicFile>>),
}

impl SeriesFile {
    /// The complete file, ready to commit; an MCAP file attaches `metrics_json` (the run's
    /// `metrics.json`, if it has one).
    fn into_file(self, metrics_json: Option<&str>) -> Result<AtomicFile, SimError> {
        match self {
            SeriesFile::Csv(w) => Ok(w.into_inner()),
            SeriesFile::Parquet(w) => w.into_inner(),
            SeriesFile::Mcap(w) => w.into_inner(metrics_json),
        }
    }
}

impl Observer for SeriesFile {
    #[inline]
    fn observe(&mut self, sample: &Sample) -> Result<(), SimError> {
        match self {
            SeriesFile::Csv(w) => w.observe(sample),
            SeriesFile::Parquet(w) => w.observe(sample),
            SeriesFile::Mcap(w) => w.observe(sample),
        }
    }
    fn finish(&mut self) -> Result<(), SimError> {
        match self {
            SeriesFile::Csv(w) => w.finish(),
            SeriesFile::Parquet(w) => w.finish(),
            SeriesFile::Mcap(w) => w.finish(),
        }
    }
}

/// The formats other than `format`.
fn other_formats(format: TimeseriesFormat) -> impl Iterator<Item = TimeseriesFormat> {
    TimeseriesFormat::ALL
        .into_iter()
        .filter(move |f| *f != format)
}

impl<'a> OutputFiles<'a> {
    fn create(built: &BuiltScenario, dir: &'a Path) -> Result<Self, SimError> {
        let format = built.scenario().simulation.timeseries_format;
        // files removed after this run (they do not describe it): refuse now, before any
        // work, if one is not fractrack's
        let removed = |name: &str| fractrack_results::manifest::ensure_replaceable(&dir.join(name));
        for stale in other_formats(format) {
            removed(stale.file_name())?;
        }
        Ok(Self {
            timeseries: AtomicFile::create(&dir.join(format.file_name()))?,
            rest: RestFiles {
                scenario: AtomicFile::create(&dir.join(SCENARIO_FILE))?,
                metrics: if built.has_reference() {
                    Some(AtomicFile::create(&dir.join(METRICS_FILE))?)
                } else {
                    removed(METRICS_FILE)?;
                    None
                },
                dir,
                filled: built.filled_toml()?,
                format,
            },
        })
    }
}

struct Counter(usize);

impl Observer for Counter {
    fn observe(&mut self, _s: &Sample) -> Result<(), SimError> {
        self.0 += 1;
        Ok(())
    }
}

/// The file names a run into a directory writes: the time series in CSV (in Parquet,
/// `timeseries.parquet`: [`TimeseriesFormat::file_name`]).
pub const TIMESERIES_FILE: &str = TimeseriesFormat::Csv.file_name();
/// See [`TIMESERIES_FILE`].
pub const METRICS_FILE: &str = "metrics.json";
/// See [`TIMESERIES_FILE`].
pub const SCENARIO_FILE: &str = "scenario.toml";

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send_sync<T: Send + Sync>() {}

    #[test]
    fn built_scenarios_and_outputs_are_send() {
        assert_send_sync::<BuiltScenario>();
        assert_send_sync::<RunOutput>();
    }

    #[test]
    fn unknown_paper_trajectory_is_named() {
        let e = paper_scenario("spiral", Preset::Pid)
            .unwrap_err()
            .to_string();
        assert!(e.contains("spiral") && e.contains("lemniscate"), "{e}");
    }
}
