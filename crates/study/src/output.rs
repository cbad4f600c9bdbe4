//! The files of a study directory (docs/studies.md §2, §4) and the three ways to fill one:
//! a run (whole or one shard), a resumed run, a merge of shards.
//!
//! A directory holds `study.toml` (the filled-in study), `runs.csv`, `failures.csv` and
//! `warnings.csv` ([`crate::warnings`]) (appended run by run, in run order, each row flushed
//! as it is written: `failures.csv` and `warnings.csv` first, so that a row of `runs.csv`
//! never lacks its failure or warning), and, once every run of the
//! study is in it, `summary.csv` and `ranking.csv`, computed by reading `runs.csv` back
//! ([`finalize`]). When the study's time series are Parquet
//! ([`runs_format`](crate::output_parquet::runs_format)), `runs.parquet` is built from
//! `runs.csv` once every run of the directory is in it ([`crate::output_parquet`]). A shard directory (`--shard K/N`) also holds `shard.txt` (`K/N`) and no
//! statistics. Because the statistics are always computed from the text of `runs.csv`, a
//! whole run, a resumed run and a merge of shards write the same bytes.
//!
//! Resuming ([`Writer::open`] with `resume`) keeps the complete rows of `runs.csv` that are
//! the shard's runs in order (a row cut short by an interruption, and everything after it,
//! is dropped), keeps the matching rows of `failures.csv`, and goes on from the first run
//! missing.

use std::fs::{self, File};
use std::io::{BufWriter, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use fractrack_results::signal::TimeseriesFormat;
use fractrack_results::writer::{
    AtomicFile, Reopen, WriteError, open_no_follow, reopen, write_file,
};

use crate::aggregate::StudyStats;
use crate::columns;
use crate::error::{DirectoryError, FileError, StudyError};
use crate::output_parquet::{RUNS_PARQUET, runs_format, write_runs_parquet};
use crate::plan::Plan;
use crate::record::{RunRecord, failures_row, parse_runs_row, runs_row};
use crate::shard::{Shard, check_cover};
use crate::timeseries_options::TimeseriesOptions;
use crate::warnings;
use fractrack_results::study::Status;

/// The filled-in study.
pub const STUDY_TOML: &str = "study.toml";
pub use fractrack_results::study::{FAILURES_CSV, RUNS_CSV};
/// One row per cell and metric.
pub const SUMMARY_CSV: &str = "summary.csv";
/// One row per group and controller.
pub const RANKING_CSV: &str = "ranking.csv";
/// `K/N` in a shard directory.
pub const SHARD_TXT: &str = "shard.txt";

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> StudyError + '_ {
    move |source| {
        StudyError::from(FileError::Read {
            path: path.to_owned(),
            source,
        })
    }
}

/// The error of writing `path` ("cannot write …", the operating system's error).
fn cannot_write(path: &Path) -> impl FnOnce(std::io::Error) -> StudyError + '_ {
    move |source| StudyError::from(WriteError::new(path, source))
}

/// One CSV record as text (RFC 4180 quoting, `\n` line ends).
pub fn csv_line(fields: &[String]) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    // writing to a Vec cannot fail
    let _ = w.write_record(fields);
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

/// Writes `text` to `path` through the one atomic writer.
fn write_atomic(path: &Path, text: &str) -> Result<(), StudyError> {
    Ok(write_file(path, text.as_bytes())?)
}

/// Appends runs to a study directory, in run order.
pub struct Writer<'p> {
    plan: &'p Plan,
    runs: BufWriter<File>,
    failures: BufWriter<File>,
    runs_path: PathBuf,
    failures_path: PathBuf,
    /// `warnings.csv` ([`crate::warnings`])
    warnings: BufWriter<File>,
    warnings_path: PathBuf,
    /// the runs of this directory: `shard.k + i·shard.n` for `i < count`
    shard: Shard,
    count: u64,
    /// how many of them are written
    next: u64,
    /// the directory
    dir: PathBuf,
    /// `runs.parquet` too, once every run is written
    parquet: bool,
}

