//! The `swarmbench` command line. Exit codes: 0 ok, 1 run error, 2 bad input.

use crate::error::{Error, Result};
use crate::execute::{execute, ExecuteOptions, Outcome};
use crate::experiment::scenario_gen::{generate, FormationKind, GenSpec};
use crate::experiment::Experiment;
use crate::platform::stdout::{eprintln, println};
use clap::builder::RangedU64ValueParser;
use clap::{Parser, Subcommand};
use planners::nlp::{objective::Workspace, solve_instance, Instance};
use planners::solver::{Native, Settings};
use planners::InputError;
use std::io::IsTerminal;
use std::path::PathBuf;

/// The most obstacles `gen` places (rejection sampling is O(K²)).
pub const GEN_MAX_OBSTACLES: usize = 10_000;

/// A finite number in (0, max], for clap.
fn in_range(s: &str, max: f64) -> std::result::Result<f64, String> {
    let x: f64 = s.trim().parse().map_err(|_| format!("expected a number, got `{s}`"))?;
    if x.is_finite() && x > 0.0 && x <= max {
        Ok(x)
    } else {
        Err(format!("expected a number in (0, {max:e}], got {s}"))
    }
}

fn length_m(s: &str) -> std::result::Result<f64, String> {
    in_range(s, planners::scenario::validate::limits::LENGTH_M)
}

fn time_cap_s(s: &str) -> std::result::Result<f64, String> {
    in_range(s, planners::scenario::validate::limits::TIME_CAP_S)
}

