//! The `swarmbench solvers` subcommands.

use super::config::Config;
use super::instance_set::{self, InstanceSet};
use super::record::{self, SolveRecord};
use crate::error::{Error, Result};
use crate::platform::stdout::{eprintln, println};
use clap::builder::RangedU64ValueParser;
use clap::Subcommand;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Subcommand)]
pub enum SolversCommand {
    /// Collect instances dumped by `run --dump-instances K` into a tagged instance set.
    Instances {
        /// Folder the runs wrote into (`run --out DUMPS`): DUMPS/<experiment>/instances/<run>/*.json.
        #[arg(long)]
        dumps: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Keep at most N instances per (category, M), evenly spread over the flight.
        #[arg(long, value_name = "N", value_parser = RangedU64ValueParser::<usize>::new().range(1..=1_000_000))]
        max_per_group: Option<usize>,
    },
    /// Solve every instance of a set with every backend of a configuration file.
    Run {
        #[arg(long)]
        instances: PathBuf,
        #[arg(long, default_value = "experiments/solvers/backends.toml")]
        config: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Only the first N instances of every (category, M) group (a quick run).
        #[arg(long, value_name = "N", value_parser = RangedU64ValueParser::<usize>::new().range(1..=1_000_000))]
        limit: Option<usize>,
        /// Override the file's `repeats`.
        #[arg(long, value_parser = RangedU64ValueParser::<usize>::new().range(1..=1000))]
        repeats: Option<usize>,
    },
    /// Merge runs CSV files (ours and peers') on one set into one comparison.
    Compare {
        #[arg(long)]
        instances: PathBuf,
        #[arg(long, default_value = "experiments/solvers/backends.toml")]
        config: PathBuf,
        /// runs.csv files; a peer's FILE.json next to FILE.csv (versions, objective check) goes into the manifest and summary.
        #[arg(long = "runs", required = true, num_args = 1..)]
        runs: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
}

/// The sidecar `FILE.json` of a runs CSV, if there is one.
fn sidecar(csv: &Path) -> Result<Option<serde_json::Value>> {
    let meta = csv.with_extension("json");
    if !meta.exists() {
        return Ok(None);
    }
    let text = planners::error::read_file(&meta)?;
    Ok(Some(planners::error::from_json(&meta, &text)?))
}

fn backends_json(config: &Config) -> serde_json::Value {
    config
        .variants
        .iter()
        .map(|v| serde_json::json!({ "label": v.label, "kind": v.kind, "settings": v.resolved_settings() }))
        .collect::<Vec<_>>()
        .into()
}

/// Writes the comparison folder `out` from `rows`, with its manifest.
fn write_comparison(
    out: &Path,
    set: &InstanceSet,
    config: &Config,
    rows: Vec<SolveRecord>,
    peers: Vec<serde_json::Value>,
    started: Instant,
) -> Result<()> {
    let stage = crate::results::staging::Staging::begin(out, None)?;
    let lines = super::compare::write(stage.path(), set, rows, config, &peers)?;
    let set_manifest = crate::results::manifest::sha256_file(&set.dir.join("manifest.json")).map(|(_, h)| h).unwrap_or_default();
    let manifest = serde_json::json!({
        "kind": "solver comparison",
        "config_file": config.file.display().to_string(),
        "config_sha256": config.sha256,
        "instance_set": set.dir.display().to_string(),
        "instance_set_manifest_sha256": set_manifest,
        "instances": set.entries.len(),
        "repeats": config.repeats,
        "backends": backends_json(config),
        "peers": peers,
        "provenance": super::provenance(),
        "wall_time_s": started.elapsed().as_secs_f64(),
    });
    stage.commit(&manifest)?;
    let all: Vec<String> = lines
        .iter()
        .filter(|l| l.group == "all")
        .map(|l| {
            format!(
                "{}: {}/{} solved (reported success on {}), {} worse than best, median {:.1} µs, shm ratio {}",
                l.backend,
                l.successes,
                l.instances,
                l.reported,
                l.worse,
                l.median_time_s * 1e6,
                l.shm.iter().map(|(sh, _, r)| format!("{r:.3} (sh {sh} s)")).collect::<Vec<_>>().join(", ")
            )
        })
        .collect();
    println(&format!("{}\nwrote {}", all.join("\n"), out.display()))
}

pub fn dispatch(cmd: SolversCommand) -> Result<()> {
    let started = Instant::now();
    match cmd {
        SolversCommand::Instances { dumps, out, max_per_group } => {
            let all = instance_set::scan(&dumps)?;
            let n = all.len();
            let kept = instance_set::thin(all, max_per_group);
            instance_set::write(&out, &kept, &dumps)?;
            println(&format!("{} of {n} dumped instances into {}", kept.len(), out.display()))
        }
        SolversCommand::Run { instances, config, out, limit, repeats } => {
            crate::results::paths::check_out_dir("--out", &out)?;
            let mut config = Config::load(&config)?;
            if let Some(r) = repeats {
                config.repeats = r;
            }
            let mut set = InstanceSet::load(&instances)?;
            if let Some(n) = limit {
                set.limit_per_group(n);
            }
            let tty = std::io::IsTerminal::is_terminal(&std::io::stderr());
            let rows = super::solve::solve_all(&set, &config, |k, n| {
                if tty && (k % 25 == 0 || k == n) {
                    eprintln(&format!("solvers: {k}/{n} instances"));
                }
            })?;
            write_comparison(&out, &set, &config, rows, Vec::new(), started)
        }
        SolversCommand::Compare { instances, config, runs, out } => {
            crate::results::paths::check_out_dir("--out", &out)?;
            let config = Config::load(&config)?;
            let mut set = InstanceSet::load(&instances)?;
            let mut rows = Vec::new();
            let mut peers = Vec::new();
            for f in &runs {
                rows.extend(record::read(f)?);
                if let Some(meta) = sidecar(f)? {
                    peers.push(meta);
                }
            }
            if rows.is_empty() {
                return Err(Error::Run("the runs files hold no rows".into()));
            }
            // Compared: the instances some backend solved (a run with --limit covers a subset);
            // a backend without a row on one of them counts as failed there.
            let solved: std::collections::BTreeSet<&str> = rows.iter().map(|r| r.instance.as_str()).collect();
            set.retain(|e| solved.contains(e.id.as_str()));
            write_comparison(&out, &set, &config, rows, peers, started)
        }
    }
}
