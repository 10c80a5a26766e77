//! OpEn's PANOC (the `optimization_engine` crate) as a [`crate::solver::Backend`]: the
//! standard Rust solver for embedded NMPC, as a peer of the native projected Newton and Ipopt
//! on the same NLPs (same objective and gradient code).
//!
//! Only [`settings`] is compiled without the `open` cargo feature (default on), so that an
//! experiment file with an `open` table parses everywhere.

#[cfg(feature = "open")]
pub mod backend;
pub mod settings;

#[cfg(feature = "open")]
pub use backend::Panoc;
pub use settings::OpenSettings;
