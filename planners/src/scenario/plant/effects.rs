//! The error sources that dominate real Crazyflie flights, each a `[plant]` option with its
//! default and source: thrust-map error (`[plant.thrust]`), battery sag (`[plant.battery]`),
//! the ground station's hover-thrust adaptation (`[plant.adaptation]`), rotor drag, downwash
//! and ground effect (`[plant.aero]`).
//!
//! Sources:
//! - **[F15]** J. Förster, *System Identification of the Crazyflie 2.0 Nano Quadrocopter*,
//!   ETH Zürich 2015: drag K_aero = diag(−9.1785, −9.1785, −10.311)·1e-7 kg/rad times the sum
//!   of the rotor speeds, rotor speed from thrust = 1.28192e-8·ω² N.
//! - **[MOT]** crazyflie-firmware 2025.02 `src/drivers/src/motors.c`: Bitcraze's thrust-stand
//!   table (thrust, supply voltage under load, PWM, motor voltage) and its polynomial fit
//!   volts = −6.2390e-4·T² + 8.835522e-2·T + 6.865956e-2 (T in g, whole vehicle). Supply at the
//!   hover load (27 g): 3.69 V. At hover d ln T / d ln V = 1.35 from that fit. The firmware
//!   compensates the PWM for the supply voltage (`motorsCompensateBatteryVoltage`, Kconfig
//!   `ENABLE_THRUST_BAT_COMPENSATED`, default y, "only valid for CF2.1 stock configuration").
//! - **[BC]** Bitcraze, Crazyflie 2.1 datasheet: flight time 7 min (250 mAh LiPo);
//!   `platform_defaults_cf2.h` `DEFAULT_BAT_LOW_VOLTAGE 3.2f`.
//! - **[P00]** S. B. Pope, *Turbulent Flows*, CUP 2000, §5.1 (round jet: Gaussian-like
//!   profile, spreading rate S = dr½/dz ≈ 0.094, momentum flux conserved), applied to a
//!   quadrotor's wake as L. Bauersfeld et al., *Robotics meets Fluid Dynamics: A
//!   Characterization of the Induced Airflow below a Quadrotor as a Turbulent Jet*, IEEE RA-L
//!   2025 (arXiv:2403.13321) show it behaves; far-wake speed 2·v_h and v_h = √(T/(2ρA)) by
//!   momentum theory (J. G. Leishman, *Principles of Helicopter Aerodynamics*, 2nd ed., §2.3).
//! - **[CB57]** I. C. Cheeseman, W. E. Bennett, *The effect of the ground on a helicopter
//!   rotor in forward flight*, ARC R&M 3021, 1957: T_IGE/T_OGE = 1/(1 − (R/4z)²).

use crate::error::FieldError;
use crate::scenario::validate::{non_negative, positive};
use serde::{Deserialize, Serialize};

/// The true motors' thrust against the map the controller assumes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThrustParams {
    /// True thrust / modelled thrust at every command (1 = perfectly calibrated map, the
    /// default). Prop wear, a different battery or a mis-identified map put real vehicles a
    /// few per cent off.
    pub scale: f64,
}

impl Default for ThrustParams {
    fn default() -> Self {
        Self { scale: 1.0 }
    }
}

/// Battery voltage sag over the flight, felt as thrust when the firmware's compensation does
/// not hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BatteryParams {
    /// Off by default: release 2025.02 compensates the PWM for the supply voltage [MOT]. On
    /// models a vehicle without that compensation (Kconfig off, or a non-stock CF2.1).
    pub sag: bool,
    /// Supply voltage under hover load at take-off, V ([MOT]: 3.69 V at 27 g).
    pub start_v: f64,
    /// Voltage drop per second under hover load, V/s: from 3.69 V to the low-battery level
    /// 3.2 V over the 7-min flight time [BC] → 1.17e-3 V/s.
    pub sag_v_per_s: f64,
    /// d ln T / d ln V at hover from [MOT]'s fit: thrust at a fixed PWM ∝ V^1.35.
    pub thrust_exponent: f64,
}

