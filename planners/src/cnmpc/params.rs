//! Parameters of the `cnmpc` planner in an experiment file.

use crate::apf::ApfParams;
use crate::solver::{BackendKind, Settings};
use serde::{Deserialize, Serialize};

/// Every field has a default; unknown fields are rejected.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CnmpcParams {
    /// Which solver backend solves the joint NLP (`native`; `ipopt` once it exists).
    pub backend: BackendKind,
    /// Stopping rules of the solver.
    pub solver: Settings,
    /// Gains of the APF law applied when the joint solve fails at a step (Remark 4).
    pub backup: ApfParams,
}
