//! Apache Parquet files, written by one table writer ([`TableWriter`]): the time series
//! (`timeseries.parquet`, [`ParquetWriter`]: the same columns, values and rows as
//! `timeseries.csv` ([`CsvWriter`](crate::observer::CsvWriter)), each column a required
//! `DOUBLE` holding the exact `f64`, `NaN` where the CSV says `NaN`) and a study's runs table
//! (`runs.parquet`, whose columns the study crate defines: unsigned and signed 64-bit integers,
//! `DOUBLE`s with nulls, booleans and UTF-8 text, [`ColumnType`]).
//!
//! pandas (`pd.read_parquet`), polars (`pl.read_parquet`), R (`arrow::read_parquet`) and MATLAB
//! (`parquetread`) read them in one line. The files are written with the `parquet` crate's
//! low-level writer (no Arrow: it builds in a fraction of the time): format version 1 data
//! pages, `PLAIN` encoding, no dictionary, no compression (the values are smooth `f64`s that
//! general-purpose compression barely shrinks, and writing them costs next to nothing), min/max
//! statistics per column chunk, one row group per [`ROW_GROUP_ROWS`] rows, so that memory
//! stays bounded however many rows.
//!
//! The path of a time-series value, and its copies: the sample's 29 values go into a row-major
//! block of 64 rows (in the L1 cache), which is moved column by column into the row group's
//! column buffers; when a row group is complete each buffer is handed to the crate's column
//! writer, whose `PLAIN` encoder copies it into its page buffer, and whose page assembly copies
//! that once more (the levels and values of a data page are concatenated, even when there
//! are no levels); the page then goes to the file unbuffered (it is larger than the buffers in
//! the way), the kernel's copy into the page cache being the last. The crate's two copies
//! cannot be avoided without writing the pages ourselves.
//!
//! Parquet's schema has no place for a unit, and the crate's writer cannot attach key–value
//! metadata to one column chunk, so the units and meanings go in the file's key–value
//! metadata, one pair per column: `unit.<column>` (e.g. `unit.tau_r = N·m`) and
//! `meaning.<column>` (docs/timeseries.md). Writing is deterministic: a re-run writes the same
//! bytes.
//!
//! # Example
//! ```
//! use fractrack_sim::observer::Observer;
//! use fractrack_sim::parquet_writer::ParquetWriter;
//! use fractrack_sim::signal::OPEN_LOOP_SIGNALS;
//! let mut w = ParquetWriter::new(Vec::new(), &OPEN_LOOP_SIGNALS).unwrap();
//! w.finish().unwrap();
//! let bytes = w.into_inner().unwrap();
//! assert_eq!(&bytes[..4], b"PAR1");
//! ```

use std::io::Write;
use std::sync::Arc;

use parquet::basic::{Compression, Encoding, LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DataType, DoubleType, Int64Type};
use parquet::errors::ParquetError;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{EnabledStatistics, WriterProperties, WriterVersion};
use parquet::file::writer::{SerializedColumnWriter, SerializedFileWriter};
use parquet::schema::types::Type;

use crate::error::SimError;
use crate::observer::Observer;
use crate::run::Sample;
use crate::signal::Signal;

/// Rows per row group: at most this many rows of every column are held in memory, 8 Ki rows ×
/// 29 columns × 8 bytes ≈ 1.9 MB for a closed-loop run, in buffers allocated once and reused.
pub const ROW_GROUP_ROWS: usize = 1 << 13;

/// Rows of an all-`DOUBLE` table ([`TableWriter::push_doubles`], the time series) are
/// gathered row by row into a block of this many rows (64 × 29 × 8 bytes ≈ 15 KB, in the L1
/// cache), then moved column by column into the row group's column buffers: storing each
/// sample's 29 values straight into 29 column buffers of 64 KB each made every store a
/// likely cache miss (three quarters of the writer's time in `fractrack paper`).
const BLOCK_ROWS: usize = 64;

/// The time series' schema (message) name.
pub const SCHEMA_NAME: &str = "fractrack_timeseries";

/// The key–value metadata key of a column's unit: `unit.<name>`.
pub fn unit_key_of(column: &str) -> String {
    format!("unit.{column}")
}

