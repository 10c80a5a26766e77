//! End-to-end checks of the experiment mechanisms on a shortened paper scenario: sweeps,
//! moving obstacles, disturbances with seeds, and resuming.

use harness::execute::{execute, ExecuteOptions, Outcome};
use harness::experiment::Experiment;
use planners::obstacle::Obstacle;
use planners::Scenario;
use sim::runner::{run, Quiet, RunOptions};
use std::path::{Path, PathBuf};

const SCEN: &str = include_str!("../../experiments/scenarios/paper_3uav.toml");

/// The paper scenario capped at `cap` seconds, with `extra` appended.
fn short(cap: f64, extra: &str) -> String {
    format!("{}\n{extra}", SCEN.replacen("time_cap_s = 60.0", &format!("time_cap_s = {cap}"), 1))
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_sweep_writes_one_row_per_value_with_the_value_column() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "s.toml", &short(0.4, ""));
    let e = write(d.path(), "e.toml", "name = \"sw\"\nscenario = \"s.toml\"\nseeds = [3, 4]\n[sweep]\nparameter = \"scenario.horizon.segments\"\nvalues = [1, 2, 5]\n[[planner]]\nkind = \"dnmpc\"\n");
    let exp = Experiment::load(&e).unwrap();
    let Outcome::Ran(rows) = execute(&exp, &ExecuteOptions { out: d.path().into(), ..Default::default() }).unwrap() else { panic!() };
    assert_eq!(rows.len(), 6);
    let csv = std::fs::read_to_string(d.path().join("sw/summary.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(&header[..4], &["planner", "segments", "run", "scenario"]);
    let seg_seed: Vec<(String, String)> = csv
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[1].to_string(), c[header.iter().position(|h| *h == "seed").unwrap()].to_string())
        })
        .collect();
    let want: Vec<(String, String)> = [("1.0", "3"), ("1.0", "4"), ("2.0", "3"), ("2.0", "4"), ("5.0", "3"), ("5.0", "4")]
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    assert_eq!(seg_seed, want);
    // decision_vars follows the swept M: 3M + 1.
    let dv: Vec<&str> =
        csv.lines().skip(1).map(|l| l.split(',').nth(header.iter().position(|h| *h == "decision_vars").unwrap()).unwrap()).collect();
    assert_eq!(dv, vec!["4", "4", "7", "7", "16", "16"]);
}

#[test]
fn the_moving_obstacle_is_where_it_should_be_and_distances_to_it_are_recorded() {
    let extra =
        "[[obstacle]]\ncenter = [-1.5, 0.65]\nradius = 0.15\nmotion = { kind = \"back_and_forth\", to = [1.5, 0.65], speed_m_s = 0.5 }\n";
    let s = Scenario::from_toml_str(Path::new("m.toml"), &short(0.8, extra)).unwrap();
    let o = Obstacle::from_spec(&s.obstacles[6]);
    // Out along +x for 6 s, back for 6 s: period 12 s.
    for (t, x, vx) in [(0.0, -1.5, 0.5), (2.0, -0.5, 0.5), (6.0, 1.5, 0.5), (7.0, 1.0, -0.5), (12.0, -1.5, 0.5), (15.5, 0.25, 0.5)] {
        let snap = o.snapshot(t);
        assert!((snap.center[0] - x).abs() < 1e-12 && (snap.center[1] - 0.65).abs() < 1e-12, "t = {t}: {:?}", snap.center);
        if t != 6.0 && t != 12.0 {
            assert_eq!(snap.velocity[0], vx, "t = {t}");
        }
    }
    let mut p = sim::registry::planner("dnmpc", &s, &toml::Table::new()).unwrap();
    let rec = run(&s, p.as_mut(), "dnmpc", &RunOptions::default(), &mut Quiet).unwrap();
    assert_eq!(rec.steps, 20);
    for r in &rec.records {
        let c = o.snapshot(r.time_s).center;
        let d = (r.state.p.x - c[0]).hypot(r.state.p.y - c[1]);
        assert_eq!(r.obstacle_distances.len(), 7);
        assert!((r.obstacle_distances[6] - d).abs() < 1e-12);
    }
}

fn flight(s: &Scenario, seed: u64) -> Vec<planners::Vec3> {
    let mut p = sim::registry::planner("dnmpc", s, &toml::Table::new()).unwrap();
    let rec = run(s, p.as_mut(), "dnmpc", &RunOptions { seed, ..Default::default() }, &mut Quiet).unwrap();
    rec.final_states.iter().map(|x| x.p).collect()
}

