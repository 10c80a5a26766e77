//! The native solver is never worse than the one it replaced: on each of the 36 paper
//! instances (`tests/data/paper_3uav_instances`), the objective at the native backend's result
//! (re-evaluated by the objective code, from the instance's warm start or the cold start) is
//! at most `REL_TOL` relative above the objective the solver of main at 840de1c reached
//! there (`tests/data/native_baseline_objectives.txt`, which says how it was made).
//!
//! `write_fixture` (ignored) prints the fixture's lines for the solver it is built with.

use planners::cost::Need;
use planners::nlp::objective::evaluate;
use planners::nlp::solve::{cold_start, UavNlp};
use planners::nlp::{Instance, Workspace};
use planners::solver::{Backend, Native, Settings};
use std::collections::BTreeMap;
use std::path::Path;

const REL_TOL: f64 = 1e-6;

fn data(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(rel)
}

/// (file name, objective at the native result) for every instance, in file-name order.
fn native_objectives() -> Vec<(String, f64)> {
    let mut files: Vec<_> = std::fs::read_dir(data("paper_3uav_instances")).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    files
        .iter()
        .map(|f| {
            let inst = Instance::load(f).unwrap();
            let mut ws = Workspace::for_instance(&inst);
            let mut backend = Native::new(inst.params.dim(), Settings::default());
            let mut x = inst.warm_start.clone().unwrap_or_else(|| cold_start(&inst));
            backend.solve(&mut UavNlp { inst: &inst, ws: &mut ws }, &mut x);
            (f.file_name().unwrap().to_string_lossy().into_owned(), evaluate(&inst, &x, Need::Value, &mut ws))
        })
        .collect()
}

/// The fixture: `name objective` per line, `#` comments.
fn baseline() -> BTreeMap<String, f64> {
    let text = std::fs::read_to_string(data("native_baseline_objectives.txt")).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let (name, value) = l.split_once(' ').unwrap_or_else(|| panic!("fixture line without a value: {l}"));
            (name.to_string(), value.trim().parse().unwrap_or_else(|e| panic!("fixture value {value:?}: {e}")))
        })
        .collect()
}

#[test]
fn native_objective_is_never_worse_than_the_baseline() {
    let base = baseline();
    let now = native_objectives();
    assert_eq!(base.len(), 36, "fixture entries");
    assert_eq!(now.len(), 36, "instances");
    let mut worse = Vec::new();
    for (name, f) in &now {
        let b = *base.get(name).unwrap_or_else(|| panic!("{name} missing from the fixture"));
        if !(f.is_finite() && *f <= b + REL_TOL * b.abs()) {
            worse.push(format!("{name}: {f:.17e} vs baseline {b:.17e} (rel {:+.2e})", (f - b) / b.abs()));
        }
    }
    assert!(worse.is_empty(), "worse than the baseline by more than {REL_TOL:e} relative:\n{}", worse.join("\n"));
}

#[test]
#[ignore = "prints the fixture lines for the solver built here"]
fn write_fixture() {
    for (name, f) in native_objectives() {
        println!("{name} {f:.17e}");
    }
}