/// The key–value metadata key of a column's meaning: `meaning.<name>`.
pub fn meaning_key_of(column: &str) -> String {
    format!("meaning.{column}")
}

/// The key–value metadata key of `signal`'s unit: `unit.<name>`.
pub fn unit_key(signal: &Signal) -> String {
    unit_key_of(signal.name)
}

/// The key–value metadata key of `signal`'s meaning: `meaning.<name>`.
pub fn meaning_key(signal: &Signal) -> String {
    meaning_key_of(signal.name)
}

fn error(e: ParquetError) -> SimError {
    SimError::Output(match e {
        ParquetError::External(inner) => match inner.downcast::<std::io::Error>() {
            Ok(io) => *io,
            Err(other) => std::io::Error::other(other),
        },
        other => std::io::Error::other(other),
    })
}

fn invalid(message: String) -> SimError {
    SimError::Output(std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        message,
    ))
}

/// What one column of a table holds, and how Parquet stores it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    /// a required `DOUBLE` (any `f64`, `NaN` and infinities included)
    Double,
    /// an optional `DOUBLE`: an `f64` or null ([`Value::Null`])
    NullableDouble,
    /// a required `INT64` (an `i64`)
    Int64,
    /// a required `INT64` with the logical type "unsigned 64-bit integer" (a `u64`; pandas and
    /// polars read it as `uint64`)
    UInt64,
    /// a required `BOOLEAN`
    Boolean,
    /// a required `BYTE_ARRAY` with the logical type String (UTF-8 text)
    Text,
}

/// One column of a table: its name, what it holds, and its unit and meaning (written to the
/// file's key–value metadata as `unit.<name>` and `meaning.<name>`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Column {
    /// the column's name
    pub name: String,
    /// its type
    pub kind: ColumnType,
    /// its unit (SI, `1` for a count or a number without unit)
    pub unit: String,
    /// what it holds
    pub meaning: String,
}

/// One cell of a row handed to [`TableWriter::push_row`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value<'a> {
    /// for a [`ColumnType::Double`] or [`ColumnType::NullableDouble`] column
    Double(f64),
    /// null, for a [`ColumnType::NullableDouble`] column
    Null,
    /// for a [`ColumnType::Int64`] column
    Int64(i64),
    /// for a [`ColumnType::UInt64`] column
    UInt64(u64),
    /// for a [`ColumnType::Boolean`] column
    Boolean(bool),
    /// for a [`ColumnType::Text`] column
    Text(&'a str),
}

impl Value<'_> {
    fn fits(&self, kind: ColumnType) -> bool {
        matches!(
            (self, kind),
            (
                Value::Double(_),
                ColumnType::Double | ColumnType::NullableDouble
            ) | (Value::Null, ColumnType::NullableDouble)
                | (Value::Int64(_), ColumnType::Int64)
                | (Value::UInt64(_), ColumnType::UInt64)
                | (Value::Boolean(_), ColumnType::Boolean)
                | (Value::Text(_), ColumnType::Text)
        )
    }
}

/// The rows of the row group being filled, of one column.
#[derive(Debug)]
enum Buffer {
    Double(Vec<f64>),
    /// the non-null values and every row's definition level (1 = a value, 0 = null)
    NullableDouble {
        values: Vec<f64>,
        levels: Vec<i16>,
    },
    /// `Int64` and `UInt64` (a `u64`'s bits, as Parquet stores it)
    Int64(Vec<i64>),
    Boolean(Vec<bool>),
    Text(Vec<ByteArray>),
}

impl Buffer {
    fn new(kind: ColumnType) -> Self {
        let n = ROW_GROUP_ROWS;
        match kind {
            ColumnType::Double => Buffer::Double(Vec::with_capacity(n)),
            ColumnType::NullableDouble => Buffer::NullableDouble {
                values: Vec::with_capacity(n),
                levels: Vec::with_capacity(n),
            },
            ColumnType::Int64 | ColumnType::UInt64 => Buffer::Int64(Vec::with_capacity(n)),
            ColumnType::Boolean => Buffer::Boolean(Vec::with_capacity(n)),
            ColumnType::Text => Buffer::Text(Vec::with_capacity(n)),
        }
    }

