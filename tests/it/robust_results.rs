//! Results that survive crashes and hostile input, end to end through the binary:
//! every file operation of a paper_3uav run interrupted (fault injection), SIGKILL at random
//! instants, concurrent runs, incomplete merges, partial results in the report.
//!
//! The invariant after any interruption: the results folder holds either the complete old
//! results or the complete new ones (every file listed in the manifest with its SHA-256, and
//! no other file), and a rerun completes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_swarmbench");
const SCEN: &str = include_str!("../../experiments/scenarios/paper_3uav.toml");
const EXP: &str = include_str!("../../experiments/paper_3uav.toml");

/// The paper experiment with its scenario capped at `cap` seconds, into `dir`, without its
/// trajectory export (thirteen more files of the same kind: every file operation is still
/// interrupted, in fewer runs).
fn experiment(dir: &Path, cap: f64, seeds: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("s.toml"), SCEN.replace("time_cap_s = 60.0", &format!("time_cap_s = {cap}"))).unwrap();
    let exp = EXP
        .lines()
        .map(|l| {
            if l.starts_with("scenario =") {
                "scenario = \"s.toml\"".to_string()
            } else if l.starts_with("seed =") {
                seeds.to_string()
            } else if l.starts_with("export_trajectories =") {
                String::new()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let p = dir.join("e.toml");
    std::fs::write(&p, exp).unwrap();
    p
}

fn run(args: &[&str], env: &[(&str, String)]) -> Output {
    let mut c = Command::new(BIN);
    c.args(args).stdin(Stdio::null());
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

fn text(o: &Output) -> String {
    format!("rc {:?}\nstdout: {}\nstderr: {}", o.status.code(), String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// The fingerprint of a complete results folder; panics (with the reason) if it is not.
fn complete(dir: &Path) -> String {
    let m: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("manifest.json")).unwrap_or_else(|e| panic!("{}: no manifest: {e}", dir.display())),
    )
    .unwrap();
    let files = m["files"].as_array().unwrap_or_else(|| panic!("{}: manifest without a file list", dir.display()));
    let mut listed: Vec<String> = Vec::new();
    for f in files {
        let rel = f["path"].as_str().unwrap();
        let (bytes, sha) = harness::results::manifest::sha256_file(&dir.join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert_eq!((bytes, sha.as_str()), (f["bytes"].as_u64().unwrap(), f["sha256"].as_str().unwrap()), "{rel} differs from the manifest");
        listed.push(rel.to_string());
    }
    let mut present: Vec<String> = harness::results::manifest::list_files(dir).unwrap().into_iter().map(|f| f.path).collect();
    present.sort();
    listed.sort();
    assert_eq!(present, listed, "files not in the manifest in {}", dir.display());
    assert!(listed.len() >= 16, "only {} files listed", listed.len());
    m["fingerprint"].as_str().unwrap().to_string()
}

/// Names in `out` other than the results folder and its lock (leftovers).
fn leftovers(out: &Path) -> Vec<String> {
    std::fs::read_dir(out)
        .map(|rd| {
            rd.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n != "paper_3uav" && n != ".paper_3uav.lock")
                .collect()
        })
        .unwrap_or_default()
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &to.join(e.file_name()));
        } else {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// Old results A (cap 1.0 s) in a template folder, the changed experiment B (cap 0.8 s).
fn old_and_new(root: &Path) -> (PathBuf, String, PathBuf) {
    let a = experiment(&root.join("a"), 1.0, "seed = 0");
    let template = root.join("template");
    let o = run(&["run", a.to_str().unwrap(), "--out", template.to_str().unwrap()], &[]);
    assert!(o.status.success(), "{}", text(&o));
    let fp_a = complete(&template.join("paper_3uav"));
    (template, fp_a, experiment(&root.join("b"), 0.8, "seed = 0"))
}

#[test]
fn every_file_operation_interrupted_leaves_old_or_new_complete_results() {
    let root = tempfile::tempdir().unwrap();
    interrupt_every_operation(root.path(), &[], &|out| copy_dir_into(out), 1);
}

/// Every file operation of a run of B interrupted in turn (k = 1, 2, … until the run gets
/// through), with `env` added: into a copy of old results A made by `prepare(out)` for odd k,
/// into an empty --out for even k (every `step`-th k only). After each interruption the folder
/// holds A or B complete — or, in the middle of a fallback swap, nothing yet or (entry by entry)
/// a partial folder beside its `.moving-` folder, and then the next run's recovery restores A
/// (a run of A is up to date) — and a rerun completes B.
fn interrupt_every_operation(root: &Path, env: &[(&str, String)], prepare: &dyn Fn(&Path) -> CopyInto, step: u32) {
    let (template, fp_a, b) = old_and_new(root);
    let a = root.join("a/e.toml");
    let mut fp_b = None;
    let mut total = None;
    let mut finished = [step != 1, false];
    let mut k = 1;
    while k < 800u32 {
        let out = root.join(format!("out{k}"));
        let guard = if k % 2 == 1 { Some(prepare(&out)) } else { None };
        if let Some(g) = &guard {
            g.fill(&template);
        }
        let mut with_fault = env.to_vec();
        with_fault.push(("SWARMBENCH_FAULT_AFTER_OPS", k.to_string()));
        let o = run(&["run", b.to_str().unwrap(), "--out", out.to_str().unwrap()], &with_fault);
        let dir = out.join("paper_3uav");
        if o.status.success() {
            // k is past the last operation: the run finished and says how many it made.
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(err.contains("file operations"), "{}", text(&o));
            // Stop once both cases (old results, empty --out) have run past their last operation.
            total = total.max(Some(k - 1));
            fp_b = Some(complete(&dir));
            finished[(k % 2) as usize] = true;
            drop(guard);
            if finished == [true, true] {
                break;
            }
            k += if step == 1 { 1 } else { 2 };
            continue;
        }
        assert_eq!(o.status.code(), Some(86), "k = {k}: {}", text(&o));
        // Where the old folder itself cannot be renamed (an overlay's lower layer), the fallback
        // moves its entries one by one into `.paper_3uav.moving-…`: interrupted there, the folder
        // is incomplete (and reads as partial) until the next run moves them back.
        let moving = std::fs::read_dir(&out)
            .map(|rd| rd.flatten().any(|e| e.file_name().to_string_lossy().starts_with(".paper_3uav.moving-")))
            .unwrap_or(false);
        if dir.exists() && !moving {
            let fp = complete(&dir);
            assert!(fp == fp_a || Some(&fp) == fp_b.as_ref() || fp_b.is_none(), "k = {k}: a third fingerprint");
        } else if k % 2 == 1 {
            // Between the two renames of a fallback swap, or amid the entry-by-entry move: the
            // next run puts A back first.
            let o = run(&["run", a.to_str().unwrap(), "--out", out.to_str().unwrap()], env);
            assert!(
                o.status.success() && String::from_utf8_lossy(&o.stdout).contains("up to date"),
                "k = {k}: A not restored: {}",
                text(&o)
            );
            assert_eq!(complete(&dir), fp_a, "k = {k}");
        }
        let o = run(&["run", b.to_str().unwrap(), "--out", out.to_str().unwrap()], env);
        assert!(o.status.success(), "k = {k}, rerun: {}", text(&o));
        let fp = complete(&dir);
        assert_ne!(fp, fp_a, "k = {k}: the rerun kept the old results");
        assert_eq!(*fp_b.get_or_insert(fp.clone()), fp);
        assert!(leftovers(&out).is_empty(), "k = {k}: left behind {:?}", leftovers(&out));
        drop(guard);
        let _ = std::fs::remove_dir_all(&out);
        k += if step == 1 { 1 } else { 2 };
    }
    let total = total.expect("the loop reached the end of the run");
    assert!(total >= 40, "a paper_3uav run makes {total} file operations; expected every file's create, write and fsync to count");
    eprintln!("interrupted after each of {total} file operations ({env:?})");
}

/// Where old results are put for one interrupted run: a plain folder, or an overlay mount
/// whose lower layer holds them (unmounted on drop).
struct CopyInto {
    out: PathBuf,
    mount: Option<PathBuf>,
}

impl CopyInto {
    fn fill(&self, template: &Path) {
        match &self.mount {
            None => copy_dir(template, &self.out),
            Some(base) => {
                let lower = base.join("lower");
                copy_dir(template, &lower);
                for d in ["upper", "work"] {
                    std::fs::create_dir_all(base.join(d)).unwrap();
                }
                std::fs::create_dir_all(&self.out).unwrap();
                let opts = format!(
                    "lowerdir={},upperdir={},workdir={}",
                    lower.display(),
                    base.join("upper").display(),
                    base.join("work").display()
                );
                let o = Command::new("mount").args(["-t", "overlay", "overlay", "-o", &opts]).arg(&self.out).output().unwrap();
                assert!(o.status.success(), "mount: {}", String::from_utf8_lossy(&o.stderr));
            }
        }
    }
}

impl Drop for CopyInto {
    fn drop(&mut self) {
        if self.mount.is_some() {
            let _ = Command::new("umount").arg(&self.out).status();
        }
    }
}

fn copy_dir_into(out: &Path) -> CopyInto {
    CopyInto { out: out.to_path_buf(), mount: None }
}

#[test]
fn every_file_operation_of_the_two_rename_fallback_swap_interrupted() {
    let root = tempfile::tempdir().unwrap();
    interrupt_every_operation(root.path(), &[("SWARMBENCH_SWAP_FALLBACK", "rename".into())], &|out| copy_dir_into(out), 2);
}

#[test]
fn every_file_operation_of_the_entry_by_entry_fallback_swap_interrupted() {
    let root = tempfile::tempdir().unwrap();
    interrupt_every_operation(root.path(), &[("SWARMBENCH_SWAP_FALLBACK", "move".into())], &|out| copy_dir_into(out), 2);
}

/// Whether this process may mount an overlay (root, a kernel with overlayfs); the reason if not.
fn overlay_unavailable(root: &Path) -> Option<String> {
    let base = root.join("probe");
    for d in ["lower", "upper", "work", "merged"] {
        std::fs::create_dir_all(base.join(d)).unwrap();
    }
    let opts = format!(
        "lowerdir={},upperdir={},workdir={}",
        base.join("lower").display(),
        base.join("upper").display(),
        base.join("work").display()
    );
    match Command::new("mount").args(["-t", "overlay", "overlay", "-o", &opts]).arg(base.join("merged")).output() {
        Ok(o) if o.status.success() => {
            let _ = Command::new("umount").arg(base.join("merged")).status();
            None
        }
        Ok(o) => Some(String::from_utf8_lossy(&o.stderr).trim().to_string()),
        Err(e) => Some(format!("cannot run mount: {e}")),
    }
}

/// Old results in an overlay's lower layer (a container image's results folder), where
/// neither RENAME_EXCHANGE nor renaming the folder works (EXDEV): the run lands, and every
/// interruption of it leaves old or new results.
#[test]
fn results_in_an_overlay_lower_layer_are_replaced_and_survive_every_interruption() {
    let root = tempfile::tempdir().unwrap();
    if let Some(why) = overlay_unavailable(root.path()) {
        eprintln!("skipped: cannot mount an overlay here ({why})");
        return;
    }
    let base = root.path().to_path_buf();
    interrupt_every_operation(
        root.path(),
        &[],
        &move |out| CopyInto {
            out: out.to_path_buf(),
            mount: Some(base.join(format!("layers-{}", out.file_name().unwrap().to_string_lossy()))),
        },
        2,
    );
}

#[test]
fn sigkill_at_random_instants_leaves_old_or_new_complete_results() {
    let root = tempfile::tempdir().unwrap();
    let (template, fp_a, b) = old_and_new(root.path());
    let mut seed: u64 = 0x9e3779b97f4a7c15;
    for trial in 0..10 {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let delay = Duration::from_micros((seed >> 33) % 700_000);
        let out = root.path().join(format!("kill{trial}"));
        copy_dir(&template, &out);
        let mut child = Command::new(BIN)
            .args(["run", b.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(delay);
        let _ = child.kill();
        let _ = child.wait();
        let fp = complete(&out.join("paper_3uav"));
        let o = run(&["run", b.to_str().unwrap(), "--out", out.to_str().unwrap()], &[]);
        assert!(o.status.success(), "trial {trial} ({delay:?}): {}", text(&o));
        let fp_b = complete(&out.join("paper_3uav"));
        assert!(fp == fp_a || fp == fp_b, "trial {trial}");
        assert!(leftovers(&out).is_empty(), "trial {trial}: {:?}", leftovers(&out));
    }
}

#[test]
fn concurrent_runs_into_one_folder_do_not_collide() {
    let root = tempfile::tempdir().unwrap();
    let e = experiment(&root.path().join("e"), 1.0, "seed = 0");
    for trial in 0..4 {
        let out = root.path().join(format!("c{trial}"));
        let spawn = || {
            Command::new(BIN)
                .args(["run", e.to_str().unwrap(), "--out", out.to_str().unwrap(), "--force"])
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        };
        let (a, b) = (spawn(), spawn());
        for o in [a.wait_with_output().unwrap(), b.wait_with_output().unwrap()] {
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(o.status.success() || (o.status.code() == Some(1) && err.contains("another swarmbench process")), "{}", text(&o));
        }
        complete(&out.join("paper_3uav"));
        assert!(leftovers(&out).is_empty(), "{:?}", leftovers(&out));
    }
}

#[test]
fn merge_refuses_incomplete_or_mixed_shard_sets() {
    let root = tempfile::tempdir().unwrap();
    let e = experiment(&root.path().join("e"), 0.4, "seeds = [0, 1, 2, 3]");
    let out = root.path().join("R");
    let shard = |spec: &str, exp: &Path| {
        let o = run(&["run", exp.to_str().unwrap(), "--out", out.to_str().unwrap(), "--shard", spec], &[]);
        assert!(o.status.success(), "{}", text(&o));
    };
    for s in ["0/2", "1/2", "1/4"] {
        shard(s, &e);
    }
    let d = |n: &str| out.join("paper_3uav").join(n).to_str().unwrap().to_string();
    let merge = |dirs: &[String]| {
        let mut args = vec!["merge".to_string()];
        args.extend(dirs.iter().cloned());
        args.extend(["--out".into(), root.path().join("M").to_str().unwrap().into()]);
        run(&args.iter().map(String::as_str).collect::<Vec<_>>(), &[])
    };
    let refused = |dirs: &[String], says: &str| {
        let o = merge(dirs);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(String::from_utf8_lossy(&o.stderr).contains(says), "expected `{says}`: {}", text(&o));
        assert!(!root.path().join("M").join("manifest.json").exists(), "a refused merge wrote results");
    };
    refused(&[d("shard-0-of-2")], "missing shard 1/2");
    refused(&[d("shard-0-of-2"), d("shard-1-of-4")], "shard counts differ");
    refused(&[d("shard-0-of-2"), d("shard-0-of-2")], "given twice");
    // Another version of the experiment (a changed scenario) for shard 1/2.
    let e2 = experiment(&root.path().join("e2"), 0.5, "seeds = [0, 1, 2, 3]");
    let out2 = root.path().join("R2");
    let o = run(&["run", e2.to_str().unwrap(), "--out", out2.to_str().unwrap(), "--shard", "1/2"], &[]);
    assert!(o.status.success(), "{}", text(&o));
    refused(&[d("shard-0-of-2"), out2.join("paper_3uav/shard-1-of-2").to_str().unwrap().into()], "fingerprints differ");
    // The complete set merges, into the experiment folder that holds the shards too.
    let o = run(&["merge", &d("shard-0-of-2"), &d("shard-1-of-2"), "--out", out.join("paper_3uav").to_str().unwrap()], &[]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("merged 4 runs"), "{}", text(&o));
    assert!(out.join("paper_3uav/shard-0-of-2/manifest.json").exists(), "the shard folders survive a merge into their parent");
}

#[test]
fn report_marks_partial_results_and_states_no_verdict_on_them() {
    let root = tempfile::tempdir().unwrap();
    let exps = root.path().join("experiments");
    let e = experiment(&exps, 1.0, "seed = 0");
    let results = root.path().join("results");
    let o = run(&["run", e.to_str().unwrap(), "--out", results.to_str().unwrap()], &[]);
    assert!(o.status.success(), "{}", text(&o));
    // Only e.toml must be an experiment there.
    std::fs::rename(exps.join("s.toml"), root.path().join("s.toml")).unwrap();
    std::fs::write(exps.join("e.toml"), std::fs::read_to_string(&e).unwrap().replace("scenario = \"s.toml\"", "scenario = \"../s.toml\""))
        .unwrap();
    let report = || {
        let o = run(&["report", "--experiments", exps.to_str().unwrap(), "--results", results.to_str().unwrap()], &[]);
        assert!(o.status.success(), "{}", text(&o));
        std::fs::read_to_string(results.join("REPORT.md")).unwrap()
    };
    let whole = report();
    assert!(!whole.contains("Partial results"));
    // The Parquet tables are not committed: without them the verdicts come from the CSVs.
    std::fs::remove_file(results.join("paper_3uav/steps.parquet")).unwrap();
    std::fs::remove_file(results.join("paper_3uav/summary.parquet")).unwrap();
    assert_eq!(report(), whole);
    // A table that is there but differs from the manifest (a run killed while writing) is
    // partial, named, with no verdict.
    let csv = results.join("paper_3uav/summary.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    std::fs::write(&csv, &text[..text.len() / 2]).unwrap();
    let r = report();
    assert!(r.contains("Partial results") && r.contains("summary.csv"), "{r}");
}

#[test]
fn a_manifest_that_omits_a_table_is_partial_and_merge_refuses_its_own_input_and_empty_shards() {
    let root = tempfile::tempdir().unwrap();
    let e = experiment(&root.path().join("e"), 0.4, "seeds = [0, 1]");
    let out = root.path().join("R");
    let o = run(&["run", e.to_str().unwrap(), "--out", out.to_str().unwrap()], &[]);
    assert!(o.status.success(), "{}", text(&o));
    let dir = out.join("paper_3uav");
    // The summary edited and its entry dropped from the file list: not up to date, rerun.
    let manifest = dir.join("manifest.json");
    let mut m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&manifest).unwrap()).unwrap();
    m["files"].as_array_mut().unwrap().retain(|f| f["path"] != "summary.csv");
    std::fs::write(&manifest, serde_json::to_string_pretty(&m).unwrap()).unwrap();
    std::fs::write(dir.join("summary.csv"), "planner\nedited\n").unwrap();
    let err = harness::results::manifest::verify_results(&dir).unwrap_err();
    assert!(err.contains("summary.csv"), "{err}");
    let o = run(&["run", e.to_str().unwrap(), "--out", out.to_str().unwrap()], &[]);
    assert!(o.status.success() && !String::from_utf8_lossy(&o.stdout).contains("up to date"), "{}", text(&o));
    complete(&dir);
    // Shards, then a merge into one of them, and a shard whose file list is empty.
    for spec in ["0/2", "1/2"] {
        let o = run(&["run", e.to_str().unwrap(), "--out", out.to_str().unwrap(), "--shard", spec], &[]);
        assert!(o.status.success(), "{}", text(&o));
    }
    let (s0, s1) = (dir.join("shard-0-of-2"), dir.join("shard-1-of-2"));
    let before = std::fs::read(s0.join("manifest.json")).unwrap();
    let o = run(&["merge", s0.to_str().unwrap(), s1.to_str().unwrap(), "--out", s0.to_str().unwrap()], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is one of the shard folders being merged"), "{}", text(&o));
    assert_eq!(std::fs::read(s0.join("manifest.json")).unwrap(), before, "the shard was overwritten");
    let manifest = s1.join("manifest.json");
    let mut m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&manifest).unwrap()).unwrap();
    m["files"] = serde_json::json!([]);
    std::fs::write(&manifest, serde_json::to_string_pretty(&m).unwrap()).unwrap();
    let o = run(&["merge", s0.to_str().unwrap(), s1.to_str().unwrap(), "--out", root.path().join("M").to_str().unwrap()], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("the file list lacks"), "{}", text(&o));
}
