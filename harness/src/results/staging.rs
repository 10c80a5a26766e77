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
//! File systems without `RENAME_EXCHANGE` (NFS; overlayfs for a folder of the image's lower
//! layer) get a two-rename swap: the old folder is renamed aside to `.NAME.old-…`, the new one
//! renamed in, the old one removed. Where the old folder cannot be renamed at all (EXDEV: a
//! directory of an overlay's lower layer), its entries are moved one by one into
//! `.NAME.moving-…` (`manifest.json` last), the emptied folder removed, and that folder renamed
//! to `.NAME.old-…` once complete. The names record how far a swap got, and the next run
//! ([`recover`]) finishes or undoes it: a `.moving-` folder is moved back, an `.old-` folder
//! is renamed back if the results folder is missing and removed otherwise.
//!
//! The results folder's lock ([`crate::results::lock`]) is held from before the up-to-date check to
//! after the swap. Under it, leftovers of an interrupted run (staging folders, a swapped-out
//! old folder) are removed first; shard folders (`shard-I-of-N`) inside an experiment folder
//! are carried over into the new one, so an unsharded run or a merge into the experiment
//! folder keeps them.

use crate::error::{Error, Result};
use crate::platform::fault::{self, SwapFallback};
use crate::results::lock::{self, FolderLock, Mode};
use crate::results::manifest::{list_files, verify_results};
use crate::results::open_staging::active;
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
        refuse_foreign_folder(target)?;
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_nanos()).unwrap_or(0);
        let dir = parent.join(format!(".{}.staging-{}-{nanos}", name_of(target), std::process::id()));
        let mut a = active();
        std::fs::create_dir(&dir).map_err(Error::io(format!("creating {} (is the output folder writable?)", dir.display())))?;
        a.push(dir.clone());
        drop(a);
        fault::op(&format_args!("mkdir {}", dir.display()));
        Ok(Self { target: target.to_path_buf(), dir, shard, committed: false, _locks: locks })
    }

    /// The folder to write outputs into.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Whether the results folder holds complete experiment results (every table listed and
    /// verified) with this fingerprint. A folder with a failed run is never up to date: the
    /// next `run` tries again.
    pub fn up_to_date(&self, fingerprint: &str) -> bool {
        up_to_date(&self.target, fingerprint)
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
        let mut a = active();
        swap_in(&self.dir, &self.target, fault::swap_fallback())?;
        a.retain(|d| d != &self.dir);
        drop(a);
        sync_dir(parent_of(&self.target))?;
        self.committed = true;
        Ok(())
    }
}

/// Whether `target` holds complete experiment results with `fingerprint` and no failed run
/// ([`Staging::up_to_date`]); also usable without the lock, on a folder that cannot be
/// written (a complete folder is only ever replaced as a whole).
pub fn up_to_date(target: &Path, fingerprint: &str) -> bool {
    verify_results(target).is_ok_and(|m| {
        // A run the compute limit stopped is the benchmark's design, not a failure: flying it
        // again gives the same result.
        let failed_run =
            |r: &serde_json::Value| r.get("failure").is_some_and(|f| !f.as_str().is_some_and(sim::compute_limit::is_not_completed));
        let failed = m["runs"].as_array().is_some_and(|runs| runs.iter().any(failed_run));
        m["fingerprint"].as_str() == Some(fingerprint) && !failed
    })
}

impl Drop for Staging {
    /// An abandoned staging folder (an error, or results already up to date) is removed; one
    /// left by a crash is removed by the next run's [`recover`].
    fn drop(&mut self) {
        if !self.committed {
            let mut a = active();
            let _ = std::fs::remove_dir_all(&self.dir);
            a.retain(|d| d != &self.dir);
        }
    }
}

/// Refuses to replace a folder that holds something other than results: a non-empty folder
/// needs a `manifest.json` (complete results of any command) or only shard folders and their
/// locks (a sharded experiment before its merge). `merge --out` given the parent of the experiment folders, or
/// `run --out .` with an experiment named like a source folder, would otherwise delete it.
fn refuse_foreign_folder(target: &Path) -> Result<()> {
    let Ok(entries) = std::fs::read_dir(target) else { return Ok(()) };
    let names: Vec<String> = entries.flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    // A shard folder's lock sits beside it: `.shard-I-of-N.lock`.
    let shard_entry =
        |n: &str| is_shard_folder(n) || n.strip_prefix('.').and_then(|n| n.strip_suffix(".lock")).is_some_and(is_shard_folder);
    if names.iter().any(|n| n == "manifest.json") || names.iter().all(|n| shard_entry(n)) {
        return Ok(());
    }
    let mut shown: Vec<&str> = names.iter().map(String::as_str).take(3).collect();
    shown.sort_unstable();
    let reason = format!(
        "{} exists and is not a results folder (no manifest.json; it holds {}{}): refusing to replace it; give an empty or new \
         folder, or the results folder of an earlier run",
        target.display(),
        shown.join(", "),
        if names.len() > 3 { ", …" } else { "" }
    );
    Err(Error::Input(planners::InputError::field(Path::new("swarmbench"), planners::FieldError::new("--out", reason))))
}

