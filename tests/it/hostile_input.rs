//! Hostile input through the binary: every subcommand into a closed pipe and into
//! /dev/full (no panic: exit 0 for `list`/`gen` to a closed pipe, else exit 1 with a
//! message), clap range checks, unsafe labels and `--out` paths, and finite inputs that could
//! hang or run to an infinite cost.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_swarmbench");
const SCEN: &str = include_str!("../../experiments/scenarios/paper_3uav.toml");
const EXP: &str = include_str!("../../experiments/paper_3uav.toml");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// An experiment file `dir/e.toml` (the only file in `dir`, so `report` and `list` can read
/// the folder) on `scenario`, written next to `dir`.
fn experiment(dir: &Path, scenario: &str, label: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let scen = dir.with_extension("scenario.toml");
    std::fs::write(&scen, scenario).unwrap();
    let exp = EXP
        .replace("scenario = \"scenarios/paper_3uav.toml\"", &format!("scenario = {:?}", scen.to_str().unwrap()))
        .replace("label = \"dnmpc\"", &format!("label = {label:?}"));
    assert!(exp.contains("scenario.toml"), "test bug");
    let p = dir.join("e.toml");
    std::fs::write(&p, exp).unwrap();
    p
}

fn short(cap: f64) -> String {
    SCEN.replace("time_cap_s = 60.0", &format!("time_cap_s = {cap}"))
}

/// Runs with `stdout`, killing it after `limit` (a hang is a failure, not a stuck test).
fn run_with(args: &[&str], stdout: Stdio, limit: Duration) -> Output {
    let child = Command::new(BIN).args(args).current_dir(ROOT).stdin(Stdio::null()).stdout(stdout).stderr(Stdio::piped()).spawn().unwrap();
    let pid = child.id();
    // Read the output on a thread (a full pipe must not stall the child) and wait with a limit.
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || tx.send(child.wait_with_output().unwrap()));
    match rx.recv_timeout(limit) {
        Ok(o) => o,
        Err(_) => {
            let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
            panic!("`swarmbench {}` still running after {limit:?}", args.join(" "));
        }
    }
}

fn run(args: &[&str]) -> Output {
    run_with(args, Stdio::piped(), Duration::from_secs(60))
}