    /// Appends `v`, which [`Value::fits`] the column.
    fn push(&mut self, v: Value<'_>) {
        match (self, v) {
            (Buffer::Double(b), Value::Double(x)) => b.push(x),
            (Buffer::NullableDouble { values, levels }, Value::Double(x)) => {
                values.push(x);
                levels.push(1);
            }
            (Buffer::NullableDouble { levels, .. }, Value::Null) => levels.push(0),
            (Buffer::Int64(b), Value::Int64(x)) => b.push(x),
            (Buffer::Int64(b), Value::UInt64(x)) => b.push(i64::from_ne_bytes(x.to_ne_bytes())),
            (Buffer::Boolean(b), Value::Boolean(x)) => b.push(x),
            (Buffer::Text(b), Value::Text(s)) => b.push(ByteArray::from(s)),
            _ => {}
        }
    }
}

/// The schema: one column per [`Column`], named `schema_name`.
fn schema(schema_name: &str, columns: &[Column]) -> Result<Type, ParquetError> {
    let fields = columns
        .iter()
        .map(|c| {
            let (physical, logical, repetition) = match c.kind {
                ColumnType::Double => (PhysicalType::DOUBLE, None, Repetition::REQUIRED),
                ColumnType::NullableDouble => (PhysicalType::DOUBLE, None, Repetition::OPTIONAL),
                ColumnType::Int64 => (PhysicalType::INT64, None, Repetition::REQUIRED),
                ColumnType::UInt64 => (
                    PhysicalType::INT64,
                    Some(LogicalType::integer(64, false)),
                    Repetition::REQUIRED,
                ),
                ColumnType::Boolean => (PhysicalType::BOOLEAN, None, Repetition::REQUIRED),
                ColumnType::Text => (
                    PhysicalType::BYTE_ARRAY,
                    Some(LogicalType::String),
                    Repetition::REQUIRED,
                ),
            };
            Type::primitive_type_builder(&c.name, physical)
                .with_repetition(repetition)
                .with_logical_type(logical)
                .build()
                .map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Type::group_type_builder(schema_name)
        .with_fields(fields)
        .build()
}

/// The writer's settings (see the module docs) and the units and meanings of `columns`.
fn properties(columns: &[Column]) -> WriterProperties {
    let mut metadata = Vec::with_capacity(2 * columns.len());
    for c in columns {
        metadata.push(KeyValue::new(unit_key_of(&c.name), c.unit.clone()));
        metadata.push(KeyValue::new(meaning_key_of(&c.name), c.meaning.clone()));
    }
    WriterProperties::builder()
        .set_writer_version(WriterVersion::PARQUET_1_0)
        .set_compression(Compression::UNCOMPRESSED)
        .set_dictionary_enabled(false)
        .set_encoding(Encoding::PLAIN)
        .set_statistics_enabled(EnabledStatistics::Chunk)
        .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
        .set_created_by(format!("fractrack {}", env!("CARGO_PKG_VERSION")))
        .set_key_value_metadata(Some(metadata))
        .build()
}

/// Writes a table row by row as Parquet (see the module docs): every [`ROW_GROUP_ROWS`] rows
/// one row group, so that at most that many rows are held. [`TableWriter::finish`] writes the
/// last row group; [`TableWriter::into_inner`] the footer, handing the writer back.
pub struct TableWriter<W: Write + Send> {
    out: Option<SerializedFileWriter<W>>,
    columns: Vec<Column>,
    buffers: Vec<Buffer>,
    /// every column is a [`ColumnType::Double`] (rows can come as [`TableWriter::push_doubles`])
    all_double: bool,
    /// the latest rows of [`TableWriter::push_doubles`], row-major, not yet in `buffers`
    /// (at most [`BLOCK_ROWS`])
    block: Vec<f64>,
    /// rows in the buffers
    buffered: usize,
    rows: usize,
    finished: bool,
}

impl<W: Write + Send> std::fmt::Debug for TableWriter<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TableWriter")
            .field("columns", &self.columns)
            .field("rows", &self.rows)
            .finish_non_exhaustive()
    }
}

