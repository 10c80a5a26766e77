//! The staging folders this process has open (neither committed nor removed), and the one way
//! writers create folders: what a stop signal removes must not come back
//! ([`crate::results::staging`] opens and commits them; [`crate::signals`] abandons them).

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// This process's staging folders that are neither committed nor removed: what a stop signal
/// removes ([`abandon_all`]). A commit holds the lock through its swap.
static ACTIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

pub(crate) fn active() -> MutexGuard<'static, Vec<PathBuf>> {
    ACTIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes every uncommitted staging folder, after waiting for a swap in progress to end, and
/// keeps every later commit from starting: the process is about to exit on a signal.
pub fn abandon_all() {
    let mut a = active();
    for d in a.drain(..) {
        // Holding the lock keeps every writer from creating a folder ([`create_dir_all`]), so
        // the staging folder cannot come back; a file created in it while it is being removed
        // makes the removal fail (not empty), and the next try takes it.
        for _ in 0..100 {
            match std::fs::remove_dir_all(&d) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => std::thread::sleep(std::time::Duration::from_millis(5)),
                _ => break,
            }
        }
    }
    std::mem::forget(a);
}

/// `std::fs::create_dir_all` for every writer of outputs: it waits for a swap in progress and,
/// once a stop signal has abandoned the staging folders, blocks until the process exits, so
/// that no writer recreates a staging folder the signal removed.
pub fn create_dir_all(dir: &Path) -> std::io::Result<()> {
    let _guard = active();
    std::fs::create_dir_all(dir)
}
