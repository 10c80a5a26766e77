//! DNMPC with the OpEn PANOC backend (`backend = "open"`, OpEn's recommended settings) flown
//! through the benchmark's closed loop on the paper scenario. Its summary is written to
//! `$CARGO_TARGET_TMPDIR/open_flight.txt`.
//!
//! Asserted: it reaches the targets before the time cap with every solve converged (no APF
//! fallback step). Measured, not asserted: PANOC's ‖γ·FPR‖ < 1e-5 stops before the exact
//! penalties are resolved and the UAVs cut into the safety radii (0.24 from an obstacle axis
//! of radius 0.5, 0.35 between UAVs with ξ_pr = 0.5), where the native flight grazes them
//! (0.477, 0.545). The tight rule of `planners/tests/open_agreement.rs` (`open = { tolerance =
//! 1e-9, restarts = 3 }`) was flown once too: reached at 24.7 s, 0.24 / 0.58, but 1196 of its
//! 1686 solves hit the 500-iteration cap, ~20 ms a solve — too slow for a test.
#![cfg(feature = "open")]

use sim::metrics::summarize;
use sim::runner::{run, Quiet, RunOptions};
use sim::scenarios;

#[test]
fn dnmpc_with_open_panoc_reaches_the_paper_targets() {
    let s = scenarios::load("paper_3uav.toml");
    let mut p = sim::registry::planner("dnmpc", &s, &toml::toml! { backend = "open" }).unwrap();
    let rec = run(&s, p.as_mut(), "dnmpc", &RunOptions::default(), &mut Quiet).unwrap();
    let f = summarize(&rec, &s);
    let _ = std::fs::write(std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("open_flight.txt"), format!("{f:#?}\n"));
    assert!(f.reached, "{f:?}");
    assert!(f.t_final_s < s.termination.time_cap_s, "{f:?}");
    assert_eq!(f.solver_failures, 0, "{f:?}");
}
