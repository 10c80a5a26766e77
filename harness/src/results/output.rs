//! Writing an experiment's result files. Results are written into a staging folder
//! ([`crate::results::staging`]) that replaces the results folder as one unit, so files inside it are
//! written directly ([`write_file`]); a single file elsewhere (a generated scenario, REPORT.md)
//! is written to a uniquely named temporary file and renamed into place ([`write_atomic`]).
//! Each step counts as a file operation for fault injection ([`crate::platform::fault`]).

use crate::error::{Error, Result};
use crate::experiment::families::FamilyTag;
use crate::results::tables::{csv_bytes, frame, markdown, parquet_bytes};
use planners::Scenario;
use sim::cell::Row;
use sim::metrics::{step_rows, summarize, Summary};
use sim::records::RunRecord;
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to a new file `path` (inside a staging folder) and flushes it to disk.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty() && !d.exists()) {
        std::fs::create_dir_all(dir).map_err(Error::io(format!("creating {}", dir.display())))?;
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
    std::fs::create_dir_all(dir).map_err(Error::io(format!("creating {}", dir.display())))?;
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
    "planner",
    "reached",
    "outcome",
    "t_final_s",
    "avg_trajectory_cost",
    "accumulated_trajectory_cost",
    "median_step_time_s",
    "p99_step_time_s",
    "max_step_time_s",
    "min_obstacle_distance",
    "min_obstacle_clearance",
    "min_inter_uav_distance",
    "rms_formation_error",
    "control_effort",
    "decision_vars",
    "complexity",
    "solver_failures",
];

/// Writes outcomes.csv and paired.csv ([`crate::stats`]) for an experiment's summary rows.
/// A table without rows (paired.csv of a one-planner experiment) is written as its header.
pub fn write_stats_tables(dir: &Path, summary: &[Row], sweep_column: Option<&str>) -> Result<()> {
    let settings = crate::stats::Settings::default();
    let layout = crate::stats::groups::Layout::of(summary, sweep_column);
    let (outcomes, paired) = crate::stats::tables(summary, sweep_column, &settings);
    let header =
        |tail: &[&str]| layout.group_columns.iter().map(String::as_str).chain(tail.iter().copied()).collect::<Vec<_>>().join(",") + "\n";
    let outcome_header = std::iter::once("planner")
        .chain(layout.group_columns.iter().map(String::as_str))
        .chain(crate::stats::outcomes::COLUMNS)
        .collect::<Vec<_>>()
        .join(",")
        + "\n";
    for (name, rows, empty) in [("outcomes.csv", outcomes, outcome_header), ("paired.csv", paired, header(&crate::stats::paired::COLUMNS))]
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
pub fn summary_rows(summaries: &[Summary], families: &[Option<FamilyTag>]) -> Vec<Row> {
    summaries.iter().enumerate().map(|(k, s)| tag(families, k, s.row())).collect()
}

/// Writes summary.{csv,parquet,md}, steps.parquet, outcomes.csv and paired.csv into `dir` (a
/// staging folder; the manifest is written by [`crate::results::staging::Staging::commit`], last).
/// `scenarios[k]` is the scenario run `k` flew (sweeps and families change it), `families[k]`
/// its family member, whose `family`, `instance` and `rejected_draws` columns go before `run`
/// in its summary and step rows (an experiment without a family has no such columns).
pub fn write_results(
    dir: &Path,
    title: &str,
    description: &str,
    scenarios: &[Scenario],
    runs: &[RunRecord],
    families: &[Option<FamilyTag>],
) -> Result<Vec<Summary>> {
    let summaries: Vec<Summary> = runs.iter().zip(scenarios).map(|(r, s)| summarize(r, s)).collect();
    let tagged = |k: usize, row: Row| tag(families, k, row);
    let rows = summary_rows(&summaries, families);
    let mut summary = frame(&rows)?;
    let steps: Vec<Row> = runs.iter().enumerate().flat_map(|(k, r)| step_rows(r).into_iter().map(move |row| tagged(k, row))).collect();
    let mut steps_df = frame(&steps)?;
    write_file(&dir.join("summary.csv"), &csv_bytes(&mut summary)?)?;
    write_file(&dir.join("summary.parquet"), &parquet_bytes(&mut summary)?)?;
    write_file(&dir.join("steps.parquet"), &parquet_bytes(&mut steps_df)?)?;
    let sweep_column = runs.first().and_then(|r| r.sweep.as_ref()).map(|(c, _)| c.as_str());
    write_stats_tables(dir, &rows, sweep_column)?;
    let mut md_columns: Vec<&str> = MARKDOWN_COLUMNS.to_vec();
    if let Some((col, _)) = runs.first().and_then(|r| r.sweep.as_ref()) {
        md_columns.insert(1, col.as_str());
    }
    if families.iter().any(Option::is_some) {
        md_columns.insert(1, "instance");
    }
    if runs.iter().any(|r| r.seed != runs[0].seed) {
        md_columns.insert(1, "seed");
    }
    if runs.iter().any(|r| r.n_uavs != runs[0].n_uavs) {
        // A scaling table: the swarm size and the whole-swarm cost of a step.
        md_columns.insert(1, "n_uavs");
        md_columns.extend(["avg_step_time_s", "avg_step_wall_time_s", "p99_step_wall_time_s", "peak_rss_mib"]);
    }
    let md = format!(
        "# {title}\n\n{description}\n\nScenario `{}`; generated by `swarmbench run` (see manifest.json). \
         Columns are defined in the README (\"Summary columns\"); times are in seconds: `*_step_time_s` one UAV's compute time per step \
         (problem building, neighbour and obstacle preparation, solve, tracker and fallback; a centralized planner's joint step), \
         `*_solver_time_s` the numerical solve alone, `*_step_wall_time_s` the whole swarm's planning call per step.\n\n{}",
        scenarios.first().map(|s| s.name.as_str()).unwrap_or(""),
        markdown(&rows, &md_columns)
    );
    write_file(&dir.join("summary.md"), md.as_bytes())?;
    Ok(summaries)
}