impl Default for BatteryParams {
    fn default() -> Self {
        Self { sag: false, start_v: 3.69, sag_v_per_s: (3.69 - 3.2) / 420.0, thrust_exponent: 1.35 }
    }
}

impl BatteryParams {
    /// Thrust at a fixed command relative to take-off, `t` seconds into the flight.
    pub fn thrust_factor(&self, t: f64) -> f64 {
        if !self.sag {
            return 1.0;
        }
        ((self.start_v - self.sag_v_per_s * t).max(0.0) / self.start_v).powf(self.thrust_exponent)
    }
}

/// The hover-thrust adaptation of the ground station that flies the vehicle in attitude mode:
/// an integrator on the vertical-velocity error. The planner's model promises
/// v_z(t+Δ) = v_z(t) + a_z Δ; each step adds `gain_per_s` × (promised − measured v_z) to a
/// thrust bias b (m/s², clamped to ±`limit_m_s2`), and the thrust sent is m‖a + (g + b) e_z‖.
/// An attitude-mode set-up needs it: without it a 1 % thrust-map error is a 0.1 m/s² vertical
/// acceleration error, the paper's whole vertical bound.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AdaptationParams {
    /// On by default (a stated choice: the controller the paper would have flown).
    pub enabled: bool,
    /// Integrator gain, 1/s (a choice: 1/s, a 1 s time constant, far below the 25 Hz plan rate).
    pub gain_per_s: f64,
    /// Largest |bias|, m/s² (a choice: 1.0, ≈ 10 % of g).
    pub limit_m_s2: f64,
}

impl Default for AdaptationParams {
    fn default() -> Self {
        Self { enabled: true, gain_per_s: 1.0, limit_m_s2: 1.0 }
    }
}

/// Aerodynamic effects beyond the rotor thrust.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AeroParams {
    /// Rotor drag F = K_aero (Σω_i) Rᵀv in the body frame [F15]; on by default.
    pub rotor_drag: bool,
    /// [F15]'s K_aero diagonal (x, y, z), kg/rad (negative: opposes motion).
    pub drag_kg_per_rad: [f64; 3],
    /// [F15]'s thrust coefficient, N/(rad/s)², for the rotor speeds.
    pub thrust_coeff_n_s2: f64,
    /// Downwash of every other vehicle (round turbulent jet below it [P00]); on by default.
    pub downwash: bool,
    /// Rotor radius, m (Crazyflie 2.1 45 mm propellers: 0.0225).
    pub rotor_radius_m: f64,
    /// Air density, kg/m³ (ISA sea level 1.225).
    pub air_density_kg_m3: f64,
    /// Jet spreading rate S = dr½/dz [P00]: 0.094.
    pub jet_spread: f64,
    /// Drag coefficient of the vehicle in the jet, flat plate normal to the flow (≈ 1.17,
    /// Hoerner, *Fluid-Dynamic Drag*, 1965), on the four rotor disks' area.
    pub jet_drag_coeff: f64,
    /// Ground effect at z = 0 [CB57]; off by default (the flights stay at 1 m, R/4z ≈ 0.006).
    pub ground_effect: bool,
}

impl Default for AeroParams {
    fn default() -> Self {
        Self {
            rotor_drag: true,
            drag_kg_per_rad: [-9.1785e-7, -9.1785e-7, -10.311e-7],
            thrust_coeff_n_s2: 1.28192e-8,
            downwash: true,
            rotor_radius_m: 0.0225,
            air_density_kg_m3: 1.225,
            jet_spread: 0.094,
            jet_drag_coeff: 1.17,
            ground_effect: false,
        }
    }
}

impl AeroParams {
    /// All off: the rigid body feels only its rotors' thrust.
    pub fn none() -> Self {
        Self { rotor_drag: false, downwash: false, ground_effect: false, ..Self::default() }
    }

