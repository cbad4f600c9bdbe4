//! The standard streams, written so that no command panics on them (Rust's `print!` panics
//! when stdout is closed or full):
//!
//! - stdout: [`stdout`] writes and flushes, and an error is a normal error that names
//!   standard output (`>/dev/full`: "cannot write to standard output: No space left on
//!   device", exit status 1);
//! - a reader that went away (`fractrack paper | head -1`): [`is_broken_pipe`] tells `main`,
//!   which ends quietly with exit status 0, as `ripgrep` and `fd` do — the command's files are
//!   written before anything is printed, so its work is complete;
//! - stderr: [`note`] writes a line and ignores a failure (there is nowhere left to report it).

use std::io::{self, Write};

use anyhow::Context;

/// Writes `text` to stdout and flushes it.
pub fn stdout(text: &str) -> anyhow::Result<()> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .context("cannot write to standard output")
}

/// Writes `chunks` to stdout through one buffer (for long outputs) and flushes it.
pub fn stdout_with(write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> anyhow::Result<()> {
    let mut out = io::BufWriter::with_capacity(1 << 16, io::stdout().lock());
    write(&mut out)
        .and_then(|()| out.flush())
        .context("cannot write to standard output")
}

/// Writes one line to stderr, its control characters escaped (a name from a file cannot
/// drive the terminal: [`fractrack_formats::escape_controls`]); a failure is ignored.
pub fn note(line: &str) {
    let mut err = io::stderr().lock();
    let _ = writeln!(err, "{}", fractrack_formats::escape_controls(line));
}

/// Whether the error comes from writing to a pipe whose reader has gone.
pub fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|cause| {
        cause
            .downcast_ref::<io::Error>()
            .is_some_and(|e| e.kind() == io::ErrorKind::BrokenPipe)
    })
}
