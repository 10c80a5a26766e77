//! manifest.json: what produced a results folder — code revision, crate versions, inputs
//! (with hashes), machine, date and wall time.

use serde::Serialize;
use std::collections::BTreeMap;

// Versions of the main dependencies, read from Cargo.lock at build time (see build.rs).
include!(concat!(env!("OUT_DIR"), "/crate_versions.rs"));

#[derive(Debug, Clone, Serialize)]
pub struct Machine {
    pub cpu: String,
    pub cores: usize,
    pub os: String,
    pub arch: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct RunInfo {
    pub planner: String,
    pub kind: String,
    pub seed: u64,
    pub steps: usize,
    pub wall_time_s: f64,
    /// The planner's parameters with every default filled in (as OMPL's benchmark logs record
    /// each planner's parameters).
    pub params: serde_json::Value,
    /// The safety limits and the one tolerance the run's `outcome` and `safety` were graded
    /// against (its scenario's `[safety]`, after any sweep override).
    pub safety: planners::scenario::Safety,
    /// Why the run failed, if it did (its rows up to the failure are in the tables).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Manifest {
    pub experiment: String,
    /// Decides whether the folder is up to date (see `execute::fingerprint`).
    pub fingerprint: String,
    pub experiment_file: String,
    pub experiment_sha256: String,
    pub scenario_file: String,
    pub scenario_sha256: String,
    pub sweep_parameter: Option<String>,
    /// `reproduce` (what `make reproduce` runs) or `full` (`--full`: a family's full_instances).
    pub size: crate::experiment::Size,
    pub command: Vec<String>,
    pub swarmbench_version: String,
    pub git_revision: String,
    pub git_dirty: bool,
    /// SHA-256 of `git diff HEAD` in a dirty checkout (part of the fingerprint).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub git_diff_sha256: Option<String>,
    pub crates: BTreeMap<String, String>,
    pub build_profile: String,
    pub machine: Machine,
    pub date_utc: String,
    /// Seconds from the start of the experiment to the end of its last run.
    pub wall_time_s: f64,
    /// Seconds spent after the runs writing the tables (steps.parquet assembled from its
    /// parts, the summary and statistics tables) and the figures.
    pub output_wall_time_s: f64,
    /// Whether runs shared the cores (affects timing columns).
    pub parallel_runs: bool,
    /// How the runs shared the machine: how many at once, pinned to which CPUs.
    pub isolation: crate::platform::cpu_pinning::Isolation,
    /// /proc/loadavg (1, 5, 15 min) when the experiment started: what else was running.
    pub load_average_at_start: Option<[f64; 3]>,
    /// Settings of outcomes.csv and paired.csv (intervals, bootstrap seed, Wilcoxon method,
    /// the outcomes' precedence).
    pub statistics: crate::results::stats::Settings,
    /// The fixed thresholds of the outcome rules (the per-run limits are `runs[].safety`).
    pub outcome_rules: OutcomeRules,
    pub runs: Vec<RunInfo>,
}

/// The thresholds of the `deadlock` outcome (`sim::deadlock`) and the outcomes' precedence.
#[derive(Debug, Clone, Serialize)]
pub struct OutcomeRules {
    pub precedence: String,
    pub deadlock_speed_m_s: f64,
    pub deadlock_hold_s: f64,
}

impl Default for OutcomeRules {
    fn default() -> Self {
        Self {
            precedence: sim::outcome::Outcome::precedence_text(),
            deadlock_speed_m_s: sim::deadlock::DEADLOCK_SPEED_M_S,
            deadlock_hold_s: sim::deadlock::DEADLOCK_HOLD_S,
        }
    }
}

/// The CPU model from /proc/cpuinfo, or "unknown".
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("model name")).and_then(|l| l.split(':').nth(1)).map(|s| s.trim().to_string()))
        .unwrap_or_else(|| "unknown".into())
}