/// The parsed command line; public so that a test can parse the documentation's commands with it.
#[derive(Debug, Parser)]
#[command(name = "swarmbench", version, about = "Benchmark and comparison harness for UAV-swarm trajectory planners")]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run an experiment and write its results into OUT/<experiment name>/, replacing what is
    /// there. EXPERIMENT is a file, or a name as `list` prints it.
    Run {
        experiment: PathBuf,
        /// The results folder [default: $SWARMBENCH_OUT, else `results`, the committed results].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write every K-th step's per-UAV NLP instances (JSON) into OUT/<name>/instances/.
        #[arg(long, value_name = "K", value_parser = RangedU64ValueParser::<usize>::new().range(1..=10_000_000))]
        dump_instances: Option<usize>,
        /// Rerun even if the results folder is up to date.
        #[arg(long)]
        force: bool,
        /// Run only the I-th of N disjoint slices of the runs (0 <= I < N), into OUT/<name>/shard-I-of-N/.
        #[arg(long, value_name = "I/N")]
        shard: Option<crate::results::shard::Shard>,
        /// Refuse experiments with external planners (programs run with your rights); also
        /// when the environment has SWARMBENCH_NO_EXTERNAL=1.
        #[arg(long)]
        no_external: bool,
        /// Runs in flight at once for a `parallel = true` experiment, each pinned to its own
        /// CPU (default: one per CPU; 1 runs them one after another).
        #[arg(long, value_name = "N", value_parser = RangedU64ValueParser::<usize>::new().range(1..=4096))]
        jobs: Option<usize>,
        /// The documented full set: a `[family]` with `full_instances` flies that many instances
        /// instead of `instances` (what `make reproduce` runs is the smaller set).
        #[arg(long)]
        full: bool,
    },
    /// Merge shard folders of one experiment into one results folder.
    Merge {
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Compare two results folders' summary and step tables in every non-timing column
    /// (e.g. a merged sharded run against an unsharded one); exit 1 if any cell differs.
    Compare { a: PathBuf, b: PathBuf },
    /// List the registered planners and the experiments.
    List {
        /// The experiments folder [default: ./experiments, else the source tree's].
        #[arg(long)]
        experiments: Option<PathBuf>,
    },
    /// Regenerate REPORT.md in the results folder from the results folders.
    Report {
        /// The experiments folder [default: ./experiments, else the source tree's].
        #[arg(long)]
        experiments: Option<PathBuf>,
        /// The results folder [default: $SWARMBENCH_OUT, else `results`].
        #[arg(long)]
        results: Option<PathBuf>,
    },
    /// Compare solver backends on dumped NLP instances: `solvers instances|run|compare`.
    Solvers {
        #[command(subcommand)]
        cmd: crate::solvers::command::SolversCommand,
    },
    /// Solve one UAV's NLP from a JSON instance and print the result as JSON.
    Solve {
        #[arg(long)]
        instance: PathBuf,
    },
    /// Write a scenario: N UAVs in a grid or line crossing K seeded random cylinders, or
    /// instance K of a scenario family (--family).
    Gen {
        /// Number of UAVs, 1..=100000 (the documented maximum of a scenario).
        #[arg(long, required_unless_present = "family", value_parser = RangedU64ValueParser::<usize>::new().range(1..=planners::scenario::validate::limits::MAX_UAVS as u64))]
        uavs: Option<usize>,
        /// Write instance --instance of this scenario family instead: paper_layouts,
        /// perturbed, antipodal, random_transitions or forest (parameters with --param).
        #[arg(long, value_name = "KIND", conflicts_with_all = ["uavs", "obstacles", "rows", "radius", "all_to_all", "time_cap", "spacing", "formation"])]
        family: Option<String>,
        /// A family parameter KEY=VALUE (a TOML value; a bare word is a string); repeatable.
        #[arg(long = "param", value_name = "KEY=VALUE", requires = "family")]
        params: Vec<String>,
        /// The family member to write (0-based).
        #[arg(long, default_value_t = 0, requires = "family")]
        instance: usize,
        /// The family's base scenario (default: the paper's, experiments/scenarios/paper_3uav.toml).
        #[arg(long, value_name = "FILE", requires = "family")]
        base: Option<PathBuf>,
        #[arg(long, value_enum, default_value = "grid")]
        formation: FormationKind,
        /// Number of obstacles, 0..=10000.
        #[arg(long, default_value_t = 0, value_parser = RangedU64ValueParser::<usize>::new().range(0..=GEN_MAX_OBSTACLES as u64))]
        obstacles: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Distance between neighbouring UAVs, m.
        #[arg(long, default_value_t = 0.8, value_parser = length_m)]
        spacing: f64,
        /// Rows of a grid (default ⌈√N⌉).
        #[arg(long, value_parser = RangedU64ValueParser::<usize>::new().range(1..=planners::scenario::validate::limits::MAX_UAVS as u64))]
        rows: Option<usize>,
        /// Communication radius, m (`[communication] radius_m`). Required above 100 UAVs
        /// unless `--all-to-all` is given: all-to-all communication costs O(n²) per step.
        #[arg(long, value_parser = length_m, conflicts_with = "all_to_all")]
        radius: Option<f64>,
        /// Every UAV hears every other (the paper's set-up), even for a large swarm.
        #[arg(long)]
        all_to_all: bool,
        /// Simulated-time cap, s (default twice the flight at v_max plus 20 s).
        #[arg(long, value_parser = time_cap_s)]
        time_cap: Option<f64>,
        /// Output file (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// The experiments folder a command reads: `given` (bad input if it is not a folder), else
/// the one [`crate::experiment::locate::experiments_dir`] finds, if any.
fn experiments_dir(given: Option<PathBuf>) -> Result<Option<PathBuf>> {
    match given {
        Some(dir) if dir.is_dir() => Ok(Some(dir)),
        Some(dir) => Err(Error::Input(InputError::Io {
            file: dir,
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "not a folder (the folder of experiment files)"),
        })),
        None => Ok(crate::experiment::locate::experiments_dir()),
    }
}

/// Parses the arguments, runs the command, prints errors; returns the exit code.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    // Output to a closed pipe ends these normally: the reader has what it wanted.
    let pipe_is_normal = matches!(cli.command, Command::List { .. } | Command::Gen { .. });
    let code = match dispatch(cli.command) {
        Ok(()) => 0,
        Err(e) if pipe_is_normal && e.is_broken_pipe() => 0,
        Err(e) => {
            eprintln(&format!("swarmbench: {e}"));
            e.exit_code()
        }
    };
    if crate::platform::fault::armed() {
        eprintln(&format!("swarmbench: fault injection: {} file operations", crate::platform::fault::count()));
    }
    code
}

