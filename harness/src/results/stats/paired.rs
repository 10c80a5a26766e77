//! `paired.csv`: every pair of planners of an experiment compared on the same instances, per
//! headline metric — one row per group × planner pair × metric.
//!
//! Runs of planners A and B are paired when they agree on every key column
//! ([`Layout::key_columns`]: family, instance, sweep value, seed — those that exist). The
//! experiment's expansion gives each planner at most one run per key; if a key repeats, its
//! first run is used. A pair enters a metric's comparison when both values are finite and
//! positive (NaN marks "no such quantity", e.g. the solver time of a planner without a
//! solver; the ratio needs positive values), and, for the time to goal, when both runs
//! reached their targets (a timed-out run's `t_final_s` is the cap, not a time to goal).
//!
//! For each metric: the medians of A and B over the pairs; the median of the paired ratios
//! a_i/b_i with its seeded percentile bootstrap interval ([`super::bootstrap`]); the shares
//! of pairs where A is strictly better, and tied (better = lower or higher, per metric); and
//! the two-sided Wilcoxon signed-rank test of a_i − b_i ([`super::wilcoxon`]).

use super::bootstrap::median_interval;
use super::groups::{groups, number, planners, text, value, values_of, Layout};
use super::wilcoxon::signed_rank;
use super::Settings;
use crate::columns::summary as S;
use sim::cell::{Cell, Row};
use sim::metrics::median;

/// Whether a lower or a higher value of a metric is better (the `better` column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Better {
    Lower,
    Higher,
}

impl Better {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Lower => "lower",
            Self::Higher => "higher",
        }
    }

    /// Whether `a` is strictly better than `b`.
    pub fn beats(self, a: f64, b: f64) -> bool {
        match self {
            Self::Lower => a < b,
            Self::Higher => a > b,
        }
    }
}

/// One compared summary column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Metric {
    pub column: &'static str,
    pub better: Better,
    /// Pair only runs that both reached their targets.
    pub reached_only: bool,
}

const fn m(column: &'static str, better: Better, reached_only: bool) -> Metric {
    Metric { column, better, reached_only }
}

/// The headline metrics: both readings of the trajectory cost and the accumulated cost,
/// the per-UAV compute time (median and p99), the two minimum separations (distance to an
/// obstacle axis rather than the clearance, which can be ≤ 0 and has no ratio), the time to
/// goal, and the formation error.
pub const HEADLINE: &[Metric] = &[
    m(S::AVG_TRAJECTORY_COST.name, Better::Lower, false),
    m(S::AVG_JOINT_PLAN_COST.name, Better::Lower, false),
    m(S::ACCUMULATED_TRAJECTORY_COST.name, Better::Lower, false),
    m(S::MEDIAN_STEP_TIME_S.name, Better::Lower, false),
    m(S::P99_STEP_TIME_S.name, Better::Lower, false),
    m(S::MIN_INTER_UAV_DISTANCE.name, Better::Higher, false),
    m(S::MIN_OBSTACLE_DISTANCE.name, Better::Higher, false),
    m(S::T_FINAL_S.name, Better::Lower, true),
    m(S::RMS_FORMATION_ERROR.name, Better::Lower, false),
];

/// The columns after the group columns, in order.
pub const COLUMNS: [&str; 16] = [
    "planner_a",
    "planner_b",
    "metric",
    "better",
    "n_pairs",
    "median_a",
    "median_b",
    "median_ratio",
    "ratio_ci_low",
    "ratio_ci_high",
    "share_a_better",
    "share_ties",
    "wilcoxon_statistic",
    "wilcoxon_p",
    "wilcoxon_method",
    "confidence",
];

/// The (a, b) values of the runs of planners `a` and `b` in `rows[idx]` paired on the key
/// columns, for one metric.
pub fn pairs(rows: &[Row], idx: &[usize], layout: &Layout, a: &str, b: &str, metric: &Metric) -> Vec<(f64, f64)> {
    let of = |p: &str| -> Vec<&Row> {
        idx.iter().map(|&k| &rows[k]).filter(|r| value(r, S::PLANNER.name).map(text).as_deref() == Some(p)).collect()
    };
    let (ra, rb) = (of(a), of(b));
    let usable = |r: &Row| {
        let x = number(r, metric.column);
        let reached = !metric.reached_only || matches!(value(r, S::REACHED.name), Some(Cell::Bool(true)));
        (x.is_finite() && x > 0.0 && reached).then_some(x)
    };
    let mut out = Vec::new();
    let mut seen: Vec<Vec<String>> = Vec::new();
    for r in &ra {
        let key = values_of(r, &layout.key_columns);
        if seen.contains(&key) {
            continue;
        }
        let Some(partner) = rb.iter().find(|s| values_of(s, &layout.key_columns) == key) else { continue };
        seen.push(key);
        if let (Some(x), Some(y)) = (usable(r), usable(partner)) {
            out.push((x, y));
        }
    }
    out
}

