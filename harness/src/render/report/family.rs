//! The verdict of an experiment flown over a scenario family: every claim of the matching
//! single-flight verdict evaluated on each instance ("holds on k of n instances"), the sweep's
//! headline ratios and the paired comparisons with their intervals, the outcome rates with
//! Wilson intervals, and Table 2's columns as medians with bootstrap intervals.
//!
//! It reads only the results folder: `summary.csv` (one row per run, with `family` and
//! `instance`), `outcomes.csv` and `paired.csv` (written beside it by the run, see
//! [`crate::results::stats`]), so the report says what the tables hold.

use super::claims::{self, note, Claim, Verdict};
use super::data::SummaryTable;
use crate::columns::summary as S;
use crate::results::stats::bootstrap::median_interval;
use crate::results::stats::wilson::wilson_interval;
use crate::results::stats::Settings;
use crate::results::tables::fmt_num;
use polars::prelude::*;
use sim::outcome::Outcome;
use std::path::Path;

/// A single-flight verdict a family experiment re-evaluates per instance, on the rows of one
/// planner (the single flight flew only DNMPC) or of all.
type Base = (&'static str, Option<&'static str>);

/// The single-flight verdicts whose claims a family experiment re-evaluates per instance, and
/// the summary columns whose ratio between the sweep's last and first value it reports.
const BASES: &[(&str, &[Base], &[&str])] = &[
    ("family_paper_layouts", &[("paper_3uav", Some("dnmpc")), ("table2", None)], &[]),
    ("family_table2_ipopt", &[("table2", None)], &[]),
    ("family_sweep_m", &[("sweep_m", Some("dnmpc"))], &[S::ACCUMULATED_TRAJECTORY_COST.name, S::AVG_STEP_TIME_S.name]),
    ("family_sweep_beta2", &[("sweep_beta2", Some("dnmpc"))], &[S::J_FORM.name, S::J_TGT.name]),
    ("family_comm_delay", &[("comm_delay", Some("dnmpc"))], &[S::AVG_TRAJECTORY_COST.name, S::T_FINAL_S.name]),
    ("family_disturbance", &[("disturbance", Some("dnmpc"))], &[]),
    ("family_hybrid_astar", &[("hybrid_astar_planar", None)], &[]),
];

/// The metrics of the Table-2 style distribution table: (column, heading).
const TABLE: &[(&str, &str)] = &[
    (S::AVG_TRAJECTORY_COST.name, "avg trajectory cost (broadcasts)"),
    (S::AVG_JOINT_PLAN_COST.name, "avg trajectory cost (joint plan)"),
    (S::MIN_INTER_UAV_DISTANCE.name, "min inter-UAV (m)"),
    (S::MIN_OBSTACLE_DISTANCE.name, "min obstacle axis (m)"),
    (S::T_FINAL_S.name, "t_final (s)"),
    (S::MEDIAN_STEP_TIME_S.name, "median step time per UAV (s)"),
];

/// The family verdict of experiment `name`, if its summary holds a family.
pub fn verdict(name: &str, t: &SummaryTable, dir: &Path, sweep_column: Option<&str>) -> Option<Verdict> {
    let family = t.strs(S::FAMILY.name).into_iter().find(|f| !f.is_empty())?;
    let settings = Settings::default();
    let by_instance = instances(t, sweep_column);
    let n = by_instance.len();
    let (bases, ratios) = BASES.iter().find(|b| b.0 == name).map(|b| (b.1, b.2)).unwrap_or((&[], &[]));
    let mut out = Verdict {
        paper: format!(
            "{} instances of the `{family}` family. Each claim of the single flight{} is evaluated on every instance; rates carry Wilson {}% intervals, medians and paired ratios seeded percentile-bootstrap {}% intervals ({} resamples), paired tests are Wilcoxon signed-rank.",
            n,
            if bases.is_empty() { String::new() } else { format!(" ({})", bases.iter().map(|b| b.0).collect::<Vec<_>>().join(", ")) },
            pct(settings.confidence),
            pct(settings.confidence),
            settings.bootstrap_resamples
        ),
        comparison: String::new(),
        claims: Vec::new(),
    };
    out.comparison += &outcome_table(&dir.join("outcomes.csv"));
    out.comparison += &distribution_table(t, &settings);
    for (base, planner) in bases.iter() {
        let per: Vec<Vec<Claim>> = by_instance
            .iter()
            .filter_map(|sub| match planner {
                Some(p) => only(sub, p),
                None => Some(SummaryTable { df: sub.df.clone() }),
            })
            .map(|sub| claims::verdict(base, &sub, &|_| None).claims)
            .collect();
        out.claims.extend(count_claims(base, &per, &settings));
    }
    if let Some(col) = sweep_column {
        for c in ratios {
            out.claims.push(sweep_ratio(&by_instance, col, c, &settings));
        }
    }
    let paired = paired_rows(&dir.join("paired.csv"));
    out.comparison += &paired_table(&paired);
    out.claims.extend(cnmpc_claims(&paired));
    Some(out)
}

