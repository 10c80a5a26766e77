//! Physical parameters of a Crazyflie 2.x, each with its source.
//!
//! Sources (cited by key below):
//! - **[F15]** J. Förster, *System Identification of the Crazyflie 2.0 Nano Quadrocopter*,
//!   BSc thesis, ETH Zürich, 2015 (research-collection.ethz.ch/handle/20.500.11850/214143).
//!   Inertia tensor (kg·m², ×1e-6): Ixx 16.571710, Iyy 16.655602, Izz 29.261652,
//!   Ixy 0.830806, Ixz 0.718277, Iyz 1.800197; torque-to-thrust ratio 0.005964552 m;
//!   thrust of one motor 2.130295e-11·PWM² + 1.032633e-6·PWM + 5.484560e-4 N, i.e.
//!   0.1597 N at full PWM (65535); aerodynamic drag K_aero = diag(−9.1785, −9.1785,
//!   −10.311)·1e-7 kg/rad, multiplied by the sum of the rotor speeds; thrust coefficient
//!   1.28192e-8 N/(rad/s)² (rotor speed from thrust).
//! - **[FW]** Bitcraze crazyflie-firmware, release **2025.02** (the release whose behaviour the
//!   plant models, see `super::firmware`): `src/modules/src/power_distribution_quadrotor.c`
//!   `thrustToTorque = 0.005964552f` (the [F15] value) and `pwmToThrustA + pwmToThrustB`
//!   = 0.1592 N per rotor at full PWM; `src/modules/src/controller/controller_lee.c` carries
//!   [F15]'s principal moments; `src/platform/interface/platform_defaults_cf2.h`
//!   `ARM_LENGTH 0.046f`, `CF_MASS 0.027f`.
//! - **[LL16]** C. Luis, J. Le Ny, *Design of a Trajectory Tracking Controller for a
//!   Nanoquadcopter*, arXiv:1608.05786, 2016: principal moments (1.395, 1.436, 2.173)·1e-5
//!   kg·m² — the values gym-pybullet-drones' `cf2x.urdf` ships. Not the default; a scenario
//!   may set them in `inertia_kg_m2` (and zero `inertia_products_kg_m2`).
//!
//! Stated choices (no identification found that fixes them):
//! - motor time constant τ_m = 0.03 s (first-order thrust response). RotorPy's Crazyflie
//!   parameters use 5 ms; brushed coreless 7 mm motors with 45 mm props are usually modelled
//!   between 10 and 50 ms. 30 ms is the conservative middle; it is a field of `[plant]`.
//! - minimum motor thrust 0 (the firmware can stop a motor).
//! - PWM → thrust linear, thrust = PWM/65535 · motor_max (the firmware's own map is mildly
//!   quadratic); the mixer's PWM offsets become torques through it.

use crate::error::FieldError;
use crate::scenario::validate::{non_negative, positive};
use serde::{Deserialize, Serialize};

/// Rigid-body and actuator parameters of one quadrotor (X configuration, body axes FLU).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleParams {
    /// Mass m in kg [FW] `CF_MASS` (Crazyflie 2.x with battery).
    pub mass_kg: f64,
    /// Principal-axis entries of the inertia tensor (Ixx, Iyy, Izz) in kg·m² [F15].
    pub inertia_kg_m2: [f64; 3],
    /// Products of inertia (Ixy, Ixz, Iyz) in kg·m² [F15] (the tensor's off-diagonal terms).
    pub inertia_products_kg_m2: [f64; 3],
    /// Distance from the centre to a motor axis in m [FW]; the roll/pitch lever of each motor
    /// is arm/√2 in the X configuration.
    pub arm_m: f64,
    /// Yaw torque per unit thrust κ in m [F15], [FW] `thrustToTorque`.
    pub torque_per_thrust_m: f64,
    /// Largest thrust of one motor in N: [F15]'s PWM polynomial at PWM = 65535.
    pub motor_max_n: f64,
    /// Smallest thrust of one motor in N (a choice: 0).
    pub motor_min_n: f64,
    /// First-order motor time constant τ_m in s (a choice, see the module doc).
    pub motor_tau_s: f64,
}

/// [F15]'s thrust of one motor at PWM = 65535, N.
fn foerster_max_thrust_n() -> f64 {
    let pwm: f64 = 65535.0;
    2.130295e-11 * pwm * pwm + 1.032633e-6 * pwm + 5.484560e-4
}

impl Default for VehicleParams {
    fn default() -> Self {
        Self {
            mass_kg: 0.027,
            inertia_kg_m2: [16.571710e-6, 16.655602e-6, 29.261652e-6],
            inertia_products_kg_m2: [0.830806e-6, 0.718277e-6, 1.800197e-6],
            arm_m: 0.046,
            torque_per_thrust_m: 0.005964552,
            motor_max_n: foerster_max_thrust_n(),
            motor_min_n: 0.0,
            motor_tau_s: 0.03,
        }
    }
}

