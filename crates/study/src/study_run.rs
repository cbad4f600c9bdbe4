//! The one study runner: every front-end (`fractrack study`, `fractrack study merge`,
//! `fractrack paper`, the Python package) runs a study through [`StudyRun`], in argmin's
//! manner — one entry, options set with `with_*`-style methods before anything runs,
//! observers plugged in from outside, a typed [`StudyTermination`].
//!
//! ```text
//! StudyRun::new(plan, dir)      the study and its directory
//!   .shard(Some(k/n))           only the runs with run mod n = k (no statistics)
//!   .resume(true)               keep what the directory records, run the rest
//!   .timeseries(opts)           --format, --output-every for the runs that write files
//!   .cancel_on(&flag)           stop once the flag is set (no run recorded half)
//!   .observe(&mut progress)     sees every run as it is written
//!   .execute()                  → StudyOutcome { counts, termination, stats }
//! ```
//!
//! [`StudyRun::execute`] opens the directory's writer (`study.toml`, `runs.csv`,
//! `failures.csv`, `warnings.csv`), runs the pending runs in parallel on the current rayon
//! pool ([`crate::execute::execute`]: records in run order, memory bounded), and for the
//! whole study then writes the statistics and the representative runs' outputs
//! ([`crate::runner::finish`]). [`StudyRun::execute_with`] takes the per-run work from the
//! caller (what `fractrack paper` does, to draw its report as the runs finish);
//! [`StudyRun::merge`] joins shard directories into the whole study's files instead of
//! running.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use crate::aggregate::StudyStats;
use crate::error::StudyError;
pub use crate::execute::{Counts, RunResult, StudyTermination};
use crate::output::{self, Writer};
use crate::output_parquet::runs_format;
use crate::plan::{Plan, RunSpec};
use crate::record::RunRecord;
use crate::runner::{RunContext, finish, run_dir, run_record};
use crate::shard::Shard;
use crate::study_file::Timeseries;
use crate::timeseries_options::TimeseriesOptions;
use fractrack_results::lock::DirLock;
use fractrack_sim::trajectory_table::TrajectoryTables;

/// Sees a study's runs as they are written, in run order (a progress bar, a log).
pub trait StudyObserver: Send {
    /// Before the first run: how many runs are pending.
    fn start(&mut self, _pending: u64) {}
    /// After run `record.run` is written.
    fn written(&mut self, _record: &RunRecord) {}
    /// After the last run (or the interruption).
    fn end(&mut self, _termination: StudyTermination) {}
}

/// What a study's execution (or merge) gave. The directory stays locked for this process
/// ([`DirLock`]) until the outcome is dropped, so that a front-end writes its report before
/// another process may take the directory.
pub struct StudyOutcome<'p> {
    /// how many of the runs written now (merged, for a merge) were ok, diverged, failed
    pub counts: Counts,
    /// whether every pending run was written
    pub termination: StudyTermination,
    /// the whole study's statistics (`None` for a shard or an interrupted study)
    pub stats: Option<StudyStats<'p>>,
    /// how many of the directory's runs (the shard's, for a shard) are recorded now, and how
    /// many it has in all
    pub recorded: (u64, u64),
    /// the exclusive use of the directory
    _lock: DirLock,
}

/// A study to run into a directory (see the module docs).
pub struct StudyRun<'a> {
    plan: &'a Plan,
    dir: &'a Path,
    shard: Option<Shard>,
    resume: bool,
    timeseries: TimeseriesOptions,
    cancel: Option<&'a AtomicBool>,
    observers: Vec<&'a mut dyn StudyObserver>,
    tables_only: bool,
}

impl<'a> StudyRun<'a> {
    /// The whole study of `plan` into `dir` (which must exist), fresh, with the time series
    /// the study file asks for.
    pub fn new(plan: &'a Plan, dir: &'a Path) -> Self {
        Self {
            plan,
            dir,
            shard: None,
            resume: false,
            timeseries: TimeseriesOptions::default(),
            cancel: None,
            observers: Vec::new(),
            tables_only: false,
        }
    }

    /// Only the runs of `shard` (`None`: every run), into a shard directory (no statistics).
    #[must_use]
    pub fn shard(mut self, shard: Option<Shard>) -> Self {
        self.shard = shard;
        self
    }

    /// Keeps the runs the directory records and runs the rest (`--resume`).
    #[must_use]
    pub fn resume(mut self, resume: bool) -> Self {
        self.resume = resume;
        self
    }

    /// The time-series options of the runs that write files (`--format`, `--output-every`).
    #[must_use]
    pub fn timeseries(mut self, options: TimeseriesOptions) -> Self {
        self.timeseries = options;
        self
    }