/// The statistics of one metric over paired values.
fn comparison(pairs: &[(f64, f64)], metric: &Metric, settings: &Settings) -> Vec<(String, Cell)> {
    let f = |n: &str, x: f64| (n.to_string(), Cell::F64(x));
    let n = pairs.len();
    let sorted = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v
    };
    let ratios: Vec<f64> = pairs.iter().map(|(a, b)| a / b).collect();
    let (ratio, lo, hi) = median_interval(&ratios, settings.bootstrap_resamples, settings.confidence, settings.bootstrap_seed);
    let share = |pred: &dyn Fn(f64, f64) -> bool| {
        if n == 0 {
            f64::NAN
        } else {
            pairs.iter().filter(|(a, b)| pred(*a, *b)).count() as f64 / n as f64
        }
    };
    let diffs: Vec<f64> = pairs.iter().map(|(a, b)| a - b).collect();
    let test = signed_rank(&diffs);
    vec![
        ("metric".into(), Cell::Str(metric.column.into())),
        ("better".into(), Cell::Str(metric.better.as_str().into())),
        ("n_pairs".into(), Cell::I64(n as i64)),
        f("median_a", median(&sorted(pairs.iter().map(|p| p.0).collect()))),
        f("median_b", median(&sorted(pairs.iter().map(|p| p.1).collect()))),
        f("median_ratio", ratio),
        f("ratio_ci_low", lo),
        f("ratio_ci_high", hi),
        f("share_a_better", share(&|a, b| metric.better.beats(a, b))),
        f("share_ties", share(&|a, b| a == b)),
        f("wilcoxon_statistic", test.map_or(f64::NAN, |t| t.statistic)),
        f("wilcoxon_p", test.map_or(f64::NAN, |t| t.p_value)),
        ("wilcoxon_method".into(), Cell::Str(test.map_or("", |t| t.method.as_str()).into())),
        f("confidence", settings.confidence),
    ]
}

