//! Reading a study directory back: a run's time series (`runs/K/timeseries.csv`,
//! `timeseries.parquet` or `run.mcap`, the signals a report draws) and the rows of `runs.csv` and
//! `failures.csv` a report lists (streamed, keeping only those rows).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use crate::error::ResultsError;
use crate::signal::{REPORT_SIGNALS, Series, Signal, T, TimeseriesFormat};
use crate::study::{FAILURES_CSV, RUNS_CSV};

fn csv_error(path: &Path, message: impl std::fmt::Display) -> ResultsError {
    ResultsError::Table {
        path: path.to_owned(),
        message: message.to_string(),
    }
}

/// The signals read back: what a report draws.
const FIGURE_SIGNALS: [Signal; 11] = REPORT_SIGNALS;

/// Reads the report's signals ([`REPORT_SIGNALS`]) of `dir/runs/K/timeseries.csv`, or of its
/// `timeseries.parquet`, or of its `run.mcap` ([`crate::mcap_read`]), the first of them the
/// run has; `Ok(None)` if it has none.
pub fn read_series(dir: &Path, run: u64) -> Result<Option<Series>, ResultsError> {
    let run_dir = dir.join("runs").join(run.to_string());
    let path = run_dir.join(TimeseriesFormat::Csv.file_name());
    let file = match File::open(&path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return match read_parquet(&run_dir.join(TimeseriesFormat::Parquet.file_name()))? {
                Some(series) => Ok(Some(series)),
                None => read_run_mcap(&run_dir.join(TimeseriesFormat::Mcap.file_name())),
            };
        }
        Err(e) => return Err(ResultsError::read(&path, e)),
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(BufReader::new(file));
    let header = reader.headers().map_err(|e| csv_error(&path, e))?.clone();
    let columns: Vec<(usize, Signal)> = header
        .iter()
        .enumerate()
        .filter_map(|(i, name)| {
            FIGURE_SIGNALS
                .iter()
                .find(|s| s.name == name)
                .map(|s| (i, *s))
        })
        .collect();
    if !columns.iter().any(|(_, s)| *s == T) {
        return Err(csv_error(&path, "no column `t`"));
    }
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let mut record = csv::StringRecord::new();
    while reader
        .read_record(&mut record)
        .map_err(|e| csv_error(&path, e))?
    {
        for ((i, s), out) in columns.iter().zip(values.iter_mut()) {
            let text = record.get(*i).unwrap_or("");
            let v: f64 = text.parse().map_err(|_| {
                csv_error(
                    &path,
                    format!("column {} holds {text:?}, not a number", s.name),
                )
            })?;
            out.push(v);
        }
    }
    let mut series = Series::default();
    for ((_, s), v) in columns.into_iter().zip(values) {
        series = series.with(s, v);
    }
    Ok(Some(series))
}

/// The report's signals of a `timeseries.parquet` (one `DOUBLE` column per signal,
/// docs/timeseries.md); `Ok(None)` if there is no such file.
fn read_parquet(path: &Path) -> Result<Option<Series>, ResultsError> {
    use parquet::column::reader::ColumnReader;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let file = match File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(ResultsError::read(path, e)),
    };
    let bad = |m: String| csv_error(path, m);
    let reader = SerializedFileReader::new(file).map_err(|e| bad(e.to_string()))?;
    let schema = reader.metadata().file_metadata().schema_descr_ptr();
    let columns: Vec<(usize, Signal)> = schema
        .columns()
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            FIGURE_SIGNALS
                .iter()
                .find(|s| s.name == c.name())
                .map(|s| (i, *s))
        })
        .collect();
    if !columns.iter().any(|(_, s)| *s == T) {
        return Err(bad("no column `t`".to_owned()));
    }
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    for g in 0..reader.num_row_groups() {
        let group = reader.get_row_group(g).map_err(|e| bad(e.to_string()))?;
        let rows = usize::try_from(group.metadata().num_rows()).unwrap_or(0);
        for ((j, s), out) in columns.iter().zip(values.iter_mut()) {
            let column = group
                .get_column_reader(*j)
                .map_err(|e| bad(e.to_string()))?;
            let ColumnReader::DoubleColumnReader(mut r) = column else {
                return Err(bad(format!("column {} is not DOUBLE", s.name)));
            };
            let mut chunk = Vec::with_capacity(rows);
            let (records, _, _) = r
                .read_records(rows, None, None, &mut chunk)
                .map_err(|e| bad(e.to_string()))?;
            if records != rows {
                return Err(bad(format!(
                    "column {} has {records} of its row group's {rows} rows",
                    s.name
                )));
            }
            out.extend(chunk);
        }
    }
    let mut series = Series::default();
    for ((_, s), v) in columns.into_iter().zip(values) {
        series = series.with(s, v);
    }
    Ok(Some(series))
}

/// The report's signals of a `run.mcap`; `Ok(None)` if there is no such file.
fn read_run_mcap(path: &Path) -> Result<Option<Series>, ResultsError> {
    if !path.exists() {
        return Ok(None);
    }
    crate::mcap_read::read_mcap(path, &FIGURE_SIGNALS).map(Some)
}

/// The rows of `runs.csv` of the runs `wanted` (ascending), as text, and the messages of
/// the first `messages` rows of `failures.csv` with the number of its rows.
pub struct ListedRows {
    /// run → its `runs.csv` fields
    pub runs: BTreeMap<u64, Vec<String>>,
    /// `(run, status, message)` of the first failures
    pub failures: Vec<(String, String, String)>,
    /// how many rows `failures.csv` has
    pub failure_count: usize,
}

/// Streams `runs.csv` and `failures.csv` once more for the rows the report lists.
pub fn listed_rows(
    dir: &Path,
    wanted: &[u64],
    messages: usize,
) -> Result<ListedRows, ResultsError> {
    let read =
        |name: &str| -> Result<(csv::Reader<BufReader<File>>, std::path::PathBuf), ResultsError> {
            let path = dir.join(name);
            let file = File::open(&path).map_err(|e| ResultsError::read(&path, e))?;
            Ok((
                csv::ReaderBuilder::new()
                    .has_headers(true)
                    .from_reader(BufReader::new(file)),
                path,
            ))
        };
    let mut out = ListedRows {
        runs: BTreeMap::new(),
        failures: Vec::new(),
        failure_count: 0,
    };
    let (mut runs, path) = read(RUNS_CSV)?;
    let mut record = csv::StringRecord::new();
    let mut next = wanted.iter().peekable();
    let mut k = 0u64;
    while next.peek().is_some()
        && runs
            .read_record(&mut record)
            .map_err(|e| csv_error(&path, e))?
    {
        if next.peek() == Some(&&k) {
            out.runs
                .insert(k, record.iter().map(str::to_owned).collect());
            next.next();
        }
        k += 1;
    }
    let (mut failures, path) = read(FAILURES_CSV)?;
    while failures
        .read_record(&mut record)
        .map_err(|e| csv_error(&path, e))?
    {
        if out.failures.len() < messages {
            let f = |i: usize| record.get(i).unwrap_or("").to_owned();
            out.failures.push((f(0), f(1), f(2)));
        }
        out.failure_count += 1;
    }
    Ok(out)
}
