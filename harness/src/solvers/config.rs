//! The comparison's configuration file (`experiments/solvers/backends.toml`): the labelled
//! backend variants to run and how timings are summarised.
//!
//! A variant is a (backend kind, settings table) pair: `kind` is the planners' `backend`
//! parameter and `settings` the table that kind reads in an experiment file (`solver` for
//! `native`, `ipopt` for `ipopt`), so `ipopt_lbfgs` and `ipopt_exact` are two entries of one
//! kind with different tables, and a new backend kind is one more match arm in
//! [`Variant::build`]. The file is not an experiment (no scenario, no closed loop): it lives in
//! a subfolder that `make reproduce`, `list` and `report` do not read.
//!
//! ```toml
//! description = "…"
//! repeats = 5            # solves per instance and backend; the median time is reported
//! time_limit_s = 10.0    # the time a failed solve counts for in the shifted geometric means
//! shifts_s = [10.0, 1e-4]
//! [[backend]]
//! label = "ipopt_lbfgs"
//! kind = "ipopt"
//! settings = { tol = 1e-8, max_iter = 500 }
//! ```

use super::csv_file::plain_field;
use crate::error::{Error, Result};
use planners::backend_choice::BackendKind;
use planners::ipopt::IpoptSettings;
use planners::open_panoc::OpenSettings;
use planners::solver::{Backend, Settings};
use planners::{FieldError, InputError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

fn default_repeats() -> usize {
    5
}
fn default_time_limit() -> f64 {
    10.0
}
/// qpbenchmark's shift for computation times (10 s) and one at the scale of these solves.
fn default_shifts() -> Vec<f64> {
    vec![10.0, 1e-4]
}
fn default_gap() -> f64 {
    1e-6
}

/// One labelled backend configuration as written in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantSpec {
    /// The `backend` column of the tables (letters, digits, `_`, `-`, `.`).
    pub label: String,
    pub kind: BackendKind,
    /// The kind's settings; every field not given takes its default.
    #[serde(default)]
    pub settings: toml::Table,
}

/// The file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfigFile {
    pub description: String,
    #[serde(default = "default_repeats")]
    pub repeats: usize,
    #[serde(default = "default_time_limit")]
    pub time_limit_s: f64,
    #[serde(default = "default_shifts")]
    pub shifts_s: Vec<f64>,
    /// A backend whose objective exceeds the best by more than this (relative) is flagged.
    #[serde(default = "default_gap")]
    pub gap_tolerance: f64,
    #[serde(rename = "backend")]
    pub backends: Vec<VariantSpec>,
}

/// A variant with its settings parsed (defaults filled in) and validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    pub label: String,
    pub kind: BackendKind,
    native: Settings,
    ipopt: IpoptSettings,
    open: OpenSettings,
}

impl Variant {
    fn parse(spec: &VariantSpec, prefix: &str) -> Result<Self, FieldError> {
        fn table<T: serde::de::DeserializeOwned>(t: &toml::Table, prefix: &str) -> Result<T, FieldError> {
            T::deserialize(toml::Value::Table(t.clone())).map_err(|e| FieldError::new(prefix, e.to_string()))
        }
        let at = format!("{prefix}settings");
        let (mut native, mut ipopt, mut open) = (Settings::default(), IpoptSettings::default(), OpenSettings::default());
        #[allow(unreachable_patterns)] // a kind added to planners needs its arm here; until then it is refused
        match spec.kind {
            BackendKind::Native => {
                native = table(&spec.settings, &at)?;
                native.validate_at(&format!("{at}."))?;
            }
            BackendKind::Ipopt => {
                ipopt = table(&spec.settings, &at)?;
                ipopt.validate_at(&format!("{at}."))?;
            }
            BackendKind::Open => {
                open = table(&spec.settings, &at)?;
                open.validate_at(&format!("{at}."))?;
            }
            other => {
                return Err(FieldError::new(
                    format!("{prefix}kind"),
                    format!("{other:?} has no settings reader in harness/src/solvers/config.rs yet"),
                ));
            }
        }
        spec.kind.check_available().map_err(|e| FieldError::new(format!("{prefix}kind"), e.reason))?;
        Ok(Self { label: spec.label.clone(), kind: spec.kind, native, ipopt, open })
    }

    /// A fresh backend for problems of `dim` variables.
    pub fn build(&self, dim: usize) -> Result<Box<dyn Backend>> {
        self.kind.build_with(dim, self.native, self.ipopt, self.open).map_err(|e| Error::Run(format!("backend {}: {}", self.label, e)))
    }

    /// The settings in force (defaults filled in), for the manifest.
    pub fn resolved_settings(&self) -> serde_json::Value {
        #[allow(unreachable_patterns)]
        match self.kind {
            BackendKind::Native => serde_json::to_value(self.native),
            BackendKind::Ipopt => serde_json::to_value(self.ipopt),
            BackendKind::Open => serde_json::to_value(self.open),
            _ => Ok(serde_json::Value::Null),
        }
        .unwrap_or(serde_json::Value::Null)
    }
}

/// The loaded configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    pub file: PathBuf,
    pub sha256: String,
    pub description: String,
    pub repeats: usize,
    pub time_limit_s: f64,
    pub shifts_s: Vec<f64>,
    pub gap_tolerance: f64,
    pub variants: Vec<Variant>,
}

impl Config {
    /// Reads and validates a configuration file; errors name the file and the field.
    pub fn load(file: &Path) -> Result<Self> {
        let text = planners::error::read_file(file)?;
        let raw: ConfigFile = planners::error::from_toml(file, &text)?;
        let bad = |e: FieldError| Error::Input(InputError::field(file, e));
        Ok(Self { file: file.to_path_buf(), sha256: crate::experiment::sha256_hex(text.as_bytes()), ..Self::from_raw(raw).map_err(bad)? })
    }