    /// Stops the study once `flag` is set: the running runs stop within a simulated second,
    /// none of them is recorded, no further run starts, and the directory holds a prefix of
    /// the runs that `resume` continues.
    #[must_use]
    pub fn cancel_on(mut self, flag: &'a AtomicBool) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// Writes the tables only: no run writes its outputs (whatever `[study] timeseries`
    /// says) and no representative run is re-run — the Python package's studies, whose time
    /// series come from single runs.
    #[must_use]
    pub fn tables_only(mut self) -> Self {
        self.tables_only = true;
        self
    }

    /// Adds an observer of the runs as they are written.
    #[must_use]
    pub fn observe(mut self, observer: &'a mut dyn StudyObserver) -> Self {
        self.observers.push(observer);
        self
    }

    /// Runs the pending runs (metrics only; with `[study] timeseries = "all"` every run's
    /// outputs under `DIR/runs/K/`), then, for the whole study, its statistics and
    /// representative runs.
    pub fn execute(self) -> Result<StudyOutcome<'a>, StudyError> {
        let (dir, ts, cancel) = (self.dir, self.timeseries, self.cancel);
        let all = self.plan.study().timeseries == Timeseries::All && !self.tables_only;
        // the study's trajectory tables: each computed once, shared by its runs, dropped
        // with the study
        let tables = TrajectoryTables::new();
        let cx = RunContext {
            tables: Some(&tables),
            cancel,
        };
        self.execute_with(move |spec| {
            let out = all.then(|| run_dir(dir, spec.run));
            run_record(spec, out.as_deref(), cx, &ts)
        })
    }

    /// Runs the pending runs with `run_one` (`Ok(None)`: the run was interrupted, and the
    /// study stops; an error stops it with that error, the run unrecorded), then, for the
    /// whole study, its statistics and representative runs.
    pub fn execute_with<F>(mut self, run_one: F) -> Result<StudyOutcome<'a>, StudyError>
    where
        F: Fn(&RunSpec) -> RunResult + Sync,
    {
        let plan = self.plan;
        create_dir(self.dir)?;
        let lock = DirLock::acquire(self.dir)?;
        let format = runs_format(plan, &self.timeseries);
        let mut writer = Writer::open_as(plan, self.dir, self.shard, self.resume, format)?;
        for o in self.observers.iter_mut() {
            o.start(writer.pending());
        }
        let cancel = self.cancel;
        let observers = &mut self.observers;
        let (counts, mut termination) = crate::execute::execute(
            plan,
            &mut writer,
            |spec| {
                if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                    return Ok(None);
                }
                run_one(spec)
            },
            |record| {
                for o in observers.iter_mut() {
                    o.written(record);
                }
            },
        )?;
        let recorded = writer.recorded();
        drop(writer);
        if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            termination = StudyTermination::Interrupted;
        }
        for o in self.observers.iter_mut() {
            o.end(termination);
        }
        let stats = match (termination, self.shard) {
            (StudyTermination::Finished, None) => Some(self.statistics()?),
            _ => None,
        };
        Ok(StudyOutcome {
            counts,
            termination,
            stats,
            recorded,
            _lock: lock,
        })
    }

    /// Joins the shard directories `shards` of the study into the whole study's files in
    /// the directory (byte for byte what the whole study writes, docs/studies.md §4), with
    /// the runs' directories of `timeseries = "all"`, the statistics and the representative
    /// runs (in the shards' time-series format, as the whole study writes them). The
    /// directory and every shard are locked while it merges: a shard still being written is
    /// refused. Everything the shards hold is checked before the first file is written, so a
    /// refused merge changes nothing.
    pub fn merge(mut self, shards: &[PathBuf]) -> Result<StudyOutcome<'a>, StudyError> {
        let (plan, out) = (self.plan, self.dir);
        create_dir(out)?;
        let lock = DirLock::acquire(out)?;
        // (the directory itself given as a shard is refused by the merge, naming it)
        // (and a shard given twice is locked once, then refused naming both places)
        let mut seen = vec![std::fs::canonicalize(out).ok()];
        let mut _shard_locks = Vec::new();
        for s in shards {
            let path = std::fs::canonicalize(s).ok();
            if path.is_some() && seen.contains(&path) {
                continue;
            }
            seen.push(path);
            _shard_locks.push(DirLock::acquire(s)?);
        }
        let merged = output::merge(plan, shards, out)?;
        if self.timeseries.format.is_none() {
            // the representative runs in the format the shards' runs were written in
            self.timeseries.format = Some(merged.format);
        }
        if plan.study().timeseries == Timeseries::All && !self.tables_only {
            for k in 0..plan.len() {
                let to = run_dir(out, k);
                if let Some(from) = shards.iter().map(|s| run_dir(s, k)).find(|d| d.exists()) {
                    output::copy_run_dir(&from, &to)?;
                }
            }
        }
        let stats = if self.tables_only {
            merged.stats
        } else {
            finish(plan, out, &self.timeseries)?
        };
        Ok(StudyOutcome {
            counts: merged.counts,
            termination: StudyTermination::Finished,
            stats: Some(stats),
            recorded: (plan.len(), plan.len()),
            _lock: lock,
        })
    }

    /// The statistics of the complete study directory and, unless [`Self::tables_only`], the
    /// representative runs' outputs.
    fn statistics(&self) -> Result<StudyStats<'a>, StudyError> {
        if self.tables_only {
            output::finalize(self.plan, self.dir)
        } else {
            finish(self.plan, self.dir, &self.timeseries)
        }
    }
}

/// Creates `dir` (and its parents) if it is not there.
fn create_dir(dir: &Path) -> Result<(), StudyError> {
    std::fs::create_dir_all(dir)
        .map_err(|source| fractrack_results::writer::WriteError::new(dir, source).into())
}
