//! Settings of the OpEn PANOC backend, parsed from experiment files whether or not this build
//! links `optimization_engine` (so an experiment file reads the same everywhere; selecting the
//! backend without the `open` feature is then an error of `backend`, not of these fields).

use crate::error::FieldError;
use serde::{Deserialize, Serialize};

/// Settings of the OpEn PANOC backend. The defaults are those of OpEn's own code generator
/// (`opengen`'s `SolverConfiguration`: tolerance 1e-5 on ‖γ·FPR‖, L-BFGS memory 10), with the
/// iteration cap of its older releases.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OpenSettings {
    /// PANOC stops when the fixed-point residual ‖y − Π(y − γ∇f(y))‖₂ (γ ≈ 0.95/L, L PANOC's
    /// running Lipschitz estimate of ∇f) is below this. Note the units: this is a step in the
    /// search variables, not a gradient norm (see [`super::Panoc`] for how it compares with
    /// the native backend's rule).
    ///
    /// In gradient units this is ‖projected gradient‖ < `tolerance`·L/0.95, and L only grows
    /// within a run: after the run has touched an active exact penalty (L ~ 1e7) the rule
    /// accepts gradients of ~100 — why the closed-loop OpEn flight cuts into an obstacle
    /// (see [`super::Panoc`]'s module doc). Tightening it makes PANOC crawl instead.
    pub tolerance: f64,
    /// PANOC iterations of one run before giving up (`Outcome::MaxIterations`; each restart
    /// is a run).
    pub max_iterations: u32,
    /// Pairs (s, y) kept by PANOC's L-BFGS direction. OpEn's FAQ: 3–20, not sensitive.
    pub lbfgs_memory: usize,
    /// Search the variables the problem marks log-scaled (ω) in ln-coordinates, like the native
    /// backend (the exact change of variables of `solver::log_scaled`). Off, PANOC sees ω
    /// itself, whose curvature spans ~1e9 over [1e-6, 1]; that sets PANOC's step γ ≈ 1/L for
    /// every variable, and OpEn's authors advise scaling such a problem before solving it.
    pub log_scaled: bool,
    /// Restarts of PANOC from its result while a run converged after ≥ 1 iteration. PANOC's
    /// Lipschitz estimate L only grows within a run, so a run that started where the
    /// objective is stiff (a cold start with ω = 1: δω³ = 1e8) keeps a tiny step γ ≈ 1/L and
    /// meets ‖γ·FPR‖ < tolerance far from the optimum; a restart re-estimates L where it
    /// stands. 0 (default) = OpEn's plain solve. With `tolerance = 1e-9` and 3 restarts
    /// PANOC agrees with native on every paper instance, at ~10× the time
    /// (`planners/tests/it/open_agreement.rs`, its `settings_sweep`).
    pub restarts: u32,
}

impl Default for OpenSettings {
    fn default() -> Self {
        Self { tolerance: 1e-5, max_iterations: 500, lbfgs_memory: 10, log_scaled: true, restarts: 0 }
    }
}

impl OpenSettings {
    /// Rejects settings PANOC cannot run with (OpEn asserts on them); `prefix` is the field
    /// path of this table (`open.`).
    pub fn validate_at(&self, prefix: &str) -> Result<(), FieldError> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(FieldError::new(
                format!("{prefix}tolerance"),
                format!("expected a positive finite tolerance, got {}", self.tolerance),
            ));
        }
        if self.max_iterations == 0 {
            return Err(FieldError::new(format!("{prefix}max_iterations"), "expected at least 1 iteration, got 0"));
        }
        if !(1..=100).contains(&self.lbfgs_memory) {
            return Err(FieldError::new(
                format!("{prefix}lbfgs_memory"),
                format!("expected an L-BFGS memory of 1 to 100 pairs (OpEn advises 3 to 20), got {}", self.lbfgs_memory),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_each_bad_field_is_named() {
        OpenSettings::default().validate_at("open.").unwrap();
        let d = OpenSettings::default();
        let cases = [
            (OpenSettings { tolerance: 0.0, ..d }, "open.tolerance"),
            (OpenSettings { tolerance: f64::NAN, ..d }, "open.tolerance"),
            (OpenSettings { max_iterations: 0, ..d }, "open.max_iterations"),
            (OpenSettings { lbfgs_memory: 0, ..d }, "open.lbfgs_memory"),
            (OpenSettings { lbfgs_memory: 1000, ..d }, "open.lbfgs_memory"),
        ];
        for (s, field) in cases {
            assert_eq!(s.validate_at("open.").unwrap_err().field, field, "{s:?}");
        }
    }
}
