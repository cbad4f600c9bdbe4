//! `warnings.csv` (docs/studies.md §2): `run, warning` for every run that ran but deserves a
//! word: [`SCHEDULER_IDLE`], the controller's fuzzy gain scheduler never fired a rule during
//! the run, so its gains stayed constant (a fixed-gain run in disguise; `fractrack run` warns
//! and its `metrics.json` says `"scheduler_idle": true`); [`DRIVE_SATURATED`] and
//! [`OFF_PATH`], the run's gains look unsuited to its robot (most control steps at the
//! torque limit; a final error large against the path: [`fractrack_sim::gain_check`], whose
//! warnings `fractrack run` prints). A run has a row per warning, in that order.
//!
//! `runs.csv`'s columns are fixed and `failures.csv` holds the runs that are not `ok`, so the
//! flag lives here, one row per warning, in run order. It is written like `failures.csv`:
//! appended as each run is written (before the run's `runs.csv` row, so that a recorded run
//! never lacks its warning), cut back to the recorded runs on `--resume`, and merged in run
//! order by `study merge` — a whole, a resumed and a merged study write the same bytes.

use std::fs;

use fractrack_results::writer::{Reopen, WriteError, reopen};
use std::io::Read;
use std::path::Path;

use crate::error::{DirectoryError, FileError, StudyError};
use crate::record::RunRecord;

pub use fractrack_results::gain_warning::{DRIVE_SATURATED, OFF_PATH};
pub use fractrack_results::study::WARNINGS_CSV;
/// The warning of a run whose gain scheduler never fired (the `metrics.json` key).
pub const SCHEDULER_IDLE: &str = "scheduler_idle";

/// The rows of a run (none for most runs), `[run, warning]` each.
pub fn rows(record: &RunRecord) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    if record.scheduler_idle {
        rows.push(vec![record.run.to_string(), SCHEDULER_IDLE.to_owned()]);
    }
    for kind in &record.gain_warnings {
        rows.push(vec![record.run.to_string(), (*kind).to_owned()]);
    }
    rows
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> StudyError + '_ {
    move |source| {
        StudyError::from(FileError::Read {
            path: path.to_owned(),
            source,
        })
    }
}

/// The rows of a `warnings.csv` as `(run, warning)`, in file order; complete lines only (a
/// line cut by an interruption, and what follows, is left out), with the byte length of the
/// text they span (header included). A missing file has no rows. A row that is not `run,
/// warning` is an error naming the file and line.
pub fn read(path: &Path) -> Result<(Vec<(u64, String)>, u64), StudyError> {
    let mut text = String::new();
    match fractrack_results::writer::open_no_follow(path) {
        Ok(mut f) => {
            f.read_to_string(&mut text).map_err(io(path))?;
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((Vec::new(), 0)),
        Err(e) => return Err(io(path)(e)),
    }
    let mut rows = Vec::new();
    let mut end = 0u64;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        if !line.ends_with('\n') {
            break;
        }
        let fields: Vec<&str> = line.trim_end_matches('\n').split(',').collect();
        let bad = || {
            StudyError::from(DirectoryError::Table {
                path: path.to_owned(),
                message: format!("line {}: {:?} is not `run,warning`", i + 1, line.trim_end()),
            })
        };
        if i == 0 {
            if fields != ["run", "warning"] {
                return Err(bad());
            }
        } else {
            match fields.as_slice() {
                [run, warning] if !warning.is_empty() => {
                    rows.push((run.parse().map_err(|_| bad())?, (*warning).to_owned()));
                }
                _ => return Err(bad()),
            }
        }
        end += line.len() as u64;
    }
    Ok((rows, end))
}

/// Keeps the rows of the runs that `recorded` admits (they come first: rows are in run
/// order) and cuts the file after them; a file without its header gets a fresh one.
pub fn keep(path: &Path, header: &str, recorded: impl Fn(u64) -> bool) -> Result<(), StudyError> {
    let (rows, _) = read(path)?;
    if !path.exists() || fs::metadata(path).map(|m| m.len()).unwrap_or(0) < header.len() as u64 {
        fractrack_results::writer::write_file(path, header.as_bytes())?;
        return Ok(());
    }
    let mut len = header.len() as u64;
    for (run, warning) in &rows {
        if !recorded(*run) {
            break;
        }
        len += (run.to_string().len() + 1 + warning.len() + 1) as u64;
    }
    let file = reopen(path, Reopen::ReadWrite)?;
    file.set_len(len)
        .map_err(|source| WriteError::new(path, source))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractrack_results::study::Status;

    #[test]
    fn a_run_has_a_row_per_warning() {
        let record = RunRecord {
            run: 3,
            status: Status::Ok,
            metrics: Vec::new(),
            message: String::new(),
            scheduler_idle: true,
            gain_warnings: vec![DRIVE_SATURATED, OFF_PATH],
        };
        assert_eq!(
            rows(&record),
            [
                ["3", "scheduler_idle"],
                ["3", "drive_saturated"],
                ["3", "off_path"]
            ]
        );
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(WARNINGS_CSV);
        fs::write(
            &p,
            "run,warning
3,drive_saturated
3,off_path
5,off_path
",
        )
        .unwrap();
        keep(&p, "run,warning\n", |run| run < 4).unwrap();
        assert_eq!(
            read(&p).unwrap().0,
            [(3, DRIVE_SATURATED.to_owned()), (3, OFF_PATH.to_owned())]
        );
    }

    #[test]
    fn rows_read_back_and_resume_cuts_after_the_recorded_runs() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(WARNINGS_CSV);
        let header = "run,warning\n";
        let idle = |run| RunRecord {
            run,
            status: Status::Ok,
            metrics: Vec::new(),
            message: String::new(),
            scheduler_idle: true,
            gain_warnings: Vec::new(),
        };
        let mut text = header.to_owned();
        for run in [1, 4, 7] {
            for row in rows(&idle(run)) {
                text += &format!("{}\n", row.join(","));
            }
        }
        text += "9,sched"; // cut by an interruption
        fs::write(&p, &text).unwrap();
        let (got, _) = read(&p).unwrap();
        assert_eq!(
            got,
            [1, 4, 7].map(|r| (r, SCHEDULER_IDLE.to_owned())).to_vec()
        );
        keep(&p, header, |run| run < 5).unwrap();
        assert_eq!(
            fs::read_to_string(&p).unwrap(),
            "run,warning\n1,scheduler_idle\n4,scheduler_idle\n"
        );
        fs::remove_file(&p).unwrap();
        keep(&p, header, |_| true).unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), header);
        fs::write(&p, "run,warning\nx,y\n").unwrap();
        assert!(read(&p).unwrap_err().to_string().contains("line 2"));
    }
}
