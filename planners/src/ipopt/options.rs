//! The Ipopt options this crate sets, all from Rust.
//!
//! Every solve sets `print_level 0` and `sb yes` (Ipopt prints to the C stdout, and without
//! `sb` it prints its banner once per process even at level 0) and sets `option_file_name`
//! to [`NO_OPTION_FILE`], so that an `ipopt.opt` in the working directory — which Ipopt would
//! otherwise read on every solve and let override the options set in code — cannot change a
//! run (test `ipopt_isolation`).

pub use super::settings::HessianMode;

/// The empty name: Ipopt 3.11 then opens no option file at all. Why not a path that cannot
/// exist: for any name other than "" and "ipopt.opt", `IpoptApplication::Initialize` prints
/// `Using option file "…"` to stdout before `print_level` takes effect (measured).
pub const NO_OPTION_FILE: &str = "";

/// A raw option value, for [`Options::extra`].
#[derive(Debug, Clone, PartialEq)]
pub enum OptionValue {
    Str(String),
    Num(f64),
    Int(i32),
}

/// Options of one solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// `tol`: desired convergence tolerance (scaled NLP error).
    pub tol: f64,
    /// `max_iter`.
    pub max_iter: i32,
    pub hessian: HessianMode,
    /// Further options, set after all the others (they may override them).
    pub extra: Vec<(String, OptionValue)>,
}

impl Default for Options {
    fn default() -> Self {
        Self { tol: 1e-8, max_iter: 3000, hessian: HessianMode::Exact, extra: Vec::new() }
    }
}

/// The warm-start options set when a solve is given start multipliers (values measured on
/// HS071 in `shared/DEPENDENCIES.md`: the start is taken as is, barrier started small).
pub const WARM_START: &[(&str, f64)] =
    &[("warm_start_bound_push", 1e-9), ("warm_start_slack_bound_push", 1e-9), ("warm_start_mult_bound_push", 1e-9), ("mu_init", 1e-6)];
