//! A Crazyflie-class quadrotor swarm as the closed loop's plant (Section 4.2's flight set-up).
//!
//! The double integrator the planners predict with is what a flight stack *asks for*; this is
//! what a Crazyflie 2.x *does* with it. Each UAV's acceleration becomes the attitude of
//! eq. (2)–(3) and a collective thrust ([`reference`]), sent over a delayed radio link to the
//! on-board cascade ([`controller`]: angle PID → rate PID → [`mixer`], the firmware's gains at
//! its 500 Hz), which drives first-order motors on a rigid body integrated by RK4 at 1 kHz
//! ([`rigid_body`]); the planners see the result through a late, noisy motion capture
//! ([`sensing`]). Parameters, their sources and their validation are the scenario's `[plant]`
//! types, `planners::scenario::plant`.

#[cfg(test)]
mod analytic;
pub mod controller;
pub mod gains;
pub mod lpf;
pub mod mixer;
pub mod pid;
pub mod reference;
pub mod rigid_body;
pub mod sensing;
pub mod swarm;
#[cfg(test)]
mod tests;

pub use swarm::QuadrotorPlant;

use super::{Disturbances, Plant};
use planners::{UavState, Vec3};

/// The quadrotor swarm with the scenario's disturbance (an external acceleration on each
/// body, drawn in UAV order like the double integrator's).
pub struct Quadrotors {
    swarm: QuadrotorPlant,
    disturbances: Disturbances,
}

impl Quadrotors {
    pub fn new(swarm: QuadrotorPlant, disturbances: Disturbances) -> Self {
        Self { swarm, disturbances }
    }
}

impl Plant for Quadrotors {
    fn measured(&mut self) -> Vec<UavState> {
        self.swarm.measured()
    }

    fn true_states(&self) -> &[UavState] {
        self.swarm.true_states()
    }

    fn apply(&mut self, inputs: &[Vec3], t: f64, dt: f64) -> Vec<Vec3> {
        let d: Vec<Vec3> = inputs.iter().map(|_| self.disturbances.at(t)).collect();
        self.swarm.apply(inputs, &d, dt)
    }
}