fn pct(c: f64) -> String {
    fmt_num((100.0 * c).round())
}

/// The summary split into one table per instance, rows in sweep order (stable, so planners
/// keep their experiment order within a sweep value).
fn instances(t: &SummaryTable, sweep_column: Option<&str>) -> Vec<SummaryTable> {
    let inst = t.strs(S::INSTANCE.name);
    let x = sweep_column.map(|c| t.f64s(c)).unwrap_or_else(|| vec![0.0; t.height()]);
    let mut keys: Vec<String> = inst.clone();
    keys.sort_by_key(|k| k.parse::<i64>().unwrap_or(i64::MAX));
    keys.dedup();
    keys.iter()
        .filter_map(|k| {
            let mut idx: Vec<u32> = (0..t.height()).filter(|&r| &inst[r] == k).map(|r| r as u32).collect();
            idx.sort_by(|a, b| x[*a as usize].total_cmp(&x[*b as usize]));
            let df = t.df.take(&IdxCa::from_vec("idx".into(), idx)).ok()?;
            Some(SummaryTable { df })
        })
        .collect()
}

/// The rows of `planner` in `t` (`None` if it has none).
fn only(t: &SummaryTable, planner: &str) -> Option<SummaryTable> {
    let idx: Vec<u32> = t.strs(S::PLANNER.name).iter().enumerate().filter(|(_, p)| *p == planner).map(|(r, _)| r as u32).collect();
    if idx.is_empty() {
        return None;
    }
    t.df.take(&IdxCa::from_vec("idx".into(), idx)).ok().map(|df| SummaryTable { df })
}

/// The statement of a claim: its text up to the verdict word.
fn statement(text: &str) -> &str {
    [": yes", ": no"].iter().filter_map(|w| text.find(w)).min().map_or(text, |k| &text[..k])
}

/// "holds on k of n instances (rate [Wilson interval])" for every checkable claim of `base`,
/// and the median over the instances of the number the claim rests on, with its bootstrap
/// interval.
fn count_claims(base: &str, per: &[Vec<Claim>], s: &Settings) -> Vec<Claim> {
    let len = per.iter().map(Vec::len).max().unwrap_or(0);
    (0..len)
        .filter_map(|j| {
            let flags: Vec<bool> = per.iter().filter_map(|c| c.get(j).and_then(|c| c.holds)).collect();
            let first = per.iter().find_map(|c| c.get(j))?;
            (!flags.is_empty()).then(|| {
                let k = flags.iter().filter(|f| **f).count();
                let not = per.len() - flags.len();
                let (lo, hi) = wilson_interval(k as u64, flags.len() as u64, s.confidence);
                let measure = first.measure.as_ref().map(|m| {
                    let v: Vec<f64> = per
                        .iter()
                        .filter_map(|c| c.get(j).and_then(|c| c.measure.as_ref()).map(|m| m.value))
                        .filter(|v| v.is_finite())
                        .collect();
                    if v.is_empty() {
                        return format!("; {}: not measured", m.name);
                    }
                    let (med, mlo, mhi) = median_interval(&v, s.bootstrap_resamples, s.confidence, s.bootstrap_seed);
                    format!("; median {} {} [{}, {}] over {}", m.name, fmt_num(med), fmt_num(mlo), fmt_num(mhi), v.len())
                });
                note(format!(
                    "[{base}] {}: holds on {k} of {} instances ({} % [{}, {}]){}{}.",
                    statement(&first.text),
                    flags.len(),
                    fmt_num(100.0 * k as f64 / flags.len() as f64),
                    fmt_num(100.0 * lo),
                    fmt_num(100.0 * hi),
                    measure.unwrap_or_default(),
                    if not > 0 { format!(" ({not} could not be evaluated)") } else { String::new() }
                ))
            })
        })
        .collect()
}

