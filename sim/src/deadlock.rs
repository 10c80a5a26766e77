//! Deadlock: the swarm has come to rest short of its targets and stays there until the run
//! ends, which a slow arrival does not.
//!
//! A sample is **stuck** when at least one UAV is not within `termination.tolerance_m` of its
//! target and every such UAV moves slower than [`DEADLOCK_SPEED_M_S`] (UAVs already at their
//! targets may move: they may be making room). A run that did not reach its targets is
//! **deadlocked** when its samples are stuck without a break from some time t_d to the run's
//! end, and the run's end is at least [`DEADLOCK_HOLD_S`] after t_d; t_d is the
//! `deadlock_time_s` column. A stall that ends before the run does is not a deadlock: the UAVs
//! got going again.

use planners::{UavState, Vec3};

/// 0.05 m/s: an eighth of the paper's velocity bound (0.4 m/s per axis), and at most 10 cm
/// covered over [`DEADLOCK_HOLD_S`] — a UAV this slow for that long is not on its way.
pub const DEADLOCK_SPEED_M_S: f64 = 0.05;

/// 2 s: 2.5 horizons of the paper (T = 0.8 s), 50 of its control steps and 10 of `luis_qp`'s
/// replanning periods, so that a planner that pauses to replan is not taken for stuck.
pub const DEADLOCK_HOLD_S: f64 = 2.0;

/// Whether a sample is stuck (module documentation).
fn stuck(states: &[UavState], targets: &[Vec3], tolerance_m: f64) -> bool {
    let mut away = states.iter().zip(targets).filter(|(u, t)| (u.p - *t).norm() >= tolerance_m).peekable();
    away.peek().is_some() && away.all(|(u, _)| u.v.norm() < DEADLOCK_SPEED_M_S)
}

/// The stall at the end of a run, taken sample by sample in time order.
#[derive(Debug, Clone)]
pub struct Stall {
    targets: Vec<Vec3>,
    tolerance_m: f64,
    /// The first sample of the unbroken run of stuck samples that reaches the latest one.
    stuck_since_s: Option<f64>,
    last_s: Option<f64>,
}

impl Stall {
    pub fn new(targets: &[Vec3], tolerance_m: f64) -> Self {
        Self { targets: targets.to_vec(), tolerance_m, stuck_since_s: None, last_s: None }
    }

    pub fn push(&mut self, time_s: f64, states: &[UavState]) {
        if !stuck(states, &self.targets, self.tolerance_m) {
            self.stuck_since_s = None;
        } else if self.stuck_since_s.is_none() {
            self.stuck_since_s = Some(time_s);
        }
        self.last_s = Some(time_s);
    }

    /// t_d of a run that did not reach its targets (module documentation), `None` if it is not
    /// deadlocked.
    pub fn deadlock_time_s(&self, reached: bool) -> Option<f64> {
        let (t_d, end) = (self.stuck_since_s?, self.last_s?);
        (!reached && end - t_d >= DEADLOCK_HOLD_S).then_some(t_d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samples::Sample;

    fn deadlock_time_s(samples: &[Sample], targets: &[Vec3], tolerance_m: f64, reached: bool) -> Option<f64> {
        let mut s = Stall::new(targets, tolerance_m);
        samples.iter().for_each(|x| s.push(x.time_s, &x.states));
        s.deadlock_time_s(reached)
    }

    fn at(t: f64, ps: &[(f64, f64)]) -> Sample {
        Sample { time_s: t, states: ps.iter().map(|&(x, vx)| UavState { p: Vec3::new(x, 0.0, 1.0), v: Vec3::new(vx, 0.0, 0.0) }).collect() }
    }

    #[test]
    fn a_pair_at_rest_short_of_its_targets_is_deadlocked() {
        let targets = [Vec3::new(2.0, 0.0, 1.0), Vec3::new(-2.0, 0.0, 1.0)];
        // Approach for 1 s, then at rest facing each other for 3 s.
        let mut s: Vec<Sample> =
            (0..10).map(|k| at(k as f64 * 0.1, &[(-1.0 + 0.05 * k as f64, 0.5), (1.0 - 0.05 * k as f64, -0.5)])).collect();
        s.extend((10..=40).map(|k| at(k as f64 * 0.1, &[(-0.5, 0.01), (0.5, -0.01)])));
        let t_d = deadlock_time_s(&s, &targets, 0.05, false).unwrap();
        assert!((t_d - 1.0).abs() < 1e-12, "{t_d}");
        // A run that reached is never deadlocked; a stall shorter than the hold is not one.
        assert_eq!(deadlock_time_s(&s, &targets, 0.05, true), None);
        assert_eq!(deadlock_time_s(&s[..25], &targets, 0.05, false), None);
        // Moving again before the end: no deadlock.
        let mut moving = s.clone();
        moving.push(at(4.1, &[(-0.45, 0.5), (0.45, -0.5)]));
        assert_eq!(deadlock_time_s(&moving, &targets, 0.05, false), None);
        // A UAV at its target may move; the other, at rest short of its own, is stuck.
        let one = [Vec3::new(-0.5, 0.0, 1.0), Vec3::new(-2.0, 0.0, 1.0)];
        let parked: Vec<Sample> = (0..=30).map(|k| at(k as f64 * 0.1, &[(-0.5, 0.3), (0.5, 0.0)])).collect();
        assert_eq!(deadlock_time_s(&parked, &one, 0.05, false), Some(0.0));
    }
}
