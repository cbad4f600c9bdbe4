//! Apache Parquet files, written by one table writer ([`TableWriter`]): the time series
//! (`timeseries.parquet`, which the simulator's `ParquetWriter` observer writes: the same
//! columns, values and rows as `timeseries.csv`, each column a required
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
//! use fractrack_results::parquet::{SCHEMA_NAME, TableWriter, signal_columns};
//! use fractrack_results::signal::{T, X};
//! let mut w = TableWriter::new(Vec::new(), SCHEMA_NAME, signal_columns(&[T, X])).unwrap();
//! w.push_doubles([0.0, 1.5].into_iter()).unwrap();
//! w.finish().unwrap();
//! let bytes = w.into_inner().unwrap();
//! assert_eq!(&bytes[..4], b"PAR1");
//! ```

use std::io::{self, Write};
use std::sync::Arc;

use parquet::basic::{Compression, Encoding, LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DataType, DoubleType, Int64Type};
use parquet::errors::ParquetError;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{EnabledStatistics, WriterProperties, WriterVersion};
use parquet::file::writer::{SerializedColumnWriter, SerializedFileWriter};
use parquet::schema::types::Type;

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

fn error(e: ParquetError) -> io::Error {
    match e {
        ParquetError::External(inner) => match inner.downcast::<io::Error>() {
            Ok(io) => *io,
            Err(other) => io::Error::other(other),
        },
        other => io::Error::other(other),
    }
}

fn invalid(message: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, message)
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
    pub fn new(out: W, schema_name: &str, columns: Vec<Column>) -> io::Result<Self> {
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
    pub fn push_row(&mut self, row: &[Value<'_>]) -> io::Result<()> {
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
    pub fn push_doubles(&mut self, values: impl ExactSizeIterator<Item = f64>) -> io::Result<()> {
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

    fn row_added(&mut self) -> io::Result<()> {
        self.rows += 1;
        self.buffered += 1;
        if self.buffered >= ROW_GROUP_ROWS {
            self.flush_row_group()?;
        }
        Ok(())
    }

    /// Writes the buffered rows as one row group.
    fn flush_row_group(&mut self) -> io::Result<()> {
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
    pub fn finish(&mut self) -> io::Result<()> {
        if self.finished {
            return Ok(());
        }
        self.flush_row_group()?;
        self.finished = true;
        Ok(())
    }

    /// Writes the last rows and the footer, and hands back the underlying writer.
    pub fn into_inner(mut self) -> io::Result<W> {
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
) -> io::Result<()> {
    column
        .typed::<T>()
        .write_batch(values, levels, None)
        .map_err(error)?;
    values.clear();
    Ok(())
}

fn closed() -> io::Error {
    error(ParquetError::General(
        "the Parquet writer is already closed".to_owned(),
    ))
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