#[test]
fn disturbances_change_the_flight_and_the_seed_reproduces_it() {
    let none = Scenario::from_toml_str(Path::new("a.toml"), &short(1.0, "")).unwrap();
    let gauss = Scenario::from_toml_str(
        Path::new("g.toml"),
        &short(1.0, "[disturbance]\nkind = \"gaussian\"\nvariance = 1e-4\nclip = 0.03\naxes = [0, 1, 2]\n"),
    )
    .unwrap();
    let sine = Scenario::from_toml_str(
        Path::new("s.toml"),
        &short(1.0, "[disturbance]\nkind = \"sinusoidal\"\namplitude = 1e-2\nfrequency_hz = 0.5\naxes = [0, 1]\n"),
    )
    .unwrap();
    let base = flight(&none, 1);
    assert_ne!(flight(&gauss, 1), base);
    assert_ne!(flight(&sine, 1), base);
    assert_eq!(flight(&gauss, 1), flight(&gauss, 1), "same seed, same flight");
    assert_ne!(flight(&gauss, 1), flight(&gauss, 2));
    assert_eq!(flight(&none, 1), flight(&none, 2), "without disturbance the seed is irrelevant");
}

#[test]
fn resume_skips_finished_experiments_unless_forced() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "s.toml", &short(0.2, ""));
    let e = write(d.path(), "e.toml", "name = \"r\"\nscenario = \"s.toml\"\n[[planner]]\nkind = \"dnmpc\"\n");
    let exp = Experiment::load(&e).unwrap();
    let opts = ExecuteOptions { out: d.path().into(), ..Default::default() };
    assert!(matches!(execute(&exp, &opts).unwrap(), Outcome::Ran(_)));
    let stamp = std::fs::metadata(d.path().join("r/summary.csv")).unwrap().modified().unwrap();
    assert!(matches!(execute(&exp, &opts).unwrap(), Outcome::UpToDate));
    assert_eq!(std::fs::metadata(d.path().join("r/summary.csv")).unwrap().modified().unwrap(), stamp);
    assert!(matches!(execute(&exp, &ExecuteOptions { force: true, ..opts.clone() }).unwrap(), Outcome::Ran(_)));
    // A changed experiment file is not up to date.
    write(d.path(), "e.toml", "name = \"r\"\nscenario = \"s.toml\"\nseed = 5\n[[planner]]\nkind = \"dnmpc\"\n");
    let exp = Experiment::load(&e).unwrap();
    assert!(matches!(execute(&exp, &opts).unwrap(), Outcome::Ran(_)));
}

#[test]
fn three_merged_shards_equal_the_unsharded_result() {
    use harness::results::merge::merge;
    use harness::results::shard::Shard;
    use polars::prelude::*;
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "s.toml", &short(0.3, ""));
    let e = write(d.path(), "e.toml", "name = \"sh\"\nscenario = \"s.toml\"\n[sweep]\nparameter = \"scenario.weights.beta2\"\nvalues = [0.1, 0.4, 0.7, 1.0]\n[[planner]]\nkind = \"dnmpc\"\n[[planner]]\nkind = \"dnmpc\"\nlabel = \"gs\"\n[planner.params]\nupdate = \"gauss_seidel\"\n");
    let exp = Experiment::load(&e).unwrap();
    let whole = d.path().join("whole");
    execute(&exp, &ExecuteOptions { out: whole.clone(), ..Default::default() }).unwrap();
    let shards = d.path().join("shards");
    for i in 0..3 {
        execute(&exp, &ExecuteOptions { out: shards.clone(), shard: Some(Shard { index: i, count: 3 }), ..Default::default() }).unwrap();
    }
    let dirs: Vec<PathBuf> = (0..3).map(|i| shards.join("sh").join(format!("shard-{i}-of-3"))).collect();
    let merged = d.path().join("merged");
    assert_eq!(merge(&dirs, &merged).unwrap(), 8);
    let read = |p: PathBuf| ParquetReader::new(std::fs::File::open(p).unwrap()).finish().unwrap();
    // Wall-time columns differ from run to run; everything else must be identical.
    let timing = harness::results::compare_rows::TIMING_COLUMNS;
    for file in ["summary.parquet", "steps.parquet"] {
        let a = read(whole.join("sh").join(file));
        let b = read(merged.join(file));
        assert_eq!(a.get_column_names(), b.get_column_names(), "{file}");
        assert_eq!(a.height(), b.height(), "{file}");
        for name in a.get_column_names() {
            if timing.contains(&name.as_str()) {
                continue;
            }
            assert!(
                a.column(name).unwrap().as_materialized_series().equals_missing(b.column(name).unwrap().as_materialized_series()),
                "{file}: column {name} differs"
            );
        }
    }
    // Two shards of the same run cannot be merged.
    assert!(merge(&[dirs[0].clone(), dirs[0].clone()], &d.path().join("bad")).is_err());
}

