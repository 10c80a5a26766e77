//! The one place that names every planner. Adding a planner = one line in [`PLANNERS`].

use crate::error::FieldError;
use crate::planner::Planner;
use crate::scenario::Scenario;

/// Builds a planner for a scenario from its `params` table of the experiment file.
pub type Build = fn(&Scenario, &toml::Table) -> Result<Box<dyn Planner>, FieldError>;

/// A registered planner.
pub struct PlannerEntry {
    /// The `kind` of a `[[planner]]` entry in an experiment file.
    pub name: &'static str,
    /// One line for `swarmbench list`.
    pub summary: &'static str,
    pub build: Build,
}

/// Every planner swarmbench knows.
pub const PLANNERS: &[PlannerEntry] = &[
    crate::dnmpc::ENTRY,
    crate::luis_nlp::ENTRY,
    crate::apf::ENTRY,
    crate::cnmpc::ENTRY,
    crate::luis_qp::ENTRY,
    crate::hybrid_astar::ENTRY,
];

/// The entry named `name`.
pub fn find(name: &str) -> Option<&'static PlannerEntry> {
    PLANNERS.iter().find(|p| p.name == name)
}

/// Deserializes a planner's parameter table, naming the offending field on error.
pub fn parse_params<T: serde::de::DeserializeOwned>(table: &toml::Table) -> Result<T, FieldError> {
    serde_path_to_error::deserialize(toml::Value::Table(table.clone()))
        .map_err(|e| FieldError::new(e.path().to_string(), e.into_inner().to_string()))
}
