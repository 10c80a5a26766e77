//! `swarmbench gen --family`: one instance of a scenario family as scenario-file text.

use super::FamilySpec;
use crate::experiment::scenario_gen;
use planners::{FieldError, InputError, Scenario};
use std::path::Path;

/// `gen --family KIND [--param KEY=VALUE]... --seed S --instance K [--base FILE]`: the text of
/// instance K of a scenario family ([`super`]), the same text an experiment with
/// that `[family]` (on the same base scenario) flies as its instance K. `params` are
/// KEY=VALUE pairs, VALUE a TOML value (a bare word counts as a string); the base defaults to
/// the paper's scenario, built in.
pub fn generate_family(kind: &str, params: &[String], seed: u64, instance: usize, base: Option<&Path>) -> Result<String, InputError> {
    let src = Path::new("swarmbench gen");
    let bad = |field: &str, reason: String| InputError::field(src, FieldError::new(field, reason));
    let base = match base {
        Some(f) => Scenario::load(f)?,
        None => Scenario::from_toml_str(Path::new("experiments/scenarios/paper_3uav.toml"), scenario_gen::PAPER)?,
    };
    let mut table = toml::Table::new();
    table.insert("kind".into(), toml::Value::String(kind.into()));
    table.insert(
        "seed".into(),
        toml::Value::Integer(i64::try_from(seed).map_err(|_| bad("--seed", format!("expected at most {}, got {seed}", i64::MAX)))?),
    );
    for p in params {
        let Some((key, value)) = p.split_once('=') else {
            return Err(bad("--param", format!("expected KEY=VALUE, got `{p}`")));
        };
        let key = key.trim();
        if key.is_empty() || ["kind", "seed", "instances"].contains(&key) {
            return Err(bad("--param", format!("expected a parameter of the family (kind, seed and instances are options), got `{key}`")));
        }
        let value = toml::from_str::<toml::Table>(&format!("v = {value}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(value.trim().to_string()));
        table.insert(key.to_string(), value);
    }
    let to_input = |e: FieldError| InputError::field(src, e);
    let spec = FamilySpec::from_table(&table).map_err(to_input)?;
    let family = spec.family(&base).map_err(to_input)?;
    Ok(spec.instance(family.as_ref(), instance).map_err(to_input)?.text)
}