    /// Total rotor-disk area of four rotors, m².
    pub fn disk_area_m2(&self) -> f64 {
        4.0 * std::f64::consts::PI * self.rotor_radius_m * self.rotor_radius_m
    }

    /// Downward speed of the air `dz` > 0 below and `r` beside a vehicle of thrust `thrust`
    /// (N): a round jet starting at the far-wake speed 2 v_h with the Gaussian profile
    /// u = u_c exp(−ln2 (r/r½)²), r½ = r½(0) + S dz, and u_c set by the conserved momentum
    /// flux T = ρ u_c² π r½² / (2 ln 2) [P00]. Zero above the vehicle.
    pub fn jet_speed(&self, thrust: f64, dz: f64, r: f64) -> f64 {
        if dz <= 0.0 || thrust <= 0.0 {
            return 0.0;
        }
        let rho = self.air_density_kg_m3;
        let ln2 = std::f64::consts::LN_2;
        let v_h = (thrust / (2.0 * rho * self.disk_area_m2())).sqrt();
        let k = (2.0 * ln2 * thrust / (rho * std::f64::consts::PI)).sqrt(); // u_c · r½
        let r_half = k / (2.0 * v_h) + self.jet_spread * dz;
        let u_c = k / r_half;
        u_c * (-ln2 * (r / r_half).powi(2)).exp()
    }

    /// Downward force (N, ≥ 0) of that jet on a vehicle in it: ½ ρ C_D A u².
    pub fn downwash_force(&self, thrust: f64, dz: f64, r: f64) -> f64 {
        let u = self.jet_speed(thrust, dz, r);
        0.5 * self.air_density_kg_m3 * self.jet_drag_coeff * self.disk_area_m2() * u * u
    }

    /// Thrust gain near the ground at height `z` [CB57] (1 when off or beyond 4R... never
    /// below 1; capped at z = R/2 where the formula stops holding).
    pub fn ground_factor(&self, z: f64) -> f64 {
        if !self.ground_effect {
            return 1.0;
        }
        let z = z.max(0.5 * self.rotor_radius_m);
        1.0 / (1.0 - (self.rotor_radius_m / (4.0 * z)).powi(2))
    }
}

