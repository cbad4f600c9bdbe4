//! Bounded reading of the text files a command reads (waypoint tables, input CSVs): a file
//! larger than [`MAX_INPUT_BYTES`] or with a line longer than [`MAX_LINE_BYTES`] is refused
//! with an error naming the line, before it can exhaust memory (`/dev/zero`, a runaway file).

use std::cell::RefCell;
use std::collections::VecDeque;
use std::io::{self, BufRead, BufReader, Read};
use std::path::Path;
use std::rc::Rc;

/// Largest text file a command reads, bytes (64 MiB).
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Longest line of a text file a command reads, bytes (64 KiB).
pub const MAX_LINE_BYTES: u64 = 64 << 10;

/// A reader that fails (with [`io::ErrorKind::InvalidData`], naming the 1-based line) once the
/// text exceeds [`MAX_INPUT_BYTES`] or one line exceeds [`MAX_LINE_BYTES`].
#[derive(Debug)]
pub struct LimitedReader<R> {
    inner: R,
    total: u64,
    line: u64,
    line_len: u64,
    /// whether the previous byte was `\r` (a `\r\n` line end starts there)
    after_cr: bool,
    index: Option<Rc<RefCell<LineIndex>>>,
}

impl<R: Read> LimitedReader<R> {
    /// Wraps `inner`.
    pub fn new(inner: R) -> Self {
        Self {
            inner,
            total: 0,
            line: 1,
            line_len: 0,
            after_cr: false,
            index: None,
        }
    }

    /// Wraps `inner`, noting its line ends in `index` (so that a parser that reports byte
    /// offsets, such as the `csv` crate, which does not count blank lines, can name the line).
    pub fn with_index(inner: R, index: Rc<RefCell<LineIndex>>) -> Self {
        Self {
            index: Some(index),
            ..Self::new(inner)
        }
    }
}

/// The line ends a [`LimitedReader`] has read: maps a byte offset to its 1-based line,
/// counting every line. Offsets must be asked in increasing order (records in file order);
/// line ends before the asked offset are forgotten, so the index stays as small as the
/// parser's read-ahead.
#[derive(Debug, Default)]
pub struct LineIndex {
    before: u64,
    /// per line end: the offset where it starts (`\r` of `\r\n`, or `\n`) and the offset
    /// of the next line
    ends: VecDeque<(u64, u64)>,
}

impl LineIndex {
    /// The 1-based line of the first byte at or after offset `byte` that is not part of a line
    /// end or a blank line (a CSV record's position is the end of the previous record, before
    /// any blank lines).
    pub fn line_at(&mut self, mut byte: u64) -> u64 {
        while let Some(&(end, next)) = self.ends.front() {
            if end > byte {
                break;
            }
            if byte < next {
                // within a line end (a parser may report the `\n` of a `\r\n`): the record
                // starts after it, on a later line if this one is blank
                byte = next;
            }
            self.ends.pop_front();
            self.before += 1;
        }
        self.before + 1
    }
}

impl<R> LimitedReader<R> {
    /// Notes a line end from `end` to `next` (the next line's first byte) in the index.
    fn note_end(&self, end: u64, next: u64) {
        if let Some(index) = &self.index {
            index.borrow_mut().ends.push_back((end, next));
        }
    }
}

impl<R: Read> Read for LimitedReader<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        if n == 0 && !buf.is_empty() && self.after_cr {
            // the file ends with a lone `\r`
            self.note_end(self.total - 1, self.total);
            self.after_cr = false;
        }
        for &b in &buf[..n] {
            self.total += 1;
            if self.total > MAX_INPUT_BYTES {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidData,
                    format!(
                        "line {}: the file is larger than {MAX_INPUT_BYTES} bytes",
                        self.line
                    ),
                ));
            }
            if b == b'\n' {
                if let Some(index) = &self.index {
                    let end = self.total - 1 - u64::from(self.after_cr);
                    index.borrow_mut().ends.push_back((end, self.total));
                }
                self.line += 1;
                self.line_len = 0;
                self.after_cr = false;
            } else {
                if self.after_cr {
                    // a `\r` not followed by `\n` ends a line too (the `csv` parser splits
                    // records there)
                    self.note_end(self.total - 2, self.total - 1);
                }
                self.after_cr = b == b'\r';
                self.line_len += 1;
                if self.line_len > MAX_LINE_BYTES {
                    return Err(io::Error::new(
                        io::ErrorKind::InvalidData,
                        format!("line {}: longer than {MAX_LINE_BYTES} bytes", self.line),
                    ));
                }
            }
        }
        Ok(n)
    }
}

/// Reads the UTF-8 text of `path` within the limits of [`LimitedReader`]; text that is not
/// UTF-8 is an error naming the line and column (1-based) of the first bad byte.
pub fn read_text(path: &Path) -> io::Result<String> {
    let mut bytes = Vec::new();
    LimitedReader::new(std::fs::File::open(path)?).read_to_end(&mut bytes)?;
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
        let start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let column = String::from_utf8_lossy(&good[start..]).chars().count() + 1;
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("line {line}, column {column}: not valid UTF-8"),
        )
    })
}

