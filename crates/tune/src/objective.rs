//! The objective `J` (docs/realistic.md §2): the mean over scenarios of each run's score
//!
//! ```text
//! s = IAE / T  +  w_effort · control_effort / (T · τ_max²)        (m)
//! ```
//!
//! with `IAE = ∫₀ᵀ |e| dt` the integral of the position error (m·s), `T` the run's duration
//! (s), `control_effort = ∫₀ᵀ (τ_r² + τ_l²) dt` (N²·m²·s) and `τ_max` the per-wheel torque limit
//! (N·m): the drive's standstill torque `[limits] torque_max` (the `pioneer-3dx` profile's
//! 3.0 N·m) or the controller's `torque_limit`, the smaller if both (so the effort term is the
//! mean squared torque as a share of the limit's square, at most 2); a run that diverges, or whose scenario cannot be
//! built, scores `s = 1 m`. Every run is a full simulation of the scenario as its file says —
//! the plant, the limits of its `[controller]` and any disturbance with its fixed seed — so
//! `J` is deterministic.

use std::sync::Arc;

use fractrack_sim::trajectory_table::TrajectoryTables;
use std::path::{Path, PathBuf};

use fractrack_sim::scenario::Scenario;
use fractrack_sim::study::Run;
use fractrack_study::overrides::remove_dotted;
use fractrack_study::scenario_api;

use crate::error::TuneError;
use fractrack_study::FileError;

/// The score of a run that diverged or could not be built, m.
pub const DIVERGED_SCORE: f64 = 1.0;

/// The status of a run whose effort term has no torque limit to divide by.
pub const NO_TORQUE_LIMIT: &str = "failed: w_effort > 0 needs a torque limit";

/// The trajectories a tuning file may name by kind.
pub const TRAJECTORY_NAMES: [&str; 5] = ["line", "l-shape", "sinusoid", "circle", "lemniscate"];

/// Nav2's benchmark paths (docs/trackers.md §3), which a tuning file may name by kind for its
/// tracker candidates (a time-indexed controller has no reference on them).
pub const BENCHMARK_PATHS: [&str; 2] = ["swath", "s_curve"];

/// One scenario the objective runs: its name and its table (everything but `[controller]`).
#[derive(Debug, Clone, PartialEq)]
pub struct NamedScenario {
    /// as the tuning file names it (`line`, `path.csv`, `my.toml`)
    pub name: String,
    /// the scenario table, `[controller]` left out
    pub table: toml::Table,
}

impl NamedScenario {
    /// The scenario `entry` names, on `base` (a filled-in scenario table, or empty): a
    /// trajectory kind (`line`, …: the `[trajectory]` table becomes `{ kind = … }`, and the
    /// duration and initial pose go back to the defaults, as a study's trajectory axis does),
    /// a benchmark path (`swath`, `s_curve`: trackers only), a waypoint file `*.csv`
    /// (`kind = "waypoints"`, relative to `dir`), or a scenario file
    /// `*.toml` (relative to `dir`, used whole without `base`).
    pub fn resolve(entry: &str, base: &toml::Table, dir: &Path) -> Result<Self, TuneError> {
        let scenario_err = |source| TuneError::Scenario {
            what: format!("scenario \"{entry}\""),
            source: Box::new(source),
        };
        let mut table = if entry.ends_with(".toml") {
            scenario_api::load_base(&absolute(dir, entry))
                .map_err(scenario_err)?
                .0
        } else {
            let mut trajectory = toml::Table::new();
            if entry.ends_with(".csv") {
                trajectory.insert("kind".to_owned(), "waypoints".into());
                trajectory.insert(
                    "file".to_owned(),
                    absolute(dir, entry).display().to_string().into(),
                );
            } else if TRAJECTORY_NAMES.contains(&entry) || BENCHMARK_PATHS.contains(&entry) {
                trajectory.insert("kind".to_owned(), entry.into());
            } else {
                return Err(TuneError::from(FileError::Key {
                    origin: fractrack_results::escape::shown(dir),
                    key: "scenario".to_owned(),
                    value: format!("\"{entry}\""),
                    message: format!(
                        "expected a trajectory ({}), a benchmark path ({}, for trackers), a \
                         waypoint file *.csv or a scenario file *.toml",
                        TRAJECTORY_NAMES.join(", "),
                        BENCHMARK_PATHS.join(", ")
                    ),
                }));
            }
            let mut t = base.clone();
            t.insert("trajectory".to_owned(), toml::Value::Table(trajectory));
            remove_dotted(&mut t, "simulation.duration");
            remove_dotted(&mut t, "robot.initial");
            t
        };
        table.remove("controller");
        Ok(Self {
            name: entry.to_owned(),
            table,
        })
    }

