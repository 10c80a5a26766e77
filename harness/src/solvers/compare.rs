//! The comparison of backends on one instance set: per instance, each backend's objective
//! relative to the best any backend found (flagged above the configured tolerance); per
//! group of instances (all, each category, each M) and backend, success rate, objective gaps,
//! iterations, evaluations and solve times with their shifted geometric means
//! ([`super::stats`]); and the performance profile of solve time
//! ([`crate::render::figures::performance_profile`]). Rows of peers outside Rust (same CSV columns,
//! [`super::record`]) are merged in like any backend's.

use super::config::Config;
use super::instance_set::{Entry, InstanceSet};
use super::record::SolveRecord;
use super::solve::median;
use super::stats::{relative_gap, relative_to_best, shifted_geometric_mean, worse};
use crate::error::{Error, Result};
use crate::render::figures::performance_profile::{self, ProfileInput};
use crate::results::output::write_file;
use crate::results::tables::{fmt_num, markdown};
use planners::cost::Need;
use planners::nlp::objective::{evaluate, Workspace};
use planners::nlp::Instance;
use sim::cell::{Cell, Row};
use std::collections::BTreeMap;
use std::path::Path;

/// A group of instances the summary reports on.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub enum Group {
    All,
    Category(super::category::Category),
    Segments(usize),
}

impl Group {
    pub fn name(&self) -> String {
        match self {
            Group::All => "all".into(),
            Group::Category(c) => c.tag().into(),
            Group::Segments(m) => format!("M={m}"),
        }
    }

    fn contains(&self, e: &Entry) -> bool {
        match self {
            Group::All => true,
            Group::Category(c) => e.category == *c,
            Group::Segments(m) => e.segments == *m,
        }
    }
}

/// The rows of every backend on every instance, in set order, and the best objective found.
///
/// Every row's point x is re-evaluated with the Rust objective ([`evaluate`]), and the gaps
/// compare those values: one yardstick for every backend, whatever code computed its own
/// `objective` column. For a peer the difference between its own value and ours at its own
/// point is the same-problem check (`objective_mismatch`).
#[derive(Debug, Clone)]
pub struct Table {
    /// Backend labels in first-seen order (the first is the reference of the time ratios).
    pub backends: Vec<String>,
    /// `cells[p][b]`: backend b's row on instance p, `None` if it has none.
    pub cells: Vec<Vec<Option<SolveRecord>>>,
    /// `evaluated[p][b]`: the Rust objective at that row's x (NaN without a row or a point of
    /// the instance's dimension).
    pub evaluated: Vec<Vec<f64>>,
    /// The smallest evaluated objective on each instance.
    pub best: Vec<f64>,
}

/// The Rust objective of eq. (23) at `x` (NaN if x does not fit the instance).
pub fn objective_at(inst: &Instance, x: &[f64]) -> f64 {
    if x.len() != inst.params.dim() || x.iter().any(|v| !v.is_finite()) {
        return f64::NAN;
    }
    evaluate(inst, x, Need::Value, &mut Workspace::for_instance(inst))
}

impl Table {
    /// Arranges `rows` over the set's instances. A row for an instance the set does not hold,
    /// or two rows of one backend for one instance, are input errors naming `source`.
    pub fn new(set: &[Entry], instances: &[Instance], rows: Vec<SolveRecord>, source: &str) -> Result<Self> {
        let index: BTreeMap<&str, usize> = set.iter().enumerate().map(|(k, e)| (e.id.as_str(), k)).collect();
        let mut backends: Vec<String> = Vec::new();
        for r in &rows {
            if !backends.contains(&r.backend) {
                backends.push(r.backend.clone());
            }
        }
        let mut cells: Vec<Vec<Option<SolveRecord>>> = vec![vec![None; backends.len()]; set.len()];
        for r in rows {
            let p = *index.get(r.instance.as_str()).ok_or_else(|| {
                Error::Run(format!("{source}: instance `{}` (backend {}) is not in the instance set", r.instance, r.backend))
            })?;
            let b = backends.iter().position(|x| *x == r.backend).expect("listed above");
            if cells[p][b].is_some() {
                return Err(Error::Run(format!("{source}: two rows of backend {} for instance `{}`", r.backend, r.instance)));
            }
            cells[p][b] = Some(r);
        }
        let evaluated: Vec<Vec<f64>> = cells
            .iter()
            .zip(instances)
            .map(|(row, inst)| row.iter().map(|r| r.as_ref().map_or(f64::NAN, |r| objective_at(inst, &r.x))).collect())
            .collect();
        let best = evaluated.iter().map(|row| row.iter().copied().filter(|f| f.is_finite()).fold(f64::INFINITY, f64::min)).collect();
        Ok(Self { backends, cells, evaluated, best })
    }

