//! All-or-nothing results folders.
//!
//! A run writes every output into a fresh staging folder next to its results folder
//! (`PARENT/.NAME.staging-PID-NANOS`, unique per process and start), writes `manifest.json`
//! last with the list of every file and its SHA-256, flushes it all to disk and then swaps the
//! staging folder in for the results folder with one `renameat2(RENAME_EXCHANGE)` (a plain
//! rename when there was no results folder). Whatever instant the process dies at, the
//! results folder holds either the complete old results or the complete new ones; the
//! up-to-date check ([`Staging::up_to_date`]) verifies the file list with its hashes, so a
//! half-written folder from an older version is never mistaken for results.
//!
//! The results folder's lock ([`crate::results::lock`]) is held from before the up-to-date check to
//! after the swap. Under it, leftovers of an interrupted run (staging folders, a swapped-out
//! old folder) are removed first; shard folders (`shard-I-of-N`) inside an experiment folder
//! are carried over into the new one, so an unsharded run or a merge into the experiment
//! folder keeps them.

use crate::error::{Error, Result};
use crate::platform::fault;
use crate::results::lock::{self, FolderLock, Mode};
use crate::results::manifest::{list_files, verify};
use crate::results::shard::Shard;
use std::path::{Path, PathBuf};

/// A staging folder for one results folder, with the locks that guard it.
#[derive(Debug)]
pub struct Staging {
    target: PathBuf,
    dir: PathBuf,
    shard: Option<Shard>,
    committed: bool,
    _locks: Vec<FolderLock>,
}

fn name_of(target: &Path) -> String {
    target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "results".into())
}

fn parent_of(target: &Path) -> &Path {
    target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."))
}

/// Whether `name` is a shard folder's name (`shard-I-of-N`).
fn is_shard_folder(name: &str) -> bool {
    name.strip_prefix("shard-")
        .and_then(|r| r.split_once("-of-"))
        .is_some_and(|(i, n)| i.parse::<usize>().is_ok() && n.parse::<usize>().is_ok())
}

impl Staging {
    /// Locks `target`, cleans up after an interrupted run and creates the staging folder.
    /// `target` must be a directory or absent; its parent is created. For a shard folder
    /// (`shard` given) the experiment folder's lock is taken shared, so shards of one
    /// experiment run side by side but not beside an unsharded run of it.
    pub fn begin(target: &Path, shard: Option<Shard>) -> Result<Self> {
        if std::fs::symlink_metadata(target).is_ok_and(|m| !m.file_type().is_dir()) {
            let reason =
                format!("{} exists and is not a directory; expected a results folder or a path that does not exist", target.display());
            return Err(Error::Input(planners::InputError::field(Path::new("swarmbench"), planners::FieldError::new("--out", reason))));
        }
        let parent = parent_of(target);
        if !parent.exists() {
            std::fs::create_dir_all(parent).map_err(Error::io(format!("creating {}", parent.display())))?;
            fault::op(&format_args!("mkdir {}", parent.display()));
        }
        let mut locks = Vec::new();
        if shard.is_some() {
            locks.push(lock::lock(parent, Mode::Shared)?);
        }
        locks.push(lock::lock(target, Mode::Exclusive)?);
        recover(target)?;
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_nanos()).unwrap_or(0);
        let dir = parent.join(format!(".{}.staging-{}-{nanos}", name_of(target), std::process::id()));
        std::fs::create_dir(&dir).map_err(Error::io(format!("creating {} (is the output folder writable?)", dir.display())))?;
        fault::op(&format_args!("mkdir {}", dir.display()));
        Ok(Self { target: target.to_path_buf(), dir, shard, committed: false, _locks: locks })
    }

    /// The folder to write outputs into.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Whether the results folder holds complete results with this fingerprint. A folder
    /// with a failed run is never up to date: the next `run` tries again.
    pub fn up_to_date(&self, fingerprint: &str) -> bool {
        verify(&self.target).is_ok_and(|m| {
            let failed = m["runs"].as_array().is_some_and(|runs| runs.iter().any(|r| r.get("failure").is_some()));
            m["fingerprint"].as_str() == Some(fingerprint) && !failed
        })
    }

    /// Writes `manifest` (with the file list and, for a shard, its index and count added) as
    /// the last file and swaps the staging folder in for the results folder.
    pub fn commit(mut self, manifest: &impl serde::Serialize) -> Result<()> {
        let mut m = serde_json::to_value(manifest).map_err(|e| Error::Run(e.to_string()))?;
        let files = list_files(&self.dir).map_err(Error::io(format!("listing {}", self.dir.display())))?;
        if let Some(obj) = m.as_object_mut() {
            if let Some(s) = self.shard {
                obj.insert("shard".into(), serde_json::json!({ "index": s.index, "count": s.count }));
            }
            obj.insert("files".into(), serde_json::to_value(&files).map_err(|e| Error::Run(e.to_string()))?);
        }
        let json = serde_json::to_string_pretty(&m).map_err(|e| Error::Run(e.to_string()))?;
        crate::results::output::write_file(&self.dir.join("manifest.json"), json.as_bytes())?;
        sync_dir(&self.dir)?;
        if self.target.exists() {
            exchange(&self.dir, &self.target)?;
            // The old results now sit at the staging path: keep their shard folders, drop the rest.
            carry_shard_folders(&self.dir, &self.target)?;
            remove_tree(&self.dir)?;
        } else {
            std::fs::rename(&self.dir, &self.target).map_err(Error::io(format!(
                "renaming {} to {}",
                self.dir.display(),
                self.target.display()
            )))?;
            fault::op(&format_args!("rename {} to {}", self.dir.display(), self.target.display()));
        }
        sync_dir(parent_of(&self.target))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staging {
    /// An abandoned staging folder (an error, or results already up to date) is removed; one
    /// left by a crash is removed by the next run's [`recover`].
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

/// Removes what an interrupted run of `target` left next to it (under its lock, so none of it
/// belongs to a live process), after moving any shard folder in it back into `target`.
fn recover(target: &Path) -> Result<()> {
    let parent = parent_of(target);
    let prefix = format!(".{}.staging-", name_of(target));
    let Ok(rd) = std::fs::read_dir(parent) else { return Ok(()) };
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with(&prefix) && e.file_type().is_ok_and(|t| t.is_dir()) {
            let stale = e.path();
            if target.exists() {
                carry_shard_folders(&stale, target)?;
            }
            remove_tree(&stale)?;
        }
    }
    Ok(())
}

/// Moves every `shard-I-of-N` folder of `from` that `to` lacks into `to`.
fn carry_shard_folders(from: &Path, to: &Path) -> Result<()> {
    let Ok(rd) = std::fs::read_dir(from) else { return Ok(()) };
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if is_shard_folder(&name) && !to.join(&name).exists() {
            std::fs::rename(e.path(), to.join(&name)).map_err(Error::io(format!("moving {} into {}", e.path().display(), to.display())))?;
            fault::op(&format_args!("rename {name} into {}", to.display()));
        }
    }
    Ok(())
}

