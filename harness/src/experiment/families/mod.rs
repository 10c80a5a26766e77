//! Scenario families: many scenarios drawn from one seeded recipe, so that a verdict rests on
//! a distribution of flights rather than on one deterministic flight in one layout.
//!
//! An experiment names a family in its `[family]` section; the instances are generated when
//! the experiment is loaded (never committed as files), each one a scenario that goes through
//! [`Scenario::from_toml_str`], the path every scenario file takes:
//!
//! ```toml
//! scenario = "scenarios/paper_3uav.toml"  # the base: parameters (and geometry where a family uses it)
//! [family]
//! kind = "random_transitions"             # one of [`KINDS`]
//! instances = 8                           # or "all" for a finite family (paper_layouts)
//! full_instances = 32                     # optional: the documented full set, flown instead
//!                                         # by `swarmbench run --full`; a seeded subset of a
//!                                         # finite family is the start of the full one's order
//! seed = 0                                # instance k draws from ChaCha8(seed), stream k
//! uavs = 4                                # the kind's own parameters (see its module)
//! ```
//!
//! Instance k depends only on (kind, parameters, base scenario, seed, k): its random numbers
//! come from stream k of the ChaCha8 generator seeded with `seed`, so `swarmbench gen
//! --family KIND --seed S --instance k` writes exactly instance k of the family, alone. Every
//! family keeps the base scenario's horizon, bounds, weights, penalties, ξ_pr, vehicle,
//! plant, disturbance and communication (the paper's NMPC parameters with the paper's file
//! as base) and replaces what its module documents. Draws that break a rule (overlapping
//! safety circles, a start or target inside a safety circle, two UAVs closer than ξ_pr at
//! the start or at the targets, a failing scenario validation) are drawn again and counted
//! ([`Instance::rejected_draws`], the `rejected_draws` column).
//!
//! A finite family (`paper_layouts`) numbers its members 0..size; `instances = N < size`
//! picks N of them by a seeded shuffle (listed in member order), `instances = "all"` takes
//! every member. The `instance` column is always the member's index in the family, so runs
//! of different experiments on the same family pair up on it.

pub mod antipodal;
mod draw;
pub mod forest;
pub mod generate;
pub mod paper_layouts;
pub mod perturbed;
pub mod random_transitions;

use crate::columns::summary as S;
use planners::planner::parse_params;
use planners::{FieldError, Scenario};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::de::DeserializeOwned;
use std::path::Path;

pub use draw::{problems, MAX_DRAWS};

/// The family kinds, as written in `[family] kind`.
pub const KINDS: [&str; 5] = ["paper_layouts", "perturbed", "antipodal", "random_transitions", "forest"];

/// Keys of `[family]` that are not the kind's own parameters.
const COMMON_KEYS: [&str; 4] = ["kind", "instances", "seed", FULL_INSTANCES];

/// The `[family]` key naming the size of the documented full set (`swarmbench run --full`),
/// where `instances` is what `make reproduce` flies.
pub const FULL_INSTANCES: &str = "full_instances";

/// How many instances an experiment takes from its family.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Instances {
    All,
    Count(usize),
}

/// A parsed `[family]` section: the kind, the instance count and seed, the kind's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilySpec {
    pub kind: String,
    pub instances: Instances,
    pub seed: u64,
    /// The kind's own parameters (every key of `[family]` but kind, instances, seed).
    pub params: toml::Table,
}

/// One generated scenario of a family.
#[derive(Debug, Clone)]
pub struct Instance {
    /// The member's index in the family (the `instance` column).
    pub index: usize,
    /// The scenario file text (what `gen --family` writes).
    pub text: String,
    /// `text` parsed and validated.
    pub scenario: Scenario,
    /// Draws rejected before this one was accepted.
    pub rejected_draws: usize,
}

/// What a run records of its family member: the `family` (kind), `instance` (member index)
/// and `rejected_draws` columns of its summary and step rows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FamilyTag {
    pub kind: String,
    pub instance: usize,
    pub rejected_draws: usize,
}

impl FamilyTag {
    /// The three columns, in order (inserted before `run`, after any sweep column).
    pub fn cells(&self) -> [(String, sim::cell::Cell); 3] {
        use sim::cell::Cell;
        [
            (S::FAMILY.name.into(), Cell::Str(self.kind.clone())),
            (S::INSTANCE.name.into(), Cell::I64(self.instance as i64)),
            (S::REJECTED_DRAWS.name.into(), Cell::I64(self.rejected_draws as i64)),
        ]
    }

    /// `row` with the three columns inserted before its `run` column.
    pub fn tag(&self, mut row: sim::cell::Row) -> sim::cell::Row {
        let at = row.iter().position(|(n, _)| n == S::RUN.name).unwrap_or(row.len().min(1));
        row.splice(at..at, self.cells());
        row
    }
}

/// What a family module makes of one instance before it is written out.
pub struct Built {
    pub scenario: Scenario,
    pub rejected_draws: usize,
}

/// One family, its parameters parsed and checked against the base scenario.
pub trait Family: Send + Sync {
    /// Number of members of a finite family; `None` when instances are drawn without end.
    fn size(&self) -> Option<usize>;
    /// Member `k`, drawing from `rng` (stream k of the family's seed). Errors are
    /// (field, reason), the field a `family.<param>`.
    fn build(&self, k: usize, rng: &mut ChaCha8Rng) -> Result<Built, FieldError>;
}

fn bad(field: &str, reason: impl Into<String>) -> FieldError {
    FieldError::new(field, reason)
}

