//! The command line as a newcomer meets it: the console line says the run's `outcome`, `run`
//! takes an experiment by the name `list` prints, a scenario passed as an experiment and a
//! missing scenario are named as such, the exit codes follow the convention (0 ok, 1 run
//! error, 2 bad input) in every command, `list` works outside the repository, the default
//! results folder follows SWARMBENCH_OUT, and `report` after a one-experiment run keeps every
//! other section's verdicts although the Parquet tables are not committed.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// Runs swarmbench in `cwd` with SWARMBENCH_OUT unset unless `env` sets it.
fn swarmbench(cwd: &Path, args: &[&str], env: &[(&str, &Path)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_swarmbench"));
    c.current_dir(cwd).args(args).env_remove("SWARMBENCH_OUT");
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

fn text(o: &Output) -> String {
    format!("rc {:?}\nstdout: {}\nstderr: {}", o.status.code(), String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A folder with `experiments/t.toml` (name `tiny`: the template planner, which ignores
/// obstacles, on the paper scenario, capped at 20 s) and `experiments/scenarios/s.toml`.
fn workspace() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    let exps = d.path().join("experiments");
    std::fs::create_dir_all(exps.join("scenarios")).unwrap();
    let scen = std::fs::read_to_string(root().join("experiments/scenarios/paper_3uav.toml")).unwrap();
    std::fs::write(exps.join("scenarios/s.toml"), scen.replacen("time_cap_s = 60.0", "time_cap_s = 20.0", 1)).unwrap();
    std::fs::write(
        exps.join("t.toml"),
        "name = \"tiny\"\ndescription = \"the template through the cylinders\"\nscenario = \"scenarios/s.toml\"\n[[planner]]\nkind = \"template\"\n",
    )
    .unwrap();
    d
}

#[test]
fn run_by_name_prints_the_outcome_and_where_the_results_went() {
    let d = workspace();
    let out = d.path().join("R");
    // By the name `list` prints, from the folder that holds experiments/.
    let o = swarmbench(d.path(), &["list"], &[]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("tiny "), "{}", text(&o));
    let o = swarmbench(d.path(), &["run", "tiny", "--out", out.to_str().unwrap()], &[]);
    assert!(o.status.success(), "{}", text(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    // The template flies straight through a cylinder's safety radius (an intrusion: obstacles
    // have no physical extent to touch): the outcome, not `reached`, is printed.
    assert!(stdout.contains("template: outcome=intrusion "), "{stdout}");
    assert!(!stdout.contains("reached="), "{stdout}");
    let summary = std::fs::read_to_string(out.join("tiny/summary.csv")).unwrap();
    assert!(summary.contains(",intrusion,"), "{summary}");
    assert!(stdout.contains(&format!("wrote {}", out.join("tiny").display())) && !stdout.contains("replacing"), "{stdout}");
    // Without --out, SWARMBENCH_OUT is the results folder; a second run says it replaced one.
    for k in 0..2 {
        let o = swarmbench(d.path(), &["run", "tiny", "--force"], &[("SWARMBENCH_OUT", out.as_path())]);
        assert!(o.status.success(), "{}", text(&o));
        assert!(String::from_utf8_lossy(&o.stdout).contains("replacing the results that were there"), "run {k}: {}", text(&o));
    }
    assert!(!d.path().join("results").exists(), "SWARMBENCH_OUT set: nothing may go to ./results");
    // A name that is no experiment: exit 2, naming the folder searched and what it holds.
    let o = swarmbench(d.path(), &["run", "tinyy", "--out", out.to_str().unwrap()], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(stderr(&o).contains("no experiment named `tinyy`") && stderr(&o).contains("tiny"), "{}", text(&o));
}

#[test]
fn a_scenario_given_as_an_experiment_and_a_missing_scenario_are_named() {
    let d = workspace();
    let exps = d.path().join("experiments");
    let o = swarmbench(d.path(), &["run", "experiments/scenarios/s.toml", "--out", "R"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(stderr(&o).contains("s.toml") && stderr(&o).contains("this is a scenario file"), "{}", text(&o));
    std::fs::write(exps.join("m.toml"), "name = \"m\"\nscenario = \"s.toml\"\n[[planner]]\nkind = \"template\"\n").unwrap();
    let o = swarmbench(d.path(), &["run", "experiments/m.toml", "--out", "R"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let err = stderr(&o);
    for part in
        ["experiments/m.toml", "field `scenario`", "`s.toml`", "relative to the experiment file's folder, experiments", "scenarios/s.toml"]
    {
        assert!(err.contains(part), "`{part}` missing: {err}");
    }
    assert!(!d.path().join("R").exists(), "nothing may be written for a rejected input");
}

#[test]
fn exit_codes_follow_the_convention_and_list_works_anywhere() {
    let d = tempfile::tempdir().unwrap();
    // Outside any repository: the planners, and the experiments of the source tree.
    let o = swarmbench(d.path(), &["list"], &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("planners:") && stdout.contains("template ") && stdout.contains("dnmpc "), "{stdout}");
    // A folder named that is not there is bad input.
    let o = swarmbench(d.path(), &["list", "--experiments", "nowhere"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(stderr(&o).contains("nowhere"), "{}", text(&o));
    // compare on folders without the Parquet tables (a fresh clone's results): exit 2, saying why.
    let committed = root().join("results/paper_3uav");
    let o = swarmbench(d.path(), &["compare", committed.to_str().unwrap(), committed.to_str().unwrap()], &[]);
    if !committed.join("summary.parquet").exists() {
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(stderr(&o).contains("summary.parquet") && stderr(&o).contains("not committed"), "{}", text(&o));
    }
    let o = swarmbench(d.path(), &["compare", "a", "b"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    // report on folders that are not there.
    let o = swarmbench(d.path(), &["report", "--results", "nowhere"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let o = swarmbench(d.path(), &["report", "--experiments", "nowhere", "--results", "."], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(!d.path().join("REPORT.md").exists());
}

/// The verdict lines (`- …`) of each `## ` section of a REPORT.md, with any kept-note.
fn verdicts(report: &str) -> Vec<(String, Vec<String>)> {
    report
        .split("\n## ")
        .skip(1)
        .map(|s| {
            let name = s.lines().next().unwrap_or_default().trim().to_string();
            (
                name,
                s.lines()
                    .filter(|l| l.starts_with("- ") || l.starts_with("**Partial") || l.starts_with("*No "))
                    .map(String::from)
                    .collect(),
            )
        })
        .collect()
}

#[test]
fn report_after_one_experiment_keeps_every_other_sections_verdicts() {
    let d = tempfile::tempdir().unwrap();
    let results = d.path().join("results");
    let copied = Command::new("cp").arg("-r").arg(root().join("results")).arg(&results).status().unwrap();
    assert!(copied.success());
    // As on a fresh clone: the Parquet tables are not committed; and without Table 3's table,
    // so that the flight_sim section must be kept from the committed text.
    for entry in walk(&results) {
        if entry.extension().is_some_and(|x| x == "parquet") {
            std::fs::remove_file(entry).unwrap();
        }
    }
    std::fs::remove_file(results.join("flight_sim/per_uav_times.csv")).unwrap();
    let committed = std::fs::read_to_string(root().join("results/REPORT.md")).unwrap();
    let (exps, res) = (root().join("experiments"), results.to_str().unwrap().to_string());
    let o = swarmbench(&root(), &["run", "experiments/paper_3uav.toml", "--out", &res, "--force"], &[]);
    assert!(o.status.success(), "{}", text(&o));
    let o = swarmbench(d.path(), &["report", "--experiments", exps.to_str().unwrap(), "--results", &res], &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(stderr(&o).contains("kept the section `flight_sim`"), "{}", text(&o));
    let now = std::fs::read_to_string(results.join("REPORT.md")).unwrap();
    assert!(!now.contains("Partial results"), "{now}");
    // Only an experiment that has no committed results folder may lack results.
    let uncommitted = std::fs::read_dir(&exps)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter(|p| !root().join("results").join(p.file_stem().unwrap()).is_dir())
        .count();
    assert_eq!(now.matches("No results yet").count(), uncommitted, "{now}");
    let (before, after) = (verdicts(&committed), verdicts(&now));
    // A section the committed report lacks (an experiment added since, without committed results,
    // or a report section over such experiments) is new, not changed: compared once committed.
    let after: Vec<_> = after.into_iter().filter(|(n, _)| before.iter().any(|(b, _)| b == n)).collect();
    assert_eq!(before.iter().map(|s| &s.0).collect::<Vec<_>>(), after.iter().map(|s| &s.0).collect::<Vec<_>>());
    // Numbers masked, each as one `#`: a claim of another section may cite the rerun
    // experiment's timing (e.g. five_uav_line's step-time ratio to paper_3uav), which differs
    // from run to run, also in its number of digits (0.9871 against 1.013).
    let masked = |lines: &[String]| -> Vec<String> {
        lines
            .iter()
            .map(|l| {
                let cs: Vec<char> = l.chars().collect();
                let (mut out, mut k) = (String::new(), 0);
                while k < cs.len() {
                    if cs[k].is_ascii_digit() {
                        while k < cs.len() && (cs[k].is_ascii_digit() || (cs[k] == '.' && cs.get(k + 1).is_some_and(char::is_ascii_digit)))
                        {
                            k += 1;
                        }
                        out.push('#');
                    } else {
                        out.push(cs[k]);
                        k += 1;
                    }
                }
                out
            })
            .collect()
    };
    for ((name, b), (_, a)) in before.iter().zip(&after) {
        assert_eq!(a.is_empty(), b.is_empty(), "{name}: verdicts lost");
        if name != "paper_3uav" {
            assert_eq!(masked(a), masked(b), "section {name} changed");
        }
        // A family's verdicts read only its own folder: unchanged to the digit.
        if name.starts_with("family_") {
            assert_eq!(a, b, "section {name} changed");
        }
    }
    // The kept section says so, once, and keeps the committed text below its note.
    let section = |r: &str| r.split("\n## ").find(|s| s.starts_with("flight_sim\n")).map(String::from).unwrap();
    let kept = section(&now);
    assert_eq!(kept.matches("*Kept from the previous REPORT.md:").count(), 1, "{kept}");
    assert!(kept.contains("per_uav_times.csv"), "{kept}");
    // A second report keeps it again without stacking notes.
    let o = swarmbench(d.path(), &["report", "--experiments", exps.to_str().unwrap(), "--results", &res], &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(section(&std::fs::read_to_string(results.join("REPORT.md")).unwrap()), kept);
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

/// Every verdict of REPORT is computable from committed files: on a copy of the committed
/// results with every Parquet table deleted (as on a fresh clone), `report` writes REPORT.md
/// identical to the committed one, byte for byte, and keeps no section from an earlier text.
#[test]
fn report_without_any_parquet_reproduces_the_committed_report_exactly() {
    let d = tempfile::tempdir().unwrap();
    let results = d.path().join("results");
    assert!(Command::new("cp").arg("-r").arg(root().join("results")).arg(&results).status().unwrap().success());
    for entry in walk(&results) {
        if entry.extension().is_some_and(|x| x == "parquet") {
            std::fs::remove_file(entry).unwrap();
        }
    }
    let exps = root().join("experiments");
    let o = swarmbench(d.path(), &["report", "--experiments", exps.to_str().unwrap(), "--results", results.to_str().unwrap()], &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(!stderr(&o).contains("kept the section"), "{}", text(&o));
    let committed = std::fs::read_to_string(root().join("results/REPORT.md")).unwrap();
    let now = std::fs::read_to_string(results.join("REPORT.md")).unwrap();
    assert!(now == committed, "REPORT.md differs from the committed one when regenerated without Parquet");
}