/// The rows of `paired.csv` for summary rows `rows`: the group columns, then [`COLUMNS`].
/// Pairs (A, B) follow the planners' order in the experiment, A first; no rows for an
/// experiment with one planner.
pub fn paired_rows(rows: &[Row], layout: &Layout, metrics: &[Metric], settings: &Settings) -> Vec<Row> {
    let labels = planners(rows);
    let mut out = Vec::new();
    for g in groups(rows, layout) {
        for (i, a) in labels.iter().enumerate() {
            for b in &labels[i + 1..] {
                for metric in metrics {
                    let p = pairs(rows, &g.rows, layout, a, b, metric);
                    let mut row: Row = layout.group_columns.iter().cloned().zip(g.values.iter().map(|v| Cell::Str(v.clone()))).collect();
                    row.push(("planner_a".into(), Cell::Str(a.clone())));
                    row.push(("planner_b".into(), Cell::Str(b.clone())));
                    row.extend(comparison(&p, metric, settings));
                    out.push(row);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(planner: &str, seed: i64, cost: f64, reached: bool) -> Row {
        vec![
            (S::PLANNER.name.into(), Cell::Str(planner.into())),
            (S::SEED.name.into(), Cell::I64(seed)),
            (S::REACHED.name.into(), Cell::Bool(reached)),
            (S::AVG_TRAJECTORY_COST.name.into(), Cell::F64(cost)),
            (S::T_FINAL_S.name.into(), Cell::F64(10.0 + cost)),
            (S::MEDIAN_SOLVER_TIME_S.name.into(), Cell::F64(if planner == "c" { f64::NAN } else { 1e-4 })),
        ]
    }

    fn settings() -> Settings {
        Settings { bootstrap_resamples: 2000, ..Settings::default() }
    }

    #[test]
    fn pairs_on_the_key_and_drops_unusable_values() {
        // a runs seeds 0..4; b runs seeds 1..5, so seeds 1..4 pair; b's seed 3 did not reach.
        let mut rows: Vec<Row> = (0..5).map(|s| run("a", s, 1.0 + s as f64, true)).collect();
        rows.extend((1..6).map(|s| run("b", s, 2.0 + s as f64, s != 3)));
        let layout = Layout::of(&rows, None);
        let idx: Vec<usize> = (0..rows.len()).collect();
        let cost = m(S::AVG_TRAJECTORY_COST.name, Better::Lower, false);
        assert_eq!(pairs(&rows, &idx, &layout, "a", "b", &cost), vec![(2.0, 3.0), (3.0, 4.0), (4.0, 5.0), (5.0, 6.0)]);
        let time = m(S::T_FINAL_S.name, Better::Lower, true);
        assert_eq!(pairs(&rows, &idx, &layout, "a", "b", &time).len(), 3);
        rows.push(run("c", 1, 1.0, true));
        let solver = m(S::MEDIAN_SOLVER_TIME_S.name, Better::Lower, false);
        assert!(pairs(&rows, &idx_all(&rows), &layout, "a", "c", &solver).is_empty());
    }

    fn idx_all(rows: &[Row]) -> Vec<usize> {
        (0..rows.len()).collect()
    }

    #[test]
    fn statistics_of_a_comparison() {
        // A is 20 % cheaper than B on every one of 8 instances: ratio 0.8 with a point
        // interval, A better on all, exact Wilcoxon p = 2/2^8.
        let rows: Vec<Row> = (0..8).flat_map(|s| [run("a", s, 0.8 * (1.0 + s as f64), true), run("b", s, 1.0 + s as f64, true)]).collect();
        let layout = Layout::of(&rows, None);
        let out = paired_rows(&rows, &layout, &[m(S::AVG_TRAJECTORY_COST.name, Better::Lower, false)], &settings());
        assert_eq!(out.len(), 1);
        let r = &out[0];
        let cell = |c: &str| value(r, c).unwrap().clone();
        assert_eq!(cell("planner_a"), Cell::Str("a".into()));
        assert_eq!(cell("n_pairs"), Cell::I64(8));
        for c in ["median_ratio", "ratio_ci_low", "ratio_ci_high"] {
            assert!((number(r, c) - 0.8).abs() < 1e-12, "{c}");
        }
        assert_eq!(cell("share_a_better"), Cell::F64(1.0));
        assert_eq!(cell("share_ties"), Cell::F64(0.0));
        assert_eq!(cell("wilcoxon_statistic"), Cell::F64(0.0));
        assert_eq!(cell("wilcoxon_p"), Cell::F64(2.0 / 256.0));
        assert_eq!(cell("wilcoxon_method"), Cell::Str("exact".into()));
        // Higher-is-better flips the share.
        let out = paired_rows(&rows, &layout, &[m(S::AVG_TRAJECTORY_COST.name, Better::Higher, false)], &settings());
        assert_eq!(value(&out[0], "share_a_better"), Some(&Cell::F64(0.0)));
    }

    #[test]
    fn one_row_per_group_pair_and_metric_and_none_for_one_planner() {
        let mut rows = Vec::new();
        for (k, p) in ["a", "b", "c"].iter().enumerate() {
            for loss in [0.0, 0.5] {
                let mut r = run(p, 0, 1.0 + k as f64 + loss, true);
                r.insert(1, ("loss".into(), Cell::F64(loss)));
                rows.push(r);
            }
        }
        let layout = Layout::of(&rows, Some("loss"));
        let out = paired_rows(&rows, &layout, HEADLINE, &settings());
        // Groups 0, 0.5, all × pairs ab, ac, bc × the headline metrics.
        assert_eq!(out.len(), 3 * 3 * HEADLINE.len());
        assert_eq!(out[0].iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>()[1..], COLUMNS);
        // Metrics the rows lack give n_pairs = 0 and NaN, not an error.
        let missing = out.iter().find(|r| value(r, "metric") == Some(&Cell::Str(S::P99_STEP_TIME_S.name.into()))).unwrap();
        assert_eq!(value(missing, "n_pairs"), Some(&Cell::I64(0)));
        assert!(number(missing, "median_ratio").is_nan() && number(missing, "wilcoxon_p").is_nan());
        // The pooled group pairs on (loss, seed): two pairs per planner pair.
        let pooled = out.iter().find(|r| value(r, "loss") == Some(&Cell::Str("all".into()))).unwrap();
        assert_eq!(value(pooled, "n_pairs"), Some(&Cell::I64(2)));
        let single: Vec<Row> = rows.iter().filter(|r| value(r, S::PLANNER.name) == Some(&Cell::Str("a".into()))).cloned().collect();
        assert!(paired_rows(&single, &Layout::of(&single, Some("loss")), HEADLINE, &settings()).is_empty());
    }
}
