//! The solver comparison (`swarmbench solvers …`): the same per-UAV DNMPC NLPs (eq. 23),
//! dumped from closed-loop runs, solved by every backend side by side.
//!
//! - [`instance_set`]: `solvers instances` collects dumped instances into a tagged set
//!   ([`category`]: start, collision, near_neighbour, obstacles, near_target, transit; M);
//! - [`config`]: the labelled backend variants (`experiments/solvers/backends.toml`);
//! - [`solve`]: `solvers run` solves every instance with every variant, repeated for timing;
//! - [`record`]: one solve's row, the CSV columns peers outside Rust write too
//!   (`benches/peers/casadi_dnmpc.py`);
//! - [`compare`], [`stats`]: objectives relative to the best, shifted geometric means,
//!   success rates and the performance profile (`solvers compare` merges peers' rows in).
//!
//! Output folders are written all-or-nothing with a manifest ([`crate::results::staging`]).

pub mod category;
pub mod command;
pub mod compare;
pub mod config;
pub mod csv_file;
pub mod instance_set;
pub mod record;
pub mod solve;
pub mod stats;

/// The 1-, 5- and 15-minute load averages (timings on a shared machine need them).
pub fn load_average() -> String {
    crate::results::manifest::load_average().map_or_else(|| "unknown".into(), |l| l.map(|x| format!("{x:.2}")).join(" "))
}

/// What produced an output folder: the fields every results manifest carries.
pub fn provenance() -> serde_json::Value {
    let (git_revision, git_dirty) = crate::results::manifest::git_revision();
    serde_json::json!({
        "command": std::env::args().collect::<Vec<_>>(),
        "swarmbench_version": env!("CARGO_PKG_VERSION"),
        "git_revision": git_revision,
        "git_dirty": git_dirty,
        "crates": crate::results::manifest::crate_versions(),
        "build_profile": crate::results::manifest::build_profile(),
        "machine": crate::results::manifest::machine(),
        "date_utc": crate::results::manifest::now_utc(),
        "load_average": load_average(),
    })
}

#[cfg(test)]
mod tests;
