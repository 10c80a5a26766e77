//! `perturbed`: the base scenario with seeded Gaussian perturbations of its starts, targets
//! and obstacle centres — does a verdict survive layouts a few centimetres away?
//!
//! Every start, every target and every obstacle centre moves by an independent zero-mean
//! Gaussian offset per horizontal axis (and per vertical axis for starts and targets with
//! `perturb_z = true`):
//!
//! | parameter | default | meaning |
//! |---|---|---|
//! | `sigma_start_m` | 0.1 | σ of each start coordinate, m |
//! | `sigma_target_m` | 0.1 | σ of each target coordinate, m |
//! | `sigma_obstacle_m` | 0.1 | σ of each centre coordinate, m (a moving obstacle's `to` moves with it) |
//! | `perturb_z` | false | also perturb the altitude of starts and targets |
//! | `formation` | `"from_targets"` | `"from_targets"`: θ_ij = p_i,tgt − p_j,tgt of the perturbed targets, so the formation stays consistent with the targets; `"base"`: the base's `[formation]` unchanged |
//!
//! 0.1 m is a fifth of the paper's safety radius and about the printed precision of its
//! layout. A draw breaking a family rule ([`super::draw::problems`]) is drawn again from the
//! same stream and counted. Velocities, parameters and the time cap are the base's.

use super::draw::redraw;
use super::{params, Built, Family};
use planners::{FieldError, Scenario, Vec3};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::Deserialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum FormationRule {
    FromTargets,
    Base,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    #[serde(default = "sigma")]
    sigma_start_m: f64,
    #[serde(default = "sigma")]
    sigma_target_m: f64,
    #[serde(default = "sigma")]
    sigma_obstacle_m: f64,
    #[serde(default)]
    perturb_z: bool,
    #[serde(default = "from_targets")]
    formation: FormationRule,
}

fn sigma() -> f64 {
    0.1
}

fn from_targets() -> FormationRule {
    FormationRule::FromTargets
}

/// The base and its three noise distributions.
pub struct Perturbed {
    base: Scenario,
    start: Normal<f64>,
    target: Normal<f64>,
    obstacle: Normal<f64>,
    perturb_z: bool,
    formation: FormationRule,
}

fn normal(field: &str, s: f64) -> Result<Normal<f64>, FieldError> {
    if !(s.is_finite() && (0.0..=10.0).contains(&s)) {
        return Err(FieldError::new(format!("family.{field}"), format!("expected a standard deviation in [0, 10] m, got {s}")));
    }
    Normal::new(0.0, s).map_err(|e| FieldError::new(format!("family.{field}"), e.to_string()))
}

impl Perturbed {
    pub fn new(base: &Scenario, table: &toml::Table) -> Result<Self, FieldError> {
        let p: Params = params(table)?;
        Ok(Self {
            base: base.clone(),
            start: normal("sigma_start_m", p.sigma_start_m)?,
            target: normal("sigma_target_m", p.sigma_target_m)?,
            obstacle: normal("sigma_obstacle_m", p.sigma_obstacle_m)?,
            perturb_z: p.perturb_z,
            formation: p.formation,
        })
    }

    /// One draw, before the rules are checked.
    pub(super) fn draw(&self, rng: &mut ChaCha8Rng) -> Scenario {
        let mut s = self.base.clone();
        let z = self.perturb_z;
        let offset = |d: &Normal<f64>, rng: &mut ChaCha8Rng| {
            let (x, y) = (d.sample(rng), d.sample(rng));
            Vec3::new(x, y, if z { d.sample(rng) } else { 0.0 })
        };
        for u in &mut s.uavs {
            u.position += offset(&self.start, rng);
            u.target_position += offset(&self.target, rng);
        }
        for o in &mut s.obstacles {
            let (dx, dy) = (self.obstacle.sample(rng), self.obstacle.sample(rng));
            o.center = [o.center[0] + dx, o.center[1] + dy];
            if let Some(planners::scenario::Motion::BackAndForth { to, .. }) = &mut o.motion {
                *to = [to[0] + dx, to[1] + dy];
            }
        }
        if self.formation == FormationRule::FromTargets {
            s.formation = planners::scenario::Formation { from_targets: true, offsets: Vec::new() };
        }
        s
    }
}

impl Family for Perturbed {
    fn size(&self) -> Option<usize> {
        None
    }

    fn build(&self, _k: usize, rng: &mut ChaCha8Rng) -> Result<Built, FieldError> {
        let (scenario, rejected_draws) = redraw("family.sigma_obstacle_m", || Ok(self.draw(rng)))?;
        Ok(Built { scenario, rejected_draws })
    }
}
