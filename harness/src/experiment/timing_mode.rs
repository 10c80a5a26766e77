//! The timing mode of an experiment whose claims are about compute time (`[timing]` in its
//! file): every run is flown `repeats` times, one flight at a time on one pinned CPU, the
//! (run, repeat) flights in a seeded random order rather than in sweep order, so that a burst
//! of load on the machine lands on random configurations instead of on one end of a sweep.
//! The flights of one run must be identical but for their clocks (the planners are
//! deterministic); the run's timing columns are then the medians over its repeats, each key
//! figure with a bootstrap interval over them ([`crate::results::repeats`]).
//!
//! ```toml
//! [timing]
//! repeats = 5        # flights per run (≥ 2; the committed timing experiments use 5)
//! order_seed = 0     # optional: the seed of the interleaved order
//! ```

use planners::FieldError;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

/// The `[timing]` section as written.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimingFile {
    repeats: usize,
    #[serde(default)]
    order_seed: u64,
}

/// A validated timing mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimingMode {
    /// Flights per run.
    pub repeats: usize,
    /// Seed of the interleaved order of the (run, repeat) flights.
    pub order_seed: u64,
}

impl TimingFile {
    pub fn validate(self) -> Result<TimingMode, FieldError> {
        if !(2..=100).contains(&self.repeats) {
            return Err(FieldError::new("timing.repeats", format!("expected 2 to 100 flights per run, got {}", self.repeats)));
        }
        Ok(TimingMode { repeats: self.repeats, order_seed: self.order_seed })
    }
}

impl TimingMode {
    /// The (run position, repeat) flights of `runs` runs in their seeded interleaved order.
    pub fn order(&self, runs: usize) -> Vec<(usize, usize)> {
        let mut flights: Vec<(usize, usize)> = (0..runs).flat_map(|k| (0..self.repeats).map(move |r| (k, r))).collect();
        flights.shuffle(&mut ChaCha8Rng::seed_from_u64(self.order_seed));
        flights
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_order_interleaves_every_flight_once_and_is_seeded() {
        let m = TimingMode { repeats: 5, order_seed: 7 };
        let o = m.order(6);
        assert_eq!(o.len(), 30);
        let mut sorted = o.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..6).flat_map(|k| (0..5).map(move |r| (k, r))).collect::<Vec<_>>());
        assert_eq!(o, m.order(6), "seeded");
        assert_ne!(o, sorted, "not in sweep order");
        assert_ne!(o, TimingMode { order_seed: 8, ..m }.order(6));
        // No configuration holds the first or the last third of the order alone.
        let third: Vec<usize> = o[..10].iter().map(|f| f.0).collect();
        assert!(third.iter().any(|&k| k != third[0]), "{third:?}");
    }

    #[test]
    fn repeats_outside_two_to_a_hundred_are_refused_naming_the_field() {
        for r in [0, 1, 101] {
            let e = TimingFile { repeats: r, order_seed: 0 }.validate().unwrap_err();
            assert_eq!(e.field, "timing.repeats");
        }
        assert_eq!(TimingFile { repeats: 5, order_seed: 3 }.validate().unwrap(), TimingMode { repeats: 5, order_seed: 3 });
    }
}
