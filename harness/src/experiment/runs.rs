//! Expanding an experiment into its runs: every sweep value × family instance × seed ×
//! planner entry, each planner built (and so checked) on its run's scenario.

use super::families::{FamilySpec, FamilyTag};
use super::sweep::{set_path, Overrides, Sweep, Target};
use planners::planner::parse_params;
use planners::{BuildContext, FieldError, InputError, Scenario};
use serde::Deserialize;
use sim::cell::Cell;
use sim::comm::CommSpec;
use sim::registry;
use std::path::Path;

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

/// One closed-loop run of an experiment: a planner on a (possibly swept) scenario with a seed.
#[derive(Debug, Clone)]
pub struct RunSpec {
    pub label: String,
    pub kind: String,
    pub params: toml::Table,
    /// Every planner parameter with its defaults filled in, as the registry resolved them
    /// (recorded in the manifest).
    pub resolved_params: serde_json::Value,
    pub scenario: Scenario,
    pub comm: CommSpec,
    pub seed: u64,
    /// (column, value) of the swept parameter, if any.
    pub sweep: Option<(String, Cell)>,
    /// The family member this run flies (the `family`, `instance` and `rejected_draws`
    /// columns), if the experiment has a `[family]`.
    pub family: Option<FamilyTag>,
}

/// What the runs are expanded from: an experiment file's parts, parsed and validated.
pub(super) struct Plan<'a> {
    pub file: &'a Path,
    pub scenario_file: &'a Path,
    pub scenario: &'a Scenario,
    /// The scenario file as a table, for `scenario.<path>` sweeps.
    pub scenario_table: &'a toml::Table,
    pub comm: &'a toml::Table,
    /// The `[family]` section parsed, and as written (for `family.<param>` sweeps).
    pub family: Option<(&'a FamilySpec, &'a toml::Table)>,
    pub sweep: Option<&'a Sweep>,
    pub seeds: &'a [u64],
    pub planners: &'a [PlannerSpec],
    pub build_context: &'a BuildContext,
}

/// A flight of one sweep value: its scenario and, in a family, its instance tag and text.
type Flight = (Scenario, Option<(FamilyTag, String)>);

impl Plan<'_> {
    fn bad(&self, field: impl Into<String>, reason: impl Into<String>) -> InputError {
        InputError::field(self.file, FieldError::new(field, reason))
    }

    /// The runs in order (sweep value, family instance, seed, planner entry), and the text of
    /// every family instance flown, in that order (they decide whether results are current).
    pub fn expand(&self) -> Result<(Vec<RunSpec>, Vec<String>), InputError> {
        let values: Vec<Option<usize>> = match self.sweep {
            Some(sw) => (0..sw.values.len()).map(Some).collect(),
            None => vec![None],
        };
        let mut runs = Vec::new();
        let mut instance_texts = Vec::new();
        for value in values {
            let overrides = self.overrides(value)?;
            let base = self.value_scenario(value, &overrides.scenario)?;
            let comm: CommSpec = parse_params(&overrides.comm).map_err(|e| self.bad(format!("comm.{}", e.field), e.reason))?;
            comm.validate().map_err(|e| self.bad(e.field, e.reason))?;
            for (flight, tag) in self.flights(value, &overrides.family, base)? {
                let tag = tag.map(|(tag, text)| {
                    instance_texts.push(text);
                    tag
                });
                for &seed in self.seeds {
                    for (k, p) in self.planners.iter().enumerate() {
                        runs.push(self.build(k, p, &flight, tag.as_ref(), seed, &comm, value, overrides.planner.as_ref())?);
                    }
                }
            }
        }
        Ok((runs, instance_texts))
    }

    /// The tables as written with sweep value `value` set.
    fn overrides(&self, value: Option<usize>) -> Result<Overrides, InputError> {
        let mut o = Overrides {
            scenario: self.scenario_table.clone(),
            comm: self.comm.clone(),
            family: self.family.map(|(_, t)| t.clone()).unwrap_or_default(),
            planner: None,
        };
        if let (Some(sw), Some(vi)) = (self.sweep, value) {
            sw.apply(vi, &mut o).map_err(|e| self.bad(format!("sweep.values[{vi}]"), e))?;
        }
        Ok(o)
    }

    /// The scenario of sweep value `value`: a swept file, the scenario table with the value
    /// set, or the scenario as written.
    fn value_scenario(&self, value: Option<usize>, table: &toml::Table) -> Result<Scenario, InputError> {
        let (Some(sw), Some(vi)) = (self.sweep, value) else {
            return Ok(self.scenario.clone());
        };
        match &sw.target {
            Target::ScenarioFile => Ok(sw.scenarios[vi].0.clone()),
            Target::Scenario(_) => {
                let text = toml::to_string(table).map_err(|e| self.bad("sweep", e.to_string()))?;
                Scenario::from_toml_str(self.scenario_file, &text).map_err(|e| {
                    self.bad(format!("sweep.values[{vi}]"), format!("{} = {} gives an invalid scenario: {e}", sw.parameter, sw.values[vi]))
                })
            }
            _ => Ok(self.scenario.clone()),
        }
    }

    /// The family's instances on this value's base scenario, or the base alone.
    fn flights(&self, value: Option<usize>, family_table: &toml::Table, base: Scenario) -> Result<Vec<Flight>, InputError> {
        if self.family.is_none() {
            return Ok(vec![(base, None)]);
        }
        let (f, instances) =
            FamilySpec::from_table(family_table).and_then(|f| f.expand(&base).map(|inst| (f, inst))).map_err(|e| {
                match (value, self.sweep.filter(|s| matches!(s.target, Target::Family(_)))) {
                    (Some(vi), Some(sw)) => {
                        self.bad(format!("sweep.values[{vi}]"), format!("{} = {}: {}: {}", sw.parameter, sw.values[vi], e.field, e.reason))
                    }
                    _ => self.bad(e.field, e.reason),
                }
            })?;
        Ok(instances
            .into_iter()
            .map(|i| {
                let tag = FamilyTag { kind: f.kind.clone(), instance: i.index, rejected_draws: i.rejected_draws };
                (i.scenario, Some((tag, i.text)))
            })
            .collect())
    }

    /// Planner entry `k` built on `flight`: the run, or the entry's error.
    fn build(
        &self,
        k: usize,
        p: &PlannerSpec,
        flight: &Scenario,
        tag: Option<&FamilyTag>,
        seed: u64,
        comm: &CommSpec,
        value: Option<usize>,
        planner_override: Option<&(String, toml::Value)>,
    ) -> Result<RunSpec, InputError> {
        let mut params = p.params.clone();
        if let Some((path, v)) = planner_override {
            set_path(&mut params, path, v.clone()).map_err(|e| self.bad("sweep.parameter", e))?;
        }
        let built = registry::build(&p.kind, flight, &params, self.build_context).map_err(|e| {
            let at = tag.map(|t| format!(" (family instance {})", t.instance)).unwrap_or_default();
            self.bad(format!("planner[{k}].params.{}", e.field), format!("{}{at}", e.reason))
        })?;
        Ok(RunSpec {
            label: p.label().to_string(),
            kind: p.kind.clone(),
            params,
            resolved_params: built.resolved_params,
            scenario: flight.clone(),
            comm: *comm,
            seed,
            sweep: self.sweep.zip(value).map(|(sw, vi)| sw.cell(vi)),
            family: tag.cloned(),
        })
    }
}