/// Checks every error-source field (paths under `prefix`, e.g. `plant`).
pub fn validate(
    thrust: &ThrustParams,
    battery: &BatteryParams,
    adapt: &AdaptationParams,
    aero: &AeroParams,
    prefix: &str,
) -> Result<(), FieldError> {
    let f = |name: &str| format!("{prefix}.{name}");
    positive(&f("thrust.scale"), thrust.scale)?;
    if !(0.5..=1.5).contains(&thrust.scale) {
        return Err(FieldError::new(f("thrust.scale"), format!("expected a thrust-map scale between 0.5 and 1.5, got {}", thrust.scale)));
    }
    positive(&f("battery.start_v"), battery.start_v)?;
    non_negative(&f("battery.sag_v_per_s"), battery.sag_v_per_s)?;
    non_negative(&f("battery.thrust_exponent"), battery.thrust_exponent)?;
    non_negative(&f("adaptation.gain_per_s"), adapt.gain_per_s)?;
    non_negative(&f("adaptation.limit_m_s2"), adapt.limit_m_s2)?;
    for (i, &k) in aero.drag_kg_per_rad.iter().enumerate() {
        if !(k.is_finite() && k <= 0.0) {
            return Err(FieldError::new(
                f(&format!("aero.drag_kg_per_rad[{i}]")),
                format!("expected a number <= 0 (drag opposes motion), got {k}"),
            ));
        }
    }
    positive(&f("aero.thrust_coeff_n_s2"), aero.thrust_coeff_n_s2)?;
    positive(&f("aero.rotor_radius_m"), aero.rotor_radius_m)?;
    positive(&f("aero.air_density_kg_m3"), aero.air_density_kg_m3)?;
    positive(&f("aero.jet_spread"), aero.jet_spread)?;
    non_negative(&f("aero.jet_drag_coeff"), aero.jet_drag_coeff)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn battery_sag_loses_thrust_at_the_documented_rate() {
        let b = BatteryParams { sag: true, ..Default::default() };
        assert_eq!(b.thrust_factor(0.0), 1.0);
        // after 60 s: 3.69 → 3.62 V, thrust × (3.62/3.69)^1.35 ≈ 0.974
        let f = b.thrust_factor(60.0);
        assert!((f - 0.9744).abs() < 1e-3, "{f}");
        assert_eq!(BatteryParams::default().thrust_factor(60.0), 1.0);
    }

    #[test]
    fn the_jet_conserves_momentum_and_spreads() {
        let a = AeroParams::default();
        let t = 0.027 * 9.81;
        // at the rotor plane: the far-wake speed 2 v_h = 2 √(T / 2ρA) ≈ 8.3 m/s
        let v_h = (t / (2.0 * 1.225 * a.disk_area_m2())).sqrt();
        assert!((a.jet_speed(t, 1e-9, 0.0) - 2.0 * v_h).abs() < 1e-6);
        // momentum flux ∫ρu²dA at 0.3 m below equals the thrust
        let (n, rmax) = (4000, 0.5);
        let flux: f64 = (0..n)
            .map(|k| {
                let r = (k as f64 + 0.5) * rmax / n as f64;
                1.225 * a.jet_speed(t, 0.3, r).powi(2) * 2.0 * std::f64::consts::PI * r * rmax / n as f64
            })
            .sum();
        assert!((flux / t - 1.0).abs() < 1e-3, "{flux}");
        // decays with depth and off the axis; nothing above
        assert!(a.jet_speed(t, 0.6, 0.0) < a.jet_speed(t, 0.3, 0.0));
        assert!(a.jet_speed(t, 0.3, 0.1) < a.jet_speed(t, 0.3, 0.0));
        assert_eq!(a.downwash_force(t, -0.3, 0.0), 0.0);
        // 0.3 m straight below a hovering Crazyflie: ≈ 0.1 N, about 40 % of its weight
        let f = a.downwash_force(t, 0.3, 0.0);
        assert!((0.05..0.15).contains(&f), "{f}");
    }

    #[test]
    fn ground_effect_raises_thrust_only_near_the_ground() {
        let a = AeroParams { ground_effect: true, ..Default::default() };
        assert!((a.ground_factor(1.0) - 1.0).abs() < 5e-5);
        let near = a.ground_factor(0.02);
        assert!((near - 1.0 / (1.0 - (0.0225f64 / 0.08).powi(2))).abs() < 1e-12 && near > 1.08);
        assert_eq!(AeroParams::default().ground_factor(0.02), 1.0);
    }

    #[test]
    fn errors_name_the_field_and_the_expectation() {
        let (t, b, ad, ae) = (ThrustParams::default(), BatteryParams::default(), AdaptationParams::default(), AeroParams::default());
        validate(&t, &b, &ad, &ae, "plant").unwrap();
        let e = validate(&ThrustParams { scale: 2.0 }, &b, &ad, &ae, "plant").unwrap_err();
        assert_eq!(e.field, "plant.thrust.scale");
        assert!(e.reason.contains("between 0.5 and 1.5"), "{}", e.reason);
        let bad = AeroParams { drag_kg_per_rad: [-1e-7, 1e-7, -1e-7], ..AeroParams::default() };
        let e = validate(&t, &b, &ad, &bad, "plant").unwrap_err();
        assert_eq!(e.field, "plant.aero.drag_kg_per_rad[1]");
        let bad = BatteryParams { sag_v_per_s: -1.0, ..b.clone() };
        assert_eq!(validate(&t, &bad, &ad, &ae, "plant").unwrap_err().field, "plant.battery.sag_v_per_s");
    }
}
