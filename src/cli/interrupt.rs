//! Ctrl-C and SIGTERM. By default the command stops at once: the files being written are
//! abandoned (their temporaries removed, the destinations as they were) and the exit status
//! is 130. A command that can stop cleanly — a study, which then records no run half and
//! says how to go on — asks for [`graceful`]: the first signal only sets its flag, and a
//! second one stops at once.

use std::sync::atomic::{AtomicBool, Ordering};

/// Set by the first signal when the command stops cleanly.
static STOP: AtomicBool = AtomicBool::new(false);
/// Whether the running command stops cleanly on the first signal.
static GRACEFUL: AtomicBool = AtomicBool::new(false);

/// The exit status of a command stopped by a signal.
pub const EXIT_STATUS: u8 = 130;

/// Installs the handler (once, first thing in `main`).
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        if GRACEFUL.load(Ordering::SeqCst) && !STOP.swap(true, Ordering::SeqCst) {
            super::output::note(
                "interrupted: stopping once the runs in progress are abandoned \
                 (Ctrl-C again stops at once)",
            );
            return;
        }
        fractrack_results::writer::remove_temporaries();
        std::process::exit(i32::from(EXIT_STATUS));
    });
}

/// From now on the first signal only sets the flag returned, which the command watches.
pub fn graceful() -> &'static AtomicBool {
    GRACEFUL.store(true, Ordering::SeqCst);
    &STOP
}

/// A command that a signal stopped cleanly: its message says what is recorded and how to go
/// on; `main` prints it and exits with [`EXIT_STATUS`].
#[derive(Debug)]
pub struct Interrupted(pub String);

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Interrupted {}
