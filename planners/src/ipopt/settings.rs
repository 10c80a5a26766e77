//! Settings of the Ipopt backend, parsed from experiment files whether or not this build links
//! Ipopt (so an experiment file reads the same everywhere; selecting the backend without the
//! `ipopt` feature is then an error of `backend`, not of these fields).

use crate::error::FieldError;
use serde::{Deserialize, Serialize};

/// How Ipopt obtains the Hessian of the Lagrangian (`hessian` in an experiment file).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HessianMode {
    /// The problem's exact Hessian (`hessian_approximation exact`), what the paper's authors
    /// used (C++/Ipopt with CppAD derivatives).
    #[default]
    Exact,
    /// L-BFGS (`hessian_approximation limited-memory`); the problem's Hessian is not used.
    #[serde(alias = "limited-memory")]
    LimitedMemory,
}

/// Ipopt's objective scaling (`objective_scaling` in an experiment file).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectiveScaling {
    /// `nlp_scaling_method none`: the stopping rules are in the objective's own units.
    #[default]
    None,
    /// `nlp_scaling_method gradient-based` (Ipopt's default): f is divided by
    /// max|∇f(x₀)|/100 when that exceeds 1, so `tol` depends on the start point.
    GradientBased,
}

/// Settings of the Ipopt backend.
///
/// Stopping rules (Ipopt's, on the problem in its natural variables σ, ω, with the objective
/// unscaled by default — see [`super::backend`]): converged when the optimality error (the largest of the
/// dual infeasibility ‖∇f − z_L + z_U‖∞ and the complementarity of the bound multipliers) is
/// at most `tol`; or, "acceptable", when for `acceptable_iter` consecutive iterations it is at
/// most `acceptable_tol` and the objective changes by at most `acceptable_obj_change_tol`
/// relative — the iterate no longer moves, as on the kink of the obstacle's velocity factor
/// max(0, approach), where the gradient jumps and no `tol` can be met (on 1 of the 36 paper
/// instances exact-Hessian Ipopt cycled there until `max_iter`). Both count as converged.
///
/// The native solver's rules, for comparison (`solver::Settings`): converged when the
/// projected gradient's max-norm is at most 1e-9 in (σ, ln ω), or the Newton decrement at most
/// 1e-13·(1 + |f|), or a step decreases f by at most 1e-15·(1 + |f|) (its "no more progress"
/// rule, the counterpart of Ipopt's acceptable level). With these settings the two backends'
/// optima agree to 1e-7·(1 + |f|) on the paper instances (`planners/tests/it/backend_agreement.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IpoptSettings {
    /// Ipopt `tol`: 1e-8, Ipopt's default value, here on the unscaled objective.
    pub tol: f64,
    /// Ipopt `acceptable_tol`.
    pub acceptable_tol: f64,
    /// Ipopt `acceptable_iter`: 5, not Ipopt's 15, so that a solve stuck on a kink stops
    /// within a few iterations of getting there.
    pub acceptable_iter: i32,
    /// Ipopt `acceptable_obj_change_tol` (Ipopt's default, 1e20, disables the test).
    pub acceptable_obj_change_tol: f64,
    /// Ipopt `max_iter`. 500, not Ipopt's 3000: the solves that reach it cycle on a kink
    /// (see above), and 3000 iterations cost ~7–10 s there.
    pub max_iter: i32,
    /// Warm-start the bound multipliers from the previous successful solve of this backend
    /// (same dimension), with the warm-start options of [`super::options::WARM_START`].
    pub warm_start: bool,
    /// `exact` (default) or `limited_memory`.
    pub hessian: HessianMode,
    /// `none` (default; see [`super::backend`] for why) or `gradient_based`.
    pub objective_scaling: ObjectiveScaling,
}

impl Default for IpoptSettings {
    fn default() -> Self {
        Self {
            tol: 1e-8,
            acceptable_tol: 1e-4,
            acceptable_iter: 5,
            acceptable_obj_change_tol: 1e-12,
            max_iter: 500,
            warm_start: false,
            hessian: HessianMode::Exact,
            objective_scaling: ObjectiveScaling::None,
        }
    }
}

impl IpoptSettings {
    /// Rejects settings Ipopt cannot run with; `prefix` is the field path of this table.
    pub fn validate_at(&self, prefix: &str) -> Result<(), FieldError> {
        for (name, v) in
            [("tol", self.tol), ("acceptable_tol", self.acceptable_tol), ("acceptable_obj_change_tol", self.acceptable_obj_change_tol)]
        {
            if !(v.is_finite() && v > 0.0) {
                return Err(FieldError::new(format!("{prefix}{name}"), format!("expected a positive finite tolerance, got {v}")));
            }
        }
        if self.acceptable_iter < 0 {
            return Err(FieldError::new(
                format!("{prefix}acceptable_iter"),
                format!("expected a number of iterations ≥ 0, got {}", self.acceptable_iter),
            ));
        }
        if self.max_iter < 1 {
            return Err(FieldError::new(format!("{prefix}max_iter"), format!("expected at least 1 iteration, got {}", self.max_iter)));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::parse_params;

    #[test]
    fn hessian_defaults_to_exact_and_parses_both_modes() {
        assert_eq!(IpoptSettings::default().hessian, HessianMode::Exact);
        let parse = |t: toml::Table| parse_params::<IpoptSettings>(&t);
        assert_eq!(parse(toml::Table::new()).unwrap().hessian, HessianMode::Exact);
        assert_eq!(parse(toml::toml! { hessian = "exact" }).unwrap().hessian, HessianMode::Exact);
        assert_eq!(parse(toml::toml! { hessian = "limited_memory" }).unwrap().hessian, HessianMode::LimitedMemory);
        // Ipopt's own spelling is accepted too.
        assert_eq!(parse(toml::toml! { hessian = "limited-memory" }).unwrap().hessian, HessianMode::LimitedMemory);
        let e = parse(toml::toml! { hessian = "bfgs" }).unwrap_err();
        assert_eq!(e.field, "hessian");
        assert!(e.reason.contains("exact") && e.reason.contains("limited_memory"), "{e}");
    }

    #[test]
    fn bad_tolerances_are_rejected_naming_the_field() {
        let bad = [
            (IpoptSettings { tol: 0.0, ..Default::default() }, "ipopt.tol"),
            (IpoptSettings { acceptable_tol: f64::NAN, ..Default::default() }, "ipopt.acceptable_tol"),
            (IpoptSettings { acceptable_obj_change_tol: -1.0, ..Default::default() }, "ipopt.acceptable_obj_change_tol"),
            (IpoptSettings { acceptable_iter: -1, ..Default::default() }, "ipopt.acceptable_iter"),
            (IpoptSettings { max_iter: 0, ..Default::default() }, "ipopt.max_iter"),
        ];
        for (s, field) in bad {
            assert_eq!(s.validate_at("ipopt.").unwrap_err().field, field);
        }
        assert!(IpoptSettings::default().validate_at("ipopt.").is_ok());
    }
}
