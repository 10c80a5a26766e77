//! The instance set: NLP instances dumped by `swarmbench run --dump-instances K`, copied into
//! one folder with an index that tags each one with its source, step, UAV, M and category
//! ([`super::category`]).
//!
//! Layout of a set folder: `index.csv`, `manifest.json` and `SOURCE/RUN/stepSSSSS_uavI.json`,
//! where SOURCE is the experiment and RUN the dump folder (`<planner label>_<run index>`). The
//! instance id is that path without `.json`. The folder is written all-or-nothing through
//! [`crate::results::staging`], and loading verifies its manifest, so a solver comparison never runs on
//! a half-copied set.

use super::category::{categorize, geometry, Category};
use super::csv_file::{bad, plain_field, CsvFile};
use crate::error::{Error, Result};
use planners::nlp::Instance;
use sim::cell::{Cell, Row};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One instance of the set with its tags.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// `SOURCE/RUN/stepSSSSS_uavI`.
    pub id: String,
    pub source: String,
    pub run: String,
    pub step: usize,
    pub uav: usize,
    pub segments: usize,
    pub category: Category,
    pub min_neighbour_m: f64,
    pub min_obstacle_clearance_m: f64,
    pub target_distance_m: f64,
}

impl Entry {
    fn row(&self) -> Row {
        vec![
            ("instance".into(), Cell::Str(self.id.clone())),
            ("source".into(), Cell::Str(self.source.clone())),
            ("run".into(), Cell::Str(self.run.clone())),
            ("step".into(), Cell::I64(self.step as i64)),
            ("uav".into(), Cell::I64(self.uav as i64)),
            ("segments".into(), Cell::I64(self.segments as i64)),
            ("category".into(), Cell::Str(self.category.tag().into())),
            ("min_neighbour_m".into(), Cell::F64(self.min_neighbour_m)),
            ("min_obstacle_clearance_m".into(), Cell::F64(self.min_obstacle_clearance_m)),
            ("target_distance_m".into(), Cell::F64(self.target_distance_m)),
        ]
    }
}

/// `stepSSSSS_uavI.json` → (step, uav).
fn parse_name(name: &str) -> Option<(usize, usize)> {
    let (step, uav) = name.strip_prefix("step")?.strip_suffix(".json")?.split_once("_uav")?;
    Some((step.parse().ok()?, uav.parse().ok()?))
}

fn sorted_dirs(dir: &Path) -> Result<Vec<(String, PathBuf)>> {
    let rd = std::fs::read_dir(dir).map_err(Error::io(format!("reading {}", dir.display())))?;
    let mut out: Vec<(String, PathBuf)> = rd
        .flatten()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
        .map(|e| (e.file_name().to_string_lossy().into_owned(), e.path()))
        .collect();
    out.sort();
    Ok(out)
}

/// Every dumped instance under `dumps` (`DUMPS/<experiment>/instances/<run>/step*_uav*.json`,
/// the layout `swarmbench run --out DUMPS --dump-instances K` writes), loaded and tagged.
pub fn scan(dumps: &Path) -> Result<Vec<(Entry, PathBuf)>> {
    let mut out = Vec::new();
    for (source, exp_dir) in sorted_dirs(dumps)? {
        let inst_dir = exp_dir.join("instances");
        if !inst_dir.is_dir() {
            continue;
        }
        for (run, run_dir) in sorted_dirs(&inst_dir)? {
            let rd = std::fs::read_dir(&run_dir).map_err(Error::io(format!("reading {}", run_dir.display())))?;
            let mut files: Vec<(usize, usize, PathBuf)> =
                rd.flatten().filter_map(|e| parse_name(&e.file_name().to_string_lossy()).map(|(s, u)| (s, u, e.path()))).collect();
            files.sort();
            for (step, uav, file) in files {
                let inst = Instance::load(&file)?;
                let g = geometry(&inst);
                let id = format!("{source}/{run}/step{step:05}_uav{uav}");
                if !plain_field(&id) {
                    return Err(bad(&file, "path", "a comma, quote or newline in the path cannot be written to the index"));
                }
                let entry = Entry {
                    id,
                    source: source.clone(),
                    run: run.clone(),
                    step,
                    uav,
                    segments: inst.params.horizon.segments,
                    category: categorize(&inst, step, &g),
                    min_neighbour_m: g.min_neighbour_m,
                    min_obstacle_clearance_m: g.min_obstacle_clearance_m,
                    target_distance_m: g.target_distance_m,
                };
                out.push((entry, file));
            }
        }
    }
    if out.is_empty() {
        return Err(bad(dumps, "--dumps", "no dumped instances found (expected DUMPS/<experiment>/instances/<run>/stepSSSSS_uavI.json)"));
    }
    Ok(out)
}

