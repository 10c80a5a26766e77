//! Everything the quadrotor plant is built from: the `[plant]` parameters of a scenario.
//!
//! Sensing and link values are stated choices (no measurement of the paper's set-up exists):
//! - motion capture (NOKOV in the paper; such systems claim sub-millimetre accuracy):
//!   position noise σ = 0.5 mm per axis, velocity noise σ = 5 mm/s per axis (velocity is a
//!   filtered difference of positions), latency 5 ms (exposure, processing, network);
//! - command link (Crazyradio PA, 2 Mbit/s): 10 ms from the planner's command to the
//!   vehicle's controller (radio round trip and the ground station's send loop).

use super::effects::{self, AdaptationParams, AeroParams, BatteryParams, ThrustParams};
use super::firmware::FirmwareParams;
use super::gains::Gains;
use super::vehicle::VehicleParams;
use crate::error::FieldError;
use crate::scenario::validate::{non_negative, positive};
use serde::{Deserialize, Serialize};

/// Motion-capture feedback: what the planners see.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MocapParams {
    pub latency_s: f64,
    pub position_sigma_m: f64,
    pub velocity_sigma_m_s: f64,
}

impl Default for MocapParams {
    fn default() -> Self {
        Self { latency_s: 0.005, position_sigma_m: 5e-4, velocity_sigma_m_s: 5e-3 }
    }
}

/// The radio link from the planner to the vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinkParams {
    pub delay_s: f64,
}

impl Default for LinkParams {
    fn default() -> Self {
        Self { delay_s: 0.010 }
    }
}

/// The quadrotor plant's parameters. The reference yaw is the scenario's `vehicle.yaw_rad`
/// and gravity its `vehicle.gravity_m_s2`; the vehicle's own mass ([`VehicleParams`]) sets
/// the commanded thrust (the planners' `vehicle.mass_kg` cancels in eq. 2–3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QuadrotorConfig {
    /// RK4 rate in Hz (and the tick of the on-board loops); default 1 kHz, the firmware's
    /// main-loop rate, 40 steps per Δ = 0.04 s.
    pub physics_hz: f64,
    pub vehicle: VehicleParams,
    pub gains: Gains,
    pub firmware: FirmwareParams,
    pub mocap: MocapParams,
    pub link: LinkParams,
    pub thrust: ThrustParams,
    pub battery: BatteryParams,
    pub adaptation: AdaptationParams,
    pub aero: AeroParams,
}

impl Default for QuadrotorConfig {
    fn default() -> Self {
        Self {
            physics_hz: 1000.0,
            vehicle: VehicleParams::default(),
            gains: Gains::default(),
            firmware: FirmwareParams::default(),
            mocap: MocapParams::default(),
            link: LinkParams::default(),
            thrust: ThrustParams::default(),
            battery: BatteryParams::default(),
            adaptation: AdaptationParams::default(),
            aero: AeroParams::default(),
        }
    }
}

impl QuadrotorConfig {
    /// The idealised plant of the double-integrator comparison: no noise, no delays, fast
    /// motors (1 ms) and the fast inner loop of [`Gains::fast`], RK4 at 8 kHz, no gyro filter
    /// or estimator lag, no aerodynamics beyond thrust, no adaptation.
    pub fn ideal() -> Self {
        Self {
            physics_hz: 8000.0,
            vehicle: VehicleParams { motor_tau_s: 0.001, ..VehicleParams::default() },
            gains: Gains::fast(),
            firmware: FirmwareParams::ideal(),
            mocap: MocapParams { latency_s: 0.0, position_sigma_m: 0.0, velocity_sigma_m_s: 0.0 },
            link: LinkParams { delay_s: 0.0 },
            thrust: ThrustParams::default(),
            battery: BatteryParams::default(),
            adaptation: AdaptationParams { enabled: false, ..AdaptationParams::default() },
            aero: AeroParams::none(),
        }
    }

    /// Ticks of `physics_hz` in `seconds`, if `seconds` is a whole number of them.
    pub fn ticks(&self, seconds: f64) -> Option<u64> {
        let n = seconds * self.physics_hz;
        let r = n.round();
        ((n - r).abs() < 1e-6 && r >= 0.0).then_some(r as u64)
    }

