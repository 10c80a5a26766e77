//! The communication model: what each UAV receives of its neighbours' plans, and how old it is.
//!
//! Every UAV j broadcasts p̂_j(τ | t_b): its latest plan's inputs shifted to t_b and
//! Euler-integrated from its state at t_b (Algorithm 1, step 3; hover before its first plan,
//! Remark 3). With a latency d, what a receiver has at its control instant t is the broadcast
//! "as of" t_b = t − d. Broadcasting is continuous, so a delay that is not a multiple of Δ is
//! honoured exactly: the sender's state at t_b is the plant's state within the step (exact
//! double integrator with the applied acceleration), its plan is the one made at the last step
//! before t_b, shifted by the time since. The receiver re-indexes the broadcast by its age
//! t − t_b (positions interpolated within the prediction, [`Trajectory::aged`]). Each
//! (sender, receiver, instant) delivery is lost with probability `loss_probability` (seeded);
//! a receiver then keeps the last prediction it got, aged. Before anything arrives, a receiver
//! assumes the sender hovers at its initial state. With d = 0 and no loss this is the ideal
//! exchange of Algorithm 1.
//!
//! With a communication radius (scenario `[communication] radius_m`), sender j reaches only
//! the receivers within that radius of it at the receiver's control instant (3-D distance
//! between current positions, found through [`SpatialGrid`]), so a step costs O(n·k) for k
//! neighbours in range instead of O(n²). Without one every UAV reaches every other.

use planners::dynamics::exact_step;
use planners::neighbours::SpatialGrid;
use planners::trajectory::Trajectory;
use planners::{NeighbourInfo, UavState, Vec3};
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

/// One step of a sender, kept while a delayed receiver may still need it.
#[derive(Debug, Clone)]
struct Sent {
    t: f64,
    state: UavState,
    /// The acceleration the plant applied over the step (input + disturbance).
    accel: Vec3,
    plan: Trajectory,
}

