//! Studies through the study engine (`fractrack_study`): a whole study or one shard into a
//! directory, and a merge of shard directories, exactly as `fractrack study` writes them
//! (metrics only: the tables; time series of single runs come from [`super::run`]), through
//! the study crate's one runner (`StudyRun`). A cancellation flag stops a study early.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use fractrack_study::output::{self, FAILURES_CSV, RANKING_CSV, RUNS_CSV, SUMMARY_CSV};
use fractrack_study::plan::Plan;
use fractrack_study::shard::Shard;
use fractrack_study::study_file::StudyFile;
use fractrack_study::study_run::{Counts, StudyRun, StudyTermination};
use fractrack_study::warnings::WARNINGS_CSV;

use super::table::{self, Table};
use crate::error::Error;

/// A study file's plan: from its path, or from its text (`origin` names it in errors and
/// relative paths start from its directory).
pub fn plan(text: Option<&str>, origin: &Path) -> Result<Plan, Error> {
    let study = match text {
        Some(text) => StudyFile::parse(text, origin)?,
        None => StudyFile::from_file(origin)?,
    };
    Ok(Plan::new(study)?)
}

/// The tables of a study directory: `runs`, `failures`, `warnings`, and, for a whole study,
/// `summary` and `ranking`.
#[derive(Debug, Clone)]
pub struct Tables {
    /// one row per run
    pub runs: Table,
    /// one row per run that is not `ok`
    pub failures: Table,
    /// one row per warning of a run that ran (`run`, `warning`; docs/studies.md §4)
    pub warnings: Table,
    /// one row per cell and metric (`None` for a shard)
    pub summary: Option<Table>,
    /// one row per group and controller (`None` for a shard)
    pub ranking: Option<Table>,
}

impl Tables {
    /// Reads the tables of `dir`.
    pub fn read(dir: &Path) -> Result<Tables, Error> {
        let opt = |name: &str| -> Result<Option<Table>, Error> {
            let p = dir.join(name);
            if p.exists() {
                table::read(&p).map(Some)
            } else {
                Ok(None)
            }
        };
        Ok(Tables {
            runs: table::read(&dir.join(RUNS_CSV))?,
            failures: table::read(&dir.join(FAILURES_CSV))?,
            warnings: table::read(&dir.join(WARNINGS_CSV))?,
            summary: opt(SUMMARY_CSV)?,
            ranking: opt(RANKING_CSV)?,
        })
    }
}

/// Runs the runs of `shard` (the whole study for `None`) of `plan` into `dir` on the current
/// rayon pool: `study.toml`, `runs.csv`, `failures.csv`, `shard.txt` for a shard, and for the
/// whole study the statistics. `Err(Interrupted)` once `cancel` is set (the directory then
/// holds the runs finished before, which `fractrack study --resume` continues).
pub fn run(
    plan: &Plan,
    dir: &Path,
    shard: Option<Shard>,
    cancel: &AtomicBool,
) -> Result<Counts, Error> {
    let outcome = StudyRun::new(plan, dir)
        .shard(shard)
        .tables_only()
        .cancel_on(cancel)
        .execute()?;
    match outcome.termination {
        StudyTermination::Finished => Ok(outcome.counts),
        StudyTermination::Interrupted => Err(Error::Interrupted),
    }
}

/// Merges shard directories of one study (written by [`run`] or `fractrack study --shard`)
/// into `out`: what the whole study writes, byte for byte (the statistics included).
pub fn merge(shards: &[PathBuf], out: &Path) -> Result<(), Error> {
    let first = shards.first().ok_or_else(|| {
        Error::argument("shards", "[]", "merge needs at least one shard directory")
    })?;
    let text = output::read_study_toml(first)?;
    let plan = plan(Some(&text), &first.join(output::STUDY_TOML))?;
    std::fs::create_dir_all(out).map_err(|source| Error::Io {
        what: format!("cannot create {}", out.display()),
        source,
    })?;
    StudyRun::new(&plan, out).tables_only().merge(shards)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const STUDY: &str = "[study]\nname = \"t\"\nseed = 3\nreplicates = 2\n\
        [grid]\ntrajectory = [\"line\"]\ncontroller = [\"pid\", \"fopid\"]\n\
        \"simulation.duration\" = [0.05]\n";

    #[test]
    fn a_merge_of_shards_equals_the_whole_study() {
        let dir = tempfile::tempdir().unwrap();
        let p = plan(Some(STUDY), &dir.path().join("t.toml")).unwrap();
        let stop = AtomicBool::new(false);
        let whole = dir.path().join("whole");
        let c = run(&p, &whole, None, &stop).unwrap();
        assert_eq!(c.ok, 4);
        let shards: Vec<PathBuf> = (0..3)
            .map(|k| {
                let d = dir.path().join(format!("s{k}"));
                run(&p, &d, Some(Shard { k, n: 3 }), &stop).unwrap();
                d
            })
            .collect();
        let merged = dir.path().join("merged");
        merge(&shards, &merged).unwrap();
        for f in [RUNS_CSV, FAILURES_CSV, SUMMARY_CSV, RANKING_CSV] {
            let a = std::fs::read(whole.join(f)).unwrap();
            assert_eq!(a, std::fs::read(merged.join(f)).unwrap(), "{f}");
        }
        let t = Tables::read(&whole).unwrap();
        assert!(t.summary.is_some() && t.ranking.is_some());
        assert_eq!(t.runs.len(), 20); // run, replicate, seed, 2 axes + duration, status, 13 metrics
    }

    #[test]
    fn a_set_flag_interrupts() {
        let dir = tempfile::tempdir().unwrap();
        let p = plan(Some(STUDY), &dir.path().join("t.toml")).unwrap();
        let stop = AtomicBool::new(true);
        let e = run(&p, &dir.path().join("o"), None, &stop).unwrap_err();
        assert!(matches!(e, Error::Interrupted), "{e}");
    }
}
