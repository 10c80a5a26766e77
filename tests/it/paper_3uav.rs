//! End to end: DNMPC on the paper's three-UAV scenario through the harness, and the CLI.

use harness::execute::{execute, ExecuteOptions};
use harness::experiment::Experiment;
use polars::prelude::*;
use std::path::Path;
use std::process::Command;

const EXPERIMENT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/experiments/paper_3uav.toml");

#[test]
fn dnmpc_flies_the_paper_scenario_within_every_bound() {
    let exp = Experiment::load(Path::new(EXPERIMENT)).unwrap();
    let out = tempfile::tempdir().unwrap();
    let harness::execute::Outcome::Ran(summaries) =
        execute(&exp, &ExecuteOptions { out: out.path().into(), ..Default::default() }).unwrap()
    else {
        panic!("fresh folder")
    };
    let s = &summaries[0];
    assert!(s.reached, "targets not reached by t = {}", s.t_final_s);
    assert!(s.min_obstacle_distance >= 0.46, "min obstacle distance {}", s.min_obstacle_distance);
    assert!(s.min_inter_uav_distance >= 0.35, "min inter-UAV distance {}", s.min_inter_uav_distance);
    assert!((1.0..=2.5).contains(&s.avg_trajectory_cost), "avg trajectory cost {} (paper 1.54)", s.avg_trajectory_cost);
    assert_eq!(s.solver_failures, 0);

    // Per-step records: velocity and input boxes, read back from steps.parquet.
    let dir = out.path().join("paper_3uav");
    let steps = ParquetReader::new(std::fs::File::open(dir.join("steps.parquet")).unwrap()).finish().unwrap();
    assert_eq!(steps.height(), 3 * s.steps);
    let max_abs = |c: &str| steps.column(c).unwrap().f64().unwrap().into_no_null_iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for c in ["v_x", "v_y", "v_z"] {
        assert!(max_abs(c) <= 0.4 + 1e-3, "{c} reaches {}", max_abs(c));
    }
    assert!(max_abs("a_x") <= 0.5 && max_abs("a_y") <= 0.5 && max_abs("a_z") <= 0.1);
    let saturated = steps.column("input_saturated").unwrap().bool().unwrap().sum().unwrap_or(0);
    assert_eq!(saturated, 0, "DNMPC's inputs must already lie in the box");

    // The summary files agree with the returned summary.
    let csv = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for col in [
        "planner",
        "scenario",
        "reached",
        "t_final_s",
        "steps",
        "avg_trajectory_cost",
        "avg_step_time_s",
        "median_step_time_s",
        "max_step_time_s",
        "p99_step_time_s",
        "min_obstacle_distance",
        "min_inter_uav_distance",
        "rms_formation_error",
        "control_effort",
        "j_tgt",
        "j_form",
        "j_ctrl",
        "decision_vars",
        "constraints",
        "complexity",
        "solver_failures",
    ] {
        assert!(header.contains(&col), "summary.csv lacks {col}");
    }
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let get = |c: &str| row[header.iter().position(|h| *h == c).unwrap()];
    assert_eq!(get("decision_vars"), "7");
    assert_eq!(get("complexity"), "4913.0");
    let manifest: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["scenario_sha256"].as_str().unwrap().len(), 64);
    assert!(manifest["machine"]["cores"].as_u64().unwrap() >= 1);
}

fn swarmbench(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_swarmbench")).args(args).output().unwrap()
}

#[test]
fn cli_exit_codes_and_solve() {
    // Bad input: exit code 2 and a message naming the file and field.
    let dir = tempfile::tempdir().unwrap();
    let scen = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/experiments/scenarios/paper_3uav.toml")).unwrap();
    std::fs::write(dir.path().join("bad.toml"), scen.replacen("segments = 2", "segments = 3", 1)).unwrap();
    std::fs::write(dir.path().join("exp.toml"), "name = \"bad\"\nscenario = \"bad.toml\"\n[[planner]]\nkind = \"dnmpc\"\n").unwrap();
    let out = swarmbench(&["run", dir.path().join("exp.toml").to_str().unwrap(), "--out", dir.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml") && err.contains("horizon.segments"), "{err}");
    assert!(!dir.path().join("bad").exists(), "nothing may be written for a rejected input");

    let out = swarmbench(&["run", "/nonexistent/exp.toml"]);
    assert_eq!(out.status.code(), Some(2));

    // Unknown planner kind.
    std::fs::write(dir.path().join("exp2.toml"), "name = \"x\"\nscenario = \"bad.toml\"\n[[planner]]\nkind = \"nope\"\n").unwrap();
    let out = swarmbench(&["run", dir.path().join("exp2.toml").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));

    // solve: a dumped instance solves to a converged optimum inside the box.
    let inst = concat!(env!("CARGO_MANIFEST_DIR"), "/planners/tests/data/paper_3uav_instances/step00100_uav0.json");
    let out = swarmbench(&["solve", "--instance", inst]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "converged");
    let sigma: Vec<f64> = v["sigma"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(sigma.len(), 6);
    assert!(sigma.iter().enumerate().all(|(k, s)| s.abs() <= if k % 3 == 2 { 0.1 } else { 0.5 }));
    assert!(v["objective"].as_f64().unwrap() >= v["cost"].as_f64().unwrap() - 1e-9, "penalties and δω^β are non-negative");

    // solve: a malformed instance is a bad input naming the field.
    let mut bad: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(inst).unwrap()).unwrap();
    bad["neighbours"][0]["positions"].as_array_mut().unwrap().pop();
    let path = dir.path().join("bad.json");
    std::fs::write(&path, bad.to_string()).unwrap();
    let out = swarmbench(&["solve", "--instance", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("neighbours[0].positions"));
}

#[test]
fn dump_instances_round_trip_through_solve() {
    let dir = tempfile::tempdir().unwrap();
    let scen = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/experiments/scenarios/paper_3uav.toml")).unwrap();
    std::fs::write(dir.path().join("s.toml"), scen.replacen("time_cap_s = 60.0", "time_cap_s = 0.4", 1)).unwrap();
    std::fs::write(dir.path().join("e.toml"), "name = \"short\"\nscenario = \"s.toml\"\n[[planner]]\nkind = \"dnmpc\"\n").unwrap();
    let out =
        swarmbench(&["run", dir.path().join("e.toml").to_str().unwrap(), "--out", dir.path().to_str().unwrap(), "--dump-instances", "5"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let inst_dir = dir.path().join("short/instances/dnmpc_0");
    let mut files: Vec<_> = std::fs::read_dir(&inst_dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    // 10 steps, every 5th: steps 0 and 5, three UAVs each.
    assert_eq!(files.len(), 6, "{files:?}");
    let out = swarmbench(&["solve", "--instance", files[4].to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let summary = std::fs::read_to_string(dir.path().join("short/summary.csv")).unwrap();
    assert!(summary.lines().nth(1).unwrap().contains(",false,"), "a 0.4 s cap cannot reach the targets: {summary}");
}
