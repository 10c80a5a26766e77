//! The REPORT section "The field's baselines": the field's benchmark (docs/field-benchmark.md,
//! the `field_*` experiments) as one success-against-n table per scenario family, every planner
//! a row and every swarm size a column, each cell "k/N" (successes at the report's safety
//! tolerance among the instances flown, [`crate::render::field_runs`]) with the runs the compute
//! safety net stopped counted apart as not completed, then the same for "arrived without
//! contact", and the median compute per replan. A family's experiments (the one of every
//! planner and the one of cnmpc at small n) are merged: they fly the same instances.

use super::data::SummaryTable;
use crate::experiment::Experiment;
use crate::render::field_runs::{at, cell, median, planners, sizes, FieldRun, NUMBER_COLUMNS, TEXT_COLUMNS};
use crate::results::tables::fmt_num;

/// The experiments of the field's benchmark are named `field_<family>[_<planner>]`.
pub const PREFIX: &str = "field_";

/// The heading of the section.
pub const HEADING: &str = "The field's baselines";

/// One family's experiments with their results: (experiment, its runs if complete).
struct FamilyResults<'a> {
    kind: String,
    experiments: Vec<(&'a Experiment, Option<Vec<FieldRun>>)>,
}

/// Every row of a summary table as a run of the field's benchmark.
fn runs_of(t: &SummaryTable) -> Vec<FieldRun> {
    let strs: Vec<(&str, Vec<String>)> = TEXT_COLUMNS.iter().map(|c| (*c, t.strs(c))).collect();
    let nums: Vec<(&str, Vec<f64>)> = NUMBER_COLUMNS.iter().map(|c| (*c, t.f64s(c))).collect();
    (0..t.height())
        .map(|k| {
            FieldRun::read(
                |c| strs.iter().find(|(n, _)| *n == c).and_then(|(_, v)| v.get(k).cloned()).unwrap_or_default(),
                |c| nums.iter().find(|(n, _)| *n == c).and_then(|(_, v)| v.get(k).copied()).unwrap_or(f64::NAN),
            )
        })
        .collect()
}

/// The compute limits of `exps`, as a phrase: "per-run compute limit (…): 20 s" or the list
/// when they differ.
fn limits(exps: &[&Experiment]) -> String {
    let of = |e: &Experiment| e.max_planner_cpu_s.map_or("none".into(), |c| format!("{} s", fmt_num(c)));
    let mut limits: Vec<String> = exps.iter().map(|e| of(e)).collect();
    limits.dedup();
    if limits.len() == 1 {
        format!("per-run limit on the planner's CPU time (`max_planner_cpu_s`): {}", limits[0])
    } else {
        let each: Vec<String> = exps.iter().map(|e| format!("`{}` {}", e.name, of(e))).collect();
        format!("per-run limits on the planner's CPU time (`max_planner_cpu_s`): {}", each.join(", "))
    }
}

/// A markdown table: planners × sizes, each cell `value(planner, n)` ("—" for `None`).
fn table(runs: &[FieldRun], value: impl Fn(&str, usize) -> Option<String>) -> String {
    let ns = sizes(runs);
    let mut out = format!(
        "| planner | {} |\n|---|{}\n",
        ns.iter().map(|n| format!("n = {n}")).collect::<Vec<_>>().join(" | "),
        "---|".repeat(ns.len())
    );
    for p in planners(runs) {
        let cells: Vec<String> = ns.iter().map(|&n| value(&p, n).unwrap_or_else(|| "—".into())).collect();
        out += &format!("| {p} | {} |\n", cells.join(" | "));
    }
    out
}

/// The success-against-n table of `runs`: "k/N" per cell, runs not completed named.
pub fn success_table(runs: &[FieldRun]) -> String {
    table(runs, |p, n| cell(runs, p, n).map(|c| c.text()))
}

/// The arrived-without-contact table of `runs`: "a/N" per cell, runs not completed named.
pub fn arrived_table(runs: &[FieldRun]) -> String {
    table(runs, |p, n| cell(runs, p, n).map(|c| c.arrived_text()))
}

