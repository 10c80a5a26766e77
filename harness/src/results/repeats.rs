//! A run flown several times in an experiment's timing mode
//! (`[timing]` in its file): its flights must be identical but for their clocks,
//! and its row reports the median of each clock over them, its two key figures with a
//! bootstrap interval.

use crate::results::stats::bootstrap::median_interval;
use sim::metrics::Summary;

/// Resamples and confidence of the repeat intervals (the same as the paired tables').
const RESAMPLES: usize = 2000;
const CONFIDENCE: f64 = 0.95;

/// A timing figure over a run's repeats: the median and its bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    pub median: f64,
    pub lo: f64,
    pub hi: f64,
}

impl Spread {
    pub fn of(values: &[f64], seed: u64) -> Self {
        let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        let (median, lo, hi) = median_interval(&finite, RESAMPLES, CONFIDENCE, seed);
        Self { median, lo, hi }
    }

    /// No repeats: no interval.
    pub const NONE: Self = Self { median: f64::NAN, lo: f64::NAN, hi: f64::NAN };
}

/// What a run's repeats add to its row: their count and the intervals of its two key timing
/// figures (the `timing_repeats` and `*_lo_s` / `*_hi_s` columns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RepeatTiming {
    pub repeats: usize,
    pub per_replan_wall: Spread,
    pub per_replan_cpu: Spread,
}

/// One repeat of a run, for `timing_repeats.csv`: where it fell in the order and what it read.
#[derive(Debug, Clone, PartialEq)]
pub struct RepeatRow {
    pub run: usize,
    pub planner: String,
    pub repeat: usize,
    /// Its position in the interleaved order (0: flown first).
    pub position: usize,
    /// The 1-minute load average just before it flew.
    pub load_1min: f64,
    pub summary: Summary,
}

/// Why the repeats of a run cannot be merged: they flew differently.
pub fn differing_flight(label: &str, first: &Summary, other: &Summary, repeat: usize) -> Option<String> {
    // Debug formatting prints every float exactly and NaN as NaN, so NaN columns compare equal.
    let (a, b) = (format!("{:?}", first.without_times()), format!("{:?}", other.without_times()));
    (a != b).then(|| {
        format!(
            "{label}: repeat {repeat} flew differently from repeat 0 (timing mode needs a deterministic planner; the flights differ \
             beyond their clocks)"
        )
    })
}

/// The run's summary over its repeats (each a flight identical but for its clocks): every
/// clock column is the median over the repeats, every other column repeat 0's.
pub fn merged(repeats: &[Summary], seed: u64) -> (Summary, RepeatTiming) {
    // The other clocks need their median only, not its bootstrap interval.
    let med = |f: fn(&Summary) -> f64| {
        let mut v: Vec<f64> = repeats.iter().map(f).filter(|v| v.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        sim::descriptive::median(&v)
    };
    let wall = Spread::of(&repeats.iter().map(|s| s.compute_per_replan_mean_s).collect::<Vec<_>>(), seed);
    let cpu = Spread::of(&repeats.iter().map(|s| s.compute_per_replan_cpu_mean_s).collect::<Vec<_>>(), seed);
    let s = Summary {
        avg_step_time_s: med(|s| s.avg_step_time_s),
        median_step_time_s: med(|s| s.median_step_time_s),
        max_step_time_s: med(|s| s.max_step_time_s),
        p99_step_time_s: med(|s| s.p99_step_time_s),
        compute_per_replan_mean_s: wall.median,
        compute_per_replan_p99_s: med(|s| s.compute_per_replan_p99_s),
        compute_per_replan_max_s: med(|s| s.compute_per_replan_max_s),
        compute_duty: med(|s| s.compute_duty),
        compute_per_replan_cpu_mean_s: cpu.median,
        compute_per_replan_cpu_median_s: med(|s| s.compute_per_replan_cpu_median_s),
        compute_cpu_duty: med(|s| s.compute_cpu_duty),
        avg_solver_time_s: med(|s| s.avg_solver_time_s),
        median_solver_time_s: med(|s| s.median_solver_time_s),
        avg_solver_cpu_time_s: med(|s| s.avg_solver_cpu_time_s),
        avg_step_wall_time_s: med(|s| s.avg_step_wall_time_s),
        p99_step_wall_time_s: med(|s| s.p99_step_wall_time_s),
        ..repeats[0].clone()
    };
    // The merge must have replaced every clock column: what it left is repeat 0's flight.
    debug_assert_eq!(format!("{:?}", s.without_times()), format!("{:?}", repeats[0].without_times()));
    (s, RepeatTiming { repeats: repeats.len(), per_replan_wall: wall, per_replan_cpu: cpu })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spread_is_the_median_within_its_interval_and_skips_non_finite_values() {
        let s = Spread::of(&[3.0, 1.0, 2.0, f64::NAN, 5.0, 4.0], 0);
        assert_eq!(s.median, 3.0);
        assert!(s.lo <= 3.0 && 3.0 <= s.hi && s.lo >= 1.0 && s.hi <= 5.0, "{s:?}");
        assert!(Spread::of(&[], 0).median.is_nan());
    }
}
