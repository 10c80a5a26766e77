//! The REPORT section "The field's baselines": the field's benchmark (docs/field-benchmark.md,
//! the `field_*` experiments) as one success-against-n table per scenario family, every planner
//! a row and every swarm size a column, each cell "k/N" (strict successes of the instances
//! flown, [`crate::render::field_runs`]) with the runs stopped by the per-run wall cap counted
//! in it, and the median compute per replan beside it. A family's experiments (the one of every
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

/// The wall caps of `exps`, as a phrase: "20 s per run" or the list when they differ.
fn caps(exps: &[&Experiment]) -> String {
    let mut caps: Vec<String> = exps.iter().map(|e| e.max_run_wall_s.map_or("none".into(), |c| format!("{} s", fmt_num(c)))).collect();
    caps.dedup();
    if caps.len() == 1 {
        format!("per-run wall cap (`max_run_wall_s`): {}", caps[0])
    } else {
        let each: Vec<String> = exps
            .iter()
            .map(|e| format!("`{}` {}", e.name, e.max_run_wall_s.map_or("none".into(), |c| format!("{} s", fmt_num(c)))))
            .collect();
        format!("per-run wall caps (`max_run_wall_s`): {}", each.join(", "))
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

/// The success-against-n table of `runs`: "k/N" per cell, capped runs named.
pub fn success_table(runs: &[FieldRun]) -> String {
    table(runs, |p, n| cell(runs, p, n).map(|c| c.text()))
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
            let capped: Vec<String> =
                cells.iter().filter(|c| c.capped > 0).map(|c| format!("{} ({} capped)", c.planner, c.capped)).collect();
            format!(
                "n = {n}: {}; {}",
                super::words::all_instances(&all, best, cells.iter().map(|c| c.runs).max().unwrap_or(0)),
                if capped.is_empty() { "no run capped".to_string() } else { format!("capped: {}", capped.join(", ")) }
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
    let mut out = format!("### {} ({}; {})\n\n", f.kind, names.join(", "), caps(&exps));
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
    out += &format!("Strict successes of {instances} seeded {plural} per n:\n\n{}\n", success_table(&runs));
    out += &format!("{}\n\n", per_n_sentence(&runs));
    out += &format!(
        "Mean compute per replan of a UAV, s (median over the runs of the cell, capped runs included):\n\n{}\n",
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
         and APF's gains (docs/field-benchmark.md; no tuning protocol has been run yet). A cell is k/N: the runs with outcome `success` and safety \
         `clear` (strict success) among the N seeded instances flown at that n; \"c capped\" counts the runs stopped by the per-run \
         wall cap (they did not succeed and are never dropped); \"—\" marks a size the planner does not fly (cnmpc above n = 8, \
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
    use crate::render::field_runs::tests::{capped_failure, row};

    fn runs() -> Vec<FieldRun> {
        let mut rows = Vec::new();
        for k in 0..4 {
            rows.push(row("orca", 4, k, "success", "clear", "", 12.0));
            rows.push(row("dnmpc", 4, k, if k < 3 { "success" } else { "collision" }, "clear", "", 15.0));
            rows.push(row("orca", 32, k, if k == 0 { "success" } else { "timeout" }, if k == 0 { "graze" } else { "clear" }, "", 30.0));
            let capped = if k < 2 { capped_failure() } else { String::new() };
            rows.push(row("dnmpc", 32, k, if k < 2 { "solver_failure" } else { "success" }, "clear", &capped, 40.0));
        }
        rows.iter().map(FieldRun::of_row).collect()
    }

    #[test]
    fn the_table_lists_k_of_n_per_planner_and_size_with_the_capped_runs() {
        let t = success_table(&runs());
        assert!(t.starts_with("| planner | n = 4 | n = 32 |\n|---|---|---|\n"), "{t}");
        assert!(t.contains("| orca | 4/4 | 0/4 |"), "a graze is not a strict success: {t}");
        assert!(t.contains("| dnmpc | 3/4 | 2/4 (2 capped) |"), "{t}");
        let s = per_n_sentence(&runs());
        assert!(s.contains("n = 4: all 4 of 4: orca (too few instances to say every instance); no run capped"), "{s}");
        assert!(s.contains("n = 32: no planner succeeds on all 4 (best: 2); capped: dnmpc (2 capped)"), "{s}");
        let c = compute_table(&runs());
        assert!(c.contains("| orca | 4.00e-3 | 3.20e-2 |"), "{c}");
    }

    #[test]
    fn a_planner_that_does_not_fly_a_size_gets_a_dash() {
        let mut r = runs();
        r.push(FieldRun::of_row(&row("cnmpc", 4, 0, "success", "clear", "", 11.0)));
        assert!(success_table(&r).contains("| cnmpc | 1/1 | — |"));
    }
}
