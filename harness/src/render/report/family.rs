//! The verdict of an experiment flown over a scenario family: every claim of the matching
//! single-flight verdict evaluated on each instance ("holds on k of n layouts"), the outcome
//! rates, the safety sensitivity, Table 2's columns as medians with bootstrap intervals, and
//! the paired comparisons of the planners.
//!
//! Every table is computed from the folder's `summary.csv` with the functions that write
//! `outcomes.csv` and `paired.csv` ([`crate::results::stats`]), with the same settings and
//! seed, so the report and those files hold the same numbers. The rules a referee signs:
//!
//! - **Design.** A family whose every member was flown is a census: a share is exact and
//!   gets no sampling interval. Otherwise the section names the population its intervals
//!   describe (the finite family's members, or the generator's draws).
//! - **Rates over several groups.** A rate pooled over sweep values pools correlated runs of
//!   one instance: its interval is the cluster bootstrap over the instances; per-value rates
//!   (one run per instance) keep Wilson's.
//! - **Comparable runs.** A cost, time-to-goal or effort comparison reads first the pairs
//!   where both planners arrived, with their number, then all pairs, with how many runs of
//!   each side did not arrive or failed.
//! - **One orientation.** Every ratio is the later planner over the earlier (the reference).

use super::claims::{self, note, Claim, FamilyClaim, Pair, Verdict};
use super::data::{fmt_num, SummaryTable, NO_DATA};
use super::safety_table;
use super::words::{signed_rank_words, too_few_pairs, words, PAIRED_READING};
use crate::columns::summary as S;
use crate::results::stats::bootstrap::median_interval;
use crate::results::stats::groups::{groups, number, text, value, Layout, ALL};
use crate::results::stats::outcomes::{self, outcome_rows};
use crate::results::stats::paired::{self, keyed, paired_rows, planner_pairs, values, Reading, HEADLINE};
use crate::results::stats::wilson::wilson_interval;
use crate::results::stats::Settings;
use polars::prelude::*;
use sim::cell::Row;
use sim::outcome::Outcome;

/// A single-flight verdict a family experiment re-evaluates per instance, on the rows of one
/// planner (the single flight flew only DNMPC) or of all.
type Base = (&'static str, Option<&'static str>);

/// The single-flight verdicts whose claims a family experiment re-evaluates per instance, and
/// the summary columns whose ratio between the sweep's last and first value it reports (those
/// no claim already reports).
const BASES: &[(&str, &[Base], &[&str])] = &[
    ("family_paper_layouts", &[("paper_3uav", Some("dnmpc")), ("table2", None)], &[]),
    ("family_table2_ipopt", &[("table2", None)], &[]),
    ("family_perturbed", &[("table2", None)], &[]),
    ("family_sweep_m", &[("sweep_m", Some("dnmpc"))], &[]),
    ("family_sweep_beta2", &[("sweep_beta2", Some("dnmpc"))], &[]),
    ("family_comm_delay", &[("comm_delay", Some("dnmpc"))], &[S::T_FINAL_S.name]),
    ("family_disturbance", &[("disturbance", Some("dnmpc"))], &[]),
    ("family_hybrid_astar", &[("hybrid_astar_planar", None)], &[]),
];

/// The single-flight experiments a family experiment re-evaluates (for the report's links).
pub fn bases_of(name: &str) -> Vec<&'static str> {
    BASES.iter().find(|b| b.0 == name).map(|b| b.1.iter().map(|x| x.0).collect()).unwrap_or_default()
}

/// The metrics of the Table-2 style distribution table: (column, heading, arrived runs only).
const TABLE: &[(&str, &str, bool)] = &[
    (S::AVG_TRAJECTORY_COST.name, "avg trajectory cost (broadcasts), arrived runs", true),
    (S::AVG_JOINT_PLAN_COST.name, "avg trajectory cost (joint plan), arrived runs", true),
    (S::MIN_INTER_UAV_DISTANCE.name, "min inter-UAV (m)", false),
    (S::MIN_OBSTACLE_DISTANCE.name, "min obstacle axis (m)", false),
    (S::T_FINAL_S.name, "time to goal (s), arrived runs", true),
    (S::COMPUTE_PER_REPLAN_MEAN_S.name, "compute per replan, mean (s)", false),
    (S::COMPUTE_DUTY.name, "compute duty (compute ÷ flight time)", false),
];