/// The 1, 5 and 15-minute load averages of /proc/loadavg (`None` where there is none).
pub fn load_average() -> Option<[f64; 3]> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    let v: Vec<f64> = text.split_whitespace().take(3).filter_map(|x| x.parse().ok()).collect();
    (v.len() == 3).then(|| [v[0], v[1], v[2]])
}

pub fn machine() -> Machine {
    Machine {
        cpu: cpu_model(),
        cores: std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        os: std::env::consts::OS.into(),
        arch: std::env::consts::ARCH.into(),
    }
}

/// (revision, dirty) of the git checkout in the current directory, "unknown" outside one;
/// dirty = tracked files changed outside `results/`.
pub fn git_revision() -> (String, bool) {
    let run = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let rev = run(&["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".into());
    // Changes under the repository's `results/` folder are this tool's own outputs, not code:
    // an experiment written by `make reproduce` must not make the next one's manifest dirty.
    let dirty = run(&["status", "--porcelain", "--untracked-files=no", "--", ":/", ":(exclude,top)results"])
        .map(|s| !s.is_empty())
        .unwrap_or(false);
    (rev, dirty)
}

/// SHA-256 of the uncommitted changes to tracked files outside `results/` (`git diff HEAD`),
/// `None` in a clean checkout or outside one: in a dirty checkout it is what tells one
/// uncommitted edit from another.
pub fn git_diff_sha256() -> Option<String> {
    let o = std::process::Command::new("git")
        .args(["diff", "HEAD", "--no-ext-diff", "--binary", "--", ":/", ":(exclude,top)results"])
        .stderr(std::process::Stdio::null())
        .output()
        .ok()
        .filter(|o| o.status.success() && !o.stdout.is_empty())?;
    Some(crate::experiment::sha256_hex(&o.stdout))
}

pub fn crate_versions() -> BTreeMap<String, String> {
    let mut m: BTreeMap<String, String> = CRATE_VERSIONS.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    m.insert("swarmbench".into(), env!("CARGO_PKG_VERSION").into());
    m
}

pub fn now_utc() -> String {
    humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string()
}

pub fn build_profile() -> String {
    if cfg!(debug_assertions) {
        "debug".into()
    } else {
        "release".into()
    }
}

/// One file of a results folder as the manifest lists it: path relative to the folder (with
/// `/` separators), size and SHA-256. The list is what makes a folder complete: it is written
/// last, and the up-to-date check, `merge` and `report` verify every entry.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct FileEntry {
    pub path: String,
    pub bytes: u64,
    pub sha256: String,
}

/// Hex SHA-256 of a file's contents, streamed.
pub fn sha256_file(path: &std::path::Path) -> std::io::Result<(u64, String)> {
    use sha2::{Digest, Sha256};
    use std::io::Read;
    let mut f = std::fs::File::open(path)?;
    let mut h = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    let mut total = 0u64;
    loop {
        let k = f.read(&mut buf)?;
        if k == 0 {
            break;
        }
        total += k as u64;
        h.update(&buf[..k]);
    }
    Ok((total, h.finalize().iter().map(|b| format!("{b:02x}")).collect()))
}

