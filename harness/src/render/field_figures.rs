//! The figures of the field's benchmark (docs/field-benchmark.md), drawn for every family
//! experiment swept over the swarm size, one line per planner:
//!
//! - `field_success`: the success rate ([`super::field_runs`]) against n, with Wilson bands; a
//!   planner with runs not completed says how many in its legend entry.
//! - `field_makespan`: the median makespan of the successful runs against n, bootstrap bands,
//!   log y.
//! - `field_compute`: the median over runs of the mean compute per replan of a UAV against n,
//!   bootstrap bands, log y (runs not completed included: they are the slow ones).
//! - `field_makespan_profile`: the Dolan–Moré performance profile of the makespan over every
//!   (n, instance, seed) the experiment flew, a run that did not succeed counting as a failure
//!   (ratio +∞): the plateau of a planner's profile is its success rate.
//!
//! The x axis is log scale: the sizes double from one value to the next. Each planner's points
//! sit slightly to one side of their size ([`dodge`]), so that no line hides another.

use super::field_runs::{at, planners, sizes, FieldRun};
use crate::error::Result;
use crate::render::figures::panel::Scale;
use crate::render::figures::performance_profile::{self, ProfileInput};
use crate::render::figures::{band_lines, BandPanel, BandPoint, BandSeries};
use crate::results::stats::bootstrap::median_interval;
use crate::results::stats::wilson::wilson_interval;
use crate::results::stats::Settings;
use sim::cell::Row;
use std::path::{Path, PathBuf};

/// The x label of every figure.
const X_LABEL: &str = "number of UAVs n (log scale)";

/// A planner's legend entry: its label, and its runs not completed if it has any.
fn legend(runs: &[FieldRun], planner: &str) -> String {
    let stopped = runs.iter().filter(|r| r.planner == planner && r.not_completed).count();
    if stopped > 0 {
        format!("{planner} (not completed: {stopped} {})", if stopped == 1 { "run" } else { "runs" })
    } else {
        planner.to_string()
    }
}

/// The factor by which planner `k` of `count` is shifted along the log-scale n axis, so that
/// lines with equal values lie side by side instead of on top of each other: 4 % of a doubling
/// apart, centred on the size (±12 % of n for seven planners, well inside the ×2 between sizes).
fn dodge(k: usize, count: usize) -> f64 {
    2f64.powf(0.04 * (k as f64 - (count as f64 - 1.0) / 2.0))
}

/// One line per planner over the swarm sizes: `point` turns the planner's runs at one n (never
/// empty) into that size's point, or `None` for no point there.
fn lines(runs: &[FieldRun], point: impl Fn(&[&FieldRun]) -> Option<(f64, f64, f64)>) -> Vec<BandSeries> {
    let all = planners(runs);
    let count = all.len();
    all.iter()
        .enumerate()
        .map(|(k, p)| BandSeries {
            name: legend(runs, p),
            points: sizes(runs)
                .into_iter()
                .filter_map(|n| {
                    let here = at(runs, p, n);
                    if here.is_empty() {
                        return None;
                    }
                    point(&here).map(|(mid, lo, hi)| BandPoint { x: n as f64 * dodge(k, count), mid, lo, hi })
                })
                .collect(),
        })
        .collect()
}

/// One line per planner: the median of `metric` over its runs at each n, with its bootstrap
/// interval (no point where it has no finite value).
fn median_lines(runs: &[FieldRun], metric: fn(&FieldRun) -> f64, settings: &Settings) -> Vec<BandSeries> {
    lines(runs, |here| {
        let v: Vec<f64> = here.iter().map(|r| metric(r)).filter(|x| x.is_finite() && *x > 0.0).collect();
        (!v.is_empty()).then(|| median_interval(&v, settings.bootstrap_resamples, settings.confidence, settings.bootstrap_seed))
    })
}

/// The success rate (%) of each planner against n, Wilson bands.
fn success_lines(runs: &[FieldRun], settings: &Settings) -> Vec<BandSeries> {
    lines(runs, |here| {
        let k = here.iter().filter(|r| r.success).count();
        let (lo, hi) = wilson_interval(k as u64, here.len() as u64, settings.confidence);
        Some((100.0 * k as f64 / here.len() as f64, 100.0 * lo, 100.0 * hi))
    })
}

