//! Running a whole experiment: every run (planner × sweep value × seed) in closed loop, in
//! parallel across cores unless the experiment asks otherwise, then the results folder.
//!
//! An experiment in timing mode (`[timing]`, [`crate::experiment::timing_mode`]) flies each
//! run `repeats` times, one flight at a time on one pinned CPU, in a seeded interleaved order;
//! it keeps repeat 0's records and step rows and the medians of every repeat's clocks, and
//! writes each repeat's readings to `timing_repeats.csv`.
//!
//! An experiment whose results folder already holds a manifest with the same fingerprint
//! (experiment and scenario file hashes, swarmbench version, git revision) is skipped unless
//! `force` is set, so an interrupted `make reproduce` resumes where it stopped.

use crate::error::{Error, Result};
use crate::experiment::runs::RunSpec;
use crate::experiment::Experiment;
use crate::results::entry::{RunEntry, RunIdentity};
use crate::results::manifest::{self, Manifest, RunInfo};
use crate::results::output::write_results;
use crate::results::shard::Shard;
use crate::results::step_table::RunSteps;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use sim::metrics::{RunTally, Summary};
use sim::records::StepRecord;
use sim::registry;
use sim::runner::{run, Keep, Observer, RunOptions};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Options of `swarmbench run`.
#[derive(Debug, Clone, Default)]
pub struct ExecuteOptions {
    /// Results go to `out/<experiment name>/`.
    pub out: PathBuf,
    /// Dump every K-th step's NLP instances.
    pub dump_instances: Option<usize>,
    /// Show a progress bar on a terminal once the experiment has taken a second.
    pub progress: bool,
    /// Rerun even if up-to-date results exist.
    pub force: bool,
    /// Run only this disjoint slice of the experiment's runs, into `shard-I-of-N/`.
    pub shard: Option<Shard>,
    /// Runs in flight at once for a `parallel = true` experiment (`None`: one per CPU; 1:
    /// serial). Each is pinned to its own CPU ([`crate::platform::cpu_pinning`]).
    pub jobs: Option<usize>,
}

/// What `execute` did.
#[derive(Debug, Clone)]
pub enum Outcome {
    Ran(Vec<Summary>),
    /// Results with the same fingerprint were already there.
    UpToDate,
}

/// A progress bar over runs that stays hidden for the first second.
struct Progress {
    bar: ProgressBar,
    start: Instant,
    enabled: bool,
}

impl Progress {
    fn new(len: u64, enabled: bool) -> Self {
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} runs, {elapsed} elapsed, {msg}")
                .expect("template")
                .progress_chars("=> "),
        );
        Self { bar, start: Instant::now(), enabled }
    }

    fn tick(&self, msg: &str) {
        if self.enabled && self.bar.is_hidden() && self.start.elapsed() > Duration::from_secs(1) {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        self.bar.set_message(msg.to_string());
    }
}

/// The fingerprint that decides whether existing results are up to date: the experiment and
/// scenario files, the external planners' programs and `fingerprint` files, the version, the
/// git revision and, in a dirty checkout, the uncommitted diff.
pub fn fingerprint(exp: &Experiment) -> String {
    let (rev, dirty) = manifest::git_revision();
    let mut text = format!("{}|{}|{}|{}|{}", exp.experiment_sha256, exp.scenario_sha256, env!("CARGO_PKG_VERSION"), rev, dirty);
    if let Some(programs) = &exp.programs_sha256 {
        text += &format!("|programs {programs}");
    }
    if dirty && let Some(diff) = manifest::git_diff_sha256() {
        text += &format!("|diff {diff}");
    }
    crate::experiment::sha256_hex(text.as_bytes())
}

/// Writes every K-th step's per-UAV NLP instances as JSON into a folder.
struct InstanceDump {
    every: usize,
    dir: PathBuf,
}

impl Observer for InstanceDump {
    fn planned(&mut self, step: usize, planner: &dyn planners::Planner) -> sim::Result<()> {
        if !step.is_multiple_of(self.every) {
            return Ok(());
        }
        crate::results::open_staging::create_dir_all(&self.dir).map_err(sim::Error::io(format!("creating {}", self.dir.display())))?;
        for (i, inst) in planner.last_instances().iter().enumerate() {
            let path = self.dir.join(format!("step{step:05}_uav{i}.json"));
            let text = serde_json::to_string_pretty(inst).map_err(|e| sim::Error::Run(e.to_string()))?;
            crate::results::output::write_atomic(&path, text.as_bytes()).map_err(|e| sim::Error::Run(e.to_string()))?;
        }
        Ok(())
    }
}

