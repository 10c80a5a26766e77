//! Whether two results folders hold the same rows: `summary.parquet` and `steps.parquet`
//! compared column by column, cell by cell, except the columns that measure the machine
//! (wall clock, memory), which differ from one execution to the next.
//!
//! The simulation is deterministic, so a sharded-then-merged run (`run --shard`, `merge`; on
//! SLURM, `make test-slurm`) must reproduce an unsharded run exactly in every other column;
//! any difference is a bug in sharding, merging or the determinism of a run.

use crate::columns::summary as S;
use crate::error::{Error, Result};
use crate::results::tables::read_parquet;
use polars::prelude::*;
use std::path::Path;

/// The tables compared, in each folder.
pub const TABLES: &[&str] = &["summary.parquet", "steps.parquet"];

/// Columns measured on the machine rather than computed by the simulation: wall times of
/// planning and solving, wall and CPU (per step, and their summaries) and the process's peak
/// memory.
/// Every other column must be identical.
pub const TIMING_COLUMNS: &[&str] = &[
    // summary.parquet
    S::AVG_STEP_TIME_S.name,
    S::MEDIAN_STEP_TIME_S.name,
    S::MAX_STEP_TIME_S.name,
    S::P99_STEP_TIME_S.name,
    S::AVG_SOLVER_TIME_S.name,
    S::MEDIAN_SOLVER_TIME_S.name,
    S::AVG_STEP_WALL_TIME_S.name,
    S::P99_STEP_WALL_TIME_S.name,
    S::COMPUTE_PER_REPLAN_MEAN_S.name,
    S::COMPUTE_PER_REPLAN_P99_S.name,
    S::COMPUTE_PER_REPLAN_MAX_S.name,
    S::COMPUTE_DUTY.name,
    S::COMPUTE_PER_REPLAN_CPU_MEAN_S.name,
    S::COMPUTE_PER_REPLAN_CPU_MEDIAN_S.name,
    S::COMPUTE_CPU_DUTY.name,
    S::AVG_SOLVER_CPU_TIME_S.name,
    S::COMPUTE_PER_REPLAN_MEAN_LO_S.name,
    S::COMPUTE_PER_REPLAN_MEAN_HI_S.name,
    S::COMPUTE_PER_REPLAN_CPU_MEAN_LO_S.name,
    S::COMPUTE_PER_REPLAN_CPU_MEAN_HI_S.name,
    S::PEAK_RSS_MIB.name,
    // steps.parquet
    "compute_time_s",
    "compute_cpu_time_s",
    "solver_time_s",
    "solver_cpu_time_s",
    "step_wall_time_s",
];

/// The most differing cells reported per column (the rest are counted).
const SHOWN_PER_COLUMN: usize = 3;

/// What one table's comparison found.
#[derive(Debug, Clone, PartialEq)]
pub struct TableComparison {
    pub table: String,
    pub rows: usize,
    /// Columns compared (timing columns excluded).
    pub compared: usize,
    /// Timing columns present and skipped.
    pub skipped: usize,
    /// One line per difference found (empty: the tables agree).
    pub differences: Vec<String>,
}

/// Compares [`TABLES`] of folders `a` and `b`. A folder without them is bad input: they are
/// what `run` writes, and they are not committed.
pub fn compare_folders(a: &Path, b: &Path) -> Result<Vec<TableComparison>> {
    for dir in [a, b] {
        if let Some(t) = TABLES.iter().find(|t| !dir.join(t).is_file()) {
            return Err(Error::Input(planners::InputError::Io {
                file: dir.join(t),
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    format!(
                        "no such file: `compare` reads the Parquet tables ({}) a `swarmbench run` writes; they are not committed, so run the experiment into that folder first",
                        TABLES.join(", ")
                    ),
                ),
            }));
        }
    }
    TABLES
        .iter()
        .map(|t| {
            let (fa, fb) = (read_parquet(&a.join(t))?, read_parquet(&b.join(t))?);
            Ok(compare_frames(t, &fa, &fb))
        })
        .collect()
}