impl<'p> Writer<'p> {
    /// Prepares `dir` for the runs of `shard` (the whole study for [`Shard::WHOLE`] without
    /// `shard.txt`): writes `study.toml`, `shard.txt` and the headers; with `resume`, checks
    /// that the directory is this study's and keeps the runs already recorded. The study's
    /// time-series format is the plan's own ([`runs_format`] without `--format`).
    pub fn open(
        plan: &'p Plan,
        dir: &Path,
        shard: Option<Shard>,
        resume: bool,
    ) -> Result<Self, StudyError> {
        let format = runs_format(plan, &TimeseriesOptions::default());
        Self::open_as(plan, dir, shard, resume, format)
    }

    /// [`Writer::open`] for a study whose time series are in `format` (`runs.parquet` is
    /// written, once every run is, when it is Parquet; an earlier `runs.parquet` of
    /// fractrack's is removed now).
    pub fn open_as(
        plan: &'p Plan,
        dir: &Path,
        shard: Option<Shard>,
        resume: bool,
        format: TimeseriesFormat,
    ) -> Result<Self, StudyError> {
        fs::create_dir_all(dir).map_err(cannot_write(dir))?;
        let study_toml = plan.study().filled_toml();
        let study_path = dir.join(STUDY_TOML);
        let runs_path = dir.join(RUNS_CSV);
        let failures_path = dir.join(FAILURES_CSV);
        let warnings_path = dir.join(warnings::WARNINGS_CSV);
        let warnings_header = csv_line(&columns::warnings_header());
        let runs_header = csv_line(&columns::runs_header(plan));
        let failures_header = csv_line(&columns::failures_header());
        let runs_of = shard.unwrap_or(Shard::WHOLE);
        let count = runs_of.count(plan.len());
        let mut done = None;
        let resuming = resume && runs_path.exists();
        if resuming {
            let existing = fs::read_to_string(&study_path).map_err(io(&study_path))?;
            // the same study, wherever its files were (StudyFile::same_study)
            if !plan.study().same_study(&existing, &study_path) {
                return Err(DirectoryError::ResumeOtherStudy {
                    dir: dir.to_owned(),
                }
                .into());
            }
            if existing != study_toml {
                write_atomic(&study_path, &study_toml)?;
            }
            let shard_path = dir.join(SHARD_TXT);
            let recorded = fs::read_to_string(&shard_path).ok();
            let want = shard.map(|s| format!("{s}\n"));
            if recorded != want {
                return Err(DirectoryError::ResumeOtherShard {
                    dir: dir.to_owned(),
                    recorded: recorded
                        .as_deref()
                        .map_or("(whole study)", str::trim)
                        .to_owned(),
                    given: shard.map_or("(whole study)".to_owned(), |s| s.to_string()),
                }
                .into());
            }
            done = keep_recorded(plan, runs_of, &runs_path, &failures_path)?;
            if let Some(done) = done {
                // the warnings of the runs kept (the shard's first `done`)
                let recorded = |run: u64| {
                    run >= runs_of.k
                        && (run - runs_of.k).is_multiple_of(runs_of.n)
                        && (run - runs_of.k) / runs_of.n < done
                };
                warnings::keep(&warnings_path, &warnings_header, recorded)?;
            }
        }
        if !resuming || done.is_none() {
            write_atomic(&study_path, &study_toml)?;
            match shard {
                Some(s) => write_atomic(&dir.join(SHARD_TXT), &format!("{s}\n"))?,
                None => {
                    // an earlier shard's marker (only fractrack's own: crate docs of
                    // fractrack_results::manifest)
                    fractrack_results::manifest::remove_if_ours(&dir.join(SHARD_TXT))?;
                }
            }
            for p in [SUMMARY_CSV, RANKING_CSV] {
                fractrack_results::manifest::remove_if_ours(&dir.join(p))?;
            }
            write_atomic(&runs_path, &runs_header)?;
            write_atomic(&failures_path, &failures_header)?;
            write_atomic(&warnings_path, &warnings_header)?;
        }
        // rebuilt from runs.csv once it is complete (only fractrack's own is removed)
        fractrack_results::manifest::remove_if_ours(&dir.join(RUNS_PARQUET))?;
        let parquet = format == TimeseriesFormat::Parquet;
        let next = done.unwrap_or(0);
        if parquet && next == count {
            write_runs_parquet(plan, dir)?;
        }
        // written in place: never through a link, and only fractrack's own file
        let append = |p: &Path| -> Result<BufWriter<File>, StudyError> {
            Ok(BufWriter::new(reopen(p, Reopen::Append)?))
        };
        Ok(Self {
            plan,
            runs: append(&runs_path)?,
            failures: append(&failures_path)?,
            warnings: append(&warnings_path)?,
            runs_path,
            failures_path,
            warnings_path,
            shard: runs_of,
            count,
            next,
            dir: dir.to_owned(),
            parquet,
        })
    }

