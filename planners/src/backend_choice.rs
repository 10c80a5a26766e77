//! The `backend` parameter of the NMPC planners: which [`Backend`] solves their NLPs (the same
//! objective and gradient code either way). It sits above [`crate::solver`],
//! [`crate::ipopt`] and [`crate::open_panoc`] so that none depends on a sibling: Ipopt and
//! OpEn implement the solver seam, and only this module knows all three.

use crate::error::FieldError;
use crate::ipopt::IpoptSettings;
use crate::open_panoc::OpenSettings;
use crate::solver::{Backend, Native, Settings};
use serde::{Deserialize, Serialize};

/// Which solver backend a planner uses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BackendKind {
    /// Projected Newton in log-ω ([`Native`]), configured by the planner's `solver` settings.
    #[default]
    Native,
    /// Ipopt, configured by the planner's `ipopt` settings: the exact Hessian by default,
    /// L-BFGS with `hessian = "limited_memory"` (needs the `ipopt` cargo feature, on by default).
    Ipopt,
    /// OpEn's PANOC, configured by the planner's `open` settings (needs the `open` cargo
    /// feature, on by default).
    Open,
}

impl BackendKind {
    /// Whether this build can run the backend; else an error of the `backend` field.
    pub fn check_available(self) -> Result<(), FieldError> {
        // Dimension 1: OpEn's L-BFGS expects a positive one.
        self.build_with(1, Settings::default(), IpoptSettings::default(), OpenSettings::default()).map(|_| ())
    }

    /// A backend for problems of dimension `dim`, OpEn with its default settings (for the
    /// planners without an `open` settings table).
    pub fn build(self, dim: usize, native: Settings, ipopt: IpoptSettings) -> Result<Box<dyn Backend>, FieldError> {
        self.build_with(dim, native, ipopt, OpenSettings::default())
    }

    /// A backend for problems of dimension `dim`, each kind with its settings.
    pub fn build_with(
        self,
        dim: usize,
        native: Settings,
        ipopt: IpoptSettings,
        open: OpenSettings,
    ) -> Result<Box<dyn Backend>, FieldError> {
        match self {
            Self::Native => Ok(Box::new(Native::new(dim, native))),
            #[cfg(feature = "ipopt")]
            Self::Ipopt => Ok(Box::new(crate::ipopt::Ipopt::new(ipopt))),
            #[cfg(not(feature = "ipopt"))]
            Self::Ipopt => {
                let _ = ipopt;
                Err(FieldError::new(
                    "backend",
                    "\"ipopt\" is not available: this swarmbench was built without the `ipopt` cargo feature (use \"native\" or \"open\", or rebuild with default features)",
                ))
            }
            #[cfg(feature = "open")]
            Self::Open => {
                // OpEn asserts on a bad tolerance or memory: reject them as input first.
                open.validate_at("open.")?;
                Ok(Box::new(crate::open_panoc::Panoc::new(dim, open)))
            }
            #[cfg(not(feature = "open"))]
            Self::Open => {
                let _ = open;
                Err(FieldError::new(
                    "backend",
                    "\"open\" is not available: this swarmbench was built without the `open` cargo feature (use \"native\" or \"ipopt\", or rebuild with default features)",
                ))
            }
        }
    }
}