fn remove_tree(dir: &Path) -> Result<()> {
    std::fs::remove_dir_all(dir).map_err(Error::io(format!("removing {}", dir.display())))?;
    fault::op(&format_args!("remove {}", dir.display()));
    Ok(())
}

fn sync_dir(dir: &Path) -> Result<()> {
    std::fs::File::open(dir).and_then(|f| f.sync_all()).map_err(Error::io(format!("flushing {}", dir.display())))?;
    fault::op(&format_args!("fsync {}", dir.display()));
    Ok(())
}

/// Swaps two directories atomically (`renameat2(RENAME_EXCHANGE)`, Linux ≥ 3.15 on ext4,
/// xfs, btrfs, tmpfs, overlayfs).
fn exchange(a: &Path, b: &Path) -> Result<()> {
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| {
        std::ffi::CString::new(p.as_os_str().as_bytes()).map_err(|_| Error::Run(format!("{}: a NUL byte in the path", p.display())))
    };
    let (ca, cb) = (c(a)?, c(b)?);
    // SAFETY: two valid NUL-terminated paths, relative to the current directory.
    let rc = unsafe { libc::renameat2(libc::AT_FDCWD, ca.as_ptr(), libc::AT_FDCWD, cb.as_ptr(), libc::RENAME_EXCHANGE) };
    if rc != 0 {
        return Err(Error::Io {
            context: format!(
                "swapping {} in for {} (renameat2 RENAME_EXCHANGE; the file system must support it)",
                a.display(),
                b.display()
            ),
            source: std::io::Error::last_os_error(),
        });
    }
    fault::op(&format_args!("exchange {} and {}", a.display(), b.display()));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn commit_one(target: &Path, body: &str) {
        let s = Staging::begin(target, None).unwrap();
        crate::results::output::write_file(&s.path().join("a.txt"), body.as_bytes()).unwrap();
        crate::results::output::write_file(&s.path().join("sub/b.txt"), b"b").unwrap();
        s.commit(&serde_json::json!({ "fingerprint": body })).unwrap();
    }

    #[test]
    fn commit_swaps_the_whole_folder_and_the_manifest_lists_every_file() {
        let d = tempfile::tempdir().unwrap();
        let target = d.path().join("exp");
        commit_one(&target, "one");
        std::fs::write(target.join("stale.png"), b"old figure").unwrap();
        std::fs::create_dir_all(target.join("shard-0-of-2")).unwrap();
        commit_one(&target, "two");
        assert_eq!(std::fs::read_to_string(target.join("a.txt")).unwrap(), "two");
        assert!(!target.join("stale.png").exists(), "a file of the old results survived");
        assert!(target.join("shard-0-of-2").is_dir(), "shard folders are carried over");
        let m = verify(&target).unwrap();
        let paths: Vec<&str> = m["files"].as_array().unwrap().iter().map(|f| f["path"].as_str().unwrap()).collect();
        assert_eq!(paths, ["a.txt", "sub/b.txt"]);
        let s = Staging::begin(&target, None).unwrap();
        assert!(s.up_to_date("two") && !s.up_to_date("one"));
        drop(s);
        // Only the results folder and its lock remain next to it.
        let names: Vec<String> =
            std::fs::read_dir(d.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        assert_eq!(names.len(), 2, "{names:?}");
        // A damaged file makes the folder not up to date.
        std::fs::write(target.join("sub/b.txt"), b"c").unwrap();
        assert!(verify(&target).unwrap_err().contains("b.txt"));
    }

    #[test]
    fn a_non_directory_target_is_refused() {
        let d = tempfile::tempdir().unwrap();
        let f = d.path().join("file");
        std::fs::write(&f, b"x").unwrap();
        assert!(Staging::begin(&f, None).unwrap_err().to_string().contains("not a directory"));
        let link = d.path().join("link");
        std::os::unix::fs::symlink(d.path(), &link).unwrap();
        assert!(Staging::begin(&link, None).is_err());
    }
}