/// How the instances of a family experiment were chosen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Design {
    /// Members of the family when it is finite (`paper_layouts`: 48), `None` for a family
    /// drawn without end.
    pub population: Option<usize>,
}

/// What the instances are, for the sentences: their noun and the design's rule.
struct Population {
    noun: &'static str,
    instances: usize,
    census: bool,
    confidence: f64,
}

impl Population {
    /// "41 of 48 layouts (85.42 %, census)" or "14 of 16 layouts (87.50 % [63.98, 96.50])".
    fn share(&self, k: usize, n: usize) -> String {
        if n == 0 {
            return NO_DATA.into();
        }
        let rate = fmt_num(100.0 * k as f64 / n as f64);
        if self.census && n == self.instances {
            format!("{k} of {n} {} ({rate} %, census)", self.noun)
        } else {
            let (lo, hi) = wilson_interval(k as u64, n as u64, self.confidence);
            format!("{k} of {n} {} ({rate} % [{}, {}])", self.noun, fmt_num(100.0 * lo), fmt_num(100.0 * hi))
        }
    }
}

/// The family verdict of experiment `name`, if its summary holds a family.
pub fn verdict(name: &str, t: &SummaryTable, design: &Design, sweep_column: Option<&str>) -> Option<Verdict> {
    let family = t.strs(S::FAMILY.name).into_iter().find(|f| !f.is_empty())?;
    let settings = Settings::default();
    let rows = crate::results::merge::rows_of(&t.df);
    let layout = Layout::of(&rows, sweep_column);
    let by_instance = instances(t, sweep_column);
    let n = by_instance.len();
    let census = design.population == Some(n);
    let pop = Population {
        noun: if family == "paper_layouts" { "layouts" } else { "instances" },
        instances: n,
        census,
        confidence: settings.confidence,
    };
    let (bases, ratios) = BASES.iter().find(|b| b.0 == name).map(|b| (b.1, b.2)).unwrap_or((&[], &[]));
    let mut labels = t.strs(S::PLANNER.name);
    let mut seen = Vec::new();
    labels.retain(|l| {
        let new = !seen.contains(l);
        seen.push(l.clone());
        new
    });
    let sweep_values = sweep_column.map(|c| {
        let mut v: Vec<f64> = t.f64s(c).into_iter().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    });
    let runs_text = match (&sweep_values, sweep_column) {
        (Some(v), Some(c)) if !v.is_empty() => format!(
            "{} runs: {} planner{} × {n} {} × {} values of the {} ({})",
            t.height(),
            labels.len(),
            if labels.len() == 1 { "" } else { "s" },
            pop.noun,
            v.len(),
            words(c),
            super::data::list(v)
        ),
        _ => format!("{} runs: {} planner{} × {n} {}", t.height(), labels.len(), if labels.len() == 1 { "" } else { "s" }, pop.noun),
    };
    let design_text = match (census, design.population) {
        (true, Some(size)) => format!(
            "The {n} {noun} are all {size} members of the `{family}` family: a census, so every share below is exact and has no sampling interval.",
            noun = pop.noun
        ),
        (false, Some(size)) => format!(
            "The {n} {noun} are a seeded draw from the `{family}` family's {size} members; intervals describe those {size}.",
            noun = pop.noun
        ),
        _ => format!("The {} are seeded draws from the `{family}` generator; intervals describe its distribution.", pop.noun),
    };
    let mut out = Verdict {
        paper: format!(
            "{runs_text}. {design_text} Each claim of the single flight{} is evaluated on every instance. {}Medians and paired ratios \
             carry seeded percentile-bootstrap {}% intervals ({} resamples); paired tests are Wilcoxon signed-rank; every ratio is the later \
             planner ÷ the earlier (the reference). {PAIRED_READING}",
            if bases.is_empty() { String::new() } else { format!(" ({})", bases.iter().map(|b| b.0).collect::<Vec<_>>().join(", ")) },
            if census {
                String::new()
            } else {
                format!(
                    "Rates carry Wilson {}% intervals (a rate pooled over several runs per instance: the cluster bootstrap over the instances). ",
                    pct_of(settings.confidence)
                )
            },
            pct_of(settings.confidence),
            settings.bootstrap_resamples
        ),
        ..Verdict::default()
    };
    out.comparison += &outcome_table(&rows, &layout, &settings, &pop, &labels);
    out.comparison += &safety_table::table(t, sweep_column.filter(|c| t.has(c)));
    out.comparison += &distribution_table(t, &labels, &settings, census);
    out.comparison += &paired_table(&rows, &layout, &labels, &settings);
    for (base, planner) in bases.iter() {
        let per: Vec<Vec<Claim>> = by_instance
            .iter()
            .filter_map(|sub| match planner {
                Some(p) => only(sub, p),
                None => Some(SummaryTable { df: sub.df.clone() }),
            })
            .map(|sub| claims::verdict(base, &sub, &|_| None).claims)
            .collect();
        let (claims, family_claims) = count_claims(base, &per, &pop, &rows, &layout, &settings);
        out.claims.extend(claims);
        out.family.extend(family_claims);
    }
    if let Some(col) = sweep_column {
        for c in ratios {
            out.claims.push(sweep_ratio(&by_instance, col, c, &settings, pop.noun));
        }
    }
    Some(out)
}