    /// The file with only the variants this build can run (a bench that must compile and run
    /// without the `ipopt` feature, or before a backend lands, uses it); the names of the
    /// others are returned.
    pub fn load_available(file: &Path) -> Result<(Self, Vec<String>)> {
        let text = planners::error::read_file(file)?;
        let mut raw: ConfigFile = planners::error::from_toml(file, &text)?;
        let (ok, skipped): (Vec<VariantSpec>, Vec<VariantSpec>) = raw.backends.into_iter().partition(|v| v.kind.check_available().is_ok());
        raw.backends = ok;
        let bad = |e: FieldError| Error::Input(InputError::field(file, e));
        let config =
            Self { file: file.to_path_buf(), sha256: crate::experiment::sha256_hex(text.as_bytes()), ..Self::from_raw(raw).map_err(bad)? };
        Ok((config, skipped.into_iter().map(|v| v.label).collect()))
    }

    /// Validates a parsed file (without a path: `file` and `sha256` are left empty).
    pub fn from_raw(raw: ConfigFile) -> Result<Self, FieldError> {
        if raw.repeats == 0 || raw.repeats > 1000 {
            return Err(FieldError::new("repeats", format!("expected 1 to 1000 solves per instance, got {}", raw.repeats)));
        }
        if !(raw.time_limit_s.is_finite() && raw.time_limit_s > 0.0) {
            return Err(FieldError::new("time_limit_s", format!("expected a positive number of seconds, got {}", raw.time_limit_s)));
        }
        for (k, s) in raw.shifts_s.iter().enumerate() {
            if !(s.is_finite() && *s > 0.0) {
                return Err(FieldError::new(format!("shifts_s[{k}]"), format!("expected a positive shift in seconds, got {s}")));
            }
        }
        if !(raw.gap_tolerance.is_finite() && raw.gap_tolerance >= 0.0) {
            return Err(FieldError::new("gap_tolerance", format!("expected a finite number ≥ 0, got {}", raw.gap_tolerance)));
        }
        if raw.backends.is_empty() {
            return Err(FieldError::new("backend", "expected at least one [[backend]] entry"));
        }
        let mut variants: Vec<Variant> = Vec::new();
        for (k, spec) in raw.backends.iter().enumerate() {
            let prefix = format!("backend[{k}].");
            check_label(&spec.label).map_err(|r| FieldError::new(format!("{prefix}label"), r))?;
            if variants.iter().any(|v| v.label == spec.label) {
                return Err(FieldError::new(format!("{prefix}label"), format!("`{}` is used by an earlier backend", spec.label)));
            }
            variants.push(Variant::parse(spec, &prefix)?);
        }
        Ok(Self {
            file: PathBuf::new(),
            sha256: String::new(),
            description: raw.description,
            repeats: raw.repeats,
            time_limit_s: raw.time_limit_s,
            shifts_s: raw.shifts_s,
            gap_tolerance: raw.gap_tolerance,
            variants,
        })
    }
}

/// A backend label: non-empty, at most 64 characters of letters, digits, `_`, `-`, `.`.
pub fn check_label(label: &str) -> std::result::Result<(), String> {
    let ok = !label.is_empty() && label.len() <= 64 && label.chars().all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
    if ok && plain_field(label) {
        Ok(())
    } else {
        Err(format!("expected 1 to 64 letters, digits, `_`, `-` or `.`, got `{label}`"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Config, FieldError> {
        Config::from_raw(toml::from_str(text).map_err(|e| FieldError::new("toml", e.to_string()))?)
    }

    #[test]
    fn variants_are_kind_and_settings_with_defaults_filled_in() {
        let c = parse(
            "description = \"d\"\n[[backend]]\nlabel = \"native\"\nkind = \"native\"\n\
             [[backend]]\nlabel = \"ipopt_loose\"\nkind = \"ipopt\"\nsettings = { tol = 1e-4 }\n",
        )
        .unwrap();
        assert_eq!((c.repeats, c.shifts_s.clone(), c.gap_tolerance), (5, vec![10.0, 1e-4], 1e-6));
        assert_eq!(c.variants[1].resolved_settings()["tol"], 1e-4);
        assert_eq!(c.variants[1].resolved_settings()["max_iter"], IpoptSettings::default().max_iter);
        assert_eq!(c.variants[0].resolved_settings()["max_iterations"], Settings::default().max_iterations);
    }

    #[test]
    fn bad_entries_name_their_field() {
        let base = "description = \"d\"\n[[backend]]\nlabel = \"a\"\nkind = \"native\"\n";
        let e = parse(&format!("{base}settings = {{ max_iterations = 0 }}\n")).unwrap_err();
        assert_eq!(e.field, "backend[0].settings.max_iterations");
        let e = parse(&format!("{base}settings = {{ tol = 1.0 }}\n")).unwrap_err();
        assert!(e.field == "backend[0].settings" && e.reason.contains("tol"), "{e:?}");
        let e = parse(&format!("{base}[[backend]]\nlabel = \"a\"\nkind = \"native\"\n")).unwrap_err();
        assert_eq!(e.field, "backend[1].label");
        let e = parse("description = \"d\"\n[[backend]]\nlabel = \"a,b\"\nkind = \"native\"\n").unwrap_err();
        assert_eq!(e.field, "backend[0].label");
        let e = parse(&format!("repeats = 0\n{base}")).unwrap_err();
        assert_eq!(e.field, "repeats");
    }
}
