//! The communication model: what each UAV receives of its neighbours' plans.
//!
//! At step t every UAV j broadcasts p̂_j(τ | t), its previous plan's inputs shifted by Δ and
//! Euler-integrated from its current state (Algorithm 1, step 3; hover at t = 0, Remark 3).
//! Here delivery is ideal and all-to-all: every other UAV receives it at once (age 0).

use planners::trajectory::Trajectory;
use planners::{NeighbourInfo, UavState};

/// Broadcast state between steps.
pub struct Communication {
    stages: usize,
    h: f64,
    delta: f64,
    last_plans: Vec<Option<Trajectory>>,
}

impl Communication {
    pub fn new(n_uavs: usize, stages: usize, h: f64, delta: f64) -> Self {
        Self { stages, h, delta, last_plans: vec![None; n_uavs] }
    }

    /// The broadcasts of this step, one per UAV.
    pub fn broadcasts(&self, states: &[UavState]) -> Vec<Trajectory> {
        states
            .iter()
            .zip(&self.last_plans)
            .map(|(s, plan)| match plan {
                Some(plan) => plan.shifted(s.p, s.v, self.delta),
                None => Trajectory::hover(s.p, s.v, self.stages, self.h),
            })
            .collect()
    }

    /// For each receiver i, the broadcasts of every other UAV.
    pub fn deliver(&self, states: &[UavState]) -> Vec<Vec<NeighbourInfo>> {
        let b = self.broadcasts(states);
        (0..states.len())
            .map(|i| {
                (0..states.len())
                    .filter(|&j| j != i)
                    .map(|j| NeighbourInfo { id: j, trajectory: b[j].clone(), age_s: 0.0 })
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

    #[test]
    fn first_broadcast_is_hover_then_the_shifted_plan() {
        let s = [UavState { p: Vec3::zeros(), v: Vec3::new(0.1, 0.0, 0.0) }, UavState { p: Vec3::new(1.0, 0.0, 0.0), v: Vec3::zeros() }];
        let mut c = Communication::new(2, 4, 0.1, 0.1);
        let d = c.deliver(&s);
        assert_eq!(d[0].len(), 1);
        assert_eq!(d[0][0].id, 1);
        assert!(d[0][0].trajectory.a.iter().all(|a| a.norm() == 0.0));
        let plan = Trajectory::rollout(Vec3::zeros(), Vec3::zeros(), (0..4).map(|q| Vec3::new(q as f64, 0.0, 0.0)).collect(), 0.1);
        c.publish([plan.clone(), plan]);
        let b = c.broadcasts(&s);
        // Inputs advanced by one stage, last held.
        let ax: Vec<f64> = b[0].a.iter().map(|a| a.x).collect();
        assert_eq!(ax, vec![1.0, 2.0, 3.0, 3.0]);
        assert_eq!(b[0].p[0], s[0].p);
    }
}