    /// Backend b's relative gap on instance p (NaN without a finite objective).
    pub fn gap(&self, p: usize, b: usize) -> f64 {
        relative_gap(self.evaluated[p][b], self.best[p])
    }

    /// Whether backend b solved instance p: it reported success ([`SolveRecord::success`]) and
    /// its point is within `tolerance` (relative) of the best objective any backend found.
    ///
    /// Why both: a solve time only means something at an equal result. A backend that stops
    /// early and reports `converged` 86 % above the optimum (OpEn's PANOC on some cold starts)
    /// would otherwise win on time; as in qpbenchmark, such a solve is a failure and counts at
    /// the time limit.
    pub fn solved(&self, p: usize, b: usize, tolerance: f64) -> bool {
        self.cells[p][b].as_ref().is_some_and(|r| r.success()) && !worse(self.gap(p, b), tolerance)
    }

    /// |own objective − Rust objective| / |Rust objective| at backend b's point on instance p.
    pub fn mismatch(&self, p: usize, b: usize) -> f64 {
        let e = self.evaluated[p][b];
        self.cells[p][b].as_ref().map_or(f64::NAN, |r| (r.objective - e).abs() / e.abs().max(f64::EPSILON))
    }
}

/// One summary line: a backend on a group of instances.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryLine {
    pub group: String,
    pub backend: String,
    pub instances: usize,
    /// Instances where the backend reported success ([`SolveRecord::success`]).
    pub reported: usize,
    /// Instances it solved ([`Table::solved`]): reported success at the best objective.
    pub successes: usize,
    /// Instances whose objective is more than the gap tolerance above the best (or missing).
    pub worse: usize,
    pub max_gap: f64,
    /// Largest [`Table::mismatch`] over the group (0 for the Rust backends).
    pub max_objective_mismatch: f64,
    pub median_iterations: f64,
    pub median_evaluations: f64,
    pub median_time_s: f64,
    /// (shift, shifted geometric mean of the time in s, that mean / the group's best mean).
    pub shm: Vec<(f64, f64, f64)>,
    /// Median over instances both solved of time / the reference backend's time.
    pub median_ratio_vs_ref: f64,
}

/// The summary of `table` over every group present in `set`.
pub fn summarize(set: &[Entry], table: &Table, config: &Config) -> Vec<SummaryLine> {
    let mut groups = vec![Group::All];
    for c in super::category::Category::ALL {
        if set.iter().any(|e| e.category == c) {
            groups.push(Group::Category(c));
        }
    }
    let mut ms: Vec<usize> = set.iter().map(|e| e.segments).collect();
    ms.sort();
    ms.dedup();
    groups.extend(ms.into_iter().map(Group::Segments));
    let mut out = Vec::new();
    for g in &groups {
        let ps: Vec<usize> = (0..set.len()).filter(|&p| g.contains(&set[p])).collect();
        let mut lines: Vec<SummaryLine> = Vec::new();
        for (b, label) in table.backends.iter().enumerate() {
            let rows: Vec<Option<&SolveRecord>> = ps.iter().map(|&p| table.cells[p][b].as_ref()).collect();
            let solved = |p: usize| table.solved(p, b, config.gap_tolerance);
            let times: Vec<f64> =
                ps.iter().zip(&rows).map(|(&p, r)| if solved(p) { r.expect("solved").solve_time_s } else { config.time_limit_s }).collect();
            let gaps: Vec<f64> = ps.iter().map(|&p| table.gap(p, b)).collect();
            let med = |f: &dyn Fn(&SolveRecord) -> f64| {
                median(&mut rows.iter().flatten().map(|r| f(r)).filter(|v| *v >= 0.0).collect::<Vec<_>>())
            };
            let mut ratios: Vec<f64> = ps
                .iter()
                .filter_map(|&p| match (&table.cells[p][0], &table.cells[p][b]) {
                    (Some(r0), Some(r)) if table.solved(p, 0, config.gap_tolerance) && solved(p) => Some(r.solve_time_s / r0.solve_time_s),
                    _ => None,
                })
                .collect();
            lines.push(SummaryLine {
                group: g.name(),
                backend: label.clone(),
                instances: ps.len(),
                reported: rows.iter().filter(|r| r.is_some_and(|r| r.success())).count(),
                successes: ps.iter().filter(|&&p| solved(p)).count(),
                worse: gaps.iter().filter(|x| worse(**x, config.gap_tolerance)).count(),
                max_gap: gaps.iter().copied().filter(|x| x.is_finite()).fold(0.0, f64::max),
                max_objective_mismatch: ps.iter().map(|&p| table.mismatch(p, b)).filter(|x| x.is_finite()).fold(0.0, f64::max),
                median_iterations: med(&|r| r.iterations as f64),
                median_evaluations: med(&|r| r.evaluations as f64),
                median_time_s: med(&|r| r.solve_time_s),
                shm: config.shifts_s.iter().map(|&sh| (sh, shifted_geometric_mean(&times, sh).unwrap_or(f64::NAN), f64::NAN)).collect(),
                median_ratio_vs_ref: median(&mut ratios),
            });
        }
        for k in 0..config.shifts_s.len() {
            let means: Vec<f64> = lines.iter().map(|l| l.shm[k].1).collect();
            for (l, r) in lines.iter_mut().zip(relative_to_best(&means)) {
                l.shm[k].2 = r;
            }
        }
        out.extend(lines);
    }
    out
}