/// Median over instances of `column` at the sweep's last value divided by its first, per
/// planner, with its bootstrap interval.
fn sweep_ratio(by_instance: &[SummaryTable], sweep: &str, column: &str, s: &Settings) -> Claim {
    let mut per_planner: Vec<(String, Vec<f64>)> = Vec::new();
    for sub in by_instance {
        let (p, x, v) = (sub.strs(S::PLANNER.name), sub.f64s(sweep), sub.f64s(column));
        let mut labels = p.clone();
        labels.dedup();
        for l in labels {
            let rows: Vec<usize> = (0..sub.height()).filter(|&r| p[r] == l && x[r].is_finite()).collect();
            let (Some(&a), Some(&b)) = (rows.first(), rows.last()) else { continue };
            let r = v[b] / v[a];
            if r.is_finite() {
                match per_planner.iter_mut().find(|e| e.0 == l) {
                    Some(e) => e.1.push(r),
                    None => per_planner.push((l, vec![r])),
                }
            }
        }
    }
    let parts: Vec<String> = per_planner
        .iter()
        .map(|(l, r)| {
            let (m, lo, hi) = median_interval(r, s.bootstrap_resamples, s.confidence, s.bootstrap_seed);
            format!("{l} {} [{}, {}] over {} instances", fmt_num(m), fmt_num(lo), fmt_num(hi), r.len())
        })
        .collect();
    note(format!("{column} at the last {sweep} value ÷ at the first, median per instance: {}.", parts.join("; ")))
}

/// Reads a CSV written beside the summary (missing file: no rows).
fn read(path: &Path) -> Option<SummaryTable> {
    path.exists().then(|| SummaryTable::read(path).ok()).flatten()
}

/// Pooled rows of a stats table: those whose every group column says `all`.
fn pooled(t: &SummaryTable, group_columns: &[&str]) -> Vec<usize> {
    let cols: Vec<Vec<String>> = group_columns.iter().filter(|c| t.df.column(c).is_ok()).map(|c| t.strs(c)).collect();
    (0..t.height()).filter(|&r| cols.iter().all(|c| c[r] == crate::results::stats::groups::ALL)).collect()
}

/// Group columns a stats table may have besides its own.
fn group_columns(t: &SummaryTable, own: &[&str]) -> Vec<String> {
    t.df.get_column_names().iter().map(|c| c.to_string()).filter(|c| c != S::PLANNER.name && !own.contains(&c.as_str())).collect()
}

/// Outcome rates per planner over the whole family (pooled rows of outcomes.csv).
fn outcome_table(path: &Path) -> String {
    let Some(t) = read(path) else { return String::new() };
    let groups = group_columns(&t, &crate::results::stats::outcomes::COLUMNS);
    let rows = pooled(&t, &groups.iter().map(String::as_str).collect::<Vec<_>>());
    let (planner, outcome) = (t.strs(S::PLANNER.name), t.strs(S::OUTCOME.name));
    let (runs, count, lo, hi) = (t.f64s("runs"), t.f64s("count"), t.f64s("wilson_low"), t.f64s("wilson_high"));
    let mut labels: Vec<&String> = rows.iter().map(|&r| &planner[r]).collect();
    labels.dedup();
    let mut s = String::from("| planner | runs | success | collision | timeout | solver failure |\n|---|---|---|---|---|---|\n");
    for l in labels {
        let cell = |o: &str| {
            rows.iter()
                .find(|&&r| &planner[r] == l && outcome[r] == o)
                .map(|&r| {
                    format!(
                        "{} ({} % [{}, {}])",
                        count[r],
                        fmt_num(100.0 * count[r] / runs[r]),
                        fmt_num(100.0 * lo[r]),
                        fmt_num(100.0 * hi[r])
                    )
                })
                .unwrap_or_else(|| "–".into())
        };
        let n = rows.iter().find(|&&r| &planner[r] == l).map(|&r| runs[r]).unwrap_or(f64::NAN);
        s += &format!(
            "| {l} | {} | {} | {} | {} | {} |\n",
            fmt_num(n),
            cell(Outcome::Success.as_str()),
            cell(Outcome::Collision.as_str()),
            cell(Outcome::Timeout.as_str()),
            cell(Outcome::SolverFailure.as_str())
        );
    }
    s + "\n"
}

