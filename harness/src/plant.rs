//! The closed-loop plant: the exact double integrator with the input held for Δ, plus the
//! scenario's additive acceleration disturbance.

use planners::dynamics::exact_step;
use planners::scenario::Disturbance;
use planners::{UavState, Vec3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// The plant of every UAV with its disturbance generator.
pub struct Plant {
    disturbance: Disturbance,
    rng: ChaCha8Rng,
}

impl Plant {
    /// `seed` makes the Gaussian disturbance reproducible.
    pub fn new(disturbance: &Disturbance, seed: u64) -> Self {
        Self { disturbance: disturbance.clone(), rng: ChaCha8Rng::seed_from_u64(seed) }
    }

    /// The disturbance acceleration at time `t` (held over the step).
    ///
    /// Sinusoidal: amplitude·sin(2π f t) on each listed axis. Gaussian: one sample per step
    /// and listed axis from N(0, variance), clipped to ±clip.
    pub fn disturbance(&mut self, t: f64) -> Vec3 {
        let mut d = Vec3::zeros();
        match &self.disturbance {
            Disturbance::None => {}
            Disturbance::Sinusoidal { amplitude, frequency_hz, axes } => {
                let s = amplitude * (2.0 * std::f64::consts::PI * frequency_hz * t).sin();
                for &ax in axes {
                    d[ax] = s;
                }
            }
            Disturbance::Gaussian { variance, clip, axes } => {
                let normal = Normal::new(0.0, variance.sqrt()).expect("validated variance");
                for &ax in axes {
                    d[ax] = normal.sample(&mut self.rng).clamp(-clip, *clip);
                }
            }
        }
        d
    }

    /// Advances one UAV by `dt` under the total acceleration `accel` (input + disturbance).
    pub fn step(state: &UavState, accel: &Vec3, dt: f64) -> UavState {
        let (p, v) = exact_step(&state.p, &state.v, accel, dt);
        UavState { p, v }
    }
}
