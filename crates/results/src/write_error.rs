//! The error of a file operation, naming the file: what [`crate::writer`] and
//! [`crate::manifest`] return.

use std::io;
use std::path::{Path, PathBuf};

/// A file operation that failed, with the file it concerned.
#[derive(Debug, thiserror::Error)]
#[error("{}", describe(path, source))]
pub struct WriteError {
    /// the destination (or its directory)
    pub path: PathBuf,
    /// the operating system's error
    #[source]
    pub source: io::Error,
}

fn describe(path: &Path, source: &io::Error) -> String {
    if source.kind() == io::ErrorKind::IsADirectory {
        format!("cannot write {0}: {0} is a directory", path.display())
    } else {
        format!("cannot write {}: {source}", path.display())
    }
}

impl WriteError {
    /// The error `source` of the operation on `path`.
    pub fn new(path: &Path, source: io::Error) -> Self {
        Self {
            path: path.to_path_buf(),
            source,
        }
    }
}

impl From<WriteError> for io::Error {
    fn from(e: WriteError) -> Self {
        io::Error::new(e.source.kind(), e)
    }
}
