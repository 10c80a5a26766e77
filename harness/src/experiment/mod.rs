//! Experiment files (TOML): a scenario, the planners to run on it, and an optional sweep.
//!
//! ```toml
//! name = "sweep_m"                        # output folder, `experiment` name
//! description = "…"
//! scenario = "scenarios/paper_3uav.toml"  # relative to this file
//! seed = 0                                # or seeds = [0, 1, 2]: one run per seed
//! parallel = true                         # runs in parallel across cores (false for timing)
//! record_predictions = true               # false: no predicted horizons / distance lists in
//!                                         # steps.parquet (large swarms)
//! export_trajectories = false             # true: every UAV's planned and flown trajectory
//!                                         # as CSV and Crazyswarm files in export/
//! max_planner_cpu_s = 60.0                # optional: stop a run once the planner's own CPU
//!                                         # time passes this (sim::compute_limit); it ends
//!                                         # as `not_completed`, no verdict on the planner
//! full_max_planner_cpu_s = 600.0          # optional: the limit of the full set (--full)
//!
//! [timing]                                # optional: the timing mode (timing_mode): every
//! repeats = 5                             # run flown 5 times, one at a time on one pinned
//!                                         # CPU, in a seeded interleaved order; `parallel`
//!                                         # is then ignored
//!
//! [comm]                                  # communication model (default: ideal)
//! delay_s = 0.0
//! loss_probability = 0.0
//!
//! [family]                                # optional: a scenario family on `scenario` as its
//! kind = "random_transitions"             # base (crate::experiment::families); one run per instance
//! instances = 8                           # (× sweep values × seeds × planners)
//! full_instances = 64                     # optional: the documented full set, flown by
//!                                         # `swarmbench run --full` (make reproduce-full)
//! seed = 0
//! uavs = 4                                # the kind's own parameters
//!
//! [sweep]                                 # one run per value (× seeds × planners)
//! parameter = "scenario.horizon.segments" # scenario.<path>, planner.<path>, comm.<field>
//!                                         # or family.<param>
//! values = [1, 2, 4, 5, 10, 20]           # or parameter = "scenario" and values = scenario
//!                                         # files (relative to this file): one run per file
//!
//! [[planner]]
//! kind = "dnmpc"                          # a name from `swarmbench list`
//! label = "dnmpc"                         # the `planner` column (defaults to kind)
//! [planner.params]                        # the planner's own parameters
//! update = "jacobi"
//! ```

pub mod families;
pub mod locate;
pub mod memory_estimate;
pub mod runs;
pub mod scenario_gen;
pub mod sweep;
pub mod timing_mode;

use families::FamilySpec;
use planners::error::{from_toml, read_file};
use planners::{BuildContext, FieldError, InputError, Scenario};
use runs::{Plan, PlannerSpec, RunSpec};
use serde::Deserialize;
use sha2::{Digest, Sha256};
use sim::registry;
use std::path::{Path, PathBuf};
use sweep::{Sweep, SweepFile};

/// An experiment file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentFile {
    name: String,
    #[serde(default)]
    description: String,
    scenario: PathBuf,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    seeds: Vec<u64>,
    #[serde(default = "yes")]
    parallel: bool,
    #[serde(default = "yes")]
    record_predictions: bool,
    #[serde(default)]
    export_trajectories: bool,
    #[serde(default)]
    max_planner_cpu_s: Option<f64>,
    #[serde(default)]
    full_max_planner_cpu_s: Option<f64>,
    /// Replaced by `max_planner_cpu_s`: read only to say so.
    #[serde(default)]
    max_run_wall_s: Option<toml::Value>,
    #[serde(default)]
    full_max_run_wall_s: Option<toml::Value>,
    #[serde(default)]
    comm: toml::Table,
    #[serde(default)]
    sweep: Option<SweepFile>,
    #[serde(default)]
    family: Option<toml::Table>,
    #[serde(default)]
    timing: Option<timing_mode::TimingFile>,
    #[serde(rename = "planner")]
    planners: Vec<PlannerSpec>,
}

fn yes() -> bool {
    true
}

