//! The one way fractrack opens a file it reads or writes in place (a study's tables, a
//! directory's lock file) rather than through a temporary: never through a symbolic link
//! (`O_NOFOLLOW`: a link planted under the name is refused, "it is a symbolic link"), and only
//! a plain file.

use std::fs::{File, OpenOptions};
use std::io;
use std::path::Path;

/// Opens `path` with `options`, not following a link, and checks that it is a plain file.
pub(crate) fn open(path: &Path, options: &mut OpenOptions) -> io::Result<File> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW);
    }
    let file = options.open(path).map_err(link_refused)?;
    if !file.metadata()?.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "it is not a plain file",
        ));
    }
    Ok(file)
}

/// `ELOOP` of an `O_NOFOLLOW` open, said as what it means.
fn link_refused(e: io::Error) -> io::Error {
    #[cfg(unix)]
    if e.raw_os_error() == Some(libc::ELOOP) {
        return io::Error::new(
            io::ErrorKind::InvalidInput,
            "it is a symbolic link (fractrack never writes through one, nor reads its own files through one)",
        );
    }
    e
}
