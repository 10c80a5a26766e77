//! Gains and rates of the on-board cascade, as the Crazyflie firmware ships them.
//!
//! Source: Bitcraze crazyflie-firmware release 2025.02, `src/platform/interface/platform_defaults_cf2.h`
//! (default PID gains) and `src/modules/interface/stabilizer_types.h`
//! (`RATE_MAIN_LOOP 1000 Hz`, `ATTITUDE_RATE RATE_500_HZ`); `controller_pid.c` runs the
//! attitude PID and the rate PID both at `ATTITUDE_RATE` = 500 Hz (older firmware ran the
//! attitude loop at 250 Hz).
//!
//! The firmware's PIDs work in degrees and deg/s; the rate PIDs output int16 "control" units
//! that the legacy power distribution (`power_distribution_quadrotor.c`) adds to each
//! motor's 16-bit PWM: ±roll/2, ±pitch/2 and ±yaw. The plant turns those units into SI
//! torques through a linear PWM→thrust map, thrust = PWM/65535 · motor_max (a
//! linearisation, stated as a choice; the measured map of Bitcraze's thrust stand is mildly
//! quadratic).

use crate::error::FieldError;
use crate::scenario::validate::{non_negative, positive};
use serde::{Deserialize, Serialize};

/// One PID's gains in the firmware's units, and its integrator limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pid {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// |∫e dt| limit, in the error's unit × s (firmware `*_INTEGRATION_LIMIT`).
    pub i_limit: f64,
}

/// The gains of the attitude (angle) and rate loops, per axis (roll, pitch, yaw), firmware
/// units: angle loop deg → deg/s, rate loop deg/s → control units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Gains {
    pub attitude: [Pid; 3],
    pub rate: [Pid; 3],
    /// Attitude loop rate in Hz (firmware: 500).
    pub attitude_hz: f64,
    /// Rate loop rate in Hz (firmware: 500).
    pub rate_hz: f64,
    /// The rate PIDs' output limit in control units (firmware: int16 saturation, 32767).
    pub output_limit: f64,
}

impl Default for Gains {
    fn default() -> Self {
        let angle = Pid { kp: 6.0, ki: 3.0, kd: 0.0, i_limit: 20.0 };
        let rate = Pid { kp: 250.0, ki: 500.0, kd: 2.5, i_limit: 33.3 };
        Self {
            attitude: [angle, angle, Pid { kp: 6.0, ki: 1.0, kd: 0.35, i_limit: 360.0 }],
            rate: [rate, rate, Pid { kp: 120.0, ki: 16.7, kd: 0.0, i_limit: 166.7 }],
            attitude_hz: 500.0,
            rate_hz: 500.0,
            output_limit: 32767.0,
        }
    }
}

impl Gains {
    /// A much faster inner loop than the firmware's, for the test that the quadrotor then
    /// reproduces the double integrator: angle bandwidth 60 rad/s instead of 6, no integrators.
    pub fn fast() -> Self {
        let angle = Pid { kp: 60.0, ki: 0.0, kd: 0.0, i_limit: 20.0 };
        let rate = Pid { kp: 1500.0, ki: 0.0, kd: 0.0, i_limit: 33.3 };
        Self {
            attitude: [angle, angle, angle],
            rate: [rate, rate, Pid { kp: 1500.0, ki: 0.0, kd: 0.0, i_limit: 166.7 }],
            attitude_hz: 2000.0,
            rate_hz: 2000.0,
            output_limit: 1e9,
        }
    }

    /// Checks every field (paths under `prefix`, e.g. `plant.gains`).
    pub fn validate(&self, prefix: &str) -> Result<(), FieldError> {
        for (loop_name, pids) in [("attitude", &self.attitude), ("rate", &self.rate)] {
            for (i, p) in pids.iter().enumerate() {
                for (name, v) in [("kp", p.kp), ("ki", p.ki), ("kd", p.kd), ("i_limit", p.i_limit)] {
                    non_negative(&format!("{prefix}.{loop_name}[{i}].{name}"), v)?;
                }
            }
        }
        positive(&format!("{prefix}.attitude_hz"), self.attitude_hz)?;
        positive(&format!("{prefix}.rate_hz"), self.rate_hz)?;
        positive(&format!("{prefix}.output_limit"), self.output_limit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn firmware_defaults_and_the_fast_loop_validate_and_errors_name_the_field() {
        Gains::default().validate("plant.gains").unwrap();
        Gains::fast().validate("plant.gains").unwrap();
        let mut g = Gains::default();
        g.rate[1].ki = -1.0;
        assert_eq!(g.validate("plant.gains").unwrap_err().field, "plant.gains.rate[1].ki");
    }
}
