//! The firmware release the on-board cascade models, and its sensing-side settings.
//!
//! The plant models Bitcraze crazyflie-firmware **release 2025.02** (tag `2025.02`,
//! github.com/bitcraze/crazyflie-firmware), default Kconfig, PID controller, Kalman estimator:
//! - `src/utils/src/pid.c` `pidUpdate`: the D term differentiates the *measurement*,
//!   −(measured − prevMeasured)/dt (no derivative kick on a setpoint step); the integral is
//!   clamped to ±iLimit before use; `pidReset` sets prevMeasured to the current measurement.
//! - `src/modules/src/power_distribution_quadrotor.c` `powerDistributionCap`: when a motor's
//!   PWM exceeds 65535, *all four* are lowered by the same excess (attitude before thrust), then
//!   each is raised to the idle thrust (0 by default).
//! - `src/hal/src/sensors_bmi088_bmp3xx.c` `GYRO_LPF_CUTOFF_FREQ 80`: the gyro is filtered by
//!   a second-order Butterworth (`lpf2pInit(&gyroLpf[i], 1000, 80)`) at 1 kHz before the rate
//!   PIDs see it (`controller_pid.c` feeds `sensors->gyro` to the rate loop). The attitude
//!   and rate PIDs' own filters are off by default (`ATTITUDE_LPF_ENABLE`,
//!   `ATTITUDE_RATE_LPF_ENABLE` false in `platform_defaults.h`).
//! - `src/modules/src/estimator/estimator_kalman.c` `PREDICT_RATE RATE_100_HZ`: the Kalman
//!   filter propagates the attitude at 100 Hz, so the attitude the angle PIDs see is a sample
//!   held for up to 10 ms (the estimator latency modelled; motion-capture updates correct
//!   position and velocity, not the attitude's lag).
//! - gains and loop rates: `super::gains` (`platform_defaults_cf2.h`, `stabilizer_types.h`).

use crate::error::FieldError;
use crate::scenario::validate::non_negative;
use serde::{Deserialize, Serialize};

/// Sensing inside the vehicle: the gyro filter and the estimator's attitude update rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FirmwareParams {
    /// Gyro low-pass cutoff in Hz (release 2025.02: 80); 0 turns the filter off.
    pub gyro_lpf_hz: f64,
    /// Rate in Hz at which the estimator updates the attitude (release 2025.02: 100);
    /// 0 feeds the true attitude at every tick.
    pub estimator_hz: f64,
}

impl Default for FirmwareParams {
    fn default() -> Self {
        Self { gyro_lpf_hz: 80.0, estimator_hz: 100.0 }
    }
}

impl FirmwareParams {
    /// No filter, no estimator lag: the cascade sees the true state.
    pub fn ideal() -> Self {
        Self { gyro_lpf_hz: 0.0, estimator_hz: 0.0 }
    }

    /// Checks the fields against the physics rate `physics_hz` (paths under `prefix`).
    pub fn validate(&self, prefix: &str, physics_hz: f64) -> Result<(), FieldError> {
        non_negative(&format!("{prefix}.gyro_lpf_hz"), self.gyro_lpf_hz)?;
        non_negative(&format!("{prefix}.estimator_hz"), self.estimator_hz)?;
        if self.gyro_lpf_hz >= physics_hz / 2.0 {
            return Err(FieldError::new(
                format!("{prefix}.gyro_lpf_hz"),
                format!(
                    "expected 0 (off) or a cutoff below the Nyquist rate physics_hz/2 = {} Hz, got {}",
                    physics_hz / 2.0,
                    self.gyro_lpf_hz
                ),
            ));
        }
        if self.estimator_hz > 0.0 {
            let n = physics_hz / self.estimator_hz;
            if (n - n.round()).abs() > 1e-6 || n.round() < 1.0 {
                return Err(FieldError::new(
                    format!("{prefix}.estimator_hz"),
                    format!("expected 0 (off) or a rate dividing physics_hz = {physics_hz} Hz, got {}", self.estimator_hz),
                ));
            }
        }
        Ok(())
    }
}
