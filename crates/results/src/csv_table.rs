//! The numeric CSV tables commands read: `fractrack fis eval --inputs` (a header naming input
//! variables) and `fractrack frac apply --input` (`t,u`). One reader for both, which a fuzz
//! target reaches too.
//!
//! A table is a header of distinct column names, then rows of exactly as many fields, each a
//! finite number (`1e309`, `inf` and `nan` are refused). Fields are trimmed of spaces; blank
//! lines are skipped; quotes are not special (a numeric field never needs them, so `"0` is
//! an error rather than a field running on to the next line). The file is read through the
//! bounded [`LimitedReader`] and parsed row by row as it is read: a file without line ends
//! (`/dev/zero`) or larger than its bound is refused naming the line. Every error names the
//! file, the 1-based line counting every line (blank ones too) and the column by its header
//! name ([`InputCsvError`]).
//!
//! # Example
//! ```
//! use fractrack_results::csv_table::CsvTable;
//! let mut table = CsvTable::new("t, u\n0, 1\n\n0.5, 2\n".as_bytes(), "in.csv").unwrap();
//! assert_eq!(table.header(), ["t", "u"]);
//! let row = table.next_row().unwrap().unwrap();
//! assert_eq!((row.line, row.values), (2, &[0.0, 1.0][..]));
//! let row = table.next_row().unwrap().unwrap();
//! assert_eq!((row.line, row.text(0)), (4, "0.5"));
//! assert!(table.next_row().unwrap().is_none());
//!
//! let mut bad = CsvTable::new("t,u\n0,1e309\n".as_bytes(), "in.csv").unwrap();
//! let e = bad.next_row().unwrap_err().to_string();
//! assert_eq!(e, "in.csv: line 2, column `u`: `1e309` is not a finite number");
//! ```

use std::cell::RefCell;
use std::io::Read;
use std::path::Path;
use std::rc::Rc;

use crate::error::InputCsvError;
use crate::limits::{LimitedReader, LineIndex};

/// A numeric CSV table read row by row (see the module docs).
pub struct CsvTable<R: Read> {
    reader: csv::Reader<LimitedReader<R>>,
    lines: Rc<RefCell<LineIndex>>,
    file: String,
    header: Vec<String>,
    record: csv::ByteRecord,
    values: Vec<f64>,
}

/// One row of a [`CsvTable`].
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    /// the row's 1-based line in the file, every line counted
    pub line: u64,
    /// the value of each column, in the header's order, all finite
    pub values: &'a [f64],
    record: &'a csv::ByteRecord,
}

impl Row<'_> {
    /// The text of column `i` as written (trimmed), e.g. to echo a time exactly.
    pub fn text(&self, i: usize) -> &str {
        self.record
            .get(i)
            .and_then(|b| std::str::from_utf8(b).ok())
            .unwrap_or("")
    }
}

impl CsvTable<std::fs::File> {
    /// Opens the table at `path` (named in errors as the path is written) and reads its header.
    pub fn open(path: &Path) -> Result<Self, InputCsvError> {
        let file = crate::escape::shown(path);
        let inner = std::fs::File::open(path).map_err(|e| InputCsvError {
            file: file.clone(),
            line: None,
            column: None,
            problem: format!("cannot open: {e}"),
        })?;
        Self::new(inner, &file)
    }
}

impl<R: Read> CsvTable<R> {
    /// The table read from `inner`, which errors call `file`; reads the header (every name
    /// UTF-8, none empty, none twice).
    pub fn new(inner: R, file: &str) -> Result<Self, InputCsvError> {
        let lines = Rc::new(RefCell::new(LineIndex::default()));
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .quoting(false)
            .trim(csv::Trim::All)
            .from_reader(LimitedReader::with_index(inner, lines.clone()));
        let err = |line: Option<u64>, column: Option<String>, problem: String| InputCsvError {
            file: file.to_owned(),
            line,
            column,
            problem,
        };
        let raw = reader
            .byte_headers()
            .map_err(|e| csv_error(file, e, None))?
            .clone();
        let line = raw.position().map(|p| p.line()).unwrap_or(1);
        if raw.is_empty() {
            return Err(err(
                Some(line),
                None,
                "no header (expected a line of column names)".to_owned(),
            ));
        }
        let mut header: Vec<String> = Vec::with_capacity(raw.len());
        for (i, name) in raw.iter().enumerate() {
            let name = std::str::from_utf8(name).map_err(|_| {
                err(
                    Some(line),
                    None,
                    format!("the name of column {} is not UTF-8", i + 1),
                )
            })?;
            if name.is_empty() {
                let problem = if raw.len() <= 1 {
                    "no header (expected a line of column names)".to_owned()
                } else {
                    format!("column {} of the header has no name", i + 1)
                };
                return Err(err(Some(line), None, problem));
            }
            if header.iter().any(|h| h == name) {
                return Err(err(
                    Some(line),
                    None,
                    format!("column `{name}` appears twice in the header"),
                ));
            }
            header.push(name.to_owned());
        }
        Ok(Self {
            reader,
            lines,
            file: file.to_owned(),
            values: vec![0.0; header.len()],
            header,
            record: csv::ByteRecord::new(),
        })
    }