/// The timing mode flies every run `repeats` times in an interleaved order on one pinned CPU:
/// one summary row per run whose timing columns are medians with intervals around them, one
/// `timing_repeats.csv` row per flight, and every column that is not a clock identical to
/// the same experiment flown once.
#[test]
fn the_timing_mode_repeats_interleaves_and_leaves_the_flights_as_they_are() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "s.toml", &short(0.6, ""));
    let body =
        "scenario = \"s.toml\"\n[sweep]\nparameter = \"scenario.horizon.segments\"\nvalues = [1, 2, 5]\n[[planner]]\nkind = \"dnmpc\"\n";
    let once = Experiment::load(&write(d.path(), "once.toml", &format!("name = \"once\"\n{body}"))).unwrap();
    let timed =
        Experiment::load(&write(d.path(), "timed.toml", &format!("name = \"timed\"\n{body}[timing]\nrepeats = 3\norder_seed = 4\n")))
            .unwrap();
    assert_eq!(timed.timing.map(|t| t.repeats), Some(3));
    let opts = ExecuteOptions { out: d.path().into(), ..Default::default() };
    let Outcome::Ran(a) = execute(&once, &opts).unwrap() else { panic!() };
    let Outcome::Ran(b) = execute(&timed, &opts).unwrap() else { panic!() };
    assert_eq!(a.len(), 3);
    // Debug text compares NaN columns as equal.
    let untimed = |v: &[sim::metrics::Summary]| v.iter().map(|s| format!("{:?}", s.without_times())).collect::<Vec<_>>();
    assert_eq!(untimed(&a), untimed(&b));
    assert!(b.iter().all(|s| s.compute_per_replan_cpu_mean_s > 0.0 && s.evaluations_per_replan > 0.0), "{b:?}");

    let dir = d.path().join("timed");
    use polars::prelude::SerReader;
    let summary =
        polars::prelude::CsvReadOptions::default().try_into_reader_with_file_path(Some(dir.join("summary.csv"))).unwrap().finish().unwrap();
    let col = |c: &str| summary.column(c).unwrap().cast(&polars::prelude::DataType::Float64).unwrap().f64().unwrap().to_vec();
    assert!(col("timing_repeats").iter().all(|r| *r == Some(3.0)));
    for (clock, lo, hi) in [
        ("compute_per_replan_cpu_mean_s", "compute_per_replan_cpu_mean_lo_s", "compute_per_replan_cpu_mean_hi_s"),
        ("compute_per_replan_mean_s", "compute_per_replan_mean_lo_s", "compute_per_replan_mean_hi_s"),
    ] {
        for ((m, l), h) in col(clock).iter().zip(col(lo)).zip(col(hi)) {
            let (m, l, h) = (m.unwrap(), l.unwrap(), h.unwrap());
            assert!(l <= m && m <= h, "{clock}: {l} ≤ {m} ≤ {h}");
        }
    }
    let repeats = std::fs::read_to_string(dir.join("timing_repeats.csv")).unwrap();
    let header: Vec<&str> = repeats.lines().next().unwrap().split(',').collect();
    let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = repeats.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 9, "{repeats}");
    let mut positions: Vec<usize> = rows.iter().map(|r| r[at("position")].parse().unwrap()).collect();
    let order: Vec<usize> = positions.clone();
    positions.sort_unstable();
    assert_eq!(positions, (0..9).collect::<Vec<_>>());
    // Not flown in sweep order: rows are listed by (run, repeat), their positions are shuffled.
    assert_ne!(order, (0..9).collect::<Vec<_>>());
    let manifest = std::fs::read_to_string(dir.join("manifest.json")).unwrap();
    assert!(manifest.contains("timing mode: one flight at a time"), "{manifest}");
    assert!(!dir.join(".repeats").exists());
}
