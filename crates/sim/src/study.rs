//! Whole runs with their outputs: what `fractrack run` and `fractrack paper` call.
//!
//! A run of a [`BuiltScenario`] goes through the one executor with three observers plugged in
//! from outside: the time-series writer ([`CsvWriter`]), the metrics ([`MetricsObserver`]) and
//! an in-memory recorder of the series a report needs ([`SeriesRecorder`]). [`run_to_dir`]
//! writes
//!
//! - `DIR/timeseries.csv`: [`CLOSED_LOOP_COLUMNS`](crate::observer::CLOSED_LOOP_COLUMNS) for a
//!   closed-loop run, [`CSV_COLUMNS`](crate::observer::CSV_COLUMNS) for an open-loop one; one
//!   row per `simulation.output_every` control steps and always the last;
//! - `DIR/metrics.json`: `{"runs": [{"trajectory", "controller", "metrics", "incomplete"?}]}`
//!   ([`metrics_json`]) — only for a run with a reference (closed loop, or open loop with a
//!   `[trajectory]`);
//! - `DIR/scenario.toml`: the scenario with every default filled in, which re-runs to
//!   byte-identical outputs.
//!
//! Each file is written under a temporary name in `DIR` and renamed into place. A run that
//! diverges still writes all three (series and metrics up to the divergence) and reports it in
//! [`RunOutput::incomplete`] and in the run's `"incomplete"` entry of `metrics.json`.
//!
//! A [`BuiltScenario`] is `Send + Sync` and every run starts from a fresh controller, so runs
//! may go in parallel (rayon) with results independent of the thread count.
//!
//! # Example
//! ```
//! use fractrack_control::Preset;
//! use fractrack_sim::study::{paper_scenario, run};
//! let mut s = paper_scenario("circle", Preset::FuzzyFopidf).unwrap();
//! s.simulation.duration = Some(0.5);
//! let out = run(&s.build().unwrap(), 10).unwrap();
//! assert!(out.incomplete.is_none());
//! assert_eq!(out.series.t.len(), 51); // every 10th of 500 steps, and the last
//! let m = out.metrics.unwrap();
//! assert!(m.max_error >= 1.0); // the circle starts 1 m from the robot
//! ```

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use fractrack_control::Preset;
use serde::Serialize;

use crate::error::SimError;
use crate::metrics::Metrics;
use crate::observer::{CsvLayout, CsvWriter, MetricsObserver, Observer};
use crate::run::Sample;
use crate::scenario::{BuiltScenario, ControllerSpec, Scenario, TrajectorySpec};

/// The paper's five trajectories, in its order (scenarios.md §1).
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
        controller: ControllerSpec::preset(preset),
        simulation: Default::default(),
        disturbances: Default::default(),
    })
}

/// The sampled signals of a run that a report needs (one entry per recorded sample; the
/// recorded samples are every `every`-th and the last). `x, y` are the tracked point's true
/// position; the gains are those the controller used (constant for the fixed-gain presets,
/// NaN for open loop).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Series {
    /// sample times, s
    pub t: Vec<f64>,
    /// reference x, m
    pub x_d: Vec<f64>,
    /// reference y, m
    pub y_d: Vec<f64>,
    /// tracked point's x, m
    pub x: Vec<f64>,
    /// tracked point's y, m
    pub y: Vec<f64>,
    /// right-wheel torque, N·m
    pub tau_r: Vec<f64>,
    /// left-wheel torque, N·m
    pub tau_l: Vec<f64>,
    /// proportional gain K_P
    pub k_p: Vec<f64>,
    /// integral gain K_I
    pub k_i: Vec<f64>,
    /// derivative gain K_D
    pub k_d: Vec<f64>,
    /// metrics' position error e, m
    pub e: Vec<f64>,
    /// heading φ of P0 (true, unwrapped), rad
    pub phi: Vec<f64>,
    /// velocity error `e_v = v_ref − v` the controller saw, m/s (NaN for open loop)
    pub e_v: Vec<f64>,
    /// yaw-rate error `e_ω = ω_ref − ω` the controller saw, rad/s (NaN for open loop)
    pub e_omega: Vec<f64>,
}

/// Records a [`Series`] in memory, every `every`-th sample and the last (`every = 0`: none).
#[derive(Debug, Clone, Default)]
pub struct SeriesRecorder {
    every: usize,
    /// what has been recorded
    pub series: Series,
}

