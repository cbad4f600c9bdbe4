//! The crate's error type.

use crate::prelude::*;

use fractrack_fuzzy::FuzzyError;
#[cfg(feature = "std")]
use std::path::PathBuf;

use crate::Format;

/// `file:line`, or `file` alone when `line` is 0 (unknown).
fn at(file: &str, line: usize) -> String {
    if line == 0 {
        file.to_string()
    } else {
        format!("{file}:{line}")
    }
}

/// Everything that can go wrong when reading or writing a fuzzy-system file.
///
/// Every variant that comes from a file's text names the file (`"<text>"` when the text did not
/// come from a file), the 1-based line and, where it helps, the 1-based column.
///
/// `Clone` and `PartialEq` (as the errors of the crates that nest it): an I/O error is kept as
/// its kind and message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormatError {
    /// The file could not be read or written (feature `std`).
    #[cfg(feature = "std")]
    #[error("{}: {message}", file.display())]
    Io {
        /// the file
        file: PathBuf,
        /// the kind of the operating system's error
        kind: std::io::ErrorKind,
        /// the operating system's message
        message: String,
    },
    /// The file name's extension names no known format (feature `std`).
    #[cfg(feature = "std")]
    #[error("{}: unknown extension {extension:?}: expected .fll, .fis or .fcl", file.display())]
    UnknownExtension {
        /// the file
        file: PathBuf,
        /// the extension found (empty when there is none)
        extension: String,
    },
    /// The text does not follow the format's syntax.
    #[error("{file}:{line}:{column}: {format}: expected {expected}, found {found}")]
    Syntax {
        /// the file
        file: String,
        /// the format being read
        format: Format,
        /// 1-based line
        line: usize,
        /// 1-based column (character) of the offending token
        column: usize,
        /// what the reader expected there
        expected: String,
        /// what it found (quoted text, or "the end of the line"…)
        found: String,
    },
    /// The text is well formed but describes an invalid or unsupported system.
    #[error("{file}:{line}: {format}: {message}")]
    Invalid {
        /// the file
        file: String,
        /// the format being read
        format: Format,
        /// 1-based line of the offending definition
        line: usize,
        /// what is wrong
        message: String,
    },
    /// The fuzzy engine refused a definition of the file.
    #[error("{}: {format}: {error}", at(file, *line))]
    Engine {
        /// the file
        file: String,
        /// the format being read
        format: Format,
        /// 1-based line of the offending definition (0: the system as a whole, and the
        /// message then names no line)
        line: usize,
        /// the engine's error (part of the message, so not also a `source()`: error chains
        /// printed with `{:#}` would repeat it)
        error: FuzzyError,
    },
    /// The system uses something the target format cannot express.
    #[error("cannot write {format}: {reason}")]
    Unrepresentable {
        /// the target format
        format: Format,
        /// what cannot be written
        reason: String,
    },
}

impl FormatError {
    /// [`FormatError::Io`] of `error` on `file`.
    #[cfg(feature = "std")]
    pub(crate) fn io(file: &std::path::Path, error: &std::io::Error) -> Self {
        FormatError::Io {
            file: file.to_path_buf(),
            kind: error.kind(),
            message: error.to_string(),
        }
    }
}
