//! The communication model: what each UAV receives of its neighbours' plans, and how old it is.
//!
//! At step t every UAV j broadcasts p̂_j(τ | t): its previous plan's inputs shifted by Δ and
//! Euler-integrated from its current state (Algorithm 1, step 3; hover at t = 0, Remark 3).
//! A broadcast made at t_b reaches each receiver at t_b + `delay_s` unless it is lost, each
//! (broadcast, receiver) independently with probability `loss_probability` (seeded). A receiver
//! uses the last broadcast it has received, re-indexed by its age t − t_b (positions
//! interpolated within the predicted trajectory, [`Trajectory::aged`]), so delays that are not
//! multiples of Δ are honoured exactly. Before anything arrives, a receiver assumes the sender
//! hovers at its initial state.

use planners::trajectory::Trajectory;
use planners::{NeighbourInfo, UavState};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use std::sync::Arc;

/// The `[comm]` section of an experiment file.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CommSpec {
    /// Latency of every broadcast, s (d_c of the paper's Figs. 13–14).
    pub delay_s: f64,
    /// Probability that a broadcast is lost for a receiver.
    pub loss_probability: f64,
}

impl CommSpec {
    pub fn validate(&self) -> Result<(), planners::FieldError> {
        planners::scenario::validate::non_negative("comm.delay_s", self.delay_s)?;
        let p = self.loss_probability;
        if !(0.0..1.0).contains(&p) {
            return Err(planners::FieldError::new("comm.loss_probability", format!("expected a probability in [0, 1), got {p}")));
        }
        Ok(())
    }
}

/// Broadcast state between steps.
pub struct Communication {
    spec: CommSpec,
    stages: usize,
    h: f64,
    delta: f64,
    initial: Vec<UavState>,
    last_plans: Vec<Option<Trajectory>>,
    /// Per sender: broadcasts made but not yet delivered, oldest first.
    in_flight: Vec<VecDeque<(f64, Arc<Trajectory>)>>,
    /// received[i][j]: the newest broadcast of j that i has received.
    received: Vec<Vec<Option<(f64, Arc<Trajectory>)>>>,
    rng: ChaCha8Rng,
}

