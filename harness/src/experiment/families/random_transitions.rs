//! `random_transitions`: random start and goal sets in a box with a minimum separation, the
//! evaluation of Luis & Schoellig (RA-L 2019; `randomTest` of carlosluis/multiagent_planning):
//! sweep `family.uavs` to get success rate against the number of agents.
//!
//! As in `randomTest`: the starts are drawn one after the other uniformly in the box
//! [box_min, box_max], a candidate closer than `min_separation_m` (Euclidean) to an accepted
//! start is thrown away and counted; the goals are drawn the same way, independently; agent i
//! flies from start i to goal i. (`randomTest` allows an ellipsoidal metric and restarts the
//! whole set after 200 000 failed candidates; here the metric is Euclidean, like ξ_pr, and
//! [`MAX_DRAWS`](super::MAX_DRAWS) failed candidates for one agent are an error naming
//! `family.uavs`.)
//!
//! | parameter | default | meaning |
//! |---|---|---|
//! | `uavs` | 8 | n |
//! | `box_min` | [−2.5, −2.5, 0.2] | lower corner of the box, m (their `pmin` in `dmpc_ellipsoid.m` and `dmpc_hard.m`) |
//! | `box_max` | [2.5, 2.5, 2.2] | upper corner, m (their `pmax`) |
//! | `min_separation_m` | 0.75 | their `rmin_init`; at least ξ_pr |
//!
//! No obstacles, no formation (an empty `[formation]`: the agents swap into an unrelated
//! set, they keep no shape; `rms_formation_error` is NaN), at rest at both ends; time cap
//! 2·(longest straight line)/v_max + 20 s. The paper's NMPC parameters (v_z and a_z bounds
//! included) stay, so the box's 2 m of height costs time.

use super::draw::{redraw, time_cap_s};
use super::{params, Built, Family, MAX_DRAWS};
use planners::scenario::{Formation, UavSpec};
use planners::{FieldError, Scenario, Vec3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    #[serde(default = "uavs")]
    uavs: usize,
    #[serde(default = "box_min")]
    box_min: [f64; 3],
    #[serde(default = "box_max")]
    box_max: [f64; 3],
    #[serde(default = "min_separation")]
    min_separation_m: f64,
}

fn uavs() -> usize {
    8
}

fn box_min() -> [f64; 3] {
    [-2.5, -2.5, 0.2]
}

fn box_max() -> [f64; 3] {
    [2.5, 2.5, 2.2]
}

fn min_separation() -> f64 {
    0.75
}

pub struct RandomTransitions {
    base: Scenario,
    n: usize,
    lo: Vec3,
    hi: Vec3,
    sep: f64,
}

impl RandomTransitions {
    pub fn new(base: &Scenario, table: &toml::Table) -> Result<Self, FieldError> {
        let p: Params = params(table)?;
        let max = 10_000;
        if p.uavs == 0 || p.uavs > max {
            return Err(FieldError::new("family.uavs", format!("expected 1..={max} UAVs, got {}", p.uavs)));
        }
        for (k, (a, b)) in p.box_min.iter().zip(&p.box_max).enumerate() {
            if !(a.is_finite() && b.is_finite() && a < b && a.abs() <= 1e4 && b.abs() <= 1e4) {
                return Err(FieldError::new(
                    format!("family.box_max[{k}]"),
                    format!("expected box_min[{k}] < box_max[{k}], both within ±1e4 m, got {a} and {b}"),
                ));
            }
        }
        let sep = p.min_separation_m;
        if !(sep.is_finite() && sep >= base.safety.xi_pr && sep <= 1e3) {
            return Err(FieldError::new(
                "family.min_separation_m",
                format!("expected a distance in [xi_pr = {}, 1000] m, got {sep}", base.safety.xi_pr),
            ));
        }
        Ok(Self { base: base.clone(), n: p.uavs, lo: Vec3::from(p.box_min), hi: Vec3::from(p.box_max), sep })
    }

    /// n points in the box, pairwise ≥ `sep` apart, by sequential rejection; adds the
    /// rejected candidates to `rejected`.
    fn points(&self, rng: &mut ChaCha8Rng, rejected: &mut usize) -> Result<Vec<Vec3>, FieldError> {
        let mut pts: Vec<Vec3> = Vec::with_capacity(self.n);
        for k in 0..self.n {
            let mut placed = false;
            for _ in 0..MAX_DRAWS {
                let c = Vec3::from_fn(|i, _| rng.random_range(self.lo[i]..=self.hi[i]));
                if pts.iter().all(|p| (p - c).norm() >= self.sep) {
                    pts.push(c);
                    placed = true;
                    break;
                }
                *rejected += 1;
            }
            if !placed {
                return Err(FieldError::new(
                    "family.uavs",
                    format!("placed {k} of {} points {} m apart in the box after {MAX_DRAWS} tries; expected fewer UAVs, a larger box or a smaller min_separation_m", self.n, self.sep),
                ));
            }
        }
        Ok(pts)
    }
}

impl Family for RandomTransitions {
    fn size(&self) -> Option<usize> {
        None
    }

    fn build(&self, _k: usize, rng: &mut ChaCha8Rng) -> Result<Built, FieldError> {
        let mut rejected = 0;
        let (scenario, whole) = redraw("family.min_separation_m", || {
            let starts = self.points(rng, &mut rejected)?;
            let goals = self.points(rng, &mut rejected)?;
            let mut s = self.base.clone();
            s.obstacles.clear();
            s.formation = Formation::default();
            s.uavs = starts
                .into_iter()
                .zip(goals)
                .map(|(p, g)| UavSpec { position: p, velocity: Vec3::zeros(), target_position: g, target_velocity: Vec3::zeros() })
                .collect();
            s.termination.time_cap_s = time_cap_s(&s);
            Ok(s)
        })?;
        Ok(Built { scenario, rejected_draws: rejected + whole })
    }
}