/// The median over runs of the mean compute per replan of a UAV, per cell.
pub fn compute_table(runs: &[FieldRun]) -> String {
    table(runs, |p, n| {
        let m = median(at(runs, p, n).into_iter().map(|r| r.compute_per_replan_s));
        (!at(runs, p, n).is_empty()).then(|| if m.is_finite() { format!("{m:.2e}") } else { "n/a".into() })
    })
}

/// One sentence per n: which planners succeeded on every instance, and the largest count.
fn per_n_sentence(runs: &[FieldRun]) -> String {
    sizes(runs)
        .into_iter()
        .map(|n| {
            let cells: Vec<_> = planners(runs).iter().filter_map(|p| cell(runs, p, n)).collect();
            let all: Vec<&str> = cells.iter().filter(|c| c.runs > 0 && c.successes == c.runs).map(|c| c.planner.as_str()).collect();
            let best = cells.iter().map(|c| c.successes).max().unwrap_or(0);
            let stopped: Vec<String> =
                cells.iter().filter(|c| c.not_completed > 0).map(|c| format!("{} ({})", c.planner, c.not_completed)).collect();
            format!(
                "n = {n}: {}; {}",
                super::words::all_instances(&all, best, cells.iter().map(|c| c.runs).max().unwrap_or(0)),
                if stopped.is_empty() { "every run completed".to_string() } else { format!("not completed: {}", stopped.join(", ")) }
            )
        })
        .collect::<Vec<_>>()
        .join(". ")
        + "."
}

/// One sentence per n ranking the planners by success on the instances every one of them flew:
/// Cochran's Q over all of them, then exact McNemar tests of every pair, Holm-corrected; a
/// pair is ranked only where its adjusted p < 0.05. Below the fewest instances at which a
/// McNemar test can reach p < 0.05, the sentence says so instead of testing.
fn ranking_sentence(runs: &[FieldRun]) -> String {
    use crate::results::stats::matched::{cochran_q, fewest_to_reach, holm, mcnemar_exact};
    const ALPHA: f64 = 0.05;
    let need = fewest_to_reach(ALPHA);
    sizes(runs)
        .into_iter()
        .map(|n| {
            let flew: Vec<String> = planners(runs).into_iter().filter(|p| !at(runs, p, n).is_empty()).collect();
            let mut keys: Vec<(usize, i64, i64)> = at(runs, &flew[0], n).iter().map(|r| r.key()).collect();
            keys.retain(|k| flew.iter().all(|p| at(runs, p, n).iter().any(|r| r.key() == *k)));
            keys.dedup();
            let success = |p: &str, k: &(usize, i64, i64)| at(runs, p, n).iter().any(|r| r.key() == *k && r.success);
            if flew.len() < 2 {
                return format!("n = {n}: one planner, nothing to rank");
            }
            if keys.len() < need {
                return format!(
                    "n = {n}: too few instances to rank ({} shared by the {} planners; an exact McNemar test needs {need} on which two \
                     planners disagree to reach p < {ALPHA})",
                    keys.len(),
                    flew.len(),
                );
            }
            let rows: Vec<Vec<bool>> = keys.iter().map(|k| flew.iter().map(|p| success(p, k)).collect()).collect();
            let q = cochran_q(&rows).map_or("Cochran's Q undefined (no instance tells the planners apart)".to_string(), |(q, p)| {
                format!("Cochran's Q = {}, p = {}", fmt_num(q), fmt_num(p))
            });
            let mut pairs = Vec::new();
            for i in 0..flew.len() {
                for j in i + 1..flew.len() {
                    let only_i = rows.iter().filter(|r| r[i] && !r[j]).count();
                    let only_j = rows.iter().filter(|r| r[j] && !r[i]).count();
                    pairs.push((i, j, only_i, only_j, mcnemar_exact(only_i, only_j)));
                }
            }
            let adjusted = holm(&pairs.iter().map(|p| p.4).collect::<Vec<_>>());
            let resolved: Vec<String> = pairs
                .iter()
                .zip(&adjusted)
                .filter(|(_, a)| **a < ALPHA)
                .map(|(&(i, j, bi, bj, _), a)| {
                    let (win, lose, w, l) = if bi > bj { (i, j, bi, bj) } else { (j, i, bj, bi) };
                    format!("{} over {} ({w} vs {l} instances won alone, Holm p = {})", flew[win], flew[lose], fmt_num(*a))
                })
                .collect();
            format!(
                "n = {n} ({} instances, {} planners): {q}; {}",
                keys.len(),
                flew.len(),
                if resolved.is_empty() {
                    "no pair of planners resolved after Holm's correction".to_string()
                } else {
                    format!("resolved after Holm's correction: {}; every other pair not resolved", resolved.join(", "))
                }
            )
        })
        .collect::<Vec<_>>()
        .join(". ")
        + "."
}

