//! Writing an experiment's result files. Results are written into a staging folder
//! ([`crate::results::staging`]) that replaces the results folder as one unit, so files inside it are
//! written directly ([`write_file`]); a single file elsewhere (a generated scenario, REPORT.md)
//! is written to a uniquely named temporary file and renamed into place ([`write_atomic`]).
//! Each step counts as a file operation for fault injection ([`crate::platform::fault`]).

use crate::columns::summary as S;
use crate::error::{Error, Result};
use crate::experiment::families::FamilyTag;
use crate::results::entry::RunIdentity;
use crate::results::rows::summary_row;
use crate::results::tables::{csv_bytes, frame, markdown, parquet_bytes};
use planners::Scenario;
use sim::cell::Row;
use sim::metrics::Summary;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to a new file `path` (inside a staging folder) and flushes it to disk.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty() && !d.exists()) {
        crate::results::open_staging::create_dir_all(dir).map_err(Error::io(format!("creating {}", dir.display())))?;
        crate::platform::fault::op(&format_args!("mkdir {}", dir.display()));
    }
    let mut f = std::fs::File::create(path).map_err(Error::io(format!("creating {}", path.display())))?;
    crate::platform::fault::op(&format_args!("create {}", path.display()));
    f.write_all(bytes).map_err(Error::io(format!("writing {}", path.display())))?;
    crate::platform::fault::op(&format_args!("write {}", path.display()));
    f.sync_all().map_err(Error::io(format!("flushing {}", path.display())))?;
    crate::platform::fault::op(&format_args!("fsync {}", path.display()));
    Ok(())
}

/// Writes `bytes` to `path` atomically (uniquely named temporary file + rename). `path` must
/// be absent or a regular file: a symlink, FIFO or device is not replaced.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    if std::fs::symlink_metadata(path).is_ok_and(|m| !m.file_type().is_file()) {
        return Err(Error::Run(format!("{} exists and is not a regular file; not replacing it", path.display())));
    }
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    crate::results::open_staging::create_dir_all(dir).map_err(Error::io(format!("creating {}", dir.display())))?;
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(Error::io(format!("creating a file in {}", dir.display())))?;
    crate::platform::fault::op(&format_args!("create {}", tmp.path().display()));
    tmp.write_all(bytes).map_err(Error::io(format!("writing {}", path.display())))?;
    tmp.as_file().sync_all().map_err(Error::io(format!("flushing {}", path.display())))?;
    crate::platform::fault::op(&format_args!("write {}", tmp.path().display()));
    // Temporary files are created private (0600); results are for everyone to read.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))
            .map_err(Error::io(format!("setting permissions of {}", path.display())))?;
    }
    tmp.persist(path).map_err(|e| Error::Io { context: format!("renaming into {}", path.display()), source: e.error })?;
    crate::platform::fault::op(&format_args!("rename into {}", path.display()));
    Ok(())
}

/// The summary columns shown in `summary.md` (all are in the CSV and Parquet files).
pub const MARKDOWN_COLUMNS: &[&str] = &[
    S::PLANNER.name,
    S::REACHED.name,
    S::OUTCOME.name,
    S::T_FINAL_S.name,
    S::AVG_TRAJECTORY_COST.name,
    S::ACCUMULATED_TRAJECTORY_COST.name,
    S::MEDIAN_STEP_TIME_S.name,
    S::P99_STEP_TIME_S.name,
    S::MAX_STEP_TIME_S.name,
    S::MIN_OBSTACLE_DISTANCE.name,
    S::MIN_OBSTACLE_CLEARANCE.name,
    S::MIN_INTER_UAV_DISTANCE.name,
    S::RMS_FORMATION_ERROR.name,
    S::CONTROL_EFFORT.name,
    S::DECISION_VARS.name,
    S::COMPLEXITY.name,
    S::SOLVER_FAILURES.name,
];