/// Parses a kind's parameter table into its `Params`, fields named `family.<path>`.
pub(crate) fn params<T: DeserializeOwned>(table: &toml::Table) -> Result<T, FieldError> {
    parse_params(table).map_err(|e| {
        // An unknown key is reported at the table itself: name the key.
        let unknown = e.reason.strip_prefix("unknown field `").and_then(|r| r.split('`').next());
        let field = match (unknown, e.field.as_str()) {
            (Some(key), "." | "") => format!("family.{key}"),
            (_, "." | "") => "family".to_string(),
            (_, f) => format!("family.{f}"),
        };
        FieldError::new(field, e.reason)
    })
}

impl FamilySpec {
    /// Reads a `[family]` table; errors name `family.<field>`.
    pub fn from_table(t: &toml::Table) -> Result<Self, FieldError> {
        let kind = match t.get("kind") {
            Some(toml::Value::String(k)) if KINDS.contains(&k.as_str()) => k.clone(),
            Some(v) => return Err(bad("family.kind", format!("expected one of {}, got {v}", KINDS.join(", ")))),
            None => return Err(bad("family.kind", format!("missing; expected one of {}", KINDS.join(", ")))),
        };
        let count = |key: &str| match t.get(key) {
            None => Ok(Instances::All),
            Some(toml::Value::String(s)) if s == "all" => Ok(Instances::All),
            Some(toml::Value::Integer(n)) if *n >= 1 && *n <= 1_000_000 => Ok(Instances::Count(*n as usize)),
            Some(v) => Err(bad(&format!("family.{key}"), format!("expected a count in 1..=1000000 or \"all\", got {v}"))),
        };
        count(FULL_INSTANCES)?;
        let instances = count("instances")?;
        let seed = match t.get("seed") {
            None => 0,
            Some(toml::Value::Integer(s)) if *s >= 0 => *s as u64,
            Some(v) => return Err(bad("family.seed", format!("expected an integer >= 0, got {v}"))),
        };
        let params = t.iter().filter(|(k, _)| !COMMON_KEYS.contains(&k.as_str())).map(|(k, v)| (k.clone(), v.clone())).collect();
        Ok(Self { kind, instances, seed, params })
    }

    /// The family, its parameters checked against `base` (the experiment's scenario).
    pub fn family(&self, base: &Scenario) -> Result<Box<dyn Family>, FieldError> {
        Ok(match self.kind.as_str() {
            "paper_layouts" => Box::new(paper_layouts::PaperLayouts::new(base, &self.params)?),
            "perturbed" => Box::new(perturbed::Perturbed::new(base, &self.params)?),
            "antipodal" => Box::new(antipodal::Antipodal::new(base, &self.params)?),
            "random_transitions" => Box::new(random_transitions::RandomTransitions::new(base, &self.params)?),
            "forest" => Box::new(forest::Forest::new(base, &self.params)?),
            other => return Err(bad("family.kind", format!("expected one of {}, got `{other}`", KINDS.join(", ")))),
        })
    }

    /// The member indices this spec takes from `family`.
    pub fn members(&self, family: &dyn Family) -> Result<Vec<usize>, FieldError> {
        match (family.size(), self.instances) {
            (None, Instances::Count(n)) => Ok((0..n).collect()),
            (None, Instances::All) => {
                Err(bad("family.instances", format!("`{}` has no end of instances; expected a count, e.g. instances = 16", self.kind)))
            }
            (Some(size), Instances::All) => Ok((0..size).collect()),
            (Some(size), Instances::Count(n)) if n > size => {
                Err(bad("family.instances", format!("`{}` has {size} members here, expected at most {size}, got {n}", self.kind)))
            }
            (Some(size), Instances::Count(n)) => {
                let mut all: Vec<usize> = (0..size).collect();
                all.shuffle(&mut ChaCha8Rng::seed_from_u64(self.seed));
                let mut pick = all[..n].to_vec();
                pick.sort_unstable();
                Ok(pick)
            }
        }
    }

    /// Instance `k` alone (what `gen --family … --instance k` writes).
    pub fn instance(&self, family: &dyn Family, k: usize) -> Result<Instance, FieldError> {
        if let Some(size) = family.size().filter(|&s| k >= s) {
            return Err(bad("--instance", format!("`{}` has {size} members here, expected an index < {size}, got {k}", self.kind)));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(k as u64);
        let Built { mut scenario, rejected_draws } = family.build(k, &mut rng)?;
        scenario.name = format!("{}_s{}_i{k}", self.kind, self.seed);
        let params = if self.params.is_empty() { String::from("defaults") } else { inline(&self.params) };
        scenario.description = format!(
            "Instance {k} of the `{}` family (seed {}, parameters: {params}) on the base scenario `{}`",
            self.kind, self.seed, scenario.description
        );
        let text = toml::to_string(&scenario).map_err(|e| bad("family", format!("cannot serialise instance {k}: {e}")))?;
        let text = format!("# {}\n{text}", scenario.description.replace('\n', " "));
        let source = format!("family {} instance {k}", self.kind);
        let scenario = Scenario::from_toml_str(Path::new(&source), &text)
            .map_err(|e| bad("family", format!("instance {k} does not validate (a generator bug): {e}")))?;
        Ok(Instance { index: k, text, scenario, rejected_draws })
    }

    /// Every instance this spec takes from its family on `base`.
    pub fn expand(&self, base: &Scenario) -> Result<Vec<Instance>, FieldError> {
        let family = self.family(base)?;
        self.members(family.as_ref())?.into_iter().map(|k| self.instance(family.as_ref(), k)).collect()
    }
}

/// `{ a = 1, b = 2 }` without the braces, keys sorted (toml tables are ordered maps).
fn inline(t: &toml::Table) -> String {
    t.iter().map(|(k, v)| format!("{k} = {v}")).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests;
