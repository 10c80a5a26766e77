//! `swarmbench run` with external planners: refused with exit 2 under `--no-external` or
//! SWARMBENCH_NO_EXTERNAL=1; a planner that crashes mid-run fails only its own run, which is
//! recorded with its rows so far, while the other runs complete; exit 1; no process left.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

fn swarmbench(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_swarmbench"));
    c.args(args).env_remove("SWARMBENCH_NO_EXTERNAL");
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

/// An experiment with the Rust apf, a planner that crashes at step 1, and the template.
fn experiment(dir: &Path, marker: &str) -> PathBuf {
    let r = root();
    let text = format!(
        r#"name = "ext_fault"
scenario = "{scen}"
seed = 0
parallel = false
[[planner]]
kind = "apf"
label = "apf"
[[planner]]
kind = "external"
label = "crashy"
[planner.params]
command = ["python3", "{fault}", "crash", "{marker}"]
[[planner]]
kind = "external"
label = "template_py"
[planner.params]
command = ["python3", "{template}"]
"#,
        scen = r.join("experiments/scenarios/apf_transition.toml").display(),
        fault = r.join("sim/tests/fixtures/fault_planner.py").display(),
        template = r.join("examples/external/template_planner.py").display(),
    );
    let file = dir.join("ext_fault.toml");
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn no_external_refuses_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let exp = experiment(dir.path(), "unused");
    let exp = exp.to_str().unwrap();
    let out_dir = dir.path().join("out");
    let out = out_dir.to_str().unwrap();
    for (args, env) in
        [(vec!["run", exp, "--out", out, "--no-external"], vec![]), (vec!["run", exp, "--out", out], vec![("SWARMBENCH_NO_EXTERNAL", "1")])]
    {
        let o = swarmbench(&args, &env);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("`crashy` is an external planner") && err.contains("--no-external"), "{err}");
        assert!(!err.contains("starting external planner"), "nothing may start: {err}");
        assert!(!out_dir.exists());
    }
}

#[test]
fn a_crashing_planner_fails_only_its_run() {
    let dir = tempfile::tempdir().unwrap();
    let marker = format!("cli-marker-{}", std::process::id());
    let exp = experiment(dir.path(), &marker);
    let out = dir.path().join("out");
    let o = swarmbench(&["run", exp.to_str().unwrap(), "--out", out.to_str().unwrap()], &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    // The command lines are printed before the programs start.
    assert!(err.contains("starting external planner: python3") && err.contains("fault_planner.py crash"), "{err}");
    assert!(err.contains("run 1 (crashy) failed after 1 steps"), "{err}");
    assert!(err.contains("at step 1: the program ended without replying (exit status: 1)"), "{err}");
    assert!(err.contains("RuntimeError: boom"), "the stderr tail is quoted: {err}");
    assert!(err.contains("1 of 3 runs failed"), "{err}");
    // All three runs are in the tables; only the crashed one has a failure.
    let csv = std::fs::read_to_string(out.join("ext_fault/summary.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // Plain split: only the last column (`failure`) may hold commas, and it is not parsed.
    let rows: Vec<Vec<String>> = lines.map(|l| l.split(',').map(|c| c.trim_matches('"').to_string()).collect()).collect();
    assert_eq!(rows.len(), 3, "{csv}");
    let (planner, reached, steps, failure) = (col("planner"), col("reached"), col("steps"), col("failure"));
    let row = |label: &str| rows.iter().find(|r| r[planner] == label).unwrap();
    assert_eq!((row("apf")[reached].as_str(), row("apf")[failure].as_str()), ("true", ""));
    assert_eq!((row("template_py")[reached].as_str(), row("template_py")[failure].as_str()), ("true", ""));
    assert_eq!((row("crashy")[reached].as_str(), row("crashy")[steps].as_str()), ("false", "1"));
    assert!(csv.contains("at step 1"), "{csv}");
    // Its stderr went to the run's log.
    let log = std::fs::read_to_string(out.join("ext_fault/logs/crashy_1/external.stderr.log")).unwrap();
    assert!(log.contains("RuntimeError: boom"), "{log}");
    // No process left behind.
    let left: Vec<u32> = std::fs::read_dir("/proc")
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().to_str()?.parse().ok())
        .filter(|pid: &u32| std::fs::read(format!("/proc/{pid}/cmdline")).is_ok_and(|c| String::from_utf8_lossy(&c).contains(&marker)))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    // A folder with a failed run is not up to date: the next run tries again.
    let again = swarmbench(&["run", exp.to_str().unwrap(), "--out", out.to_str().unwrap()], &[]);
    assert!(!String::from_utf8_lossy(&again.stdout).contains("up to date"));
}