    /// Checks every field (paths under `prefix`, e.g. `plant`) against the control period
    /// Δ and the scenario's gravity `g`.
    pub fn validate(&self, prefix: &str, control_period_s: f64, g: f64) -> Result<(), FieldError> {
        let f = |name: &str| format!("{prefix}.{name}");
        positive(&f("physics_hz"), self.physics_hz)?;
        self.vehicle.validate(&f("vehicle"), g)?;
        self.gains.validate(&f("gains"))?;
        effects::validate(&self.thrust, &self.battery, &self.adaptation, &self.aero, prefix)?;
        if self.physics_hz < 10.0 / control_period_s {
            return Err(FieldError::new(
                f("physics_hz"),
                format!("expected at least 10/Δ = {} Hz (well above the control rate), got {}", 10.0 / control_period_s, self.physics_hz),
            ));
        }
        let whole = |field: String, what: &str, s: f64| {
            if self.ticks(s).is_none() {
                Err(FieldError::new(field, format!("{what} = {s} s must be a whole number of physics steps (1/{} s)", self.physics_hz)))
            } else {
                Ok(())
            }
        };
        self.firmware.validate(&f("firmware"), self.physics_hz)?;
        whole(f("physics_hz"), "the control period Δ", control_period_s)?;
        whole(f("gains.attitude_hz"), "the attitude-loop period", 1.0 / self.gains.attitude_hz)?;
        whole(f("gains.rate_hz"), "the rate-loop period", 1.0 / self.gains.rate_hz)?;
        for (name, v) in [
            ("mocap.latency_s", self.mocap.latency_s),
            ("mocap.position_sigma_m", self.mocap.position_sigma_m),
            ("mocap.velocity_sigma_m_s", self.mocap.velocity_sigma_m_s),
            ("link.delay_s", self.link.delay_s),
        ] {
            non_negative(&f(name), v)?;
        }
        whole(f("mocap.latency_s"), "the latency", self.mocap.latency_s)?;
        whole(f("link.delay_s"), "the delay", self.link.delay_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_ideal_validate_and_errors_name_fields() {
        QuadrotorConfig::default().validate("plant", 0.04, 9.81).unwrap();
        QuadrotorConfig::ideal().validate("plant", 0.04, 9.81).unwrap();
        let c = QuadrotorConfig { link: LinkParams { delay_s: 0.0105 }, ..Default::default() };
        assert_eq!(c.validate("plant", 0.04, 9.81).unwrap_err().field, "plant.link.delay_s");
        let c = QuadrotorConfig { physics_hz: 100.0, ..Default::default() };
        assert_eq!(c.validate("plant", 0.04, 9.81).unwrap_err().field, "plant.physics_hz");
        let c = QuadrotorConfig { physics_hz: 1100.0, ..Default::default() };
        assert_eq!(c.validate("plant", 0.04, 9.81).unwrap_err().field, "plant.gains.attitude_hz");
        let c = QuadrotorConfig { firmware: FirmwareParams { estimator_hz: 300.0, ..Default::default() }, ..Default::default() };
        let e = c.validate("plant", 0.04, 9.81).unwrap_err();
        assert_eq!(e.field, "plant.firmware.estimator_hz");
        assert!(e.reason.contains("dividing physics_hz"), "{}", e.reason);
        let c = QuadrotorConfig { firmware: FirmwareParams { gyro_lpf_hz: 600.0, ..Default::default() }, ..Default::default() };
        assert!(c.validate("plant", 0.04, 9.81).unwrap_err().reason.contains("Nyquist"));
        let c = QuadrotorConfig { thrust: ThrustParams { scale: 0.2 }, ..Default::default() };
        assert_eq!(c.validate("plant", 0.04, 9.81).unwrap_err().field, "plant.thrust.scale");
        let c = QuadrotorConfig { adaptation: AdaptationParams { gain_per_s: -1.0, ..Default::default() }, ..Default::default() };
        assert_eq!(c.validate("plant", 0.04, 9.81).unwrap_err().field, "plant.adaptation.gain_per_s");
    }
}
