//! The temporaries this process is writing: registered by [`crate::writer`] while a file is
//! being written, so that a signal handler can remove them ([`remove_temporaries`]) and the
//! manifest's clean-up of killed processes' temporaries never takes one of them.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporaries of this process that are neither committed nor dropped yet.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes every temporary this process is writing (for a signal handler, before the process
/// exits: the files being written are abandoned, their destinations stay as they were).
pub fn remove_temporaries() {
    let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    for path in live.drain(..) {
        let _ = std::fs::remove_file(path);
    }
}

/// Registers `path` as one of this process's temporaries.
pub(crate) fn register(path: &Path) {
    let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    live.push(path.to_path_buf());
}

/// Forgets `path` (renamed into place, or removed).
pub(crate) fn unregister(path: &Path) {
    let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(i) = live.iter().position(|p| p == path) {
        live.swap_remove(i);
    }
}

/// The temporaries this process is writing now (so orphan clean-up never takes one of them).
pub(crate) fn live_temporaries() -> Vec<PathBuf> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner()).clone()
}