fn pct_of(c: f64) -> String {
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
pub fn statement(text: &str) -> &str {
    [": yes", ": no"].iter().filter_map(|w| text.find(w)).min().map_or(text, |k| &text[..k])
}

/// The family verdict on every checkable claim of `base`: a claim resting on two planners'
/// ratio as a paired comparison ([`paired_claim`]), any other as "holds on k of n" with the
/// median over the instances of the number it rests on.
fn count_claims(
    base: &'static str,
    per: &[Vec<Claim>],
    pop: &Population,
    rows: &[Row],
    layout: &Layout,
    s: &Settings,
) -> (Vec<Claim>, Vec<FamilyClaim>) {
    let len = per.iter().map(Vec::len).max().unwrap_or(0);
    let mut claims = Vec::new();
    let mut family = Vec::new();
    for j in 0..len {
        let flags: Vec<bool> = per.iter().filter_map(|c| c.get(j).and_then(|c| c.holds)).collect();
        let Some(first) = per.iter().find_map(|c| c.get(j)) else { continue };
        if flags.is_empty() {
            continue;
        }
        if let Some(pair) = first.measure.as_ref().and_then(|m| m.pair) {
            let (text, short) = paired_claim(base, statement(&first.text), &pair, rows, layout, s, pop);
            claims.push(note(text));
            family.push(FamilyClaim { base, index: j, verdict: short });
            continue;
        }
        let k = flags.iter().filter(|f| **f).count();
        let not = per.len() - flags.len();
        let measure = first.measure.as_ref().map(|m| {
            let v: Vec<f64> =
                per.iter().filter_map(|c| c.get(j).and_then(|c| c.measure.as_ref()).map(|m| m.value)).filter(|v| v.is_finite()).collect();
            if v.is_empty() {
                return format!("; {}: {NO_DATA}", m.name);
            }
            let (med, mlo, mhi) = median_interval(&v, s.bootstrap_resamples, s.confidence, s.bootstrap_seed);
            format!("; median {} {} [{}, {}] over {}", m.name, fmt_num(med), fmt_num(mlo), fmt_num(mhi), v.len())
        });
        let share = pop.share(k, flags.len());
        claims.push(note(format!(
            "[{base}] {}: holds on {share}{}{}.",
            statement(&first.text),
            measure.unwrap_or_default(),
            if not > 0 { format!(" ({not} could not be evaluated)") } else { String::new() }
        )));
        family.push(FamilyClaim { base, index: j, verdict: format!("holds on {share}") });
    }
    (claims, family)
}

/// A claim about two planners' ratio over the family: first on the pairs where both arrived
/// (with their number), then on all pairs with the runs of each side that did not arrive.
/// Returns (the sentence, the short verdict).
fn paired_claim(
    base: &str,
    statement: &str,
    pair: &Pair,
    rows: &[Row],
    layout: &Layout,
    s: &Settings,
    pop: &Population,
) -> (String, String) {
    let all_rows: Vec<usize> = (0..rows.len()).collect();
    let keyed = keyed(rows, &all_rows, layout, pair.a, pair.b);
    let not_arrived = |side: usize| keyed.iter().filter(|p| if side == 0 { !arrived(p.0) } else { !arrived(p.1) }).count();
    let reading = |r: Reading| {
        let v = values(&keyed, pair.column, r);
        let k = v.iter().filter(|(a, b)| pair.holds_on(*a, *b)).count();
        let ratios: Vec<f64> = v.iter().map(|(a, b)| a / b).collect();
        let (m, lo, hi) = median_interval(&ratios, s.bootstrap_resamples, s.confidence, s.bootstrap_seed);
        let d: Vec<f64> = v.iter().map(|(a, b)| a - b).collect();
        let test = signed_rank_words(&d, 1.0 - s.confidence);
        (k, v.len(), format!("median {} ÷ {} {} [{}, {}], {test}", pair.a, pair.b, fmt_num(m), fmt_num(lo), fmt_num(hi)))
    };
    let (k1, n1, r1) = reading(Reading::BothArrived);
    let (k2, n2, r2) = reading(Reading::All);
    let first = if n1 == 0 {
        format!("on the pairs where both arrived: {NO_DATA} (none)")
    } else {
        format!("on the {n1} {} where both arrived, holds on {k1} of {n1} ({r1})", pop.noun)
    };
    let text = format!(
        "[{base}] {statement}: {first}; on all {n2} {}, holds on {k2} of {n2} ({r2}), with {} {} and {} {} runs that did not arrive.",
        pop.noun,
        not_arrived(0),
        pair.a,
        not_arrived(1),
        pair.b
    );
    let short = if n1 == 0 {
        format!("{NO_DATA} (no pair where both arrived)")
    } else {
        format!("holds on {k1} of {n1} {} where both arrived ({r1})", pop.noun)
    };
    (text, short)
}

fn arrived(r: &Row) -> bool {
    value(r, S::REACHED.name).map(text).as_deref() == Some("true")
}

/// Median over instances of `column` at the sweep's last value divided by its first, per
/// planner, with its bootstrap interval (for the time to goal, instances where both runs arrived).
fn sweep_ratio(by_instance: &[SummaryTable], sweep: &str, column: &str, s: &Settings, noun: &str) -> Claim {
    let mut per_planner: Vec<(String, Vec<f64>)> = Vec::new();
    let (mut lo_x, mut hi_x) = (f64::NAN, f64::NAN);
    for sub in by_instance {
        let (p, x, v, reached) = (sub.strs(S::PLANNER.name), sub.f64s(sweep), sub.f64s(column), sub.strs(S::REACHED.name));
        let mut labels = p.clone();
        labels.dedup();
        for l in labels {
            let rows: Vec<usize> = (0..sub.height()).filter(|&r| p[r] == l && x[r].is_finite()).collect();
            let (Some(&a), Some(&b)) = (rows.first(), rows.last()) else { continue };
            (lo_x, hi_x) = (x[a], x[b]);
            if column == S::T_FINAL_S.name && (reached[a] != "true" || reached[b] != "true") {
                continue;
            }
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
            format!("{l} {} [{}, {}] over {} {noun}", fmt_num(m), fmt_num(lo), fmt_num(hi), r.len())
        })
        .collect();
    note(format!(
        "{} at {} = {} ÷ at {} = {}, median per instance: {}.",
        capitalised(words(column)),
        words(sweep),
        fmt_num(hi_x),
        words(sweep),
        fmt_num(lo_x),
        if parts.is_empty() { NO_DATA.to_string() } else { parts.join("; ") }
    ))
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next().map(|f| f.to_uppercase().collect::<String>() + c.as_str()).unwrap_or_default()
}

/// One outcome cell: "k (share [interval])", exact for a census.
fn rate_cell(k: f64, n: f64, lo: f64, hi: f64, exact: bool) -> String {
    if n.is_nan() || n <= 0.0 {
        return "–".into();
    }
    let rate = fmt_num(100.0 * k / n);
    if exact {
        format!("{} ({rate} %)", fmt_num(k))
    } else {
        format!("{} ({rate} % [{}, {}])", fmt_num(k), fmt_num(100.0 * lo), fmt_num(100.0 * hi))
    }
}

/// Outcome rates per planner over the whole family, and per sweep value when there is one.
fn outcome_table(rows: &[Row], layout: &Layout, s: &Settings, pop: &Population, labels: &[String]) -> String {
    let table = outcome_rows(rows, layout, s);
    let pooled = |r: &Row| layout.group_columns.iter().all(|c| value(r, c).map(text).as_deref() == Some(ALL));
    let get = |r: &Row, c: &str| number(r, c);
    let has_safety = rows.first().is_some_and(|r| value(r, S::SAFETY.name).is_some());
    let header = |first: &str| {
        format!(
            "| {first}planner | runs | {}{} |\n|---|{}{}---|\n",
            Outcome::ALL.iter().map(|o| o.as_str().replace('_', " ")).collect::<Vec<_>>().join(" | "),
            if has_safety { " | strict success (success, safety clear)" } else { "" },
            if first.is_empty() { "" } else { "---|" },
            "---|".repeat(Outcome::ALL.len() + usize::from(has_safety))
        )
    };
    let strict = |r: &Row| {
        value(r, S::OUTCOME.name).map(text).as_deref() == Some(Outcome::Success.as_str())
            && value(r, S::SAFETY.name).map(text).as_deref() == Some(sim::safety::Safety::Clear.as_str())
    };
    // `pooled_clusters`: the row pools several runs per instance, so its interval is the
    // cluster bootstrap, as the outcome cells beside it.
    let strict_cell = |idx: &[usize], exact: bool, pooled_clusters: bool| {
        let n = idx.len();
        let k = idx.iter().filter(|&&i| strict(&rows[i])).count();
        let (lo, hi) = if pooled_clusters {
            let c: Vec<_> = outcomes::clusters(idx.iter().map(|&i| &rows[i]), strict).into_iter().map(|c| c.1).collect();
            crate::results::stats::cluster::rate_interval(&c, s.bootstrap_resamples, s.confidence, s.bootstrap_seed)
        } else {
            wilson_interval(k as u64, n as u64, s.confidence)
        };
        format!(" | {}", rate_cell(k as f64, n as f64, lo, hi, exact))
    };
    let planner_rows = |g: &[usize], l: &str| -> Vec<usize> {
        g.iter().copied().filter(|&i| value(&rows[i], S::PLANNER.name).map(text).as_deref() == Some(l)).collect()
    };
    let all_groups = groups(rows, layout);
    let pooled_group = all_groups.last().map(|g| g.rows.clone()).unwrap_or_default();
    let repeated = table.iter().filter(|r| pooled(r)).any(|r| get(r, outcomes::CLUSTER_LOW).is_finite());
    let few = repeated && pop.instances < MIN_CLUSTERS;
    let mut out = format!(
        "Outcomes over all runs{}:\n\n{}",
        if few {
            format!(
                " (each instance flown at several sweep values, and {} {} are too few clusters for a bootstrap interval: shares only; read the rates per value below)",
                pop.instances, pop.noun
            )
        } else if repeated && !pop.census {
            format!(
                " (each instance flown at several sweep values: intervals are the cluster bootstrap over the {} {})",
                pop.instances, pop.noun
            )
        } else if pop.census {
            " (a census: exact shares)".to_string()
        } else {
            String::new()
        },
        header("")
    );
    for l in labels {
        let cells: Vec<String> = Outcome::ALL
            .iter()
            .map(|o| {
                table
                    .iter()
                    .find(|r| {
                        pooled(r)
                            && value(r, S::PLANNER.name).map(text).as_deref() == Some(l)
                            && value(r, S::OUTCOME.name).map(text).as_deref() == Some(o.as_str())
                    })
                    .map(|r| {
                        let (lo, hi) = if repeated {
                            (get(r, outcomes::CLUSTER_LOW), get(r, outcomes::CLUSTER_HIGH))
                        } else {
                            (get(r, outcomes::WILSON_LOW), get(r, outcomes::WILSON_HIGH))
                        };
                        rate_cell(get(r, outcomes::COUNT), get(r, outcomes::RUNS), lo, hi, few || pop.census)
                    })
                    .unwrap_or_else(|| "–".into())
            })
            .collect();
        let idx = planner_rows(&pooled_group, l);
        out += &format!(
            "| {l} | {} | {}{} |\n",
            idx.len(),
            cells.join(" | "),
            if has_safety { strict_cell(&idx, few || pop.census, repeated) } else { String::new() }
        );
    }
    out += "\n";
    if layout.group_columns.iter().any(|c| c != S::FAMILY.name) && all_groups.len() > 2 {
        let col = layout.group_columns.iter().find(|c| *c != S::FAMILY.name).cloned().unwrap_or_default();
        out += &format!(
            "Outcomes per {} (one run per instance: Wilson intervals{}):\n\n{}",
            words(&col),
            if pop.census { ", exact for a census" } else { "" },
            header(&format!("{} | ", words(&col)))
        );
        for g in &all_groups[..all_groups.len() - 1] {
            let v = layout.group_columns.iter().position(|c| *c == col).map(|k| g.values[k].clone()).unwrap_or_default();
            for l in labels {
                let idx = planner_rows(&g.rows, l);
                if idx.is_empty() {
                    continue;
                }
                let n = idx.len();
                let cells: Vec<String> = Outcome::ALL
                    .iter()
                    .map(|o| {
                        let k = idx.iter().filter(|&&i| value(&rows[i], S::OUTCOME.name).map(text).as_deref() == Some(o.as_str())).count();
                        let (lo, hi) = wilson_interval(k as u64, n as u64, s.confidence);
                        rate_cell(k as f64, n as f64, lo, hi, pop.census && n == pop.instances)
                    })
                    .collect();
                out += &format!(
                    "| {v} | {l} | {n} | {}{} |\n",
                    cells.join(" | "),
                    if has_safety { strict_cell(&idx, pop.census && n == pop.instances, false) } else { String::new() }
                );
            }
        }
        out += "\n";
    }
    out
}

/// Fewer instances than this are too few clusters for a percentile cluster bootstrap (its
/// coverage falls well below nominal with a handful of clusters; Cameron, Gelbach & Miller
/// 2008 find it unreliable below about ten).
const MIN_CLUSTERS: usize = 10;

/// Table 2's columns per planner as medians over the family with bootstrap intervals.
fn distribution_table(t: &SummaryTable, labels: &[String], s: &Settings, census: bool) -> String {
    let planner = t.strs(S::PLANNER.name);
    let reached = t.strs(S::REACHED.name);
    let mut out =
        format!("| planner | {} |\n|---|{}\n", TABLE.iter().map(|c| c.1).collect::<Vec<_>>().join(" | "), "---|".repeat(TABLE.len()));
    for l in labels {
        let cells: Vec<String> = TABLE
            .iter()
            .map(|(c, _, arrived_only)| {
                let v: Vec<f64> = t
                    .f64s(c)
                    .into_iter()
                    .enumerate()
                    .filter(|(r, x)| &planner[*r] == l && x.is_finite() && (!arrived_only || reached[*r] == "true"))
                    .map(|(_, x)| x)
                    .collect();
                if v.is_empty() {
                    return NO_DATA.into();
                }
                let (m, lo, hi) = median_interval(&v, s.bootstrap_resamples, s.confidence, s.bootstrap_seed);
                format!("{} [{}, {}]", fmt_num(m), fmt_num(lo), fmt_num(hi))
            })
            .collect();
        out += &format!("| {l} | {} |\n", cells.join(" | "));
    }
    out + &format!(
        "\n(median over the runs [bootstrap interval]{}.)\n\n",
        if census {
            "; the runs are a census of the family, so the median is exact: its bracket is no sampling interval but the spread of the \
             median over resamples of the family's own layouts, how far it rests on a few of them"
        } else {
            ""
        }
    )
}

/// Every planner pair and headline metric over the whole family, both-arrived reading first.
fn paired_table(rows: &[Row], layout: &Layout, labels: &[String], s: &Settings) -> String {
    if planner_pairs(labels).is_empty() {
        return String::new();
    }
    let table = paired_rows(rows, layout, HEADLINE, s);
    let pooled = |r: &Row| layout.group_columns.iter().all(|c| value(r, c).map(text).as_deref() == Some(ALL));
    let mut out = String::from(
        "Paired comparisons (A ÷ B, B the reference; cost, time to goal and effort first on the pairs where both arrived):\n\n\
         | A | B | metric | pairs | A better on | median ratio A/B [interval] | Wilcoxon p | runs not arrived, A / B |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in table.iter().filter(|r| pooled(r)) {
        let st = |c: &str| value(r, c).map(text).unwrap_or_default();
        let reading = Reading::parse(&st(paired::RUNS)).unwrap_or(Reading::All);
        let n = number(r, paired::N_PAIRS);
        out += &format!(
            "| {} | {} | {}{} | {} | {} | {} | {} | {} / {} |\n",
            st(paired::PLANNER_A),
            st(paired::PLANNER_B),
            words(&st(paired::METRIC)),
            if reading == Reading::BothArrived { ", both arrived" } else { ", all runs" },
            fmt_num(n),
            if n > 0.0 { fmt_num((number(r, paired::SHARE_A_BETTER) * n).round()) } else { "–".into() },
            if n > 0.0 {
                format!(
                    "{} [{}, {}]",
                    fmt_num(number(r, paired::MEDIAN_RATIO)),
                    fmt_num(number(r, paired::RATIO_CI_LOW)),
                    fmt_num(number(r, paired::RATIO_CI_HIGH))
                )
            } else {
                NO_DATA.into()
            },
            if n <= 0.0 {
                "–".into()
            } else if (n as usize) < super::words::fewest_pairs_to_test(1.0 - s.confidence) {
                too_few_pairs(n as usize, 1.0 - s.confidence)
            } else {
                fmt_num(number(r, paired::WILCOXON_P))
            },
            fmt_num(number(r, paired::A_NOT_ARRIVED)),
            fmt_num(number(r, paired::B_NOT_ARRIVED)),
        );
    }
    out + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two instances; CNMPC is cheaper than DNMPC on instance 0, and on instance 1 times out
    /// with a diluted (cheap) per-step average.
    const SUMMARY: &str = "planner,family,instance,reached,outcome,t_final_s,avg_trajectory_cost,avg_joint_plan_cost,min_inter_uav_distance,min_obstacle_distance,min_obstacle_clearance,rms_formation_error,control_effort,complexity\n\
dnmpc,paper_layouts,0,true,success,22.5,1.42,1.42,0.55,0.48,-0.02,0.23,1.8,4913\n\
cnmpc,paper_layouts,0,true,success,22.0,1.40,1.39,0.60,0.48,-0.02,0.20,1.7,1e5\n\
dnmpc,paper_layouts,1,true,success,23.0,1.45,1.45,0.36,0.47,-0.03,0.25,1.9,4913\n\
cnmpc,paper_layouts,1,false,timeout,60.0,0.71,0.71,0.61,0.48,-0.02,0.21,1.6,1e5\n";

    fn table(text: &str) -> (tempfile::TempDir, SummaryTable) {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("summary.csv"), text).unwrap();
        let t = SummaryTable::read(&d.path().join("summary.csv")).unwrap();
        (d, t)
    }

    fn claims_of(v: &Verdict) -> Vec<String> {
        v.claims.iter().map(|c| c.text.clone()).collect()
    }

    #[test]
    fn a_timed_out_run_does_not_enter_the_cost_verdict() {
        let (_d, t) = table(SUMMARY);
        let v = verdict("family_paper_layouts", &t, &Design { population: Some(48) }, None).expect("a family verdict");
        let text = claims_of(&v);
        let cost = text.iter().find(|c| c.starts_with("[table2] CNMPC's average trajectory cost ≤ DNMPC's")).expect("the cost claim");
        // First reading: the one layout where both arrived (CNMPC cheaper there); the timeout
        // enters only the all-runs reading, with its count.
        assert!(cost.contains("on the 1 layouts where both arrived, holds on 1 of 1 (median cnmpc ÷ dnmpc 0.9859"), "{cost}");
        // One or two pairs cannot reach p < 0.05: no p is quoted.
        assert!(cost.contains("too few pairs to test (1; p < 0.05 needs 6)") && !cost.contains("Wilcoxon p ="), "{cost}");
        assert!(v.paper.contains(super::super::words::PAIRED_READING), "{}", v.paper);
        assert!(cost.contains("on all 2 layouts, holds on 2 of 2"), "{cost}");
        assert!(cost.contains("with 1 cnmpc and 0 dnmpc runs that did not arrive"), "{cost}");
        let short = v.family.iter().find(|f| f.base == "table2" && f.index == 0).unwrap();
        assert!(short.verdict.starts_with("holds on 1 of 1 layouts where both arrived"), "{short:?}");
        // One interval per ratio: the paired table states the same ratio in the same
        // orientation, never inverted.
        assert!(!v.comparison.contains("| dnmpc | cnmpc |"), "{}", v.comparison);
        assert!(v.comparison.contains("| cnmpc | dnmpc | average trajectory cost, both arrived | 1 |"), "{}", v.comparison);
    }

    #[test]
    fn each_claim_is_counted_over_the_instances_and_a_sample_states_its_population() {
        let (_d, t) = table(SUMMARY);
        let v = verdict("family_paper_layouts", &t, &Design { population: Some(48) }, None).unwrap();
        let text = claims_of(&v);
        let has = |s: &str| text.iter().any(|c| c.contains(s));
        // 2 of 48 layouts: a sample, so the share carries its Wilson interval.
        let (lo, hi) = wilson_interval(2, 2, 0.95);
        assert!(
            has(&format!(
                "[paper_3uav] All UAVs reach their targets: holds on 2 of 2 layouts (100 % [{}, {}])",
                fmt_num(100.0 * lo),
                fmt_num(100.0 * hi)
            )),
            "{text:#?}"
        );
        assert!(v.paper.contains("a seeded draw from the `paper_layouts` family's 48 members; intervals describe those 48"), "{}", v.paper);
        // paper_3uav's claims read DNMPC's rows only; table2's all planners.
        // The paper's Table 2 set first (here DNMPC and CNMPC), then every planner flown.
        assert!(has("[table2] The paper's Table 2 planners reach the targets"), "{text:#?}");
        assert!(
            has("[table2] … and so does every planner flown (ours: the other rows are not in Table 2): holds on 1 of 2 layouts"),
            "{text:#?}"
        );
        // luis_nlp is not in the experiment: its claims have no verdict and are not counted.
        assert!(!has("luis_nlp has the lowest cost"), "{text:#?}");
        // The summary predates the safety margins: no verdict on separation, said so.
        assert!(!has("Inter-UAV separation throughout"), "{text:#?}");
        assert!(v.paper.starts_with("4 runs: 2 planners × 2 layouts."), "{}", v.paper);
    }

    #[test]
    fn a_census_reports_exact_shares_without_an_interval() {
        let (_d, t) = table(SUMMARY);
        let v = verdict("family_paper_layouts", &t, &Design { population: Some(2) }, None).unwrap();
        let text = claims_of(&v);
        assert!(text.iter().any(|c| c.contains("All UAVs reach their targets: holds on 2 of 2 layouts (100 %, census)")), "{text:#?}");
        assert!(v.paper.contains("a census, so every share below is exact"), "{}", v.paper);
        // A census's medians are exact: their bracket is not a sampling interval.
        assert!(v.comparison.contains("so the median is exact: its bracket is no sampling interval"), "{}", v.comparison);
        assert!(!v.comparison.contains("wider population"), "{}", v.comparison);
        assert!(v.comparison.contains("| dnmpc | 2 | 2 (100 %) |"), "{}", v.comparison);
        let reach = v.family.iter().find(|f| f.base == "paper_3uav" && f.index == 0).unwrap();
        assert_eq!(reach.verdict, "holds on 2 of 2 layouts (100 %, census)");
    }

    #[test]
    fn a_sweep_header_counts_instances_and_values_and_pools_rates_by_cluster() {
        // Two instances at each of two swarm sizes: 4 runs, 2 instances, 2 values.
        let csv = "planner,family,instance,n_uavs,reached,outcome,avg_trajectory_cost\n\
dnmpc,random_transitions,0,2,true,success,0.1\ndnmpc,random_transitions,1,2,true,timeout,0.2\n\
dnmpc,random_transitions,0,4,true,success,0.3\ndnmpc,random_transitions,1,4,true,timeout,0.4\n";
        let (_d, t) = table(csv);
        let v = verdict("family_random_transitions", &t, &Design { population: None }, Some(S::N_UAVS.name)).unwrap();
        assert!(v.paper.starts_with("4 runs: 1 planner × 2 instances × 2 values of the swarm size (2, 4)."), "{}", v.paper);
        assert!(v.comparison.contains("2 instances are too few clusters for a bootstrap interval"), "{}", v.comparison);
        assert!(v.comparison.contains("Outcomes per swarm size"), "{}", v.comparison);
    }

    #[test]
    fn a_summary_without_a_family_gets_no_family_verdict() {
        let (_d, t) = table("planner,reached\ndnmpc,true\n");
        assert!(verdict("paper_3uav", &t, &Design { population: None }, None).is_none());
    }
}
