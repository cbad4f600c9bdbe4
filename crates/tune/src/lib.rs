//! Tuning fractrack's controllers under the same rules (docs/realistic.md §2).
//!
//! # The problem
//!
//! Each controller `c` has a parameter vector `x ∈ X_c = Π [lowᵢ, highᵢ]` ([`space`]: PID
//! `kp, ki, kd`; FOPID those and `lambda, mu`; the fuzzy presets the top of their scheduler's
//! output ranges `kp_max, ki_max, kd_max`, Fuzzy-FOPIDF with `lambda, mu`). Tuning solves
//!
//! ```text
//! x*_c = argmin_{x ∈ X_c} J(x),   J(x) = (1/|S|) Σ_{s ∈ S} [ IAE_s/T_s + w·E_s/(T_s·τ_max²) ]
//! ```
//!
//! over the training scenarios `S` ([`objective`]), each run a full simulation with the
//! robot's limits in the loop; a diverged run counts 1 m. The tuned table is then scored on
//! held-out scenarios it was never tuned on.
//!
//! # The same effort for everyone
//!
//! One optimiser, CMA-ES ([`optimise`]; why this one is said there), with the same budget of
//! objective evaluations, the same population and the same seed for every controller; the
//! points of a generation are evaluated in parallel (rayon), and the result depends on the
//! seed only, never on the number of threads.
//!
//! # Trackers
//!
//! A file's `[tune] trackers` are tuned the same way, by the same driver, budget, population,
//! σ₀ and seed: each tracker kind's vector and bounds ([`tracker_space`]), the objective the
//! path protocol's cross-track error ([`tracker_objective`]), each run over the fixed inner
//! loop `[tune] inner`. The output is a `[tracker]` table per kind.
//!
//! # From a file to the tables
//!
//! [`tune_file::TuneFile`] reads the file, [`tune`] runs the optimisations, and
//! [`output::write`] writes `DIR/<controller>.toml` (a `[controller]` table that a scenario
//! or a study's `controller` axis reads as it is), `convergence.csv` and `convergence.svg`
//! (best `J` against evaluations), `scores.csv` (training and held-out scores of the tuned
//! and of the paper's parameters) and `summary.csv` (budget, evaluations used, `J`).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod error;
pub mod objective;
pub mod optimise;
pub mod output;
pub mod space;
pub mod tracker_objective;
pub mod tracker_space;
pub mod tune_file;

pub use error::TuneError;

use fractrack_study::FileError;
use fractrack_study::scenario_api;

use crate::objective::{NamedScenario, Objective, RunScore};
use crate::optimise::{Minimum, OptimiserOptions, minimise};
use crate::space::Space;
use crate::tracker_objective::TrackerObjective;
use crate::tracker_space::TrackerSpace;
use crate::tune_file::TuneFile;

/// The training and held-out objectives of a tuning file, built once.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// what is minimised
    pub training: Objective,
    /// what the result is scored on afterwards
    pub held_out: Objective,
    /// the keys every tuned table gets
    pub common: toml::Table,
    /// what a tracker candidate minimises (the training scenarios over the inner loop)
    pub tracker_training: TrackerObjective,
    /// what a tracker candidate is scored on afterwards
    pub tracker_held_out: TrackerObjective,
    /// the keys every tuned tracker table gets
    pub tracker_common: toml::Table,
}

impl Problem {
    /// Resolves the file's scenarios on its base scenario.
    pub fn of(file: &TuneFile) -> Result<Self, TuneError> {
        let base = match &file.base {
            Some(path) => {
                // a tracker tuning's base may have no [controller]: the lagged unicycle has
                // none, and on the full robot `[tune] inner` supplies it
                scenario_api::load_base_with(path, !file.trackers.is_empty())
                    .map_err(|source| TuneError::Scenario {
                        what: format!("[tune] base = \"{}\"", path.display()),
                        source: Box::new(source),
                    })?
                    .0
            }
            None => toml::Table::new(),
        };
        let resolve = |names: &[String]| -> Result<Vec<NamedScenario>, TuneError> {
            names
                .iter()
                .map(|n| NamedScenario::resolve(n, &base, file.dir()))
                .collect()
        };
        let training = resolve(&file.training)?;
        let held_out = resolve(&file.held_out)?;
        Ok(Self {
            tracker_training: TrackerObjective {
                scenarios: training.clone(),
                inner: file.inner.clone(),
            },
            tracker_held_out: TrackerObjective {
                scenarios: held_out.clone(),
                inner: file.inner.clone(),
            },
            tracker_common: file.tracker_common.clone(),
            training: Objective {
                scenarios: training,
                w_effort: file.w_effort,
                tables: Default::default(),
            },
            held_out: Objective {
                scenarios: held_out,
                w_effort: file.w_effort,
                tables: Default::default(),
            },
            common: file.common.clone(),
        })
    }
}

/// Which table a tuning wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    /// an inner-loop controller: a `[controller]` table
    Controller,
    /// a tracker: a `[tracker]` table (over the file's inner loop)
    Tracker,
}

