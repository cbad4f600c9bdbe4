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
        format!(
            "cannot write {0}: {0} is a directory",
            crate::escape::shown(path)
        )
    } else {
        format!("cannot write {}: {source}", crate::escape::shown(path))
    }
}

impl WriteError {
    /// The error `source` of the operation on `path` (a `source` that is already this error
    /// of `path`, as a write to an [`crate::writer::AtomicFile`] gives, is not named twice).
    pub fn new(path: &Path, source: io::Error) -> Self {
        let named = source
            .get_ref()
            .and_then(|e| e.downcast_ref::<WriteError>())
            .is_some_and(|w| w.path == path);
        let source = if named {
            match source.into_inner().map(|e| e.downcast::<WriteError>()) {
                Some(Ok(inner)) => return *inner,
                Some(Err(other)) => io::Error::other(other),
                None => io::Error::other("unknown"),
            }
        } else {
            source
        };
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_named_once() {
        let p = Path::new("/d/timeseries.csv");
        let full = io::Error::from_raw_os_error(28);
        let once = WriteError::new(p, full);
        let text = once.to_string();
        let again = WriteError::new(p, io::Error::from(once));
        assert_eq!(again.to_string(), text);
        assert_eq!(text.matches("timeseries.csv").count(), 1, "{text}");
        assert!(
            text.starts_with("cannot write /d/timeseries.csv: "),
            "{text}"
        );
        // another file's error stays the cause
        let other = WriteError::new(Path::new("/d"), io::Error::from(again));
        assert!(other.to_string().contains("/d/timeseries.csv"), "{other}");
    }
}