    /// How many of the directory's runs are recorded, and how many it has in all.
    pub fn recorded(&self) -> (u64, u64) {
        (self.next, self.count)
    }

    /// How many runs are still to be written.
    pub fn pending(&self) -> u64 {
        self.count - self.next
    }

    /// The `i`-th run still to be written (`i < pending()`), in run order.
    pub fn pending_run(&self, i: u64) -> u64 {
        self.shard.k + (self.next + i) * self.shard.n
    }

    /// Writes the next run's rows (it must be `pending_run(0)`) and flushes them; after the
    /// last run, `runs.parquet` when the study's time series are Parquet.
    pub fn write(&mut self, record: &RunRecord) -> Result<(), StudyError> {
        let expected = (self.next < self.count).then(|| self.pending_run(0));
        if expected != Some(record.run) {
            return Err(DirectoryError::OutOfOrder {
                run: record.run,
                expected,
            }
            .into());
        }
        let mut padded;
        let mut record = record;
        let columns = self.plan.metric_columns().len();
        if record.metrics.len() != columns {
            padded = record.clone();
            padded.metrics.resize(columns, None);
            record = &padded;
        }
        let spec = self
            .plan
            .run(record.run)
            .ok_or(DirectoryError::NotInStudy { run: record.run })?;
        for row in warnings::rows(record) {
            self.warnings
                .write_all(csv_line(&row).as_bytes())
                .and_then(|()| self.warnings.flush())
                .map_err(cannot_write(&self.warnings_path))?;
        }
        if let Some(row) = failures_row(record) {
            self.failures
                .write_all(csv_line(&row).as_bytes())
                .and_then(|()| self.failures.flush())
                .map_err(cannot_write(&self.failures_path))?;
        }
        self.runs
            .write_all(csv_line(&runs_row(self.plan, &spec, record)).as_bytes())
            .and_then(|()| self.runs.flush())
            .map_err(cannot_write(&self.runs_path))?;
        self.next += 1;
        if self.parquet && self.next == self.count {
            write_runs_parquet(self.plan, &self.dir)?;
        }
        Ok(())
    }
}

/// The length of the text up to and including its last `\n`.
fn complete_lines(path: &Path) -> Result<u64, StudyError> {
    let mut f = open_no_follow(path).map_err(io(path))?;
    let len = f.metadata().map_err(io(path))?.len();
    let mut end = len;
    let mut buf = vec![0u8; 64 * 1024];
    while end > 0 {
        let start = end.saturating_sub(buf.len() as u64);
        let chunk = &mut buf[..(end - start) as usize];
        f.seek(SeekFrom::Start(start)).map_err(io(path))?;
        f.read_exact(chunk).map_err(io(path))?;
        if let Some(i) = chunk.iter().rposition(|&b| b == b'\n') {
            return Ok(start + i as u64 + 1);
        }
        end = start;
    }
    Ok(0)
}