/// Compares two frames: the same columns in the same order, the same number of rows, and
/// equal cells in every non-timing column (NaN equals NaN: an undefined value is recorded
/// the same way in both).
pub fn compare_frames(table: &str, a: &DataFrame, b: &DataFrame) -> TableComparison {
    let mut differences = Vec::new();
    let (names_a, names_b) = (a.get_column_names(), b.get_column_names());
    if names_a != names_b {
        let only = |x: &[&PlSmallStr], y: &[&PlSmallStr]| x.iter().filter(|n| !y.contains(n)).map(|n| n.to_string()).collect::<Vec<_>>();
        differences.push(format!(
            "{table}: columns differ (only in the first: [{}]; only in the second: [{}]; or another order)",
            only(&names_a, &names_b).join(", "),
            only(&names_b, &names_a).join(", ")
        ));
    }
    if a.height() != b.height() {
        differences.push(format!("{table}: {} rows against {}", a.height(), b.height()));
    }
    let (mut compared, mut skipped) = (0, 0);
    for name in names_a.iter().filter(|n| names_b.contains(n)) {
        if TIMING_COLUMNS.contains(&name.as_str()) {
            skipped += 1;
            continue;
        }
        compared += 1;
        let (Ok(ca), Ok(cb)) = (a.column(name), b.column(name)) else { continue };
        if ca.dtype() != cb.dtype() {
            differences.push(format!("{table}: column {name} is {} against {}", ca.dtype(), cb.dtype()));
            continue;
        }
        let rows = a.height().min(b.height());
        let bad: Vec<usize> = (0..rows).filter(|&r| !same(&ca.get(r).ok(), &cb.get(r).ok())).collect();
        for &r in bad.iter().take(SHOWN_PER_COLUMN) {
            differences.push(format!("{table}: column {name}, row {r}: {} against {}", show(ca, r), show(cb, r)));
        }
        if bad.len() > SHOWN_PER_COLUMN {
            differences.push(format!("{table}: column {name}: {} more rows differ", bad.len() - SHOWN_PER_COLUMN));
        }
    }
    TableComparison { table: table.to_string(), rows: a.height(), compared, skipped, differences }
}

fn show(c: &Column, r: usize) -> String {
    c.get(r).map_or_else(|e| format!("<{e}>"), |v| v.to_string())
}

/// Cell equality with NaN = NaN, lists element by element.
fn same(a: &Option<AnyValue>, b: &Option<AnyValue>) -> bool {
    let (Some(a), Some(b)) = (a, b) else { return a.is_none() && b.is_none() };
    match (a, b) {
        (AnyValue::Float64(x), AnyValue::Float64(y)) => x == y || (x.is_nan() && y.is_nan()),
        (AnyValue::Float32(x), AnyValue::Float32(y)) => x == y || (x.is_nan() && y.is_nan()),
        (AnyValue::List(x), AnyValue::List(y)) => x.len() == y.len() && (0..x.len()).all(|i| same(&x.get(i).ok(), &y.get(i).ok())),
        _ => a == b,
    }
}

/// The one-paragraph verdict `swarmbench compare` prints; an error if any table differs.
pub fn verdict(a: &Path, b: &Path, tables: &[TableComparison]) -> Result<String> {
    let differences: Vec<&String> = tables.iter().flat_map(|t| &t.differences).collect();
    if differences.is_empty() {
        let each = tables
            .iter()
            .map(|t| format!("{}: {} rows, {} columns equal, {} timing columns skipped", t.table, t.rows, t.compared, t.skipped))
            .collect::<Vec<_>>();
        return Ok(format!("{} and {} hold the same rows ({})", a.display(), b.display(), each.join("; ")));
    }
    Err(Error::Run(format!(
        "{} and {} differ outside the timing columns:\n  {}",
        a.display(),
        b.display(),
        differences.iter().map(|d| d.as_str()).collect::<Vec<_>>().join("\n  ")
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(cost: &[f64], time: &[f64]) -> DataFrame {
        let n = cost.len();
        df!(S::RUN.name => (0..n as i64).collect::<Vec<_>>(), S::AVG_TRAJECTORY_COST.name => cost, S::AVG_STEP_TIME_S.name => time).unwrap()
    }

    #[test]
    fn timing_columns_are_skipped_and_nan_equals_nan() {
        let c = compare_frames("t", &frame(&[1.0, f64::NAN], &[0.1, 0.2]), &frame(&[1.0, f64::NAN], &[0.3, 0.4]));
        assert!(c.differences.is_empty(), "{:?}", c.differences);
        assert_eq!((c.rows, c.compared, c.skipped), (2, 2, 1));
    }

    #[test]
    fn a_changed_cell_a_missing_row_and_a_missing_column_are_named() {
        let c = compare_frames("t", &frame(&[1.0, 2.0], &[0.1, 0.2]), &frame(&[1.0, 2.5], &[0.1, 0.2]));
        assert_eq!(c.differences, vec!["t: column avg_trajectory_cost, row 1: 2.0 against 2.5".to_string()]);
        let c = compare_frames("t", &frame(&[1.0, 2.0], &[0.1, 0.2]), &frame(&[1.0], &[0.1]));
        assert!(c.differences.iter().any(|d| d.contains("2 rows against 1")), "{:?}", c.differences);
        let mut b = frame(&[1.0, 2.0], &[0.1, 0.2]);
        let _ = b.drop_in_place(S::AVG_TRAJECTORY_COST.name).unwrap();
        let c = compare_frames("t", &frame(&[1.0, 2.0], &[0.1, 0.2]), &b);
        assert!(c.differences[0].contains("only in the first: [avg_trajectory_cost]"), "{:?}", c.differences);
    }

    #[test]
    fn list_cells_are_compared_element_by_element() {
        let list = |v: &[f64]| df!("obstacle_distances" => [Series::new("".into(), v)]).unwrap();
        assert!(compare_frames("t", &list(&[1.0, f64::NAN]), &list(&[1.0, f64::NAN])).differences.is_empty());
        assert_eq!(compare_frames("t", &list(&[1.0, 2.0]), &list(&[1.0, 3.0])).differences.len(), 1);
    }
}
