//! Running a whole experiment: every planner entry in closed loop, then the results folder.

use crate::error::{Error, Result};
use crate::experiment::Experiment;
use crate::manifest::{self, Manifest, RunInfo};
use crate::metrics::Summary;
use crate::output::write_results;
use crate::runner::{run, RunOptions};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use planners::registry;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Options of `swarmbench run`.
#[derive(Debug, Clone, Default)]
pub struct ExecuteOptions {
    /// Results go to `out/<experiment name>/`.
    pub out: PathBuf,
    /// Dump every K-th step's NLP instances.
    pub dump_instances: Option<usize>,
    /// Show a progress bar on a terminal once the run has taken a second.
    pub progress: bool,
}

/// A progress bar that stays hidden for the first second.
struct Progress {
    bar: ProgressBar,
    start: Instant,
    shown: bool,
    enabled: bool,
}

impl Progress {
    fn new(len: u64, enabled: bool) -> Self {
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
        bar.set_style(ProgressStyle::with_template("{msg:>12} [{bar:40}] {percent:>3}% simulated, {elapsed} elapsed").unwrap().progress_chars("=> "));
        Self { bar, start: Instant::now(), shown: false, enabled }
    }

    fn set(&mut self, pos: u64) {
        if self.enabled && !self.shown && self.start.elapsed() > Duration::from_secs(1) {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        self.bar.set_position(pos);
    }
}

/// Runs every planner of `exp` and writes `out/<name>/`. Returns the summaries.
pub fn execute(exp: &Experiment, opts: &ExecuteOptions) -> Result<Vec<Summary>> {
    let started = Instant::now();
    let dir = opts.out.join(&exp.name);
    let cap_ms = (exp.scenario.termination.time_cap_s * 1000.0) as u64;
    let mut progress = Progress::new(cap_ms * exp.planners.len() as u64, opts.progress);
    let mut runs = Vec::new();
    let mut infos = Vec::new();
    for (k, spec) in exp.planners.iter().enumerate() {
        let entry = registry::find(&spec.kind).ok_or_else(|| Error::Run(format!("unknown planner {}", spec.kind)))?;
        let mut planner = (entry.build)(&exp.scenario, &spec.params)
            .map_err(|e| Error::Run(format!("{}: planner[{k}].params.{}: {}", exp.file.display(), e.field, e.reason)))?;
        let run_opts = RunOptions {
            seed: exp.seed,
            dump_instances: opts.dump_instances.map(|kk| (kk.max(1), dir.join("instances").join(spec.label()))),
        };
        progress.bar.set_message(spec.label().to_string());
        let t0 = Instant::now();
        let base = k as u64 * cap_ms;
        let record = run(&exp.scenario, planner.as_mut(), spec.label(), &run_opts, &mut |t| progress.set(base + (t * 1000.0) as u64))?;
        infos.push(RunInfo { planner: spec.label().into(), kind: spec.kind.clone(), steps: record.steps, wall_time_s: t0.elapsed().as_secs_f64() });
        runs.push(record);
    }
    progress.bar.finish_and_clear();
    let (git_revision, git_dirty) = manifest::git_revision();
    let manifest = Manifest {
        experiment: exp.name.clone(),
        experiment_file: display(&exp.file),
        experiment_sha256: exp.experiment_sha256.clone(),
        scenario_file: display(&exp.scenario_file),
        scenario_sha256: exp.scenario_sha256.clone(),
        command: std::env::args().collect(),
        swarmbench_version: env!("CARGO_PKG_VERSION").into(),
        git_revision,
        git_dirty,
        crates: manifest::crate_versions(),
        build_profile: manifest::build_profile(),
        machine: manifest::machine(),
        date_utc: manifest::now_utc(),
        wall_time_s: started.elapsed().as_secs_f64(),
        runs: infos,
    };
    let summaries = write_results(&dir, &exp.name, &exp.description, &exp.scenario, &runs, &manifest)?;
    crate::figures::write_run_figures(&dir, &exp.scenario, &runs)?;
    Ok(summaries)
}

fn display(p: &Path) -> String {
    p.display().to_string()
}