/// A reader of the complete lines of a CSV file (up to its last `\n`), past its header;
/// `None` when not even the header is complete (the study was stopped as it started). A
/// complete first line that is not `header` is an error: `--resume` continues only a study's
/// own table, never silently starts over on something else.
fn complete_rows(
    path: &Path,
    header: &[String],
) -> Result<Option<csv::Reader<std::io::Take<File>>>, StudyError> {
    let limit = complete_lines(path)?;
    if limit == 0 {
        return Ok(None);
    }
    let file = open_no_follow(path).map_err(io(path))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(file.take(limit));
    let found: Option<Vec<String>> = reader
        .headers()
        .ok()
        .map(|h| h.iter().map(str::to_owned).collect());
    if found.as_deref() == Some(header) {
        return Ok(Some(reader));
    }
    Err(DirectoryError::Table {
        path: path.to_owned(),
        message: format!(
            "its first line {} is not this study's header: --resume continues only the \
             study's own table (run without --resume to start the study again)",
            found.map_or_else(
                || "(unreadable)".to_owned(),
                |f| format!(
                    "\"{}\"",
                    fractrack_results::escape::visible(
                        &f.join(",").chars().take(200).collect::<String>()
                    )
                )
            )
        ),
    }
    .into())
}

/// Keeps the recorded prefix of `runs` in `runs.csv` and `failures.csv`, truncating both
/// after it; returns how many of `runs` are recorded, `None` when a file does not even have
/// its header (the study was stopped as it started: start again).
fn keep_recorded(
    plan: &Plan,
    shard: Shard,
    runs_path: &Path,
    failures_path: &Path,
) -> Result<Option<u64>, StudyError> {
    if !failures_path.exists() {
        return Ok(None);
    }
    // runs.csv: the complete rows that are the shard's runs in order
    let runs_header = columns::runs_header(plan);
    let Some(mut reader) = complete_rows(runs_path, &runs_header)? else {
        return Ok(None);
    };
    let mut keep = reader.position().byte();
    let mut statuses = Vec::new();
    let mut record = csv::StringRecord::new();
    let count = shard.count(plan.len());
    while (statuses.len() as u64) < count {
        match reader.read_record(&mut record) {
            Ok(true) => {}
            _ => break,
        }
        let row: Vec<String> = record.iter().map(str::to_owned).collect();
        match parse_runs_row(plan, &row) {
            Ok(r) if r.run == shard.k + statuses.len() as u64 * shard.n => {
                statuses.push((r.run, r.status))
            }
            _ => break,
        }
        keep = reader.position().byte();
    }
    // failures.csv: one row per non-ok run among those, in order
    let Some(mut reader) = complete_rows(failures_path, &columns::failures_header())? else {
        return Ok(None);
    };
    let mut keep_f = reader.position().byte();
    let mut done = 0;
    let mut failure = csv::StringRecord::new();
    let mut have_failure = false;
    for &(run, status) in &statuses {
        if status != Status::Ok {
            if !have_failure {
                have_failure = matches!(reader.read_record(&mut failure), Ok(true));
            }
            let matches = have_failure
                && failure.get(0) == Some(run.to_string().as_str())
                && failure.get(1) == Some(status.as_str());
            if !matches {
                break;
            }
            keep_f = reader.position().byte();
            have_failure = false;
        }
        done += 1;
    }
    // runs.csv up to the `done`-th row: re-read the positions
    if done < statuses.len()
        && let Some(mut reader) = complete_rows(runs_path, &runs_header)?
    {
        keep = reader.position().byte();
        for _ in 0..done {
            let _ = reader.read_record(&mut record);
            keep = reader.position().byte();
        }
    }
    for (p, len) in [(runs_path, keep), (failures_path, keep_f)] {
        // cut in place: never through a link, and only fractrack's own file
        reopen(p, Reopen::ReadWrite)?
            .set_len(len)
            .map_err(cannot_write(p))?;
    }
    Ok(Some(done as u64))
}