fn dispatch(cmd: Command) -> Result<()> {
    match cmd {
        Command::Merge { dirs, out } => {
            crate::results::paths::check_out_dir("--out", &out)?;
            let n = crate::results::merge::merge(&dirs, &out)?;
            println(&format!("merged {n} runs into {}", out.display()))
        }
        Command::Compare { a, b } => {
            let tables = crate::results::compare_rows::compare_folders(&a, &b)?;
            println(&crate::results::compare_rows::verdict(&a, &b, &tables)?)
        }
        Command::Run { experiment, out, dump_instances, force, shard, no_external, jobs, full } => {
            let size = if full { crate::experiment::Size::Full } else { crate::experiment::Size::Reproduce };
            let exp = Experiment::load_sized(&crate::experiment::locate::experiment_file(&experiment, None)?, size)?;
            let out = crate::experiment::locate::results_dir(out);
            let replaced = out.join(&exp.name).join("manifest.json").exists();
            crate::experiment::refuse_external(&exp, no_external || sim::external::disabled_by_env())?;
            let opts = ExecuteOptions { out, dump_instances, progress: std::io::stderr().is_terminal(), force, shard, jobs };
            let summaries = match execute(&exp, &opts)? {
                Outcome::Ran(s) => s,
                Outcome::UpToDate => {
                    return println(&format!("{}: up to date in {} (use --force to rerun)", exp.name, opts.out.join(&exp.name).display()));
                }
            };
            let mut text = String::new();
            for s in &summaries {
                text += &format!(
                    "{}: outcome={} t_final={:.2}s avg_trajectory_cost={:.4} median_step={:.1}µs min_obstacle={:.3} min_inter_uav={:.3}\n",
                    s.planner,
                    s.outcome.as_str(),
                    s.t_final_s,
                    s.avg_trajectory_cost,
                    s.median_step_time_s * 1e6,
                    s.min_obstacle_distance,
                    s.min_inter_uav_distance
                );
            }
            text += &crate::experiment::locate::wrote_results(&opts.out.join(&exp.name), replaced);
            println(&text)?;
            let runs = crate::execute::selected_runs(&exp, opts.shard.as_ref());
            // A run stopped by the experiment's compute safety net is a result of the benchmark's
            // design (not completed in every table), not an error of the run.
            let stopped: Vec<_> = runs.iter().zip(&summaries).filter(|(_, s)| !s.failure.is_empty()).collect();
            let not_completed = |s: &sim::metrics::Summary| sim::compute_limit::is_not_completed(&s.failure);
            for (k, s) in &stopped {
                let what = if not_completed(s) { "was not completed" } else { "failed" };
                eprintln!("run {k} ({}) {what} after {} steps: {}", s.planner, s.steps, s.failure);
            }
            let failed: Vec<_> = stopped.iter().filter(|(_, s)| !not_completed(s)).collect();
            if !failed.is_empty() {
                return Err(Error::Run(format!(
                    "{} of {} runs failed (recorded in the results with their rows so far)",
                    failed.len(),
                    summaries.len()
                )));
            }
            Ok(())
        }
        Command::List { experiments } => {
            let mut text = String::from("planners:\n");
            for p in sim::registry::PLANNERS {
                text += &format!("  {:<14} {}\n", p.name, p.summary);
            }
            let Some(experiments) = experiments_dir(experiments)? else {
                text += "experiments: no experiments/ folder here or in the source tree (--experiments DIR names one)\n";
                return crate::platform::stdout::print(&text);
            };
            text += &format!("experiments in {}:\n", experiments.display());
            for f in crate::experiment::locate::toml_files(&experiments) {
                match Experiment::load(&f) {
                    Ok(e) => text += &format!("  {:<24} {}\n", e.name, e.description),
                    Err(err) => text += &format!("  {:<24} (invalid: {err})\n", f.display()),
                }
            }
            crate::platform::stdout::print(&text)
        }
        Command::Solvers { cmd } => crate::solvers::command::dispatch(cmd),
        Command::Report { experiments, results } => {
            let experiments = experiments_dir(experiments)?.ok_or_else(|| {
                Error::Input(InputError::Io {
                    file: "experiments".into(),
                    source: std::io::Error::new(
                        std::io::ErrorKind::NotFound,
                        "no experiments/ folder here or in the source tree (--experiments DIR names one)",
                    ),
                })
            })?;
            let results = crate::experiment::locate::results_dir(results);
            if !results.is_dir() {
                return Err(Error::Input(InputError::Io {
                    file: results,
                    source: std::io::Error::new(std::io::ErrorKind::NotFound, "not a folder (the results folder `run --out` writes)"),
                }));
            }
            let written = crate::render::report::write_report(&experiments, &results)?;
            for (name, why) in &written.kept {
                eprintln(&format!("swarmbench report: kept the section `{name}` of the previous REPORT.md: {why}"));
            }
            println(&format!("wrote {}", results.join("REPORT.md").display()))
        }
        Command::Gen {
            uavs,
            family,
            params,
            instance,
            base,
            formation,
            obstacles,
            seed,
            spacing,
            rows,
            radius,
            all_to_all,
            time_cap,
            out,
        } => {
            if let Some(path) = &out {
                crate::results::paths::check_out_file("--out", path)?;
            }
            let uavs = uavs.unwrap_or(0);
            let text = match &family {
                Some(kind) => crate::experiment::families::generate::generate_family(kind, &params, seed, instance, base.as_deref())?,
                None => generate(&GenSpec {
                    uavs,
                    formation,
                    obstacles,
                    seed,
                    spacing_m: spacing,
                    rows,
                    radius_m: radius,
                    all_to_all,
                    time_cap_s: time_cap,
                })?,
            };
            if all_to_all && uavs > crate::experiment::scenario_gen::ALL_TO_ALL_MAX_UAVS {
                eprintln(&format!(
                    "swarmbench gen: warning: {uavs} UAVs all-to-all: every step costs O(n²) = {:.1e} pair terms",
                    (uavs as f64).powi(2)
                ));
            }
            match out {
                Some(path) => crate::results::output::write_atomic(&path, text.as_bytes()),
                None => crate::platform::stdout::print(&text),
            }
        }
        Command::Solve { instance } => {
            let out = solve_report(&Instance::load(&instance)?, Settings::default());
            println(&serde_json::to_string_pretty(&out).map_err(|e| Error::Run(e.to_string()))?)
        }
    }
}

