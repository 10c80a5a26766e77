//! How the swarm got to its targets: makespan and path length over the straight line, the
//! two figures the multi-robot benchmarks report beside the success rate.

use planners::{UavState, Vec3};

/// Makespan and path lengths, taken sample by sample (the runner's samples: every step's start,
/// then the final state), so that a run need not keep its positions.
#[derive(Debug, Clone)]
pub struct Arrival {
    targets: Vec<Vec3>,
    tolerance_m: f64,
    /// When each UAV first came within the tolerance of its target (NaN: not yet).
    first_arrival_s: Vec<f64>,
    start: Vec<Vec3>,
    last: Vec<Vec3>,
    flown_m: Vec<f64>,
}

impl Arrival {
    pub fn new(targets: &[Vec3], tolerance_m: f64) -> Self {
        Self {
            targets: targets.to_vec(),
            tolerance_m,
            first_arrival_s: vec![f64::NAN; targets.len()],
            start: Vec::new(),
            last: Vec::new(),
            flown_m: vec![0.0; targets.len()],
        }
    }

    /// Takes the next sample, in time order.
    pub fn push(&mut self, time_s: f64, states: &[UavState]) {
        for (i, (u, t)) in states.iter().zip(&self.targets).enumerate() {
            if self.first_arrival_s[i].is_nan() && (u.p - t).norm() < self.tolerance_m {
                self.first_arrival_s[i] = time_s;
            }
        }
        if self.start.is_empty() {
            self.start = states.iter().map(|u| u.p).collect();
        } else {
            for ((f, prev), u) in self.flown_m.iter_mut().zip(&self.last).zip(states) {
                *f += (u.p - prev).norm();
            }
        }
        self.last.clear();
        self.last.extend(states.iter().map(|u| u.p));
    }

    /// The time the last UAV first came within `tolerance_m` of its target (the same test as
    /// the runner's `reached`), over the samples; `None` when the run did not reach its
    /// targets. It can be earlier than `t_final_s`: the run ends only when every UAV is within
    /// the tolerance at once, and one that arrived may have drifted out again meanwhile.
    pub fn makespan_s(&self, reached: bool) -> Option<f64> {
        reached.then(|| self.first_arrival_s.iter().copied().fold(f64::NEG_INFINITY, f64::max))
    }

    /// Mean over UAVs of (length of the polyline through the UAV's sampled positions ÷ the
    /// straight-line distance from its start to its target). A UAV that starts within
    /// `tolerance_m` of its target has no meaningful ratio and is left out; NaN if every UAV
    /// is, or without samples. Over the whole run, arrived or not: a UAV that stopped short can
    /// score below 1.
    pub fn path_length_ratio(&self) -> f64 {
        if self.start.is_empty() {
            return f64::NAN;
        }
        let ratios = self.targets.iter().enumerate().filter_map(|(i, target)| {
            let straight = (target - self.start[i]).norm();
            (straight >= self.tolerance_m).then(|| self.flown_m[i] / straight)
        });
        crate::descriptive::mean(ratios)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samples::Sample;

    /// Two UAVs at x(t): one flies 0 → 2 m at 0.5 m/s and overshoots to 2.1 m before settling
    /// back at 2 m; the other starts on its target and stays.
    fn flight() -> (Vec<Sample>, [Vec3; 2]) {
        let x = |t: f64| {
            if t <= 4.0 {
                0.5 * t
            } else if t <= 4.2 {
                2.0 + 0.5 * (t - 4.0)
            } else {
                2.1 - 0.5 * (t - 4.2).min(0.2)
            }
        };
        let s = (0..=50)
            .map(|k| {
                let t = k as f64 * 0.1;
                let st = |p: Vec3| UavState { p, v: Vec3::zeros() };
                Sample { time_s: t, states: vec![st(Vec3::new(x(t), 0.0, 1.0)), st(Vec3::new(5.0, 0.0, 1.0))] }
            })
            .collect();
        (s, [Vec3::new(2.0, 0.0, 1.0), Vec3::new(5.0, 0.0, 1.0)])
    }

    #[test]
    fn makespan_and_path_ratio_of_a_straight_flight() {
        let (s, targets) = flight();
        let of = |s: &[Sample], targets: &[Vec3]| {
            let mut a = Arrival::new(targets, 0.04);
            s.iter().for_each(|x| a.push(x.time_s, &x.states));
            a
        };
        // First within 0.04 m of x = 2 at the first sample with 0.5·t > 1.96, t = 4.0 s.
        let m = of(&s, &targets).makespan_s(true).unwrap();
        assert!((m - 4.0).abs() < 1e-9, "{m}");
        assert_eq!(of(&s, &targets).makespan_s(false), None);
        // Flown 2.0 + 0.1 out + 0.1 back = 2.2 m over 2 m; the UAV on its target is left out.
        let r = of(&s, &targets).path_length_ratio();
        assert!((r - 1.1).abs() < 1e-9, "{r}");
        assert!(of(&s[..1], &targets).path_length_ratio().abs() < 1e-12);
        let at_start = [s[0].states[0].p, s[0].states[1].p];
        assert!(of(&s, &at_start).path_length_ratio().is_nan());
    }
}