/// What a run's observer does with each step: the summary's tally and the run's share of
/// steps.parquet take its records as they are made, so that they need not stay in memory; and,
/// if asked, the planner's NLP instances are dumped.
struct RunStream<'s> {
    tally: RunTally<'s>,
    steps: RunSteps,
    dump: Option<InstanceDump>,
}

impl Observer for RunStream<'_> {
    fn planned(&mut self, step: usize, planner: &dyn planners::Planner) -> sim::Result<()> {
        match &mut self.dump {
            Some(d) => d.planned(step, planner),
            None => Ok(()),
        }
    }

    fn recorded(&mut self, step: &[StepRecord]) -> sim::Result<()> {
        self.tally.push_step(step).map_err(sim::Error::io("spilling a run's compute times"))?;
        self.steps.push_step(step).map_err(|e| sim::Error::Run(e.to_string()))
    }
}

/// What one run leaves: its entry (the records it kept), its summary and its steps' part files.
struct RunResult {
    entry: RunEntry,
    summary: Summary,
    step_parts: Vec<PathBuf>,
    wall_s: f64,
}

/// Which records a run keeps in memory: every UAV's when its figures draw them all or its
/// trajectories are exported, otherwise only those of the UAVs its figures draw
/// ([`crate::render::figures::budget::shown_uavs`]).
fn keep(n_uavs: usize, export_trajectories: bool) -> Keep {
    if export_trajectories || n_uavs <= crate::render::figures::budget::MAX_UAV_SERIES {
        Keep::All
    } else {
        Keep::Uavs(crate::render::figures::budget::shown_uavs(n_uavs))
    }
}

/// One run from its spec, its steps written into the staging folder `stage`.
fn run_one(
    k: usize,
    spec: &RunSpec,
    ctx: &planners::BuildContext,
    stage: &Path,
    dump: Option<(usize, PathBuf)>,
    exp: &Experiment,
) -> Result<RunResult> {
    // The run's own folder for logs (an external planner's stderr), created by whoever writes one.
    let ctx = planners::BuildContext { run_dir: ctx.run_dir.as_ref().map(|d| d.join(format!("{}_{k}", spec.label))), ..ctx.clone() };
    let mut planner =
        registry::build(&spec.kind, &spec.scenario, &spec.params, &ctx).map_err(|e| Error::Run(format!("{}: {}", spec.label, e)))?.planner;
    planner.keep_instances(dump.is_some());
    let n = spec.scenario.n_uavs();
    let opts = RunOptions {
        seed: spec.seed,
        comm: spec.comm,
        record_predictions: exp.record_predictions,
        max_planner_cpu_s: exp.max_planner_cpu_s,
        keep: keep(n, exp.export_trajectories),
    };
    let identity = crate::results::rows::step_identity(&spec.label, k, spec.sweep.clone(), spec.seed, spec.family.as_ref());
    let mut stream = RunStream {
        tally: RunTally::new(&spec.scenario, n, spec.scenario.horizon.control_period_s),
        steps: RunSteps::new(stage, k, identity),
        dump: dump.map(|(every, dir)| InstanceDump { every, dir }),
    };
    let t0 = Instant::now();
    let record = run(&spec.scenario, planner.as_mut(), &spec.label, &opts, &mut stream)?;
    let identity = RunIdentity { run: k, sweep: spec.sweep.clone(), peak_rss_bytes: crate::platform::rss::peak_rss_bytes(), timing: None };
    let summary = stream.tally.finish(&record).map_err(Error::io("reading a run's spilled compute times"))?;
    let step_parts = stream.steps.finish()?;
    Ok(RunResult { entry: RunEntry { identity, record }, summary, step_parts, wall_s: t0.elapsed().as_secs_f64() })
}

/// The indices of the runs of `exp` that a run with `shard` flies, in order (the order of
/// [`Outcome::Ran`]'s summaries).
pub fn selected_runs(exp: &Experiment, shard: Option<&Shard>) -> Vec<usize> {
    (0..exp.runs.len()).filter(|k| shard.is_none_or(|s| s.contains(*k))).collect()
}