/// Broadcast state between steps.
pub struct Communication {
    spec: CommSpec,
    stages: usize,
    h: f64,
    delta: f64,
    initial: Vec<UavState>,
    /// Per sender, its recent steps, oldest first.
    history: Vec<VecDeque<Sent>>,
    /// received[i]: (j, t_b, broadcast) for the newest broadcast of each sender j that i has
    /// received, sorted by j (only the senders i has ever been in range of have an entry; a
    /// few dozen at most, so a sorted list beats a hash map's per-access hashing).
    received: Vec<Vec<(usize, f64, Arc<Trajectory>)>>,
    /// Communication radius, m; `None` = all-to-all.
    radius_m: Option<f64>,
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
            history: vec![VecDeque::new(); n],
            received: vec![Vec::new(); n],
            radius_m: None,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0xC011),
        }
    }

    /// Limits delivery to the UAVs within `radius_m` of each other (`None`: all-to-all).
    pub fn with_radius(mut self, radius_m: Option<f64>) -> Self {
        self.radius_m = radius_m;
        self
    }

    /// For every UAV, the others it exchanges broadcasts with at these states, ascending.
    /// The relation is symmetric, so `links[j]` are also j's receivers.
    fn links(&self, states: &[UavState]) -> Vec<Vec<usize>> {
        let n = self.initial.len();
        match self.radius_m {
            None => (0..n).map(|i| (0..n).filter(|&j| j != i).collect()).collect(),
            Some(r) => {
                let points: Vec<Vec3> = states.iter().map(|s| s.p).collect();
                SpatialGrid::new(&points, r).neighbour_lists(r)
            }
        }
    }

    /// Sender j's broadcast as of time `tb`.
    fn broadcast(&self, j: usize, tb: f64) -> Trajectory {
        // The last step strictly before tb (a plan made at tb itself is not yet broadcast).
        match self.history[j].iter().rev().find(|s| s.t < tb - 1e-12) {
            Some(s) => {
                let dt = tb - s.t;
                let (p, v) = exact_step(&s.state.p, &s.state.v, &s.accel, dt);
                s.plan.shifted(p, v, dt)
            }
            None => {
                let s = self.initial[j];
                Trajectory::hover(s.p, s.v, self.stages, self.h)
            }
        }
    }

    /// What each receiver knows, at its control instant `t`, of the UAVs in range of it
    /// (every other UAV without a radius), in ascending sender order. `states` are the
    /// current states, which decide who is in range.
    pub fn deliver(&mut self, t: f64, states: &[UavState]) -> Vec<Vec<NeighbourInfo>> {
        let tb = (t - self.spec.delay_s).max(0.0);
        let links = self.links(states);
        for (j, receivers) in links.iter().enumerate() {
            if receivers.is_empty() {
                continue;
            }
            let b = Arc::new(self.broadcast(j, tb));
            for &i in receivers {
                let lost = self.spec.loss_probability > 0.0 && self.rng.random::<f64>() < self.spec.loss_probability;
                if !lost {
                    let got = &mut self.received[i];
                    match got.binary_search_by_key(&j, |e| e.0) {
                        Ok(k) => got[k] = (j, tb, b.clone()),
                        Err(k) => got.insert(k, (j, tb, b.clone())),
                    }
                }
            }
        }
        links
            .iter()
            .enumerate()
            .map(|(i, senders)| {
                senders
                    .iter()
                    .map(|&j| {
                        let got = &self.received[i];
                        let (tb, traj) = match got.binary_search_by_key(&j, |e| e.0) {
                            Ok(k) => (got[k].1, got[k].2.clone()),
                            Err(_) => {
                                let s = self.initial[j];
                                (0.0, Arc::new(Trajectory::hover(s.p, s.v, self.stages, self.h)))
                            }
                        };
                        let age_s = t - tb;
                        let trajectory = if age_s.abs() < 1e-12 { traj } else { Arc::new(traj.aged(age_s)) };
                        NeighbourInfo { id: j, trajectory, age_s }
                    })
                    .collect()
            })
            .collect()
    }

    /// Records the step made at `t`: the states it started from, the accelerations the plant
    /// applied, and the plans.
    pub fn record(&mut self, t: f64, states: &[UavState], accels: &[Vec3], plans: impl IntoIterator<Item = Trajectory>) {
        // Keep what a receiver delayed by d may still ask for: steps from t − d − Δ on.
        let keep_from = t - self.spec.delay_s - 2.0 * self.delta;
        for (j, plan) in plans.into_iter().enumerate() {
            let h = &mut self.history[j];
            h.push_back(Sent { t, state: states[j], accel: accels[j], plan });
            while h.len() > 1 && h[1].t <= keep_from {
                h.pop_front();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn two() -> [UavState; 2] {
        [UavState { p: Vec3::zeros(), v: Vec3::new(0.1, 0.0, 0.0) }, UavState { p: Vec3::new(1.0, 0.0, 0.0), v: Vec3::zeros() }]
    }

    fn ramp() -> Trajectory {
        Trajectory::rollout(Vec3::zeros(), Vec3::zeros(), (0..4).map(|q| Vec3::new(q as f64, 0.0, 0.0)).collect(), 0.1)
    }

    /// Advances the two UAVs one step of 0.1 s with the ramp plan's first input.
    fn step(c: &mut Communication, s: &mut [UavState; 2], t: f64) {
        let a = [Vec3::zeros(), Vec3::zeros()];
        c.record(t, s, &a, [ramp(), ramp()]);
        for x in s.iter_mut() {
            let (p, v) = exact_step(&x.p, &x.v, &Vec3::zeros(), 0.1);
            *x = UavState { p, v };
        }
    }

    /// Who hears whom through the grid is exactly the brute-force "within the radius" relation,
    /// on random swarms (dense and clustered, radii below and above the spacing).
    #[test]
    fn links_match_brute_force_on_random_swarms() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for trial in 0..80 {
            let n = rng.random_range(1..250);
            let extent = rng.random_range(0.2..40.0);
            let states: Vec<UavState> = (0..n)
                .map(|_| UavState {
                    p: Vec3::new(rng.random_range(-extent..extent), rng.random_range(-extent..extent) * 0.1, rng.random_range(0.5..1.5)),
                    v: Vec3::zeros(),
                })
                .collect();
            let r = rng.random_range(0.05..4.0);
            let c = Communication::new(&states, 4, 0.1, 0.1, CommSpec::default(), 0).with_radius(Some(r));
            let brute: Vec<Vec<usize>> =
                (0..n).map(|i| (0..n).filter(|&j| j != i && (states[j].p - states[i].p).norm() <= r).collect()).collect();
            assert_eq!(c.links(&states), brute, "trial {trial}");
        }
    }

    /// With losses, a receiver's store of broadcasts (sorted by sender) gives what a map from
    /// sender to newest broadcast gives: the age of each delivery is the time since the last
    /// delivery that was not lost, per (sender, receiver) pair, in a swarm where links change.
    #[test]
    fn lossy_deliveries_age_per_pair_as_a_map_would() {
        let spec = CommSpec { delay_s: 0.0, loss_probability: 0.4 };
        let mut s: Vec<UavState> = (0..12).map(|k| UavState { p: Vec3::new(k as f64 * 0.5, 0.0, 1.0), v: Vec3::zeros() }).collect();
        let mut c = Communication::new(&s, 4, 0.1, 0.1, spec, 9).with_radius(Some(1.2));
        let mut last_fresh: HashMap<(usize, usize), f64> = HashMap::new();
        for k in 0..60 {
            let t = k as f64 * 0.1;
            let d = c.deliver(t, &s);
            for (i, nbs) in d.iter().enumerate() {
                for nb in nbs {
                    if nb.age_s.abs() < 1e-12 {
                        last_fresh.insert((i, nb.id), t);
                    } else {
                        // Never received: hover from the initial state, aged since t = 0.
                        let since = last_fresh.get(&(i, nb.id)).copied().unwrap_or(0.0);
                        assert!((nb.age_s - (t - since)).abs() < 1e-9, "t = {t}, {i} <- {}: age {}", nb.id, nb.age_s);
                    }
                }
            }
            let plans: Vec<Trajectory> = (0..12).map(|_| ramp()).collect();
            c.record(t, &s, &vec![Vec3::zeros(); 12], plans);
            // The swarm stretches: links break as it goes.
            for (j, x) in s.iter_mut().enumerate() {
                x.p.x += 0.002 * j as f64;
            }
        }
    }

    #[test]
    fn first_broadcast_is_hover_then_the_shifted_plan() {
        let mut s = two();
        let mut c = Communication::new(&s, 4, 0.1, 0.1, CommSpec::default(), 0);
        let d = c.deliver(0.0, &s);
        assert_eq!(d[0].len(), 1);
        assert_eq!((d[0][0].id, d[0][0].age_s), (1, 0.0));
        assert!(d[0][0].trajectory.a.iter().all(|a| a.norm() == 0.0));
        step(&mut c, &mut s, 0.0);
        let d = c.deliver(0.1, &s);
        // Inputs advanced by one stage, last held, rooted at the sender's current state.
        let ax: Vec<f64> = d[1][0].trajectory.a.iter().map(|a| a.x).collect();
        assert_eq!(ax, vec![1.0, 2.0, 3.0, 3.0]);
        assert!((d[1][0].trajectory.p[0] - s[0].p).norm() < 1e-15);
        assert_eq!(d[1][0].age_s, 0.0);
    }

    #[test]
    fn delayed_broadcasts_are_taken_as_of_t_minus_d_and_aged() {
        let mut s = two();
        // 0.025 s delay with Δ = 0.1: not a multiple of Δ.
        let spec = CommSpec { delay_s: 0.025, loss_probability: 0.0 };
        let mut c = Communication::new(&s, 4, 0.1, 0.1, spec, 0);
        let d = c.deliver(0.0, &s);
        assert_eq!(d[0][0].age_s, 0.0, "before t = d the initial state is all there is");
        step(&mut c, &mut s, 0.0);
        let d = c.deliver(0.1, &s);
        let nb = &d[1][0];
        assert!((nb.age_s - 0.025).abs() < 1e-12, "age {}", nb.age_s);
        // As of t_b = 0.075: UAV 0 had moved 0.1·0.075 along x; the plan was shifted by 0.075
        // (stage 0 input, as 0.075 < h) and the result re-indexed by the age 0.025.
        let tb_plan = ramp().shifted(Vec3::new(0.0075, 0.0, 0.0), Vec3::new(0.1, 0.0, 0.0), 0.075);
        assert!((nb.trajectory.p[0] - tb_plan.position_at(0.025)).norm() < 1e-12);
        // A longer delay reaches further back.
        let spec = CommSpec { delay_s: 0.175, loss_probability: 0.0 };
        let mut s = two();
        let mut c = Communication::new(&s, 4, 0.1, 0.1, spec, 0);
        for k in 0..4 {
            let t = k as f64 * 0.1;
            let d = c.deliver(t, &s);
            let want = if t < 0.175 { t } else { 0.175 };
            assert!((d[0][0].age_s - want).abs() < 1e-12, "t = {t}: age {}", d[0][0].age_s);
            step(&mut c, &mut s, t);
        }
    }

    #[test]
    fn aged_positions_are_interpolated_in_the_broadcast() {
        let traj = ramp();
        let aged = traj.aged(0.15);
        assert!((aged.p[0] - traj.position_at(0.15)).norm() < 1e-15);
        assert!((aged.p[0].x - 0.5 * (traj.p[1].x + traj.p[2].x)).abs() < 1e-12);
    }

    #[test]
    fn lost_broadcasts_leave_the_last_one_aging() {
        let spec = CommSpec { delay_s: 0.0, loss_probability: 0.5 };
        let ages = |seed: u64| -> Vec<f64> {
            let mut s = two();
            let mut c = Communication::new(&s, 4, 0.1, 0.1, spec, seed);
            (0..200)
                .map(|k| {
                    let t = k as f64 * 0.1;
                    let a = c.deliver(t, &s)[0][0].age_s;
                    step(&mut c, &mut s, t);
                    a
                })
                .collect()
        };
        let a = ages(42);
        // Every age is a whole number of steps; about half the deliveries are lost.
        assert!(a.iter().all(|x| ((x / 0.1).round() * 0.1 - x).abs() < 1e-9));
        let fresh = a.iter().filter(|x| **x < 1e-9).count();
        assert!((70..130).contains(&fresh), "{fresh} of 200 received with p = 0.5");
        assert_eq!(a, ages(42), "same seed, same losses");
        assert_ne!(a, ages(43));
    }
}