/// Table 2's columns per planner as medians over the family with bootstrap intervals.
fn distribution_table(t: &SummaryTable, s: &Settings) -> String {
    let planner = t.strs(S::PLANNER.name);
    let reached = t.strs(S::REACHED.name);
    let mut labels = planner.clone();
    labels.dedup();
    labels.sort();
    labels.dedup();
    let mut out =
        format!("| planner | {} |\n|---|{}\n", TABLE.iter().map(|c| c.1).collect::<Vec<_>>().join(" | "), "---|".repeat(TABLE.len()));
    for l in &labels {
        let cells: Vec<String> = TABLE
            .iter()
            .map(|(c, _)| {
                let v: Vec<f64> = t
                    .f64s(c)
                    .into_iter()
                    .enumerate()
                    .filter(|(r, x)| &planner[*r] == l && x.is_finite() && (*c != S::T_FINAL_S.name || reached[*r] == "true"))
                    .map(|(_, x)| x)
                    .collect();
                if v.is_empty() {
                    return "–".into();
                }
                let (m, lo, hi) = median_interval(&v, s.bootstrap_resamples, s.confidence, s.bootstrap_seed);
                format!("{} [{}, {}]", fmt_num(m), fmt_num(lo), fmt_num(hi))
            })
            .collect();
        out += &format!("| {l} | {} |\n", cells.join(" | "));
    }
    out + "\n(median over the instances [bootstrap interval]; t_final over the runs that reached.)\n\n"
}

/// A pooled row of paired.csv.
#[derive(Debug, Clone)]
struct Paired {
    a: String,
    b: String,
    metric: String,
    better: String,
    n: f64,
    ratio: f64,
    lo: f64,
    hi: f64,
    share_a: f64,
    ties: f64,
    p: f64,
}

impl Paired {
    /// The same comparison read as B against A.
    fn swapped(&self) -> Self {
        Self {
            a: self.b.clone(),
            b: self.a.clone(),
            ratio: 1.0 / self.ratio,
            lo: 1.0 / self.hi,
            hi: 1.0 / self.lo,
            share_a: 1.0 - self.share_a - self.ties,
            ..self.clone()
        }
    }
}

fn paired_rows(path: &Path) -> Vec<Paired> {
    let Some(t) = read(path) else { return Vec::new() };
    let groups = group_columns(&t, &crate::results::stats::paired::COLUMNS);
    let rows = pooled(&t, &groups.iter().map(String::as_str).collect::<Vec<_>>());
    let (a, b, m, better) = (t.strs("planner_a"), t.strs("planner_b"), t.strs("metric"), t.strs("better"));
    let (n, r, lo, hi) = (t.f64s("n_pairs"), t.f64s("median_ratio"), t.f64s("ratio_ci_low"), t.f64s("ratio_ci_high"));
    let (share, ties, p) = (t.f64s("share_a_better"), t.f64s("share_ties"), t.f64s("wilcoxon_p"));
    rows.iter()
        .map(|&k| Paired {
            a: a[k].clone(),
            b: b[k].clone(),
            metric: m[k].clone(),
            better: better[k].clone(),
            n: n[k],
            ratio: r[k],
            lo: lo[k],
            hi: hi[k],
            share_a: share[k],
            ties: ties[k],
            p: p[k],
        })
        .collect()
}

/// Every planner pair and headline metric over the whole family.
fn paired_table(rows: &[Paired]) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "| A | B | metric | better | pairs | median ratio A/B [interval] | A better on | Wilcoxon p |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {} | {} | {} | {} [{}, {}] | {} | {} |\n",
            r.a,
            r.b,
            r.metric,
            r.better,
            fmt_num(r.n),
            fmt_num(r.ratio),
            fmt_num(r.lo),
            fmt_num(r.hi),
            fmt_num((r.share_a * r.n).round()),
            fmt_num(r.p)
        );
    }
    s + "\n"
}