/// A shift in a column name: `sh10s`, `sh100us`.
fn shift_name(sh: f64) -> String {
    let (v, unit) = if sh >= 1.0 {
        (sh, "s")
    } else if sh >= 1e-3 {
        (sh * 1e3, "ms")
    } else {
        (sh * 1e6, "us")
    };
    format!("sh{}{unit}", (v * 1e3).round() / 1e3).replace('.', "_")
}

impl SummaryLine {
    fn row(&self, reference: &str) -> Row {
        let mut r: Row = vec![
            ("group".into(), Cell::Str(self.group.clone())),
            ("backend".into(), Cell::Str(self.backend.clone())),
            ("instances".into(), Cell::I64(self.instances as i64)),
            ("reported_success_pct".into(), Cell::F64(100.0 * self.reported as f64 / self.instances.max(1) as f64)),
            ("success_pct".into(), Cell::F64(100.0 * self.successes as f64 / self.instances.max(1) as f64)),
            ("worse_than_best".into(), Cell::I64(self.worse as i64)),
            ("max_rel_gap".into(), Cell::F64(self.max_gap)),
            ("max_objective_mismatch".into(), Cell::F64(self.max_objective_mismatch)),
            ("median_iterations".into(), Cell::F64(self.median_iterations)),
            ("median_evaluations".into(), Cell::F64(self.median_evaluations)),
            ("median_time_s".into(), Cell::F64(self.median_time_s)),
        ];
        for (sh, mean, ratio) in &self.shm {
            r.push((format!("shm_time_s_{}", shift_name(*sh)), Cell::F64(*mean)));
            r.push((format!("shm_ratio_{}", shift_name(*sh)), Cell::F64(*ratio)));
        }
        r.push((format!("median_time_ratio_vs_{reference}"), Cell::F64(self.median_ratio_vs_ref)));
        r
    }
}

/// Per instance × backend, with the instance's tags, the best objective and the gap.
fn comparison_rows(set: &[Entry], table: &Table, config: &Config) -> Vec<Row> {
    let mut out = Vec::new();
    for (p, e) in set.iter().enumerate() {
        for (b, label) in table.backends.iter().enumerate() {
            let r = table.cells[p][b].as_ref();
            let gap = table.gap(p, b);
            out.push(vec![
                ("instance".into(), Cell::Str(e.id.clone())),
                ("source".into(), Cell::Str(e.source.clone())),
                ("category".into(), Cell::Str(e.category.tag().into())),
                ("segments".into(), Cell::I64(e.segments as i64)),
                ("backend".into(), Cell::Str(label.clone())),
                ("status".into(), Cell::Str(r.map_or("missing".into(), |r| r.status.clone()))),
                ("objective".into(), Cell::F64(r.map_or(f64::NAN, |r| r.objective))),
                ("objective_rust".into(), Cell::F64(table.evaluated[p][b])),
                ("objective_start".into(), Cell::F64(r.map_or(f64::NAN, |r| r.objective_start))),
                ("best_objective".into(), Cell::F64(table.best[p])),
                ("rel_gap".into(), Cell::F64(gap)),
                ("worse_than_best".into(), Cell::Bool(worse(gap, config.gap_tolerance))),
                ("iterations".into(), Cell::I64(r.map_or(-1, |r| r.iterations))),
                ("evaluations".into(), Cell::I64(r.map_or(-1, |r| r.evaluations))),
                ("solve_time_s".into(), Cell::F64(r.map_or(f64::NAN, |r| r.solve_time_s))),
            ]);
        }
    }
    out
}