impl<W: Write + Send> TableWriter<W> {
    /// A writer of a table of `columns` into `out`, its schema named `schema_name` (the file's
    /// magic bytes are written now). Two columns of one name are an error naming it.
    pub fn new(out: W, schema_name: &str, columns: Vec<Column>) -> Result<Self, SimError> {
        for (i, c) in columns.iter().enumerate() {
            if columns[..i].iter().any(|d| d.name == c.name) {
                return Err(invalid(format!("two columns named `{}`", c.name)));
            }
        }
        let schema = schema(schema_name, &columns).map_err(error)?;
        let out = SerializedFileWriter::new(out, Arc::new(schema), Arc::new(properties(&columns)))
            .map_err(error)?;
        let all_double = columns.iter().all(|c| c.kind == ColumnType::Double);
        Ok(Self {
            out: Some(out),
            buffers: columns.iter().map(|c| Buffer::new(c.kind)).collect(),
            all_double,
            block: Vec::with_capacity(if all_double {
                BLOCK_ROWS * columns.len()
            } else {
                0
            }),
            columns,
            buffered: 0,
            rows: 0,
            finished: false,
        })
    }

    /// The columns.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// Number of rows handed to the writer so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Appends one row, a value per column in order; a row of the wrong length, or a value
    /// that does not fit its column, is an error naming the column (and nothing is appended).
    pub fn push_row(&mut self, row: &[Value<'_>]) -> Result<(), SimError> {
        if row.len() != self.columns.len() {
            return Err(invalid(format!(
                "a row of {} values for {} columns",
                row.len(),
                self.columns.len()
            )));
        }
        if let Some((c, v)) = self.columns.iter().zip(row).find(|(c, v)| !v.fits(c.kind)) {
            return Err(invalid(format!(
                "column `{}` ({:?}) cannot hold {v:?}",
                c.name, c.kind
            )));
        }
        self.unblock();
        for (buffer, v) in self.buffers.iter_mut().zip(row) {
            buffer.push(*v);
        }
        self.row_added()
    }

    /// Appends one row of a table whose every column is a [`ColumnType::Double`] (the time
    /// series): `values` in column order.
    pub fn push_doubles(
        &mut self,
        values: impl ExactSizeIterator<Item = f64>,
    ) -> Result<(), SimError> {
        if !self.all_double || values.len() != self.columns.len() {
            return Err(invalid(format!(
                "{} numbers for {} columns{}",
                values.len(),
                self.columns.len(),
                if self.all_double {
                    ""
                } else {
                    " that are not all DOUBLE"
                }
            )));
        }
        let n = self.columns.len();
        let before = self.block.len();
        self.block.extend(values.take(n));
        if self.block.len() != before + n {
            self.block.truncate(before);
            return Err(invalid(format!("fewer numbers than the {n} columns")));
        }
        if self.block.len() >= BLOCK_ROWS * n {
            self.unblock();
        }
        self.row_added()
    }

    /// Moves the rows of `block` into the column buffers.
    fn unblock(&mut self) {
        let n = self.columns.len();
        if self.block.is_empty() || n == 0 {
            return;
        }
        for (j, buffer) in self.buffers.iter_mut().enumerate() {
            if let Buffer::Double(b) = buffer {
                b.extend(self.block[j..].iter().step_by(n));
            }
        }
        self.block.clear();
    }

    fn row_added(&mut self) -> Result<(), SimError> {
        self.rows += 1;
        self.buffered += 1;
        if self.buffered >= ROW_GROUP_ROWS {
            self.flush_row_group()?;
        }
        Ok(())
    }

    /// Writes the buffered rows as one row group.
    fn flush_row_group(&mut self) -> Result<(), SimError> {
        if self.buffered == 0 {
            return Ok(());
        }
        self.unblock();
        let out = self.out.as_mut().ok_or_else(closed)?;
        let mut group = out.next_row_group().map_err(error)?;
        for buffer in &mut self.buffers {
            let mut column = group
                .next_column()
                .map_err(error)?
                .ok_or_else(|| error(ParquetError::General("missing column".to_owned())))?;
            match buffer {
                Buffer::Double(v) => write_values::<DoubleType>(&mut column, v, None)?,
                Buffer::NullableDouble { values, levels } => {
                    write_values::<DoubleType>(&mut column, values, Some(levels))?;
                    levels.clear();
                }
                Buffer::Int64(v) => write_values::<Int64Type>(&mut column, v, None)?,
                Buffer::Boolean(v) => write_values::<BoolType>(&mut column, v, None)?,
                Buffer::Text(v) => write_values::<ByteArrayType>(&mut column, v, None)?,
            }
            column.close().map_err(error)?;
        }
        group.close().map_err(error)?;
        self.buffered = 0;
        Ok(())
    }

    /// Writes the last rows as a row group (once; later calls do nothing).
    pub fn finish(&mut self) -> Result<(), SimError> {
        if self.finished {
            return Ok(());
        }
        self.flush_row_group()?;
        self.finished = true;
        Ok(())
    }

    /// Writes the last rows and the footer, and hands back the underlying writer.
    pub fn into_inner(mut self) -> Result<W, SimError> {
        self.finish()?;
        let out = self.out.take().ok_or_else(closed)?;
        out.into_inner().map_err(error)
    }
}

/// Hands a column chunk's `values` (and definition `levels`, for an optional column) to its
/// writer, and empties `values`.
fn write_values<T: DataType>(
    column: &mut SerializedColumnWriter<'_>,
    values: &mut Vec<T::T>,
    levels: Option<&[i16]>,
) -> Result<(), SimError> {
    column
        .typed::<T>()
        .write_batch(values, levels, None)
        .map_err(error)?;
    values.clear();
    Ok(())
}

fn closed() -> SimError {
    error(ParquetError::General(
        "the Parquet writer is already closed".to_owned(),
    ))
}

/// Writes one Parquet row per sample it is handed: the values of its [`Signal`]s, one
/// `DOUBLE` column each, in order. Decimate with
/// [`ObserverMode::Every`](crate::observer::ObserverMode::Every). [`Observer::finish`]
/// writes the last row group; [`ParquetWriter::into_inner`] the footer, handing the writer
/// back.
pub struct ParquetWriter<W: Write + Send> {
    /// boxed: the writer is large, and a run's outputs hold a CSV or a Parquet writer
    table: Box<TableWriter<W>>,
    signals: &'static [Signal],
}

impl<W: Write + Send> std::fmt::Debug for ParquetWriter<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParquetWriter")
            .field("signals", &self.signals)
            .field("rows", &self.table.rows())
            .finish_non_exhaustive()
    }
}