/// A loaded and validated experiment, expanded into its runs.
#[derive(Debug, Clone)]
pub struct Experiment {
    pub file: PathBuf,
    pub name: String,
    pub description: String,
    pub scenario_file: PathBuf,
    /// The scenario as written (before any sweep override).
    pub scenario: Scenario,
    /// SHA-256 of the scenario file's bytes.
    pub scenario_sha256: String,
    /// SHA-256 of the experiment file's bytes.
    pub experiment_sha256: String,
    /// SHA-256 over the files the external planners depend on (program, script arguments,
    /// `fingerprint` lists; see [`programs_sha256`]); `None` without external planners.
    pub programs_sha256: Option<String>,
    pub parallel: bool,
    /// Which set of the file this is: what `make reproduce` runs or the documented full set.
    pub size: Size,
    /// Whether the records keep predicted horizons and distance lists.
    pub record_predictions: bool,
    /// Whether the results get every UAV's trajectories for a flight stack (`export/`).
    pub export_trajectories: bool,
    /// The per-run limit on the planner's CPU time at this size, s ([`sim::compute_limit`]);
    /// `None`: none.
    pub max_planner_cpu_s: Option<f64>,
    /// The timing mode (`[timing]`): repeated, interleaved, serial pinned flights.
    pub timing: Option<timing_mode::TimingMode>,
    pub sweep: Option<Sweep>,
    /// The `[family]` section as written (before any sweep override).
    pub family: Option<FamilySpec>,
    pub planners: Vec<PlannerSpec>,
    pub runs: Vec<RunSpec>,
}

/// Hex SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Which set of an experiment file runs: the one `make reproduce` runs within its time budget,
/// or the documented full set (`swarmbench run --full`, `make reproduce-full`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Size {
    #[default]
    Reproduce,
    Full,
}

/// The scenario file an experiment names: its path, text, parsed scenario and table.
struct ScenarioSource {
    file: PathBuf,
    text: String,
    scenario: Scenario,
    table: toml::Table,
}

impl ScenarioSource {
    fn read(experiment_file: &Path, rel: &Path) -> Result<Self, InputError> {
        let (file, text) = locate::read_scenario(experiment_file, "scenario", rel)?;
        let scenario = Scenario::from_toml_str(&file, &text)?;
        let table: toml::Table =
            toml::from_str(&text).map_err(|e| InputError::Syntax { file: file.clone(), format: "TOML", reason: e.to_string() })?;
        Ok(Self { file, text, scenario, table })
    }
}

/// Parses an experiment file; at `Size::Full` a family flies its `full_instances` where the
/// file names them.
fn parse(file: &Path, size: Size) -> Result<(String, ExperimentFile), InputError> {
    let text = read_file(file)?;
    let mut raw: ExperimentFile = from_toml(file, &text).map_err(|e| match toml::from_str::<toml::Table>(&text) {
        Ok(t) if locate::looks_like_scenario(&t) => InputError::Syntax {
            file: file.to_path_buf(),
            format: "experiment file",
            reason: "this is a scenario file (it has scenario sections such as [bounds] and no [[planner]]); \
                     `run` takes an experiment file, which names its scenario in `scenario = \"…\"` and lists the \
                     planners to fly, e.g. experiments/paper_3uav.toml"
                .into(),
        },
        _ => e,
    })?;
    if size == Size::Full && raw.full_max_planner_cpu_s.is_some() {
        raw.max_planner_cpu_s = raw.full_max_planner_cpu_s;
    }
    if size == Size::Full
        && let Some(family) = raw.family.as_mut()
        && let Some(full) = family.get(families::FULL_INSTANCES).cloned()
    {
        family.insert("instances".into(), full);
    }
    Ok((text, raw))
}

fn bad(file: &Path, field: impl Into<String>, reason: impl Into<String>) -> InputError {
    InputError::field(file, FieldError::new(field, reason))
}

