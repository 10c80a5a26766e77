//! Advisory locks on results folders (`flock(2)`), so two runs into one folder cannot
//! interleave their writes: the second fails at once with a message naming the folder and the
//! process holding it. The lock is taken on `PARENT/.NAME.lock` next to the folder `NAME`,
//! because the folder itself is replaced by a rename when results are committed; the kernel
//! releases the lock when the process ends, however it ends.

use crate::error::{Error, Result};
use std::fs::File;
use std::io::Write;
use std::os::fd::AsRawFd;
use std::path::{Path, PathBuf};

/// A held lock; released on drop (or when the process ends).
#[derive(Debug)]
pub struct FolderLock {
    _file: File,
    pub path: PathBuf,
}

/// Whether the lock excludes everyone else, or only exclusive holders.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Exclusive,
    /// Shard runs of one experiment share the experiment's lock, so they may run side by
    /// side, while an unsharded run or a merge into the experiment folder excludes them.
    Shared,
}

/// The lock file of folder `target`.
pub fn lock_path(target: &Path) -> PathBuf {
    let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "results".into());
    target.parent().unwrap_or(Path::new(".")).join(format!(".{name}.lock"))
}

/// Takes the lock of `target` without waiting.
pub fn lock(target: &Path, mode: Mode) -> Result<FolderLock> {
    let path = lock_path(target);
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .read(true)
        .write(true)
        .open(&path)
        .map_err(Error::io(format!("creating the lock file {} (is the output folder writable?)", path.display())))?;
    crate::platform::fault::op(&format_args!("open {}", path.display()));
    let op = match mode {
        Mode::Exclusive => libc::LOCK_EX,
        Mode::Shared => libc::LOCK_SH,
    };
    // SAFETY: flock on a file descriptor we own.
    if unsafe { libc::flock(file.as_raw_fd(), op | libc::LOCK_NB) } != 0 {
        let err = std::io::Error::last_os_error();
        if err.kind() == std::io::ErrorKind::WouldBlock {
            let holder = std::fs::read_to_string(&path).unwrap_or_default();
            let holder = holder.trim();
            return Err(Error::Run(format!(
                "{} is being written by another swarmbench process{} (lock {}); wait for it to finish or choose another --out",
                target.display(),
                if holder.is_empty() { String::new() } else { format!(" (pid {holder})") },
                path.display()
            )));
        }
        return Err(Error::Io { context: format!("locking {}", path.display()), source: err });
    }
    if mode == Mode::Exclusive {
        let mut f = &file;
        let _ = f.set_len(0).and_then(|_| f.write_all(std::process::id().to_string().as_bytes()));
        crate::platform::fault::op(&format_args!("write {}", path.display()));
    }
    Ok(FolderLock { _file: file, path })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_exclusive_lock_fails_with_a_message_and_shared_locks_coexist() {
        let d = tempfile::tempdir().unwrap();
        let target = d.path().join("exp");
        let a = lock(&target, Mode::Exclusive).unwrap();
        let err = lock(&target, Mode::Exclusive).unwrap_err().to_string();
        assert!(err.contains("another swarmbench process") && err.contains(&std::process::id().to_string()), "{err}");
        assert!(lock(&target, Mode::Shared).is_err());
        drop(a);
        let s1 = lock(&target, Mode::Shared).unwrap();
        let _s2 = lock(&target, Mode::Shared).unwrap();
        assert!(lock(&target, Mode::Exclusive).is_err());
        drop(s1);
    }
}
