//! The `backend` parameter of the NMPC planners: which [`Backend`] solves their NLPs (the same
//! objective and gradient code either way).

use super::backend::{Backend, Native};
use super::projected_newton::Settings;
use crate::ipopt::{Ipopt, IpoptSettings};
use serde::{Deserialize, Serialize};

/// Which solver backend a planner uses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BackendKind {
    /// Projected Newton in log-ω ([`Native`]), configured by the planner's `solver` settings.
    #[default]
    Native,
    /// Ipopt with an L-BFGS Hessian ([`Ipopt`]), configured by the planner's `ipopt` settings.
    Ipopt,
}

impl BackendKind {
    /// A backend for problems of dimension `dim`.
    pub fn build(self, dim: usize, native: Settings, ipopt: IpoptSettings) -> Box<dyn Backend> {
        match self {
            Self::Native => Box::new(Native::new(dim, native)),
            Self::Ipopt => Box::new(Ipopt::new(ipopt)),
        }
    }
}
