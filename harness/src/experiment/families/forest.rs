//! `forest`: a swarm in formation crossing a seeded random field of cylinders of a given
//! density — `swarmbench gen`'s scenario ([`crate::experiment::scenario_gen::layout`]) with the obstacle
//! count set by a density and one field per instance.
//!
//! The swarm (a grid of ⌈√n⌉ rows or a line, `spacing_m` apart, at 1 m) flies +y from the
//! start region to the goal region, the same formation shifted; between them lies a band
//! `band_depth_m` deep reaching `band_side_m` beyond the swarm on each side, holding
//! round(`density_per_m2` × band area) axes, each uniform in the band and at least
//! 2·0.5 + `spacing_m` from every earlier axis (sequential rejection; rejected positions are
//! counted). Start and goal regions stay ≥ 0.5 + 0.3 m from every axis by construction.
//!
//! | parameter | default | meaning |
//! |---|---|---|
//! | `uavs` | 4 | n |
//! | `formation` | `"grid"` | `"grid"` or `"line"` |
//! | `spacing_m` | 0.8 | neighbour distance in the formation, ≥ ξ_pr + 0.3 m |
//! | `density_per_m2` | 0.15 | axes per m² of band (≤ 0.2: random sequential packing of 1.8 m discs jams near 0.21) |
//! | `band_depth_m` | 4.0 | depth (y) of the band, m |
//! | `band_side_m` | 2.0 | extent of the band beyond the swarm's width on each side, m |
//! | `comm_radius_m` | none | `[communication] radius_m` (none: all-to-all) |
//!
//! Formation: θ_ij = p_i,tgt − p_j,tgt (`from_targets`), the swarm keeps its shape, as in
//! `gen`. Time cap 2·(flight length)/v_max + 20 s. Obstacle safety radius 0.5 m (the paper's).

use super::{params, Built, Family};
use crate::experiment::scenario_gen::{layout, Band, FormationKind, GenSpec, ObstacleCount};
use planners::{FieldError, Scenario};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Shape {
    Grid,
    Line,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    #[serde(default = "uavs")]
    uavs: usize,
    #[serde(default = "grid")]
    formation: Shape,
    #[serde(default = "spacing")]
    spacing_m: f64,
    #[serde(default = "density")]
    density_per_m2: f64,
    #[serde(default = "depth")]
    band_depth_m: f64,
    #[serde(default = "side")]
    band_side_m: f64,
    #[serde(default)]
    comm_radius_m: Option<f64>,
}

fn uavs() -> usize {
    4
}
fn grid() -> Shape {
    Shape::Grid
}
fn spacing() -> f64 {
    0.8
}
fn density() -> f64 {
    0.15
}
fn depth() -> f64 {
    4.0
}
fn side() -> f64 {
    2.0
}

/// The most UAVs of a forest instance (a forest is a flight test, not the scaling experiment).
pub const MAX_UAVS: usize = 1000;

pub struct Forest {
    base: Scenario,
    spec: GenSpec,
    band: Band,
    density: f64,
}

/// `gen`'s option names, as the family's parameters.
fn rename(e: FieldError) -> FieldError {
    let field = match e.field.as_str() {
        "--uavs" => "family.uavs",
        "--spacing" => "family.spacing_m",
        "--obstacles" => "family.density_per_m2",
        "--radius" => "family.comm_radius_m",
        _ => "family",
    };
    FieldError::new(field, e.reason)
}

impl Forest {
    pub fn new(base: &Scenario, table: &toml::Table) -> Result<Self, FieldError> {
        let p: Params = params(table)?;
        if p.uavs == 0 || p.uavs > MAX_UAVS {
            return Err(FieldError::new("family.uavs", format!("expected 1..={MAX_UAVS} UAVs, got {}", p.uavs)));
        }
        if !(p.density_per_m2.is_finite() && (0.0..=1.0).contains(&p.density_per_m2)) {
            return Err(FieldError::new("family.density_per_m2", format!("expected a density in [0, 1] per m², got {}", p.density_per_m2)));
        }
        for (name, x) in [("band_depth_m", p.band_depth_m), ("band_side_m", p.band_side_m)] {
            if !(x.is_finite() && x > 0.0 && x <= 1e3) {
                return Err(FieldError::new(format!("family.{name}"), format!("expected a length in (0, 1000] m, got {x}")));
            }
        }
        if let Some(r) = p.comm_radius_m.filter(|r| !(r.is_finite() && *r > 0.0 && *r <= 1e5)) {
            return Err(FieldError::new("family.comm_radius_m", format!("expected a radius in (0, 1e5] m, got {r}")));
        }
        let formation = match p.formation {
            Shape::Grid => FormationKind::Grid,
            Shape::Line => FormationKind::Line,
        };
        let spec = GenSpec {
            uavs: p.uavs,
            formation,
            obstacles: 0,
            seed: 0,
            spacing_m: p.spacing_m,
            rows: None,
            radius_m: p.comm_radius_m,
            all_to_all: true,
            time_cap_s: None,
        };
        let fam =
            Self { base: base.clone(), spec, band: Band { depth_m: p.band_depth_m, side_m: p.band_side_m }, density: p.density_per_m2 };
        // The swarm's geometry does not depend on the draw: check it once, here.
        fam.draw(&mut <ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0)).map(|_| ()).or_else(|e| {
            if e.field == "family.density_per_m2" {
                Ok(())
            } else {
                Err(e)
            }
        })?;
        Ok(fam)
    }

    fn draw(&self, rng: &mut ChaCha8Rng) -> Result<(Scenario, usize), FieldError> {
        layout(&self.base, &self.spec, self.band, ObstacleCount::Density(self.density), rng).map_err(rename)
    }
}

impl Family for Forest {
    fn size(&self) -> Option<usize> {
        None
    }

    fn build(&self, _k: usize, rng: &mut ChaCha8Rng) -> Result<Built, FieldError> {
        let mut rejected = 0;
        let (scenario, whole) = super::draw::redraw("family.density_per_m2", || {
            let (s, r) = self.draw(rng)?;
            rejected += r;
            Ok(s)
        })?;
        Ok(Built { scenario, rejected_draws: rejected + whole })
    }
}
