//! The template planner's parameters: the `[planner.params]` table of an experiment file.
//!
//! Copy this file with `mod.rs`. The registry deserializes the table into this struct
//! (`deny_unknown_fields` turns a typo into an error naming the field, `default` fills in
//! every field the file leaves out), then calls [`PlannerParams::validate`], then records the
//! struct, defaults filled in, in the run's manifest (hence `Serialize`).

use crate::error::FieldError;
use crate::planner::PlannerParams;
// The checks every planner uses: `non_negative`, `positive` and `finite` each return a
// `FieldError` naming the field and what was expected ("expected a number >= 0, got -1").
use crate::scenario::validate::non_negative;
use serde::{Deserialize, Serialize};

/// Gains of the PD law in [`super::command`]. An experiment sets them as
///
/// ```toml
/// [[planner]]
/// kind = "template"
/// [planner.params]
/// k_p = 1.0
/// k_v = 2.0
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TemplateParams {
    /// k_p, 1/s²: gain on the position error p_tgt − p.
    pub k_p: f64,
    /// k_v, 1/s: gain on the velocity error v_tgt − v.
    pub k_v: f64,
}

impl Default for TemplateParams {
    /// k_v = 2·√k_p makes the unclipped law critically damped: the UAV settles on its
    /// target without overshoot, with a 1 s time constant for k_p = 1.
    fn default() -> Self {
        Self { k_p: 1.0, k_v: 2.0 }
    }
}

impl PlannerParams for TemplateParams {
    /// Rejects what the planner cannot fly with. Name the field exactly as it is written in
    /// the experiment file: the CLI prints `file: field `k_p`: expected …` and exits 2.
    fn validate(&self) -> Result<(), FieldError> {
        non_negative("k_p", self.k_p)?;
        non_negative("k_v", self.k_v)
    }
}