impl Section {
    /// The table's name in a scenario (`controller`, `tracker`).
    pub fn table(self) -> &'static str {
        match self {
            Self::Controller => "controller",
            Self::Tracker => "tracker",
        }
    }
}

/// One candidate's tuning (a controller's or a tracker's).
#[derive(Debug, Clone, PartialEq)]
pub struct Tuned {
    /// the candidate: the controller's preset name (`pid`, …) or the tracker's kind (`rpp`, …)
    pub name: &'static str,
    /// which table it is
    pub section: Section,
    /// the tuned keys, in vector order (`kp`, `lookahead_dist`, `q[2]`, …)
    pub keys: Vec<String>,
    /// what CMA-ES found (unit coordinates, history, evaluations used)
    pub minimum: Minimum,
    /// the tuned parameter values, in vector order
    pub values: Vec<f64>,
    /// the tuned table (`[controller]` or `[tracker]`)
    pub table: toml::Table,
    /// the tuned table's training scores
    pub training: Vec<RunScore>,
    /// the tuned table's held-out scores
    pub held_out: Vec<RunScore>,
    /// the starting parameters' training scores (the paper's, or the tracker's defaults)
    pub start_training: Vec<RunScore>,
    /// the starting parameters' held-out scores
    pub start_held_out: Vec<RunScore>,
}

/// Tunes one controller: checks the starting table on every scenario (a key of `[controller]`
/// or of a scenario that does not parse is an error here, before any optimisation), then
/// minimises `J` with CMA-ES on the current rayon pool.
pub fn tune_one(
    problem: &Problem,
    space: &Space,
    options: &OptimiserOptions,
) -> Result<Tuned, TuneError> {
    let start_values = space.point(&space.start_unit());
    let start_table = space.table(&start_values, &problem.common);
    let start_training = problem.training.scores(&start_table)?;
    let start_held_out = problem.held_out.scores(&start_table)?;
    if start_training
        .iter()
        .any(|r| r.status == objective::NO_TORQUE_LIMIT)
    {
        return Err(TuneError::from(FileError::Key {
            origin: "tuning file".to_owned(),
            key: "[tune] w_effort".to_owned(),
            value: problem.training.w_effort.to_string(),
            message:
                "the effort term needs a torque limit: give [limits] torque_max (or a profile) in \
                 the base scenario, or [controller] torque_limit"
                    .to_owned(),
        }));
    }
    let f = |unit: &[f64]| -> f64 {
        let table = space.table(&space.point(unit), &problem.common);
        problem
            .training
            .j(&table)
            .unwrap_or(objective::DIVERGED_SCORE)
    };
    let minimum = minimise(f, &space.start_unit(), options)?;
    let values = space.point(&minimum.unit);
    let table = space.table(&values, &problem.common);
    Ok(Tuned {
        name: space.preset.name(),
        section: Section::Controller,
        keys: space.parameters.iter().map(|q| q.key.to_owned()).collect(),
        training: problem.training.scores(&table)?,
        held_out: problem.held_out.scores(&table)?,
        values,
        table,
        minimum,
        start_training,
        start_held_out,
    })
}

/// Tunes one tracker kind over the problem's inner loop: checks its starting table (the
/// kind's defaults) on every scenario, then minimises the tracker objective `J` (the
/// path protocol's cross-track error, [`tracker_objective`]) with the same CMA-ES driver.
pub fn tune_tracker(
    problem: &Problem,
    space: &TrackerSpace,
    options: &OptimiserOptions,
) -> Result<Tuned, TuneError> {
    let start_values = space.point(&space.start_unit());
    let start_table = space.table(&start_values, &problem.tracker_common);
    let start_training = problem.tracker_training.scores(&start_table)?;
    let start_held_out = problem.tracker_held_out.scores(&start_table)?;
    let f = |unit: &[f64]| -> f64 {
        let table = space.table(&space.point(unit), &problem.tracker_common);
        problem
            .tracker_training
            .j(&table)
            .unwrap_or(tracker_objective::FAILED_SCORE)
    };
    let minimum = minimise(f, &space.start_unit(), options)?;
    let values = space.point(&minimum.unit);
    let table = space.table(&values, &problem.tracker_common);
    Ok(Tuned {
        name: space.kind,
        section: Section::Tracker,
        keys: space.names(),
        training: problem.tracker_training.scores(&table)?,
        held_out: problem.tracker_held_out.scores(&table)?,
        values,
        table,
        minimum,
        start_training,
        start_held_out,
    })
}

/// Tunes every controller of `file`, then every tracker, one after the other, each with the
/// same options; `on_done` is told when each is finished.
pub fn tune(file: &TuneFile, mut on_done: impl FnMut(&Tuned)) -> Result<Vec<Tuned>, TuneError> {
    let problem = Problem::of(file)?;
    let mut out = Vec::new();
    for space in &file.spaces {
        let t = tune_one(&problem, space, &file.optimiser)?;
        on_done(&t);
        out.push(t);
    }
    for space in &file.trackers {
        let t = tune_tracker(&problem, space, &file.optimiser)?;
        on_done(&t);
        out.push(t);
    }
    Ok(out)
}