impl VehicleParams {
    /// Roll/pitch lever of each motor in the X configuration.
    pub fn lever_m(&self) -> f64 {
        self.arm_m / std::f64::consts::SQRT_2
    }

    /// Thrust of one motor at hover under gravity `g`.
    pub fn hover_motor_n(&self, g: f64) -> f64 {
        self.mass_kg * g / 4.0
    }

    /// The full inertia tensor, row-major.
    pub fn inertia_tensor(&self) -> [[f64; 3]; 3] {
        let [ixx, iyy, izz] = self.inertia_kg_m2;
        let [ixy, ixz, iyz] = self.inertia_products_kg_m2;
        [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]
    }

    /// Checks every field (paths under `prefix`, e.g. `plant.vehicle`); `g` is the scenario's
    /// gravity, against which the motors must be able to hover the vehicle.
    pub fn validate(&self, prefix: &str, g: f64) -> Result<(), FieldError> {
        let f = |name: &str| format!("{prefix}.{name}");
        positive(&f("mass_kg"), self.mass_kg)?;
        for (i, &v) in self.inertia_kg_m2.iter().enumerate() {
            positive(&f(&format!("inertia_kg_m2[{i}]")), v)?;
        }
        for (i, &v) in self.inertia_products_kg_m2.iter().enumerate() {
            if !v.is_finite() {
                return Err(FieldError::new(f(&format!("inertia_products_kg_m2[{i}]")), format!("expected a finite number, got {v}")));
            }
        }
        // a physical inertia tensor is positive definite (Sylvester: leading minors > 0)
        let j = self.inertia_tensor();
        let m2 = j[0][0] * j[1][1] - j[0][1] * j[0][1];
        let m3 = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[1][2]) - j[0][1] * (j[0][1] * j[2][2] - j[1][2] * j[0][2])
            + j[0][2] * (j[0][1] * j[1][2] - j[1][1] * j[0][2]);
        if m2 <= 0.0 || m3 <= 0.0 {
            return Err(FieldError::new(
                f("inertia_products_kg_m2"),
                "expected products of inertia that keep the tensor positive definite".to_string(),
            ));
        }
        positive(&f("arm_m"), self.arm_m)?;
        positive(&f("torque_per_thrust_m"), self.torque_per_thrust_m)?;
        positive(&f("motor_max_n"), self.motor_max_n)?;
        positive(&f("motor_tau_s"), self.motor_tau_s)?;
        non_negative(&f("motor_min_n"), self.motor_min_n)?;
        let hover = self.hover_motor_n(g);
        if self.motor_min_n >= hover {
            return Err(FieldError::new(
                f("motor_min_n"),
                format!("expected a value below the hover thrust per motor {hover} N, got {}", self.motor_min_n),
            ));
        }
        if self.motor_max_n <= hover {
            return Err(FieldError::new(
                f("motor_max_n"),
                format!("expected more than the hover thrust per motor {hover} N (m g / 4), got {}", self.motor_max_n),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_cited_crazyflie() {
        let p = VehicleParams::default();
        p.validate("plant.vehicle", 9.81).unwrap();
        // [F15] κ and the firmware's thrustToTorque agree; [F15]'s PWM polynomial at full PWM
        assert_eq!(p.torque_per_thrust_m, 0.005964552);
        assert!((p.motor_max_n - 0.1597).abs() < 1e-4, "{}", p.motor_max_n);
        // the firmware's own quadratic map (pwmToThrustA + pwmToThrustB) within 0.4 %
        assert!((p.motor_max_n / (0.091492681 + 0.067673604) - 1.0).abs() < 4e-3);
        assert!((p.lever_m() - 0.03253).abs() < 1e-4);
        assert_eq!(p.inertia_tensor()[1][2], 1.800197e-6);
    }

    #[test]
    fn validation_names_the_field() {
        let p = VehicleParams { motor_max_n: 0.05, ..Default::default() };
        assert_eq!(p.validate("plant.vehicle", 9.81).unwrap_err().field, "plant.vehicle.motor_max_n");
        let p = VehicleParams { inertia_kg_m2: [1e-5, -1.0, 1e-5], ..Default::default() };
        assert_eq!(p.validate("plant.vehicle", 9.81).unwrap_err().field, "plant.vehicle.inertia_kg_m2[1]");
        let p = VehicleParams { inertia_products_kg_m2: [2e-5, 0.0, 0.0], ..Default::default() };
        let e = p.validate("plant.vehicle", 9.81).unwrap_err();
        assert_eq!(e.field, "plant.vehicle.inertia_products_kg_m2");
        assert!(e.reason.contains("positive definite"), "{}", e.reason);
    }
}
