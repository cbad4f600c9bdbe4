//! A study's results as plain data (docs/studies.md §2–3): what the study crate hands the
//! report, so that the report reads neither the study's plan nor its scenarios.
//!
//! [`StudyResults`] is the study as its tables describe it — the study file's settings as
//! text, every cell's grid values and controller facts, `summary.csv`'s and `ranking.csv`'s
//! rows, each cell's representative run, the status and a few metrics of every run
//! ([`RunTable`]), and the runs the warnings name. The files of a study directory
//! ([`RUNS_CSV`], [`FAILURES_CSV`], [`WARNINGS_CSV`], `runs/K/timeseries.*`) are read back
//! by [`crate::study_dir`].

use std::path::PathBuf;

use crate::metric::Metric;
use crate::stats::ranking::RankRow;
use crate::stats::summary::Summary;
use crate::study_metric::{self, STUDY_METRICS};

/// The runs table of a study directory: one row per run, in run order.
pub const RUNS_CSV: &str = "runs.csv";
/// The runs that are not `ok`, with why.
pub const FAILURES_CSV: &str = "failures.csv";
/// The runs with a warning (`run,warning`).
pub const WARNINGS_CSV: &str = "warnings.csv";

/// The grid axis naming the trajectory kind.
pub const TRAJECTORY_AXIS: &str = "trajectory";
/// The grid axis naming the controller (a kind or a file holding a `[controller]` table).
pub const CONTROLLER_AXIS: &str = "controller";

/// Whether a `controller` value names a file (it ends in `.toml`) rather than a kind.
pub fn is_controller_file(value: &str) -> bool {
    value.ends_with(".toml")
}

/// A run's status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// ran to the end
    Ok,
    /// stopped early (its metrics are those of what was computed; counts as failed)
    Diverged,
    /// could not be built
    Failed,
}

impl Status {
    /// As written in `runs.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Diverged => "diverged",
            Self::Failed => "failed",
        }
    }

    /// Reads it back.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "ok" => Some(Self::Ok),
            "diverged" => Some(Self::Diverged),
            "failed" => Some(Self::Failed),
            _ => None,
        }
    }
}

/// Which runs of a study write their time series (`timeseries` in `[study]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Timeseries {
    /// none
    None,
    /// per cell, the run whose `rank_by` value is the cell's median (lower middle)
    Representative,
    /// every run
    All,
}

impl Timeseries {
    /// The study-file spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Representative => "representative",
            Self::All => "all",
        }
    }
}

/// One row of `summary.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// the cell
    pub cell: usize,
    /// the metric's index in [`STUDY_METRICS`] (the study's metric columns)
    pub metric: usize,
    /// runs of the cell whose status is not `ok`
    pub n_failed: usize,
    /// the statistics
    pub summary: Summary,
}

/// One row of `ranking.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct RankingRow {
    /// the group
    pub group: usize,
    /// the controller's index in the controller axis
    pub controller: usize,
    /// the statistics
    pub rank: RankRow,
    /// in a study of tracker runs, the share of the group's replicates in which this
    /// controller's run is `ok` and reached its goal (`success` = 1); `None` otherwise
    pub success_rate: Option<f64>,
}

/// One `[grid]` key: its name and its values as the tables write them.
#[derive(Debug, Clone, PartialEq)]
pub struct GridAxis {
    /// the dotted scenario key, or an axis (`trajectory`, `controller`)
    pub key: String,
    /// its values, as text (a file path as the filled-in study writes it: absolute)
    pub values: Vec<String>,
}

/// One `[random]` key: its name and its distribution in words.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomAxis {
    /// the dotted scenario key
    pub key: String,
    /// how it is drawn, e.g. `uniform on [0.9, 1.1)`
    pub distribution: String,
}

/// The two-loop controller of a cell's scenario, where it has one.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoLoop {
    /// the inner loop's kind: `pid`, `fopid`, `fuzzy-pid` or `fuzzy-fopidf`
    pub kind: String,
    /// whether its gains are scheduled
    pub fuzzy: bool,
    /// the per-wheel torque limit: the lower of `controller.torque_limit` and the drive's
    /// standstill torque `limits.torque_max`, N·m
    pub torque_limit: Option<f64>,
}

/// One grid cell.
#[derive(Debug, Clone, PartialEq)]
pub struct CellResults {
    /// its grid values, in the grid's order, as text
    pub values: Vec<String>,
    /// its group (the cells that differ only in their controller)
    pub group: usize,
    /// the index of its controller in the controller axis (0 without one)
    pub controller: usize,
    /// the trajectory kind its runs follow
    pub trajectory: String,
    /// its two-loop controller, if the scenario builds one
    pub two_loop: Option<TwoLoop>,
    /// the runs' duration, steps × dt, s (`None` if the scenario does not build)
    pub duration: Option<f64>,
}

/// The study's settings, as its `study.toml` holds them.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyInfo {
    /// `[study] name`
    pub name: String,
    /// the base seed
    pub seed: u64,
    /// replicates per cell
    pub replicates: u64,
    /// the metric controllers are ranked by
    pub rank_by: Metric,
    /// which runs write their time series
    pub timeseries: Timeseries,
    /// the base scenario file, if any
    pub base: Option<PathBuf>,
    /// `[grid]`, in file order
    pub grid: Vec<GridAxis>,
    /// `[random]`, in file order
    pub random: Vec<RandomAxis>,
}

/// The status and a few metrics of every run, in run order: one status and `kept.len()`
/// `f64`s per run (NaN for "never"), streamed from `runs.csv` once.
#[derive(Debug, Clone, PartialEq)]
pub struct RunTable {
    kept: Vec<Metric>,
    status: Vec<Status>,
    values: Vec<f64>,
}