/// Runs every run of `exp` and writes `out/<name>/`.
pub fn execute(exp: &Experiment, opts: &ExecuteOptions) -> Result<Outcome> {
    let started = Instant::now();
    let load_average_at_start = manifest::load_average();
    let dir = match &opts.shard {
        Some(s) => opts.out.join(&exp.name).join(s.folder()),
        None => opts.out.join(&exp.name),
    };
    let selected: Vec<(usize, &RunSpec)> = selected_runs(exp, opts.shard.as_ref()).into_iter().map(|k| (k, &exp.runs[k])).collect();
    let fp = fingerprint(exp);
    // Names, --out, lock and writability are checked before any run starts; results go into
    // a staging folder that replaces `dir` as one unit (crate::results::staging).
    crate::results::paths::check_labels(exp)?;
    crate::results::paths::check_out_dir("--out", &opts.out)?;
    let specs: Vec<&RunSpec> = selected.iter().map(|(_, r)| *r).collect();
    if let Some(ram) = crate::experiment::memory_estimate::total_ram() {
        let kept = |r: &RunSpec| match keep(r.scenario.n_uavs(), exp.export_trajectories) {
            Keep::All => r.scenario.n_uavs(),
            Keep::Uavs(u) => u.len(),
        };
        crate::experiment::memory_estimate::check(&specs, &kept, exp.record_predictions, ram)
            .map_err(|e| Error::Input(planners::InputError::field(&exp.file, planners::FieldError::new("experiment", e))))?;
    }
    let read_only_check = !opts.force && opts.dump_instances.is_none();
    let stage = match crate::results::staging::Staging::begin(&dir, opts.shard) {
        Ok(s) => s,
        // Up-to-date results need no write: a read-only results folder (a shared, published
        // copy) is fine as long as nothing must be rerun.
        Err(Error::Io { source, .. })
            if read_only_check
                && matches!(source.kind(), std::io::ErrorKind::PermissionDenied | std::io::ErrorKind::ReadOnlyFilesystem)
                && crate::results::staging::up_to_date(&dir, &fp) =>
        {
            return Ok(Outcome::UpToDate);
        }
        Err(e) => return Err(e),
    };
    if !opts.force && opts.dump_instances.is_none() && stage.up_to_date(&fp) {
        return Ok(Outcome::UpToDate);
    }
    let progress = Progress::new(selected.len() as u64, opts.progress);
    progress.bar.set_prefix(exp.name.clone());
    let dump = |k: usize, spec: &RunSpec| {
        opts.dump_instances.map(|kk| (kk.max(1), stage.path().join("instances").join(format!("{}_{k}", spec.label))))
    };
    let done = Mutex::new(());
    let build_context = planners::BuildContext { run_dir: Some(stage.path().join("logs")), ..Experiment::build_context(&exp.file) };
    let body = |(k, spec): (usize, &RunSpec), stage_dir: &Path| -> Result<RunResult> {
        let r = run_one(k, spec, &build_context, stage_dir, dump(k, spec), exp);
        let _g = done.lock();
        progress.bar.inc(1);
        progress.tick(&spec.label);
        r
    };
    // Parallel runs go one per CPU, each pinned to its own (crate::platform::cpu_pinning): the timing
    // columns of two runs never come from one time-sliced core.
    // The timing mode flies on its own single pinned worker instead.
    let pool = if exp.timing.is_none() && exp.parallel && selected.len() > 1 {
        crate::platform::cpu_pinning::pinned_pool(opts.jobs).map_err(Error::io("starting the pinned run workers".to_string()))?
    } else {
        None
    };
    let mut repeat_rows = Vec::new();
    let (results, isolation): (Vec<Result<RunResult>>, _) = match (exp.timing, pool) {
        (Some(mode), _) => {
            progress.bar.set_length((selected.len() * mode.repeats) as u64);
            let (pool, isolation) =
                crate::platform::cpu_pinning::single_pinned_pool().map_err(Error::io("starting the pinned timing worker".to_string()))?;
            let scratch = stage.path().join(".repeats");
            let flown = pool.install(|| fly_repeated(mode, &selected, &body, stage.path(), &scratch));
            // The repeats' step part files were only written to be measured alike.
            let _ = std::fs::remove_dir_all(&scratch);
            let (results, rows) = flown?;
            repeat_rows = rows;
            (results, isolation)
        }
        (None, Some((pool, isolation))) => {
            (pool.install(|| selected.par_iter().map(|(k, s)| body((*k, *s), stage.path())).collect()), isolation)
        }
        (None, None) => {
            (selected.iter().map(|(k, s)| body((*k, *s), stage.path())).collect(), crate::platform::cpu_pinning::Isolation::serial())
        }
    };
    progress.bar.finish_and_clear();
    let mut runs = Vec::with_capacity(results.len());
    let mut identities = Vec::with_capacity(results.len());
    let mut infos = Vec::with_capacity(results.len());
    let mut summaries = Vec::with_capacity(results.len());
    let mut step_parts = Vec::with_capacity(results.len());
    for ((_, spec), r) in selected.iter().zip(results) {
        let RunResult { entry: RunEntry { identity, record }, summary, step_parts: parts, wall_s: wall } = r?;
        summaries.push(summary);
        step_parts.push(parts);
        infos.push(RunInfo {
            planner: spec.label.clone(),
            kind: spec.kind.clone(),
            seed: spec.seed,
            steps: record.steps,
            wall_time_s: wall,
            params: spec.resolved_params.clone(),
            safety: spec.scenario.safety,
            failure: record.failure.clone(),
        });
        identities.push(identity);
        runs.push(record);
    }
    let wall_time_s = started.elapsed().as_secs_f64();
    let scenarios: Vec<_> = selected.iter().map(|(_, r)| r.scenario.clone()).collect();
    let families: Vec<_> = selected.iter().map(|(_, r)| r.family.clone()).collect();
    write_results(stage.path(), &exp.name, &exp.description, &scenarios, &identities, &summaries, &step_parts, &families)?;
    if exp.timing.is_some() {
        crate::results::output::write_file(&stage.path().join(TIMING_REPEATS_CSV), &timing_repeats_csv(&repeat_rows)?)?;
    }
    crate::render::experiment_figures::write(stage.path(), exp, &scenarios, &identities, &runs, &summaries)?;
    if exp.family.is_some() {
        let rows = crate::results::output::summary_rows(&identities, &summaries, &families);
        let sweep = exp.sweep.as_ref().map(|s| s.column());
        crate::render::family_figures::write(stage.path(), &exp.name, &rows, sweep, &crate::results::stats::Settings::default())?;
    }
    if exp.export_trajectories {
        crate::render::trajectory_export::write(&stage.path().join("export"), &scenarios, &identities, &runs)?;
    }
    let output_wall_time_s = started.elapsed().as_secs_f64() - wall_time_s;
    let (git_revision, git_dirty) = manifest::git_revision();
    let manifest = Manifest {
        experiment: exp.name.clone(),
        fingerprint: fp,
        experiment_file: display(&exp.file),
        experiment_sha256: exp.experiment_sha256.clone(),
        scenario_file: display(&exp.scenario_file),
        scenario_sha256: exp.scenario_sha256.clone(),
        sweep_parameter: exp.sweep.as_ref().map(|s| s.parameter.clone()),
        size: exp.size,
        command: std::env::args().collect(),
        swarmbench_version: env!("CARGO_PKG_VERSION").into(),
        git_revision,
        git_dirty,
        git_diff_sha256: if git_dirty { manifest::git_diff_sha256() } else { None },
        crates: manifest::crate_versions(),
        build_profile: manifest::build_profile(),
        machine: manifest::machine(),
        date_utc: manifest::now_utc(),
        wall_time_s,
        output_wall_time_s,
        parallel_runs: exp.parallel,
        isolation,
        load_average_at_start,
        statistics: crate::results::stats::Settings::default(),
        outcome_rules: manifest::OutcomeRules::default(),
        runs: infos,
    };
    stage.commit(&manifest)?;
    Ok(Outcome::Ran(summaries))
}