/// A text file read one line at a time within the limits of [`LimitedReader`], so that a
/// reader (the waypoint table's) parses it as it is read instead of holding it whole. A line
/// that is not UTF-8 is an error naming its line and column (1-based), as in [`read_text`].
///
/// # Example
/// ```
/// use fractrack_results::limits::Lines;
/// let mut lines = Lines::new("t,x,y\r\n0,0,0\n".as_bytes());
/// assert_eq!(lines.next_line().unwrap(), Some("t,x,y\r")); // only `\n` is removed
/// assert_eq!(lines.next_line().unwrap(), Some("0,0,0"));
/// assert_eq!(lines.next_line().unwrap(), None);
/// let mut bad = Lines::new(&b"ok\nn\xc3\xa9\xff\n"[..]);
/// bad.next_line().unwrap();
/// assert_eq!(bad.next_line().unwrap_err().to_string(), "line 2, column 3: not valid UTF-8");
/// ```
#[derive(Debug)]
pub struct Lines<R> {
    inner: BufReader<LimitedReader<R>>,
    buf: Vec<u8>,
    line: u64,
}

impl Lines<std::fs::File> {
    /// The lines of the file at `path`.
    pub fn open(path: &Path) -> io::Result<Self> {
        Ok(Self::new(std::fs::File::open(path)?))
    }
}

impl<R: Read> Lines<R> {
    /// The lines of `inner`.
    pub fn new(inner: R) -> Self {
        Self {
            inner: BufReader::new(LimitedReader::new(inner)),
            buf: Vec::new(),
            line: 0,
        }
    }

    /// The next line without its `\n` (`None` at the end); an error of the bounded reader or
    /// a line that is not UTF-8 names its line.
    pub fn next_line(&mut self) -> io::Result<Option<&str>> {
        self.buf.clear();
        if self.inner.read_until(b'\n', &mut self.buf)? == 0 {
            return Ok(None);
        }
        self.line += 1;
        if self.buf.last() == Some(&b'\n') {
            self.buf.pop();
        }
        match std::str::from_utf8(&self.buf) {
            Ok(text) => Ok(Some(text)),
            Err(e) => {
                let good = &self.buf[..e.valid_up_to()];
                let column = String::from_utf8_lossy(good).chars().count() + 1;
                Err(io::Error::new(
                    io::ErrorKind::InvalidData,
                    format!("line {}, column {column}: not valid UTF-8", self.line),
                ))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_endless_line_is_refused_naming_its_line() {
        let mut r = LimitedReader::new(io::repeat(b'0'));
        let e = io::copy(&mut r, &mut io::sink()).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidData);
        assert_eq!(e.to_string(), "line 1: longer than 65536 bytes");
        let mut r = LimitedReader::new(io::repeat(b'\n'));
        let e = io::copy(&mut r, &mut io::sink()).unwrap_err();
        assert!(e.to_string().contains("larger than 67108864 bytes"), "{e}");
        let mut r = LimitedReader::new("a\nbb\n".as_bytes());
        let mut s = String::new();
        r.read_to_string(&mut s).unwrap();
        assert_eq!(s, "a\nbb\n");
    }

    #[test]
    fn lines_are_bounded_like_the_reader() {
        let mut endless = Lines::new(io::repeat(b'0'));
        let e = endless.next_line().unwrap_err();
        assert_eq!(e.to_string(), "line 1: longer than 65536 bytes");
        let mut lines = Lines::new("a\n\nb".as_bytes());
        let mut seen = Vec::new();
        while let Some(l) = lines.next_line().unwrap() {
            seen.push(l.to_owned());
        }
        assert_eq!(seen, ["a", "", "b"]);
    }

    #[test]
    fn the_index_counts_blank_lines() {
        let index = Rc::new(RefCell::new(LineIndex::default()));
        let mut r = LimitedReader::with_index("a\n\n\nb\nc".as_bytes(), index.clone());
        io::copy(&mut r, &mut io::sink()).unwrap();
        let mut i = index.borrow_mut();
        assert_eq!([i.line_at(0), i.line_at(2), i.line_at(6)], [1, 4, 5]);
        drop(i);
        // CRLF blank lines too
        let index = Rc::new(RefCell::new(LineIndex::default()));
        let mut r = LimitedReader::with_index("a\r\n\r\n\r\nb\r\n".as_bytes(), index.clone());
        io::copy(&mut r, &mut io::sink()).unwrap();
        let mut i = index.borrow_mut();
        assert_eq!([i.line_at(0), i.line_at(3)], [1, 4]);
    }

    #[test]
    fn text_that_is_not_utf8_names_its_line_and_column() {
        let dir = std::env::temp_dir().join(format!("fractrack-limits-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bad.toml");
        std::fs::write(&path, b"[robot]\nmass = 1\nn\xc3\xa9\xff = 2\n").unwrap();
        let e = read_text(&path).unwrap_err();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(e.to_string(), "line 3, column 3: not valid UTF-8");
    }
}
