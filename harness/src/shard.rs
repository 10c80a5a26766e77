//! Running an experiment across machines: `run --shard I/N` runs the runs k with k mod N = I
//! (0 ≤ I < N) into `OUT/<name>/shard-I-of-N/`; `merge DIR...` joins shard folders into one
//! folder with the same files as an unsharded run, rows in run order.
//!
//! Figures are drawn from in-memory records, so a merged folder holds tables and a manifest
//! but no figures; rerun unsharded (or `swarmbench report`) for those.

use crate::error::{Error, Result};
use crate::output::{write_atomic, MARKDOWN_COLUMNS};
use crate::tables::{csv_bytes, markdown, parquet_bytes, Cell, Row};
use polars::prelude::*;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// One slice of an experiment's runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub fn contains(&self, run: usize) -> bool {
        run % self.count == self.index
    }

    pub fn folder(&self) -> String {
        format!("shard-{}-of-{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("expected I/N with 0 <= I < N (e.g. 0/4), got `{s}`");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

fn read_parquet(path: &Path) -> Result<DataFrame> {
    let f = std::fs::File::open(path).map_err(Error::io(format!("opening {}", path.display())))?;
    ParquetReader::new(f).finish().map_err(|e| Error::Run(format!("reading {}: {e}", path.display())))
}

/// Rows of `df` in `run` order.
fn sorted_by_run(df: DataFrame) -> Result<DataFrame> {
    let run = df.column("run")?.cast(&DataType::Int64)?;
    let runs = run.i64()?;
    let mut idx: Vec<IdxSize> = (0..df.height() as IdxSize).collect();
    idx.sort_by_key(|&k| (runs.get(k as usize).unwrap_or(i64::MAX), k));
    Ok(df.take(&IdxCa::from_vec("idx".into(), idx))?)
}

fn vstack_all(frames: Vec<DataFrame>) -> Result<DataFrame> {
    let mut it = frames.into_iter();
    let mut acc = it.next().ok_or_else(|| Error::Run("nothing to merge".into()))?;
    for f in it {
        acc.vstack_mut(&f)?;
    }
    Ok(acc)
}

/// The cells of a frame's rows (for the Markdown table).
fn rows_of(df: &DataFrame) -> Vec<Row> {
    (0..df.height())
        .map(|r| {
            df.columns()
                .iter()
                .map(|c| {
                    let cell = match c.get(r) {
                        Ok(AnyValue::String(s)) => Cell::Str(s.to_string()),
                        Ok(AnyValue::Boolean(b)) => Cell::Bool(b),
                        Ok(AnyValue::Int64(i)) => Cell::I64(i),
                        Ok(AnyValue::Float64(x)) => Cell::F64(x),
                        Ok(v) => Cell::Str(v.to_string()),
                        Err(_) => Cell::Str(String::new()),
                    };
                    (c.name().to_string(), cell)
                })
                .collect()
        })
        .collect()
}

/// Merges shard folders into `out`; returns the number of runs.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<usize> {
    let mut summaries = Vec::new();
    let mut steps = Vec::new();
    let mut manifests = Vec::new();
    for d in dirs {
        summaries.push(read_parquet(&d.join("summary.parquet"))?);
        steps.push(read_parquet(&d.join("steps.parquet"))?);
        let m = std::fs::read_to_string(d.join("manifest.json")).map_err(Error::io(format!("reading {}", d.join("manifest.json").display())))?;
        manifests.push(serde_json::from_str::<serde_json::Value>(&m).map_err(|e| Error::Run(format!("{}: {e}", d.display())))?);
    }
    let names: std::collections::BTreeSet<String> = manifests.iter().map(|m| m["experiment"].as_str().unwrap_or("").to_string()).collect();
    if names.len() != 1 {
        return Err(Error::Run(format!("shards of different experiments: {names:?}")));
    }
    let mut summary = sorted_by_run(vstack_all(summaries)?)?;
    let mut steps = sorted_by_run(vstack_all(steps)?)?;
    let runs = summary.height();
    let run_col = summary.column("run")?.cast(&DataType::Int64)?;
    let mut seen: Vec<i64> = run_col.i64()?.into_no_null_iter().collect();
    seen.dedup();
    if seen.len() != runs {
        return Err(Error::Run("the same run appears in more than one shard".into()));
    }
    write_atomic(&out.join("summary.csv"), &csv_bytes(&mut summary)?)?;
    write_atomic(&out.join("summary.parquet"), &parquet_bytes(&mut summary)?)?;
    write_atomic(&out.join("steps.parquet"), &parquet_bytes(&mut steps)?)?;
    let name = names.into_iter().next().unwrap_or_default();
    let md = format!("# {name}\n\nMerged from {} shard folders (see manifest.json).\n\n{}", dirs.len(), markdown(&rows_of(&summary), MARKDOWN_COLUMNS));
    write_atomic(&out.join("summary.md"), md.as_bytes())?;
    let manifest = serde_json::json!({
        "experiment": name,
        "merged_from": dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>(),
        "shards": manifests,
        "date_utc": crate::manifest::now_utc(),
    });
    write_atomic(&out.join("manifest.json"), serde_json::to_string_pretty(&manifest).map_err(|e| Error::Run(e.to_string()))?.as_bytes())?;
    Ok(runs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_specs_parse_and_partition() {
        let s: Shard = "1/3".parse().unwrap();
        assert_eq!(s, Shard { index: 1, count: 3 });
        assert!(s.contains(4) && !s.contains(3));
        for bad in ["3/3", "1", "a/2", "0/0"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        // Every run is in exactly one shard.
        for k in 0..20 {
            assert_eq!((0..3).filter(|i| Shard { index: *i, count: 3 }.contains(k)).count(), 1);
        }
    }
}