/// The file of an experiment in timing mode with one row per flight.
pub const TIMING_REPEATS_CSV: &str = "timing_repeats.csv";

/// Flies run k of the experiment into a staging folder.
type FlyOne<'a> = dyn Fn((usize, &RunSpec), &Path) -> Result<RunResult> + Sync + 'a;

/// Flies every selected run `mode.repeats` times in the mode's interleaved order, on the
/// calling thread (the pinned timing worker). Repeat 0 of each run flies into the staging
/// folder `stage`; the others into `scratch`. Returns each run's result, its summary merged over its
/// repeats and its identity carrying their intervals, and one row per flight.
fn fly_repeated(
    mode: crate::experiment::timing_mode::TimingMode,
    selected: &[(usize, &RunSpec)],
    body: &FlyOne<'_>,
    stage: &Path,
    scratch: &Path,
) -> Result<(Vec<Result<RunResult>>, Vec<crate::results::repeats::RepeatRow>)> {
    use crate::results::repeats::{differing_flight, merged, RepeatRow};
    let n = selected.len();
    let mut first: Vec<Option<RunResult>> = (0..n).map(|_| None).collect();
    let mut summaries: Vec<Vec<Option<Summary>>> = vec![vec![None; mode.repeats]; n];
    let mut rows = Vec::with_capacity(n * mode.repeats);
    for (position, (i, r)) in mode.order(n).into_iter().enumerate() {
        let (k, spec) = selected[i];
        let load_1min = manifest::load_average().map_or(f64::NAN, |l| l[0]);
        let dir = if r == 0 { stage.to_path_buf() } else { scratch.join(format!("repeat{r}")) };
        let result = body((k, spec), &dir)?;
        rows.push(RepeatRow { run: k, planner: spec.label.clone(), repeat: r, position, load_1min, summary: result.summary.clone() });
        summaries[i][r] = Some(result.summary.clone());
        if r == 0 {
            first[i] = Some(result);
        }
    }
    let mut results = Vec::with_capacity(n);
    for (i, (k, spec)) in selected.iter().enumerate() {
        let all: Vec<Summary> = summaries[i].iter().map(|s| s.clone().expect("every flight flown")).collect();
        if let Some(why) = all.iter().enumerate().skip(1).find_map(|(r, s)| differing_flight(&spec.label, &all[0], s, r)) {
            return Err(Error::Run(format!("run {k}: {why}")));
        }
        let mut result = first[i].take().expect("repeat 0 flown");
        let (summary, timing) = merged(&all, *k as u64);
        result.summary = summary;
        result.entry.identity.timing = Some(timing);
        results.push(Ok(result));
    }
    rows.sort_by_key(|r| (r.run, r.repeat));
    Ok((results, rows))
}

