//! `runs.parquet`: the table of `runs.csv` in Apache Parquet (docs/studies.md §2), written
//! when the study's time series are Parquet ([`runs_format`]).
//!
//! The file is built from `runs.csv` once every run of the directory is in it, by streaming:
//! `runs.csv` is read row by row and written through the one Parquet table writer
//! ([`fractrack_results::parquet::TableWriter`], row groups of
//! [`ROW_GROUP_ROWS`](fractrack_results::parquet::ROW_GROUP_ROWS) rows), so that memory
//! stays bounded however many runs, and through the one atomic writer, so that a reader never
//! sees half a file. Being a function of the text of `runs.csv` alone, it has the same bytes
//! whether the study ran whole, resumed, or in shards merged (a Parquet file cannot be
//! appended to after an interruption, which is why it is not written run by run).
//!
//! Columns, with the names of `runs.csv` and in its order:
//!
//! - `run`, `replicate`, `seed`: `INT64` with the unsigned 64-bit logical type (`uint64` in
//!   pandas and polars; a seed is a full 64-bit value);
//! - each grid and `[random]` key: by the values it can take (all of a grid key's values, a
//!   `choice`'s values; `uniform`, `normal` and `loguniform` draw numbers): all integers →
//!   `INT64`; numbers, integers and floats mixed → `DOUBLE`; all booleans → `BOOLEAN`;
//!   anything else (controller names, file paths, or a key mixing text and numbers) → UTF-8
//!   text holding exactly what `runs.csv` holds;
//! - `status`: UTF-8 text (`ok`, `diverged`, `failed`);
//! - the 13 metrics (and, in a study of tracker runs, the nine path metrics after them;
//!   `success` 1 or 0): optional `DOUBLE`, null where `runs.csv` is empty ("never", or a failed
//!   run's).
//!
//! Units and meanings are in the file's key–value metadata (`unit.<column>`,
//! `meaning.<column>`), as in `timeseries.parquet`.

use std::fs::File;
use std::path::Path;

use fractrack_results::parquet::{Column, ColumnType, TableWriter, Value};
use fractrack_results::signal::TimeseriesFormat;
use fractrack_results::writer::{AtomicFile, WriteError};

use crate::columns::{self, RUNS_LEADING, RUNS_STATUS};
use crate::distribution::Distribution;
use crate::error::{DirectoryError, FileError, StudyError};
use crate::overrides::get_dotted;
use crate::plan::Plan;
use crate::record::parse_runs_row;
use crate::timeseries_options::TimeseriesOptions;

/// The runs table in Parquet.
pub const RUNS_PARQUET: &str = "runs.parquet";

/// Its schema's (message's) name.
pub const RUNS_SCHEMA: &str = "fractrack_runs";

/// The scenario key of the time-series format.
const FORMAT_KEY: &str = "simulation.timeseries_format";

/// The time-series format of a study, in which `runs.parquet` is written besides `runs.csv`
/// when it is Parquet: `--format` when given (`ts.format`), else Parquet when a cell's
/// scenario says `simulation.timeseries_format = "parquet"` (the base scenario's, or a grid
/// key's), else MCAP when one says `"mcap"`, else CSV. It is the format the study's time
/// series are written in (a study whose cells mix formats writes each run in its own; this
/// names the one its tables follow).
pub fn runs_format(plan: &Plan, ts: &TimeseriesOptions) -> TimeseriesFormat {
    ts.format.unwrap_or_else(|| {
        let says = |format: TimeseriesFormat| {
            plan.cells().iter().any(|c| {
                get_dotted(&c.scenario, FORMAT_KEY).and_then(toml::Value::as_str)
                    == Some(format.name())
            })
        };
        if says(TimeseriesFormat::Parquet) {
            TimeseriesFormat::Parquet
        } else if says(TimeseriesFormat::Mcap) {
            TimeseriesFormat::Mcap
        } else {
            TimeseriesFormat::Csv
        }
    })
}

/// The Parquet type of a grid or random key that can take `values` (see the module docs).
fn value_type<'a>(values: impl IntoIterator<Item = &'a toml::Value>) -> ColumnType {
    let (mut ints, mut numbers, mut bools) = (true, true, true);
    for v in values {
        match v {
            toml::Value::Integer(_) => bools = false,
            toml::Value::Float(_) => (ints, bools) = (false, false),
            toml::Value::Boolean(_) => (ints, numbers) = (false, false),
            _ => (ints, numbers, bools) = (false, false, false),
        }
    }
    if ints {
        ColumnType::Int64
    } else if numbers {
        ColumnType::Double
    } else if bools {
        ColumnType::Boolean
    } else {
        ColumnType::Text
    }
}

/// A random key's type: numbers, or by a choice's values.
fn random_type(d: &Distribution) -> ColumnType {
    match d {
        Distribution::Choice { values } => value_type(values),
        _ => ColumnType::Double,
    }
}