fn text(o: &Output) -> String {
    format!("rc {:?}\nstdout: {}\nstderr: {}", o.status.code(), String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn closed_pipe() -> Stdio {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    writer.into()
}

fn dev_full() -> Stdio {
    std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap().into()
}

/// Every subcommand's argument list, prepared in `d`.
fn every_subcommand(d: &Path) -> Vec<(&'static str, Vec<String>)> {
    let e = experiment(&d.join("exp"), &short(0.4), "dnmpc");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let out = d.join("R");
    let shard_out = d.join("S");
    let o = run(&["run", &s(&e), "--out", &s(&shard_out), "--shard", "0/1"]);
    assert!(o.status.success(), "{}", text(&o));
    let instance = Path::new(ROOT).join("planners/tests/data/paper_3uav_instances/step00000_uav0.json");
    vec![
        ("list", vec!["list".into()]),
        ("gen", vec!["gen".into(), "--uavs".into(), "20".into(), "--radius".into(), "2".into()]),
        ("solve", vec!["solve".into(), "--instance".into(), s(&instance)]),
        ("run", vec!["run".into(), s(&e), "--out".into(), s(&out), "--force".into()]),
        ("merge", vec!["merge".into(), s(&shard_out.join("paper_3uav/shard-0-of-1")), "--out".into(), s(&d.join("M"))]),
        ("report", vec!["report".into(), "--experiments".into(), s(&d.join("exp")), "--results".into(), s(&out)]),
    ]
}

#[test]
fn every_subcommand_into_a_closed_pipe_and_into_dev_full_ends_without_a_panic() {
    let d = tempfile::tempdir().unwrap();
    for (name, args) in every_subcommand(d.path()) {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = run_with(&args, closed_pipe(), Duration::from_secs(60));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{name} into a closed pipe: {}", text(&o));
        if matches!(name, "list" | "gen") {
            assert_eq!(o.status.code(), Some(0), "{name} into a closed pipe ends normally: {}", text(&o));
        } else {
            assert_eq!(o.status.code(), Some(1), "{name} into a closed pipe: {}", text(&o));
            assert!(err.contains("standard output"), "{name}: {}", text(&o));
        }
        let o = run_with(&args, dev_full(), Duration::from_secs(60));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{name} > /dev/full: {}", text(&o));
        assert!(!err.contains("panicked") && err.contains("standard output"), "{name} > /dev/full: {}", text(&o));
    }
}

#[test]
fn options_are_range_checked() {
    for args in [
        &["gen", "--uavs", "3", "--obstacles", "18446744073709551615"][..],
        &["gen", "--uavs", "0"],
        &["gen", "--uavs", "200000", "--radius", "2"],
        &["gen", "--uavs", "3", "--spacing", "nan"],
        &["gen", "--uavs", "3", "--radius", "-1"],
        &["gen", "--uavs", "3", "--time-cap", "inf"],
        &["gen", "--uavs", "3", "--rows", "0"],
        &["run", "experiments/paper_3uav.toml", "--dump-instances", "0"],
        &["run", "experiments/paper_3uav.toml", "--shard", "4/4"],
    ] {
        let o = run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"), "{args:?}: {}", text(&o));
    }
}

#[test]
fn gen_refuses_a_large_all_to_all_swarm_unless_asked() {
    let o = run(&["gen", "--uavs", "2000"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--radius"), "{}", text(&o));
    let o = run(&["gen", "--uavs", "2000", "--all-to-all"]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stderr).contains("warning"), "{}", text(&o));
    let o = run(&["gen", "--uavs", "100001", "--radius", "2"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("100000"), "{}", text(&o));
}

#[test]
fn unsafe_labels_are_rejected_before_anything_is_written() {
    let d = tempfile::tempdir().unwrap();
    let e = experiment(&d.path().join("a/b/c"), &short(0.2), "../../../x");
    let out = d.path().join("a/b/c/R");
    let o = run(&["run", e.to_str().unwrap(), "--out", out.to_str().unwrap(), "--dump-instances", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("planner[0].label"), "{}", text(&o));
    assert!(!d.path().join("a/x_0").exists() && !d.path().join("x_0").exists() && !out.exists(), "something was written");
}

#[test]
fn out_must_be_a_directory_or_absent_and_writable_before_any_run() {
    let d = tempfile::tempdir().unwrap();
    let e = experiment(&d.path().join("e"), SCEN, "dnmpc"); // a full 60 s cap: ~20 s of runs
    let file = d.path().join("file");
    std::fs::write(&file, b"keep me").unwrap();
    let fifo = d.path().join("fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    for out in [&file, &fifo] {
        let o = run(&["run", e.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(String::from_utf8_lossy(&o.stderr).contains("--out"), "{}", text(&o));
    }
    assert_eq!(std::fs::read(&file).unwrap(), b"keep me");
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo_like());
    // An --out below a regular file cannot be created: found at once, not after the runs.
    let t0 = Instant::now();
    let o = run(&["run", e.to_str().unwrap(), "--out", file.join("R").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(t0.elapsed() < Duration::from_secs(5), "the runs were computed first ({:?})", t0.elapsed());
    // gen --out never replaces a symlink (or device).
    let link = d.path().join("link");
    std::os::unix::fs::symlink(&file, &link).unwrap();
    let o = run(&["gen", "--uavs", "3", "--out", link.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(std::fs::read(&file).unwrap(), b"keep me");
}

trait FifoLike {
    fn is_fifo_like(&self) -> bool;
}
impl FifoLike for std::fs::FileType {
    fn is_fifo_like(&self) -> bool {
        use std::os::unix::fs::FileTypeExt;
        self.is_fifo()
    }
}

#[test]
fn finite_inputs_that_used_to_hang_or_overflow_are_clear_errors() {
    let d = tempfile::tempdir().unwrap();
    let cases = [
        ("uav[0].position[0]", SCEN.replacen("position = [0.04, -3.02, 1.0]", "position = [1e120, -3.02, 1.0]", 1)),
        ("disturbance.variance", format!("{SCEN}\n[disturbance]\nkind = \"gaussian\"\nvariance = 1e300\nclip = 1e300\naxes = [0, 1, 2]\n")),
        ("horizon.horizon_s", SCEN.replacen("horizon_s = 0.8", "horizon_s = 1e308", 1)),
        ("penalty.delta", SCEN.replacen("delta = 1e8", "delta = 1e300", 1)),
    ];
    for (k, (field, scen)) in cases.iter().enumerate() {
        let e = experiment(&d.path().join(format!("c{k}")), scen, "dnmpc");
        let o =
            run_with(&["run", e.to_str().unwrap(), "--out", d.path().join("R").to_str().unwrap()], Stdio::piped(), Duration::from_secs(30));
        assert_eq!(o.status.code(), Some(2), "{field}: {}", text(&o));
        assert!(String::from_utf8_lossy(&o.stderr).contains(field), "{field}: {}", text(&o));
    }
}

/// An experiment flying the external fault fixture in `mode` on paper_3uav capped at `cap` s.
fn external_experiment(dir: &Path, mode: &str, cap: f64, extra: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("s.toml"), short(cap)).unwrap();
    let fixture = Path::new(ROOT).join("sim/tests/fixtures/fault_planner.py");
    let text = format!(
        "name = \"ext\"\nscenario = \"s.toml\"\nparallel = false\n[[planner]]\nkind = \"external\"\nlabel = \"fixture\"\n[planner.params]\ncommand = [\"python3\", {:?}, {mode:?}]\n{extra}",
        fixture.display().to_string()
    );
    let p = dir.join("e.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn editing_an_external_planner_or_a_listed_module_reruns_the_experiment() {
    let d = tempfile::tempdir().unwrap();
    let exp = d.path().join("e");
    std::fs::create_dir_all(&exp).unwrap();
    std::fs::copy(Path::new(ROOT).join("sim/tests/fixtures/fault_planner.py"), exp.join("planner.py")).unwrap();
    std::fs::write(exp.join("helper.py"), "K = 1\n").unwrap();
    std::fs::write(exp.join("s.toml"), short(0.2)).unwrap();
    std::fs::write(
        exp.join("e.toml"),
        "name = \"ext\"\nscenario = \"s.toml\"\n[[planner]]\nkind = \"external\"\n[planner.params]\ncommand = [\"python3\", \"planner.py\", \"ok\"]\nfingerprint = [\"helper.py\"]\n",
    )
    .unwrap();
    let e = exp.join("e.toml");
    let out = d.path().join("R");
    let go = || run(&["run", e.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let o = go();
    assert!(o.status.success(), "{}", text(&o));
    assert!(String::from_utf8_lossy(&go().stdout).contains("up to date"));
    for edit in ["planner.py", "helper.py"] {
        let f = exp.join(edit);
        std::fs::write(&f, format!("{}\n# edited\n", std::fs::read_to_string(&f).unwrap())).unwrap();
        let o = go();
        assert!(o.status.success() && !String::from_utf8_lossy(&o.stdout).contains("up to date"), "{edit} edited: {}", text(&o));
        assert!(String::from_utf8_lossy(&go().stdout).contains("up to date"), "{edit}");
    }
    // A listed file that does not exist is named.
    std::fs::remove_file(exp.join("helper.py")).unwrap();
    let o = go();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("fingerprint[0]"), "{}", text(&o));
}

#[test]
fn an_uncommitted_edit_changes_the_fingerprint_in_a_dirty_checkout() {
    let d = tempfile::tempdir().unwrap();
    let repo = d.path();
    let git = |args: &[&str]| {
        let o = Command::new("git").args(args).current_dir(repo).output().unwrap();
        assert!(o.status.success(), "git {args:?}: {}", String::from_utf8_lossy(&o.stderr));
    };
    git(&["init", "-q"]);
    std::fs::create_dir_all(repo.join("src")).unwrap();
    std::fs::write(repo.join("src/lib.rs"), "fn a() {}\n").unwrap();
    git(&["add", "."]);
    git(&["-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "one"]);
    let e = experiment(&repo.join("exp"), &short(0.2), "dnmpc");
    let out = repo.join("results");
    let go = || {
        let o = Command::new(BIN).args(["run", e.to_str().unwrap(), "--out", out.to_str().unwrap()]).current_dir(repo).output().unwrap();
        assert!(o.status.success(), "{}", text(&o));
        String::from_utf8_lossy(&o.stdout).contains("up to date")
    };
    assert!(!go());
    std::fs::write(repo.join("src/lib.rs"), "fn a() { let _ = 1; }\n").unwrap();
    assert!(!go(), "the first uncommitted edit reruns");
    assert!(go());
    std::fs::write(repo.join("src/lib.rs"), "fn a() { let _ = 2; }\n").unwrap();
    assert!(!go(), "a second uncommitted edit reruns too");
    let m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("paper_3uav/manifest.json")).unwrap()).unwrap();
    assert!(m["git_dirty"].as_bool().unwrap() && m["git_diff_sha256"].as_str().is_some_and(|s| s.len() == 64), "{m}");
}

#[test]
fn a_fake_prediction_is_a_recorded_planner_error() {
    let d = tempfile::tempdir().unwrap();
    let e = external_experiment(&d.path().join("e"), "fake_prediction", 0.4, "");
    let out = d.path().join("R");
    let o = run(&["run", e.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("at step 1") && err.contains("not consistent") && err.contains("observed position"), "{}", text(&o));
    let summary = std::fs::read_to_string(out.join("ext/summary.csv")).unwrap();
    assert!(summary.contains("not consistent"), "{summary}");
}

#[test]
fn expansion_and_memory_are_checked_before_anything_runs() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("s.toml"), SCEN).unwrap();
    // A family of a million instances: refused at once with its size.
    let e = d.path().join("big.toml");
    std::fs::write(&e, "name = \"big\"\nscenario = \"s.toml\"\n[family]\nkind = \"random_transitions\"\ninstances = 1000000\n[[planner]]\nkind = \"dnmpc\"\n").unwrap();
    let t0 = Instant::now();
    let o = run(&["run", e.to_str().unwrap(), "--out", d.path().join("R").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("expands into 1000000 runs"), "{}", text(&o));
    assert!(t0.elapsed() < Duration::from_secs(10), "{:?}", t0.elapsed());
    // A sweep whose records exceed half the machine's memory: refused with the estimate.
    let values: Vec<String> = (0..90_000).map(|k| format!("{}", 1000 + k)).collect();
    let e = d.path().join("sweep.toml");
    std::fs::write(
        &e,
        format!(
            "name = \"sweep\"\nscenario = \"s.toml\"\n[sweep]\nparameter = \"scenario.termination.time_cap_s\"\nvalues = [{}]\n[[planner]]\nkind = \"apf\"\n",
            values.join(", ")
        ),
    )
    .unwrap();
    let o =
        run_with(&["run", e.to_str().unwrap(), "--out", d.path().join("R").to_str().unwrap()], Stdio::piped(), Duration::from_secs(300));
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("GiB of step records") && err.contains("record_predictions = false") && err.contains("--shard"), "{}", text(&o));
    assert!(!d.path().join("R/sweep").exists(), "something ran");
}

#[test]
fn low_cases_give_clear_errors_or_correct_results() {
    let d = tempfile::tempdir().unwrap();
    // gen --time-cap 1e-300: no step could be flown.
    let o = run(&["gen", "--uavs", "3", "--time-cap", "1e-300"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("time_cap_s") && String::from_utf8_lossy(&o.stderr).contains("control period"),
        "{}",
        text(&o)
    );
    // solve --instance /dev/zero: a bounded read.
    let o = run_with(&["solve", "--instance", "/dev/zero"], Stdio::piped(), Duration::from_secs(60));
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/dev/zero") && String::from_utf8_lossy(&o.stderr).contains("MiB"), "{}", text(&o));
    // list outside the repository: the planners, and the experiments of the source tree if found.
    let o = Command::new(BIN).arg("list").current_dir(d.path()).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("dnmpc") && String::from_utf8_lossy(&o.stdout).contains("experiments"),
        "{}",
        text(&o)
    );
    // Only the hash differs: said so.
    let e = experiment(&d.path().join("e"), &short(0.2), "dnmpc");
    let out = d.path().join("R");
    let o = run(&["run", e.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let md = out.join("paper_3uav/summary.md");
    let mut bytes = std::fs::read(&md).unwrap();
    let last = bytes.len() - 2;
    bytes[last] = if bytes[last] == b'x' { b'y' } else { b'x' };
    let keep = std::fs::read(&md).unwrap();
    std::fs::write(&md, &bytes).unwrap();
    let err = harness::results::manifest::verify(&out.join("paper_3uav")).unwrap_err();
    assert!(err.contains("SHA-256") && err.contains("the size") && !err.contains("expected"), "{err}");
    std::fs::write(&md, keep).unwrap();
    // An up-to-date results folder on a read-only file system: `run` succeeds.
    let ro = d.path().join("ro");
    std::fs::create_dir_all(&ro).unwrap();
    let bind = Command::new("mount").args(["--bind"]).arg(&out).arg(&ro).status();
    if bind.is_ok_and(|s| s.success()) {
        let remount = Command::new("mount").args(["-o", "remount,bind,ro"]).arg(&ro).status().unwrap();
        let o = run(&["run", e.to_str().unwrap(), "--out", ro.to_str().unwrap()]);
        let _ = Command::new("umount").arg(&ro).status();
        assert!(remount.success());
        assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("up to date"), "{}", text(&o));
    } else {
        eprintln!("skipped the read-only case: cannot bind-mount here");
    }
}