/// What `swarmbench solve` prints: one native solve of `inst` with `settings`, as JSON.
fn solve_report(inst: &Instance, settings: Settings) -> serde_json::Value {
    let mut ws = Workspace::for_instance(inst);
    let mut backend = Native::new(inst.params.dim(), settings);
    let t0 = std::time::Instant::now();
    let sol = solve_instance(inst, &mut ws, &mut backend);
    let solve_time_s = t0.elapsed().as_secs_f64();
    let m = inst.params.horizon.segments;
    serde_json::json!({
        "sigma": &sol.x[..3 * m],
        "omega": sol.x[3 * m],
        "objective": sol.objective,
        "cost": sol.cost,
        "parts": { "target": sol.parts.target, "formation": sol.parts.formation, "control": sol.parts.control },
        "status": sol.report.outcome.as_str(),
        "iterations": sol.report.iterations,
        "evaluations": sol.report.evaluations,
        "solve_time_s": solve_time_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve_prints_the_status_as_the_tables_spell_it() {
        let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../planners/tests/data/paper_3uav_instances/step00000_uav0.json");
        let inst = Instance::load(&file).unwrap();
        let capped = solve_report(&inst, Settings { max_iterations: 1, ..Settings::default() });
        assert_eq!(capped["status"], "max_iterations", "{capped}");
        assert_eq!(capped["iterations"], 1);
        let full = solve_report(&inst, Settings::default());
        assert_eq!(full["status"], "converged", "{full}");
    }
}