impl SeriesRecorder {
    /// A recorder of every `every`-th sample (0: records nothing).
    pub fn new(every: usize) -> Self {
        Self {
            every,
            series: Series::default(),
        }
    }
}

impl Observer for SeriesRecorder {
    fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
        if self.every == 0 || (s.k % self.every != 0 && !s.last) {
            return Ok(());
        }
        let nan = f64::NAN;
        let r = s.telemetry.map(|t| t.reference);
        let g = s.telemetry.and_then(|t| t.control).map(|c| c.gains);
        let p = s.tracked();
        let z = &mut self.series;
        z.t.push(s.t);
        z.x_d.push(r.map_or(nan, |r| r.x));
        z.y_d.push(r.map_or(nan, |r| r.y));
        z.x.push(p.x);
        z.y.push(p.y);
        z.tau_r.push(s.torques.right);
        z.tau_l.push(s.torques.left);
        z.k_p.push(g.map_or(nan, |g| g.kp));
        z.k_i.push(g.map_or(nan, |g| g.ki));
        z.k_d.push(g.map_or(nan, |g| g.kd));
        z.e.push(s.e.unwrap_or(nan));
        z.phi.push(s.outputs.pose.phi);
        let c = s.telemetry.and_then(|t| t.control);
        z.e_v.push(c.map_or(nan, |c| c.e_v));
        z.e_omega.push(c.map_or(nan, |c| c.e_omega));
        Ok(())
    }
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
    /// `Some(reason)` if the run diverged, e.g.
    /// `position error 1.235e2 m > 100 m at t = 3.456 s`
    pub incomplete: Option<String>,
    /// the recorded series
    pub series: Series,
    /// number of samples the run computed (`n + 1` when complete)
    pub samples: usize,
}

impl RunOutput {
    /// The run's entry of `metrics.json` (`None` without a reference).
    pub fn entry(&self) -> Option<RunEntry> {
        Some(RunEntry {
            trajectory: self.trajectory.clone()?,
            controller: self.controller.clone(),
            metrics: self.metrics,
            incomplete: self.incomplete.clone(),
        })
    }
}

/// One entry of `metrics.json`: keys in this order, `incomplete` only when the run diverged.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunEntry {
    /// trajectory name
    pub trajectory: String,
    /// controller kind
    pub controller: String,
    /// the 13 metrics (scenarios.md §4; `null` for "never"); `null` if the run has no sample
    pub metrics: Option<Metrics>,
    /// why the run stopped early
    #[serde(skip_serializing_if = "Option::is_none")]
    pub incomplete: Option<String>,
}

#[derive(Serialize)]
struct MetricsFile<'a> {
    runs: &'a [RunEntry],
}

/// `metrics.json` for `runs`: `{"runs": [...]}`, pretty-printed with two-space indents, numbers
/// in shortest round-trip form (non-finite values as `null`), a final newline. Deterministic.
pub fn metrics_json(runs: &[RunEntry]) -> String {
    let mut s = serde_json::to_string_pretty(&MetricsFile { runs }).unwrap_or_else(|_| {
        // serialising plain structs of numbers and strings cannot fail
        String::from("{\"runs\": []}")
    });
    s.push('\n');
    s
}

/// Runs `built` in memory (no files), recording every `series_every`-th sample (0: none).
/// A diverging run is not an error: see [`RunOutput::incomplete`].
pub fn run(built: &BuiltScenario, series_every: usize) -> Result<RunOutput, SimError> {
    run_observed(built, series_every, &mut [])
}

/// [`run`] with extra observers (a progress bar, a CSV writer, …).
pub fn run_observed(
    built: &BuiltScenario,
    series_every: usize,
    extra: &mut [&mut dyn Observer],
) -> Result<RunOutput, SimError> {
    let mut metrics = MetricsObserver::new(built.dt(), built.steps())?;
    let mut series = SeriesRecorder::new(series_every);
    let mut count = Counter(0);
    let result = {
        let mut observers: Vec<&mut dyn Observer> = vec![&mut metrics, &mut series, &mut count];
        observers.extend(extra.iter_mut().map(|o| &mut **o as &mut dyn Observer));
        built.run(&mut observers)
    };
    let incomplete = match result {
        Ok(_) => None,
        Err(e) if e.is_divergence() => Some(e.to_string()),
        Err(e) => return Err(e),
    };
    Ok(RunOutput {
        trajectory: built.trajectory_name().map(str::to_owned),
        controller: built.controller_name().to_owned(),
        metrics: if built.has_reference() {
            metrics.metrics()
        } else {
            None
        },
        incomplete,
        series: series.series,
        samples: count.0,
    })
}

