//! The position samples a run's distance, safety, arrival and formation metrics use: the
//! true state at the start of every step, and the final state ([`crate::metrics::RunTally`]
//! takes them one at a time).

use planners::UavState;

/// Every UAV's true state at one instant of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub time_s: f64,
    pub states: Vec<UavState>,
}

/// The longest stretch of time over which `violated` holds: from the first sample of a run
/// of consecutive violating samples to the first sample after it that does not violate (the
/// last sample's time if the run of samples reaches the end). 0 when no sample violates, and
/// for a violation seen at the final sample alone.
pub fn longest_streak_s(times: &[f64], violated: impl Fn(usize) -> bool) -> f64 {
    let mut longest = 0.0f64;
    let mut start: Option<f64> = None;
    for (k, &t) in times.iter().enumerate() {
        match (violated(k), start) {
            (true, None) => start = Some(t),
            (false, Some(s)) => {
                longest = longest.max(t - s);
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(s), Some(&last)) = (start, times.last()) {
        longest = longest.max(last - s);
    }
    longest
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streaks_run_to_the_next_clear_sample_or_the_end() {
        let t = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5];
        assert_eq!(longest_streak_s(&t, |_| false), 0.0);
        // Samples 1 and 2 violate: from 0.1 to the clear sample at 0.3.
        assert!((longest_streak_s(&t, |k| k == 1 || k == 2) - 0.2).abs() < 1e-12);
        // The longer of two streaks; the second runs to the end (0.5 − 0.3).
        assert!((longest_streak_s(&t, |k| k == 0 || k >= 3) - 0.2).abs() < 1e-12);
        assert!((longest_streak_s(&t, |k| k >= 2) - 0.3).abs() < 1e-12);
        assert_eq!(longest_streak_s(&t, |k| k == 5), 0.0);
    }
}