impl RunTable {
    /// An empty table keeping the metrics `kept` (a metric given twice is kept once).
    pub fn new(kept: &[Metric]) -> Self {
        let mut k: Vec<Metric> = Vec::new();
        for m in kept {
            if !k.contains(m) {
                k.push(*m);
            }
        }
        Self {
            kept: k,
            status: Vec::new(),
            values: Vec::new(),
        }
    }

    /// Appends the next run: its status and its metrics in the order of [`STUDY_METRICS`]
    /// (the 13 run metrics, then the path metrics of a tracker study; a metric past the end
    /// of `metrics` is "no value").
    pub fn push(&mut self, status: Status, metrics: &[Option<f64>]) {
        self.status.push(status);
        for m in &self.kept {
            let v = study_metric::index(m).and_then(|i| metrics.get(i).copied().flatten());
            self.values.push(v.unwrap_or(f64::NAN));
        }
    }

    /// The number of runs.
    pub fn len(&self) -> usize {
        self.status.len()
    }

    /// Whether the table has no run.
    pub fn is_empty(&self) -> bool {
        self.status.is_empty()
    }

    /// The run's status (`failed` for a run the table does not hold).
    pub fn status(&self, run: u64) -> Status {
        self.status
            .get(run as usize)
            .copied()
            .unwrap_or(Status::Failed)
    }

    /// The run's value of `metric` if the run is `ok` and the value finite (what the
    /// statistics count as present, docs/studies.md §3); `None` for a metric not kept.
    pub fn present(&self, run: u64, metric: &Metric) -> Option<f64> {
        if self.status(run) != Status::Ok {
            return None;
        }
        let j = self.kept.iter().position(|m| m == metric)?;
        self.values
            .get(run as usize * self.kept.len() + j)
            .copied()
            .filter(|v| v.is_finite())
    }
}

/// A complete study's results: what the report draws and writes about.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyResults {
    /// the study's settings
    pub study: StudyInfo,
    /// every cell, in grid order
    pub cells: Vec<CellResults>,
    /// the controller axis's values as the tables write them (a kind or a file path), or the
    /// base scenario's controller kind without a controller axis
    pub controller_names: Vec<String>,
    /// `summary.csv`'s rows, cells in order, metrics in [`STUDY_METRICS`]' order
    pub summary: Vec<SummaryRow>,
    /// `ranking.csv`'s rows, groups in run order, controllers in the grid's order
    pub ranking: Vec<RankingRow>,
    /// each cell's representative run (`None` when no run of the cell is `ok` with a finite
    /// `rank_by` value)
    pub representative: Vec<Option<u64>>,
    /// the status and the kept metrics of every run
    pub runs: RunTable,
    /// the runs whose gain scheduler never fired a rule (`warnings.csv`), ascending
    pub scheduler_idle: Vec<u64>,
    /// the runs whose gains look unsuited to the robot (`warnings.csv`'s
    /// [`crate::gain_warning::DRIVE_SATURATED`] and [`crate::gain_warning::OFF_PATH`] rows),
    /// ascending, each with its warning kind
    pub gain_warnings: Vec<(u64, String)>,
}

impl StudyResults {
    /// The number of runs: cells × replicates.
    pub fn run_count(&self) -> u64 {
        self.cells.len() as u64 * self.study.replicates
    }

    /// The `summary.csv` row of `cell` and `metric`, if any.
    pub fn summary_of(&self, cell: usize, metric: &Metric) -> Option<&SummaryRow> {
        let m = STUDY_METRICS.iter().position(|x| x == metric)?;
        self.summary
            .iter()
            .find(|r| r.cell == cell && r.metric == m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metric::{IAE, METRICS, RISE_TIME};

    #[test]
    fn statuses_read_back() {
        for st in [Status::Ok, Status::Diverged, Status::Failed] {
            assert_eq!(Status::parse(st.as_str()), Some(st));
        }
        assert_eq!(Status::parse("OK"), None);
    }

    #[test]
    fn a_run_table_keeps_what_it_was_asked_for() {
        let mut t = RunTable::new(&[IAE, RISE_TIME, IAE]);
        let mut m = vec![None; METRICS.len()];
        m[0] = Some(0.5);
        t.push(Status::Ok, &m);
        t.push(Status::Diverged, &m);
        m[0] = Some(f64::INFINITY);
        t.push(Status::Ok, &m);
        assert_eq!(t.len(), 3);
        assert_eq!(t.present(0, &IAE), Some(0.5));
        assert_eq!(t.present(0, &RISE_TIME), None);
        assert_eq!(t.present(1, &IAE), None);
        assert_eq!(t.present(2, &IAE), None);
        assert_eq!(t.present(0, &crate::metric::ISE), None);
        assert_eq!(t.status(7), Status::Failed);
    }

    #[test]
    fn a_run_table_keeps_a_path_metric_after_the_run_metrics() {
        let rms = *study_metric::named("rms_cte").unwrap();
        let mut t = RunTable::new(&[IAE, rms]);
        let mut m = vec![None; STUDY_METRICS.len()];
        m[0] = Some(0.5);
        m[13] = Some(0.02);
        t.push(Status::Ok, &m);
        // a record of 13 metrics (a study without trackers): the path metric has no value
        t.push(Status::Ok, &m[..METRICS.len()]);
        assert_eq!(t.present(0, &rms), Some(0.02));
        assert_eq!(t.present(1, &rms), None);
        assert_eq!(t.present(1, &IAE), Some(0.5));
    }
}