/// The subsection of one family.
fn family_text(f: &FamilyResults) -> String {
    let names: Vec<String> = f.experiments.iter().map(|(e, _)| format!("`{}`", e.name)).collect();
    let exps: Vec<&Experiment> = f.experiments.iter().map(|(e, _)| *e).collect();
    let mut out = format!("### {} ({}; {})\n\n", f.kind, names.join(", "), limits(&exps));
    let missing: Vec<String> =
        f.experiments.iter().filter(|(_, r)| r.is_none()).map(|(e, _)| format!("`swarmbench run {}`", e.file.display())).collect();
    if !missing.is_empty() {
        out += &format!("*Not every experiment of this family has complete results; run {}.*\n\n", missing.join(", "));
    }
    let runs: Vec<FieldRun> = f.experiments.iter().filter_map(|(_, r)| r.clone()).flatten().collect();
    if runs.is_empty() {
        return out;
    }
    let instances = sizes(&runs).into_iter().map(|n| at(&runs, &planners(&runs)[0], n).len()).max().unwrap_or(0);
    let plural = if instances == 1 { "instance" } else { "instances" };
    out += &format!("Successes of {instances} seeded {plural} per n:\n\n{}\n", success_table(&runs));
    out += &format!("{}\n\n", per_n_sentence(&runs));
    out += &format!("Ranking by success, paired on the instances: {}\n\n", ranking_sentence(&runs));
    out += &format!("Arrived without contact (the targets reached, no bodies touching, intrusions allowed):\n\n{}\n", arrived_table(&runs));
    out += &format!(
        "Mean compute per replan of a UAV, s (median over the runs of the cell, runs not completed included):\n\n{}\n",
        compute_table(&runs)
    );
    out
}

