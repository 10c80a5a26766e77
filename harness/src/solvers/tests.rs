//! The solver commands end to end on three checked-in paper instances with the native
//! backend: instance set, run, and a compare that merges a fabricated peer's rows.

use super::command::{dispatch, SolversCommand};
use super::csv_file::CsvFile;
use std::path::{Path, PathBuf};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../planners/tests/data/paper_3uav_instances");

/// A dumps folder as `run --dump-instances` lays it out, with steps 0, 200 and 550 of UAV 1.
fn dumps(root: &Path) -> PathBuf {
    let d = root.join("dumps");
    let run = d.join("paper_3uav/instances/dnmpc_0");
    std::fs::create_dir_all(&run).unwrap();
    for step in [0, 200, 550] {
        let name = format!("step{step:05}_uav1.json");
        std::fs::copy(Path::new(DATA).join(&name), run.join(&name)).unwrap();
    }
    d
}

fn config(root: &Path) -> PathBuf {
    let f = root.join("backends.toml");
    std::fs::write(&f, "description = \"test\"\nrepeats = 2\n[[backend]]\nlabel = \"native\"\nkind = \"native\"\n").unwrap();
    f
}

#[test]
fn instances_run_and_compare_end_to_end() {
    let d = tempfile::tempdir().unwrap();
    let set = d.path().join("set");
    dispatch(SolversCommand::Instances { dumps: dumps(d.path()), out: set.clone(), max_per_group: None }).unwrap();
    let index = CsvFile::read(&set.join("index.csv"), &[]).unwrap();
    let tags: Vec<String> = index.records().map(|r| r.str("category").unwrap().to_string()).collect();
    assert_eq!(tags, ["start", "obstacles", "near_target"]);
    crate::results::manifest::verify(&set).unwrap();

    let out = d.path().join("rust");
    dispatch(SolversCommand::Run { instances: set.clone(), config: config(d.path()), out: out.clone(), limit: None, repeats: None })
        .unwrap();
    let m = crate::results::manifest::verify(&out).unwrap();
    assert_eq!(m["backends"][0]["label"], "native");
    for f in ["runs.csv", "comparison.csv", "summary.csv", "summary.md", "performance_profile.png", "performance_profile.svg"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let runs = super::record::read(&out.join("runs.csv")).unwrap();
    assert_eq!(runs.len(), 3);
    for r in &runs {
        assert_eq!((r.status.as_str(), r.repeats), ("converged", 2));
        assert!(r.objective < r.objective_start && r.solve_time_s > 0.0 && r.x.len() == 7, "{r:?}");
    }
    let cmp = CsvFile::read(&out.join("comparison.csv"), &[]).unwrap();
    for r in cmp.records() {
        // A single backend is the best everywhere, and our objective column is the Rust one.
        assert_eq!(r.f64("rel_gap").unwrap(), 0.0);
        assert_eq!(r.f64("objective").unwrap(), r.f64("objective_rust").unwrap());
    }

    // A peer that matches native on two instances and returns a worse point on the third.
    let mut peer = runs.clone();
    for r in &mut peer {
        r.backend = "peer".into();
        r.solve_time_s *= 4.0;
    }
    peer[2].x[0] += 0.05;
    // A second peer that reports `converged` everywhere but stops 1e-3 above the best on the
    // first instance: a reported success, not a solve (its time must not count).
    let mut early = runs.clone();
    for r in &mut early {
        r.backend = "early".into();
    }
    early[0].x[0] += 0.05;
    peer[2].objective = f64::NAN; // the peer's own value is re-evaluated by the Rust objective anyway
    let peer_csv = d.path().join("peer.csv");
    std::fs::write(&peer_csv, super::record::csv(&peer).unwrap()).unwrap();
    std::fs::write(peer_csv.with_extension("json"), "{\"peer\": \"test\", \"version\": \"1\"}").unwrap();
    let early_csv = d.path().join("early.csv");
    std::fs::write(&early_csv, super::record::csv(&early).unwrap()).unwrap();
    std::fs::write(early_csv.with_extension("json"), "{\"peer\": \"early\", \"version\": \"1\"}").unwrap();
    let merged = d.path().join("merged");
    dispatch(SolversCommand::Compare {
        instances: set,
        config: config(d.path()),
        runs: vec![out.join("runs.csv"), peer_csv, early_csv],
        out: merged.clone(),
    })
    .unwrap();
    let m = crate::results::manifest::verify(&merged).unwrap();
    assert_eq!(m["peers"][0]["peer"], "test");
    let cmp = CsvFile::read(&merged.join("comparison.csv"), &[]).unwrap();
    let flagged: Vec<(String, String)> = cmp
        .records()
        .filter(|r| r.str("worse_than_best").unwrap() == "true")
        .map(|r| (r.str("instance").unwrap().to_string(), r.str("backend").unwrap().to_string()))
        .collect();
    assert!(flagged.contains(&("paper_3uav/dnmpc_0/step00550_uav1".to_string(), "peer".to_string())), "{flagged:?}");
    assert_eq!(flagged.iter().filter(|f| f.1 == "early").count(), 1, "{flagged:?}");
    let summary = CsvFile::read(&merged.join("summary.csv"), &[]).unwrap();
    let all: Vec<_> = summary.records().filter(|r| r.str("group").unwrap() == "all").collect();
    assert_eq!(all.len(), 3);
    // `early` reported success on 3 of 3 but solved 2: its first instance counts at the limit.
    assert_eq!(all[2].f64("reported_success_pct").unwrap(), 100.0);
    assert!((all[2].f64("success_pct").unwrap() - 200.0 / 3.0).abs() < 1e-9);
    let early_times = [10.0, early[1].solve_time_s, early[2].solve_time_s];
    let want = super::stats::shifted_geometric_mean(&early_times, 10.0).unwrap();
    assert!((all[2].f64("shm_time_s_sh10s").unwrap() - want).abs() <= 1e-12 * want);
    // 4× native's time where both converged; the third instance has no finite own objective,
    // so it is no success and counts at the time limit in the shifted geometric means.
    assert!((all[1].f64("median_time_ratio_vs_native").unwrap() - 4.0).abs() < 1e-9);
    assert!((all[1].f64("success_pct").unwrap() - 200.0 / 3.0).abs() < 1e-9);
    assert_eq!(all[0].f64("shm_ratio_sh10s").unwrap(), 1.0);
    let peer_times = [peer[0].solve_time_s, peer[1].solve_time_s, 10.0];
    for (col, sh) in [("sh10s", 10.0), ("sh100us", 1e-4)] {
        let want = super::stats::shifted_geometric_mean(&peer_times, sh).unwrap();
        let got = all[1].f64(&format!("shm_time_s_{col}")).unwrap();
        assert!((got - want).abs() <= 1e-12 * want, "{col}: {got} vs {want}");
        let ratio = want / all[0].f64(&format!("shm_time_s_{col}")).unwrap();
        assert!((all[1].f64(&format!("shm_ratio_{col}")).unwrap() - ratio).abs() <= 1e-9 * ratio);
    }
    let md = std::fs::read_to_string(merged.join("summary.md")).unwrap();
    assert!(md.contains("step00550_uav1 | near_target | peer"), "{md}");
}

#[test]
fn a_runs_file_with_an_unknown_instance_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let set = d.path().join("set");
    dispatch(SolversCommand::Instances { dumps: dumps(d.path()), out: set.clone(), max_per_group: Some(1) }).unwrap();
    let bad = d.path().join("bad.csv");
    std::fs::write(&bad, "instance,backend,status,objective,objective_start,iterations,evaluations,solve_time_s,repeats,x\nnope,p,converged,1,2,1,1,0.1,1,\n").unwrap();
    let e = dispatch(SolversCommand::Compare { instances: set, config: config(d.path()), runs: vec![bad], out: d.path().join("o") })
        .unwrap_err();
    assert!(e.to_string().contains("`nope`"), "{e}");
}