/// The markdown summary: what was compared, the table, peers' checks, flagged instances.
fn summary_md(set: &InstanceSet, table: &Table, config: &Config, lines: &[SummaryLine], peers: &[serde_json::Value]) -> String {
    let reference = &table.backends[0];
    let rows: Vec<Row> = lines.iter().map(|l| l.row(reference)).collect();
    let mut repeats: Vec<String> = table.cells.iter().flatten().flatten().map(|r| r.repeats.to_string()).collect();
    repeats.sort();
    repeats.dedup();
    let mut md = format!(
        "# Solver comparison\n\n{}\n\n{} instances from `{}`, {} backends; each solve repeated {} times \
         (median time; the solve call alone). A success (`success_pct`) is a reported success (`converged`, or the native solver's `stagnated`; `reported_success_pct`) \
         with a finite objective within the gap tolerance of the best any backend found: only such solves count with their time. \
         Every returned point is re-evaluated with the Rust objective (`objective_rust` in comparison.csv) \
         and gaps compare those values; `max_objective_mismatch` is the largest relative difference between a backend's own \
         objective and the Rust one at its point (the same-problem check for peers). \
         `worse_than_best` counts instances whose objective exceeds the best any backend found by more than {} \
         (relative), or that have none. `shm_*`: shifted geometric mean of the solve time (qpbenchmark's definition, \
         other solves counted at {} s), `shm_ratio_*` divided by the group's best backend; sh = 10 s is qpbenchmark's \
         shift for times. `median_time_ratio_vs_{reference}`: median over instances both solved of time / {reference}'s. \
         Load average at the start: {}.\n\n",
        config.description,
        set.entries.len(),
        set.dir.display(),
        table.backends.len(),
        repeats.join(" or "),
        config.gap_tolerance,
        config.time_limit_s,
        super::load_average(),
    );
    md += &markdown(&rows, &[]);
    if !peers.is_empty() {
        md += "\n## Peers outside Rust\n\n";
        for p in peers {
            md += &format!("- `{}`\n", serde_json::to_string(p).unwrap_or_default());
        }
    }
    let mut flagged = Vec::new();
    for (p, e) in set.entries.iter().enumerate() {
        for (b, label) in table.backends.iter().enumerate() {
            let gap = table.gap(p, b);
            if worse(gap, config.gap_tolerance) {
                let status = table.cells[p][b].as_ref().map_or("missing", |r| r.status.as_str()).to_string();
                flagged.push(format!("| {} | {} | {label} | {status} | {} |", e.id, e.category.tag(), fmt_num(gap)));
            }
        }
    }
    md += &format!("\n## Instances where a backend is worse than the best by more than {}\n\n", config.gap_tolerance);
    if flagged.is_empty() {
        md += "None.\n";
    } else {
        md += &format!("{} (instance, backend) pairs; see comparison.csv for all.\n\n", flagged.len());
        md += "| instance | category | backend | status | rel_gap |\n|---|---|---|---|---|\n";
        for f in flagged.iter().take(100) {
            md += f;
            md += "\n";
        }
        if flagged.len() > 100 {
            md += &format!("| … {} more | | | | |\n", flagged.len() - 100);
        }
    }
    md
}

/// Writes into `dir` (a staging folder): runs.csv (every row as given), comparison.csv,
/// summary.csv, summary.md and performance_profile.{png,svg}. Returns the summary lines.
pub fn write(
    dir: &Path,
    set: &InstanceSet,
    rows: Vec<SolveRecord>,
    config: &Config,
    peers: &[serde_json::Value],
) -> Result<Vec<SummaryLine>> {
    write_file(&dir.join("runs.csv"), &super::record::csv(&rows)?)?;
    let table = Table::new(&set.entries, &set.instances, rows, "runs")?;
    if table.backends.is_empty() {
        return Err(Error::Run("no solve rows to compare".into()));
    }
    let lines = summarize(&set.entries, &table, config);
    let mut df = crate::results::tables::frame(&comparison_rows(&set.entries, &table, config))?;
    write_file(&dir.join("comparison.csv"), &crate::results::tables::csv_bytes(&mut df)?)?;
    let srows: Vec<Row> = lines.iter().map(|l| l.row(&table.backends[0])).collect();
    let mut df = crate::results::tables::frame(&srows)?;
    write_file(&dir.join("summary.csv"), &crate::results::tables::csv_bytes(&mut df)?)?;
    write_file(&dir.join("summary.md"), summary_md(set, &table, config, &lines, peers).as_bytes())?;
    let inputs: Vec<ProfileInput> = table
        .backends
        .iter()
        .enumerate()
        .map(|(b, label)| ProfileInput {
            label: label.clone(),
            values: (0..table.cells.len())
                .map(|p| table.cells[p][b].as_ref().filter(|_| table.solved(p, b, config.gap_tolerance)).map(|r| r.solve_time_s))
                .collect(),
        })
        .collect();
    let title = format!("Performance profile of solve time, {} DNMPC instances (eq. 23)", set.entries.len());
    performance_profile::draw(&dir.join("performance_profile"), &title, "solve time", &inputs)?;
    Ok(lines)
}
