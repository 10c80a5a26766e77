//! Experiment files (TOML): a scenario and the planners to run on it.
//!
//! ```toml
//! name = "paper_3uav"                     # output folder and `experiment` name
//! description = "…"
//! scenario = "scenarios/paper_3uav.toml"  # relative to this file
//! seed = 0                                # seeds disturbances (optional)
//!
//! [[planner]]
//! kind = "dnmpc"                          # a name from `swarmbench list`
//! label = "dnmpc"                         # the `planner` column (defaults to kind)
//! [planner.params]                        # the planner's own parameters
//! update = "jacobi"
//! ```

use planners::error::{from_toml, read_file};
use planners::{registry, FieldError, InputError, Scenario};
use serde::Deserialize;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentFile {
    name: String,
    #[serde(default)]
    description: String,
    scenario: PathBuf,
    #[serde(default)]
    seed: u64,
    #[serde(rename = "planner")]
    planners: Vec<PlannerSpec>,
}

/// One `[[planner]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSpec {
    pub kind: String,
    #[serde(default)]
    pub label: Option<String>,
    #[serde(default)]
    pub params: toml::Table,
}

impl PlannerSpec {
    /// The `planner` column value.
    pub fn label(&self) -> &str {
        self.label.as_deref().unwrap_or(&self.kind)
    }
}

/// A loaded and validated experiment.
#[derive(Debug, Clone)]
pub struct Experiment {
    pub file: PathBuf,
    pub name: String,
    pub description: String,
    pub scenario_file: PathBuf,
    pub scenario: Scenario,
    /// SHA-256 of the scenario file's bytes.
    pub scenario_sha256: String,
    /// SHA-256 of the experiment file's bytes.
    pub experiment_sha256: String,
    pub seed: u64,
    pub planners: Vec<PlannerSpec>,
}

/// Hex SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

impl Experiment {
    /// Reads the experiment file, its scenario, and checks every planner entry by building it.
    pub fn load(file: &Path) -> Result<Self, InputError> {
        let text = read_file(file)?;
        let raw: ExperimentFile = from_toml(file, &text)?;
        let bad = |field: String, reason: String| InputError::field(file, FieldError::new(field, reason));
        if raw.name.trim().is_empty() || raw.name.contains(['/', '\\']) {
            return Err(bad("name".into(), "expected a non-empty name without path separators".into()));
        }
        if raw.planners.is_empty() {
            return Err(bad("planner".into(), "expected at least one [[planner]]".into()));
        }
        let scenario_file = file.parent().unwrap_or(Path::new(".")).join(&raw.scenario);
        let scenario_text = read_file(&scenario_file)?;
        let scenario = Scenario::from_toml_str(&scenario_file, &scenario_text)?;
        let mut labels = std::collections::HashSet::new();
        for (k, p) in raw.planners.iter().enumerate() {
            let Some(entry) = registry::find(&p.kind) else {
                let known: Vec<_> = registry::PLANNERS.iter().map(|e| e.name).collect();
                return Err(bad(format!("planner[{k}].kind"), format!("unknown planner `{}`, expected one of {known:?}", p.kind)));
            };
            (entry.build)(&scenario, &p.params)
                .map_err(|e| bad(format!("planner[{k}].params.{}", e.field), e.reason))?;
            if !labels.insert(p.label().to_string()) {
                return Err(bad(format!("planner[{k}].label"), format!("duplicate label `{}`", p.label())));
            }
        }
        Ok(Self {
            file: file.to_path_buf(),
            name: raw.name,
            description: raw.description,
            scenario_file,
            scenario_sha256: sha256_hex(scenario_text.as_bytes()),
            experiment_sha256: sha256_hex(text.as_bytes()),
            scenario,
            seed: raw.seed,
            planners: raw.planners,
        })
    }
}