/// The time series' columns: one required `DOUBLE` per signal, with its unit and meaning.
pub fn signal_columns(signals: &[Signal]) -> Vec<Column> {
    signals
        .iter()
        .map(|s| Column {
            name: s.name.to_owned(),
            kind: ColumnType::Double,
            unit: s.unit.to_owned(),
            meaning: s.meaning.to_owned(),
        })
        .collect()
}

impl<W: Write + Send> ParquetWriter<W> {
    /// A writer of the columns `signals` into `out` (the file's magic bytes are written now).
    pub fn new(out: W, signals: &'static [Signal]) -> Result<Self, SimError> {
        Ok(Self {
            table: Box::new(TableWriter::new(out, SCHEMA_NAME, signal_columns(signals))?),
            signals,
        })
    }

    /// The columns.
    pub fn signals(&self) -> &'static [Signal] {
        self.signals
    }

    /// Number of rows handed to the writer so far.
    pub fn rows(&self) -> usize {
        self.table.rows()
    }

    /// Writes the last rows and the footer, and hands back the underlying writer.
    pub fn into_inner(self) -> Result<W, SimError> {
        self.table.into_inner()
    }
}

impl<W: Write + Send> Observer for ParquetWriter<W> {
    fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
        self.table
            .push_doubles(self.signals.iter().map(|sig| sig.of(s)))
    }

    fn finish(&mut self) -> Result<(), SimError> {
        self.table.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::{Moded, ObserverMode};
    use crate::scenario::Scenario;
    use crate::signal::{CLOSED_LOOP_SIGNALS, OPEN_LOOP_SIGNALS, SeriesRecorder};
    use parquet::column::reader::ColumnReader;
    use parquet::file::reader::{FileReader, SerializedFileReader};

    /// A file's column names, columns, and key–value metadata.
    type Table = (Vec<String>, Vec<Vec<f64>>, Vec<(String, String)>);

    /// The columns of a Parquet file, read back with the crate's reader, and its metadata.
    fn read_back(bytes: &[u8]) -> Table {
        let file = tempfile::tempfile().unwrap();
        std::io::Write::write_all(&mut &file, bytes).unwrap();
        let reader = SerializedFileReader::new(file).unwrap();
        let meta = reader.metadata().file_metadata();
        let schema = meta.schema_descr();
        let names: Vec<String> = schema
            .columns()
            .iter()
            .map(|c| c.name().to_owned())
            .collect();
        let kv = meta
            .key_value_metadata()
            .unwrap()
            .iter()
            .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
            .collect();
        let mut columns = vec![Vec::new(); names.len()];
        for g in 0..reader.num_row_groups() {
            let group = reader.get_row_group(g).unwrap();
            for (j, column) in columns.iter_mut().enumerate() {
                let ColumnReader::DoubleColumnReader(mut r) = group.get_column_reader(j).unwrap()
                else {
                    panic!("column {j} is not DOUBLE");
                };
                let rows = group.metadata().num_rows() as usize;
                let mut values = Vec::new();
                let (records, _, _) = r.read_records(rows, None, None, &mut values).unwrap();
                assert_eq!(records, rows);
                column.extend(values);
            }
        }
        (names, columns, kv)
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// The Parquet writer and a recorder in memory on one run (decimated alike): the file
    /// read back holds the recorded values, column for column, bit for bit (the CLI's tests
    /// compare it with `timeseries.csv`).
    fn check(text: &str, signals: &'static [Signal], every: usize) {
        let built = Scenario::from_toml_str(text, "test")
            .unwrap()
            .build()
            .unwrap();
        let mut memory = Moded {
            inner: SeriesRecorder::new(signals),
            mode: ObserverMode::Every(every),
        };
        let mut pq = Moded {
            inner: ParquetWriter::new(Vec::new(), signals).unwrap(),
            mode: ObserverMode::Every(every),
        };
        {
            let mut observers: Vec<&mut dyn Observer> = vec![&mut memory, &mut pq];
            built.run(&mut observers).unwrap();
        }
        let rows = pq.inner.rows();
        let bytes = pq.inner.into_inner().unwrap();
        let (names, cols, kv) = read_back(&bytes);
        let series = memory.inner.series;
        assert_eq!(series.len(), rows);
        assert_eq!(names, signals.iter().map(|s| s.name).collect::<Vec<_>>());
        for ((name, a), sig) in names.iter().zip(&cols).zip(signals) {
            let b = series.values(sig);
            assert_eq!(a.len(), b.len(), "{name}");
            for (k, (x, y)) in a.iter().zip(b).enumerate() {
                assert!(same(*x, *y), "{name}[{k}]: parquet {x:e}, recorded {y:e}");
            }
        }
        for s in signals {
            assert!(kv.contains(&(unit_key(s), s.unit.to_owned())), "{}", s.name);
            assert!(
                kv.contains(&(meaning_key(s), s.meaning.to_owned())),
                "{}",
                s.name
            );
        }
    }

    #[test]
    fn parquet_reads_back_as_the_values_exactly() {
        // 20 001 samples: three row groups
        check(
            "[trajectory]\nkind = \"lemniscate\"\n[controller]\nkind = \"pid\"\n\
             [simulation]\nduration = 20.0\n",
            &CLOSED_LOOP_SIGNALS,
            1,
        );
        check(
            "[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"fuzzy-fopidf\"\n\
             [simulation]\nduration = 2.0\n",
            &CLOSED_LOOP_SIGNALS,
            3,
        );
        // decimated, NaN-free open loop, an odd stride ending on the last sample
        check(
            "[controller]\nkind = \"open-loop\"\ntorques = [0.1, 0.08]\n\
             [simulation]\nduration = 1.0\n",
            &OPEN_LOOP_SIGNALS,
            7,
        );
    }

    #[test]
    fn a_table_of_every_column_type_reads_back_and_refuses_a_wrong_value() {
        use parquet::record::Field;
        let col = |name: &str, kind| Column {
            name: name.to_owned(),
            kind,
            unit: "1".to_owned(),
            meaning: format!("the {name}"),
        };
        let cols = vec![
            col("u", ColumnType::UInt64),
            col("i", ColumnType::Int64),
            col("x", ColumnType::Double),
            col("m", ColumnType::NullableDouble),
            col("b", ColumnType::Boolean),
            col("s", ColumnType::Text),
        ];
        let mut w = TableWriter::new(Vec::new(), "t", cols.clone()).unwrap();
        let rows = ROW_GROUP_ROWS + 3; // two row groups
        let text: Vec<String> = (0..rows).map(|k| format!("c{k}·")).collect();
        for (k, t) in text.iter().enumerate() {
            let m = if k % 3 == 0 {
                Value::Null
            } else {
                Value::Double(k as f64 / 7.0)
            };
            w.push_row(&[
                Value::UInt64(u64::MAX - k as u64),
                Value::Int64(-(k as i64)),
                Value::Double(if k == 1 { f64::NAN } else { 0.5 * k as f64 }),
                m,
                Value::Boolean(k % 2 == 0),
                Value::Text(t),
            ])
            .unwrap();
        }
        // a wrong row appends nothing
        let e = w.push_row(&[Value::Null; 6]).unwrap_err();
        assert!(e.to_string().contains("column `u`"), "{e}");
        assert!(w.push_row(&[Value::Null]).is_err());
        assert!(w.push_doubles([1.0; 6].into_iter()).is_err());
        assert_eq!(w.rows(), rows);
        let bytes = w.into_inner().unwrap();
        let file = tempfile::tempfile().unwrap();
        std::io::Write::write_all(&mut &file, &bytes).unwrap();
        let reader = SerializedFileReader::new(file).unwrap();
        assert_eq!(reader.num_row_groups(), 2);
        let kv = reader
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .unwrap();
        assert!(
            kv.iter()
                .any(|k| k.key == "meaning.s" && k.value.as_deref() == Some("the s"))
        );
        let mut n = 0;
        for (k, row) in reader.get_row_iter(None).unwrap().enumerate() {
            let row = row.unwrap();
            let f: Vec<Field> = row.get_column_iter().map(|(_, f)| f.clone()).collect();
            assert_eq!(f[0], Field::ULong(u64::MAX - k as u64));
            assert_eq!(f[1], Field::Long(-(k as i64)));
            match (k, &f[2]) {
                (1, Field::Double(x)) => assert!(x.is_nan()),
                (_, x) => assert_eq!(*x, Field::Double(0.5 * k as f64)),
            }
            let m = if k % 3 == 0 {
                Field::Null
            } else {
                Field::Double(k as f64 / 7.0)
            };
            assert_eq!(f[3], m);
            assert_eq!(f[4], Field::Bool(k % 2 == 0));
            assert_eq!(f[5], Field::Str(text[k].clone()));
            n += 1;
        }
        assert_eq!(n, rows);
        assert!(TableWriter::new(Vec::new(), "t", vec![cols[0].clone(), cols[0].clone()]).is_err());
    }

    #[test]
    fn an_empty_series_is_a_valid_file_and_writing_is_deterministic() {
        let mut w = ParquetWriter::new(Vec::new(), &OPEN_LOOP_SIGNALS).unwrap();
        w.finish().unwrap();
        let bytes = w.into_inner().unwrap();
        let (names, cols, _) = read_back(&bytes);
        assert_eq!(names.len(), OPEN_LOOP_SIGNALS.len());
        assert!(cols.iter().all(Vec::is_empty));
        let again = ParquetWriter::new(Vec::new(), &OPEN_LOOP_SIGNALS)
            .unwrap()
            .into_inner()
            .unwrap();
        assert_eq!(bytes, again);
    }
}
