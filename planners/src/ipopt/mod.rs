//! Ipopt (Wächter & Biegler 2006) through a thin hand-written binding of its C interface.
//!
//! [`ffi`] is the only code in the crate that touches FFI. [`problem`] wraps it safely: an
//! NLP is a [`Nlp`] trait object, [`solve`] creates the Ipopt problem, sets every option from
//! Rust ([`options`]: silent, no option file), runs it with panic-safe callbacks and maps the
//! return code to [`Status`]. [`backend`] makes Ipopt a [`crate::solver::Backend`].

//!
//! Only [`settings`] is compiled without the `ipopt` cargo feature (default on), so that the
//! crate builds and tests on a machine without `libipopt.so.1`.

#[cfg(feature = "ipopt")]
pub mod backend;
#[cfg(feature = "ipopt")]
mod ffi;
#[cfg(feature = "ipopt")]
pub mod options;
#[cfg(feature = "ipopt")]
pub mod problem;
pub mod settings;
#[cfg(feature = "ipopt")]
pub mod status;

#[cfg(feature = "ipopt")]
pub use backend::Ipopt;
#[cfg(feature = "ipopt")]
pub use options::{OptionValue, Options};
#[cfg(feature = "ipopt")]
pub use problem::{solve, Multipliers, Nlp, Solution, INF};
pub use settings::{HessianMode, IpoptSettings, ObjectiveScaling};
#[cfg(feature = "ipopt")]
pub use status::Status;