/// Per planner, its makespan on every instance any planner flew (`None` where it did not
/// succeed or did not fly it).
fn profile_inputs(runs: &[FieldRun]) -> Vec<ProfileInput> {
    let mut keys: Vec<(usize, i64, i64)> = runs.iter().map(FieldRun::key).collect();
    keys.sort_unstable();
    keys.dedup();
    planners(runs)
        .into_iter()
        .map(|p| ProfileInput {
            values: keys
                .iter()
                .map(|k| runs.iter().find(|r| r.planner == p && r.key() == *k).map(|r| r.makespan_s).filter(|m| m.is_finite()))
                .collect(),
            label: p,
        })
        .collect()
}

/// Whether `rows` are a family flown over several swarm sizes (the field's benchmark layout).
pub fn applies(rows: &[Row]) -> bool {
    let runs: Vec<FieldRun> = rows.iter().map(FieldRun::of_row).collect();
    runs.iter().any(|r| !r.family.is_empty()) && sizes(&runs).len() > 1
}

/// Writes the four figures of `rows` into `dir`.
pub fn write(dir: &Path, title: &str, rows: &[Row], settings: &Settings) -> Result<Vec<PathBuf>> {
    let runs: Vec<FieldRun> = rows.iter().map(FieldRun::of_row).collect();
    let pct = (100.0 * settings.confidence).round();
    let mut out = Vec::new();
    let rate = BandPanel { y_label: "success rate (%)".into(), y_scale: Scale::Linear, series: success_lines(&runs, settings) };
    let makespan = BandPanel {
        y_label: "makespan, successful runs (s, median, log scale)".into(),
        y_scale: Scale::Log,
        series: median_lines(&runs, |r| r.makespan_s, settings),
    };
    let compute = BandPanel {
        y_label: "mean compute per replan of a UAV (s, median over runs, log scale)".into(),
        y_scale: Scale::Log,
        series: median_lines(&runs, |r| r.compute_per_replan_s, settings),
    };
    for (stem, what, panel) in [
        ("field_success", format!("success rate at 1 mm, Wilson {pct} % bands"), rate),
        ("field_makespan", format!("makespan, bootstrap {pct} % bands"), makespan),
        ("field_compute", format!("compute per replan, bootstrap {pct} % bands"), compute),
    ] {
        out.extend(band_lines(&dir.join(stem), &format!("{title}: {what}"), X_LABEL, Scale::Log, &[panel])?);
    }
    out.extend(performance_profile::draw(
        &dir.join("field_makespan_profile"),
        &format!("{title}: makespan profile, failures as +∞"),
        "makespan",
        &profile_inputs(&runs),
    )?);
    Ok(out)
}

#[cfg(test)]
mod tests {
    #[test]
    fn dodged_points_are_distinct_centred_and_far_inside_the_next_size() {
        let xs: Vec<f64> = (0..7).map(|k| super::dodge(k, 7)).collect();
        assert!(xs.windows(2).all(|w| w[1] > w[0]), "{xs:?}");
        assert!((xs[3] - 1.0).abs() < 1e-12 && (xs[0] * xs[6] - 1.0).abs() < 1e-12, "{xs:?}");
        assert!(xs[6] < 1.2 && xs[0] > 1.0 / 1.2, "{xs:?}");
        assert_eq!(super::dodge(0, 1), 1.0);
    }

    use super::super::field_runs::tests::{not_completed_failure, row};
    use super::*;

    #[test]
    fn four_figures_with_the_runs_not_completed_in_the_legend_and_outside_the_profile() {
        let d = tempfile::tempdir().unwrap();
        let mut rows = Vec::new();
        for n in [4, 8] {
            for k in 0..3 {
                rows.push(row("fast", n, k, "success", "clear", "", 10.0 + k as f64));
                let slow = if n == 8 { ("not_completed", not_completed_failure()) } else { ("success", String::new()) };
                rows.push(row("slow", n, k, slow.0, "clear", &slow.1, 20.0));
            }
        }
        assert!(applies(&rows));
        let files = write(d.path(), "t", &rows, &Settings::default()).unwrap();
        assert_eq!(files.len(), 8, "four figures, PNG and SVG: {files:?}");
        let svg = std::fs::read_to_string(d.path().join("field_success.svg")).unwrap();
        assert!(svg.contains("slow (not completed: 3 runs)") && svg.contains("number of UAVs"), "legend and axis");
        let profile = profile_inputs(&rows.iter().map(FieldRun::of_row).collect::<Vec<_>>());
        assert_eq!(profile[1].label, "slow");
        assert_eq!(profile[1].values.iter().filter(|v| v.is_none()).count(), 3, "runs not completed have no makespan");
        assert!(!applies(&rows[..2]), "one swarm size is not a sweep over n");
    }
}
