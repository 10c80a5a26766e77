//! SIGTERM, SIGINT and SIGHUP to `swarmbench run` while an external planner (which has forked
//! a grandchild, once in its own process group and once in a session of its own) is flying:
//! exit 143, 130 and 129; the planner and its grandchild are gone (checked in /proc); no
//! staging folder is left; old results in the folder stay complete.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_swarmbench");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const SCEN: &str = include_str!("../../experiments/scenarios/paper_3uav.toml");

/// An experiment flying the fault fixture in `mode` on paper_3uav with a `cap` s time cap.
fn experiment(dir: &Path, mode: &str, cap: f64, pid_file: &Path, step_sleep_s: f64) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("s.toml"), SCEN.replace("time_cap_s = 60.0", &format!("time_cap_s = {cap}"))).unwrap();
    let fixture = Path::new(ROOT).join("sim/tests/fixtures/fault_planner.py");
    let text = format!(
        "name = \"stop\"\nscenario = \"s.toml\"\nparallel = false\n[[planner]]\nkind = \"external\"\nlabel = \"fixture\"\n[planner.params]\ncommand = [\"python3\", {:?}, {mode:?}]\nenv = {{ GRANDCHILD_PID_FILE = {:?}, STEP_SLEEP_S = \"{step_sleep_s}\" }}\n",
        fixture.display().to_string(),
        pid_file.display().to_string()
    );
    let p = dir.join("e.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Whether `pid` is gone or a zombie (a killed orphan waits for init to reap it).
fn dead(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Err(_) => true,
        Ok(stat) => stat.rsplit(')').next().is_some_and(|rest| rest.trim_start().starts_with('Z')),
    }
}

fn wait_for(limit: Duration, mut cond: impl FnMut() -> bool) -> bool {
    let t0 = Instant::now();
    while t0.elapsed() < limit {
        if cond() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    cond()
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

#[test]
fn stop_signals_end_planners_grandchildren_and_staging_with_128_plus_the_signal() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("out");
    // Old results: a short flight of the same planner.
    let quick = experiment(&root.path().join("quick"), "ok", 0.4, &root.path().join("unused.pid"), 0.0);
    let o = Command::new(BIN).args(["run", quick.to_str().unwrap(), "--out", out.to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    harness::results::manifest::verify_results(&out.join("stop")).unwrap();
    for (signal, code, mode) in [("TERM", 143, "grandchild"), ("INT", 130, "detached_grandchild"), ("HUP", 129, "grandchild")] {
        let pid_file = root.path().join(format!("pids-{signal}"));
        let long = experiment(&root.path().join(format!("long-{signal}")), mode, 60.0, &pid_file, 0.01);
        let mut child = Command::new(BIN)
            .args(["run", long.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        assert!(wait_for(Duration::from_secs(30), || pid_file.exists()), "signal {signal}: the planner never started");
        let pids: Vec<u32> = std::fs::read_to_string(&pid_file).unwrap().split_whitespace().map(|p| p.parse().unwrap()).collect();
        assert!(pids.iter().all(|p| !dead(*p)), "signal {signal}: planner or grandchild not running: {pids:?}");
        assert!(Command::new("kill").args([format!("-{signal}"), child.id().to_string()]).status().unwrap().success());
        let t0 = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            assert!(t0.elapsed() < Duration::from_secs(20), "signal {signal}: swarmbench still running");
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut err = String::new();
        std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
        assert_eq!(status.code(), Some(code), "signal {signal}: {err}");
        assert!(err.contains("stopping the external planners"), "{err}");
        for p in &pids {
            assert!(wait_for(Duration::from_secs(5), || dead(*p)), "signal {signal} ({mode}): process {p} survived swarmbench");
        }
        assert_eq!(entries(&out), [".stop.lock", "stop"], "signal {signal}: staging left behind");
        harness::results::manifest::verify_results(&out.join("stop"))
            .unwrap_or_else(|e| panic!("signal {signal}: old results damaged: {e}"));
    }
}