/// The checks on the file's own fields: its name and planner entries.
fn validate_name_and_planners(file: &Path, raw: &ExperimentFile) -> Result<(), InputError> {
    if raw.name.trim().is_empty() || raw.name.contains(['/', '\\']) || raw.name.starts_with('.') {
        return Err(bad(file, "name", "expected a non-empty name without path separators"));
    }
    if raw.planners.is_empty() {
        return Err(bad(file, "planner", "expected at least one [[planner]]"));
    }
    for (old, new, set) in [
        ("max_run_wall_s", "max_planner_cpu_s", raw.max_run_wall_s.is_some()),
        ("full_max_run_wall_s", "full_max_planner_cpu_s", raw.full_max_run_wall_s.is_some()),
    ] {
        if set {
            let why = format!(
                "the wall-clock cap is gone: no wall clock decides a run's outcome; use `{new}`, a limit on the planner's own CPU \
                 time (a run it stops is not completed, never a failure)"
            );
            return Err(bad(file, old, why));
        }
    }
    for (field, cap) in [("max_planner_cpu_s", raw.max_planner_cpu_s), ("full_max_planner_cpu_s", raw.full_max_planner_cpu_s)] {
        if let Some(cap) = cap.filter(|c| !(c.is_finite() && *c > 0.0 && *c <= 1e6)) {
            return Err(bad(file, field, format!("expected a CPU time in (0, 1e6] s, got {cap}")));
        }
    }
    Ok(())
}

/// Every planner entry names a registered kind, and labels are unique.
fn validate_planner_kinds(file: &Path, planners: &[PlannerSpec]) -> Result<(), InputError> {
    let mut labels = std::collections::HashSet::new();
    for (k, p) in planners.iter().enumerate() {
        if registry::find(&p.kind).is_none() {
            return Err(bad(file, format!("planner[{k}].kind"), registry::unknown_kind(&p.kind).reason));
        }
        if !labels.insert(p.label().to_string()) {
            return Err(bad(file, format!("planner[{k}].label"), format!("duplicate label `{}`", p.label())));
        }
    }
    Ok(())
}

/// The hash that decides whether results are current: the scenario file's bytes alone, or
/// with a scenario sweep every swept file's bytes and with a family every generated
/// instance's text too.
fn scenario_hash(scenario_text: &str, sweep: Option<&Sweep>, has_family: bool, instance_texts: &[String]) -> String {
    let swept = sweep.map_or(&[][..], |s| &s.scenarios[..]);
    if swept.is_empty() && !has_family {
        return sha256_hex(scenario_text.as_bytes());
    }
    let mut input = sha256_hex(scenario_text.as_bytes());
    for (_, text) in swept {
        input.push_str(&sha256_hex(text.as_bytes()));
    }
    for text in instance_texts {
        input.push_str(&sha256_hex(text.as_bytes()));
    }
    sha256_hex(input.as_bytes())
}

impl Experiment {
    /// What a planner of this experiment file is built with: paths relative to the file's folder.
    pub fn build_context(file: &Path) -> BuildContext {
        BuildContext { base_dir: file.parent().unwrap_or(Path::new(".")).to_path_buf(), run_dir: None, allow_external: true }
    }

    /// Reads the experiment file and its scenario, expands the runs and checks every planner
    /// entry by building it on every run's scenario: the set `make reproduce` runs.
    pub fn load(file: &Path) -> Result<Self, InputError> {
        Self::load_sized(file, Size::Reproduce)
    }

    /// [`Experiment::load`] at the given size: `Size::Full` flies a family's `full_instances`
    /// where the file names them.
    pub fn load_sized(file: &Path, size: Size) -> Result<Self, InputError> {
        let (text, raw) = parse(file, size)?;
        validate_name_and_planners(file, &raw)?;
        let source = ScenarioSource::read(file, &raw.scenario)?;
        validate_planner_kinds(file, &raw.planners)?;
        let sweep = raw.sweep.map(|s| Sweep::resolve(file, s, raw.family.is_some())).transpose()?;
        let family = raw.family.as_ref().map(FamilySpec::from_table).transpose().map_err(|e| bad(file, e.field, e.reason))?;
        let timing = raw.timing.map(|t| t.validate()).transpose().map_err(|e| bad(file, e.field, e.reason))?;
        let seeds = if raw.seeds.is_empty() { vec![raw.seed] } else { raw.seeds.clone() };
        let plan = Plan {
            file,
            scenario_file: &source.file,
            scenario: &source.scenario,
            scenario_table: &source.table,
            comm: &raw.comm,
            family: family.as_ref().zip(raw.family.as_ref()),
            sweep: sweep.as_ref(),
            seeds: &seeds,
            planners: &raw.planners,
            build_context: &Self::build_context(file),
        };
        let (runs, instance_texts) = plan.expand()?;
        Ok(Self {
            file: file.to_path_buf(),
            name: raw.name,
            description: raw.description,
            scenario_sha256: scenario_hash(&source.text, sweep.as_ref(), family.is_some(), &instance_texts),
            experiment_sha256: sha256_hex(text.as_bytes()),
            programs_sha256: programs_sha256(file, &runs)?,
            scenario_file: source.file,
            scenario: source.scenario,
            parallel: raw.parallel,
            size,
            record_predictions: raw.record_predictions,
            export_trajectories: raw.export_trajectories,
            max_planner_cpu_s: raw.max_planner_cpu_s,
            timing,
            sweep,
            family,
            planners: raw.planners,
            runs,
        })
    }
}

