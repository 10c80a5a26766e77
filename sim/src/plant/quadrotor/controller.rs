//! The on-board cascade of crazyflie-firmware 2025.02's `controller_pid` in attitude mode: an
//! angle PID per axis turns the attitude error into a body-rate setpoint, a rate PID per axis
//! turns the rate error into a torque command, the mixer turns (thrust, torque) into motor
//! commands (`planners::scenario::plant::firmware` names the release and its sources).
//!
//! Both PIDs work in the firmware's units (deg, deg/s, control units; see [`super::gains`]).
//! The angle loop's output is used directly as the body-rate setpoint (small-angle), as in
//! the firmware. What the loops see is the firmware's sensing: the rate PIDs the gyro through
//! its 80 Hz second-order low-pass ([`super::lpf`]) sampled at every physics tick (the 1 kHz
//! IMU rate), the angle PIDs the attitude as the Kalman estimator propagates it, a sample of
//! the true attitude taken at the estimator's 100 Hz and held (estimation error itself is
//! not modelled; the planner-level sensing error is [`super::sensing`]).

use super::gains::RateGainsSi;
use super::lpf::Lpf2;
use super::mixer::Mixer;
use super::pid::{plain, PidState};
use super::reference::Setpoint;
use super::rigid_body::BodyState;
use planners::scenario::plant::{FirmwareParams, Gains, VehicleParams};
use planners::Vec3;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The cascade of one vehicle with its PID states, filters and held outputs.
#[derive(Debug, Clone)]
pub struct Cascade {
    gains: Gains,
    torque_per_unit: [f64; 3],
    mixer: Mixer,
    /// Physics ticks per attitude-loop, rate-loop and estimator update.
    attitude_every: u64,
    rate_every: u64,
    estimator_every: Option<u64>,
    gyro_lpf: Option<[Lpf2; 3]>,
    angle_pid: [PidState; 3],
    rate_pid: [PidState; 3],
    /// The estimator's held attitude (roll, pitch, yaw), rad.
    attitude: (f64, f64, f64),
    /// Held rate setpoint, deg/s.
    rate_sp: Vec3,
    /// Held motor commands, N.
    motors: [f64; 4],
}

impl Cascade {
    /// `physics_hz` must be an integer multiple of the loop and estimator rates (checked by
    /// `QuadrotorConfig::validate`); `g` sets the initial (hover) motor commands.
    pub fn new(gains: &Gains, firmware: &FirmwareParams, mixer: Mixer, vehicle: &VehicleParams, physics_hz: f64, g: f64) -> Self {
        let every = |hz: f64| (physics_hz / hz).round().max(1.0) as u64;
        Self {
            gains: gains.clone(),
            torque_per_unit: RateGainsSi::torque_per_unit(vehicle),
            mixer,
            attitude_every: every(gains.attitude_hz),
            rate_every: every(gains.rate_hz),
            estimator_every: (firmware.estimator_hz > 0.0).then(|| every(firmware.estimator_hz)),
            gyro_lpf: (firmware.gyro_lpf_hz > 0.0).then(|| std::array::from_fn(|_| Lpf2::new(physics_hz, firmware.gyro_lpf_hz))),
            angle_pid: Default::default(),
            rate_pid: Default::default(),
            attitude: (0.0, 0.0, 0.0),
            rate_sp: Vec3::zeros(),
            motors: [vehicle.hover_motor_n(g); 4],
        }
    }

    /// The motor commands for physics tick `tick` (0, 1, …): samples the sensors, runs the
    /// attitude loop and the rate loop when they are due, and holds their outputs in between.
    pub fn motor_commands(&mut self, tick: u64, s: &BodyState, sp: &Setpoint) -> [f64; 4] {
        let gyro = match &mut self.gyro_lpf {
            Some(f) => Vec3::new(f[0].apply(s.w.x), f[1].apply(s.w.y), f[2].apply(s.w.z)),
            None => s.w,
        };
        if self.estimator_every.is_none_or(|n| tick.is_multiple_of(n)) {
            self.attitude = s.q.euler_angles();
        }
        if tick.is_multiple_of(self.attitude_every) {
            let dt = 1.0 / self.gains.attitude_hz;
            let (roll, pitch, yaw) = self.attitude;
            let measured = [roll, pitch, yaw];
            let err = [sp.roll - roll, sp.pitch - pitch, wrap_pi(sp.yaw - yaw)];
            for i in 0..3 {
                // yaw's measurement difference is wrapped like its error (`isYawAngle`)
                let delta = |now: f64, prev: f64| if i == 2 { wrap_pi((now - prev) / DEG) * DEG } else { now - prev };
                self.rate_sp[i] = self.angle_pid[i].update(&self.gains.attitude[i], err[i] * DEG, measured[i] * DEG, dt, delta);
            }
        }
        if tick.is_multiple_of(self.rate_every) {
            let dt = 1.0 / self.gains.rate_hz;
            let mut torque = Vec3::zeros();
            for i in 0..3 {
                let measured = gyro[i] * DEG;
                let u = self.rate_pid[i].update(&self.gains.rate[i], self.rate_sp[i] - measured, measured, dt, plain);
                let u = u.clamp(-self.gains.output_limit, self.gains.output_limit);
                torque[i] = u * self.torque_per_unit[i];
            }
            self.motors = self.mixer.motors(sp.thrust, &torque);
        }
        self.motors
    }
}

/// An angle difference wrapped into (−π, π].
fn wrap_pi(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let r = a.rem_euclid(two_pi);
    if r > std::f64::consts::PI {
        r - two_pi
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap() {
        assert!((wrap_pi(3.5) - (3.5 - 2.0 * std::f64::consts::PI)).abs() < 1e-12);
        assert_eq!(wrap_pi(0.25), 0.25);
    }
}
