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
//! use fractrack_results::signal::OPEN_LOOP_SIGNALS;
//! let mut w = ParquetWriter::new(Vec::new(), &OPEN_LOOP_SIGNALS).unwrap();
//! w.finish().unwrap();
//! let bytes = w.into_inner().unwrap();
//! assert_eq!(&bytes[..4], b"PAR1");
//! ```

use std::io::Write;

use fractrack_results::parquet::{SCHEMA_NAME, TableWriter, signal_columns};

use crate::error::SimError;
use crate::observer::Observer;
use crate::sample::Sample;
use crate::signal::value;
use fractrack_results::signal::Signal;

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
        Ok(self.table.into_inner()?)
    }
}

impl<W: Write + Send> Observer for ParquetWriter<W> {
    fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
        self.table
            .push_doubles(self.signals.iter().map(|sig| value(sig, s)))?;
        Ok(())
    }

    fn finish(&mut self) -> Result<(), SimError> {
        Ok(self.table.finish()?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::SeriesRecorder;
    use crate::observer::{Moded, ObserverMode};
    use crate::scenario::Scenario;
    use fractrack_results::parquet::{
        Column, ColumnType, ROW_GROUP_ROWS, Value, meaning_key, unit_key,
    };
    use fractrack_results::signal::{CLOSED_LOOP_SIGNALS, OPEN_LOOP_SIGNALS};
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
