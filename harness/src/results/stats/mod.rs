//! Statistics over an experiment's runs, so that a verdict rests on more than one flight:
//! outcome rates with Wilson intervals, and cluster-bootstrap intervals where a rate pools
//! correlated runs of one instance ([`outcomes`], `outcomes.csv`), and paired comparisons of
//! every two planners on the same instances ([`paired`], `paired.csv`: median paired ratio
//! with a seeded bootstrap interval, share of wins, Wilcoxon signed-rank p-value, first on
//! the pairs where both runs arrived).
//!
//! One concept per file: [`wilson`], [`bootstrap`], [`cluster`], [`wilcoxon`] are the methods
//! (the first and last checked against statsmodels/SciPy reference values in their tests),
//! [`matched`] tests matched success/failure outcomes (McNemar, Cochran's Q, Holm),
//! [`groups`] says which summary columns group and pair the runs, [`safety`] grades how deep
//! runs went into a safety distance. The tables are computed from summary rows, so
//! `run` and `merge` produce the same files. The settings below are recorded in
//! manifest.json (`statistics`).

pub mod bootstrap;
pub mod cluster;
pub mod groups;
pub mod matched;
pub mod outcomes;
pub mod paired;
pub mod safety;
pub mod wilcoxon;
pub mod wilson;

use serde::Serialize;
use sim::cell::Row;

/// The settings every interval and test uses; written to manifest.json.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Settings {
    /// Two-sided confidence of the Wilson and bootstrap intervals.
    pub confidence: f64,
    /// Bootstrap resamples per interval: 10 000 puts the Monte Carlo error of a 2.5 %
    /// quantile well below the interval's own width for the sample sizes here.
    pub bootstrap_resamples: usize,
    /// ChaCha8 seed of every bootstrap interval (each row starts from it, so a row does not
    /// depend on which other rows the table holds).
    pub bootstrap_seed: u64,
    pub bootstrap_method: &'static str,
    pub cluster_bootstrap_method: &'static str,
    pub wilcoxon: &'static str,
    /// `sim::outcome::Outcome::precedence_text` (the safety tolerance is each run's scenario's,
    /// recorded under `runs[].safety` in the manifest).
    pub outcome_precedence: String,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            confidence: 0.95,
            bootstrap_resamples: 10_000,
            bootstrap_seed: 0x5EED_0010,
            bootstrap_method: "percentile, median of the paired ratios a/b (b the planner listed earlier)",
            cluster_bootstrap_method: "percentile, pooled rate over instances resampled with replacement (rows that pool several runs per instance)",
            wilcoxon: "two-sided on a - b, zeros dropped, as scipy.stats.wilcoxon(a, b) with method=\"auto\": exact if n <= 50 without ties or zeros, sign-flip enumeration if n <= 13 with them, else normal approximation with tie correction and no continuity correction",
            outcome_precedence: sim::outcome::Outcome::precedence_text(),
        }
    }
}

/// The tidy tables of one experiment's summary rows: (`outcomes.csv` rows, `paired.csv`
/// rows). `sweep_column` names the swept parameter's column, if any.
pub fn tables(summary: &[Row], sweep_column: Option<&str>, settings: &Settings) -> (Vec<Row>, Vec<Row>) {
    let layout = groups::Layout::of(summary, sweep_column);
    (outcomes::outcome_rows(summary, &layout, settings), paired::paired_rows(summary, &layout, paired::HEADLINE, settings))
}
