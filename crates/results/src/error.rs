//! The crate's one error type.

pub use crate::metric::UnknownMetric;
pub use crate::write_error::WriteError;

/// Everything that can go wrong in `fractrack-results`: a file that could not be written
/// (naming it), a numeric input table that is malformed (naming the file, line and column), a
/// metric key that is not one of [`crate::metric::METRICS`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ResultsError {
    /// A file could not be written, replaced or removed.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// A numeric CSV table a command reads ([`crate::csv_table`]) is malformed or holds a value
    /// that is not a finite number.
    #[error(transparent)]
    InputCsv(#[from] InputCsvError),
    /// A file of a study directory could not be opened or read.
    #[error("I/O error on {}: {source}", crate::escape::shown(path))]
    Read {
        /// the file
        path: std::path::PathBuf,
        /// the operating system's error
        #[source]
        source: std::io::Error,
    },
    /// A table or time series of a study directory is malformed.
    #[error("reading {}: {message}", crate::escape::shown(path))]
    Table {
        /// the file
        path: std::path::PathBuf,
        /// what is wrong
        message: String,
    },
    /// A run's `run.mcap` is not a complete run file of fractrack's
    /// ([`crate::mcap_read`]).
    #[error("reading {}: {problem}", crate::escape::shown(path))]
    Mcap {
        /// the file
        path: std::path::PathBuf,
        /// what is wrong
        problem: String,
    },
    /// A metric key is unknown.
    #[error(transparent)]
    UnknownMetric(#[from] UnknownMetric),
}

impl ResultsError {
    /// The error `source` reading `path`.
    pub fn read(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Read {
            path: path.to_owned(),
            source,
        }
    }
}

/// A numeric CSV table a command reads ([`crate::csv_table`]) is malformed or holds a value
/// that is not a finite number: the file, its 1-based line (counting every line) and the
/// column's name where they are known.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}: {}{problem}", position(*line, column.as_deref()))]
pub struct InputCsvError {
    /// the file as the user named it
    pub file: String,
    /// 1-based line of the file, every line counted
    pub line: Option<u64>,
    /// the column's name in the header
    pub column: Option<String>,
    /// what is wrong, e.g. "`1e309` is not a finite number"
    pub problem: String,
}

/// `line N, column `c`: ` (as much of it as is known) before an error's text.
fn position(line: Option<u64>, column: Option<&str>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!("line {l}, column `{c}`: "),
        (Some(l), None) => format!("line {l}: "),
        (None, Some(c)) => format!("column `{c}`: "),
        (None, None) => String::new(),
    }
}

/// An error and its causes, `: `-separated, each cause once: a cause whose text the message
/// already quotes (`cannot read …: No such file`) is not repeated. What a command prints, and
/// what a failed run's row of `failures.csv` says.
pub fn chain_text(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let cause = s.to_string();
        if !text.contains(&cause) {
            text.push_str(": ");
            text.push_str(&cause);
        }
        source = s.source();
    }
    text
}