    /// The file's name as errors give it.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The column names, in order.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// The next row (`None` at the end of the file).
    pub fn next_row(&mut self) -> Result<Option<Row<'_>>, InputCsvError> {
        let more = self
            .reader
            .read_byte_record(&mut self.record)
            .map_err(|e| csv_error(&self.file, e, Some(&self.lines)))?;
        if !more {
            return Ok(None);
        }
        // the file's line, counting blank lines (which `csv` does not)
        let line = self
            .record
            .position()
            .map_or(0, |p| self.lines.borrow_mut().line_at(p.byte()));
        let err = |column: Option<&str>, problem: String| InputCsvError {
            file: self.file.clone(),
            line: Some(line),
            column: column.map(str::to_owned),
            problem,
        };
        if self.record.len() != self.header.len() {
            return Err(err(
                None,
                format!(
                    "{} field(s), but the header has {} ({})",
                    self.record.len(),
                    self.header.len(),
                    self.header.join(",")
                ),
            ));
        }
        for ((field, name), value) in self.record.iter().zip(&self.header).zip(&mut self.values) {
            let text = std::str::from_utf8(field)
                .map_err(|_| err(Some(name), "the value is not UTF-8".to_owned()))?;
            let v: f64 = text
                .parse()
                .map_err(|_| err(Some(name), format!("`{text}` is not a number")))?;
            if v.is_nan() {
                return Err(err(
                    Some(name),
                    format!("NaN input (`{text}`): a finite number is required"),
                ));
            }
            if v.is_infinite() {
                return Err(err(Some(name), format!("`{text}` is not a finite number")));
            }
            *value = v;
        }
        Ok(Some(Row {
            line,
            values: &self.values,
            record: &self.record,
        }))
    }
}

/// An error of the `csv` parser: a read error (the bounded reader's names its own line) or a
/// malformed record, at the file's line.
fn csv_error(file: &str, e: csv::Error, lines: Option<&Rc<RefCell<LineIndex>>>) -> InputCsvError {
    let line = e.position().map(|p| match lines {
        Some(index) => index.borrow_mut().line_at(p.byte()),
        None => p.line(),
    });
    let (line, problem) = match e.kind() {
        csv::ErrorKind::Io(io) => (None, io.to_string()),
        _ => (line, format!("malformed CSV: {e}")),
    };
    InputCsvError {
        file: file.to_owned(),
        line,
        column: None,
        problem,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(text: &str) -> Result<Vec<(u64, Vec<f64>)>, String> {
        let mut t = CsvTable::new(text.as_bytes(), "in.csv").map_err(|e| e.to_string())?;
        let mut out = Vec::new();
        while let Some(r) = t.next_row().map_err(|e| e.to_string())? {
            out.push((r.line, r.values.to_vec()));
        }
        Ok(out)
    }

    #[test]
    fn rows_name_their_lines_counting_blank_ones() {
        assert_eq!(
            rows("a,b\n1,2\n\n\n 3 , 4 \n").unwrap(),
            [(2, vec![1.0, 2.0]), (5, vec![3.0, 4.0])]
        );
        assert_eq!(
            rows("a\r\n1\r\n\r\n2\r\n").unwrap(),
            [(2, vec![1.0]), (4, vec![2.0])]
        );
        // lone `\r` line ends (found by the csv_read fuzz target: the row was said to be on
        // line 1, the header's)
        assert_eq!(rows("t\r\r\r0").unwrap(), [(4, vec![0.0])]);
        assert_eq!(
            rows("t\r1\r\r2\r").unwrap(),
            [(2, vec![1.0]), (4, vec![2.0])]
        );
    }

    #[test]
    fn every_error_names_the_line_and_the_column_by_name() {
        let cases = [
            (
                "a,b\n1,2\n\n1,x\n",
                "in.csv: line 4, column `b`: `x` is not a number",
            ),
            (
                "a,b\n1,nan\n",
                "in.csv: line 2, column `b`: NaN input (`nan`)",
            ),
            (
                "a,b\n-inf,1\n",
                "in.csv: line 2, column `a`: `-inf` is not a finite number",
            ),
            (
                "a,b\n1,2\n\n1,2,3\n",
                "in.csv: line 4: 3 field(s), but the header has 2 (a,b)",
            ),
            (
                "a,b\n1,\"2\n3\"\n",
                "in.csv: line 2, column `b`: `\"2` is not a number",
            ),
            (
                "a,b\n1,\u{0}\n",
                "in.csv: line 2, column `b`: `\u{0}` is not a number",
            ),
            (
                "a,a\n1,2\n",
                "in.csv: line 1: column `a` appears twice in the header",
            ),
            (
                "a,,b\n1,2,3\n",
                "in.csv: line 1: column 2 of the header has no name",
            ),
            ("", "in.csv: line 1: no header"),
        ];
        for (text, want) in cases {
            let e = rows(text).unwrap_err();
            assert!(e.starts_with(want), "{text:?}: {e}");
        }
        let e = rows("a,b\n1,\u{e9}\n").map(|_| ()).unwrap_err();
        assert!(e.contains("`é` is not a number"), "{e}");
        let bytes: &[u8] = b"a,b\n1,\xff\n";
        let mut t = CsvTable::new(bytes, "in.csv").unwrap();
        let e = t.next_row().unwrap_err().to_string();
        assert_eq!(e, "in.csv: line 2, column `b`: the value is not UTF-8");
    }

    #[test]
    fn endless_input_is_refused_naming_the_line() {
        let e = CsvTable::new(std::io::repeat(b'0'), "/dev/zero")
            .err()
            .unwrap();
        assert_eq!(e.to_string(), "/dev/zero: line 1: longer than 65536 bytes");
        let input = "a\n1\n".as_bytes().chain(std::io::repeat(b'1'));
        let mut t = CsvTable::new(input, "in.csv").unwrap();
        let e = loop {
            match t.next_row() {
                Ok(Some(_)) => {}
                Ok(None) => panic!("an endless file ended"),
                Err(e) => break e.to_string(),
            }
        };
        assert_eq!(e, "in.csv: line 3: longer than 65536 bytes");
    }
}