/// Reads a complete study's `runs.csv` back (streamed) and writes `summary.csv` and
/// `ranking.csv`; returns the statistics (with each cell's representative run).
pub fn finalize<'p>(plan: &'p Plan, dir: &Path) -> Result<StudyStats<'p>, StudyError> {
    let runs_path = dir.join(RUNS_CSV);
    let file = open_no_follow(&runs_path).map_err(io(&runs_path))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(std::io::BufReader::new(file));
    let bad = |message: String| {
        StudyError::from(DirectoryError::Table {
            path: runs_path.to_owned(),
            message,
        })
    };
    let want = columns::runs_header(plan);
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| bad(e.to_string()))?
        .iter()
        .map(str::to_owned)
        .collect();
    if header != want {
        return Err(bad(format!(
            "header {} is not the study's",
            header.join(",")
        )));
    }
    let mut stats = StudyStats::new(plan);
    let mut record = csv::StringRecord::new();
    while reader
        .read_record(&mut record)
        .map_err(|e| bad(e.to_string()))?
    {
        let row: Vec<String> = record.iter().map(str::to_owned).collect();
        let r = parse_runs_row(plan, &row).map_err(bad)?;
        stats
            .push(&r)
            .map_err(|expected| bad(format!("run {} where run {expected} belongs", r.run)))?;
    }
    if !stats.is_complete() {
        return Err(bad(format!(
            "holds fewer than the study's {} runs",
            plan.len()
        )));
    }
    let mut summary = csv_line(&columns::summary_header(plan.study()));
    for row in stats.summary() {
        summary += &csv_line(&stats.summary_text(row));
    }
    write_atomic(&dir.join(SUMMARY_CSV), &summary)?;
    let mut ranking = csv_line(&columns::ranking_header(plan));
    for row in stats.ranking() {
        ranking += &csv_line(&stats.ranking_text(&row));
    }
    write_atomic(&dir.join(RANKING_CSV), &ranking)?;
    Ok(stats)
}

/// One shard directory as `merge` reads it.
struct ShardDir {
    name: String,
    shard: Shard,
    runs: csv::Reader<std::io::BufReader<File>>,
    failures: csv::Reader<std::io::BufReader<File>>,
}

/// Reads the filled-in study of a study or shard directory.
pub fn read_study_toml(dir: &Path) -> Result<String, StudyError> {
    let p = dir.join(STUDY_TOML);
    fs::read_to_string(&p).map_err(io(&p))
}

/// What [`merge`] wrote: the merged runs' counts, the shards' time-series format, the
/// statistics.
pub struct Merged<'p> {
    /// how many of the study's runs were ok, diverged, failed
    pub counts: crate::record::Counts,
    /// the format the shards' time series were written in (Parquet when they hold
    /// `runs.parquet`, else MCAP when the plan's scenarios say `"mcap"`, else CSV)
    pub format: TimeseriesFormat,
    /// the whole study's statistics, as [`finalize`] writes them
    pub stats: StudyStats<'p>,
}