/// SHA-256 over (path, SHA-256 of contents) of every file the experiment's external planners
/// depend on ([`sim::external::planner::input_files`]), so that editing a planner's script or
/// one of its listed modules reruns the experiment; `None` without external planners.
fn programs_sha256(file: &Path, runs: &[RunSpec]) -> Result<Option<String>, InputError> {
    let base = file.parent().unwrap_or(Path::new("."));
    let mut files = std::collections::BTreeSet::new();
    let mut any = false;
    for r in runs.iter().filter(|r| r.kind == <sim::external::ExternalKind as planners::PlannerKind>::NAME) {
        any = true;
        let p: sim::external::ExternalParams = planners::planner::parse_params(&r.params).map_err(|e| InputError::field(file, e))?;
        let cwd = sim::external::planner::working_dir(&p, base);
        let listed = sim::external::planner::input_files(&p, &cwd)
            .map_err(|e| InputError::field(file, FieldError::new(format!("planner.params.{}", e.field), e.reason)))?;
        files.extend(listed);
    }
    if !any {
        return Ok(None);
    }
    let mut text = String::new();
    for f in files {
        let bytes = std::fs::read(&f).map_err(|source| InputError::Io { file: f.clone(), source })?;
        text += &format!("{}={}\n", f.display(), sha256_hex(&bytes));
    }
    Ok(Some(sha256_hex(text.as_bytes())))
}

