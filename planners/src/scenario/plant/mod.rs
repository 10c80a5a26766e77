//! The `[plant]` section of a scenario: what the UAVs physically are.
//!
//! `kind = "double_integrator"` (the default, also when the section is absent) is the
//! paper's exact double integrator (ERRATA, item 10) — results are bit-identical to files
//! without the section. `kind = "quadrotor"` is a Crazyflie 2.x with its on-board cascade,
//! motion capture and radio link (Section 4.2's flight set-up); every parameter has a
//! default taken from a cited identification or stated as a choice ([`vehicle`], [`gains`],
//! [`quadrotor`]), and any of them can be overridden in `[plant.vehicle]`, `[plant.gains]`,
//! `[plant.mocap]`, `[plant.link]`. The dynamics themselves live in the `sim` crate; these
//! are the file's types and their validation. The firmware release modelled is
//! crazyflie-firmware 2025.02 ([`firmware`]); the real-flight error sources are [`effects`].

pub mod effects;
pub mod firmware;
pub mod gains;
pub mod quadrotor;
pub mod vehicle;

pub use effects::{AdaptationParams, AeroParams, BatteryParams, ThrustParams};
pub use firmware::FirmwareParams;
pub use gains::{Gains, Pid};
pub use quadrotor::{LinkParams, MocapParams, QuadrotorConfig};
pub use vehicle::VehicleParams;

use crate::error::FieldError;
use serde::{Deserialize, Serialize};

/// The plant a scenario flies on. (`DoubleIntegrator {}` is a struct variant so that a
/// stray field under `kind = "double_integrator"` is rejected, not ignored.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PlantSpec {
    DoubleIntegrator {},
    Quadrotor(Box<QuadrotorConfig>),
}

impl Default for PlantSpec {
    fn default() -> Self {
        PlantSpec::DoubleIntegrator {}
    }
}

impl PlantSpec {
    /// Checks the quadrotor's parameters against Δ and g (paths under `plant`).
    pub fn validate(&self, control_period_s: f64, g: f64) -> Result<(), FieldError> {
        match self {
            PlantSpec::DoubleIntegrator {} => Ok(()),
            PlantSpec::Quadrotor(q) => q.validate("plant", control_period_s, g),
        }
    }

    pub fn is_double_integrator(&self) -> bool {
        matches!(self, PlantSpec::DoubleIntegrator {})
    }

    /// The `plant` column's value: `double_integrator` or `quadrotor`.
    pub fn kind(&self) -> &'static str {
        match self {
            PlantSpec::DoubleIntegrator {} => "double_integrator",
            PlantSpec::Quadrotor(_) => "quadrotor",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct File {
        #[serde(default)]
        plant: PlantSpec,
    }

    fn parse(text: &str) -> Result<PlantSpec, String> {
        toml::from_str::<File>(text).map(|f| f.plant).map_err(|e| e.to_string())
    }

    #[test]
    fn kinds_parse_with_defaults_and_reject_unknown_fields() {
        assert_eq!(parse("").unwrap(), PlantSpec::default());
        assert_eq!(parse("[plant]\nkind = \"double_integrator\"\n").unwrap(), PlantSpec::default());
        let q = parse("[plant]\nkind = \"quadrotor\"\n[plant.vehicle]\nmass_kg = 0.032\n").unwrap();
        let PlantSpec::Quadrotor(c) = &q else { panic!("{q:?}") };
        assert_eq!(c.vehicle.mass_kg, 0.032);
        assert_eq!(c.vehicle.arm_m, 0.046);
        assert_eq!(c.gains, Gains::default());
        q.validate(0.04, 9.81).unwrap();
        assert!(parse("[plant]\nkind = \"quadrotor\"\nphysics_khz = 1\n").unwrap_err().contains("physics_khz"));
        assert!(parse("[plant]\nkind = \"quadrotor\"\n[plant.vehicle]\nmas_kg = 1\n").unwrap_err().contains("mas_kg"));
        assert!(parse("[plant]\nkind = \"helicopter\"\n").is_err());
        assert!(parse("[plant]\nkind = \"double_integrator\"\nmass_kg = 1\n").is_err());
    }
}