/// Table 2's "CNMPC ≤ DNMPC" on both readings of the cost, over the family.
fn cnmpc_claims(rows: &[Paired]) -> Vec<Claim> {
    [S::AVG_TRAJECTORY_COST.name, S::AVG_JOINT_PLAN_COST.name]
        .iter()
        .filter_map(|metric| {
            let r = rows.iter().filter(|r| &r.metric == metric).find_map(|r| match (r.a.as_str(), r.b.as_str()) {
                ("cnmpc", "dnmpc") => Some(r.clone()),
                ("dnmpc", "cnmpc") => Some(r.swapped()),
                _ => None,
            })?;
            Some(note(format!(
                "CNMPC cost ≤ DNMPC cost, {metric}: CNMPC lower on {} of {} instances; median ratio CNMPC/DNMPC {} [{}, {}]; Wilcoxon p = {}.",
                fmt_num((r.share_a * r.n).round()),
                fmt_num(r.n),
                fmt_num(r.ratio),
                fmt_num(r.lo),
                fmt_num(r.hi),
                fmt_num(r.p)
            )))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two instances; CNMPC is cheaper than DNMPC on instance 0 only, DNMPC keeps ξ_pr on both.
    const SUMMARY: &str = "planner,family,instance,reached,t_final_s,avg_trajectory_cost,avg_joint_plan_cost,avg_step_time_s,min_inter_uav_distance,min_obstacle_distance,rms_formation_error,control_effort,complexity\n\
dnmpc,paper_layouts,0,true,22.5,1.42,1.42,8e-5,0.55,0.48,0.23,1.8,4913\n\
cnmpc,paper_layouts,0,true,22.0,1.40,1.39,1e-3,0.60,0.48,0.20,1.7,1e5\n\
dnmpc,paper_layouts,1,true,23.0,1.45,1.45,9e-5,0.36,0.47,0.25,1.9,4913\n\
cnmpc,paper_layouts,1,false,40.0,1.50,1.51,1e-3,0.61,0.48,0.21,1.6,1e5\n";

    #[test]
    fn each_claim_is_counted_over_the_instances_on_the_planner_the_single_flight_flew() {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("summary.csv"), SUMMARY).unwrap();
        let t = SummaryTable::read(&d.path().join("summary.csv")).unwrap();
        let v = verdict("family_paper_layouts", &t, d.path(), None).expect("a family verdict");
        let text: Vec<String> = v.claims.iter().map(|c| c.text.clone()).collect();
        let has = |s: &str| text.iter().any(|c| c.contains(s));
        assert!(has("[table2] CNMPC cost ≤ DNMPC cost: holds on 1 of 2 instances"), "{text:#?}");
        // The rate carries its Wilson interval, the claim's number its median over instances.
        let (lo, hi) = wilson_interval(1, 2, 0.95);
        assert!(has(&format!("holds on 1 of 2 instances (50 % [{}, {}])", fmt_num(100.0 * lo), fmt_num(100.0 * hi))), "{text:#?}");
        let median = (1.40 / 1.42 + 1.50 / 1.45) / 2.0;
        assert!(has(&format!("; median CNMPC ÷ DNMPC cost {} [", fmt_num(median))), "{text:#?}");
        assert!(has("] over 2."), "{text:#?}");
        // paper_3uav's claims read DNMPC's rows only: both reach, although CNMPC misses on one.
        assert!(has("[paper_3uav] All UAVs reach their targets: holds on 2 of 2 instances"), "{text:#?}");
        assert!(has("[table2] Every planner reaches the targets: holds on 1 of 2 instances"), "{text:#?}");
        // luis_nlp is not in the experiment: its claims have no verdict and are not counted.
        assert!(!has("luis_nlp has the lowest cost"), "{text:#?}");
        assert!(v.comparison.contains("| cnmpc |") && v.comparison.contains("| dnmpc |"), "{}", v.comparison);
    }

    #[test]
    fn a_summary_without_a_family_gets_no_family_verdict() {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("summary.csv"), "planner,reached\ndnmpc,true\n").unwrap();
        let t = SummaryTable::read(&d.path().join("summary.csv")).unwrap();
        assert!(verdict("paper_3uav", &t, d.path(), None).is_none());
    }
}