/// `timing_repeats.csv`: per flight its run, planner, repeat, place in the order, the load
/// before it, and its clocks and work per replan.
fn timing_repeats_csv(rows: &[crate::results::repeats::RepeatRow]) -> Result<Vec<u8>> {
    use crate::columns::summary as S;
    use sim::cell::Cell;
    let table: Vec<sim::cell::Row> = rows
        .iter()
        .map(|r| {
            let s = &r.summary;
            vec![
                (S::RUN.name.into(), Cell::I64(r.run as i64)),
                (S::PLANNER.name.into(), Cell::Str(r.planner.clone())),
                ("repeat".into(), Cell::I64(r.repeat as i64)),
                ("position".into(), Cell::I64(r.position as i64)),
                ("load_1min".into(), Cell::F64(r.load_1min)),
                (S::COMPUTE_PER_REPLAN_MEAN_S.name.into(), Cell::F64(s.compute_per_replan_mean_s)),
                (S::COMPUTE_PER_REPLAN_CPU_MEAN_S.name.into(), Cell::F64(s.compute_per_replan_cpu_mean_s)),
                (S::COMPUTE_PER_REPLAN_CPU_MEDIAN_S.name.into(), Cell::F64(s.compute_per_replan_cpu_median_s)),
                (S::ITERATIONS_PER_REPLAN.name.into(), Cell::F64(s.iterations_per_replan)),
                (S::EVALUATIONS_PER_REPLAN.name.into(), Cell::F64(s.evaluations_per_replan)),
                (S::AVG_STEP_WALL_TIME_S.name.into(), Cell::F64(s.avg_step_wall_time_s)),
            ]
        })
        .collect();
    Ok(crate::results::tables::csv_bytes(&mut crate::results::tables::frame(&table)?)?)
}

fn display(p: &Path) -> String {
    p.display().to_string()
}
