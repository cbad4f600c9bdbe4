//! Exclusive use of an output directory: one fractrack process at a time writes a study
//! directory (a run, a resume, a merge into it), so that two processes cannot both append
//! runs, or both finish and leave one of them failing after all its work.
//!
//! [`DirLock::acquire`] takes an advisory lock (`flock(2)`, through the standard library's
//! [`File::try_lock`]) on the directory's lock file [`LOCK_FILE`], and writes the holder's
//! process id into it so that the refusal of a second writer can name the holder. The lock is
//! the kernel's: it goes with the process on every exit path — a returned error, a panic,
//! Ctrl-C, SIGKILL, a power cut — and [`DirLock`]'s drop releases it (and empties the file)
//! once the work is done. A directory is never waited for: a second writer is refused at
//! once, before it writes anything.
//!
//! The lock file is opened without following a symbolic link, so a link planted under its
//! name cannot make fractrack truncate another file.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{self, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// The lock file's name in a directory being written.
pub const LOCK_FILE: &str = ".fractrack-lock";

/// A directory that another process is writing, or whose lock file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another process holds the directory.
    #[error(
        "{} is in use by another fractrack process{}: wait for it to end, or choose another directory",
        crate::escape::shown(dir),
        holder.map_or(String::new(), |p| format!(" (pid {p})"))
    )]
    Held {
        /// the directory
        dir: PathBuf,
        /// the holder's process id, as its lock file says (`None` if it does not say yet)
        holder: Option<u32>,
    },
    /// The lock file could not be created, opened or locked.
    #[error("cannot lock {}: {source}", crate::escape::shown(path))]
    Io {
        /// the lock file
        path: PathBuf,
        /// the operating system's error
        #[source]
        source: io::Error,
    },
}

/// The exclusive use of a directory, held until dropped (see the module docs).
#[derive(Debug)]
pub struct DirLock {
    file: File,
    path: PathBuf,
}

/// Opens (creating) `path` for reading and writing, never through a symbolic link.
fn open_lock_file(path: &Path) -> io::Result<File> {
    let mut options = OpenOptions::new();
    options.read(true).write(true).create(true).truncate(false);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.mode(0o666);
    }
    crate::plain_file::open(path, &mut options)
}

impl DirLock {
    /// Takes the exclusive use of `dir` (which must exist), or refuses at once naming the
    /// process that holds it.
    pub fn acquire(dir: &Path) -> Result<Self, LockError> {
        let path = dir.join(LOCK_FILE);
        let io_error = |source| LockError::Io {
            path: path.clone(),
            source,
        };
        let mut file = open_lock_file(&path).map_err(io_error)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut text = String::new();
                let _ = file.read_to_string(&mut text);
                return Err(LockError::Held {
                    dir: dir.to_path_buf(),
                    holder: text.trim().parse().ok(),
                });
            }
            Err(TryLockError::Error(e)) => return Err(io_error(e)),
        }
        let pid = format!("{}\n", std::process::id());
        file.set_len(0)
            .and_then(|()| file.seek(SeekFrom::Start(0)))
            .and_then(|_| file.write_all(pid.as_bytes()))
            .map_err(io_error)?;
        Ok(Self { file, path })
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        // the holder's pid goes before the lock does (the next holder writes its own)
        let _ = self.file.set_len(0);
        let _ = self.file.unlock();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_holder_is_refused_naming_the_first_and_the_lock_goes_with_the_first() {
        let dir = tempfile::tempdir().unwrap();
        let first = DirLock::acquire(dir.path()).unwrap();
        // a second open file description of the same lock file conflicts, as another
        // process's would
        let err = DirLock::acquire(dir.path()).unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains(&format!("pid {}", std::process::id())),
            "{text}"
        );
        assert!(
            text.contains("in use by another fractrack process"),
            "{text}"
        );
        drop(first);
        assert_eq!(std::fs::read(dir.path().join(LOCK_FILE)).unwrap(), b"");
        let again = DirLock::acquire(dir.path()).unwrap();
        assert_eq!(again.path(), dir.path().join(LOCK_FILE));
    }

    #[cfg(unix)]
    #[test]
    fn a_planted_link_is_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let outside = tempfile::tempdir().unwrap();
        let victim = outside.path().join("victim");
        std::fs::write(&victim, b"keep").unwrap();
        std::os::unix::fs::symlink(&victim, dir.path().join(LOCK_FILE)).unwrap();
        let err = DirLock::acquire(dir.path()).unwrap_err();
        assert!(matches!(err, LockError::Io { .. }), "{err}");
        assert_eq!(std::fs::read(&victim).unwrap(), b"keep");
    }
}