struct Counter(usize);

impl Observer for Counter {
    fn observe(&mut self, _s: &Sample) -> Result<(), SimError> {
        self.0 += 1;
        Ok(())
    }
}

/// A file written under a temporary name beside its destination and renamed into place by
/// [`Staged::commit`]; removed on drop if not committed.
struct Staged {
    tmp: PathBuf,
    dest: PathBuf,
    committed: bool,
}

static STAGE_COUNTER: AtomicUsize = AtomicUsize::new(0);

impl Staged {
    fn new(dir: &Path, name: &str) -> Self {
        let k = STAGE_COUNTER.fetch_add(1, Ordering::Relaxed);
        Self {
            tmp: dir.join(format!(".{name}.tmp-{}-{k}", std::process::id())),
            dest: dir.join(name),
            committed: false,
        }
    }

    fn write(&self, text: &str) -> Result<(), SimError> {
        fs::write(&self.tmp, text)?;
        Ok(())
    }

    fn commit(&mut self) -> Result<(), SimError> {
        fs::rename(&self.tmp, &self.dest)?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// The file names [`run_to_dir`] writes.
pub const TIMESERIES_FILE: &str = "timeseries.csv";
/// See [`TIMESERIES_FILE`].
pub const METRICS_FILE: &str = "metrics.json";
/// See [`TIMESERIES_FILE`].
pub const SCENARIO_FILE: &str = "scenario.toml";

/// Runs `built` and writes `dir/timeseries.csv`, `dir/metrics.json` (runs with a reference
/// only) and `dir/scenario.toml` (see the module docs); `dir` must exist. Records every
/// `series_every`-th sample in memory for the caller (0: none). A diverging run still writes
/// everything and returns `Ok` with [`RunOutput::incomplete`] set; an I/O error is an `Err`
/// and leaves no partial file behind.
pub fn run_to_dir(
    built: &BuiltScenario,
    dir: &Path,
    series_every: usize,
) -> Result<RunOutput, SimError> {
    run_to_dir_observed(built, dir, series_every, &mut [])
}

/// [`run_to_dir`] with extra observers (e.g. a progress bar).
pub fn run_to_dir_observed(
    built: &BuiltScenario,
    dir: &Path,
    series_every: usize,
    extra: &mut [&mut dyn Observer],
) -> Result<RunOutput, SimError> {
    let filled = built.filled_toml()?;
    let mut csv_file = Staged::new(dir, TIMESERIES_FILE);
    let mut toml_file = Staged::new(dir, SCENARIO_FILE);
    let mut json_file = Staged::new(dir, METRICS_FILE);
    let file = fs::File::create(&csv_file.tmp)?;
    let layout = if built.is_closed_loop() {
        CsvLayout::ClosedLoop
    } else {
        CsvLayout::OpenLoop
    };
    let mut csv = CsvWriter::new(BufWriter::new(file))
        .layout(layout)
        .every(built.scenario().simulation.output_every);
    let out = {
        let mut observers: Vec<&mut dyn Observer> = vec![&mut csv];
        observers.extend(extra.iter_mut().map(|o| &mut **o as &mut dyn Observer));
        run_observed(built, series_every, &mut observers)?
    };
    let mut w = csv.into_inner();
    w.flush()?;
    w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
    toml_file.write(&filled)?;
    let entry = out.entry();
    if let Some(entry) = &entry {
        json_file.write(&metrics_json(std::slice::from_ref(entry)))?;
    }
    // nothing is renamed into place unless every rename can succeed (a directory standing
    // where a file goes would fail one rename after another had replaced its file)
    for staged in [&csv_file, &toml_file, &json_file] {
        if staged.dest.is_dir() {
            return Err(SimError::Output(std::io::Error::other(format!(
                "{} is a directory",
                staged.dest.display()
            ))));
        }
    }
    csv_file.commit()?;
    toml_file.commit()?;
    if entry.is_some() {
        json_file.commit()?;
    } else if json_file.dest.exists() {
        // an earlier run's metrics do not describe this (open-loop) run
        fs::remove_file(&json_file.dest)?;
    }
    Ok(out)
}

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
