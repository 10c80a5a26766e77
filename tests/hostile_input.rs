//! Hostile input through the binary: every subcommand into a closed pipe and into
//! /dev/full (no panic: exit 0 for `list`/`gen` to a closed pipe, else exit 1 with a
//! message), clap range checks, unsafe labels and `--out` paths, and finite inputs that could
//! hang or run to an infinite cost.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_swarmbench");
const SCEN: &str = include_str!("../experiments/scenarios/paper_3uav.toml");
const EXP: &str = include_str!("../experiments/paper_3uav.toml");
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