/// The section, from the `field_*` experiments among `exps` and `read` (a complete results
/// folder's summary by experiment name, `None` otherwise). Empty when there is no such
/// experiment.
pub fn section(exps: &[Experiment], read: &dyn Fn(&str) -> Option<SummaryTable>) -> String {
    let mut families: Vec<FamilyResults> = Vec::new();
    for e in exps.iter().filter(|e| e.name.starts_with(PREFIX)) {
        let Some(kind) = e.family.as_ref().map(|f| f.kind.clone()) else { continue };
        let runs = read(&e.name).map(|t| runs_of(&t));
        match families.iter_mut().find(|f| f.kind == kind) {
            Some(f) => f.experiments.push((e, runs)),
            None => families.push(FamilyResults { kind, experiments: vec![(e, runs)] }),
        }
    }
    if families.is_empty() {
        return String::new();
    }
    let mut out = format!(
        "## {HEADING}\n\nThe field's benchmark (docs/field-benchmark.md): circle swaps, random transitions and forests flown by \
         DNMPC, CNMPC (n ≤ 8), the QP after Luis & Schoellig, ORCA, buffered Voronoi cells, safety barrier certificates, APF and \
         Hybrid A* (planar cases only). Whose parameters each flies with: the authors' defaults for ORCA (RVO2's), luis_qp and \
         Hybrid A* (Dolgov et al.'s primitives, our grid); the paper's for DNMPC and CNMPC; ours for BVC's deadlock thresholds, CBF's γ \
         and APF's gains (docs/field-benchmark.md; no tuning protocol has been run yet). A cell is k/N: the runs with outcome `success` (the targets \
         reached with no violation deeper than the report's 1 mm safety tolerance, the rule of the claims; the zero-tolerance reading \
         is in each family's safety table) among the N seeded instances flown at that n; \"c not completed\" counts the runs the \
         harness's safety net stopped once the planner's own CPU time passed its limit: no verdict on the planner, never dropped, never \
         a failure. No wall clock decides an outcome; \"—\" marks a size the planner does not fly (cnmpc above n = 8, \
         hybrid_astar on the 3-D random transitions). The make-reproduce subset flies fewer instances than `--full`.\n\n"
    );
    for f in &families {
        out += &family_text(f);
        out += "\n";
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::field_runs::tests::{not_completed_failure, row};

    fn runs() -> Vec<FieldRun> {
        let mut rows = Vec::new();
        for k in 0..4 {
            rows.push(row("orca", 4, k, "success", "clear", "", 12.0));
            rows.push(row("dnmpc", 4, k, if k < 3 { "success" } else { "collision" }, "clear", "", 15.0));
            rows.push(row("orca", 32, k, if k == 0 { "success" } else { "timeout" }, if k == 0 { "graze" } else { "clear" }, "", 30.0));
            let stopped = if k < 2 { not_completed_failure() } else { String::new() };
            rows.push(row("dnmpc", 32, k, if k < 2 { "not_completed" } else { "success" }, "clear", &stopped, 40.0));
        }
        rows.iter().map(FieldRun::of_row).collect()
    }

    #[test]
    fn the_table_lists_k_of_n_per_planner_and_size_with_the_runs_not_completed() {
        let t = success_table(&runs());
        assert!(t.starts_with("| planner | n = 4 | n = 32 |\n|---|---|---|\n"), "{t}");
        assert!(t.contains("| orca | 4/4 | 1/4 |"), "a graze within the tolerance is a success: {t}");
        assert!(t.contains("| dnmpc | 3/4 | 2/4 (2 not completed) |"), "{t}");
        let s = per_n_sentence(&runs());
        assert!(s.contains("n = 4: all 4 of 4: orca (too few instances to say every instance); every run completed"), "{s}");
        assert!(s.contains("n = 32: no planner succeeds on all 4 (best: 2); not completed: dnmpc (2)"), "{s}");
        let c = compute_table(&runs());
        assert!(c.contains("| orca | 4.00e-3 | 3.20e-2 |"), "{c}");
    }

    #[test]
    fn a_ranking_is_stated_only_where_the_paired_tests_resolve_it() {
        // Too few instances: no test.
        assert!(
            ranking_sentence(&runs()).contains("n = 4: too few instances to rank (4 shared by the 2 planners"),
            "{}",
            ranking_sentence(&runs())
        );
        // 16 instances: a succeeds on all, b on 6 of them, c on 15.
        let mut rows = Vec::new();
        for k in 0..16 {
            rows.push(row("a", 8, k, "success", "clear", "", 10.0));
            rows.push(row("b", 8, k, if k < 6 { "success" } else { "timeout" }, "clear", "", 10.0));
            rows.push(row("c", 8, k, if k < 15 { "success" } else { "timeout" }, "clear", "", 10.0));
        }
        let r: Vec<FieldRun> = rows.iter().map(FieldRun::of_row).collect();
        let s = ranking_sentence(&r);
        assert!(s.starts_with("n = 8 (16 instances, 3 planners): Cochran's Q = "), "{s}");
        // a vs b: 10 discordant, p = 2 / 1024; c vs b: 9 vs 0; a vs c: 1 vs 0, not resolved.
        assert!(s.contains("a over b (10 vs 0 instances won alone, Holm p = "), "{s}");
        assert!(s.contains("c over b (9 vs 0 instances won alone"), "{s}");
        assert!(!s.contains("a over c") && s.contains("every other pair not resolved"), "{s}");
    }

    #[test]
    fn a_planner_that_does_not_fly_a_size_gets_a_dash() {
        let mut r = runs();
        r.push(FieldRun::of_row(&row("cnmpc", 4, 0, "success", "clear", "", 11.0)));
        assert!(success_table(&r).contains("| cnmpc | 1/1 | — |"));
    }
}
