//! The field's benchmark (docs/field-benchmark.md): its experiment files expand into the runs
//! the page states, at the make-reproduce subset and at the full set; a run stopped by the
//! compute limit is recorded as not completed and the REPORT section "The field's baselines" shows it
//! as such.

use harness::execute::{execute, ExecuteOptions};
use harness::experiment::{Experiment, Size};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// (experiment, planners in order, swarm sizes, instances of the subset, of the full set, wall
/// cap of the subset, of the full set): what docs/field-benchmark.md states.
type Stated = (&'static str, &'static [&'static str], &'static [usize], usize, usize, f64, f64);

const EVERY: &[&str] = &["dnmpc", "luis_qp", "orca", "bvc", "cbf", "apf", "hybrid_astar"];
const STATED: &[Stated] = &[
    ("field_antipodal", EVERY, &[4, 8, 16, 32, 64], 1, 16, 5.0, 120.0),
    ("field_random_transitions", &["dnmpc", "luis_qp", "orca", "bvc", "cbf", "apf"], &[4, 8, 16, 32, 64], 1, 16, 5.0, 120.0),
    ("field_forest", EVERY, &[4, 8, 16], 1, 16, 5.0, 120.0),
    ("field_antipodal_cnmpc", &["cnmpc"], &[4, 8], 1, 16, 5.0, 120.0),
    ("field_random_transitions_cnmpc", &["cnmpc"], &[4, 8], 1, 16, 5.0, 120.0),
    ("field_forest_cnmpc", &["cnmpc"], &[4, 8], 1, 16, 5.0, 120.0),
];

#[test]
fn the_field_experiments_expand_into_the_stated_runs() {
    for &(name, planners, sizes, subset, full, cap, full_cap) in STATED {
        let file = root().join(format!("experiments/{name}.toml"));
        for (size, instances, wall) in [(Size::Reproduce, subset, cap), (Size::Full, full, full_cap)] {
            let exp = Experiment::load_sized(&file, size).unwrap();
            assert_eq!(exp.runs.len(), sizes.len() * instances * planners.len(), "{name} at {size:?}");
            assert_eq!(exp.max_planner_cpu_s, Some(wall), "{name} at {size:?}");
            let labels: Vec<&str> = exp.planners.iter().map(|p| p.label()).collect();
            assert_eq!(labels, planners, "{name}");
            let mut ns: Vec<usize> = exp.runs.iter().map(|r| r.scenario.n_uavs()).collect();
            ns.dedup();
            assert_eq!(ns, sizes, "{name}: one block of runs per n, ascending");
            assert!(exp.runs.iter().all(|r| r.params.is_empty()), "{name}: the authors' defaults");
        }
    }
    // The cnmpc companions fly the same instances as the experiment of every other planner.
    for family in ["antipodal", "random_transitions", "forest"] {
        let all = Experiment::load(&root().join(format!("experiments/field_{family}.toml"))).unwrap();
        let cn = Experiment::load(&root().join(format!("experiments/field_{family}_cnmpc.toml"))).unwrap();
        for r in &cn.runs {
            let twin = all.runs.iter().find(|a| a.scenario.n_uavs() == r.scenario.n_uavs() && a.family == r.family).unwrap();
            assert_eq!(toml::to_string(&twin.scenario).unwrap(), toml::to_string(&r.scenario).unwrap(), "{family}");
        }
    }
}

#[test]
fn a_run_the_compute_limit_stops_is_recorded_and_reported_as_not_completed() {
    let d = tempfile::tempdir().unwrap();
    let exps = d.path().join("exps");
    std::fs::create_dir_all(&exps).unwrap();
    let scen = root().join("experiments/scenarios/paper_3uav.toml");
    // A limit no run can keep: every run stops after its first step.
    let text = format!(
        "name = \"field_tiny\"\nscenario = \"{}\"\nmax_planner_cpu_s = 1e-9\n[family]\nkind = \"antipodal\"\ninstances = 1\nseed = 0\nradius_m = 1.0\n[sweep]\nparameter = \"family.uavs\"\nvalues = [2, 4]\n[[planner]]\nkind = \"apf\"\n",
        scen.display()
    );
    std::fs::write(exps.join("field_tiny.toml"), text).unwrap();
    let results = d.path().join("results");
    let exp = Experiment::load(&exps.join("field_tiny.toml")).unwrap();
    execute(&exp, &ExecuteOptions { out: results.clone(), ..Default::default() }).unwrap();
    let summary = std::fs::read_to_string(results.join("field_tiny/summary.csv")).unwrap();
    assert_eq!(summary.matches(sim::compute_limit::NOT_COMPLETED).count(), 2, "{summary}");
    assert_eq!(summary.matches(",not_completed,").count(), 2, "{summary}");
    for f in ["field_success", "field_makespan", "field_compute", "field_makespan_profile"] {
        assert!(results.join(format!("field_tiny/{f}.png")).is_file() && results.join(format!("field_tiny/{f}.svg")).is_file(), "{f}");
    }
    let report = harness::render::report::write_report(&exps, &results).unwrap().text;
    let section = &report[report.find("## The field's baselines").expect("the section")..];
    assert!(section.contains("| apf | 0/1 (1 not completed) | 0/1 (1 not completed) |"), "{section}");
    assert!(section.contains("per-run limit on the planner's CPU time (`max_planner_cpu_s`): 1.000e-9 s"), "{section}");
}

/// `run` exits 0 when its only stopped runs are not completed ones (the compute limit is part
/// of the benchmark's design, so `make reproduce` goes on), and names them so.
#[test]
fn the_cli_run_exits_zero_when_runs_are_only_not_completed() {
    let d = tempfile::tempdir().unwrap();
    let scen = root().join("experiments/scenarios/paper_3uav.toml");
    let text = format!(
        "name = \"field_cli\"\nscenario = \"{}\"\nmax_planner_cpu_s = 1e-9\n[family]\nkind = \"antipodal\"\ninstances = 1\nseed = 0\nradius_m = 1.0\n[sweep]\nparameter = \"family.uavs\"\nvalues = [2]\n[[planner]]\nkind = \"apf\"\n",
        scen.display()
    );
    let file = d.path().join("field_cli.toml");
    std::fs::write(&file, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_swarmbench"))
        .args(["run", file.to_str().unwrap(), "--out", d.path().join("results").to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.contains("was not completed after"), "{err}");
}

/// Two regenerations of a small field experiment, the second with a busy loop on every core,
/// agree in every non-timing cell of every table: no wall clock decides an outcome. The compute
/// limit is set where these runs never reach it (they plan for milliseconds), as the field's
/// experiments set theirs far above a run's cost.
#[test]
fn a_field_experiment_regenerated_under_a_cpu_hog_has_identical_outcomes_and_tables() {
    let d = tempfile::tempdir().unwrap();
    let scen = root().join("experiments/scenarios/paper_3uav.toml");
    let text = format!(
        "name = \"field_hog\"\nscenario = \"{}\"\nmax_planner_cpu_s = 60.0\n[family]\nkind = \"antipodal\"\ninstances = 2\nseed = 0\nradius_m = 1.0\n[sweep]\nparameter = \"family.uavs\"\nvalues = [2, 4]\n[[planner]]\nkind = \"apf\"\n[[planner]]\nkind = \"orca\"\n",
        scen.display()
    );
    std::fs::write(d.path().join("field_hog.toml"), text).unwrap();
    let exp = Experiment::load(&d.path().join("field_hog.toml")).unwrap();
    let quiet = d.path().join("quiet");
    execute(&exp, &ExecuteOptions { out: quiet.clone(), ..Default::default() }).unwrap();
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let hogs: Vec<_> = (0..std::thread::available_parallelism().map_or(2, |n| n.get()))
        .map(|_| {
            let stop = stop.clone();
            std::thread::spawn(move || {
                let mut x = 0u64;
                while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                    x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
                }
            })
        })
        .collect();
    let loaded = d.path().join("loaded");
    let run = execute(&exp, &ExecuteOptions { out: loaded.clone(), ..Default::default() });
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    hogs.into_iter().for_each(|h| h.join().unwrap());
    run.unwrap();
    let tables = harness::results::compare_rows::compare_folders(&quiet.join("field_hog"), &loaded.join("field_hog")).unwrap();
    assert!(tables.iter().all(|t| t.rows > 0 && t.compared > 10), "{tables:?}");
    for t in &tables {
        assert!(t.differences.is_empty(), "{}: {:?}", t.table, t.differences);
    }
    let summary = std::fs::read_to_string(loaded.join("field_hog/summary.csv")).unwrap();
    assert!(!summary.contains("not_completed"), "{summary}");
}
