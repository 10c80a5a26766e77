//! The `backend` parameter of the NMPC planners: which [`Backend`] solves their NLPs.
//!
//! Only `native` exists yet. An Ipopt backend for any [`super::BoxProblem`] is added by
//! implementing [`Backend`] and one variant (and one match arm) here; the planners that take a
//! `backend` parameter then accept it unchanged.

use super::backend::{Backend, Native};
use super::projected_newton::Settings;
use serde::{Deserialize, Serialize};

/// Which solver backend a planner uses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BackendKind {
    /// Projected Newton in log-ω ([`Native`]).
    #[default]
    Native,
}

impl BackendKind {
    /// A backend for problems of dimension `dim`.
    pub fn build(self, dim: usize, settings: Settings) -> Box<dyn Backend> {
        match self {
            Self::Native => Box::new(Native::new(dim, settings)),
        }
    }
}