/// Every regular file under `dir` (recursively, sorted, `manifest.json` at the top excluded),
/// with its size and hash.
pub fn list_files(dir: &std::path::Path) -> std::io::Result<Vec<FileEntry>> {
    fn walk(root: &std::path::Path, rel: &str, out: &mut Vec<FileEntry>) -> std::io::Result<()> {
        let mut entries: Vec<_> = std::fs::read_dir(root.join(rel))?.collect::<std::io::Result<_>>()?;
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            let name = e.file_name().to_string_lossy().into_owned();
            let sub = if rel.is_empty() { name.clone() } else { format!("{rel}/{name}") };
            let ty = e.file_type()?;
            if ty.is_dir() {
                walk(root, &sub, out)?;
            } else if ty.is_file() && sub != "manifest.json" {
                let (bytes, sha256) = sha256_file(&e.path())?;
                out.push(FileEntry { path: sub, bytes, sha256 });
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(dir, "", &mut out)?;
    Ok(out)
}

/// Reads `dir/manifest.json` and checks that every file it lists is there with its size and
/// hash. Returns the manifest; the error says what is missing or differs.
pub fn verify(dir: &std::path::Path) -> Result<serde_json::Value, String> {
    verify_allowing_absent(dir, |_| false).map(|(m, _)| m)
}

/// [`verify`], except that listed files for which `may_be_absent(path)` holds may be missing
/// (a file that is there must still match). Returns the manifest and the files found absent.
pub fn verify_allowing_absent(
    dir: &std::path::Path,
    may_be_absent: impl Fn(&str) -> bool,
) -> Result<(serde_json::Value, Vec<String>), String> {
    let path = dir.join("manifest.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let m: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{}: not a manifest: {e}", path.display()))?;
    let files: Vec<FileEntry> = serde_json::from_value(m.get("files").cloned().unwrap_or(serde_json::Value::Null))
        .map_err(|_| format!("{}: no file list (written by an older swarmbench, or incomplete)", path.display()))?;
    let mut absent = Vec::new();
    for f in &files {
        if f.path.split('/').any(|c| c.is_empty() || c == "." || c == "..") {
            return Err(format!("{}: unsafe path `{}` in the file list", path.display(), f.path));
        }
        let p = dir.join(&f.path);
        if may_be_absent(&f.path) && !p.exists() {
            absent.push(f.path.clone());
            continue;
        }
        match sha256_file(&p) {
            Err(e) => return Err(format!("{}: {e}", p.display())),
            Ok((bytes, _)) if bytes != f.bytes => {
                return Err(format!("{}: differs from the manifest ({bytes} bytes, expected {})", p.display(), f.bytes));
            }
            Ok((bytes, sha)) if sha != f.sha256 => {
                return Err(format!(
                    "{}: differs from the manifest (its SHA-256 is {sha}, the manifest's {}; the size, {bytes} bytes, is the same)",
                    p.display(),
                    f.sha256
                ));
            }
            Ok(_) => {}
        }
    }
    Ok((m, absent))
}

/// The tables every experiment results folder holds (a run, a shard and a merge alike): a
/// manifest that does not list one of them describes partial results.
pub const RESULTS_TABLES: &[&str] = &["summary.csv", "summary.parquet", "summary.md", "steps.parquet", "outcomes.csv", "paired.csv"];

/// [`verify`] for an experiment results folder: also every table of [`RESULTS_TABLES`] must be
/// listed (and so be there with its hash).
pub fn verify_results(dir: &std::path::Path) -> Result<serde_json::Value, String> {
    verify_results_allowing_absent(dir, |_| false).map(|(m, _)| m)
}

/// [`verify_results`], except that listed files for which `may_be_absent(path)` holds may be
/// missing, as in [`verify_allowing_absent`]; the list itself must still name every table.
pub fn verify_results_allowing_absent(
    dir: &std::path::Path,
    may_be_absent: impl Fn(&str) -> bool,
) -> Result<(serde_json::Value, Vec<String>), String> {
    let (m, absent) = verify_allowing_absent(dir, may_be_absent)?;
    let listed: Vec<&str> = m["files"].as_array().map(|fs| fs.iter().filter_map(|f| f["path"].as_str()).collect()).unwrap_or_default();
    let missing: Vec<&str> = RESULTS_TABLES.iter().copied().filter(|t| !listed.contains(t)).collect();
    if !missing.is_empty() {
        return Err(format!(
            "{}: the file list lacks {} (every results folder has {})",
            dir.join("manifest.json").display(),
            missing.join(", "),
            RESULTS_TABLES.join(", ")
        ));
    }
    Ok((m, absent))
}