/// At most `max` entries of each (category, M) group, evenly spread over the group in id
/// order (so a long flight does not crowd out the rare categories); all of them without `max`.
pub fn thin(entries: Vec<(Entry, PathBuf)>, max: Option<usize>) -> Vec<(Entry, PathBuf)> {
    let Some(max) = max else { return entries };
    let mut groups: BTreeMap<(Category, usize), Vec<(Entry, PathBuf)>> = BTreeMap::new();
    for e in entries {
        groups.entry((e.0.category, e.0.segments)).or_default().push(e);
    }
    let mut out: Vec<(Entry, PathBuf)> = Vec::new();
    for (_, g) in groups {
        let n = g.len();
        let keep = n.min(max);
        let picks: std::collections::BTreeSet<usize> =
            (0..keep).map(|k| if keep == 1 { n / 2 } else { k * (n - 1) / (keep - 1) }).collect();
        out.extend(g.into_iter().enumerate().filter(|(k, _)| picks.contains(k)).map(|(_, e)| e));
    }
    out.sort_by(|a, b| a.0.id.cmp(&b.0.id));
    out
}

/// Writes the set folder `out` (all-or-nothing): the instance files, `index.csv`, manifest.
pub fn write(out: &Path, entries: &[(Entry, PathBuf)], dumps: &Path) -> Result<()> {
    crate::results::paths::check_out_dir("--out", out)?;
    let stage = crate::results::staging::Staging::begin(out, None)?;
    for (e, file) in entries {
        let bytes = std::fs::read(file).map_err(Error::io(format!("reading {}", file.display())))?;
        crate::results::output::write_file(&stage.path().join(format!("{}.json", e.id)), &bytes)?;
    }
    let rows: Vec<Row> = entries.iter().map(|(e, _)| e.row()).collect();
    let mut df = crate::results::tables::frame(&rows)?;
    crate::results::output::write_file(&stage.path().join("index.csv"), &crate::results::tables::csv_bytes(&mut df)?)?;
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for (e, _) in entries {
        *counts.entry(format!("{} M={}", e.category.tag(), e.segments)).or_default() += 1;
    }
    let manifest = serde_json::json!({
        "kind": "solver instance set",
        "dumps": dumps.display().to_string(),
        "instances": entries.len(),
        "by_category_and_segments": counts,
        "provenance": super::provenance(),
    });
    stage.commit(&manifest)
}

/// A loaded set: entries with their instances, in index order.
#[derive(Debug, Clone)]
pub struct InstanceSet {
    pub dir: PathBuf,
    pub entries: Vec<Entry>,
    pub instances: Vec<Instance>,
}

impl InstanceSet {
    /// Reads `dir/index.csv` and every instance it lists, after verifying the set's manifest.
    pub fn load(dir: &Path) -> Result<Self> {
        crate::results::manifest::verify(dir).map_err(|e| bad(dir, "--instances", format!("not a complete instance set: {e}")))?;
        let index = CsvFile::read(&dir.join("index.csv"), &["instance", "source", "run", "step", "uav", "segments", "category"])?;
        let mut entries = Vec::new();
        let mut instances = Vec::new();
        for r in index.records() {
            let id = r.str("instance")?.to_string();
            let tag = r.str("category")?;
            let category = Category::from_tag(tag).ok_or_else(|| bad(&index.path, "category", format!("unknown category `{tag}`")))?;
            let inst = Instance::load(&dir.join(format!("{id}.json")))?;
            let count =
                |col: &str| -> Result<usize> { usize::try_from(r.i64(col)?).map_err(|_| bad(&index.path, col, "expected a count ≥ 0")) };
            entries.push(Entry {
                id,
                source: r.str("source")?.to_string(),
                run: r.str("run")?.to_string(),
                step: count("step")?,
                uav: count("uav")?,
                segments: count("segments")?,
                category,
                min_neighbour_m: r.f64("min_neighbour_m")?,
                min_obstacle_clearance_m: r.f64("min_obstacle_clearance_m")?,
                target_distance_m: r.f64("target_distance_m")?,
            });
            instances.push(inst);
        }
        if entries.is_empty() {
            return Err(bad(&index.path, "index", "the set lists no instance"));
        }
        Ok(Self { dir: dir.to_path_buf(), entries, instances })
    }

    /// The first `n` instances of every (category, M) group, for a quick run.
    pub fn limit_per_group(&mut self, n: usize) {
        let mut seen: BTreeMap<(Category, usize), usize> = BTreeMap::new();
        self.retain(|e| {
            let c = seen.entry((e.category, e.segments)).or_default();
            *c += 1;
            *c <= n
        });
    }

    /// Keeps the instances whose entry passes `keep` (called once per entry, in order).
    pub fn retain(&mut self, mut keep: impl FnMut(&Entry) -> bool) {
        let flags: Vec<bool> = self.entries.iter().map(&mut keep).collect();
        let mut k = flags.iter();
        self.entries.retain(|_| *k.next().unwrap_or(&false));
        let mut k = flags.iter();
        self.instances.retain(|_| *k.next().unwrap_or(&false));
    }
}