/// The columns of `runs.parquet`: the names of [`columns::runs_header`], in its order.
pub fn runs_columns(plan: &Plan) -> Vec<Column> {
    let study = plan.study();
    let scenario_unit = "the scenario key's (docs/scenario-file.md)";
    let mut cols: Vec<Column> = RUNS_LEADING
        .iter()
        .map(|c| Column {
            name: c.name.to_owned(),
            kind: ColumnType::UInt64,
            unit: "1".to_owned(),
            meaning: c.doc.to_owned(),
        })
        .collect();
    cols.extend(study.grid.iter().map(|g| Column {
        name: g.key.clone(),
        kind: value_type(&g.values),
        unit: scenario_unit.to_owned(),
        meaning: format!("the grid key {} (the cell's value)", g.key),
    }));
    cols.extend(study.random.iter().map(|r| Column {
        name: r.key.clone(),
        kind: random_type(&r.dist),
        unit: scenario_unit.to_owned(),
        meaning: format!("the random key {} (the replicate's draw)", r.key),
    }));
    cols.push(Column {
        name: RUNS_STATUS.name.to_owned(),
        kind: ColumnType::Text,
        unit: "1".to_owned(),
        meaning: RUNS_STATUS.doc.to_owned(),
    });
    cols.extend(plan.metric_columns().iter().map(|metric| {
        let k = metric.key;
        let m = Some(metric);
        Column {
            name: k.to_owned(),
            kind: ColumnType::NullableDouble,
            unit: m.map_or(String::new(), |m| m.unit.to_owned()),
            meaning: m.map_or(String::new(), |m| {
                format!("{} (metrics.json's {k}); null: {}", m.label, m.none_text())
            }),
        }
    }));
    debug_assert!(
        cols.iter()
            .map(|c| c.name.as_str())
            .eq(columns::runs_header(plan).iter().map(String::as_str))
    );
    cols
}

/// One field of `runs.csv` as the value of a column of type `kind`.
fn field<'a>(kind: ColumnType, text: &'a str) -> Option<Value<'a>> {
    Some(match kind {
        ColumnType::UInt64 => Value::UInt64(text.parse().ok()?),
        ColumnType::Int64 => Value::Int64(text.parse().ok()?),
        ColumnType::Double => Value::Double(text.parse().ok()?),
        ColumnType::NullableDouble if text.is_empty() => Value::Null,
        ColumnType::NullableDouble => Value::Double(text.parse().ok()?),
        ColumnType::Boolean => Value::Boolean(text.parse().ok()?),
        ColumnType::Text => Value::Text(text),
    })
}

fn write_error(path: &Path, source: std::io::Error) -> StudyError {
    StudyError::Write(WriteError::new(path, source))
}

/// Writes `dir/runs.parquet` from `dir/runs.csv` (streamed; see the module docs). Every row
/// is checked against the plan as [`parse_runs_row`] does.
pub fn write_runs_parquet(plan: &Plan, dir: &Path) -> Result<(), StudyError> {
    let csv_path = dir.join(fractrack_results::study::RUNS_CSV);
    let dest = dir.join(RUNS_PARQUET);
    let file = File::open(&csv_path).map_err(|source| {
        StudyError::from(FileError::Read {
            path: csv_path.clone(),
            source,
        })
    })?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(std::io::BufReader::new(file));
    let bad = |message: String| {
        StudyError::from(DirectoryError::Table {
            path: csv_path.clone(),
            message,
        })
    };
    let cols = runs_columns(plan);
    let header_ok = reader
        .headers()
        .is_ok_and(|h| h.iter().eq(cols.iter().map(|c| c.name.as_str())));
    if !header_ok {
        return Err(bad("its header is not the study's".to_owned()));
    }
    let kinds: Vec<ColumnType> = cols.iter().map(|c| c.kind).collect();
    let mut table = TableWriter::new(AtomicFile::create(&dest)?, RUNS_SCHEMA, cols)
        .map_err(|e| write_error(&dest, e))?;
    let mut record = csv::StringRecord::new();
    let mut row_text: Vec<String> = Vec::new();
    while reader
        .read_record(&mut record)
        .map_err(|e| bad(e.to_string()))?
    {
        row_text.clear();
        row_text.extend(record.iter().map(str::to_owned));
        let r = parse_runs_row(plan, &row_text).map_err(bad)?;
        let values = kinds
            .iter()
            .zip(&row_text)
            .map(|(k, text)| {
                field(*k, text)
                    .ok_or_else(|| bad(format!("run {}: {text:?} is not a value of {k:?}", r.run)))
            })
            .collect::<Result<Vec<_>, _>>()?;
        table.push_row(&values).map_err(|e| write_error(&dest, e))?;
    }
    table
        .into_inner()
        .map_err(|e| write_error(&dest, e))?
        .commit()?;
    Ok(())
}