    /// The scenario with `controller` as its `[controller]` table.
    pub fn with_controller(&self, controller: &toml::Table) -> Result<Scenario, TuneError> {
        let mut t = self.table.clone();
        t.insert(
            "controller".to_owned(),
            toml::Value::Table(controller.clone()),
        );
        scenario_api::parse(&scenario_api::to_text(&t), &self.name).map_err(|source| {
            TuneError::Scenario {
                what: format!("scenario \"{}\"", self.name),
                source: Box::new(source),
            }
        })
    }
}

fn absolute(dir: &Path, p: &str) -> PathBuf {
    let joined = dir.join(p);
    std::path::absolute(&joined).unwrap_or(joined)
}

/// How one run scored.
#[derive(Debug, Clone, PartialEq)]
pub struct RunScore {
    /// the scenario's name
    pub scenario: String,
    /// its score `s`, m
    pub score: f64,
    /// `IAE / T`, m (NaN if the run diverged or did not build)
    pub mean_error: f64,
    /// `control_effort / (T · τ_max²)` (NaN without a torque limit, or if the run diverged)
    pub effort: f64,
    /// `ok`, `diverged` (with the reason) or `failed` (with the error)
    pub status: String,
}

/// `J` over a list of scenarios.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    /// the scenarios, in file order
    pub scenarios: Vec<NamedScenario>,
    /// `w_effort ≥ 0`
    pub w_effort: f64,
    /// the trajectory tables every evaluation's runs share
    pub tables: Tables,
}

/// The trajectory tables a tuning's runs share: each trajectory tabulated once for all the
/// evaluations. A cache, not part of what the objective means: any two compare equal.
#[derive(Debug, Clone, Default)]
pub struct Tables(pub Arc<TrajectoryTables>);

impl PartialEq for Tables {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Objective {
    /// The score of each scenario with `controller` (errors only for a table whose scenario
    /// does not parse: a build failure or a divergence is a score of 1 m). Checks that
    /// `w_effort > 0` has a torque limit to divide by.
    pub fn scores(&self, controller: &toml::Table) -> Result<Vec<RunScore>, TuneError> {
        self.scenarios
            .iter()
            .map(|s| {
                let scenario = s.with_controller(controller)?;
                Ok(self.run(&s.name, &scenario))
            })
            .collect()
    }

    fn run(&self, name: &str, scenario: &Scenario) -> RunScore {
        let failed = |status: String| RunScore {
            scenario: name.to_owned(),
            score: DIVERGED_SCORE,
            mean_error: f64::NAN,
            effort: f64::NAN,
            status,
        };
        let built = match scenario.build() {
            Ok(b) => b,
            Err(e) => return failed(format!("failed: {e}")),
        };
        let out = match Run::of(&built).tables(&self.tables.0).execute() {
            Ok(o) => o,
            Err(e) => return failed(format!("failed: {e}")),
        };
        if let Some(reason) = out.termination.incomplete() {
            return failed(format!("diverged: {reason}"));
        }
        let Some(m) = out.metrics else {
            return failed("failed: the run has no metrics".to_owned());
        };
        let t = built.steps() as f64 * built.dt();
        // the drive's standstill torque ([limits] torque_max, the profile's) or the
        // controller's plain limit, the smaller if both
        let drive = built.scenario().limits.torque_max;
        let plain = built
            .controller
            .two_loop()
            .and_then(|(_, spec)| spec.torque_limit);
        let tau_max = match (drive, plain) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        if self.w_effort > 0.0 && tau_max.is_none() {
            return failed(NO_TORQUE_LIMIT.to_owned());
        }
        let effort = tau_max.map_or(f64::NAN, |tm| m.control_effort / (t * tm * tm));
        let mean_error = m.iae / t;
        let score = if self.w_effort > 0.0 {
            mean_error + self.w_effort * effort
        } else {
            mean_error
        };
        if !score.is_finite() {
            return failed(format!("failed: score {score}"));
        }
        RunScore {
            scenario: name.to_owned(),
            score,
            mean_error,
            effort,
            status: "ok".to_owned(),
        }
    }

    /// `J`: the mean of the scores (m).
    pub fn j(&self, controller: &toml::Table) -> Result<f64, TuneError> {
        Ok(mean(&self.scores(controller)?))
    }
}

/// The mean score of `runs`, m (NaN for none).
pub fn mean(runs: &[RunScore]) -> f64 {
    runs.iter().map(|r| r.score).sum::<f64>() / runs.len() as f64
}