/// With `refuse`, an experiment naming an external planner is bad input (exit 2): such a
/// planner runs another program with the user's rights (`run --no-external`,
/// SWARMBENCH_NO_EXTERNAL=1). Checked before anything runs; loading never starts a program.
pub fn refuse_external(exp: &Experiment, refuse: bool) -> Result<(), InputError> {
    match exp.runs.iter().position(|r| r.kind == <sim::external::ExternalKind as planners::PlannerKind>::NAME) {
        Some(k) if refuse => {
            let label = &exp.runs[k].label;
            Err(InputError::field(
                &exp.file,
                FieldError::new("planner.kind", format!("`{label}` is an external planner: {}", sim::external::planner::refused().reason)),
            ))
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use families::FamilyTag;
    use sim::cell::Cell;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    const SCEN: &str = include_str!("../../../experiments/scenarios/paper_3uav.toml");

    #[test]
    fn a_sweep_expands_into_values_times_seeds_times_planners() {
        let d = tempfile::tempdir().unwrap();
        write(d.path(), "s.toml", SCEN);
        let e = write(d.path(), "e.toml", "name = \"sw\"\nscenario = \"s.toml\"\nseeds = [1, 2]\n[sweep]\nparameter = \"scenario.horizon.segments\"\nvalues = [1, 4, 5]\n[[planner]]\nkind = \"dnmpc\"\n[[planner]]\nkind = \"dnmpc\"\nlabel = \"gs\"\n[planner.params]\nupdate = \"gauss_seidel\"\n");
        let exp = Experiment::load(&e).unwrap();
        assert_eq!(exp.runs.len(), 3 * 2 * 2);
        let segs: Vec<usize> = exp.runs.iter().map(|r| r.scenario.horizon.segments).collect();
        assert_eq!(&segs[..4], &[1, 1, 1, 1]);
        assert_eq!(segs[11], 5);
        assert_eq!(exp.runs[3].seed, 2);
        assert_eq!(exp.runs[1].label, "gs");
        assert_eq!(exp.runs[5].sweep, Some(("segments".into(), Cell::F64(4.0))));
    }

    #[test]
    fn the_compute_limit_is_read_per_size_and_a_bad_or_retired_one_is_named() {
        let d = tempfile::tempdir().unwrap();
        write(d.path(), "s.toml", SCEN);
        let e = write(
            d.path(),
            "e.toml",
            "name = \"w\"\nscenario = \"s.toml\"\nmax_planner_cpu_s = 5.0\nfull_max_planner_cpu_s = 120.0\n[[planner]]\nkind = \"apf\"\n",
        );
        assert_eq!(Experiment::load(&e).unwrap().max_planner_cpu_s, Some(5.0));
        assert_eq!(Experiment::load_sized(&e, Size::Full).unwrap().max_planner_cpu_s, Some(120.0));
        let only = write(d.path(), "o.toml", "name = \"w\"\nscenario = \"s.toml\"\nmax_planner_cpu_s = 5.0\n[[planner]]\nkind = \"apf\"\n");
        assert_eq!(
            Experiment::load_sized(&only, Size::Full).unwrap().max_planner_cpu_s,
            Some(5.0),
            "without a full cap the cap holds for both"
        );
        for (field, v) in [("max_planner_cpu_s", "0.0"), ("full_max_planner_cpu_s", "-3.0"), ("max_planner_cpu_s", "nan")] {
            let b =
                write(d.path(), "b.toml", &format!("name = \"w\"\nscenario = \"s.toml\"\n{field} = {v}\n[[planner]]\nkind = \"apf\"\n"));
            let err = Experiment::load(&b).unwrap_err().to_string();
            assert!(err.contains("b.toml") && err.contains(field) && err.contains("expected a CPU time"), "{err}");
        }
        // The retired wall-clock cap is refused with its replacement named.
        let old = write(d.path(), "old.toml", "name = \"w\"\nscenario = \"s.toml\"\nmax_run_wall_s = 5.0\n[[planner]]\nkind = \"apf\"\n");
        let err = Experiment::load(&old).unwrap_err().to_string();
        assert!(err.contains("old.toml") && err.contains("max_run_wall_s") && err.contains("max_planner_cpu_s"), "{err}");
    }

    #[test]
    fn a_sweep_value_that_breaks_the_scenario_is_named() {
        let d = tempfile::tempdir().unwrap();
        write(d.path(), "s.toml", SCEN);
        let e = write(d.path(), "e.toml", "name = \"sw\"\nscenario = \"s.toml\"\n[sweep]\nparameter = \"scenario.horizon.segments\"\nvalues = [2, 3]\n[[planner]]\nkind = \"dnmpc\"\n");
        let err = Experiment::load(&e).unwrap_err().to_string();
        assert!(err.contains("sweep.values[1]") && err.contains("not divisible"), "{err}");
    }

    #[test]
    fn full_flies_the_full_instances_and_the_reproduce_subset_is_part_of_it() {
        let d = tempfile::tempdir().unwrap();
        write(d.path(), "s.toml", SCEN);
        let e = write(d.path(), "e.toml", "name = \"f\"\nscenario = \"s.toml\"\n[family]\nkind = \"paper_layouts\"\ninstances = 4\nfull_instances = 12\nseed = 3\n[[planner]]\nkind = \"dnmpc\"\n");
        let members = |size| -> Vec<usize> {
            Experiment::load_sized(&e, size).unwrap().runs.iter().map(|r| r.family.as_ref().unwrap().instance).collect()
        };
        let (small, full) = (members(Size::Reproduce), members(Size::Full));
        assert_eq!((small.len(), full.len()), (4, 12));
        assert!(small.iter().all(|k| full.contains(k)), "{small:?} not within {full:?}");
        assert_eq!(Experiment::load_sized(&e, Size::Full).unwrap().size, Size::Full);
        // Without full_instances, --full flies the same set.
        let plain = write(
            d.path(),
            "p.toml",
            "name = \"p\"\nscenario = \"s.toml\"\n[family]\nkind = \"paper_layouts\"\ninstances = 4\n[[planner]]\nkind = \"dnmpc\"\n",
        );
        assert_eq!(Experiment::load_sized(&plain, Size::Full).unwrap().runs.len(), 4);
        // A bad full_instances is named.
        let bad = write(
            d.path(),
            "b.toml",
            "name = \"b\"\nscenario = \"s.toml\"\n[family]\nkind = \"paper_layouts\"\nfull_instances = -1\n[[planner]]\nkind = \"dnmpc\"\n",
        );
        let err = Experiment::load(&bad).unwrap_err().to_string();
        assert!(err.contains("family.full_instances") && err.contains("expected a count"), "{err}");
    }

    #[test]
    fn a_family_expands_into_instances_times_sweep_values_times_seeds_times_planners() {
        let d = tempfile::tempdir().unwrap();
        write(d.path(), "s.toml", SCEN);
        let e = write(d.path(), "e.toml", "name = \"f\"\nscenario = \"s.toml\"\nseeds = [1, 2]\n[family]\nkind = \"random_transitions\"\ninstances = 3\nseed = 7\n[sweep]\nparameter = \"family.uavs\"\nvalues = [2, 4]\n[[planner]]\nkind = \"dnmpc\"\n[[planner]]\nkind = \"apf\"\n");
        let exp = Experiment::load(&e).unwrap();
        assert_eq!(exp.runs.len(), 2 * 3 * 2 * 2);
        let r = &exp.runs[14];
        // value 1 (n = 4), instance 0, seed 2, planner dnmpc.
        assert_eq!((r.scenario.n_uavs(), r.seed, r.label.as_str()), (4, 2, "dnmpc"));
        assert_eq!(
            r.family,
            Some(FamilyTag { kind: "random_transitions".into(), instance: 0, rejected_draws: r.family.as_ref().unwrap().rejected_draws })
        );
        assert_eq!(r.sweep, Some(("uavs".into(), Cell::F64(4.0))));
        assert_eq!(exp.runs[4].family.as_ref().unwrap().instance, 1);
        // Runs of one instance share the scenario across seeds and planners.
        let text = |k: usize| toml::to_string(&exp.runs[k].scenario).unwrap();
        assert_eq!(text(0), text(3));
        assert_ne!(text(0), text(4));
        // Instance k of the experiment is what `gen --family … --instance k` writes.
        let written = crate::experiment::families::generate::generate_family(
            "random_transitions",
            &["uavs=4".into()],
            7,
            2,
            Some(&d.path().join("s.toml")),
        )
        .unwrap();
        let alone = Scenario::from_toml_str(Path::new("gen.toml"), &written).unwrap();
        assert_eq!(toml::to_string(&alone).unwrap(), toml::to_string(&exp.runs[12 + 2 * 4].scenario).unwrap());
        assert_eq!(exp.runs[12 + 2 * 4].family.as_ref().unwrap().instance, 2);
        // The family's seed is part of the scenario hash (the up-to-date check).
        let e2 = write(d.path(), "e2.toml", &std::fs::read_to_string(&e).unwrap().replace("seed = 7", "seed = 8"));
        assert_ne!(Experiment::load(&e2).unwrap().scenario_sha256, exp.scenario_sha256);
        assert_eq!(Experiment::load(&e).unwrap().scenario_sha256, exp.scenario_sha256);
    }

    #[test]
    fn bad_family_input_names_the_file_and_the_field() {
        let d = tempfile::tempdir().unwrap();
        write(d.path(), "s.toml", SCEN);
        let err = |family: &str, sweep: &str| {
            let e = write(
                d.path(),
                "bad.toml",
                &format!("name = \"f\"\nscenario = \"s.toml\"\n{family}\n{sweep}\n[[planner]]\nkind = \"dnmpc\"\n"),
            );
            let msg = Experiment::load(&e).unwrap_err().to_string();
            assert!(msg.contains("bad.toml"), "{msg}");
            msg
        };
        let f = "[family]\nkind = \"antipodal\"";
        assert!(err(&format!("{f}\ninstances = 0"), "").contains("family.instances"));
        assert!(err(f, "").contains("family.instances"));
        assert!(err(&format!("{f}\ninstances = 2\nradius_m = -1"), "").contains("family.radius_m"));
        assert!(err("[family]\nkind = \"tornado\"\ninstances = 2", "").contains("family.kind"));
        let m = err(&format!("{f}\ninstances = 2"), "[sweep]\nparameter = \"family.uavs\"\nvalues = [4, 400]");
        assert!(m.contains("sweep.values[1]") && m.contains("family.uavs"), "{m}");
        let m = err("", "[sweep]\nparameter = \"family.uavs\"\nvalues = [4]");
        assert!(m.contains("sweep.parameter") && m.contains("no [family]"), "{m}");
    }

    #[test]
    fn a_missing_scenario_names_the_field_the_folder_and_the_scenarios_there() {
        let d = tempfile::tempdir().unwrap();
        std::fs::create_dir(d.path().join("scenarios")).unwrap();
        write(&d.path().join("scenarios"), "s.toml", SCEN);
        let e = write(d.path(), "e.toml", "name = \"m\"\nscenario = \"scenarios/nope.toml\"\n[[planner]]\nkind = \"dnmpc\"\n");
        let err = Experiment::load(&e).unwrap_err().to_string();
        for part in [
            "e.toml",
            "field `scenario`",
            "`scenarios/nope.toml`",
            &d.path().display().to_string(),
            "scenario files there: scenarios/s.toml",
        ] {
            assert!(err.contains(part), "`{part}` not in: {err}");
        }
        // A swept scenario file too, naming its value.
        let e = write(d.path(), "e2.toml", "name = \"m\"\nscenario = \"scenarios/s.toml\"\n[sweep]\nparameter = \"scenario\"\nvalues = [\"scenarios/s.toml\", \"s2.toml\"]\n[[planner]]\nkind = \"dnmpc\"\n");
        let err = Experiment::load(&e).unwrap_err().to_string();
        assert!(err.contains("field `sweep.values[1]`") && err.contains("scenarios/s.toml"), "{err}");
    }

    #[test]
    fn a_scenario_passed_as_an_experiment_is_named_as_such() {
        let d = tempfile::tempdir().unwrap();
        let s = write(d.path(), "s.toml", SCEN);
        let err = Experiment::load(&s).unwrap_err().to_string();
        assert!(err.contains("s.toml") && err.contains("this is a scenario file") && err.contains("scenario = "), "{err}");
        // Any other unknown field keeps its own message.
        let e = write(d.path(), "e.toml", "name = \"m\"\nscenario = \"s.toml\"\ncolour = 1\n[[planner]]\nkind = \"dnmpc\"\n");
        let err = Experiment::load(&e).unwrap_err().to_string();
        assert!(err.contains("colour") && !err.contains("scenario file"), "{err}");
    }

    #[test]
    fn comm_and_planner_sweeps() {
        let d = tempfile::tempdir().unwrap();
        write(d.path(), "s.toml", SCEN);
        let e = write(d.path(), "e.toml", "name = \"c\"\nscenario = \"s.toml\"\n[sweep]\nparameter = \"comm.delay_s\"\nvalues = [0.0, 0.015]\n[[planner]]\nkind = \"dnmpc\"\n");
        let exp = Experiment::load(&e).unwrap();
        assert_eq!(exp.runs[1].comm.delay_s, 0.015);
        let e = write(d.path(), "e2.toml", "name = \"c\"\nscenario = \"s.toml\"\n[sweep]\nparameter = \"planner.update\"\nvalues = [\"jacobi\", \"sideways\"]\n[[planner]]\nkind = \"dnmpc\"\n");
        let err = Experiment::load(&e).unwrap_err().to_string();
        assert!(err.contains("planner[0].params.update"), "{err}");
        let e = write(
            d.path(),
            "e3.toml",
            "name = \"c\"\nscenario = \"s.toml\"\n[comm]\nloss_probability = 1.5\n[[planner]]\nkind = \"dnmpc\"\n",
        );
        assert!(Experiment::load(&e).unwrap_err().to_string().contains("comm.loss_probability"));
    }
}