/// Merges shard directories of `plan`'s study into `out` (docs/studies.md §4): every shard
/// must hold the same filled-in `study.toml` (the plan's) and all of its runs, and together
/// they must cover every run exactly once; then `runs.csv` and `failures.csv` are merged in
/// run order (streamed) and the statistics written as by a whole run. When the shards hold
/// `runs.parquet` (they were run with Parquet time series), so does `out`, built from the
/// merged `runs.csv` as a whole run builds it; shards of which only some hold it are an
/// error naming one of each.
///
/// Everything is checked before anything is put in place: the merged tables are written
/// under their temporaries while every shard's rows are read and checked, and only then are
/// `study.toml` and the tables renamed into place, so a refused merge leaves `out` as it
/// was.
pub fn merge<'p>(
    plan: &'p Plan,
    shard_dirs: &[PathBuf],
    out: &Path,
) -> Result<Merged<'p>, StudyError> {
    if shard_dirs
        .iter()
        .any(|d| fs::canonicalize(d).ok() == fs::canonicalize(out).ok())
    {
        return Err(DirectoryError::OutIsShard {
            out: out.to_owned(),
        }
        .into());
    }
    let study_toml = plan.study().filled_toml();
    let mut shards = Vec::new();
    for dir in shard_dirs {
        let name = dir.display().to_string();
        // the same study, wherever each shard's files were (StudyFile::same_study)
        if !plan
            .study()
            .same_study(&read_study_toml(dir)?, &dir.join(STUDY_TOML))
        {
            return Err(DirectoryError::OtherStudy {
                shard: name.to_string(),
                first: shard_dirs[0].to_owned(),
            }
            .into());
        }
        let p = dir.join(SHARD_TXT);
        let shard = match fs::read_to_string(&p) {
            Ok(text) => Shard::parse(text.trim())?,
            Err(_) => Shard::WHOLE,
        };
        let reader = |f: &str| -> Result<csv::Reader<std::io::BufReader<File>>, StudyError> {
            let p = dir.join(f);
            let file = File::open(&p).map_err(io(&p))?;
            Ok(csv::ReaderBuilder::new()
                .has_headers(true)
                .from_reader(std::io::BufReader::new(file)))
        };
        shards.push(ShardDir {
            name,
            shard,
            runs: reader(RUNS_CSV)?,
            failures: reader(FAILURES_CSV)?,
        });
    }
    let named: Vec<(String, Shard)> = shards.iter().map(|s| (s.name.clone(), s.shard)).collect();
    check_cover(&named, plan.len())?;
    let (with, without): (Vec<&PathBuf>, Vec<&PathBuf>) = shard_dirs
        .iter()
        .partition(|d| d.join(RUNS_PARQUET).is_file());
    if let (Some(a), Some(b)) = (with.first(), without.first()) {
        return Err(DirectoryError::MixedFormats {
            parquet: RUNS_PARQUET,
            with: a.to_path_buf(),
            without: b.to_path_buf(),
        }
        .into());
    }
    let parquet = without.is_empty();
    fs::create_dir_all(out).map_err(cannot_write(out))?;
    // every destination replaceable before anything is written
    for f in [STUDY_TOML, SHARD_TXT, RUNS_PARQUET] {
        fractrack_results::manifest::ensure_replaceable(&out.join(f))?;
    }
    let mut runs_out = AtomicFile::create(&out.join(RUNS_CSV))?;
    let mut failures_out = AtomicFile::create(&out.join(FAILURES_CSV))?;
    let mut warnings_out = AtomicFile::create(&out.join(warnings::WARNINGS_CSV))?;
    let counts = merge_rows(plan, &mut shards, &mut runs_out, &mut failures_out)?;
    // warnings.csv: every shard's rows of its own runs, in run order (one entry per warning
    // held in memory: 8 bytes and a word)
    let mut all_warnings = Vec::new();
    for (dir, s) in shard_dirs.iter().zip(&shards) {
        let (rows, _) = warnings::read(&dir.join(warnings::WARNINGS_CSV))?;
        all_warnings.extend(rows.into_iter().filter(|(run, _)| s.shard.contains(*run)));
    }
    // by run, each run's own in the order its record gave them (a stable sort), as a whole
    // run writes them
    all_warnings.sort_by_key(|(run, _)| *run);
    write_line(&mut warnings_out, csv_line(&columns::warnings_header()))?;
    for (run, warning) in all_warnings {
        write_line(&mut warnings_out, csv_line(&[run.to_string(), warning]))?;
    }
    // everything checked: now into place
    write_atomic(&out.join(STUDY_TOML), &study_toml)?;
    // only a marker fractrack wrote is removed (fractrack_results::manifest)
    fractrack_results::manifest::remove_if_ours(&out.join(SHARD_TXT))?;
    runs_out.commit()?;
    failures_out.commit()?;
    warnings_out.commit()?;
    if parquet {
        write_runs_parquet(plan, out)?;
    } else {
        fractrack_results::manifest::remove_if_ours(&out.join(RUNS_PARQUET))?;
    }
    Ok(Merged {
        counts,
        // without runs.parquet the shards' runs were not Parquet; which of CSV and MCAP is
        // not recorded, so the plan's own format decides (MCAP when its scenarios say so), as
        // for the whole study run without --format
        format: if parquet {
            TimeseriesFormat::Parquet
        } else {
            match runs_format(plan, &TimeseriesOptions::default()) {
                TimeseriesFormat::Mcap => TimeseriesFormat::Mcap,
                _ => TimeseriesFormat::Csv,
            }
        },
        stats: finalize(plan, out)?,
    })
}