/// Writes outcomes.csv and paired.csv ([`crate::results::stats`]) for an experiment's summary rows.
/// A table without rows (paired.csv of a one-planner experiment) is written as its header.
pub fn write_stats_tables(dir: &Path, summary: &[Row], sweep_column: Option<&str>) -> Result<()> {
    let settings = crate::results::stats::Settings::default();
    let layout = crate::results::stats::groups::Layout::of(summary, sweep_column);
    let (outcomes, paired) = crate::results::stats::tables(summary, sweep_column, &settings);
    let header =
        |tail: &[&str]| layout.group_columns.iter().map(String::as_str).chain(tail.iter().copied()).collect::<Vec<_>>().join(",") + "\n";
    let outcome_header = std::iter::once(S::PLANNER.name)
        .chain(layout.group_columns.iter().map(String::as_str))
        .chain(crate::results::stats::outcomes::COLUMNS)
        .collect::<Vec<_>>()
        .join(",")
        + "\n";
    for (name, rows, empty) in
        [("outcomes.csv", outcomes, outcome_header), ("paired.csv", paired, header(&crate::results::stats::paired::COLUMNS))]
    {
        let bytes = if rows.is_empty() { empty.into_bytes() } else { csv_bytes(&mut frame(&rows)?)? };
        write_file(&dir.join(name), &bytes)?;
    }
    Ok(())
}

/// `row` of run `k` with its family columns, if it flew a family member.
fn tag(families: &[Option<FamilyTag>], k: usize, row: Row) -> Row {
    match families.get(k).and_then(Option::as_ref) {
        Some(t) => t.tag(row),
        None => row,
    }
}

/// The summary rows as summary.csv holds them: each run's row with its family columns.
pub fn summary_rows(identities: &[RunIdentity], summaries: &[Summary], families: &[Option<FamilyTag>]) -> Vec<Row> {
    identities.iter().zip(summaries).enumerate().map(|(k, (id, s))| tag(families, k, summary_row(id, s))).collect()
}

/// Writes summary.{csv,parquet,md}, steps.parquet, outcomes.csv and paired.csv into `dir` (a
/// staging folder; the manifest is written by [`crate::results::staging::Staging::commit`], last).
/// `scenarios[k]` is the scenario run `k` flew (sweeps and families change it), `summaries[k]`
/// its summary, `step_parts[k]` the part files of its steps
/// ([`crate::results::step_table::RunSteps`]), `families[k]` its family member, whose `family`,
/// `instance` and `rejected_draws` columns go before `run` in its summary row (an experiment
/// without a family has no such columns).
pub fn write_results(
    dir: &Path,
    title: &str,
    description: &str,
    scenarios: &[Scenario],
    identities: &[RunIdentity],
    summaries: &[Summary],
    step_parts: &[Vec<PathBuf>],
    families: &[Option<FamilyTag>],
) -> Result<()> {
    let rows = summary_rows(identities, summaries, families);
    let mut summary = frame(&rows)?;
    let parts: Vec<PathBuf> = step_parts.iter().flatten().cloned().collect();
    crate::results::step_table::assemble(&parts, &dir.join("steps.parquet"))?;
    write_file(&dir.join("summary.csv"), &csv_bytes(&mut summary)?)?;
    write_file(&dir.join("summary.parquet"), &parquet_bytes(&mut summary)?)?;
    let sweep_column = identities.first().and_then(|r| r.sweep.as_ref()).map(|(c, _)| c.as_str());
    write_stats_tables(dir, &rows, sweep_column)?;
    let mut md_columns: Vec<&str> = MARKDOWN_COLUMNS.to_vec();
    if let Some((col, _)) = identities.first().and_then(|r| r.sweep.as_ref()) {
        md_columns.insert(1, col.as_str());
    }
    if families.iter().any(Option::is_some) {
        md_columns.insert(1, S::INSTANCE.name);
    }
    if summaries.iter().any(|r| r.seed != summaries[0].seed) {
        md_columns.insert(1, S::SEED.name);
    }
    if summaries.iter().any(|r| r.n_uavs != summaries[0].n_uavs) {
        // A scaling table: the swarm size and the whole-swarm cost of a step.
        md_columns.insert(1, S::N_UAVS.name);
        md_columns.extend([S::AVG_STEP_TIME_S.name, S::AVG_STEP_WALL_TIME_S.name, S::P99_STEP_WALL_TIME_S.name, S::PEAK_RSS_MIB.name]);
    }
    let md = format!(
        "# {title}\n\n{description}\n\nScenario `{}`; generated by `swarmbench run` (see manifest.json). \
         Columns are defined in docs/columns.md; times are in seconds, `*_step_time_s` a UAV's compute time per step.\n\n{}",
        scenarios.first().map(|s| s.name.as_str()).unwrap_or(""),
        markdown(&rows, &md_columns)
    );
    write_file(&dir.join("summary.md"), md.as_bytes())
}
