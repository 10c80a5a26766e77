//! Ipopt (Wächter & Biegler 2006) through a thin hand-written binding of its C interface.
//!
//! [`ffi`] is the only code in the crate that touches FFI. [`problem`] wraps it safely: an
//! NLP is a [`Nlp`] trait object, [`solve`] creates the Ipopt problem, sets every option from
//! Rust ([`options`]: silent, no option file), runs it with panic-safe callbacks and maps the
//! return code to [`Status`]. [`backend`] makes Ipopt a [`crate::solver::Backend`].

pub mod backend;
mod ffi;
pub mod options;
pub mod problem;
pub mod status;

pub use backend::{Ipopt, IpoptSettings};
pub use options::{HessianMode, OptionValue, Options};
pub use problem::{solve, Multipliers, Nlp, Solution, INF};
pub use status::Status;