impl Communication {
    pub fn new(initial: &[UavState], stages: usize, h: f64, delta: f64, spec: CommSpec, seed: u64) -> Self {
        let n = initial.len();
        Self {
            spec,
            stages,
            h,
            delta,
            initial: initial.to_vec(),
            last_plans: vec![None; n],
            in_flight: vec![VecDeque::new(); n],
            received: vec![vec![None; n]; n],
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0xC0_11_u64),
        }
    }

    /// This step's broadcast of every UAV.
    fn broadcasts(&self, states: &[UavState]) -> Vec<Trajectory> {
        states
            .iter()
            .zip(&self.last_plans)
            .map(|(s, plan)| match plan {
                Some(plan) => plan.shifted(s.p, s.v, self.delta),
                None => Trajectory::hover(s.p, s.v, self.stages, self.h),
            })
            .collect()
    }

    /// Makes this step's broadcasts, delivers what has arrived by `t`, and returns for each
    /// receiver i what it knows of every other UAV.
    pub fn deliver(&mut self, states: &[UavState], t: f64) -> Vec<Vec<NeighbourInfo>> {
        let n = states.len();
        for (j, b) in self.broadcasts(states).into_iter().enumerate() {
            self.in_flight[j].push_back((t, Arc::new(b)));
        }
        // A small tolerance keeps t_b + d = t (d a multiple of Δ) on time despite rounding.
        let arrived_by = t - self.spec.delay_s + 1e-9;
        for j in 0..n {
            while self.in_flight[j].front().is_some_and(|(tb, _)| *tb <= arrived_by) {
                let (tb, traj) = self.in_flight[j].pop_front().expect("front exists");
                for i in (0..n).filter(|&i| i != j) {
                    let lost = self.spec.loss_probability > 0.0 && self.rng.random::<f64>() < self.spec.loss_probability;
                    if !lost {
                        self.received[i][j] = Some((tb, traj.clone()));
                    }
                }
            }
        }
        (0..n)
            .map(|i| {
                (0..n)
                    .filter(|&j| j != i)
                    .map(|j| match &self.received[i][j] {
                        Some((tb, traj)) => {
                            let age_s = t - tb;
                            let trajectory = if age_s.abs() < 1e-12 { (**traj).clone() } else { traj.aged(age_s) };
                            NeighbourInfo { id: j, trajectory, age_s }
                        }
                        None => {
                            let s = self.initial[j];
                            NeighbourInfo { id: j, trajectory: Trajectory::hover(s.p, s.v, self.stages, self.h), age_s: t }
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// Stores the plans made at this step; the next step's broadcasts shift them.
    pub fn publish(&mut self, plans: impl IntoIterator<Item = Trajectory>) {
        for (slot, p) in self.last_plans.iter_mut().zip(plans) {
            *slot = Some(p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use planners::Vec3;

    fn two() -> [UavState; 2] {
        [UavState { p: Vec3::zeros(), v: Vec3::new(0.1, 0.0, 0.0) }, UavState { p: Vec3::new(1.0, 0.0, 0.0), v: Vec3::zeros() }]
    }

    fn ramp() -> Trajectory {
        Trajectory::rollout(Vec3::zeros(), Vec3::zeros(), (0..4).map(|q| Vec3::new(q as f64, 0.0, 0.0)).collect(), 0.1)
    }

    #[test]
    fn first_broadcast_is_hover_then_the_shifted_plan() {
        let s = two();
        let mut c = Communication::new(&s, 4, 0.1, 0.1, CommSpec::default(), 0);
        let d = c.deliver(&s, 0.0);
        assert_eq!(d[0].len(), 1);
        assert_eq!((d[0][0].id, d[0][0].age_s), (1, 0.0));
        assert!(d[0][0].trajectory.a.iter().all(|a| a.norm() == 0.0));
        c.publish([ramp(), ramp()]);
        let d = c.deliver(&s, 0.1);
        // Inputs advanced by one stage, last held, rooted at the sender's current state.
        let ax: Vec<f64> = d[1][0].trajectory.a.iter().map(|a| a.x).collect();
        assert_eq!(ax, vec![1.0, 2.0, 3.0, 3.0]);
        assert_eq!(d[1][0].trajectory.p[0], s[0].p);
    }

    #[test]
    fn delayed_broadcasts_arrive_late_with_their_age() {
        let s = two();
        // 0.25 s delay with Δ = 0.1: not a multiple of Δ.
        let spec = CommSpec { delay_s: 0.25, loss_probability: 0.0 };
        let mut c = Communication::new(&s, 4, 0.1, 0.1, spec, 0);
        for k in 0..6 {
            let t = k as f64 * 0.1;
            let d = c.deliver(&s, t);
            let age = d[0][0].age_s;
            if t < 0.25 {
                // Nothing has arrived: the initial-state assumption, aged since t = 0.
                assert!((age - t).abs() < 1e-12, "t = {t}: age {age}");
            } else {
                // The newest broadcast made at t_b ≤ t − 0.25, i.e. age in [0.25, 0.35).
                assert!((0.25 - 1e-9..0.35).contains(&age), "t = {t}: age {age}");
                let tb = ((t - 0.25) / 0.1 + 1e-9).floor() * 0.1;
                assert!((age - (t - tb)).abs() < 1e-9);
            }
            c.publish([ramp(), ramp()]);
        }
    }

    #[test]
    fn aged_positions_are_interpolated_in_the_broadcast() {
        let traj = ramp();
        let aged = traj.aged(0.15);
        // Node 0 of the aged trajectory is the broadcast's position at 0.15 s.
        assert!((aged.p[0] - traj.position_at(0.15)).norm() < 1e-15);
        assert!((aged.p[0].x - 0.5 * (traj.p[1].x + traj.p[2].x)).abs() < 1e-12);
    }

    #[test]
    fn lost_broadcasts_leave_the_last_one_aging() {
        let s = two();
        let spec = CommSpec { delay_s: 0.0, loss_probability: 0.5 };
        let mut c = Communication::new(&s, 4, 0.1, 0.1, spec, 42);
        let mut ages = Vec::new();
        for k in 0..200 {
            let d = c.deliver(&s, k as f64 * 0.1);
            ages.push(d[0][0].age_s);
            c.publish([ramp(), ramp()]);
        }
        // Every age is a whole number of steps; about half the broadcasts are lost.
        assert!(ages.iter().all(|a| ((a / 0.1).round() * 0.1 - a).abs() < 1e-9));
        let fresh = ages.iter().filter(|a| **a < 1e-9).count();
        assert!((70..130).contains(&fresh), "{fresh} of 200 received with p = 0.5");
        // Same seed, same losses.
        let mut c2 = Communication::new(&s, 4, 0.1, 0.1, spec, 42);
        let again: Vec<f64> = (0..200).map(|k| { let a = c2.deliver(&s, k as f64 * 0.1)[0][0].age_s; c2.publish([ramp(), ramp()]); a }).collect();
        assert_eq!(ages, again);
    }
}
