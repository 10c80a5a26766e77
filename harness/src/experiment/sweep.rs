//! The `[sweep]` section: which parameter an experiment varies, as a typed [`Target`], and the
//! values it takes (one run per value).

use crate::columns::summary as S;
use planners::{FieldError, InputError, Scenario};
use serde::Deserialize;
use sim::cell::Cell;
use std::path::Path;

/// The `[sweep]` section as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SweepFile {
    parameter: String,
    values: Vec<toml::Value>,
}

/// What a sweep varies, from its `parameter`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// `scenario`: whole scenario files, the values naming them relative to the experiment
    /// file; how one experiment covers scenarios of different sizes.
    ScenarioFile,
    /// `scenario.<path>`: a value inside the scenario file.
    Scenario(String),
    /// `planner.<path>`: a parameter of every `[[planner]]` entry.
    Planner(String),
    /// `comm.<field>`: a field of the communication model.
    Comm(String),
    /// `family.<param>`: a parameter of the scenario family.
    Family(String),
}

impl Target {
    /// The target a `parameter` names, or why it names none.
    pub fn parse(parameter: &str) -> Result<Self, String> {
        if parameter == "scenario" {
            return Ok(Self::ScenarioFile);
        }
        let bad =
            || format!("expected `scenario`, `scenario.<path>`, `planner.<path>`, `comm.<field>` or `family.<param>`, got `{parameter}`");
        let (root, path) = parameter.split_once('.').ok_or_else(bad)?;
        let path = path.to_string();
        match root {
            "scenario" => Ok(Self::Scenario(path)),
            "planner" => Ok(Self::Planner(path)),
            "comm" => Ok(Self::Comm(path)),
            "family" => Ok(Self::Family(path)),
            _ => Err(bad()),
        }
    }

    /// The summary column holding the swept value: the parameter's last path segment, or
    /// `scenario_file` when whole scenario files are swept (`scenario` holds their names).
    pub fn column(&self) -> &str {
        match self {
            Self::ScenarioFile => S::SCENARIO_FILE.name,
            Self::Scenario(p) | Self::Planner(p) | Self::Comm(p) | Self::Family(p) => p.rsplit('.').next().unwrap_or(p),
        }
    }
}

/// A validated sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The parameter as written (the manifest's `sweep_parameter`).
    pub parameter: String,
    pub target: Target,
    pub values: Vec<toml::Value>,
    /// With [`Target::ScenarioFile`], the swept scenarios (one per value) and their files'
    /// texts; empty otherwise.
    pub scenarios: Vec<(Scenario, String)>,
}

/// The tables a sweep value may override, for one value.
#[derive(Debug, Clone)]
pub(super) struct Overrides {
    pub scenario: toml::Table,
    pub comm: toml::Table,
    pub family: toml::Table,
    /// (path, value) to set in every planner's parameters.
    pub planner: Option<(String, toml::Value)>,
}

impl Sweep {
    /// Checks the section of `file` and, for a scenario-file sweep, reads the swept files.
    pub(super) fn resolve(file: &Path, raw: SweepFile, has_family: bool) -> Result<Self, InputError> {
        let bad = |field: String, reason: String| InputError::field(file, FieldError::new(field, reason));
        let target = Target::parse(&raw.parameter).map_err(|e| bad("sweep.parameter".into(), e))?;
        if matches!(target, Target::Family(_)) && !has_family {
            return Err(bad("sweep.parameter".into(), format!("`{}` sweeps a family parameter, but there is no [family]", raw.parameter)));
        }
        if raw.values.is_empty() {
            return Err(bad("sweep.values".into(), "expected at least one value".into()));
        }
        let mut scenarios = Vec::new();
        if target == Target::ScenarioFile {
            for (vi, v) in raw.values.iter().enumerate() {
                let rel =
                    v.as_str().ok_or_else(|| bad(format!("sweep.values[{vi}]"), format!("expected a scenario file name, got {v}")))?;
                let (f, text) = super::locate::read_scenario(file, &format!("sweep.values[{vi}]"), Path::new(rel))?;
                scenarios.push((Scenario::from_toml_str(&f, &text)?, text));
            }
        }
        Ok(Self { parameter: raw.parameter, target, values: raw.values, scenarios })
    }

    /// The summary column holding the swept value ([`Target::column`]).
    pub fn column(&self) -> &str {
        self.target.column()
    }

    /// Whether the sweep swaps the scenario file rather than a value inside it.
    pub fn swaps_scenario(&self) -> bool {
        self.target == Target::ScenarioFile
    }

    /// The `(column, value)` a run at value `vi` carries.
    pub fn cell(&self, vi: usize) -> (String, Cell) {
        (self.column().to_string(), cell_of(&self.values[vi]))
    }

    /// `overrides` with value `vi` set where the target says, or why it cannot be.
    pub(super) fn apply(&self, vi: usize, overrides: &mut Overrides) -> Result<(), String> {
        let v = self.values[vi].clone();
        match &self.target {
            Target::ScenarioFile => Ok(()),
            Target::Scenario(p) => set_path(&mut overrides.scenario, p, v),
            Target::Comm(p) => set_path(&mut overrides.comm, p, v),
            Target::Family(p) => set_path(&mut overrides.family, p, v),
            Target::Planner(p) => {
                overrides.planner = Some((p.clone(), v));
                Ok(())
            }
        }
    }
}

/// Sets `path` (dot-separated keys) in `table` to `value`, creating tables on the way.
pub(super) fn set_path(table: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), String> {
    let mut keys = path.split('.').peekable();
    let mut cur = table;
    while let Some(k) = keys.next() {
        if k.is_empty() {
            return Err(format!("empty key in `{path}`"));
        }
        if keys.peek().is_none() {
            cur.insert(k.to_string(), value);
            return Ok(());
        }
        let next = cur.entry(k.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = next.as_table_mut().ok_or_else(|| format!("`{k}` in `{path}` is not a table"))?;
    }
    Err(format!("empty parameter path `{path}`"))
}

/// The value of a sweep as a summary cell: numbers as numbers, tables by their `kind`.
fn cell_of(v: &toml::Value) -> Cell {
    match v {
        toml::Value::Integer(i) => Cell::F64(*i as f64),
        toml::Value::Float(x) => Cell::F64(*x),
        toml::Value::Boolean(b) => Cell::Bool(*b),
        toml::Value::String(s) => Cell::Str(s.clone()),
        toml::Value::Table(t) => Cell::Str(t.get("kind").and_then(|k| k.as_str()).map(String::from).unwrap_or_else(|| v.to_string())),
        other => Cell::Str(other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_parse_into_targets_and_columns() {
        assert_eq!(Target::parse("scenario"), Ok(Target::ScenarioFile));
        assert_eq!(Target::parse("scenario.horizon.segments"), Ok(Target::Scenario("horizon.segments".into())));
        assert_eq!(Target::parse("family.uavs").unwrap().column(), "uavs");
        assert_eq!(Target::parse("comm.delay_s").unwrap(), Target::Comm("delay_s".into()));
        assert_eq!(Target::parse("planner.update").unwrap(), Target::Planner("update".into()));
        assert_eq!(Target::ScenarioFile.column(), S::SCENARIO_FILE.name);
        for bad in ["planner", "weather.wind", "", "family"] {
            assert!(Target::parse(bad).unwrap_err().contains(&format!("got `{bad}`")), "{bad}");
        }
    }
}