/// Writes `line` to the merged file `f`.
fn write_line(f: &mut AtomicFile, line: String) -> Result<(), StudyError> {
    let p = f.path().to_owned();
    f.write_all(line.as_bytes()).map_err(cannot_write(&p))
}

/// The rows of `runs.csv` and `failures.csv` of every shard, checked and written in run
/// order into `runs_out` and `failures_out` (still under their temporaries); the counts of
/// the runs' statuses.
fn merge_rows(
    plan: &Plan,
    shards: &mut [ShardDir],
    runs_out: &mut AtomicFile,
    failures_out: &mut AtomicFile,
) -> Result<crate::record::Counts, StudyError> {
    let mut counts = crate::record::Counts::default();
    write_line(runs_out, csv_line(&columns::runs_header(plan)))?;
    write_line(failures_out, csv_line(&columns::failures_header()))?;
    let mut record = csv::StringRecord::new();
    for run in 0..plan.len() {
        let Some(s) = shards.iter_mut().find(|s| s.shard.contains(run)) else {
            continue; // check_cover made sure there is one
        };
        let short = |file: &'static str| {
            StudyError::from(DirectoryError::ShardLacksRun {
                shard: s.name.to_string(),
                file,
                run,
                range: s.shard.to_string(),
            })
        };
        if !matches!(s.runs.read_record(&mut record), Ok(true)) {
            return Err(short(RUNS_CSV));
        }
        let row: Vec<String> = record.iter().map(str::to_owned).collect();
        let r = parse_runs_row(plan, &row).map_err(|message| DirectoryError::Table {
            path: Path::new(&s.name.to_string()).join(RUNS_CSV),
            message,
        })?;
        if r.run != run {
            return Err(short(RUNS_CSV));
        }
        counts.add(r.status);
        write_line(runs_out, csv_line(&row))?;
        if r.status != Status::Ok {
            let ok = matches!(s.failures.read_record(&mut record), Ok(true))
                && record.get(0) == Some(run.to_string().as_str());
            if !ok {
                return Err(short(FAILURES_CSV));
            }
            let row: Vec<String> = record.iter().map(str::to_owned).collect();
            write_line(failures_out, csv_line(&row))?;
        }
    }
    for s in shards.iter_mut() {
        if matches!(s.runs.read_record(&mut record), Ok(true)) {
            return Err(DirectoryError::ShardBeyond {
                shard: s.name.to_string(),
                file: RUNS_CSV,
                range: s.shard.to_string(),
            }
            .into());
        }
    }
    Ok(counts)
}

/// Copies the files of a shard's run directory `from` into the merged run directory `to`
/// (created if needed), each through the one atomic writer: a destination fractrack did not
/// write is refused naming it (unless `--force`), every copy is recorded in `to`'s manifest,
/// and an interrupted copy leaves no partial file. Subdirectories are not copied (a run
/// directory has none).
pub fn copy_run_dir(from: &Path, to: &Path) -> Result<(), StudyError> {
    fs::create_dir_all(to).map_err(cannot_write(to))?;
    let mut files: Vec<PathBuf> = Vec::new();
    for entry in fs::read_dir(from).map_err(io(from))? {
        let p = entry.map_err(io(from))?.path();
        let is_file = fs::symlink_metadata(&p)
            .map(|m| m.is_file())
            .unwrap_or(false);
        let ours = p.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
            n != fractrack_results::manifest::MANIFEST_FILE && !n.starts_with('.')
        });
        if is_file && ours {
            files.push(p);
        }
    }
    files.sort();
    for p in files {
        let Some(name) = p.file_name() else { continue };
        let dest = to.join(name);
        let mut out = AtomicFile::create(&dest)?;
        let mut src = File::open(&p).map_err(io(&p))?;
        std::io::copy(&mut src, &mut out).map_err(cannot_write(&dest))?;
        out.commit()?;
    }
    Ok(())
}