/// Finishes or undoes an interrupted swap of `target` and removes what an interrupted run left
/// next to it (under its lock, so none of it belongs to a live process), after moving any
/// shard folder in it back into `target`.
fn recover(target: &Path) -> Result<()> {
    let parent = parent_of(target);
    let name = name_of(target);
    let leftovers = |kind: &str| -> Vec<PathBuf> {
        let prefix = format!(".{name}.{kind}-");
        let Ok(rd) = std::fs::read_dir(parent) else { return Vec::new() };
        let mut v: Vec<PathBuf> = rd
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().starts_with(&prefix) && e.file_type().is_ok_and(|t| t.is_dir()))
            .map(|e| e.path())
            .collect();
        v.sort();
        v
    };
    // An old folder being emptied entry by entry: put its entries back.
    for moving in leftovers("moving") {
        if !target.exists() {
            std::fs::create_dir(target).map_err(Error::io(format!("recreating {}", target.display())))?;
            fault::op(&format_args!("mkdir {}", target.display()));
        }
        move_entries(&moving, target, true, fault::swap_fallback())?;
        remove_tree(&moving)?;
    }
    // A complete old folder set aside: the swap stopped before the new one came in (restore
    // the old one) or after (remove it).
    for old in leftovers("old") {
        if target.exists() {
            carry_shard_folders(&old, target)?;
            remove_tree(&old)?;
        } else {
            rename(&old, target)?;
        }
    }
    for stale in leftovers("staging") {
        if target.exists() {
            carry_shard_folders(&stale, target)?;
        }
        remove_tree(&stale)?;
    }
    if leftovers("moving").len() + leftovers("old").len() > 0 {
        sync_dir(parent)?;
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

/// Puts the complete folder `new` in place of `target`: one exchange where the file system
/// has it, the two-rename swap of the module docs where it does not.
fn swap_in(new: &Path, target: &Path, mode: Option<SwapFallback>) -> Result<()> {
    if !target.exists() {
        return rename(new, target);
    }
    if mode.is_none() {
        match exchange(new, target) {
            Ok(()) => {
                fault::op(&format_args!("exchange {} and {}", new.display(), target.display()));
                // The old results now sit at the staging path: keep their shard folders, drop the rest.
                carry_shard_folders(new, target)?;
                return remove_tree(new);
            }
            Err(e) if exchange_unsupported(&e) => {}
            Err(e) => {
                return Err(Error::Io {
                    context: format!("swapping {} in for {} (renameat2 RENAME_EXCHANGE)", new.display(), target.display()),
                    source: e,
                })
            }
        }
    }
    let parent = parent_of(target);
    let suffix = new.file_name().map(|n| n.to_string_lossy().rsplit("staging-").next().unwrap_or("").to_string()).unwrap_or_default();
    let old = parent.join(format!(".{}.old-{suffix}", name_of(target)));
    set_aside(target, &old, &parent.join(format!(".{}.moving-{suffix}", name_of(target))), mode)?;
    sync_dir(parent)?;
    rename(new, target)?;
    sync_dir(parent)?;
    carry_shard_folders(&old, target)?;
    remove_tree(&old)
}

/// Whether `renameat2(RENAME_EXCHANGE)` failed because the file system lacks it (rather than
/// for a reason a plain rename would share).
fn exchange_unsupported(e: &std::io::Error) -> bool {
    matches!(e.raw_os_error(), Some(libc::EINVAL | libc::EXDEV | libc::ENOSYS | libc::EOPNOTSUPP))
}

/// Moves the folder `target` to `old`: one rename, or entry by entry through `moving` where a
/// directory cannot be renamed (EXDEV).
fn set_aside(target: &Path, old: &Path, moving: &Path, mode: Option<SwapFallback>) -> Result<()> {
    match rename_dir(target, old, mode) {
        Ok(()) => {
            fault::op(&format_args!("rename {} to {}", target.display(), old.display()));
            return Ok(());
        }
        Err(e) if e.raw_os_error() == Some(libc::EXDEV) => {}
        Err(e) => return Err(Error::Io { context: format!("renaming {} to {}", target.display(), old.display()), source: e }),
    }
    std::fs::create_dir(moving).map_err(Error::io(format!("creating {}", moving.display())))?;
    fault::op(&format_args!("mkdir {}", moving.display()));
    move_entries(target, moving, true, mode)?;
    std::fs::remove_dir(target).map_err(Error::io(format!("removing the emptied {}", target.display())))?;
    fault::op(&format_args!("rmdir {}", target.display()));
    rename(moving, old)
}

/// Moves every entry of `from` into `to` (replacing files of the same name, merging folders),
/// directories that cannot be renamed entry by entry, leaving `from`'s folders empty. With
/// `manifest_last`, a top-level `manifest.json` moves last, so a folder never looks complete
/// before it is.
fn move_entries(from: &Path, to: &Path, manifest_last: bool, mode: Option<SwapFallback>) -> Result<()> {
    let mut entries: Vec<_> = std::fs::read_dir(from).map_err(Error::io(format!("reading {}", from.display())))?.flatten().collect();
    entries.sort_by_key(|e| (manifest_last && e.file_name() == "manifest.json", e.file_name()));
    for e in entries {
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if e.file_type().is_ok_and(|t| t.is_dir()) {
            let renamed = if dst.exists() { Err(std::io::Error::from_raw_os_error(libc::EXDEV)) } else { rename_dir(&src, &dst, mode) };
            match renamed {
                Ok(()) => fault::op(&format_args!("rename {} to {}", src.display(), dst.display())),
                Err(err) if err.raw_os_error() == Some(libc::EXDEV) => {
                    if !dst.exists() {
                        std::fs::create_dir(&dst).map_err(Error::io(format!("creating {}", dst.display())))?;
                        fault::op(&format_args!("mkdir {}", dst.display()));
                    }
                    move_entries(&src, &dst, false, mode)?;
                    std::fs::remove_dir(&src).map_err(Error::io(format!("removing the emptied {}", src.display())))?;
                    fault::op(&format_args!("rmdir {}", src.display()));
                }
                Err(err) => return Err(Error::Io { context: format!("moving {} to {}", src.display(), dst.display()), source: err }),
            }
        } else {
            rename(&src, &dst)?;
        }
    }
    Ok(())
}

/// A directory rename; with the `move` fallback forced it fails as on an overlay's lower
/// layer, so the tests reach the entry-by-entry path.
fn rename_dir(from: &Path, to: &Path, mode: Option<SwapFallback>) -> std::io::Result<()> {
    if mode == Some(SwapFallback::Move) {
        return Err(std::io::Error::from_raw_os_error(libc::EXDEV));
    }
    std::fs::rename(from, to)
}

fn rename(from: &Path, to: &Path) -> Result<()> {
    std::fs::rename(from, to).map_err(Error::io(format!("renaming {} to {}", from.display(), to.display())))?;
    fault::op(&format_args!("rename {} to {}", from.display(), to.display()));
    Ok(())
}

/// Swaps two directories atomically (`renameat2(RENAME_EXCHANGE)`, Linux ≥ 3.15 on ext4,
/// xfs, btrfs, tmpfs, and overlayfs for folders of its upper layer).
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| std::ffi::CString::new(p.as_os_str().as_bytes()).map_err(|_| std::io::Error::from(std::io::ErrorKind::InvalidInput));
    let (ca, cb) = (c(a)?, c(b)?);
    // SAFETY: two valid NUL-terminated paths, relative to the current directory.
    let rc = unsafe { libc::renameat2(libc::AT_FDCWD, ca.as_ptr(), libc::AT_FDCWD, cb.as_ptr(), libc::RENAME_EXCHANGE) };
    if rc != 0 {
        return Err(std::io::Error::last_os_error());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::results::manifest::{verify, RESULTS_TABLES};

    fn commit_one(target: &Path, body: &str) {
        let s = Staging::begin(target, None).unwrap();
        for t in RESULTS_TABLES {
            crate::results::output::write_file(&s.path().join(t), body.as_bytes()).unwrap();
        }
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
        assert_eq!(
            paths,
            ["a.txt", "outcomes.csv", "paired.csv", "steps.parquet", "sub/b.txt", "summary.csv", "summary.md", "summary.parquet"]
        );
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

    /// The contents of every file under `dir`, by relative path.
    fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
        list_files(dir).unwrap().into_iter().map(|f| (f.path.clone(), std::fs::read(dir.join(&f.path)).unwrap())).collect()
    }

    fn folder(dir: &Path, body: &str) {
        for (rel, text) in [("summary.csv", body), ("deep/er/x.txt", body), ("manifest.json", body)] {
            crate::results::output::write_file(&dir.join(rel), text.as_bytes()).unwrap();
        }
    }

    #[test]
    fn the_fallback_swaps_replace_the_folder_and_keep_shard_folders() {
        for mode in [SwapFallback::Rename, SwapFallback::Move] {
            let d = tempfile::tempdir().unwrap();
            let (new, target) = (d.path().join(".exp.staging-1-2"), d.path().join("exp"));
            folder(&target, "old");
            crate::results::output::write_file(&target.join("shard-1-of-2/summary.csv"), b"s").unwrap();
            folder(&new, "new");
            let expected = contents(&new);
            swap_in(&new, &target, Some(mode)).unwrap();
            let mut got = contents(&target);
            got.retain(|(p, _)| !p.starts_with("shard-"));
            assert_eq!(got, expected, "{mode:?}");
            assert!(target.join("shard-1-of-2/summary.csv").is_file(), "{mode:?}: shard folder lost");
            let names: Vec<_> = std::fs::read_dir(d.path()).unwrap().flatten().map(|e| e.file_name()).collect();
            assert_eq!(names, ["exp"], "{mode:?}: leftovers");
        }
    }

    #[test]
    fn recovery_finishes_or_undoes_an_interrupted_fallback_swap() {
        let d = tempfile::tempdir().unwrap();
        let target = d.path().join("exp");
        // Interrupted while emptying the old folder entry by entry: moved back.
        folder(&target, "old");
        let old = contents(&target);
        let moving = d.path().join(".exp.moving-1-2");
        std::fs::create_dir_all(moving.join("deep")).unwrap();
        std::fs::rename(target.join("deep/er"), moving.join("deep/er")).unwrap();
        std::fs::rename(target.join("summary.csv"), moving.join("summary.csv")).unwrap();
        recover(&target).unwrap();
        assert_eq!(contents(&target), old);
        // Interrupted after the emptied folder was removed: recreated from `moving`.
        std::fs::create_dir(&moving).unwrap();
        move_entries(&target, &moving, true, None).unwrap();
        std::fs::remove_dir_all(&target).unwrap();
        recover(&target).unwrap();
        assert_eq!(contents(&target), old);
        // Old folder aside, new one not in yet: restored.
        let aside = d.path().join(".exp.old-1-2");
        std::fs::rename(&target, &aside).unwrap();
        std::fs::create_dir(d.path().join(".exp.staging-1-2")).unwrap();
        recover(&target).unwrap();
        assert_eq!(contents(&target), old);
        // New folder in, old one still aside: the old one goes, its shard folders stay.
        std::fs::rename(&target, &aside).unwrap();
        crate::results::output::write_file(&aside.join("shard-0-of-2/x"), b"s").unwrap();
        folder(&target, "new");
        recover(&target).unwrap();
        assert_eq!(std::fs::read(target.join("summary.csv")).unwrap(), b"new");
        assert!(target.join("shard-0-of-2/x").is_file());
        let names: Vec<_> = std::fs::read_dir(d.path()).unwrap().flatten().map(|e| e.file_name()).collect();
        assert_eq!(names, ["exp"]);
    }

    #[test]
    fn a_folder_that_holds_no_results_is_never_replaced() {
        let d = tempfile::tempdir().unwrap();
        // The parent of experiment folders (merge --out given run's --out), or a source folder.
        let parent = d.path().join("results");
        crate::results::output::write_file(&parent.join("other_experiment/manifest.json"), b"{}").unwrap();
        crate::results::output::write_file(&parent.join("notes.txt"), b"mine").unwrap();
        let err = Staging::begin(&parent, None).unwrap_err().to_string();
        assert!(err.contains("is not a results folder") && err.contains("notes.txt") && err.contains("--out"), "{err}");
        assert_eq!(std::fs::read(parent.join("notes.txt")).unwrap(), b"mine");
        // Empty, absent, results, or only shard folders: allowed.
        std::fs::create_dir_all(d.path().join("empty")).unwrap();
        assert!(Staging::begin(&d.path().join("empty"), None).is_ok());
        assert!(Staging::begin(&d.path().join("absent"), None).is_ok());
        assert!(Staging::begin(&parent.join("other_experiment"), None).is_ok());
        std::fs::create_dir_all(d.path().join("sharded/shard-0-of-2")).unwrap();
        std::fs::write(d.path().join("sharded/.shard-0-of-2.lock"), b"").unwrap();
        assert!(Staging::begin(&d.path().join("sharded"), None).is_ok());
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
